"""The process settings applied to a program: events between moves, the nozzle's
heading and each printing move's speed (issue 18, parts 2 and 3).

:func:`apply_process` takes a :class:`~beadpath.export.program.PrintProgram` as built
from the toolpath and adds, per :class:`~beadpath.export.process.Process`:

- **pump events** (G-code with ``pump.on_command`` / ``pump.off_command``): the pump switched on
  ``lead`` mm of travel before each bead and off ``lag`` mm before its end, the move
  there split in two so the command falls exactly at that distance;
- **retraction** (G-code, filament): pulled back before a travel of at least
  ``min_travel`` mm, pushed forward before the next bead;
- **priming**: the pump run for ``prime`` s at the first bead's start;
- **layer waits**: a layer faster than the material's ``layer_time.min`` gets a wait
  before the next layer (or a note only); one slower than ``max`` a note;
- **headings** (``orientation.mode: tangent``): the nozzle's angle about z at each move's
  end, unwound, with a turn in place before a move whose start is sharper than
  ``max_step`` from where the nozzle points (and at each bead's start);
- **speeds** (``pump.flow: matched``): each printing move's mean speed from the motion
  profile (:func:`~beadpath.export.timing.program_timing`), for its F and pump rate;
- **notes**: a bead that does not fit the nozzle, a layer out of the material's window.

Events sit *before* a move (``events[i]``: before move ``i``; ``len(moves)``: after the
last). The moves keep the toolpath's geometry: a split move's parts join where it was cut.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from beadpath import _core
from beadpath.export.program import Move
from beadpath.export.table import MoveRows, move_table
from beadpath.export.timing import program_timing

if TYPE_CHECKING:
    from beadpath.export.program import PrintProgram
    from beadpath.export.timing import ProgramTiming

__all__ = ["Event", "apply_process", "bead_runs"]


@dataclass(frozen=True)
class Event:
    """Something done between two moves. ``kind``: ``pump_on`` / ``pump_off`` (G-code
    commands, ``amount`` mm ahead of the bead's start or end), ``retract`` / ``unretract``
    (filament, ``amount`` mm), ``prime`` (the pump run ``seconds`` at the nozzle's place,
    ``amount`` the E it gives), ``wait`` (``seconds`` for the material, after layer
    ``layer``), ``turn`` (the nozzle turned in place to ``heading`` deg)."""

    kind: Literal["pump_on", "pump_off", "retract", "unretract", "prime", "wait", "turn"]
    seconds: float = 0.0
    amount: float = 0.0
    heading: float = 0.0
    layer: int = -1


def bead_runs(moves: Sequence[Move]) -> list[tuple[int, int]]:
    """The beads of ``moves``: ``(first, last)`` indices of each run of printing moves."""
    return _runs_of(move_table(moves))


def _runs_of(table: np.ndarray) -> list[tuple[int, int]]:
    """The runs of printing rows of a packed table: ``(first, last)``."""
    p = np.concatenate(([False], table[:, 0] == 1.0, [False]))
    edges = np.flatnonzero(p[1:] != p[:-1])
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2].tolist(), edges[1::2].tolist(), strict=True)]


def _length(m: Move) -> float:
    """The move's path length in space (mm): a lift counts its height."""
    if m.start is None:
        return 0.0
    if m.arc is not None:
        return math.hypot(m.arc.length, m.end[2] - m.start[2])
    return math.dist(m.start, m.end)


def _split_for_pump(prog: PrintProgram) -> list[tuple[int, str, float]]:
    """Split ``prog``'s moves at the pump's lead and lag points (in the core,
    :func:`beadpath._core.pump_split`); return the pump events ``(before move, kind,
    distance ahead in mm)`` in the new list."""
    p = prog.settings.process.pump
    table, events, short = _core.pump_split(move_table(prog.moves), p.lead, p.lag)
    prog.moves = MoveRows(table)
    if short:
        prog.notes.append(
            f"the pump's lead ({p.lead:g} mm) is longer than the travel before {short} beads: "
            "switched on where that travel begins"
        )
    return [(i, "pump_on" if on else "pump_off", mm) for i, on, mm in events]


def _headings(prog: PrintProgram) -> tuple[list[float], list[tuple[int, float]]]:
    """The nozzle's heading at each move's end (deg, unwound) and the turns in place
    ``(before move, heading)``, computed in the core on the packed table
    (:func:`beadpath._core.tangent_headings`)."""
    from beadpath import _core

    o = prog.settings.process.orientation
    return _core.tangent_headings(move_table(prog.moves), o.offset, o.max_step)


def _nozzle_note(prog: PrintProgram) -> str | None:
    n = prog.settings.process.nozzle
    if n.diameter is None:
        return None
    widths = sorted({prog.bead_width, *(st.bead_width for st in getattr(prog.result, "strokes", []))})
    lo, hi = widths[0], widths[-1]
    if lo >= n.diameter and hi <= n.max_ratio * n.diameter:
        return None
    unit = "mm^3" if prog.settings.feedstock.kind == "volumetric" else "mm of filament"
    return (
        f"warning: the bead width {hi if hi > n.max_ratio * n.diameter else lo:g} mm does not fit the "
        f"{n.diameter:g} mm nozzle (it prints beads of {n.diameter:g} to {n.max_ratio * n.diameter:g} mm): "
        f"the program asks for {prog.e_for(1.0):.3g} {unit} per mm of path"
    )


def _first_index_of_layer(table: np.ndarray, layer: int) -> int | None:
    hits = np.flatnonzero(table[:, 14] == layer)
    return int(hits[0]) if len(hits) else None


def _purge(prog: PrintProgram) -> None:
    """Print the purge line first: from the approach height down to the first layer at its
    start, along it, back up to the approach height; refused (naming
    ``process.purge.line``) when it leaves the workspace, comes closer than the
    clearance to an obstacle of the first layer, or within a bead width of a stroke of
    the first layer (the strokes would run over it)."""
    line = prog.settings.process.purge.line
    moves = prog.moves
    if line is None or not len(moves):
        return
    import numpy as np

    from beadpath.errors import InvalidInputError
    from beadpath.export.validate import _Clear
    from beadpath.verify.check import toolpath_shapes
    from beadpath.verify.geometry import path_distance

    a, b = (float(line[0][0]), float(line[0][1])), (float(line[1][0]), float(line[1][1]))
    field = "process.purge.line"
    shown = f"[[{a[0]:g}, {a[1]:g}], [{b[0]:g}, {b[1]:g}]]"
    length = math.dist(a, b)
    if length <= 1e-6:
        raise InvalidInputError.of(field, shown, "a purge line needs two different ends")
    first_layer = int(move_table(moves)[:, 14].min())
    z = prog.layer_z(first_layer)
    scene = prog.result.scene
    clear = _Clear(scene)
    clear.add([(a, b, None)], [field], scene.effective_clearance, (z - prog.layer_height, z))
    clear.check()
    step = min(1.0, prog.bead_width / 10)
    n = max(2, math.ceil(length / step) + 1)
    pts = np.linspace(a, b, n)
    shapes = toolpath_shapes(prog.result, layer=first_layer if prog.is_print else None)
    near = float(path_distance(pts, shapes).min()) if shapes else math.inf
    if near < prog.bead_width + step:
        raise InvalidInputError.of(
            field,
            shown,
            f"comes {near:.3g} mm from the toolpath of the first layer; keep it a bead width "
            f"({prog.bead_width:g} mm) away so the strokes do not run over it",
        )
    # after the first lift (position unknown) and before the approach above the first bead
    safe = prog.safe_z
    k = 1 if moves[0].start is None and math.isnan(moves[0].end[0]) else 0
    # the travel from the line's end to the first bead is straight: it must be clear too
    first = moves[k].end
    travel = scene.travel_clearance() if hasattr(scene, "travel_clearance") else scene.effective_clearance
    route = _Clear(scene)
    route.add([(b, (first[0], first[1]), None)], [field], travel, (z - prog.layer_height, safe))
    try:
        route.check()
    except InvalidInputError as exc:
        raise InvalidInputError.of(
            field,
            shown,
            f"the straight travel from its end to the first bead is not clear ({exc.reason}); "
            "put the line where the nozzle can travel straight to the first bead",
        ) from None
    before = moves[k].start  # None: the first move's XY is where the approach begins
    pa, pb = (a[0], a[1], safe), (a[0], a[1], z)
    new = [
        Move("travel", before, pa, first_layer, -1),
        Move("travel", pa, pb, first_layer, -1),
        Move("print", pb, (b[0], b[1], z), first_layer, -1),
        Move("travel", (b[0], b[1], z), (b[0], b[1], safe), first_layer, -1),
    ]
    nxt = moves[k]
    nxt = Move(nxt.kind, new[-1].end, nxt.end, nxt.layer, nxt.leg, nxt.arc, nxt.stroke, nxt.structure)
    table = move_table(moves)
    prog.moves = MoveRows(np.concatenate((table[:k], move_table([*new, nxt]), table[k + 1 :])))
    prog.notes.append(f"purge line {shown} printed first at z {z:g} ({length:.1f} mm)")


def apply_process(prog: PrintProgram, gcode: bool) -> ProgramTiming:
    """Apply the settings' process to ``prog`` (its moves, ``events``, ``headings``,
    ``speeds`` and ``notes``; ``gcode``: the program is for G-code, whose pump commands
    split moves); return its timing with the waits added."""
    s = prog.settings
    proc = s.process
    events: dict[int, list[Event]] = {}

    def add(i: int, e: Event) -> None:
        events.setdefault(i, []).append(e)

    _purge(prog)
    pump = proc.pump
    if gcode and (pump.on_command or pump.off_command):
        for i, kind, mm in _split_for_pump(prog):
            if (kind == "pump_on" and pump.on_command) or (kind == "pump_off" and pump.off_command):
                add(i, Event(kind, amount=mm))  # type: ignore[arg-type]
    moves = prog.moves
    table = move_table(moves)
    beads = _runs_of(table)
    timing = program_timing(prog)
    note = _nozzle_note(prog)
    if note:
        prog.notes.append(note)
    # retraction: before a long enough travel, forward again before the next bead
    r = proc.retract
    if gcode and r.length > 0:
        for (_, last), (nxt, _) in itertools.pairwise(beads):
            travel = sum(_length(m) for m in moves[last + 1 : nxt])  # a few moves: objects
            if travel >= r.min_travel:
                add(last + 1, Event("retract", amount=r.length))
                add(nxt, Event("unretract", amount=r.length))
    # priming at the first bead's start
    if proc.purge.prime > 0 and beads:
        rate = prog.bead_area * s.print_speed / prog.feed_area  # E per second at print speed
        add(beads[0][0], Event("prime", seconds=proc.purge.prime, amount=rate * proc.purge.prime))
        timing.wait_s += proc.purge.prime
    # the material's window between layers
    lt = proc.layer_time
    layers = sorted(timing.per_layer)
    for n, k in enumerate(layers):
        t = timing.per_layer[k]
        last_layer = n == len(layers) - 1
        if lt.min > 0 and t < lt.min and not last_layer:
            if lt.action == "wait":
                i = _first_index_of_layer(table, layers[n + 1])
                if i is not None:
                    add(i, Event("wait", seconds=lt.min - t, layer=k))
                    timing.wait_s += lt.min - t
                    timing.waits[k] = lt.min - t
            else:
                prog.notes.append(
                    f"layer {k} takes {t:.1f} s, under the material's layer_time.min = {lt.min:g} s"
                )
        if lt.max > 0 and t > lt.max:
            prog.notes.append(
                f"layer {k} takes {t:.1f} s, over the material's layer_time.max = {lt.max:g} s "
                "(the layer below may have set: a cold joint)"
            )
    # a robot's bead that goes on across a layer wait: the pump stops (its lag ahead) before
    # the wait and runs its lead time at the place before the nozzle moves on
    restarts = 0
    if not gcode:
        for i, es in events.items():
            waits = any(e.kind == "wait" for e in es) and 0 < i < len(moves)
            if waits and table[i - 1, 0] == 1.0 and table[i, 0] == 1.0:
                restarts += 1
    if restarts and pump.lead > 0:
        lead_s = pump.lead / s.travel_speed
        timing.wait_s += restarts * lead_s
        prog.notes.append(
            f"{restarts} beads go on across a layer wait: the pump stops {pump.lag:g} mm ahead before it "
            f"and runs {lead_s:.2f} s (its lead) before the nozzle moves on"
        )
    if timing.waits:
        shown = ", ".join(f"{k}: {w:.1f} s" for k, w in list(timing.waits.items())[:8])
        more = f", ... ({len(timing.waits)} layers)" if len(timing.waits) > 8 else ""
        prog.notes.append(
            f"waits for layer_time.min = {lt.min:g} s after the layers {shown}{more}; "
            f"{timing.wait_s:.1f} s in all"
        )
    timing.total_s += timing.wait_s
    # the nozzle's heading
    if proc.orientation.mode == "tangent":
        prog.headings, turns = _headings(prog)
        for i, h in turns:
            add(i, Event("turn", heading=h))
    # each printing move's speed from the profile
    if pump.flow == "matched":
        speeds: list[float] = []
        for is_print, length, dt in zip(
            table[:, 0].tolist(), table[:, 18].tolist(), timing.per_move, strict=True
        ):
            v = s.print_speed if is_print != 1.0 else length / dt if dt > 0 else s.print_speed
            speeds.append(min(s.print_speed, max(v, 1e-3)))
        prog.speeds = speeds
        prog.notes.append(
            "flow matched to the motion profile: each printing move's F and pump rate follow its speed, "
            "so the bead keeps its width"
            if gcode
            else "flow matched: the pump rate is an analog output that follows the speed, "
            "so the bead keeps its width"
        )
    elif not gcode or pump.on_command:  # a pump switched on and off runs at one rate
        hint = "set process.pump.flow: matched to follow the speed" if gcode else "the output is on or off"
        prog.notes.append(
            f"flow constant: the bead widens where the machine slows down (to {timing.bead_width_max:.1f} mm "
            f"at the slowest point; {hint})"
        )
    # at one place: stop the pump and retract, wait for the material, turn, then start again
    rank = {"pump_off": 0, "retract": 1, "wait": 2, "turn": 3, "unretract": 4, "pump_on": 5, "prime": 6}
    prog.events = {i: sorted(es, key=lambda e: rank[e.kind]) for i, es in sorted(events.items())}
    timing.notes = prog.notes  # one list: a writer's notes (RAPID under SetDO) show too
    prog.timing = timing
    return timing
