"""The print options a command line or a study may set over a scene's ``print:`` section.

``beadpath plan --layer-mode each --join ...`` and a study sweep's ``print:`` axes name
the same options (:data:`PRINT_OPTIONS`): each is a key of the scene's ``print:`` section
(``lift`` is ``print.travel.lift``). :func:`with_print_options` gives a changed copy of a
scene; a scene with a ``print:`` section is a print (``Scene.is_print``), so setting an
option on a one-structure scene plans it as a print. Bad values are
:class:`~beadpath.errors.InvalidInputError` naming the option.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from beadpath.errors import InvalidInputError

if TYPE_CHECKING:
    from beadpath.scene import Scene

__all__ = ["PRINT_OPTIONS", "PrintOption", "check_print_option", "print_label", "with_print_options"]


@dataclass(frozen=True)
class PrintOption:
    """An option: its ``path`` in the scene (keys from the top), its ``kind`` (``choice``,
    ``bool``, ``number`` (mm, >= 0), ``count`` (>= 0) or ``layers`` (>= 1)) and the
    ``choices`` of a choice (docs/print.md says what each does)."""

    name: str
    path: tuple[str, ...]
    kind: str
    choices: tuple[str, ...] = ()


#: The options, by name (the study's axis names and the CLI's flags, ``_`` as ``-``).
PRINT_OPTIONS: dict[str, PrintOption] = {
    o.name: o
    for o in (
        PrintOption("layer_mode", ("print", "layer_mode"), "choice", ("all", "each")),
        PrintOption("join", ("print", "join"), "bool"),
        PrintOption("order", ("print", "order"), "choice", ("auto", "given")),
        PrintOption("seam", ("print", "seam"), "choice", ("aligned", "staggered", "vertex")),
        PrintOption("seam_vertex", ("print", "seam_vertex"), "count"),
        PrintOption("max_layer_shift", ("print", "max_layer_shift"), "number"),
        PrintOption("lift", ("print", "travel", "lift"), "choice", ("never", "when_needed", "always")),
        PrintOption("lift_height", ("print", "travel", "lift_height"), "number"),
        PrintOption("layers", ("print", "layers"), "layers"),
    )
}


def check_print_option(name: str, value: Any, field: str | None = None) -> Any:
    """``value`` checked for option ``name`` (``field`` names it in the error; default
    the name) and returned as the scene holds it."""
    where = field or name
    opt = PRINT_OPTIONS.get(name)
    if opt is None:
        raise InvalidInputError.of(
            where, repr(name), f"not a print option; options: {', '.join(PRINT_OPTIONS)}"
        )
    if opt.kind == "choice":
        if not isinstance(value, str) or value not in opt.choices:
            raise InvalidInputError.of(where, repr(value), f"must be {' | '.join(opt.choices)}")
        return value
    if opt.kind == "bool":
        if not isinstance(value, bool):
            raise InvalidInputError.of(where, repr(value), "must be true or false")
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidInputError.of(where, repr(value), "must be a number")
    if opt.kind == "number":
        if not math.isfinite(value) or value < 0:
            raise InvalidInputError.of(where, repr(value), "must be a finite number >= 0 (mm)")
        return float(value)
    least = 1 if opt.kind == "layers" else 0
    if value != int(value) or value < least:
        raise InvalidInputError.of(where, repr(value), f"must be a whole number >= {least}")
    return int(value)


def with_print_options(scene: Scene, options: dict[str, Any]) -> Scene:
    """A copy of ``scene`` with ``options`` (:data:`PRINT_OPTIONS` names; ``None`` values
    left out) set in its ``print:`` section (added when it has none); ``scene`` itself
    when there is nothing to set. The copy is validated as a scene is on loading."""
    from beadpath.scene import Scene

    given = {k: check_print_option(k, v) for k, v in options.items() if v is not None}
    if not given:
        return scene
    data = scene.to_dict()
    for name, value in given.items():
        *parents, key = PRINT_OPTIONS[name].path
        node = data
        for p in parents:
            if not isinstance(node.get(p), dict):
                node[p] = {}
            node = node[p]
        node[key] = value
    return Scene.from_dict(data, source=scene.name or "scene")


def print_label(options: dict[str, Any]) -> str:
    """``layer_mode=each, join=true`` (the study's point labels; in option order)."""
    parts = []
    for name in PRINT_OPTIONS:
        if name in options:
            v = options[name]
            parts.append(f"{name}={str(v).lower() if isinstance(v, bool) else v}")
    return ", ".join(parts)
