"""pathfinding (PyPI ``pathfinding``, python-pathfinding, MIT): pure-Python grid A*.

``DiagonalMovement.only_when_no_obstacle`` gives the no-corner-cutting 8-connected moves
with sqrt 2 diagonals (rules ``octile-nocut``, the same problem as beadpath's grid search),
with its default octile heuristic. Small grids only: every node is a Python object.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._grid import run_grid_workflow
from .common import Outcome, Task, Tool, octile_cost

NAME = "pathfinding"

#: Largest grid (cells) python-pathfinding is run on.
MAX_CELLS = 5000


def available() -> tuple[bool, str]:
    """Whether pathfinding imports (and its version)."""
    try:
        import pathfinding  # noqa: F401
        from pathfinding.finder.a_star import AStarFinder  # noqa: F401
    except Exception as exc:
        return False, f"import failed: {exc}"
    from importlib.metadata import version

    return True, version("pathfinding")


def _prepare(occ: np.ndarray) -> Any:
    from pathfinding.core.diagonal_movement import DiagonalMovement
    from pathfinding.core.grid import Grid
    from pathfinding.finder.a_star import AStarFinder

    grid = Grid(matrix=(~occ).astype(np.int8).tolist())
    finder = AStarFinder(diagonal_movement=DiagonalMovement.only_when_no_obstacle)
    return grid, finder


def _query(prepared: Any, s: tuple[int, int], g: tuple[int, int]) -> tuple[np.ndarray | None, float]:
    grid, finder = prepared
    grid.cleanup()
    path, _runs = finder.find_path(grid.node(s[1], s[0]), grid.node(g[1], g[0]), grid)
    if not path:
        return None, float("inf")
    cells = np.asarray([(n.y, n.x) for n in path], dtype=np.int64)
    return cells, octile_cost(cells)


def _run(task: Task) -> Outcome:
    return run_grid_workflow(task, _prepare, _query)


def tools() -> list[Tool]:
    """python-pathfinding A* without corner cutting."""
    return [
        Tool(
            name="pathfinding A*",
            family="grid",
            run=_run,
            supports=lambda t: t.group in ("headline", "cells", "search_rate") and t.cells <= MAX_CELLS,
            rules="octile-nocut",
            skip_reason=lambda t: f"pure-Python nodes: grids up to {MAX_CELLS} cells only",
        )
    ]
