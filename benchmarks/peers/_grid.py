"""The workflow every grid peer shares: rasterise the scene, free the vertex cells, run one
query per leg, turn cells back into world polylines with the given endpoints."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .common import Outcome, Task, cells_to_world, rasterize, timer, world_to_cell

#: A query: (prepared input, start cell, goal cell) -> (cells (k, 2) or None, own cost).
Query = Callable[[Any, tuple[int, int], tuple[int, int]], tuple[np.ndarray | None, float]]


#: On ``search_rate`` tasks a query faster than this is run a second time on the same
#: prepared input (``info["repeat_plan_s"]``, outside the end-to-end time); slower ones
#: are not repeated (their time is their search, and a rerun would double the run).
REPEAT_BELOW_S = 2.0


def run_grid_workflow(task: Task, prepare: Callable[[np.ndarray], Any], query: Query) -> Outcome:
    """Time a grid peer end to end on ``task``.

    ``prepare(occupancy)`` builds the tool's input (weights array, graph, finder object) and
    is part of the end-to-end time; ``query`` runs once per leg and is the planning time.
    On ``search_rate`` tasks the raw occupancy and cells of the task are used instead of a
    raster, and the returned "path" is the cell path itself.
    """
    t0 = timer()
    if task.occupancy is not None:
        occ = task.occupancy
        queries: list[tuple[tuple[int, int], tuple[int, int], Any, Any]] = [
            (task.start_cell, task.goal_cell, None, None)
        ]
    else:
        occ = rasterize(task.scene, task.grid_size)
        queries = []
        for a, b in task.legs:
            s = world_to_cell(a, task.grid_size, occ.shape)
            g = world_to_cell(b, task.grid_size, occ.shape)
            occ[s] = occ[g] = False  # the user frees the cells that hold the vertices
            queries.append((s, g, a, b))
    prepared = prepare(occ)
    plan = 0.0
    paths: list[np.ndarray | None] = []
    costs: list[float] = []
    cells_out: list[np.ndarray | None] = []
    repeat_s = None
    for s, g, a, b in queries:
        q0 = timer()
        cells, cost = query(prepared, s, g)
        dt = timer() - q0
        plan += dt
        if task.occupancy is not None and dt < REPEAT_BELOW_S:
            # the same query again on the same prepared input: what a query costs a user
            # who keeps the tool's map (a first query also pays for fresh memory)
            q0 = timer()
            query(prepared, s, g)
            repeat_s = timer() - q0
        costs.append(cost)
        cells_out.append(cells)
        if cells is None:
            paths.append(None)
        elif a is None:
            paths.append(np.asarray(cells, dtype=np.float64))
        else:
            paths.append(cells_to_world(cells, task.grid_size, a, b))
    e2e = timer() - t0 - (repeat_s or 0.0)  # the repeated query is not part of the workflow
    info: dict[str, Any] = {"_cells": cells_out, "_occ": occ}
    if repeat_s is not None:
        info["repeat_plan_s"] = repeat_s
    return Outcome(paths=paths, e2e_s=e2e, plan_s=plan, costs=costs, info=info)
