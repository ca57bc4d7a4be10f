"""scikit-image (BSD): ``MCP_Geometric`` and ``route_through_array`` on the numpy raster.

Cost 1 per free cell, ``inf`` for blocked cells (impassable); with ``fully_connected`` the
eight neighbours are used and a move costs the mean of its two cells times its length (1 or
sqrt 2): octile costs. Diagonal moves are not checked against their orthogonal neighbours,
so it cuts corners (rules ``octile-cut``). It is a Dijkstra (no heuristic) that stops when
the goal is settled. ``MCP_Geometric`` is built once per grid and queried per leg;
``route_through_array`` is the one-call convenience that builds it per query.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._grid import run_grid_workflow
from .common import Outcome, Task, Tool, free_memory_bytes

NAME = "scikit-image"


def available() -> tuple[bool, str]:
    """Whether skimage.graph imports (and its version)."""
    try:
        import skimage
        import skimage.graph
    except Exception as exc:
        return False, f"import failed: {exc}"
    return True, skimage.__version__


def _costs(occ: np.ndarray) -> np.ndarray:
    c = np.ones(occ.shape, dtype=np.float64)
    c[occ] = np.inf
    return c


def _mcp_prepare(occ: np.ndarray) -> Any:
    from skimage.graph import MCP_Geometric

    return MCP_Geometric(_costs(occ), fully_connected=True)


def _mcp_query(mcp: Any, s: tuple[int, int], g: tuple[int, int]) -> tuple[np.ndarray | None, float]:
    cum, _ = mcp.find_costs([s], [g])
    cost = float(cum[g])
    if not np.isfinite(cost):
        return None, float("inf")
    return np.asarray(mcp.traceback(g), dtype=np.int64), cost


def _route_query(
    costs: np.ndarray, s: tuple[int, int], g: tuple[int, int]
) -> tuple[np.ndarray | None, float]:
    from skimage.graph import route_through_array

    try:
        path, cost = route_through_array(costs, s, g, fully_connected=True, geometric=True)
    except ValueError:
        return None, float("inf")
    if not np.isfinite(cost):
        return None, float("inf")
    return np.asarray(path, dtype=np.int64), float(cost)


#: Largest grids (cells) for MCP_Geometric and route_through_array: at 4000^2 one run of
#: the closed hexagon already takes 20-30 s on the shared 2-core machine.
MCP_MAX_CELLS = 16_000_000
ROUTE_MAX_CELLS = 1_000_000


def _fits(task: Task) -> bool:
    # costs (8 B) + cumulative costs (8 B) + traceback (8 B) + flat index/offset arrays (~16 B)
    return task.cells * 40 < 0.5 * free_memory_bytes()


def _mcp_run(task: Task) -> Outcome:
    return run_grid_workflow(task, _mcp_prepare, _mcp_query)


def _route_run(task: Task) -> Outcome:
    return run_grid_workflow(task, _costs, _route_query)


def tools() -> list[Tool]:
    """``MCP_Geometric`` (built once per grid) and ``route_through_array`` (per query)."""
    groups = ("headline", "cells", "search_rate", "obstacles")
    return [
        Tool(
            name="skimage MCP_Geometric",
            family="grid",
            run=_mcp_run,
            supports=lambda t: t.group in groups and _fits(t) and t.cells <= MCP_MAX_CELLS,
            rules="octile-cut",
            skip_reason=lambda t: f"over {MCP_MAX_CELLS:,} cells: minutes per run (or memory)",
        ),
        Tool(
            name="skimage route_through_array",
            family="grid",
            run=_route_run,
            supports=lambda t: t.group in ("headline", "cells") and _fits(t) and t.cells <= ROUTE_MAX_CELLS,
            rules="octile-cut",
            skip_reason=lambda t: (
                f"convenience wrapper: headline and grid tasks up to {ROUTE_MAX_CELLS:,} cells"
            ),
        ),
    ]
