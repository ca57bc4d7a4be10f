"""How long a program runs and how wide its bead comes out (issue 18, parts 1 and 2).

The machine's motion limits are the settings' ``motion`` (:class:`Motion`): path
acceleration, junction deviation and, for gantries, per-axis speed and acceleration
limits. Each run of moves of one kind (a print run at ``print_speed``, a travel at
``travel_speed``) is timed by the core's time-optimal profile
(``crates/beadpath-core/src/timing.rs``: trapezoidal accelerations, corner speeds from the
junction deviation, the centripetal limit on arcs), from rest to rest (the pump starts
and stops at a print run's ends). A vertical move (a lift) is timed as a straight move
of its height at the travel limits.

With a constant pump flow calibrated at ``print_speed``, the bead widens where the
machine slows down: its width at speed ``v`` is ``w * print_speed / v``. The report
gives the widest bead at the slowest point inside a print run (its ends, where the pump
starts and stops, are left out) and the share of the printed length below 90 % of the
print speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from beadpath import _core

if TYPE_CHECKING:
    from beadpath.export.program import Move, PrintProgram

__all__ = ["Motion", "ProgramTiming", "program_timing"]

_Pos = Annotated[float, Field(gt=0, allow_inf_nan=False, strict=False)]


class Motion(BaseModel):
    """A machine's motion limits (mm/s², mm, mm/s)."""

    model_config = ConfigDict(extra="forbid")

    acceleration: _Pos = Field(500.0, description="Path acceleration (mm/s^2).")
    junction_deviation: Annotated[float, Field(ge=0, allow_inf_nan=False)] = Field(
        0.05, description="Junction deviation (mm): how far a corner may be rounded at speed."
    )
    axis_speed: tuple[_Pos, _Pos] | None = Field(None, description="Per-axis speed limits [x, y] (mm/s).")
    axis_acceleration: tuple[_Pos, _Pos] | None = Field(
        None, description="Per-axis acceleration limits [x, y] (mm/s^2)."
    )


@dataclass
class ProgramTiming:
    """The time of a program (s): in all, printing, travelling; per layer and per leg
    (printing moves); the speed at each point of each print run; the bead width range
    at constant flow (mm)."""

    total_s: float = 0.0
    print_s: float = 0.0
    travel_s: float = 0.0
    per_layer: dict[int, float] = field(default_factory=dict)
    per_leg: dict[int, float] = field(default_factory=dict)
    bead_width: float = 0.0
    bead_width_min: float = 0.0
    bead_width_max: float = 0.0
    slow_share: float = 0.0
    runs: list[dict[str, Any]] = field(default_factory=list)
    #: The time of each move of the program (s), in its order (a lift's too).
    per_move: list[float] = field(default_factory=list)
    #: Time (s) the program waits (priming, layer waits), included in ``total_s``.
    wait_s: float = 0.0
    #: The layer waits: layer -> seconds waited after it.
    waits: dict[int, float] = field(default_factory=dict)
    #: Notes for the operator (:attr:`beadpath.export.program.PrintProgram.notes`).
    notes: list[str] = field(default_factory=list)

    def summary(self) -> str:
        """One line for a person: the time and the bead width range."""
        waiting = f", waiting {_clock(self.wait_s)}" if self.wait_s > 0 else ""
        return (
            f"time estimate {_clock(self.total_s)} (printing {_clock(self.print_s)}, travel "
            f"{_clock(self.travel_s)}{waiting}); bead width at constant flow {self.bead_width_min:.1f} to "
            f"{self.bead_width_max:.1f} mm ({100 * self.slow_share:.0f} % of the print below 90 % speed)"
        )


def _clock(s: float) -> str:
    s = round(s)
    h, rem = divmod(s, 3600)
    m, sec = divmod(rem, 60)
    return f"{h} h {m:02d} min {sec:02d} s" if h else f"{m} min {sec:02d} s"


def _polyline(moves: list[Move], tolerance: float) -> tuple[np.ndarray, list[float], list[int]]:
    """The run's XY points (arcs as chords), each chord's arc radius (inf: straight) and
    the index of the move each chord belongs to."""
    from beadpath.export.program import arc_polyline

    first = moves[0].start or moves[0].end
    pts = [(first[0], first[1])]
    radius: list[float] = []
    owner: list[int] = []
    for k, m in enumerate(moves):
        if m.arc is not None:
            chord = arc_polyline(m.arc, tolerance)[1:]
            pts += chord
            radius += [m.arc.r] * len(chord)
            owner += [k] * len(chord)
        else:
            pts.append((m.end[0], m.end[1]))
            radius.append(math.inf)
            owner.append(k)
    return np.asarray(pts, dtype=np.float64), radius, owner


def program_timing(prog: PrintProgram) -> ProgramTiming:
    """Time ``prog`` under its settings' motion limits (see the module docs)."""
    s = prog.settings
    motion: Motion = getattr(s, "motion", None) or Motion()
    inf = (math.inf, math.inf)
    out = ProgramTiming(bead_width=prog.bead_width)
    widths: list[float] = []
    slow = 0.0
    printed = 0.0
    # runs of one kind, each move continuing the last
    runs: list[list[int]] = []
    moves_all = prog.moves
    out.per_move = [0.0] * len(moves_all)
    for i, m in enumerate(moves_all):
        last = moves_all[runs[-1][-1]] if runs else None
        if last is not None and last.kind == m.kind and m.start is not None and last.end == m.start:
            runs[-1].append(i)
        else:
            runs.append([i])
    for run_index in runs:
        run = [moves_all[i] for i in run_index]
        kind = run[0].kind
        speed = s.print_speed if kind == "print" else s.travel_speed
        lift = 0.0
        flat: list[Move] = []
        flat_index: list[int] = []
        for i, m in zip(run_index, run, strict=True):
            if m.start is not None and m.xy_length == 0.0 and m.end[2] != m.start[2]:
                dt = _straight_time(abs(m.end[2] - m.start[2]), s.travel_speed, motion)
                out.per_move[i] = dt
                lift += dt
            elif m.start is not None or m.arc is not None:
                flat.append(m)
                flat_index.append(i)
        t = lift
        if flat:
            pts, radius, owner = _polyline(flat, max(s.arc_tolerance, 1e-3))
            moves, total = _core.motion_profile(
                pts,
                speed,
                motion.acceleration,
                motion.junction_deviation,
                radius,
                motion.axis_speed or inf,
                motion.axis_acceleration or inf,
            )
            t += total
            per_move = np.bincount(np.asarray(owner), weights=moves[:, 4], minlength=len(flat))
            for i, dt in zip(flat_index, per_move, strict=True):
                out.per_move[i] = float(dt)
            if kind == "print":
                for m, dt in zip(flat, per_move, strict=True):
                    out.per_leg[m.leg] = out.per_leg.get(m.leg, 0.0) + float(dt)
                inner = moves[1:, 1] if len(moves) > 1 else np.zeros(0)
                if len(inner):
                    widths.append(float(prog.bead_width * speed / max(inner.min(), 1e-9)))
                # printed length below 90 % of the speed: per chord, the part not at peak
                lengths, v0, peak, v1 = moves[:, 0], moves[:, 1], moves[:, 2], moves[:, 3]
                a = motion.acceleration
                below = np.minimum(
                    lengths,
                    np.maximum(0.0, (0.81 * speed**2 - v0**2) / (2 * a))
                    + np.maximum(0.0, (0.81 * speed**2 - v1**2) / (2 * a)),
                )
                below = np.where(peak < 0.9 * speed, lengths, below)
                slow += float(below.sum())
                printed += float(lengths.sum())
            out.runs.append({"kind": kind, "moves": len(run), "time_s": t})
        if kind == "print":
            out.print_s += t
        else:
            out.travel_s += t
        layer = run[0].layer
        out.per_layer[layer] = out.per_layer.get(layer, 0.0) + t
    out.total_s = out.print_s + out.travel_s
    out.bead_width_min = prog.bead_width
    out.bead_width_max = max(widths, default=prog.bead_width)
    out.slow_share = slow / printed if printed > 0 else 0.0
    return out


def _straight_time(length: float, speed: float, motion: Motion) -> float:
    _, t = _core.motion_profile([(0.0, 0.0), (length, 0.0)], speed, motion.acceleration, 0.0)
    return float(t)
