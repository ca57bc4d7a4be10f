"""Print-points: the neutral hand-off format, CSV or JSON.

One row per move target: ``x, y, z`` (mm), ``speed`` (mm/s), ``extrude`` (1 when the
move *to* this point prints, else 0), ``layer`` (0-based) and ``leg`` (-1 for travel);
a print adds ``stroke`` and ``structure`` (-1 for travel; ``leg`` is the structure's leg).
Arcs are circumscribed polylines. The first row is the approach at safe height.
JSON: ``{"format": "beadpath.printpoints/1", "units": ..., "points": [{...}, ...]}``.
"""

from __future__ import annotations

import json
import math
from typing import Any

from beadpath.export.program import PrintProgram, arc_polyline

__all__ = [
    "POINTS_FORMAT",
    "POINT_FIELDS",
    "PRINT_POINT_FIELDS",
    "csv_files",
    "fields_of",
    "json_files",
    "point_rows",
    "to_csv",
    "to_json",
]

#: The ``format`` value of print-points JSON.
POINTS_FORMAT = "beadpath.printpoints/1"
#: Columns of a print-points row, in order.
POINT_FIELDS: tuple[str, ...] = ("x", "y", "z", "speed", "extrude", "layer", "leg")
#: Columns of a print's print-points row (``beadpath.toolpath/2``), in order.
PRINT_POINT_FIELDS: tuple[str, ...] = (*POINT_FIELDS, "stroke", "structure")


def fields_of(prog: PrintProgram) -> tuple[str, ...]:
    """The columns of ``prog``'s rows."""
    return PRINT_POINT_FIELDS if prog.is_print else POINT_FIELDS


def point_rows(prog: PrintProgram) -> list[dict[str, Any]]:
    """The rows, arcs expanded (the Z-only first lift from an unknown position is left out)."""
    s = prog.settings
    extra = prog.is_print
    rows: list[dict[str, Any]] = []
    for m in prog.moves:
        if math.isnan(m.end[0]):
            continue
        speed = s.print_speed if m.kind == "print" else s.travel_speed
        pts = [m.end[:2]] if m.arc is None else arc_polyline(m.arc, s.arc_tolerance)[1:]
        for x, y in pts:
            row = {
                "x": float(x),
                "y": float(y),
                "z": float(m.end[2]),
                "speed": speed,
                "extrude": int(m.kind == "print"),
                "layer": m.layer,
                "leg": m.leg,
            }
            if extra:
                row["stroke"] = m.stroke
                row["structure"] = m.structure
            rows.append(row)
    return rows


def to_csv(prog: PrintProgram) -> str:
    """Print-points as CSV text with a header row."""
    fields = fields_of(prog)
    lines = [",".join(fields)]
    for r in point_rows(prog):
        # floats in full (the shortest text that reads back to the same double): six
        # significant digits would move a point 1 mm on a 10 m site
        lines.append(",".join(repr(r[k]) if isinstance(r[k], float) else str(r[k]) for k in fields))
    return "\n".join(lines) + "\n"


def to_json(prog: PrintProgram) -> str:
    """Print-points as JSON text."""
    doc = {
        "format": POINTS_FORMAT,
        "units": {"length": "mm", "speed": "mm/s"},
        "profile": prog.settings.name,
        "layers": prog.layers,
        "layer_height": prog.layer_height,
        "bead_width": prog.bead_width,
        "points": point_rows(prog),
    }
    return json.dumps(doc, indent=1) + "\n"


def csv_files(prog: PrintProgram, stem: str) -> dict[str, str]:
    """The print points as ``{stem}.csv``."""
    return {f"{stem}.csv": to_csv(prog)}


def json_files(prog: PrintProgram, stem: str) -> dict[str, str]:
    """The print points as ``{stem}.json``."""
    return {f"{stem}.json": to_json(prog)}
