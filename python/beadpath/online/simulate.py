"""Printing as a machine would while the site reveals itself (issue 17, parts 3 and 4;
``docs/online.md``).

A :class:`Simulator` plans the structure on what is known at the start, moves the
nozzle along the plan and, at each change (an event, an obstacle the sensor sees),
decides on the path ahead of the committed look-ahead:

* the look-ahead (the first ``lookahead`` mm ahead of the nozzle) is committed: when a
  change leaves it unclear the machine stops where the nozzle is (``stopped``);
* the rest is kept while it stays clear (strategy ``unclear``; strategy ``always``
  re-plans on every change), else re-planned from the end of the look-ahead to the
  structure's remaining vertices, around every obstacle known then and around the bead
  already printed (the printed pieces and the look-ahead are beads of the legs they
  belong to, as a print's earlier strokes are);
* a re-plan that finds no clear way prints the look-ahead and stops there, unless a
  later change opens a way.

Nothing printed is ever planned again. Each reaction is a :class:`Change`;
:meth:`Simulator.result` gives the :class:`~beadpath.online.result.SimulationResult`
(the executed toolpath beside the offline plan with full knowledge).
"""

from __future__ import annotations

import math
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from beadpath import _core
from beadpath.api import _OBSTACLE_NUMBER, _flag, _float_params, _leg_options, _number, _renumber
from beadpath.errors import InvalidInputError
from beadpath.online.events import Event, Events
from beadpath.online.pieces import Piece, cut, end_of, heading_at, length_of, pack, start_of
from beadpath.online.sensor import _distances, _sees, first_seen
from beadpath.online.world import Tracked, World
from beadpath.scene import Scene
from beadpath.toolpath import Element, Point2, element_from_row

__all__ = ["STRATEGIES", "Change", "Simulator"]

#: The re-planning strategies: ``unclear`` re-plans when a change leaves the path ahead
#: unclear, ``always`` on every change (the shortest path with what is known).
STRATEGIES = ("unclear", "always")

#: Lengths closer than this are the same moment (mm).
SAME = 1e-9


@dataclass
class Change:
    """One reaction of the machine: what changed at ``at_length`` mm printed (``at_time``
    s) with the nozzle at ``nozzle``, and what it did (``action``): ``kept`` the path,
    ``replanned`` it from ``from_point`` (the end of the look-ahead) or ``stopped``;
    ``planned`` for what was known at the start (the first plan).
    ``status`` and ``reason`` are the re-plan's (``""`` without one); ``latency_s`` its
    time; ``late`` is true when it took longer than the nozzle needs to reach
    ``from_point``. ``before`` and ``after`` are the path past the look-ahead before and
    after the change."""

    index: int
    at_length: float
    at_time: float
    nozzle: Point2
    seen: list[int] = field(default_factory=list)
    added: list[int] = field(default_factory=list)
    removed: list[int] = field(default_factory=list)
    moved: list[tuple[int, int]] = field(default_factory=list)
    action: str = "kept"
    status: str = ""
    reason: str = ""
    latency_s: float = 0.0
    late: bool = False
    from_point: Point2 | None = None
    before: list[Element] = field(default_factory=list)
    after: list[Element] = field(default_factory=list)

    def what(self) -> str:
        """The change in words (``seen 3, added 70``)."""
        parts = []
        for word, ids in (("seen", self.seen), ("added", self.added), ("removed", self.removed)):
            if ids:
                parts.append(f"{word} {', '.join(str(i) for i in ids)}")
        parts += [f"moved {a} -> {b}" for a, b in self.moved]
        return "; ".join(parts)

    def to_dict(self) -> dict[str, Any]:
        """The change as JSON types (paths as toolpath.json elements)."""
        return {
            "index": self.index,
            "at_length": self.at_length,
            "at_time": self.at_time,
            "nozzle": list(self.nozzle),
            "seen": self.seen,
            "added": self.added,
            "removed": self.removed,
            "moved": [list(m) for m in self.moved],
            "action": self.action,
            "status": self.status,
            "reason": self.reason,
            "latency_s": self.latency_s,
            "late": self.late,
            "from_point": None if self.from_point is None else list(self.from_point),
            "before": [e.to_dict() for e in self.before],
            "after": [e.to_dict() for e in self.after],
        }


class Simulator:
    """An online print of ``scene``'s structure under ``events`` (see the module docs).

    The plan options are :func:`beadpath.plan`'s; ``avoid_beads`` (default true) plans
    the first path's legs around each other's beads too (a re-plan always plans around
    the printed bead). ``seed`` also draws the sensor's noise.

    >>> import beadpath as bp
    >>> sim = bp.online.Simulator(bp.Scene.paper("closed", "periodic", 9), planner="tangent")
    >>> sim.run().outcome
    'completed'
    """

    def __init__(
        self,
        scene: Scene,
        events: Events | None = None,
        planner: str = "tangent",
        *,
        strategy: str = "unclear",
        seed: int = 0,
        resolution: float | None = None,
        turn_tolerance: float | None = None,
        time_limit: float | None = None,
        smooth: str | None = None,
        fillet_radius: float | None = None,
        check_overlap: bool = True,
        avoid_beads: bool = True,
        **params: Any,
    ) -> None:
        if not isinstance(scene, Scene):
            raise InvalidInputError.of("scene", type(scene).__name__, "expected a beadpath.Scene")
        if scene.is_print():
            raise InvalidInputError.of(
                "scene", "a print", "an online print takes one structure (a scene with structure:)"
            )
        o = scene.obstacles
        if o.regions or o.polylines or o.rasters or not scene.is_plain():
            raise InvalidInputError.of(
                "scene.obstacles",
                "regions, polylines, rasters or heights",
                "an online print takes circles and polygons (yet)",
            )
        events = Events() if events is None else events
        if not isinstance(events, Events):
            raise InvalidInputError.of("events", type(events).__name__, "expected beadpath.online.Events")
        if strategy not in STRATEGIES:
            raise InvalidInputError.of("strategy", repr(strategy), f"must be one of {', '.join(STRATEGIES)}")
        self.scene, self.events, self.planner, self.strategy = scene, events, planner, strategy
        self.seed, res_in, mode = _leg_options(scene, planner, seed, resolution, smooth)
        _core.resolve_params(planner, _float_params(params))  # the planner and its parameters
        self._plan_args = (
            planner,
            _float_params(params),
            scene.bead_width,
            self.seed,
            res_in,
            _number("turn_tolerance", turn_tolerance),
            _number("time_limit", time_limit),
            mode,
            _number("fillet_radius", fillet_radius, lenient=False),
            _flag("check_overlap", check_overlap),
        )
        self.avoid_beads = _flag("avoid_beads", avoid_beads)
        self.options = {
            "seed": self.seed,
            "resolution": resolution,
            "turn_tolerance": turn_tolerance,
            "time_limit": time_limit,
            "smooth": smooth,
            "fillet_radius": fillet_radius,
            "check_overlap": check_overlap,
            "avoid_beads": avoid_beads,
            **params,
        }
        self.world = World(scene, events, self.seed)
        ws = scene.workspace
        # the site's planners keep the searches they repair after a change (D* Lite)
        self._core = _core.Site(ws.width, ws.height, scene.effective_clearance, [], [], repair=True)
        self._by_core: dict[int, int] = {}
        self.vertices: list[Point2] = [tuple(v) for v in scene.structure.vertices]
        self.closed = scene.structure.closed
        self.n_legs = len(self.vertices) if self.closed else len(self.vertices) - 1
        #: The pieces printed so far, in order.
        self.printed: list[Piece] = []
        #: The path ahead of the nozzle (the look-ahead first).
        self.rest: list[Piece] = []
        #: The length printed so far (mm).
        self.s = 0.0
        self.changes: list[Change] = []
        #: ``completed`` or ``stopped`` once done, else ``None``.
        self.outcome: str | None = None
        self.reason = ""
        self.resolution: float = float(res_in or scene.bead_width)
        self.plan_s = 0.0
        #: Wall time of :meth:`run` (s).
        self.run_s = 0.0
        self.replans = 0
        self._final = ""  # why the print stops at the end of the rest (a failed re-plan)
        self._pending = deque(self.world.timeline())
        self._lurking: set[int] = set()  # on the site, hidden, not seen yet
        self._seen_at: dict[int, float] = {}
        self._new_lurking: list[int] = []  # began lurking since the last look along the path
        self._started = False
        self.initial: list[Element] = []

    # ----------------------------------------------------------------- state

    @property
    def done(self) -> bool:
        """True once the print completed or stopped."""
        return self.outcome is not None

    @property
    def nozzle(self) -> Point2:
        """Where the nozzle is."""
        if self.rest:
            return start_of(self.rest[0][0])
        if self.printed:
            return end_of(self.printed[-1][0])
        return self.vertices[0]

    @property
    def time(self) -> float:
        """Seconds since the start, at the events' speed."""
        return self.s / self.events.speed

    def committed(self) -> list[Piece]:
        """The look-ahead: the first ``lookahead`` mm of the path ahead."""
        return cut(self.rest, self.events.lookahead)[0]

    def known(self) -> list[Tracked]:
        """The obstacles the planner knows now."""
        return [self.world.obstacles[i] for i in self._by_core.values()]

    def lurking(self) -> list[Tracked]:
        """The hidden obstacles on the site the sensor has not seen yet."""
        return [self.world.obstacles[i] for i in sorted(self._lurking)]

    # ----------------------------------------------------------------- the loop

    def run(self) -> Any:
        """Print to the end (or the stop); the :class:`SimulationResult`."""
        t0 = time.perf_counter()
        self.start()
        while not self.done:
            self.step()
        self.run_s += time.perf_counter() - t0
        return self.result()

    def start(self) -> None:
        """Learn what is known at the start (the scene, events at 0 mm, what the sensor
        sees from the first vertex) and plan the first path."""
        if self._started:
            return
        self._started = True
        for t in self.world.obstacles[: self.world.scene_count]:
            self._know(t)
        for t in self.world.obstacles[self.world.scene_count :]:
            if t.origin == "hidden":
                self._lurking.add(t.id)
        change = Change(0, 0.0, 0.0, self.vertices[0])
        while self._pending and self._pending[0][0] <= SAME:
            self._apply(self._pending.popleft()[1], change)
        v0, v1 = self.vertices[0], self.vertices[1]
        change.seen += self._look(v0, math.atan2(v1[1] - v0[1], v1[0] - v0[0]))
        if change.seen or change.added or change.removed or change.moved:
            change.action = "planned"
            self.changes.append(change)
        raw, latency = self._plan(self.vertices, self.closed, None, self.avoid_beads)
        self.plan_s += latency
        if raw[0] != "exact":
            self.outcome, self.reason = "stopped", self._why(raw)
            return
        self.rest = self._pieces(raw, 0)
        self.initial = [e for e, _ in self.rest]
        self._refresh()

    def step(self, until: float | None = None) -> list[Piece]:
        """Move the nozzle to the next change (or to ``until`` mm printed, or to the end)
        and react to it; the pieces printed."""
        self.start()
        if self.done:
            return []
        end = self.s + length_of(self.rest)
        target = end
        if self._pending:
            target = min(target, self._pending[0][0])
        if self._seen_at:
            target = min(target, min(self._seen_at.values()))
        if until is not None:
            target = min(target, until)
        target = max(target, self.s)
        head = self._advance(target - self.s)
        if not self.rest:
            self._finish()
            return head
        self._react()
        return head

    def push(self, event: Event, where: str = "event") -> Change:
        """A change happening now (a stream's event): its ids are given here (see
        :meth:`World.stream_event`) and the machine reacts at once."""
        self.start()
        if event.add is not None and event.hidden and self.events.sensor is None:
            why = "a hidden obstacle needs a sensor (the events file's)"
            raise InvalidInputError.of(f"{where}.hidden", "true", why)
        added, removed, moved = self.world.stream_event(event, self.s, where)
        change = self._change()
        self._take(event, added, removed, moved, change)
        if not self.done:
            self._decide(change)
        self.changes.append(change)
        return change

    # ----------------------------------------------------------------- moving

    def _advance(self, d: float) -> list[Piece]:
        head, self.rest = cut(self.rest, d)
        self.printed += head
        self.s += length_of(head)
        return head

    def _finish(self) -> None:
        if self._final:
            self.outcome, self.reason = "stopped", self._final
        else:
            self.outcome = "completed"

    def _refresh(self, only: list[int] | None = None) -> None:
        """When along the path ahead the sensor first sees each lurking obstacle (those
        of ``only``, the path unchanged)."""
        if only is None:
            self._seen_at = {}
        if self.events.sensor is None or not self._lurking:
            return
        ids = sorted(self._lurking) if only is None else [i for i in only if i in self._lurking]
        hidden = [(i, self.world.obstacles[i].kind, self.world.obstacles[i].shape) for i in ids]
        for i, d in first_seen(self.rest, hidden, self.events.sensor).items():
            self._seen_at[i] = self.s + d

    def _look(self, p: Point2, heading: float) -> list[int]:
        """Learn the lurking obstacles the sensor sees from ``p`` looking along
        ``heading``; their ids."""
        sensor = self.events.sensor
        if sensor is None:
            return []
        out = []
        xy = np.array([p], dtype=np.float64)
        for i in sorted(self._lurking):
            d, direction = _distances(self.world.obstacles[i].geometry(), xy)
            if _sees(sensor, d, direction, np.array([heading]))[0]:
                out.append(i)
        for i in out:
            self._lurking.discard(i)
            self._know(self.world.obstacles[i])
        return out

    # ----------------------------------------------------------------- reacting

    def _change(self) -> Change:
        return Change(len(self.changes), self.s, self.time, self.nozzle)

    def _react(self) -> None:
        change = self._change()
        for i in [i for i, s in self._seen_at.items() if s <= self.s + SAME]:
            del self._seen_at[i]
            self._lurking.discard(i)
            self._know(self.world.obstacles[i])
            change.seen.append(i)
        while self._pending and self._pending[0][0] <= self.s + SAME:
            self._apply(self._pending.popleft()[1], change)
        if not (change.seen or change.added or change.removed or change.moved):
            return
        self._decide(change)
        self.changes.append(change)

    def _apply(self, i: int, change: Change) -> None:
        """Event ``i`` of the file happens now."""
        e = self.events.events[i]
        moved = self.world.moved[i]
        self._take(e, self.world.added[i], list(e.remove), moved, change)

    def _take(
        self, e: Event, added: list[int], removed: list[int], moved: int | None, change: Change
    ) -> None:
        obstacles = self.world.obstacles
        for k in added:
            t = obstacles[k]
            t.appears_at = self.s
            if t.hidden:
                self._lurking.add(k)
                self._new_lurking.append(k)
            else:
                self._know(t)
                change.added.append(k)
        for k in removed:
            if obstacles[k].gone_at is not None:
                continue  # gone already (a stream's line took it away first)
            self._forget(obstacles[k])
            change.removed.append(k)
        if moved is not None and e.move is not None and obstacles[e.move.id].gone_at is None:
            old = obstacles[e.move.id]
            was_known = old.core is not None
            self._forget(old)
            t = obstacles[moved]
            t.appears_at = self.s
            if was_known or not t.hidden:
                self._know(t)
            else:
                self._lurking.add(moved)
                self._new_lurking.append(moved)
            change.moved.append((old.id, moved))
        if any(obstacles[k].hidden for k in added) or moved is not None:
            here = self.rest[0][0] if self.rest else None
            h = heading_at(here, 0.0) if here is not None else 0.0
            change.seen += self._look(self.nozzle, h)

    def _know(self, t: Tracked) -> None:
        sensor = self.events.sensor
        noise, margin = (sensor.noise, sensor.grow) if sensor is not None else (0.0, 0.0)
        t.planned = self.world.perceive(t, noise, margin)
        t.known_at = self.s
        if t.kind == "circle":
            t.core = int(self._core.add_circle(*t.planned))
        else:
            t.core = int(self._core.add_polygon(np.asarray(t.planned, dtype=np.float64)))
        self._by_core[t.core] = t.id

    def _forget(self, t: Tracked) -> None:
        t.gone_at = self.s
        self._lurking.discard(t.id)
        self._seen_at.pop(t.id, None)
        if t.core is not None:
            self._core.remove(t.core)
            del self._by_core[t.core]
            t.core = None

    def _decide(self, change: Change) -> None:
        """Keep, re-plan or stop after ``change`` (see the module docs)."""
        if not self.rest:
            return
        buffer, after = cut(self.rest, self.events.lookahead)
        ahead = [e for e, _ in buffer] or [_point_line(self.nozzle)]
        bad = self._core.first_unclear(pack(ahead))
        if bad is not None:
            change.action = "stopped"
            change.reason = (
                f"{change.what()}: the committed look-ahead ({self.events.lookahead:g} mm) comes "
                f"within the clearance near ({_mm(start_of(ahead[bad]))}); the machine stops at "
                f"({_mm(self.nozzle)})"
            )
            self.rest = []
            self.outcome, self.reason = "stopped", change.reason
            return
        if self._final and not after:
            # stopping at the end of a failed re-plan: try again from there
            self._replan(change, buffer, [], [])
            return
        before = [e for e, _ in after]
        clear = not after or self._core.first_unclear(pack(before)) is None
        if not after or (clear and self.strategy == "unclear" and not self._final):
            change.action = "kept"
            # the path is the same: only the obstacles that began lurking now
            self._refresh(only=self._new_lurking)
            self._new_lurking = []
            return
        self._replan(change, buffer, before, after)

    def _replan(self, change: Change, buffer: list[Piece], before: list[Element], after: list[Piece]) -> None:
        b = end_of(buffer[-1][0]) if buffer else self.nozzle
        leg = buffer[-1][1] if buffer else self.rest[0][1]
        goal = self.vertices[(leg + 1) % len(self.vertices)]
        first = leg
        if math.dist(b, goal) <= SAME:
            b, first = goal, leg + 1
        verts = [b] + [self.vertices[(j + 1) % len(self.vertices)] for j in range(first, self.n_legs)]
        if len(verts) < 2:
            change.action = "kept"
            return
        printed = self._beads(self.printed + buffer)
        # from mid-leg: the leg's printed part is the first leg's own bead (its last piece)
        continues = first == leg and bool(printed) and printed[-1][2] == b
        raw, latency = self._plan(verts, False, printed, True, continues)
        new: list[Piece] = self._pieces(raw, first) if raw[0] == "exact" else []
        if raw[0] != "exact" and len(verts) > 2 and raw[8] and raw[8][0][2] == "exact":
            # the first leg was found but a later one cannot get past its new bead (the
            # rest of the first leg of a closed structure looping round its start vertex,
            # where the closing leg must arrive): plan the first leg again keeping a bead
            # width from the later legs' previous paths, then the later legs after it
            kept, spent = self._replan_reserving(verts, printed, continues, first, after)
            latency += spent
            if kept:
                raw, new = ("exact",), kept
        self.plan_s += latency
        self.replans += 1
        change.from_point, change.latency_s, change.status = b, latency, raw[0]
        change.before = before
        change.late = latency * self.events.speed > length_of(buffer)
        if raw[0] == "exact":
            change.action, change.after = "replanned", [e for e, _ in new]
            self.rest = buffer + new
            self._final = ""
        else:
            change.action = "stopped"
            change.reason = self._why(raw)
            self.rest = buffer
            self._final = (
                f"{change.what()}: no clear way on from ({_mm(b)}), the end of the look-ahead: "
                f"{change.reason}"
            )
        self._refresh()
        self._new_lurking = []

    def _replan_reserving(
        self,
        verts: list[Point2],
        printed: list[Any],
        continues: bool,
        first: int,
        after: list[Piece],
    ) -> tuple[list[Piece], float]:
        """The rest planned in two steps: leg ``first`` (from ``verts[0]``) around the
        printed bead and the later legs' paths of the plan before (``after``), as beads it
        must keep a bead width from; then the later legs around the printed bead and that
        leg. The pieces (empty when either step fails) and the time spent."""
        reserved = self._beads([p for p in after if p[1] > first])
        if not reserved:
            return [], 0.0
        # the printed part a leg continues stays the last piece (``continues``)
        raw1, t1 = self._plan(verts[:2], False, reserved + printed, True, continues)
        if raw1[0] != "exact":
            return [], t1
        lead = self._pieces(raw1, first)
        bead = (pack([e for e, _ in lead]), verts[0], verts[1])
        raw2, t2 = self._plan(verts[1:], False, [*printed, bead], True, False)
        if raw2[0] != "exact":
            return [], t1 + t2
        return lead + self._pieces(raw2, first + 1), t1 + t2

    def _beads(self, pieces: list[Piece]) -> list[tuple[np.ndarray, Point2, Point2]]:
        """The printed bead as the core's pieces: per leg its elements from the leg's
        start vertex to where its printing ends."""
        out: list[tuple[np.ndarray, Point2, Point2]] = []
        k = 0
        while k < len(pieces):
            leg = pieces[k][1]
            j = k
            while j < len(pieces) and pieces[j][1] == leg:
                j += 1
            elements = [e for e, _ in pieces[k:j]]
            out.append((pack(elements), self.vertices[leg], end_of(elements[-1])))
            k = j
        return out

    # ----------------------------------------------------------------- planning

    def _plan(
        self,
        verts: list[Point2],
        closed: bool,
        printed: list[Any] | None,
        avoid: bool,
        continues: bool = False,
    ) -> tuple[tuple[Any, ...], float]:
        t0 = time.perf_counter()
        raw = self._core.plan(verts, closed, *self._plan_args, avoid, printed=printed, continues=continues)
        return raw, time.perf_counter() - t0

    def _pieces(self, raw: tuple[Any, ...], first_leg: int) -> list[Piece]:
        out: list[Piece] = []
        for i, leg in enumerate(raw[8]):
            out += [(element_from_row(row), first_leg + i) for row in leg[5]]
        return out

    def _why(self, raw: tuple[Any, ...]) -> str:
        """The first failed leg's reason, with the scene's obstacle ids."""
        order = self._core.ids()
        ids = np.array([self._by_core.get(int(c), -1) for c in order], dtype=np.int64)
        for leg in raw[8]:
            if leg[2] != "exact":
                # a number past the site's obstacles is one of the leg's bead obstacles
                # (a re-plan's environment around the printed bead)
                why = _OBSTACLE_NUMBER.sub(
                    lambda m: m.group(0) if int(m.group(1)) < len(ids) else "the bead printed",
                    str(leg[3]),
                )
                return _renumber(why, ids)
        return str(raw[0])

    # ----------------------------------------------------------------- result

    def result(self, offline: bool = True) -> Any:
        """The :class:`~beadpath.online.result.SimulationResult` so far (``offline``:
        with the offline plan of full knowledge beside it)."""
        from beadpath.online.result import build_result

        return build_result(self, offline)


def _point_line(p: Point2) -> Element:
    from beadpath.toolpath import Line

    return Line(p, p)


def _mm(p: Point2) -> str:
    return f"{p[0]:.1f}, {p[1]:.1f}"
