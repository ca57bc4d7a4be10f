"""G-code (Marlin / RepRap) from a :class:`~beadpath.export.program.PrintProgram`.

``G21``, ``G90``, ``M83`` (relative E, default) or ``M82`` + ``G92 E0`` (absolute E); a
comment per layer and per leg; Z written whenever it changes, F whenever the speed does;
E per printing move = bead area x length / feedstock area (x 1 volumetric) with at least
five decimals; ``G0`` for travel; arcs as ``G1`` polylines or ``G2``/``G3`` with I/J.
"""

from __future__ import annotations

import math

from beadpath.export.program import PrintProgram
from beadpath.export.sanitize import comment, template_lines
from beadpath.export.settings import PrintSettings

__all__ = ["gcode_files", "keeps_arcs", "to_gcode"]


def _num(x: float, d: int) -> str:
    s = f"{x:.{d}f}"
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def to_gcode(prog: PrintProgram) -> str:
    """The program as G-code text."""
    s = prog.settings
    g = s.gcode
    dx, de = g.xy_decimals, g.e_decimals
    res = prog.result
    out: list[str] = [
        f"; beadpath G-code, profile {comment(s.name)}",
        f"; scene {comment(res.scene.name or '-')}, planner {comment(res.planner)}, {prog.describe()}",
        f"; {prog.layers} layers x {prog.layer_height:g} mm, bead {s.bead.shape} {prog.bead_width:g} mm "
        f"(area {prog.bead_area:.6g} mm^2)",
        "; feedstock "
        + (
            "volumetric (E in mm^3)"
            if s.feedstock.kind == "volumetric"
            else f"filament {s.feedstock.diameter:g} mm (E in mm)"
        )
        + f", E per mm {prog.e_for(1.0):.6g}",
        *([f"; {comment(prog.note, 400)}"] if prog.note else []),
        "G21 ; millimetres",
        "G90 ; absolute XYZ",
    ]
    if g.e_mode == "relative":
        out.append("M83 ; relative E")
    else:
        out += ["M82 ; absolute E", "G92 E0"]
    ctx = prog.template_context()
    if g.start:
        out += template_lines(g.start, ctx)
    if g.e_mode == "absolute":
        out.append("G92 E0")
    e_total = 0.0
    cur_z: float | None = None
    cur_f: float | None = None
    cur_xy: tuple[str, str] | None = None
    layer: int | None = None
    leg: int | None = None
    kind: str | None = None
    stroke = -1
    print_f = s.print_speed * 60
    travel_f = s.travel_speed * 60
    for m in prog.moves:
        if m.layer != layer:
            layer = m.layer
            leg = kind = None
            out.append(f";LAYER:{layer} Z={prog.layer_z(layer):.{dx}f}")
        if m.kind == "print" and (m.leg != leg or kind != "print" or m.stroke != stroke):
            if m.stroke >= 0:
                out.append(f"; stroke {m.stroke} structure {m.structure} leg {m.leg}")
            else:
                out.append(f"; leg {m.leg}")
        elif m.kind == "travel" and kind != "travel":
            out.append("; travel" if m.start != m.end else "; pump stop")
        leg, kind, stroke = m.leg, m.kind, m.stroke
        words: list[str] = []
        x, y, z = m.end
        if m.kind == "travel":
            words.append("G0")
        elif m.arc is not None:
            words.append("G3" if m.arc.sweep > 0 else "G2")
        else:
            words.append("G1")
        xy = (_num(x, dx), _num(y, dx))
        if not math.isnan(x) and (xy != cur_xy or m.arc is not None or m.start == m.end):
            words += [f"X{xy[0]}", f"Y{xy[1]}"]
            cur_xy = xy
        if cur_z is None or abs(z - cur_z) > 10 ** (-dx) / 2:
            words.append(f"Z{_num(z, dx)}")
            cur_z = z
        if m.arc is not None:
            assert m.start is not None
            words += [f"I{_num(m.arc.cx - m.start[0], dx)}", f"J{_num(m.arc.cy - m.start[1], dx)}"]
        if m.kind == "print":
            e = prog.e_of(m)
            if g.e_mode == "relative":
                words.append(f"E{e:.{de}f}")
            else:
                e_total += e
                words.append(f"E{e_total:.{de}f}")
        f = print_f if m.kind == "print" else travel_f
        if f != cur_f:
            words.append(f"F{_num(f, 1)}")
            cur_f = f
        if len(words) > 1:
            out.append(" ".join(words))
    out.append("; end")
    if g.end:
        out += template_lines(g.end, ctx)
    return "\n".join(out) + "\n"


def gcode_files(prog: PrintProgram, stem: str) -> dict[str, str]:
    """The program as ``{stem}.gcode``."""
    return {f"{stem}.gcode": to_gcode(prog)}


def keeps_arcs(settings: PrintSettings) -> bool:
    """True when ``settings`` write arcs as ``G2``/``G3`` (else as ``G1`` polylines)."""
    return settings.gcode.arcs == "g2g3"
