"""G-code (Marlin / RepRap) from a :class:`~beadpath.export.program.PrintProgram`.

``G21``, ``G90``, ``M83`` (relative E, default) or ``M82`` + ``G92 E0`` (absolute E); a
comment per layer and per leg; Z written whenever it changes, F whenever the speed does;
E per printing move = bead area x length / feedstock area (x 1 volumetric) with at least
five decimals; ``G0`` for travel; arcs as ``G1`` polylines or ``G2``/``G3`` with I/J.

:func:`to_gcode` writes a whole program: :func:`header_lines`, every move through one
:class:`GcodeMoves` and :func:`footer_lines`; ``beadpath online`` streams the same three
parts a move at a time (:mod:`beadpath.online.stream`), so both speak one dialect.
"""

from __future__ import annotations

import math

import numpy as np

from beadpath.export.program import Move, PrintProgram
from beadpath.export.sanitize import comment, template_lines
from beadpath.export.settings import PrintSettings

__all__ = [
    "GcodeMoves",
    "event_op",
    "footer_lines",
    "gcode_files",
    "header_lines",
    "keeps_arcs",
    "move_text",
    "number",
    "process_line",
    "to_gcode",
]


def number(x: float, d: int) -> str:
    """``x`` with at most ``d`` decimals, trailing zeros dropped (``-0`` is ``0``)."""
    s = f"{x:.{d}f}"
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


_num = number


def header_lines(prog: PrintProgram, what: str | None = None) -> list[str]:
    """The program's opening: comments on the profile, scene, planner, layers, bead and
    feedstock (``what``: the line on what is printed, default :meth:`PrintProgram.describe`),
    units and modes, the start template."""
    s = prog.settings
    g = s.gcode
    res = prog.result
    out: list[str] = [
        f"; beadpath G-code, profile {comment(s.name)}",
        f"; scene {comment(res.scene.name or '-')}, planner {comment(res.planner)}, "
        f"{prog.describe() if what is None else comment(what, 400)}",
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
        *(f"; {comment(n, 400)}" for n in prog.notes),
        # the process applied (beadpath.export.events; a stream of moves has none)
        *([f"; {comment(process_line(s), 400)}"] if process_line(s) and prog.timing is not None else []),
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
    return out


class GcodeMoves:
    """The moves of ``prog`` as G-code lines, one move at a time (:meth:`lines`): it keeps
    what the machine was last told (position, Z, feed, absolute E, layer, leg) so a word
    is written only when it changes."""

    def __init__(self, prog: PrintProgram) -> None:
        s = prog.settings
        self.prog = prog
        self.dx, self.de = s.gcode.xy_decimals, s.gcode.e_decimals
        self.relative = s.gcode.e_mode == "relative"
        self.print_f = s.print_speed * 60
        self.travel_f = s.travel_speed * 60
        #: The absolute E so far (absolute mode).
        self.e_total = 0.0
        self._z: float | None = None
        self._f: float | None = None
        self._xy: tuple[str, str] | None = None
        self._layer: int | None = None
        self._leg: int | None = None
        self._kind: str | None = None
        self._stroke = -1
        proc = s.process
        self.axis = proc.orientation.rotary_axis if prog.headings is not None else ""
        self._a: float | None = None
        self._rate: float | None = None

    def _rotary(self, heading: float) -> list[str]:
        if not self.axis or (self._a is not None and abs(heading - self._a) <= 5e-4):
            return []
        self._a = heading
        return [f"{self.axis}{_num(heading, 3)}"]

    def event_lines(self, events: list) -> list[str]:
        """The lines of the process ``events`` (:class:`~beadpath.export.events.Event`)
        before a move: pump commands, retraction, priming, waits, turns in place
        (:func:`event_op`)."""
        out: list[str] = []
        for e in events:
            op = event_op(e, self.prog.settings, self.axis)
            if op is None:
                continue
            kind, amount, text = op
            if kind == 0:
                out.append(text)
            elif kind == 1:
                if self.relative:
                    word = f"E{amount:.{self.de}f}"
                else:
                    self.e_total += amount
                    word = f"E{self.e_total:.{self.de}f}"
                out.append(f"G1 {word}{text}")
                self._f = None  # the next move says its feed again
            else:
                words = self._rotary(amount)
                if words:
                    out.append(f"G1 {words[0]} ; turn the nozzle in place")
        return out

    def lines(self, m: Move, index: int | None = None) -> list[str]:
        """The lines of move ``m`` (move ``index`` of the program, for its heading and
        speed): a layer or leg comment when it begins one, then the motion (none when it
        tells the machine nothing new)."""
        prog, dx, de = self.prog, self.dx, self.de
        out: list[str] = []
        if m.layer != self._layer:
            self._layer = m.layer
            self._leg = self._kind = None
            out.append(f";LAYER:{m.layer} Z={prog.layer_z(m.layer):.{dx}f}")
        if m.kind == "print" and (m.leg != self._leg or self._kind != "print" or m.stroke != self._stroke):
            if m.stroke >= 0:
                out.append(f"; stroke {m.stroke} structure {m.structure} leg {m.leg}")
            elif m.leg < 0:
                out.append("; purge line")
            else:
                out.append(f"; leg {m.leg}")
        elif m.kind == "travel" and self._kind != "travel":
            out.append("; travel" if m.start != m.end else "; pump stop")
        self._leg, self._kind, self._stroke = m.leg, m.kind, m.stroke
        words: list[str] = []
        x, y, z = m.end
        if m.kind == "travel":
            words.append("G0")
        elif m.arc is not None:
            words.append("G3" if m.arc.sweep > 0 else "G2")
        else:
            words.append("G1")
        xy = (_num(x, dx), _num(y, dx))
        if not math.isnan(x) and (xy != self._xy or m.arc is not None or m.start == m.end):
            words += [f"X{xy[0]}", f"Y{xy[1]}"]
            self._xy = xy
        if self._z is None or abs(z - self._z) > 10 ** (-dx) / 2:
            words.append(f"Z{_num(z, dx)}")
            self._z = z
        if m.arc is not None:
            assert m.start is not None
            words += [f"I{_num(m.arc.cx - m.start[0], dx)}", f"J{_num(m.arc.cy - m.start[1], dx)}"]
        if index is not None and prog.headings is not None:
            words += self._rotary(prog.headings[index])
        if m.kind == "print":
            e = prog.e_of(m)
            if self.relative:
                words.append(f"E{e:.{de}f}")
            else:
                self.e_total += e
                words.append(f"E{self.e_total:.{de}f}")
        f = self.print_f if m.kind == "print" else self.travel_f
        if m.kind == "print" and index is not None and prog.speeds is not None:
            v = prog.speeds[index]
            f = round(v * 60, 1)
            out += self._flow(m, v)
        if f != self._f:
            words.append(f"F{_num(f, 1)}")
            self._f = f
        if len(words) > 1:
            out.append(" ".join(words))
        return out

    def _flow(self, m: Move, v: float) -> list[str]:
        """The pump's rate command for a printing move at ``v`` mm/s (matched flow)."""
        s = self.prog.settings
        cmd = s.process.pump.flow_command
        if not cmd:
            return []
        area = self.prog.areas.get(m.stroke, self.prog.bead_area)
        rate = area * v
        if self._rate is not None and abs(rate - self._rate) <= 0.005 * max(self._rate, 1e-9):
            return []
        self._rate = rate
        return [cmd.format(rate=rate, percent=100 * v / s.print_speed)]


def process_line(s: PrintSettings) -> str:
    """One comment on the process settings in use ('' when none is)."""
    p = s.process
    parts = []
    if p.pump.on_command or p.pump.off_command:
        parts.append(f"pump on {p.pump.lead:g} mm ahead, off {p.pump.lag:g} mm before the end")
    if p.retract.length > 0:
        parts.append(f"retract {p.retract.length:g} mm for travels of {p.retract.min_travel:g} mm or more")
    if p.purge.prime > 0:
        parts.append(f"prime {p.purge.prime:g} s")
    if p.layer_time.min > 0 or p.layer_time.max > 0:
        most = f"{p.layer_time.max:g}" if p.layer_time.max > 0 else "any"
        parts.append(f"layer time {p.layer_time.min:g} to {most} s ({p.layer_time.action})")
    if p.orientation.mode == "tangent":
        axis = f" on axis {p.orientation.rotary_axis}" if p.orientation.rotary_axis else ""
        parts.append(f"nozzle along the tangent{axis}, offset {p.orientation.offset:g} deg")
    if p.pump.flow == "matched":
        parts.append("flow matched")
    return "process: " + "; ".join(parts) if parts else ""


def footer_lines(prog: PrintProgram) -> list[str]:
    """The program's closing: ``; end`` and the end template."""
    out = ["; end"]
    if prog.settings.gcode.end:
        out += template_lines(prog.settings.gcode.end, prog.template_context())
    return out


def event_op(e, settings: PrintSettings, axis: str) -> tuple[int, float, str] | None:
    """A process event (:class:`~beadpath.export.events.Event`) as a G-code writer takes
    it: ``(kind, amount, text)`` with kind 0 a whole line (pump commands from the
    settings, waits), 1 an E move of ``amount`` followed by ``text`` (its feed and
    comment: retraction, priming), 2 a turn in place to ``amount`` deg (with a rotary
    ``axis`` only); ``None`` when it writes nothing."""
    p = settings.process
    if e.kind == "pump_on":
        return 0, 0.0, f"{p.pump.on_command} ; pump on ({e.amount:.4g} mm ahead of the bead)"
    if e.kind == "pump_off":
        return 0, 0.0, f"{p.pump.off_command} ; pump off ({e.amount:.4g} mm before the bead's end)"
    if e.kind in ("retract", "unretract", "prime"):
        amount = -e.amount if e.kind == "retract" else e.amount
        feed = abs(amount) / e.seconds * 60 if e.kind == "prime" else p.retract.speed * 60
        what = f"prime {e.seconds:g} s" if e.kind == "prime" else e.kind
        return 1, amount, f" F{_num(feed, 1)} ; {what}"
    if e.kind == "wait":
        return 0, 0.0, f"G4 P{round(e.seconds * 1000)} ; wait {e.seconds:.1f} s: layer_time.min"
    if e.kind == "turn" and axis:
        return 2, e.heading, ""
    return None


def _event_ops(prog: PrintProgram, axis: str) -> list[tuple[int, int, float, str]]:
    """``prog``'s events for the core's writer: ``(before move, kind, amount, text)``
    (:func:`event_op`), in the order they are written."""
    ops: list[tuple[int, int, float, str]] = []
    for i, events in sorted(prog.events.items()):
        for e in events:
            op = event_op(e, prog.settings, axis)
            if op is not None:
                ops.append((i, *op))
    return ops


def _layers(table: np.ndarray) -> list[int]:
    """The layers of a packed move table, ascending, each once (``np.unique``'s answer
    without its import of ``numpy.ma``)."""
    s = np.sort(table[:, 14])
    return [int(k) for k in s[np.concatenate(([True], s[1:] != s[:-1]))]] if len(s) else []


def move_text(prog: PrintProgram) -> str | None:
    """Every move and event line of ``prog`` (each ending in a newline), written by the
    core (:func:`beadpath._core.gcode_lines`) exactly as :class:`GcodeMoves` writes
    them; ``None`` when the program needs a pump rate command per move (matched flow
    with ``pump.flow_command``: a settings template only Python renders)."""
    from beadpath import _core
    from beadpath.export.table import program_table

    s = prog.settings
    if prog.speeds is not None and s.process.pump.flow_command:
        return None
    table = program_table(prog)
    axis = s.process.orientation.rotary_axis if prog.headings is not None else ""
    layers = _layers(table)
    return _core.gcode_lines(
        table,
        s.gcode.xy_decimals,
        s.gcode.e_decimals,
        s.gcode.e_mode == "relative",
        s.print_speed * 60,
        s.travel_speed * 60,
        axis,
        prog.bead_area,
        prog.feed_area,
        {int(k): float(v) for k, v in prog.areas.items()},
        {k: float(prog.layer_z(k)) for k in layers},
        _event_ops(prog, axis),
        list(prog.headings) if prog.headings is not None and axis else [],
        list(prog.speeds) if prog.speeds is not None else [],
    )


def to_gcode(prog: PrintProgram) -> str:
    """The program as G-code text (its moves written by the core, :func:`move_text`;
    by :class:`GcodeMoves` when they need Python)."""
    body = move_text(prog)
    if body is not None:
        return "\n".join(header_lines(prog)) + "\n" + body + "\n".join(footer_lines(prog)) + "\n"
    out = header_lines(prog)
    moves = GcodeMoves(prog)
    for i, m in enumerate(prog.moves):
        if i in prog.events:
            out += moves.event_lines(prog.events[i])
        out += moves.lines(m, i)
    if len(prog.moves) in prog.events:
        out += moves.event_lines(prog.events[len(prog.moves)])
    out += footer_lines(prog)
    return "\n".join(out) + "\n"


def gcode_files(prog: PrintProgram, stem: str) -> dict[str, str]:
    """The program as ``{stem}.gcode``."""
    return {f"{stem}.gcode": to_gcode(prog)}


def keeps_arcs(settings: PrintSettings) -> bool:
    """True when ``settings`` write arcs as ``G2``/``G3`` (else as ``G1`` polylines)."""
    return settings.gcode.arcs == "g2g3"
