"""An online print told by printed length: where the nozzle is, which plan it follows,
what it knows of each obstacle at every moment of a
:class:`~beadpath.online.result.SimulationResult` (what :mod:`beadpath.online.animate`
draws).

The plan the machine follows after a change is the path printed up to the end of the
committed look-ahead followed by the change's ``after``; before the first re-plan it is
the first plan (``initial``). After a stop it is the executed path up to where the
machine stops. So the path ahead at ``s`` mm printed is that plan past ``s``: the
look-ahead (its first ``lookahead`` mm), then the rest.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from beadpath.online.pieces import Piece, cut, end_of, heading_at, length_of, start_of
from beadpath.online.result import SimulationResult
from beadpath.toolpath import Element, Point2, element_from_dict

__all__ = ["OBSTACLE_STATES", "Plan", "Timeline"]

#: What the machine knows of an obstacle at a moment (:meth:`Timeline.states`):
#: ``absent`` (not on the site yet), ``lurking`` (on the site, hidden, not seen yet),
#: ``known`` (planned around), ``gone`` (taken away or moved).
OBSTACLE_STATES = ("absent", "lurking", "known", "gone")

#: Lengths closer than this are the same moment (mm), as the simulator takes them.
SAME = 1e-9


@dataclass(frozen=True)
class Plan:
    """The path the machine follows from ``since`` mm printed on (from the first vertex;
    up to ``since`` it is the path printed), and the change that made it (``None``:
    the first plan)."""

    since: float
    elements: list[Element]
    change: int | None


class Timeline:
    """The moments of ``result`` (see the module docs).

    >>> import beadpath as bp
    >>> from beadpath.online.timeline import Timeline
    >>> ev = {"sensor": {"range": 150}, "hidden": {"circles": [[400, 120, 25]]}}
    >>> r = bp.online.simulate(bp.Scene.paper("closed", "periodic", 9), ev, "tangent", offline=False)
    >>> tl = Timeline(r)
    >>> round(tl.total, 6) == round(r.printed_length, 6), tl.nozzle(0.0) == r.scene.structure.vertices[0]
    (True, True)
    """

    def __init__(self, result: SimulationResult) -> None:
        self.result = result
        #: The printed path, leg by leg, as pieces.
        self.printed: list[Piece] = [
            (element_from_dict(d, f"executed.legs[{leg.index}].elements[{k}]"), leg.index)
            for leg in result.executed.legs
            for k, d in enumerate(leg.elements)
        ]
        #: The length printed in all (mm).
        self.total = length_of(self.printed)
        structure = result.scene.structure
        assert structure is not None  # an online print has one structure
        #: The structure's vertices.
        self.vertices: list[Point2] = [(float(x), float(y)) for x, y in structure.vertices]
        self.lookahead = float(result.lookahead)
        self.speed = float(result.speed)
        self.plans = self._plans()
        self._since = [p.since for p in self.plans]
        t = result.obstacles
        self.appears = _lengths([o.appears_at for o in t])
        self.known_at = _lengths([o.known_at for o in t])
        self.gone_at = _lengths([o.gone_at for o in t])

    def _plans(self) -> list[Plan]:
        executed = [e for e, _ in self.printed]
        plans = [Plan(0.0, list(self.result.initial) or executed, None)]
        for c in self.result.changes:
            if c.action == "replanned":
                head = cut(self.printed, c.at_length + self.lookahead)[0]
                plans.append(Plan(c.at_length, [e for e, _ in head] + list(c.after), c.index))
            elif c.action == "stopped":
                # a failed re-plan prints the look-ahead; a look-ahead that is not clear: nothing more
                end = c.at_length + (self.lookahead if c.from_point is not None else 0.0)
                plans.append(Plan(c.at_length, [e for e, _ in cut(self.printed, end)[0]], c.index))
        return plans

    # ----------------------------------------------------------------- the nozzle

    def time(self, s: float) -> float:
        """Seconds since the start at ``s`` mm printed."""
        return s / self.speed

    def plan_index(self, s: float) -> int:
        """The index in :attr:`plans` of the plan the machine follows at ``s`` mm printed
        (a change at ``s`` has happened)."""
        return bisect.bisect_right(self._since, s + SAME) - 1

    def plan_at(self, s: float) -> Plan:
        """The plan the machine follows at ``s`` mm printed."""
        return self.plans[self.plan_index(s)]

    def printed_at(self, s: float) -> list[Piece]:
        """The pieces printed by ``s`` mm."""
        return cut(self.printed, s)[0]

    def nozzle(self, s: float) -> Point2:
        """Where the nozzle is at ``s`` mm printed."""
        head, rest = cut(self.printed, min(max(s, 0.0), self.total))
        if rest:
            return start_of(rest[0][0])
        if head:
            return end_of(head[-1][0])
        return self.vertices[0]

    def heading(self, s: float) -> float:
        """The direction of travel (radians) at ``s`` mm printed (at the end: the last)."""
        head, rest = cut(self.printed, min(max(s, 0.0), self.total))
        if rest:
            return heading_at(rest[0][0], 0.0)
        if head:
            return heading_at(head[-1][0], 1.0)
        v = self.vertices
        return math.atan2(v[1][1] - v[0][1], v[1][0] - v[0][0])

    def ahead(self, s: float) -> tuple[list[Element], list[Element]]:
        """The path ahead at ``s`` mm printed: the committed look-ahead and the rest."""
        plan = self.plan_at(s)
        rest = cut([(e, 0) for e in plan.elements], s)[1]
        buffer, after = cut(rest, self.lookahead)
        return [e for e, _ in buffer], [e for e, _ in after]

    # ----------------------------------------------------------------- the obstacles

    def states(self, s: float) -> np.ndarray:
        """Each obstacle's state at ``s`` mm printed, as indices into
        :data:`OBSTACLE_STATES`."""
        at = s + SAME
        out = np.zeros(len(self.appears), dtype=np.int8)
        out[self.appears <= at] = 1
        out[(self.appears <= at) & (self.known_at <= at)] = 2
        out[self.gone_at <= at] = 3
        return out


def _lengths(values: list[float | None]) -> np.ndarray:
    return np.array([math.inf if v is None else float(v) for v in values], dtype=np.float64)
