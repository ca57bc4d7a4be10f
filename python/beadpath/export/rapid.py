"""ABB RAPID from a :class:`~beadpath.export.program.PrintProgram`.

A main module (``MODULE BeadpathPrint``) names in its header what the program needs
(tool and work object, the extrusion output, the start pose), declares the
``tooldata``/``wobjdata`` placeholders (``PERS``, to be set on the controller), the start
pose (``CONST jointtarget``), ``speeddata`` from the print and travel speeds and
``zonedata`` from the bead width; its ``main`` routine moves to the start pose with
``MoveAbsJ`` and calls one procedure per layer (``print_layer_1``, ...). Program modules
(``BeadpathPrint_1``, ...) hold those procedures, ``MoveL`` (or ``MoveC``) to inline
robtargets, each module under the line budget; no module shares a name with a procedure.
Extrusion is switched by ``SetDO`` (the move before a switch ends ``fine``) or by
``TriggL`` with ``TriggIO``/``TriggEquip ... \\Start`` events (the pump's lead and lag as
its equipment lag). Before a layer wait the bead's last move ends ``fine`` with the pump
stopped its lag ahead (``trStop``); a bead that goes on after the wait restarts the pump
and waits its lead first. With ``process.pump.flow: matched`` the pump rate is the analog
output ``rapid.flow_signal``: ``TriggSpeed`` (on every printing ``TriggL``) keeps it
proportional to the actual TCP speed, or, under ``SetDO``, ``SetAO`` sets it per move
from the motion profile.
"""

from __future__ import annotations

import math

from beadpath import _core
from beadpath.export.program import Arc, PrintProgram
from beadpath.export.robot_events import RobotEventWriter, walk_events
from beadpath.export.sanitize import RAPID_NAME_LIMIT, comment, identifier
from beadpath.export.settings import PrintSettings
from beadpath.export.table import move_table

__all__ = ["LAYER_PROC", "OWN_NAMES", "keeps_arcs", "to_rapid", "turned"]


def _n(x: float, d: int) -> str:
    s = f"{x:.{d}f}"
    return "0" if float(s) == 0 else s


def turned(q: tuple[float, float, float, float], heading: float) -> tuple[float, float, float, float]:
    """The orientation ``q`` (q1 scalar) turned by ``heading`` deg about the work object's z."""
    h = math.radians(heading) / 2
    w1, z1 = math.cos(h), math.sin(h)
    w2, x2, y2, z2 = q
    # (w1 + z1 k) * q, the Hamilton product
    return (w1 * w2 - z1 * z2, w1 * x2 - z1 * y2, w1 * y2 + z1 * x2, w1 * z2 + z1 * w2)


def _quaternion_text(q: tuple[float, float, float, float]) -> str:
    """``q`` with at most 6 decimals, trailing zeros dropped (``-0`` as ``0``)."""
    out = []
    for v in q:
        t = f"{v:.6f}".rstrip("0").rstrip(".")
        out.append("0" if t in ("", "-0") or float(t) == 0 else t)
    return ",".join(out)


def _arc_pieces(arc: Arc, start: tuple[float, float, float], z: float) -> list[tuple[tuple, tuple]]:
    """Split an arc into pieces of at most 90 deg: (via point, end point) each."""
    n = max(1, math.ceil(abs(arc.sweep) / (math.pi / 2) - 1e-12))
    out = []
    for k in range(n):
        mid = arc.point((k + 0.5) / n)
        end = arc.point((k + 1) / n)
        out.append(((mid[0], mid[1], z), (end[0], end[1], z)))
    return out


def _motion_line(via: str | None, end: str, speed: str, zone: str, trigs: list[str], tail: str) -> str:
    """``MoveL``/``MoveC`` to the robtarget texts, or ``TriggL``/``TriggC`` with the
    triggers ``trigs`` (the first, then ``\\T2:=``, ``\\T3:=``, ...)."""
    if not trigs:
        if via:
            return f"MoveC {via}, {end}, {speed}, {zone}, {tail}"
        return f"MoveL {end}, {speed}, {zone}, {tail}"
    t = trigs[0] + "".join(f" \\T{k + 2}:={n}" for k, n in enumerate(trigs[1:]))
    if via:
        return f"TriggC {via}, {end}, {speed}, {t}, {zone}, {tail}"
    return f"TriggL {end}, {speed}, {t}, {zone}, {tail}"


#: Prefix of the per-layer procedures (``print_layer_3``, or ``print_layer_3_2`` for the
#: second part of a layer longer than the line budget).
LAYER_PROC = "print_layer"

#: Names the program declares itself (data and routines of the main module); the user's
#: names (:class:`~beadpath.export.settings.RapidOptions`) must differ from them.
OWN_NAMES: tuple[str, ...] = (
    "main", "vPrint", "vTravel", "zBead", "trOn", "trOff", "trStop", "trFlow", "trFlowOff",
)  # fmt: skip


def _procs(layers: dict[int, list[str]], per: int) -> list[tuple[str, int, list[str]]]:
    """The per-layer procedures: (name, layer, lines), a layer cut into parts of at most
    ``per`` lines (``print_layer_K`` or ``print_layer_K_P``, layers from 1)."""
    out = []
    for layer, lines in layers.items():
        chunks = [lines[i : i + per] for i in range(0, len(lines), per)] or [[]]
        for k, chunk in enumerate(chunks):
            name = f"{LAYER_PROC}_{layer + 1}" + (f"_{k + 1}" if len(chunks) > 1 else "")
            out.append((name, layer, chunk))
    return out


def to_rapid(prog: PrintProgram, stem: str = "print") -> dict[str, str]:
    """The program as RAPID module texts by file name: ``{stem}.mod`` (the main module:
    data, ``PROC main()`` with the joint move to the start pose, calling one procedure per
    layer) and ``{stem}_1.mod``, ``{stem}_2.mod``, ... (program modules of per-layer
    procedures, each under the line budget). Module names (``rapid.module``,
    ``rapid.module_N``) differ from every procedure name."""
    s = prog.settings
    o = s.rapid
    d = o.decimals
    pump = s.process.pump
    if (pump.lead > 0 or pump.lag > 0) and o.extrusion == "do":
        prog.notes.append(
            f"the pump's lead ({pump.lead:g} mm) and lag ({pump.lag:g} mm) need rapid.extrusion: triggl "
            "(TriggEquip switches ahead of the path); SetDO switches at the beads' ends"
        )
    fixed = _quaternion_text(o.quaternion)
    heading: list[float | None] = [None]

    def rt(p: tuple[float, float, float]) -> str:
        x, y, z = p
        q = fixed if heading[0] is None else _quaternion_text(turned(o.quaternion, heading[0]))
        return f"[[{_n(x, d)},{_n(y, d)},{_n(z, d)}],[{q}],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]]"

    zr = o.zone_fraction * prog.bead_width
    zone = "fine" if zr == 0 else "zBead"
    tool, wobj, signal, start = (identifier(v, RAPID_NAME_LIMIT) for v in (o.tool, o.wobj, o.signal, o.start))
    flow = identifier(o.flow_signal, RAPID_NAME_LIMIT)
    matched = pump.flow == "matched"
    triggl = o.extrusion == "triggl"
    lead_s, lag_s = pump.lead / s.travel_speed, pump.lag / s.print_speed
    tail = f"{tool} \\WObj:={wobj};"
    layers: dict[int, list[str]] = {}
    state = False  # extruding
    moves = prog.moves
    body: list[str] = []
    last_end: list[tuple[float, float, float] | None] = [None]
    # the last motion written: its list, its index there and its parts (targets as text),
    # so that a stop before a wait can be put on it
    last_motion: list[tuple[list[str], int, str | None, str, str, str, list[str]] | None] = [None]
    ao: list[str | None] = [None]  # the flow output's value as last set (extrusion: do)

    def motion(out: list[str], via: str | None, end: str, speed: str, zk: str, trigs: list[str]) -> None:
        last_motion[0] = (out, len(out), via, end, speed, zk, trigs)
        out.append(_motion_line(via, end, speed, zk, trigs, tail))

    def set_ao(out: list[str], value: str) -> None:
        if matched and value != ao[0]:
            out.append(f"SetAO {flow}, {value};")
            ao[0] = value

    class Events(RobotEventWriter):
        """RAPID's statements at events (into ``out``, the layer's procedure)."""

        def __init__(self, out: list[str]) -> None:
            self.out = out

        def stop_before_wait(self) -> None:
            lm = last_motion[0]
            if triggl and lm is not None:  # trStop on the bead's last move, which ends fine
                out, k, via, end, speed, _, trigs = lm
                extra = ["trStop", *(["trFlowOff"] if matched else [])]
                out[k] = _motion_line(via, end, speed, "fine", [*trigs, *extra], tail)
            else:  # SetDO: the bead's move ends fine; the output goes off there
                self.out.append(f"SetDO {signal}, 0;")
                set_ao(self.out, "0")

        def wait(self, seconds: float) -> None:
            self.out.append(f"WaitTime \\InPos, {seconds:.2f}; ! layer_time.min: the layer below sets")

        def restart_after_wait(self) -> None:
            self.out.append(f"SetDO {signal}, 1;")
            if pump.lead > 0:
                self.out.append(
                    f"WaitTime \\InPos, {lead_s:.2f}; ! the pump's lead: material arrives as the "
                    "nozzle moves on"
                )

        def prime(self, seconds: float) -> None:
            self.out.append(f"SetDO {signal}, 1;")
            self.out.append(f"WaitTime \\InPos, {seconds:.2f}; ! prime: the pump runs before the first bead")

        def turn(self, to: float) -> None:
            if last_end[0] is not None:
                heading[0] = to
                motion(self.out, None, rt(last_end[0]), "vTravel", "fine", [])
                self.out[-1] += " ! turn the nozzle in place"

    table = move_table(prog.moves)  # the packed rows: no move objects needed
    # every move's robtargets, written in the core, one a line: its end, or an arc's
    # pieces as via, end, ... (MoveC); counts[i] of them for move i
    headings = list(prog.headings or ())
    text, counts = _core.rapid_targets(table, d, tuple(o.quaternion), headings, o.arcs == "movec")
    flat = text.split("\n")
    prints = table[:, 0].tolist()
    ends = table[:, 5:8].tolist()
    layer_of = table[:, 14].tolist()
    last = len(prints) - 1
    at = 0
    for i, count in enumerate(counts):
        if not count:
            continue  # a Z lift from an unknown position: the first MoveL goes to safe height
        texts = flat[at : at + count]
        at += count
        layer = int(layer_of[i])
        body = layers.setdefault(layer, [])
        if not body:
            body.append(f"! layer {layer + 1} of {prog.layers} (index {layer}), z={prog.layer_z(layer):.3f}")
        want = prints[i] == 1.0
        if i in prog.events:
            state = walk_events(prog.events[i], Events(body), state, want)
        if prog.headings is not None:
            heading[0] = prog.headings[i]
        last_end[0] = tuple(ends[i])
        z = "fine" if i == last or (prints[i + 1] == 1.0) != want else zone
        speed = "vPrint" if want else "vTravel"
        pieces = len(texts) // 2 if len(texts) > 1 else 1
        for k in range(pieces):
            zk = z if k == pieces - 1 else zone
            via_text, target = (texts[2 * k], texts[2 * k + 1]) if len(texts) > 1 else (None, texts[0])
            if not triggl:
                if want != state:
                    body.append(f"SetDO {signal}, {int(want)};")
                    state = want
                if want and prog.speeds is not None:
                    set_ao(body, f"{o.flow_at_print * prog.speeds[i] / s.print_speed:.2f}")
                elif ao[0] is not None:
                    set_ao(body, "0")
                motion(body, via_text, target, speed, zk, [])
            else:
                trigs: list[str] = []
                if want != state:
                    trigs.append("trOn" if want else "trOff")
                    if matched and not want:
                        trigs.append("trFlowOff")
                    state = want
                if matched and want:
                    trigs.append("trFlow")  # TriggSpeed acts on the moves that carry it
                motion(body, via_text, target, speed, zk, trigs)
    if len(moves) in prog.events:
        state = walk_events(prog.events[len(moves)], Events(body), state, False)
    if state and not triggl:
        body.append(f"SetDO {signal}, 0;")
        set_ao(body, "0")

    per = max(10, o.line_budget - 8)
    procs = _procs(layers, per) or [(f"{LAYER_PROC}_1", 0, [])]
    module = identifier(o.module, RAPID_NAME_LIMIT - 6)
    groups: list[list[tuple[str, int, list[str]]]] = [[]]
    size = 0
    for proc in procs:
        if groups[-1] and size + len(proc[2]) + 3 > o.line_budget:
            groups.append([])
            size = 0
        groups[-1].append(proc)
        size += len(proc[2]) + 3
    files: dict[str, str] = {}
    for k, group in enumerate(groups):
        name = f"{module}_{k + 1}"
        first, last = group[0][1] + 1, group[-1][1] + 1
        lines = [
            f"MODULE {name}",
            f"  ! beadpath print, part {k + 1} of {len(groups)}: layers {first} to {last}",
        ]
        for pname, _, chunk in group:
            lines += [f"  PROC {pname}()", *(f"    {ln}" for ln in chunk), "  ENDPROC"]
        lines.append("ENDMODULE")
        files[f"{stem}_{k + 1}.mod"] = "\n".join(lines) + "\n"
    tx, ty, tz = o.tool_tcp
    wx, wy, wz = o.wobj_origin
    joints = ",".join(f"{a:g}" for a in o.start_joints)
    v_print = f"[{s.print_speed:g},500,5000,1000]"
    v_travel = f"[{s.travel_speed:g},500,5000,1000]"
    res = prog.result
    main_name = identifier(o.module, RAPID_NAME_LIMIT)
    main = [
        f"MODULE {main_name}",
        f"  ! beadpath RAPID, profile {comment(s.name)}; scene {comment(res.scene.name or '-')}, "
        f"planner {comment(res.planner)}",
        f"  ! {prog.layers} layers x {prog.layer_height:g} mm, bead {prog.bead_width:g} mm, "
        f"toolpath {prog.toolpath_length:.3f} mm; coordinates in {wobj} (the workspace frame)",
        *([f"  ! {comment(prog.note, 400)}", f"  ! {comment(prog.describe(), 400)}"] if prog.note else []),
        *(f"  ! {comment(n, 400)}" for n in prog.notes),
        "  ! The program needs:",
        f"  !   tooldata {tool} and wobjdata {wobj}: placeholders below, set them to the real tool "
        "and site frame",
        f"  !   digital output {signal}: extrusion on (1) / off (0), defined in the I/O configuration",
        *(
            [
                f"  !   analog output {flow}: the pump rate, {o.flow_at_print:g} at print speed "
                f"({s.print_speed:g} mm/s), proportional to the speed"
                + (" (TriggSpeed)" if triggl else " (SetAO per move from the motion profile)")
            ]
            if matched
            else []
        ),
        f"  !   jointtarget {start}: the safe start pose [{joints}] deg, reached by MoveAbsJ first; "
        "check it for your cell",
        f"  !   the modules {', '.join([f'{stem}.mod', *files])} loaded into the task",
        f"  PERS tooldata {tool} := [TRUE,[[{tx:g},{ty:g},{tz:g}],[1,0,0,0]],"
        f"[{o.tool_mass:g},[0,0,{tz / 2:g}],[1,0,0,0],0,0,0]];",
        f'  PERS wobjdata {wobj} := [FALSE,TRUE,"",[[{wx:g},{wy:g},{wz:g}],[1,0,0,0]],[[0,0,0],[1,0,0,0]]];',
        f"  CONST jointtarget {start} := [[{joints}],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];",
        f"  CONST speeddata vPrint := {v_print};",
        f"  CONST speeddata vTravel := {v_travel};",
        f"  CONST zonedata zBead := [FALSE,{zr:g},{1.5 * zr:g},{1.5 * zr:g},{0.15 * zr:g},"
        f"{1.5 * zr:g},{0.15 * zr:g}];",
    ]
    if triggl:
        main += [f"  VAR triggdata {t};" for t in ("trOn", "trOff", "trStop")]
        if matched:
            main += ["  VAR triggdata trFlow;", "  VAR triggdata trFlowOff;"]
    main += ["", "  PROC main()", "    ConfL \\Off;", f"    SetDO {signal}, 0;"]
    if matched:
        main.append(f"    SetAO {flow}, 0;")
    if triggl and (pump.lead > 0 or pump.lag > 0):
        # the bead starts (ends) at the move's start; the pump is told its dead time ahead
        main += [
            f"    TriggEquip trOn, 0 \\Start, {lead_s:.3f} \\DOp:={signal}, 1; ! lead {pump.lead:g} mm",
            f"    TriggEquip trOff, 0 \\Start, {lag_s:.3f} \\DOp:={signal}, 0; ! lag {pump.lag:g} mm",
            f"    TriggEquip trStop, 0, {lag_s:.3f} \\DOp:={signal}, 0; ! at a move's end, before a wait",
        ]
    elif triggl:
        main += [
            f"    TriggIO trOn, 0 \\Start \\DOp:={signal}, 1;",
            f"    TriggIO trOff, 0 \\Start \\DOp:={signal}, 0;",
            f"    TriggIO trStop, 0 \\DOp:={signal}, 0; ! at a move's end, before a wait",
        ]
    if triggl and matched:
        # the output follows the actual TCP speed: flow_at_print at print_speed
        main += [
            f"    TriggSpeed trFlow, 0 \\Start, {lag_s:.3f}, {flow}, {o.flow_at_print / s.print_speed:.6g}; "
            f"! {o.flow_at_print:g} at {s.print_speed:g} mm/s",
            f"    TriggSpeed trFlowOff, 0 \\Start, {lag_s:.3f}, {flow}, 0;",
        ]
    main.append(f"    MoveAbsJ {start}, vTravel, fine, {tail}")
    main += [f"    {name};" for name, _, _ in procs]
    main += [f"    SetDO {signal}, 0;", "  ENDPROC", "ENDMODULE"]
    return {f"{stem}.mod": "\n".join(main) + "\n", **files}


def keeps_arcs(settings: PrintSettings) -> bool:
    """True when ``settings`` write arcs as ``MoveC`` (else as ``MoveL`` polylines)."""
    return settings.rapid.arcs == "movec"
