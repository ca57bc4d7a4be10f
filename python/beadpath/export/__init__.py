"""Printable output: G-code, ABB RAPID, KUKA KRL, print-points (CSV/JSON) and SVG.

>>> import beadpath as bp
>>> from beadpath.export import load_settings, write_program
>>> # result = bp.PlanResult.load("out/toolpath.json")
>>> # write_program(result, "gcode", load_settings("generic-marlin"), "print.gcode")

Every format renders the same :class:`~beadpath.export.program.PrintProgram` built by
:func:`~beadpath.export.program.build_program` (see ``docs/export.md``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from beadpath.api import PlanResult
from beadpath.errors import InvalidInputError
from beadpath.export.events import apply_process
from beadpath.export.program import Arc, Move, PrintProgram, arc_polyline, build_program
from beadpath.export.registry import EXPORTERS, ExportFormat, exporter
from beadpath.export.sanitize import NUMBER_LIMIT, check_numbers
from beadpath.export.settings import (
    PrintSettings,
    SettingsError,
    load_settings,
    profile_names,
    settings_from_dict,
)
from beadpath.export.table import program_table
from beadpath.export.timing import ProgramTiming
from beadpath.export.validate import check_print, check_toolpath, load_toolpath
from beadpath.outputs import check_files, writing
from beadpath.print_result import PrintResult

__all__ = [
    "EXPORTERS",
    "FORMATS",
    "Arc",
    "ExportFormat",
    "Move",
    "PrintProgram",
    "PrintSettings",
    "SettingsError",
    "arc_polyline",
    "build_program",
    "check_print",
    "check_toolpath",
    "exporter",
    "load_settings",
    "load_toolpath",
    "profile_names",
    "render",
    "settings_from_dict",
    "write_program",
]

#: Export formats and their default file extension (a view of :data:`~beadpath.export.registry.EXPORTERS`).
FORMATS: dict[str, str] = {name: f.suffix for name, f in EXPORTERS.items()}


def _scalars(prog: PrintProgram):
    """The program-wide numbers a writer prints, named."""
    yield "bead area", prog.bead_area
    yield "E per mm", prog.e_for(1.0)
    for key, value in prog.template_context().items():
        if isinstance(value, int | float):
            yield key, float(value)


def _first_bad(values: np.ndarray, checked: np.ndarray | None = None) -> int | None:
    """The flat index of the first value that is not finite or over the limit."""
    bad = ~np.isfinite(values)
    with np.errstate(invalid="ignore"):
        bad |= np.abs(values) > NUMBER_LIMIT
    if checked is not None:
        bad &= checked
    hits = np.flatnonzero(bad)
    return int(hits[0]) if len(hits) else None


def _check_program_numbers(prog: PrintProgram) -> None:
    """Every number of ``prog`` a writer prints must be finite and at most
    :data:`~beadpath.export.sanitize.NUMBER_LIMIT` in magnitude (the first lift's unknown
    XY aside): the program-wide ones, each move's end, the events', the headings and
    speeds; :class:`InvalidInputError` naming the first that is not
    (:func:`~beadpath.export.sanitize.check_numbers`), in that order. The moves are
    checked at once on their packed table (:func:`~beadpath.export.table.program_table`)."""
    check_numbers(_scalars(prog))
    table = program_table(prog)
    ends = table[:, 5:8]
    checked = np.ones(ends.shape, dtype=bool)
    checked[:, :2] = table[:, 1:2] != 0.0  # no start: the x and y are not written
    k = _first_bad(ends, checked)
    if k is not None:
        row, axis = divmod(k, 3)
        check_numbers([(f"move {row} {'xyz'[axis]}", float(ends[row, axis]))])
    for i, events in prog.events.items():
        check_numbers(
            (f"{e.kind} before move {i} ({what})", getattr(e, what))
            for e in events
            for what in ("seconds", "amount", "heading")
        )
    for name, values in (("heading", prog.headings), ("speed", prog.speeds)):
        if values:
            arr = np.asarray(values, dtype=np.float64)
            k = _first_bad(arr)
            if k is not None:
                check_numbers([(f"move {k} {name}", float(arr[k]))])


def render(
    result: PlanResult | PrintResult,
    fmt: str,
    settings: PrintSettings,
    stem: str = "print",
    timing: list[ProgramTiming] | None = None,
) -> dict[str, str]:
    """Render ``result`` (a plan or a print) in ``fmt``: file texts by file name (RAPID and
    KRL give several).

    The toolpath is first re-checked against its scene (:func:`check_toolpath`; a print:
    :func:`check_print`), and every
    number of the program must be finite and sane (:func:`~beadpath.export.sanitize.check_numbers`);
    :class:`~beadpath.errors.InvalidInputError` otherwise."""
    entry = exporter(fmt)
    if isinstance(result, PrintResult):
        check_print(result)
    else:
        check_toolpath(result)
    prog = build_program(result, settings, arcs="keep" if entry.native_arcs(settings) else "polyline")
    apply_process(prog, gcode=entry.name == "gcode")
    _check_program_numbers(prog)
    if timing is not None:
        timing.append(prog.timing)
    return entry.write(prog, stem)


def write_program(
    result: PlanResult | PrintResult,
    fmt: str,
    settings: PrintSettings,
    out: str | Path,
    *,
    inputs: tuple[str | Path, ...] = (),
    force: bool = True,
    timing: list[ProgramTiming] | None = None,
) -> list[Path]:
    """Render and write ``result`` to ``out`` (its stem names the companion files, written
    beside it); return the written paths, ``out`` first.

    Nothing is written when any file would replace one of ``inputs``, or an existing file
    while ``force`` is false, or when ``out``'s name is not the one the format needs (a KRL
    program's file name is its name); see :mod:`beadpath.outputs`. A RAPID or KRL program
    is written with the suffix its controller reads (``-o wall.rapid`` writes ``wall.mod``;
    the returned path says so). ``timing``, when given, gets the program's
    :class:`~beadpath.export.timing.ProgramTiming`."""
    out = Path(out)
    entry = exporter(fmt)
    if entry.fixed and out.suffix.lower() != entry.suffix:
        out = out.with_name(out.name + entry.suffix) if not out.suffix else out.with_suffix(entry.suffix)
    texts = render(result, fmt, settings, stem=out.stem, timing=timing)
    first = next(iter(texts))
    if Path(first).stem != out.stem:
        raise InvalidInputError(
            f"invalid --output = {str(out)!r}: a {fmt} program's file name must be a valid name, "
            f"e.g. {out.with_name(Path(first).stem + out.suffix)}"
        )
    paths = [out if name == first else out.with_name(name) for name in texts]
    check_files(paths, inputs, force=force)
    with writing(out.parent):
        out.parent.mkdir(parents=True, exist_ok=True)
    for p, text in zip(paths, texts.values(), strict=True):
        with writing(p):
            p.write_text(text, encoding="utf-8")
    return paths
