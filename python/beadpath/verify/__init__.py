"""Independent verification of printer and robot programs against a scene.

The parsers (:func:`parse_gcode`, :func:`parse_rapid`, :func:`parse_krl`,
:func:`parse_points`) read program text on their own, knowing nothing of the exporters;
:func:`check_program` checks every move (see :mod:`beadpath.verify.check`);
:func:`verify_file` does both for a file, choosing the parser by its extension.
"""

from __future__ import annotations

from pathlib import Path

from beadpath.api import PlanResult
from beadpath.errors import InvalidInputError
from beadpath.scene import Scene
from beadpath.verify.check import Report, Violation, check_program, toolpath_shapes
from beadpath.verify.gcode import parse_gcode
from beadpath.verify.krl import parse_krl
from beadpath.verify.model import ParsedProgram, ParseError, VArc, VMove
from beadpath.verify.points import parse_points
from beadpath.verify.rapid import parse_rapid

__all__ = [
    "EXTENSIONS",
    "ParseError",
    "ParsedProgram",
    "Report",
    "VArc",
    "VMove",
    "Violation",
    "check_program",
    "format_for",
    "parse_file",
    "parse_gcode",
    "parse_krl",
    "parse_points",
    "parse_rapid",
    "toolpath_shapes",
    "verify_file",
]

#: Program formats by file extension.
EXTENSIONS: dict[str, str] = {
    ".gcode": "gcode",
    ".nc": "gcode",
    ".g": "gcode",
    ".mod": "rapid",
    ".modx": "rapid",
    ".src": "krl",
    ".csv": "csv",
    ".json": "json",
}


def format_for(path: str | Path) -> str:
    """The program format of ``path`` from its extension."""
    suffix = Path(path).suffix.lower()
    if suffix not in EXTENSIONS:
        raise InvalidInputError(
            f"invalid program extension = {suffix!r}: use one of {', '.join(EXTENSIONS)} or --format"
        )
    return EXTENSIONS[suffix]


def parse_file(
    path: str | Path,
    fmt: str | None = None,
    *,
    e_mode: str = "absolute",
    signal: str = "doExtrude",
    output: int = 1,
) -> ParsedProgram:
    """Parse a program file (``fmt``: gcode, rapid, krl, csv, json; default by extension).
    Raises :class:`ParseError` when it cannot be read."""
    path = Path(path)
    fmt = fmt or format_for(path)
    if fmt == "rapid":
        return parse_rapid(path, signal=signal)
    if fmt == "krl":
        return parse_krl(path, output=output)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ParseError(f"cannot read: {exc}", str(path)) from None
    if fmt == "gcode":
        return parse_gcode(text, str(path), e_mode=e_mode)
    if fmt in ("csv", "json"):
        return parse_points(text, str(path), kind=fmt)
    raise InvalidInputError(f"invalid format = {fmt!r}: must be gcode, rapid, krl, csv or json")


def verify_file(
    path: str | Path,
    scene: Scene,
    fmt: str | None = None,
    toolpath: PlanResult | None = None,
    tolerance: float = 1e-3,
    path_tolerance: float = 0.1,
    **parse_options: object,
) -> Report:
    """Parse ``path`` and check it against ``scene`` (and ``toolpath`` when given)."""
    prog = parse_file(path, fmt, **parse_options)  # type: ignore[arg-type]
    if not prog.moves:
        raise ParseError("no checkable moves found", str(path))
    return check_program(prog, scene, toolpath, tolerance=tolerance, path_tolerance=path_tolerance)
