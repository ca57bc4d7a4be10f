"""pyastar2d (MIT, C++ A* with a Python wrapper) on the numpy raster.

Its rules, read from its source (``src/cpp/astar.cpp``): a move into a cell costs that
cell's weight, diagonal or not (so diagonal steps cost 1, not sqrt 2: Chebyshev distance),
and a diagonal move is allowed whatever its two orthogonal neighbours hold (it cuts
corners). Blocked cells get weight ``inf``. Each query allocates and fills cost and parent
arrays of the whole grid, and the wrapper copies the weights (``weights.flatten()``), so
every query pays a cost proportional to the grid. It is cross-checked against networkx on
its own rules (``chebyshev-cut``); its path's octile length is reported beside.
"""

from __future__ import annotations

import numpy as np

from ._grid import run_grid_workflow
from .common import Outcome, Task, Tool

NAME = "pyastar2d"


def available() -> tuple[bool, str]:
    """Whether pyastar2d imports (and its version)."""
    try:
        import pyastar2d  # noqa: F401
    except Exception as exc:
        return False, f"import failed: {exc}"
    from importlib.metadata import version

    return True, version("pyastar2d")


def _prepare(occ: np.ndarray) -> np.ndarray:
    w = np.ones(occ.shape, dtype=np.float32)
    w[occ] = np.inf
    return w


def _query(weights: np.ndarray, s: tuple[int, int], g: tuple[int, int]) -> tuple[np.ndarray | None, float]:
    import pyastar2d

    path = pyastar2d.astar_path(weights, s, g, allow_diagonal=True)
    if path is None:
        return None, float("inf")
    return np.asarray(path, dtype=np.int64), float(len(path) - 1)


def _run(task: Task) -> Outcome:
    return run_grid_workflow(task, _prepare, _query)


def _fits(task: Task) -> bool:
    from .common import free_memory_bytes

    # weights (4 B) + the wrapper's flattened copy (4 B) + costs (4 B) + parents (4 B) per cell
    return task.cells * 16 < 0.5 * free_memory_bytes()


def tools() -> list[Tool]:
    """pyastar2d A* with diagonal moves on the numpy raster."""
    return [
        Tool(
            name="pyastar2d",
            family="grid",
            run=_run,
            supports=lambda t: t.group in ("headline", "cells", "search_rate", "obstacles") and _fits(t),
            rules="chebyshev-cut",
            skip_reason=lambda t: "grid would need more than half the free memory",
        )
    ]
