"""An independent G-code reader (Marlin / RepRap dialect) for the verifier.

Understands ``G0``-``G3`` (X Y Z E F, I J or R for arcs, XY plane), ``G90``/``G91``
(absolute / relative XYZ), ``M82``/``M83`` (absolute / relative E), ``G92`` (set
position), ``G20``/``G21`` (inches / mm), ``G28`` (homing: the homed axes become unknown;
a move from or to an unknown X or Y is not checked, an unknown Z is its own layer), ``G4``
(dwell), line numbers ``N..``, checksums ``*..`` and comments ``;`` and ``( )``.
A move extrudes when E increases. ``M`` and ``T`` commands are ignored except the ones
that move the head or change what coordinates mean (:data:`MOVING_M`); those, every
other ``G`` command, ``G2``/``G3`` without ``I``/``J``/``R`` and a line that starts with
an axis word are recorded as unsupported (:meth:`~beadpath.verify.model.ParsedProgram.unsupported`).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

from beadpath.verify.files import read_text
from beadpath.verify.model import ParsedProgram, ParseError, VMove, arc_from_center

__all__ = ["KNOWN_G", "MOVING_M", "parse_gcode", "read_gcode"]

#: The G commands the reader understands.
KNOWN_G = frozenset({0, 1, 2, 3, 4, 20, 21, 28, 90, 91, 92})
#: M commands that move the head or change what coordinates mean (park, filament change,
#: home offsets, bed levelling): recorded as unsupported.
MOVING_M = frozenset({125, 206, 420, 428, 600, 701, 702})

_WORD = re.compile(r"([A-Za-z])\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)?")
_COMMENT = re.compile(r"\([^)]*\)")


def _strip(line: str) -> str:
    if "(" in line:
        line = _COMMENT.sub(" ", line)
    if ";" in line:
        line = line.split(";", 1)[0]
    if "*" in line:
        line = line.split("*", 1)[0]
    return line.strip()


def _words(body: str, file: str, ln: int) -> list[tuple[str, float | None]]:
    """The words of a line's body (letter upper-cased, its number or None); a character
    that is neither a word nor a space between words is a :class:`ParseError`."""
    # the words as finditer finds them; what lies between them must be spaces only
    if _WORD.sub("", body).strip():
        pos_i = 0
        for m in _WORD.finditer(body):
            if body[pos_i : m.start()].strip():
                raise ParseError(f"cannot read {body[pos_i : m.start()].strip()!r} in {body!r}", file, ln)
            pos_i = m.end()
        raise ParseError(f"cannot read {body[pos_i:].strip()!r} in {body!r}", file, ln)
    if body.isascii():  # one upper-casing of the line (a non-ASCII letter may grow)
        return [(letter, float(num) if num else None) for letter, num in _WORD.findall(body.upper())]
    return [(letter.upper(), float(num) if num else None) for letter, num in _WORD.findall(body)]


def parse_gcode(text: str, file: str = "", e_mode: str = "absolute") -> ParsedProgram:
    """Read G-code; ``e_mode`` applies until the program says ``M82``/``M83`` (firmware
    default: absolute)."""
    prog = ParsedProgram(format="gcode")
    pos: dict[str, float | None] = {"X": None, "Y": None, "Z": None}
    e_pos = 0.0
    e_rel = e_mode == "relative"
    xyz_rel = False
    scale = 1.0
    extruded = 0.0
    for ln, raw in enumerate(text.splitlines(), start=1):
        body = _strip(raw)
        if not body:
            continue
        words = _words(body, file, ln)
        if words and words[0][0] == "N":
            words = words[1:]
        if not words:
            continue
        cmd, num = words[0]
        params: dict[str, float | None] = dict(words[1:])
        if cmd == "T":
            continue
        code = -1 if num is None else num
        if cmd == "M":
            if code == 82:
                e_rel = False
            elif code == 83:
                e_rel = True
            elif code in MOVING_M:
                prog.unsupported(file, ln, raw.strip(), f"M{code:g} may move the head or change coordinates")
            continue
        if cmd != "G" or code not in KNOWN_G:
            prog.unsupported(
                file, ln, raw.strip(), f"{cmd}{'' if num is None else f'{num:g}'} is not understood"
            )
            continue
        if code in (2, 3) and not any(k in params for k in ("I", "J", "R")):
            prog.unsupported(file, ln, raw.strip(), f"G{code:g} without I, J or R")
            continue
        if code in (0, 1, 2, 3):
            target: dict[str, float | None] = dict(pos)
            for ax in "XYZ":
                if ax in params:
                    v = params[ax]
                    if v is None:
                        raise ParseError(f"{ax} without a value in {body!r}", file, ln)
                    v *= scale
                    if xyz_rel:
                        cur = pos[ax]
                        target[ax] = None if cur is None else cur + v
                    else:
                        target[ax] = v
            printing = False
            if "E" in params and params["E"] is not None:
                ev = params["E"] * scale
                de = ev if e_rel else ev - e_pos
                e_pos = e_pos + ev if e_rel else ev
                if de > 0:
                    printing = True
                    extruded += de
            arrives = target["X"] is not None and target["Y"] is not None
            if not (arrives and pos["X"] is not None and pos["Y"] is not None):
                prog.skip(file, ln, raw.strip(), printing, arrives=arrives)
                pos = target
                continue
            nan = math.nan
            start = (pos["X"], pos["Y"], nan if pos["Z"] is None else pos["Z"])
            end = (target["X"], target["Y"], nan if target["Z"] is None else target["Z"])
            arc = None
            if code in (2, 3):
                x0, y0 = start[0], start[1]  # type: ignore[index]
                x1, y1 = end[0], end[1]  # type: ignore[index]
                if "R" in params and "I" not in params and "J" not in params:
                    arc = _arc_r(x0, y0, x1, y1, (params["R"] or 0.0) * scale, code == 3, file, ln)
                else:
                    cx = x0 + (params.get("I") or 0.0) * scale
                    cy = y0 + (params.get("J") or 0.0) * scale
                    arc = arc_from_center(x0, y0, x1, y1, cx, cy, ccw=code == 3)
                    r1 = math.hypot(x1 - cx, y1 - cy)
                    if abs(r1 - arc.r) > max(0.05, 1e-3 * arc.r):
                        raise ParseError(
                            f"arc end is {abs(r1 - arc.r):.4g} mm off its circle "
                            f"(radius {arc.r:.4g}) in {body!r}",
                            file,
                            ln,
                        )
            prog.moves.append(VMove(file, ln, raw.strip(), start, end, printing, arc))  # type: ignore[arg-type]
            pos = target
        elif code == 90:
            xyz_rel = False
        elif code == 91:
            xyz_rel = True
        elif code == 20:
            scale = 25.4
        elif code == 21:
            scale = 1.0
        elif code == 92:
            if not params:
                params = {"X": 0.0, "Y": 0.0, "Z": 0.0, "E": 0.0}
            if any(ax in params and pos[ax] is not None for ax in "XYZ"):
                prog.unsupported(file, ln, raw.strip(), "G92 moves the coordinate frame of known axes")
            for ax in "XYZ":
                if ax in params:
                    pos[ax] = (params[ax] or 0.0) * scale
            if "E" in params:
                e_pos = (params["E"] or 0.0) * scale
        elif code == 28:
            prog.skip(file, ln, raw.strip(), False, "homing (G28) to where the machine's switches are")
            axes = [a for a in "XYZ" if a in params] or list("XYZ")
            for a in axes:
                pos[a] = None
    prog.extruded = extruded
    return prog


def read_gcode(path: str | Path, e_mode: str = "absolute") -> ParsedProgram:
    """Read the G-code file ``path`` (see :func:`parse_gcode`)."""
    return parse_gcode(read_text(path), str(path), e_mode=e_mode)


def _arc_r(x0: float, y0: float, x1: float, y1: float, r: float, ccw: bool, file: str, ln: int):
    """Arc by radius: |R| with R < 0 meaning the long way round (more than 180 deg)."""
    d = math.hypot(x1 - x0, y1 - y0)
    if d == 0 or abs(r) < d / 2 - 1e-9:
        raise ParseError(f"arc radius R{r:g} cannot span {d:.4g} mm", file, ln)
    h = math.sqrt(max(r * r - d * d / 4, 0.0))
    mx, my = (x0 + x1) / 2, (y0 + y1) / 2
    ux, uy = -(y1 - y0) / d, (x1 - x0) / d  # left normal of the chord
    # A short ccw arc has its centre on the left of the chord.
    side = 1.0 if (ccw == (r > 0)) else -1.0
    return arc_from_center(x0, y0, x1, y1, mx + side * h * ux, my + side * h * uy, ccw)
