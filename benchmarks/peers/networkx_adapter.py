"""networkx (BSD) A* on the grid graph a user builds from the raster: small grids only.

Three graphs from the same occupancy, one per rule set, so every other grid tool has an
independent reference solver on its own rules: ``octile-nocut`` (diagonal sqrt 2, only when
both orthogonal neighbours are free: beadpath's and MovingAI's rules), ``octile-cut``
(scikit-image's) and ``chebyshev-cut`` (pyastar2d's: every move costs 1). The heuristic is
the matching admissible distance (octile, or Chebyshev).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ._grid import run_grid_workflow
from .common import Outcome, Task, Tool

NAME = "networkx"

#: Largest grid (cells) networkx is run on: graph building is pure Python.
MAX_CELLS = 5000


def available() -> tuple[bool, str]:
    """Whether networkx imports (and its version)."""
    try:
        import networkx
    except Exception as exc:
        return False, f"import failed: {exc}"
    return True, networkx.__version__


def build_graph(occ: np.ndarray, rules: str) -> Any:
    """The 8-connected graph of the free cells of ``occ`` under ``rules``."""
    import networkx as nx

    rows, cols = occ.shape
    diag = 1.0 if rules == "chebyshev-cut" else math.sqrt(2.0)
    cut = rules != "octile-nocut"
    g = nx.Graph()
    free = ~occ
    for r in range(rows):
        for c in range(cols):
            if not free[r, c]:
                continue
            g.add_node((r, c))
            if c + 1 < cols and free[r, c + 1]:
                g.add_edge((r, c), (r, c + 1), weight=1.0)
            if r + 1 < rows and free[r + 1, c]:
                g.add_edge((r, c), (r + 1, c), weight=1.0)
            for dc in (-1, 1):
                rr, cc = r + 1, c + dc
                if rr < rows and 0 <= cc < cols and free[rr, cc] and (cut or (free[r, cc] and free[rr, c])):
                    g.add_edge((r, c), (rr, cc), weight=diag)
    return g


def _query_for(rules: str) -> Any:
    import networkx as nx

    def h(u: tuple[int, int], v: tuple[int, int]) -> float:
        dr, dc = abs(u[0] - v[0]), abs(u[1] - v[1])
        if rules == "chebyshev-cut":
            return float(max(dr, dc))
        return float(max(dr, dc) + (math.sqrt(2.0) - 1.0) * min(dr, dc))

    def query(g: Any, s: tuple[int, int], t: tuple[int, int]) -> tuple[np.ndarray | None, float]:
        try:
            path = nx.astar_path(g, s, t, heuristic=h, weight="weight")
        except (nx.NetworkXNoPath, nx.NodeNotFound):
            return None, float("inf")
        return np.asarray(path, dtype=np.int64), float(nx.path_weight(g, path, "weight"))

    return query


def _tool(rules: str) -> Tool:
    query = _query_for(rules)

    def run(task: Task) -> Outcome:
        return run_grid_workflow(task, lambda occ: build_graph(occ, rules), query)

    return Tool(
        name=f"networkx A* ({rules})",
        family="grid",
        run=run,
        supports=lambda t: t.group in ("headline", "cells", "search_rate") and t.cells <= MAX_CELLS,
        rules=rules,
        skip_reason=lambda t: f"pure-Python graph: grids up to {MAX_CELLS} cells only",
    )


def tools() -> list[Tool]:
    """networkx A* on the three rule sets."""
    return [_tool("octile-nocut"), _tool("octile-cut"), _tool("chebyshev-cut")]
