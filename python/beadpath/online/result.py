"""The result of an online print (:class:`SimulationResult`) and the files
``beadpath simulate`` writes (``docs/online.md``):

* ``toolpath.json``, ``toolpath.csv``, ``metrics.json``: the executed toolpath, leg by
  leg, as a plan (export and verify read it); its scene is ``world.yaml``;
* ``world.yaml``: the scene with every obstacle the site ever held, at its true place
  (removed ones included): what a planner with full knowledge would have planned around;
* ``offline/``: that planner's plan (the same planner and options), the baseline of the
  competitive ratio;
* ``replans.json``: every change and the machine's reaction (when, why, latency, the
  path before and after);
* ``simulation.json``: the outcome, the figures and the obstacles' history;
* ``printed.json`` (a stopped print that printed something): what was printed as a plan
  of its own (:meth:`SimulationResult.printed_part`), every leg exact and the last one
  ending where the machine stopped, so ``beadpath export`` makes the program of what was
  printed and ``beadpath verify`` checks it against ``world.yaml``; its scene's name says
  that the print stopped, and where (the program's header repeats it).
"""

from __future__ import annotations

import itertools
import json
import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from beadpath import _core
from beadpath.online.pieces import end_of, pack
from beadpath.online.simulate import SAME
from beadpath.scene import Scene
from beadpath.toolpath import LegResult, PlanResult, _jsonable

if TYPE_CHECKING:
    from beadpath.online.simulate import Change, Simulator
    from beadpath.online.world import Tracked

__all__ = ["PRINTED_FILE", "PRINTED_WORLD_FILE", "SIMULATION_FORMAT", "SimulationResult", "build_result"]

#: The ``format`` value of simulation.json.
SIMULATION_FORMAT = "beadpath.simulation/1"

#: The file of a stopped print's printed part (a toolpath.json of its own).
PRINTED_FILE = "printed.json"

#: The file of a stopped print's site while it printed (the scene of ``printed.json``).
PRINTED_WORLD_FILE = "printed-world.yaml"


@dataclass
class SimulationResult:
    """An online print: ``outcome`` (``completed`` or ``stopped``, ``reason`` why it
    stopped), the ``executed`` toolpath (a :class:`PlanResult` on ``world``: a leg not
    printed to its end is ``failed``), every ``change`` and the machine's reaction, the
    ``offline`` plan with full knowledge (``None`` when not asked), the obstacles'
    history, and the figures: ``printed_length`` (mm), ``replans``, ``plan_s`` (every
    plan's time), ``run_s`` (the simulation's wall time, the offline plan left out) and
    ``competitive_ratio`` (executed over offline length, both complete; else ``None``)."""

    outcome: str
    reason: str
    planner: str
    strategy: str
    scene: Scene
    world: Scene
    executed: PlanResult
    initial: list[Any]
    changes: list[Change]
    obstacles: list[Tracked]
    offline: PlanResult | None
    printed_length: float
    replans: int
    plan_s: float
    run_s: float
    sensor: dict[str, Any] | None
    lookahead: float
    speed: float
    #: A stopped print's site while it printed: ``world`` without the obstacles that came
    #: when it stopped or later (``None`` for a completed print).
    printed_world: Scene | None = None

    @property
    def competitive_ratio(self) -> float | None:
        """Executed length over the offline plan's, when both reach every vertex."""
        if self.offline is None or self.outcome != "completed" or self.offline.status != "exact":
            return None
        best = self.offline.metrics.get("length", 0.0)
        return self.printed_length / best if best > 0 else None

    @property
    def latencies(self) -> list[float]:
        """The re-plans' times (s)."""
        return [c.latency_s for c in self.changes if c.from_point is not None]

    def summary(self) -> dict[str, Any]:
        """simulation.json's content."""
        lat = self.latencies
        return _jsonable(
            {
                "format": SIMULATION_FORMAT,
                "outcome": self.outcome,
                "reason": self.reason,
                "planner": self.planner,
                "strategy": self.strategy,
                "sensor": self.sensor,
                "lookahead": self.lookahead,
                "speed": self.speed,
                "printed_length": self.printed_length,
                "print_time_s": self.printed_length / self.speed,
                "changes": len(self.changes),
                "replans": self.replans,
                "stops": sum(c.action == "stopped" for c in self.changes),
                "late_replans": sum(c.late for c in self.changes),
                "latency_s": {
                    "max": max(lat, default=0.0),
                    "mean": float(np.mean(lat)) if lat else 0.0,
                    "median": float(np.median(lat)) if lat else 0.0,
                },
                "plan_s": self.plan_s,
                "run_s": self.run_s,
                "competitive_ratio": self.competitive_ratio,
                "executed": self.executed.metrics,
                "offline": None
                if self.offline is None
                else {"status": self.offline.status, "metrics": self.offline.metrics},
                "obstacles": [t.to_dict() for t in self.obstacles if t.origin != "scene"],
                "scene_obstacles": sum(t.origin == "scene" for t in self.obstacles),
            }
        )

    def printed_part(self) -> PlanResult | None:
        """What a stopped print printed, as a plan of its own (``None`` when it completed
        or printed nothing): the legs printed, in order and all ``exact``, the last one
        ending where the machine stopped; its scene is :attr:`printed_world` (the site
        while it printed: an obstacle put down when the machine stopped, on the bead
        just printed, is left out) with the structure of those legs (open: the vertices
        reached and the stop) and a name that says the print stopped there.
        ``beadpath export`` takes it (``printed.json``) and the program verifies against
        ``printed-world.yaml`` (and ``world.yaml`` when nothing came at the stop)."""
        if self.outcome != "stopped" or self.printed_world is None:
            return None
        legs = [leg for leg in self.executed.legs if leg.status == "exact" and leg.elements]
        if not legs:
            return None
        vertices = [tuple(map(float, legs[0].start))] + [tuple(map(float, leg.goal)) for leg in legs]
        stop = vertices[-1]
        if any(math.dist(a, b) <= 0.0 for a, b in itertools.pairwise(vertices)):
            return None  # a leg printed in nothing but a point: no structure of its own
        site = self.printed_world
        name = site.name or "online print"
        at = f"({stop[0]:.1f}, {stop[1]:.1f})"
        label = f"{name}: STOPPED after {self.printed_length:.1f} mm at {at}, printed part"
        d = site.to_dict()
        d["name"] = label
        d["structure"] = {**d["structure"], "kind": "open", "vertices": [list(v) for v in vertices]}
        scene = Scene.from_dict(d, source="printed part")
        part = [replace(leg, index=k) for k, leg in enumerate(legs)]
        return PlanResult(
            "exact",
            self.executed.planner,
            dict(self.executed.params),
            self.executed.seed,
            self.executed.resolution,
            part,
            dict(self.executed.metrics),  # the printed legs' (those of `executed`)
            0.0,
            scene,
            self.executed.smooth,
            self.executed.fillet_radius,
        )

    def save(self, out_dir: str | Path) -> dict[str, Path]:
        """Write the files of the module docs into ``out_dir`` (created); their paths."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        paths = dict(self.executed.save(out))
        part = self.printed_part()
        stale = out / PRINTED_FILE
        stale_world = out / PRINTED_WORLD_FILE
        if part is not None and self.printed_world is not None:
            paths[PRINTED_FILE] = stale
            stale.write_text(json.dumps(part.to_dict(), indent=2) + "\n", encoding="utf-8")
            paths[PRINTED_WORLD_FILE] = self.printed_world.save(stale_world)
        else:  # an earlier run's (the directory is replaced only with --force)
            stale.unlink(missing_ok=True)
            stale_world.unlink(missing_ok=True)
        paths["world.yaml"] = self.world.save(out / "world.yaml")
        if self.offline is not None:
            for k, v in self.offline.save(out / "offline").items():
                paths[f"offline/{k}"] = v
        paths["replans.json"] = out / "replans.json"
        paths["replans.json"].write_text(
            json.dumps(
                _jsonable({"format": SIMULATION_FORMAT, "changes": [c.to_dict() for c in self.changes]}),
                indent=1,
            )
            + "\n",
            encoding="utf-8",
        )
        paths["simulation.json"] = out / "simulation.json"
        paths["simulation.json"].write_text(json.dumps(self.summary(), indent=2) + "\n", encoding="utf-8")
        return paths


def build_result(sim: Simulator, offline: bool) -> SimulationResult:
    """The result of ``sim`` as it stands (see :meth:`Simulator.result`)."""
    world = sim.world.scene_with(sim.scene, list(range(len(sim.world.obstacles))))
    ws = world.workspace
    o = world.obstacles
    site = _core.Site(ws.width, ws.height, world.effective_clearance, list(map(tuple, o.circles)), o.polygons)
    executed = _executed(sim, world, site)
    best = None
    if offline:
        from beadpath.api import plan

        best = plan(world, sim.planner, **sim.options)
    sensor = sim.events.sensor
    return SimulationResult(
        outcome=sim.outcome or "running",
        reason=sim.reason,
        planner=sim.planner,
        strategy=sim.strategy,
        scene=sim.scene,
        world=world,
        executed=executed,
        initial=list(sim.initial),
        changes=list(sim.changes),
        obstacles=list(sim.world.obstacles),
        offline=best,
        printed_length=sim.s,
        replans=sim.replans,
        plan_s=sim.plan_s,
        run_s=sim.run_s,
        sensor=None if sensor is None else sensor.model_dump(),
        lookahead=sim.events.lookahead,
        speed=sim.events.speed,
        printed_world=_printed_world(sim),
    )


def _printed_world(sim: Simulator) -> Scene | None:
    """A stopped print's site while it printed: every obstacle but those that came when
    it stopped or later (``None`` unless it stopped)."""
    if sim.outcome != "stopped":
        return None
    at = sim.s - SAME
    ids = [t.id for t in sim.world.obstacles if t.appears_at is not None and t.appears_at < at]
    return sim.world.scene_with(sim.scene, ids)


def _executed(sim: Simulator, world: Scene, site: Any) -> PlanResult:
    """The executed path as a plan on ``world``: leg ``j`` the pieces printed of it,
    ``exact`` when printed to its goal."""
    by_leg: dict[int, list[Any]] = {}
    for e, leg in sim.printed:
        by_leg.setdefault(leg, []).append(e)
    n = sim.n_legs
    last = max(by_leg, default=-1)
    legs_in: list[tuple[np.ndarray, tuple[float, float], tuple[float, float]]] = []
    order = sorted(by_leg)
    for j in order:
        elements = by_leg[j]
        start = sim.vertices[j]
        whole = j < last or sim.outcome == "completed"
        goal = sim.vertices[(j + 1) % len(sim.vertices)] if whole else end_of(elements[-1])
        legs_in.append((pack(elements), tuple(start), tuple(goal)))
    reports, _ = site.report(legs_in, sim.resolution) if legs_in else ([], {})
    legs: list[LegResult] = []
    stats = {"expansions": 0, "samples": 0, "iterations": 0, "nodes": 0, "edges": 0, "collision_checks": 0}
    for j in range(n):
        start = tuple(sim.vertices[j])
        goal = tuple(sim.vertices[(j + 1) % len(sim.vertices)])
        if j in by_leg:
            k = order.index(j)
            points, metrics = reports[k]
            whole = j < last or sim.outcome == "completed"
            elements = [e.to_dict() for e in by_leg[j]]
        else:
            points, metrics, whole, elements = np.zeros((0, 2)), None, False, []
        if j in by_leg:
            # printed to its goal, or to where the print stopped (its goal then)
            goal = goal if whole else legs_in[order.index(j)][2]
            why = "" if whole else f"printed up to where the print stopped: {sim.reason}"
            legs.append(LegResult(j, start, goal, "exact", why, points, elements, metrics, dict(stats), 0.0))
        else:
            why = f"not printed to its end: {sim.reason}" if sim.reason else "not printed to its end"
            legs.append(
                LegResult(
                    j, start, goal, "failed", why, np.zeros((0, 2)), [], None, dict(stats), 0.0, cause=""
                )
            )
    total = site.report(legs_in, sim.resolution)[1] if legs_in else {}
    status = "exact" if sim.outcome == "completed" else "failed"
    return PlanResult(
        status, sim.planner, {}, sim.seed, sim.resolution, legs, dict(total), 0.0, world, "none", None
    )
