"""Independent verification of printer and robot programs against a scene.

The parsers (:func:`parse_gcode`, :func:`parse_rapid`, :func:`parse_krl`,
:func:`parse_points`) read program text on their own, knowing nothing of the exporters;
:func:`check_program` checks every move (see :mod:`beadpath.verify.check`; a print layer
by layer, :mod:`beadpath.verify.layers`);
:func:`verify_file` does both for a file, choosing the parser by its extension from the one
table of formats, :data:`~beadpath.verify.registry.PARSERS`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from beadpath._lazy import lazy_getattr

if TYPE_CHECKING:
    from beadpath.api import PlanResult
    from beadpath.print_result import PrintResult
    from beadpath.scene import Scene
    from beadpath.verify.check import Report, Violation, check_program, check_tolerance, toolpath_shapes
    from beadpath.verify.gcode import parse_gcode
    from beadpath.verify.geometry import Shape
    from beadpath.verify.krl import parse_krl
    from beadpath.verify.layers import PrintSpec, check_layers, print_spec
    from beadpath.verify.model import ParsedProgram, ParseError, Skipped, VArc, VMove
    from beadpath.verify.points import parse_points
    from beadpath.verify.rapid import parse_rapid
    from beadpath.verify.registry import EXTENSIONS, PARSERS, ProgramFormat, format_for, parser

#: Where the names the package exports live: each is imported on first use (PEP 562), so
#: importing one module of the package (export's re-check imports its geometry) does not
#: import every parser.
_LAZY: dict[str, str] = {
    **dict.fromkeys(
        ("Report", "Violation", "check_program", "check_tolerance", "toolpath_shapes"),
        "beadpath.verify.check",
    ),
    "parse_gcode": "beadpath.verify.gcode",
    "parse_krl": "beadpath.verify.krl",
    **dict.fromkeys(("PrintSpec", "check_layers", "print_spec"), "beadpath.verify.layers"),
    **dict.fromkeys(("ParsedProgram", "ParseError", "Skipped", "VArc", "VMove"), "beadpath.verify.model"),
    "parse_points": "beadpath.verify.points",
    "parse_rapid": "beadpath.verify.rapid",
    **dict.fromkeys(
        ("EXTENSIONS", "PARSERS", "ProgramFormat", "format_for", "parser"), "beadpath.verify.registry"
    ),
}


__getattr__ = lazy_getattr("beadpath.verify", _LAZY, globals())


__all__ = [
    "EXTENSIONS",
    "PARSERS",
    "ParseError",
    "ParsedProgram",
    "PrintSpec",
    "ProgramFormat",
    "Report",
    "Skipped",
    "VArc",
    "VMove",
    "Violation",
    "check_layers",
    "check_program",
    "check_tolerance",
    "format_for",
    "parse_file",
    "parse_gcode",
    "parse_krl",
    "parse_points",
    "parse_rapid",
    "parser",
    "print_spec",
    "purge_path",
    "toolpath_shapes",
    "verify_file",
]


def parse_file(
    path: str | Path,
    fmt: str | None = None,
    *,
    e_mode: str = "absolute",
    signal: str = "doExtrude",
    output: int = 1,
) -> ParsedProgram:
    """Parse a program file (``fmt``: a name of :data:`~beadpath.verify.registry.PARSERS`;
    default by extension). Raises :class:`ParseError` when it cannot be read."""
    from beadpath.verify.registry import format_for, parser

    entry = parser(fmt or format_for(path))
    return entry.parse(path, e_mode=e_mode, signal=signal, output=output)


def verify_file(
    path: str | Path,
    scene: Scene,
    fmt: str | None = None,
    toolpath: PlanResult | PrintResult | None = None,
    tolerance: float = 1e-3,
    path_tolerance: float = 0.1,
    allow_unchecked: bool = False,
    *,
    by_layer: bool | None = None,
    layer_height: float | None = None,
    z0: float | None = None,
    travel_clearance: float | None = None,
    lift_height: float | None = None,
    extra_path: Sequence[Shape] = (),
    **parse_options: object,
) -> Report:
    """Parse ``path`` and check it against ``scene`` (and ``toolpath`` when given); what
    cannot be checked is a violation unless ``allow_unchecked`` (see :func:`check_program`).

    A print scene is checked layer by layer (:mod:`beadpath.verify.layers`), and so is any
    scene when ``by_layer`` or one of the layer options is given: ``layer_height`` and
    ``z0`` (mm; default the scene's print section, else read from the printing moves' Z),
    ``travel_clearance`` and ``lift_height`` (mm; default the scene's). ``extra_path``:
    segments printed besides the toolpath (:func:`purge_path` of the settings)."""
    from beadpath.verify.check import check_program, check_tolerance
    from beadpath.verify.layers import print_spec
    from beadpath.verify.model import ParseError

    check_tolerance("tolerance", tolerance, scene.bead_width)
    check_tolerance("path_tolerance", path_tolerance, scene.bead_width)
    prog = parse_file(path, fmt, **parse_options)  # type: ignore[arg-type]
    if not prog.moves:
        raise ParseError("no checkable moves found", str(path))
    options = {
        "layer_height": layer_height,
        "z0": z0,
        "travel_clearance": travel_clearance,
        "lift_height": lift_height,
    }
    layered = by_layer
    if layered is None:
        layered = any(v is not None for v in options.values()) or bool(
            getattr(scene, "is_print", lambda: False)()
        )
    spec = print_spec(scene, prog.moves, **options) if layered else None  # type: ignore[arg-type]
    return check_program(
        prog,
        scene,
        toolpath,
        tolerance=tolerance,
        path_tolerance=path_tolerance,
        allow_unchecked=allow_unchecked,
        layers=spec,
        extra_path=extra_path,
    )


def purge_path(settings: Any) -> list[Shape]:
    """The purge line of export ``settings`` (``process.purge.line``) as a segment, or none:
    the program prints it besides the toolpath."""
    line = settings.process.purge.line if settings is not None else None
    if line is None:
        return []
    (x0, y0), (x1, y1) = line
    return [((float(x0), float(y0)), (float(x1), float(y1)), None)]
