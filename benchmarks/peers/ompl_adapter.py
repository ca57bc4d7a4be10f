"""OMPL (BSD; ``ompl`` on PyPI, nanobind bindings) with a validity checker written the way an
OMPL user writes one in Python.

- State space: ``RealVectorStateSpace(2)`` bounded by the workspace.
- ``StateValidityChecker``: a Python callable: the state is valid when its distance to every
  obstacle is at least radius + clearance. numpy over all obstacles for up to
  :data:`KDTREE_FROM` obstacles, ``scipy.spatial.cKDTree`` above (when all radii are equal
  and scipy is installed) - whichever a user would find faster.
- Motion validation: OMPL's default ``DiscreteMotionValidator``: the segment is checked at
  states spaced :data:`CHECK_SPACING_MM` apart (``setStateValidityCheckingResolution`` =
  spacing / maximum extent; 11.3 mm is OMPL's default 1 % of the paper's 800 x 800
  workspace, kept as an absolute spacing when the workspace grows). Between two checks a
  motion can dip into an obstacle's clearance: the measured minimum clearance shows how
  much.
- One ``SpaceInformation`` per scene (part of the end-to-end time), one ``SimpleSetup`` and
  planner object per leg; raw solution paths, no simplification (as beadpath returns them).
- Termination: RRT and RRTConnect stop at the first exact solution or after the task's
  ``max_iter`` iterations (counted by a Python termination condition, which OMPL's loops
  evaluate once per iteration) or ``time_cap_s``; PRM stops at its first solution (cost
  threshold infinity); PRMstar, RRTstar, InformedRRTstar and BITstar run for the task's
  ``anytime_s`` per leg and return their best path (path-length objective).
- Seeding: ``RNG.setSeed`` once per process (OMPL allows no reseeding), so repeated runs
  are different random runs; medians over runs are reported.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .common import Outcome, Task, Tool, timer

NAME = "ompl"

#: Spacing (mm) of the states OMPL's discrete motion validator checks along a motion.
CHECK_SPACING_MM = 0.01 * math.hypot(800.0, 800.0)

#: Obstacle count from which the validity checker uses a KD-tree instead of numpy.
KDTREE_FROM = 512

#: RRT / RRT-Connect range (mm): beadpath's and the paper's ``expand_dis``.
RANGE_MM = 20.0

#: OMPL planners benchmarked, with their termination kind.
PLANNERS: dict[str, str] = {
    "RRT": "first",
    "RRTConnect": "first",
    "PRM": "first",
    "RRTstar": "anytime",
    "InformedRRTstar": "anytime",
    "BITstar": "anytime",
    "PRMstar": "anytime",
}

_SEEDED = False


def available() -> tuple[bool, str]:
    """Whether the OMPL Python bindings import (and their version)."""
    try:
        from ompl import base, geometric, util  # noqa: F401
    except Exception as exc:
        return False, f"import failed: {exc}"
    from importlib.metadata import version

    return True, version("ompl")


def _setup_once(seed: int) -> None:
    global _SEEDED
    from ompl import util as ou

    if not _SEEDED:
        ou.setLogLevel(ou.LOG_NONE)
        ou.RNG.setSeed(int(seed) + 1)
        _SEEDED = True


def validity_checker(task: Task) -> Any:
    """The Python ``isValid(state)`` an OMPL user writes for the task's circles."""
    circles = task.scene.circles_array()
    c = task.scene.effective_clearance
    if len(circles) == 0:
        return lambda state: True
    xs = np.ascontiguousarray(circles[:, 0])
    ys = np.ascontiguousarray(circles[:, 1])
    reach = circles[:, 2] + c
    uniform = bool(np.all(reach == reach[0]))
    if len(circles) >= KDTREE_FROM and uniform:
        try:
            from scipy.spatial import cKDTree
        except ImportError:
            cKDTree = None  # noqa: N806
        if cKDTree is not None:
            tree = cKDTree(circles[:, :2])
            r0 = float(reach[0])

            def is_valid_tree(state: Any) -> bool:
                d, _ = tree.query((state[0], state[1]))
                return bool(d >= r0)

            return is_valid_tree
    reach2 = reach * reach

    def is_valid(state: Any) -> bool:
        x = state[0]
        y = state[1]
        return bool(np.all((xs - x) ** 2 + (ys - y) ** 2 >= reach2))

    return is_valid


def _space_information(task: Task) -> Any:
    from ompl import base as ob

    ws = task.scene.workspace
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, 0.0)
    bounds.setHigh(0, float(ws.width))
    bounds.setLow(1, 0.0)
    bounds.setHigh(1, float(ws.height))
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(validity_checker(task))
    si.setStateValidityCheckingResolution(CHECK_SPACING_MM / space.getMaximumExtent())
    si.setup()
    return space, si


def _make_planner(name: str, si: Any) -> Any:
    from ompl import geometric as og

    p = getattr(og, name)(si)
    if name in ("RRT", "RRTConnect"):
        p.setRange(RANGE_MM)
    if name == "RRT":
        p.setGoalBias(0.05)
    if name == "PRM":
        p.setMaxNearestNeighbors(10)
    return p


def _tool(name: str, kind: str) -> Tool:
    def run(task: Task) -> Outcome:
        from ompl import base as ob
        from ompl import geometric as og

        _setup_once(task.seed)
        t0 = timer()
        space, si = _space_information(task)
        plan = 0.0
        paths: list[np.ndarray | None] = []
        iters: list[int] = []
        statuses: list[str] = []
        max_iter = int(task.params.get("max_iter", 500))
        cap = float(task.params.get("time_cap_s", 10.0))
        budget = float(task.params.get("anytime_s", 0.5))
        for a, b in task.legs:
            ss = og.SimpleSetup(si)
            start = space.allocState()
            goal = space.allocState()
            start[0], start[1] = a
            goal[0], goal[1] = b
            ss.setStartAndGoalStates(start, goal)
            obj = ob.PathLengthOptimizationObjective(si)
            if kind == "first":
                obj.setCostThreshold(ob.Cost(math.inf))
            ss.setOptimizationObjective(obj)
            ss.setPlanner(_make_planner(name, si))
            count = [0]
            q0 = timer()
            if kind == "first":
                deadline = q0 + cap

                def stop(count: list[int] = count, deadline: float = deadline) -> bool:
                    count[0] += 1
                    return count[0] > max_iter or timer() > deadline

                ptc = ob.PlannerTerminationCondition(stop)
                if name == "PRM":
                    ptc = ob.timedPlannerTerminationCondition(cap)
                status = ss.solve(ptc)
            else:
                status = ss.solve(budget)
            plan += timer() - q0
            statuses.append(str(status))
            iters.append(count[0] if kind == "first" and name != "PRM" else -1)
            if ss.haveExactSolutionPath():
                states = ss.getSolutionPath().getStates()
                paths.append(np.array([(s[0], s[1]) for s in states], dtype=np.float64))
            else:
                paths.append(None)
        e2e = timer() - t0
        info: dict[str, Any] = {"statuses": statuses, "check_spacing_mm": CHECK_SPACING_MM}
        if kind == "first" and name != "PRM":
            info["iterations"] = sum(i - 1 for i in iters)
            info["max_iter"] = max_iter
        else:
            info["time_per_leg_s"] = budget if kind == "anytime" else None
        return Outcome(paths=paths, e2e_s=e2e, plan_s=plan, info=info)

    def supports(task: Task) -> bool:
        if task.group == "headline":
            return True
        if task.group == "obstacles":
            return kind == "first"
        return False

    return Tool(
        name=f"OMPL {name}",
        family="sampling",
        run=run,
        supports=supports,
        skip_reason=lambda task: "continuous planners: headline and obstacle-scaling tasks only",
    )


def tools() -> list[Tool]:
    """One tool per OMPL planner in :data:`PLANNERS` that the bindings expose."""
    from ompl import geometric as og

    return [_tool(n, k) for n, k in PLANNERS.items() if hasattr(og, n)]
