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

from pydantic import BaseModel, ConfigDict, Field

from beadpath import _core

if TYPE_CHECKING:
    from beadpath.export.program import PrintProgram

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


def program_timing(prog: PrintProgram) -> ProgramTiming:
    """Time ``prog`` under its settings' motion limits (see the module docs).

    The per-move work runs in the core (:func:`beadpath._core.program_timing` on the
    packed moves, :func:`~beadpath.export.table.program_table`); this adds up its runs."""
    from beadpath.export.table import program_table

    s = prog.settings
    motion: Motion = getattr(s, "motion", None) or Motion()
    inf = (math.inf, math.inf)
    out = ProgramTiming(bead_width=prog.bead_width)
    per_move, runs, per_leg = _core.program_timing(
        program_table(prog),
        s.print_speed,
        s.travel_speed,
        motion.acceleration,
        motion.junction_deviation,
        max(s.arc_tolerance, 1e-3),
        motion.axis_speed or inf,
        motion.axis_acceleration or inf,
    )
    out.per_move = per_move.tolist()
    widths: list[float] = []
    slow = 0.0
    printed = 0.0
    for is_print, _first, count, t, layer, profiled, inner_min, run_slow, length in runs.tolist():
        kind = "print" if is_print else "travel"
        if profiled:
            if is_print:
                if not math.isnan(inner_min):
                    widths.append(prog.bead_width * s.print_speed / max(inner_min, 1e-9))
                slow += run_slow
                printed += length
            out.runs.append({"kind": kind, "moves": int(count), "time_s": t})
        if is_print:
            out.print_s += t
        else:
            out.travel_s += t
        k = int(layer)
        out.per_layer[k] = out.per_layer.get(k, 0.0) + t
    out.per_leg = {int(leg): dt for leg, dt in per_leg}
    out.total_s = out.print_s + out.travel_s
    out.bead_width_min = prog.bead_width
    out.bead_width_max = max(widths, default=prog.bead_width)
    out.slow_share = slow / printed if printed > 0 else 0.0
    return out
