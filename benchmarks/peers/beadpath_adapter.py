"""beadpath itself: every registered planner through ``bp.plan``, ``bp.grid_path`` on
the same numpy raster the grid peers get (for the same-problem cross-check), and
``tangent``'s query on a prepared site (:mod:`benchmarks.peers.site_query`, the
counterpart of Polyanya's query on its kept mesh).

The registry is read at run time, so planners added later are benchmarked without edits:
a planner with a ``grid_size`` parameter is a grid planner (run on the ``cells`` tasks at
the task's cell size); one with ``max_iter`` gets the task's iteration cap when it sets one.
"""

from __future__ import annotations

from typing import Any

import beadpath as bp
import numpy as np

from . import site_query
from ._grid import run_grid_workflow
from .common import Outcome, Task, Tool, timer

NAME = "beadpath"


def available() -> tuple[bool, str]:
    """beadpath is always available (it is the package under test)."""
    return True, bp.__version__


def _params_for(info: bp.PlannerInfo, task: Task) -> dict[str, Any]:
    names = {p.name for p in info.params}
    params: dict[str, Any] = {}
    if "grid_size" in names:
        params["grid_size"] = task.grid_size
    for key, value in task.params.get("beadpath", {}).get(info.name, {}).items():
        if key in names:
            params[key] = value
    if "max_iter" in names and "max_iter" in task.params:
        params["max_iter"] = task.params["max_iter"]
    return params


def _plan_tool(info: bp.PlannerInfo) -> Tool:
    is_grid = any(p.name == "grid_size" for p in info.params)

    def run(task: Task) -> Outcome:
        params = _params_for(info, task)
        t0 = timer()
        result = bp.plan(task.scene, info.name, seed=task.seed, **params)
        e2e = timer() - t0
        paths = [leg.points if leg.status == "exact" else None for leg in result.legs]
        stats: dict[str, float] = {}
        for leg in result.legs:
            for k, v in leg.stats.items():
                if isinstance(v, (int, float)):
                    stats[k] = stats.get(k, 0) + v
        return Outcome(
            paths=paths,
            e2e_s=e2e,
            plan_s=sum(leg.runtime_s for leg in result.legs),
            elements=[leg.elements if leg.status == "exact" else None for leg in result.legs],
            info={
                "setup_s": result.setup_s,
                "core_runtime_s": result.runtime_s,
                "params": result.params,
                "stats": stats,
                "statuses": [leg.status for leg in result.legs],
                "reasons": [leg.reason for leg in result.legs if leg.status != "exact"],
            },
        )

    def supports(task: Task) -> bool:
        if task.group == "search_rate":
            return False
        if task.group == "cells":
            return is_grid
        return True

    return Tool(
        name=f"beadpath {info.name}",
        family="grid" if is_grid else ("sampling" if info.randomized else "exact"),
        run=run,
        supports=supports,
        skip_reason=lambda task: "continuous planner: not part of the grid-size scaling",
    )


def _grid_path_tool(planner: str) -> Tool:
    """The raw-grid search on the peers' raster, the way a user with many queries runs it:
    ``bp.GridMap(occupancy)`` once (part of the end-to-end time), then one ``path`` per
    leg (the planning time), so a query costs what it visits, not the grid size."""

    def run(task: Task) -> Outcome:
        expansions: list[int] = []

        def query(
            grid: bp.GridMap, s: tuple[int, int], g: tuple[int, int]
        ) -> tuple[np.ndarray | None, float]:
            r = grid.path(s, g, planner=planner)
            expansions.append(r.expansions)
            return r.cells, r.cost

        out = run_grid_workflow(task, bp.GridMap, query)
        if "repeat_plan_s" in out.info:
            expansions.pop()  # the repeated query: the same search again
        out.info["expansions"] = sum(expansions)
        return out

    return Tool(
        name=f"beadpath grid_path {planner}",
        family="grid",
        run=run,
        supports=lambda task: task.group in ("headline", "cells", "search_rate"),
        rules="octile-nocut",
        skip_reason=lambda task: "raw-grid search: not part of the obstacle scaling",
    )


def _site_tool() -> Tool:
    return Tool(
        name=site_query.TOOL_NAME,
        family="exact",
        run=site_query.run,
        supports=lambda task: task.group == "obstacles",
        skip_reason=lambda task: "prepared-site query: the obstacle scaling only",
    )


def tools() -> list[Tool]:
    """``beadpath <planner>`` for every registered planner, then ``beadpath grid_path``
    A* and Dijkstra on the peers' raster, then ``tangent`` on a prepared site."""
    out = [_plan_tool(info) for info in bp.planners()]
    out += [_grid_path_tool("astar"), _grid_path_tool("dijkstra"), _site_tool()]
    return out
