"""ABB RAPID from a :class:`~beadpath.export.program.PrintProgram`.

A main module declares the ``tooldata``/``wobjdata`` placeholders (``PERS``, to be set on
the controller), ``speeddata`` from the print and travel speeds and ``zonedata`` from the
bead width, and its ``main`` routine calls the part modules in order. Each part module
holds ``MoveL`` (or ``MoveC``) to inline robtargets and stays under the line budget.
Extrusion is switched by ``SetDO`` (the move before a switch ends ``fine``) or by
``TriggL`` with ``TriggIO ... \\Start`` events.
"""

from __future__ import annotations

import math

from beadpath.export.program import Arc, Move, PrintProgram
from beadpath.export.sanitize import RAPID_NAME_LIMIT, comment, identifier
from beadpath.export.settings import PrintSettings

__all__ = ["keeps_arcs", "to_rapid"]


def _n(x: float, d: int) -> str:
    s = f"{x:.{d}f}"
    return "0" if float(s) == 0 else s


def _arc_pieces(arc: Arc, start: tuple[float, float, float], z: float) -> list[tuple[tuple, tuple]]:
    """Split an arc into pieces of at most 90 deg: (via point, end point) each."""
    n = max(1, math.ceil(abs(arc.sweep) / (math.pi / 2) - 1e-12))
    out = []
    for k in range(n):
        mid = arc.point((k + 0.5) / n)
        end = arc.point((k + 1) / n)
        out.append(((mid[0], mid[1], z), (end[0], end[1], z)))
    return out


def to_rapid(prog: PrintProgram, stem: str = "print") -> dict[str, str]:
    """The program as RAPID module texts by file name: ``{stem}.mod`` (main) and
    ``{stem}_1.mod``, ``{stem}_2.mod``, ... (parts)."""
    s = prog.settings
    o = s.rapid
    d = o.decimals
    q = ",".join(f"{v:.6f}".rstrip("0").rstrip(".") or "0" for v in o.quaternion)

    def rt(p: tuple[float, float, float]) -> str:
        x, y, z = p
        return f"[[{_n(x, d)},{_n(y, d)},{_n(z, d)}],[{q}],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]]"

    zr = o.zone_fraction * prog.bead_width
    zone = "fine" if zr == 0 else "zBead"
    tool, wobj, signal = (identifier(v, RAPID_NAME_LIMIT) for v in (o.tool, o.wobj, o.signal))
    tail = f"{tool} \\WObj:={wobj};"
    body: list[str] = []
    state = False  # extruding
    moves = prog.moves
    for i, m in enumerate(moves):
        if m.start is None and math.isnan(m.end[0]):
            continue  # a Z lift from an unknown position: the first MoveL goes to safe height
        want = m.kind == "print"
        nxt: Move | None = moves[i + 1] if i + 1 < len(moves) else None
        z = "fine" if nxt is None or (nxt.kind == "print") != want else zone
        speed = "vPrint" if want else "vTravel"
        if m.arc is not None and o.arcs == "movec" and m.start is not None:
            pieces = _arc_pieces(m.arc, m.start, m.end[2])
        else:
            pieces = [(None, m.end)]
        for k, (via, end) in enumerate(pieces):
            zk = z if k == len(pieces) - 1 else zone
            if o.extrusion == "do":
                if want != state:
                    body.append(f"SetDO {signal}, {int(want)};")
                    state = want
                if via is None:
                    body.append(f"MoveL {rt(end)}, {speed}, {zk}, {tail}")
                else:
                    body.append(f"MoveC {rt(via)}, {rt(end)}, {speed}, {zk}, {tail}")
            else:
                trig = ""
                if want != state:
                    trig = "trOn" if want else "trOff"
                    state = want
                if via is None:
                    instr = (
                        f"TriggL {rt(end)}, {speed}, {trig}, {zk}, {tail}"
                        if trig
                        else (f"MoveL {rt(end)}, {speed}, {zk}, {tail}")
                    )
                else:
                    instr = (
                        f"TriggC {rt(via)}, {rt(end)}, {speed}, {trig}, {zk}, {tail}"
                        if trig
                        else (f"MoveC {rt(via)}, {rt(end)}, {speed}, {zk}, {tail}")
                    )
                body.append(instr)
        if nxt is not None and nxt.layer != m.layer:
            body.append(f"! layer {nxt.layer} z={prog.layer_z(nxt.layer):.3f}")
    if state and o.extrusion == "do":
        body.append(f"SetDO {signal}, 0;")

    per = max(10, o.line_budget - 8)
    chunks = [body[i : i + per] for i in range(0, len(body), per)] or [[]]
    files: dict[str, str] = {}
    module = identifier(o.module, RAPID_NAME_LIMIT - 6)
    names = [f"{module}_{k + 1}" for k in range(len(chunks))]
    for k, (name, chunk) in enumerate(zip(names, chunks, strict=False)):
        lines = [
            f"MODULE {name}",
            f"  ! beadpath print, part {k + 1} of {len(chunks)}",
            f"  PROC {name}()",
            *(f"    {ln}" for ln in chunk),
            "  ENDPROC",
            "ENDMODULE",
        ]
        files[f"{stem}_{k + 1}.mod"] = "\n".join(lines) + "\n"
    tx, ty, tz = o.tool_tcp
    wx, wy, wz = o.wobj_origin
    v_print = f"[{s.print_speed:g},500,5000,1000]"
    v_travel = f"[{s.travel_speed:g},500,5000,1000]"
    res = prog.result
    main = [
        f"MODULE {identifier(o.module, RAPID_NAME_LIMIT)}",
        f"  ! beadpath RAPID, profile {comment(s.name)}; scene {comment(res.scene.name or '-')}, "
        f"planner {comment(res.planner)}",
        f"  ! {prog.layers} layers x {prog.layer_height:g} mm, bead {prog.bead_width:g} mm, "
        f"toolpath {prog.toolpath_length:.3f} mm; coordinates in {wobj} (the workspace frame)",
        *([f"  ! {comment(prog.note, 400)}", f"  ! {comment(prog.describe(), 400)}"] if prog.note else []),
        "  ! tooldata and wobjdata are placeholders: set them to the real tool and site frame",
        f"  PERS tooldata {tool} := [TRUE,[[{tx:g},{ty:g},{tz:g}],[1,0,0,0]],"
        f"[{o.tool_mass:g},[0,0,{tz / 2:g}],[1,0,0,0],0,0,0]];",
        f'  PERS wobjdata {wobj} := [FALSE,TRUE,"",[[{wx:g},{wy:g},{wz:g}],[1,0,0,0]],[[0,0,0],[1,0,0,0]]];',
        f"  CONST speeddata vPrint := {v_print};",
        f"  CONST speeddata vTravel := {v_travel};",
        f"  CONST zonedata zBead := [FALSE,{zr:g},{1.5 * zr:g},{1.5 * zr:g},{0.15 * zr:g},"
        f"{1.5 * zr:g},{0.15 * zr:g}];",
    ]
    if o.extrusion == "triggl":
        main += ["  VAR triggdata trOn;", "  VAR triggdata trOff;"]
    main += ["", "  PROC main()", "    ConfL \\Off;", f"    SetDO {signal}, 0;"]
    if o.extrusion == "triggl":
        main += [
            f"    TriggIO trOn, 0 \\Start \\DOp:={signal}, 1;",
            f"    TriggIO trOff, 0 \\Start \\DOp:={signal}, 0;",
        ]
    main += [f"    {n};" for n in names]
    main += [f"    SetDO {signal}, 0;", "  ENDPROC", "ENDMODULE"]
    return {f"{stem}.mod": "\n".join(main) + "\n", **files}


def keeps_arcs(settings: PrintSettings) -> bool:
    """True when ``settings`` write arcs as ``MoveC`` (else as ``MoveL`` polylines)."""
    return settings.rapid.arcs == "movec"
