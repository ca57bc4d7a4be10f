"""The one table of export formats: a new format is a writer module plus one line here.

Each :class:`ExportFormat` names the format, its default file suffix, the writer (a
:class:`~beadpath.export.program.PrintProgram` and a file stem to file texts by name) and
whether the format draws arcs natively under given settings. :func:`beadpath.export.render`,
the ``beadpath export`` command (its choices and help) and the tests read this table.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from beadpath.errors import InvalidInputError
from beadpath.export import gcode, krl, points, rapid, svg, wkt
from beadpath.export.program import PrintProgram
from beadpath.export.settings import PrintSettings

__all__ = ["EXPORTERS", "ExportFormat", "exporter"]


def _never(settings: PrintSettings) -> bool:
    """Arcs always as polylines (the format has no arcs)."""
    return False


def _always(settings: PrintSettings) -> bool:
    """Arcs always kept (the format draws them natively)."""
    return True


@dataclass(frozen=True)
class ExportFormat:
    """One export format: ``name`` (``--format``), default ``suffix``, ``write`` (program,
    stem -> file texts by name, the main file first), ``native_arcs`` (settings -> whether
    arcs are kept as arcs, else turned into polylines), a one-line ``doc``, and ``fixed``:
    the controller reads only files of ``suffix`` (RAPID ``.mod``, KRL ``.src``), so an
    output named otherwise is written with ``suffix``."""

    name: str
    suffix: str
    write: Callable[[PrintProgram, str], dict[str, str]]
    native_arcs: Callable[[PrintSettings], bool]
    doc: str
    fixed: bool = False


#: Every export format by name, in the order the CLI and docs list them.
EXPORTERS: dict[str, ExportFormat] = {
    f.name: f
    for f in (
        ExportFormat("gcode", ".gcode", gcode.gcode_files, gcode.keeps_arcs, "Marlin / RepRap G-code."),
        ExportFormat(
            "rapid", ".mod", rapid.to_rapid, rapid.keeps_arcs, "ABB RAPID modules (main + parts).", fixed=True
        ),
        ExportFormat(
            "krl", ".src", krl.to_krl, krl.keeps_arcs, "KUKA KRL program (.src + .dat).", fixed=True
        ),
        ExportFormat("csv", ".csv", points.csv_files, _never, "Print points as CSV."),
        ExportFormat("json", ".json", points.json_files, _never, "Print points as JSON."),
        ExportFormat("svg", ".svg", svg.svg_files, _always, "A drawing of the program (SVG)."),
        ExportFormat("wkt", ".wkt", wkt.wkt_files, _never, "Printed strokes per layer as WKT (GIS, CAD)."),
    )
}


def exporter(name: str, field: str = "format") -> ExportFormat:
    """The format called ``name``; :class:`InvalidInputError` naming ``field`` otherwise."""
    try:
        return EXPORTERS[name]
    except KeyError:
        raise InvalidInputError(
            f"invalid {field} = {name!r}: must be one of {', '.join(EXPORTERS)}"
        ) from None
