"""KUKA KRL from a :class:`~beadpath.export.program.PrintProgram`.

``NAME.src`` holds the main program (``DEF NAME( )`` ... ``END``: a header naming what it
needs, ``$BASE``, ``$TOOL``, ``$APO.CDIS`` from the bead width, a ``PTP`` to the safe start
pose ``BP_HOME``, a ``PTP`` to the approach point ``BP_START`` at safe height) and local
sub-programs of at most ``line_budget`` motion lines each, called in order; motion is
``LIN {X, Y, Z, A, B, C} C_DIS`` (or ``CIRC``) with ``$VEL.CP`` in m/s. Extrusion is
``$OUT[n]`` switched by ``TRIGGER WHEN DISTANCE=0`` so the advance run (and the
approximation) is not stopped; before a layer wait the bead's last motion carries a
``TRIGGER WHEN DISTANCE=1`` that stops the pump its lag ahead of the end, and a bead that
goes on after the wait restarts the pump and waits its lead first. With
``process.pump.flow: matched`` the pump rate is ``$ANOUT[flow_output]`` (the signal
``BP_FLOW``), kept proportional to the actual path speed by KRL's cyclic analog output,
``ANOUT ON BP_FLOW = BP_FLOW_K * $VEL_ACT DELAY=-lag MINIMUM=0.0 MAXIMUM=1.0`` (stopped by
``ANOUT OFF BP_FLOW``). ``NAME.dat`` (``DEFDAT NAME`` ... ``ENDDAT``) declares
every position and value the ``.src`` uses: the start pose (``E6AXIS``), the approach
point (``E6POS``), layers, speeds, ``BP_CDIS`` and ``BP_FLOW_K``.
"""

from __future__ import annotations

import math
import re

from beadpath import _core
from beadpath.errors import InvalidInputError
from beadpath.export.program import PrintProgram
from beadpath.export.robot_events import RobotEventWriter, walk_events
from beadpath.export.sanitize import KRL_NAME_LIMIT, comment, identifier
from beadpath.export.settings import PrintSettings
from beadpath.export.table import move_table

__all__ = ["keeps_arcs", "to_krl"]


def to_krl(prog: PrintProgram, stem: str | None = None) -> dict[str, str]:
    """The program as ``{stem}.src`` and ``{stem}.dat`` texts (stem: ``krl.name``)."""
    s = prog.settings
    o = s.krl
    name = identifier(stem or o.name, KRL_NAME_LIMIT)
    d = o.decimals
    a, b, c = o.orientation
    home = identifier(o.start, KRL_NAME_LIMIT)
    if home.lower() == name.lower() or re.fullmatch(re.escape(name.lower()) + r"_p\d+", home.lower()):
        raise InvalidInputError.of(
            "krl.start",
            repr(o.start),
            f"is the name of the program {name} or of a sub-program; choose another",
        )

    heading: list[float | None] = [None]

    def frame(p: tuple[float, float, float], full: bool = True) -> str:
        x, y, z = (f"{v:.{d}f}" for v in p)
        if not full:
            return f"{{X {x},Y {y},Z {z}}}"
        # the controller reads A in (-180, 180] and turns the shorter way
        ang = f"{a:g}" if heading[0] is None else f"{(a + heading[0] + 180) % 360 - 180:.3f}"
        return f"{{X {x},Y {y},Z {z},A {ang},B {b:g},C {c:g}}}"

    pump = s.process.pump
    matched = pump.flow == "matched"
    # the bead starts (ends) at the motion's start point; the pump is switched its dead time ahead
    delay = {True: round(1000 * pump.lead / s.travel_speed), False: round(1000 * pump.lag / s.print_speed)}
    body: list[str] = []
    state = False
    vel: str | None = None
    approach: tuple[float, float, float] | None = None
    last: tuple[float, float, float] | None = None
    last_motion: list[int | None] = [None]  # index in body of the last motion statement

    class Events(RobotEventWriter):
        """KRL's statements at events (into ``body``)."""

        def stop_before_wait(self) -> None:
            # its lag ahead of the end of the bead's last motion (WAIT SEC stops the advance
            # run, so that motion ends exactly)
            k = last_motion[0]
            if k is None:
                body.append(f"$OUT[{o.output}] = FALSE")
            else:
                body.insert(k, f"TRIGGER WHEN DISTANCE=1 DELAY={-delay[False]} DO $OUT[{o.output}]=FALSE")
                last_motion[0] = k + 1

        def wait(self, seconds: float) -> None:
            body.append(f"WAIT SEC {seconds:.2f} ; layer_time.min: the layer below sets")

        def restart_after_wait(self) -> None:
            body.append(f"$OUT[{o.output}] = TRUE")
            if pump.lead > 0:
                body.append(
                    f"WAIT SEC {delay[True] / 1000:.2f} ; the pump's lead: material arrives as the "
                    "nozzle moves on"
                )

        def prime(self, seconds: float) -> None:
            body.extend([f"$OUT[{o.output}] = TRUE", f"WAIT SEC {seconds:.2f} ; prime: the pump runs first"])

        def turn(self, to: float) -> None:
            if last is not None:
                heading[0] = to
                last_motion[0] = len(body)
                body.append(f"LIN {frame(last)} C_DIS ; turn the nozzle in place")

    events = Events()

    table = move_table(prog.moves)  # the packed rows: no move objects needed
    # every motion line of the moves with a start, written in the core, one a line: LIN
    # to the end, or an arc's CIRC pieces; counts[i] of them for move i
    headings = list(prog.headings or ())
    text, counts = _core.krl_motions(table, d, a, f"{a:g}", f"B {b:g},C {c:g}", headings, o.arcs == "circ")
    flat = text.split("\n")
    prints = table[:, 0].tolist()
    ends = table[:, 5:8].tolist()
    at = 0
    for i, count in enumerate(counts):
        if not count:  # no start
            if not math.isnan(ends[i][0]):
                approach = tuple(ends[i])
            continue
        want = prints[i] == 1.0
        if i in prog.events:
            state = walk_events(prog.events[i], events, state, want)
        if prog.headings is not None:
            heading[0] = prog.headings[i]
        last = tuple(ends[i])
        v = "BP_VEL_PRINT" if want else "BP_VEL_TRAVEL"
        if v != vel:
            body.append(f"$VEL.CP = {v}")
            vel = v
        if want != state:
            ms = -delay[want]
            body.append(
                f"TRIGGER WHEN DISTANCE=0 DELAY={ms} DO $OUT[{o.output}]={'TRUE' if want else 'FALSE'}"
            )
            state = want
        body.extend(flat[at : at + count])
        at += count
        last_motion[0] = len(body) - 1
    if len(prog.moves) in prog.events:
        state = walk_events(prog.events[len(prog.moves)], events, state, False)
    per = max(10, o.line_budget)
    chunks = [body[i : i + per] for i in range(0, len(body), per)] or [[]]
    subs = [f"{name[: KRL_NAME_LIMIT - len(str(k + 1)) - 2]}_p{k + 1}" for k in range(len(chunks))]
    res = prog.result
    axes = ",".join(f"A{i + 1} {v:g}" for i, v in enumerate(o.start_axes)) + ",E1 0,E2 0,E3 0,E4 0,E5 0,E6 0"
    src = [
        "&ACCESS RVP",
        "&REL 1",
        f"DEF {name}( )",
        *([f"SIGNAL BP_FLOW $ANOUT[{o.flow_output}]"] if matched else []),
        f"; beadpath KRL, profile {comment(s.name)}; scene {comment(res.scene.name or '-')}, "
        f"planner {comment(res.planner)}",
        f"; {prog.layers} layers x {prog.layer_height:g} mm, bead {prog.bead_width:g} mm, "
        f"toolpath {prog.toolpath_length:.3f} mm; coordinates in BASE_DATA[{o.base}] (the workspace frame)",
        *([f"; {comment(prog.note, 400)}", f"; {comment(prog.describe(), 400)}"] if prog.note else []),
        *(f"; {comment(n, 400)}" for n in prog.notes),
        "; The program needs:",
        f";   TOOL_DATA[{o.tool}] (the nozzle) and BASE_DATA[{o.base}] (the workspace frame) measured",
        f";   $OUT[{o.output}]: extrusion on (TRUE) / off (FALSE), wired to the pump or extruder",
        *(
            [
                f";   $ANOUT[{o.flow_output}] (BP_FLOW): the pump rate, {o.flow_at_print:g} of its range at "
                f"print speed ({s.print_speed:g} mm/s), proportional to $VEL_ACT"
            ]
            if matched
            else []
        ),
        f";   {home}: the safe start pose (axes, deg; in {name}.dat), reached by PTP first; "
        "check it for your cell",
        f";   {name}.dat beside this file",
        ";FOLD INI",
        "  BAS (#INITMOV,0 )",
        ";ENDFOLD (INI)",
        f"$BASE = BASE_DATA[{o.base}]",
        f"$TOOL = TOOL_DATA[{o.tool}]",
        "$ADVANCE = 3",
        "$APO.CDIS = BP_CDIS",
        f"$OUT[{o.output}] = FALSE",
        "$VEL.CP = BP_VEL_TRAVEL",
        f"PTP {home} ; the safe start pose",
    ]
    if matched:
        # KRL's cyclic analog output, ANOUT ON signal = factor * control element, the optional
        # DELAY (s; negative: ahead), MINIMUM and MAXIMUM (of -1.0 to 1.0) after it; a variable
        # in it must be declared in a data list (BP_FLOW_K, in NAME.dat). The rate follows the
        # actual path speed ($VEL_ACT, m/s), its lag ahead (at most 0.2 s); the pump itself
        # is switched by $OUT
        ahead = min(delay[False] / 1000, 0.2)
        src.append(
            f"ANOUT ON BP_FLOW = BP_FLOW_K * $VEL_ACT{f' DELAY={-ahead:.3f}' if ahead > 0 else ''}"
            " MINIMUM=0.0 MAXIMUM=1.0 ; the pump rate follows the speed"
        )
    if approach is not None:
        src.append("PTP BP_START ; approach at safe height")
    src += [f"{sub}( )" for sub in subs]
    src += [f"$OUT[{o.output}] = FALSE", *(["ANOUT OFF BP_FLOW"] if matched else []), "END", ""]
    for sub, chunk in zip(subs, chunks, strict=False):
        src += [f"DEF {sub}( )", *chunk, "END", ""]
    dat = [
        "&ACCESS RVP",
        "&REL 1",
        f"DEFDAT {name}",
        "; beadpath print values",
        f"DECL INT BP_LAYERS={prog.layers}",
        f"DECL REAL BP_LAYER_HEIGHT={prog.layer_height:.4f}",
        f"DECL REAL BP_BEAD_WIDTH={prog.bead_width:.4f}",
        f"DECL REAL BP_VEL_PRINT={s.print_speed / 1000:.5f} ; m/s",
        f"DECL REAL BP_VEL_TRAVEL={s.travel_speed / 1000:.5f} ; m/s",
        f"DECL REAL BP_CDIS={o.cdis_fraction * prog.bead_width:.3f} ; mm",
        *(
            [
                f"DECL REAL BP_FLOW_K={o.flow_at_print / (s.print_speed / 1000):.5g} ; BP_FLOW per m/s of "
                f"$VEL_ACT: {o.flow_at_print:g} at print speed"
            ]
            if matched
            else []
        ),
        f"DECL E6AXIS {home}={{{axes}}} ; the safe start pose (deg)",
        *(
            [
                f"DECL E6POS BP_START={frame(approach)[:-1]},E1 0,E2 0,E3 0,E4 0,E5 0,E6 0}}"
                " ; approach at safe height"
            ]
            if approach is not None
            else []
        ),
        "ENDDAT",
    ]
    return {f"{name}.src": "\n".join(src), f"{name}.dat": "\n".join(dat) + "\n"}


def keeps_arcs(settings: PrintSettings) -> bool:
    """True when ``settings`` write arcs as ``CIRC`` (else as ``LIN`` polylines)."""
    return settings.krl.arcs == "circ"
