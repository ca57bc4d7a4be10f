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
* ``simulation.json``: the outcome, the figures and the obstacles' history.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from beadpath import _core
from beadpath.online.pieces import end_of, pack
from beadpath.scene import Scene
from beadpath.toolpath import LegResult, PlanResult, _jsonable

if TYPE_CHECKING:
    from beadpath.online.simulate import Change, Simulator
    from beadpath.online.world import Tracked

__all__ = ["SIMULATION_FORMAT", "SimulationResult", "build_result"]

#: The ``format`` value of simulation.json.
SIMULATION_FORMAT = "beadpath.simulation/1"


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

    def save(self, out_dir: str | Path) -> dict[str, Path]:
        """Write the files of the module docs into ``out_dir`` (created); their paths."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        paths = dict(self.executed.save(out))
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
    )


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
