"""extremitypathfinder (MIT, PyPI: a visibility graph over polygons, A* on it) on the
circumscribed 16-gon and 64-gon stand-ins of the inflated circles
(:mod:`benchmarks.peers.stand_ins`).

Each run is one worker process (:mod:`benchmarks.peers.epf_worker`, killed at the task's
``peer_cap_s`` and then reported "over cap"): end to end = the stand-ins and
``PolygonEnvironment.store`` (which prepares the visibility graph) + one
``find_shortest_path`` per leg; the query alone is the median of :data:`QUERY_REPS` calls on
the kept environment. The worker's start-up and imports are not counted (the cap counts
them). A task's ``epf_max_vertices`` (the smoke run's) skips it where the stand-ins have
more vertices. Its paths are
measured by the runner and by shapely, as Polyanya's are. extremitypathfinder 2.7 pins
``numpy<2`` (it runs on numpy 2 here): install it with ``pip install --no-deps
extremitypathfinder`` beside networkx (``numba`` speeds it up where it is installed).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .common import Outcome, Task, Tool
from .polyanya_adapter import payload
from .shapely_check import check_paths
from .stand_ins import SIDES
from .worker import run_json

NAME = "extremitypathfinder"

#: Queries per leg on the kept environment.
QUERY_REPS = 3

#: Default hard cap (s) of one run.
CAP_S = 120.0

ROOT = Path(__file__).resolve().parents[2]


def available() -> tuple[bool, str]:
    """Whether extremitypathfinder imports (its version, and whether numba is there)."""
    try:
        import extremitypathfinder  # noqa: F401
    except Exception as exc:
        return False, f"import failed: {exc}"
    from importlib.metadata import version
    from importlib.util import find_spec

    return True, version("extremitypathfinder") + (" with numba" if find_spec("numba") else " without numba")


def _tool(sides: int) -> Tool:
    def run(task: Task) -> Outcome:
        cap = float(task.params.get("peer_cap_s", CAP_S))
        job = payload(task, sides)
        job["reps"] = QUERY_REPS
        ans = run_json([sys.executable, "-m", "benchmarks.peers.epf_worker"], job, cap, cwd=str(ROOT))
        paths = [np.asarray(leg["path"], dtype=np.float64) if leg["found"] else None for leg in ans["legs"]]
        query = sum(leg["query_s"] for leg in ans["legs"])
        ws = task.scene.workspace
        info = {
            "build_s": ans["build_s"],
            "vertices": ans["vertices"],
            "sides": sides,
            "own_length": sum(leg["length"] or 0.0 for leg in ans["legs"]),
            "errors": [leg["error"] for leg in ans["legs"] if leg["error"]],
            "shapely": check_paths(
                task.scene.circles_array(),
                task.scene.effective_clearance,
                paths,
                tolerance=1e-9 * max(ws.width, ws.height),
            ),
        }
        return Outcome(paths=paths, e2e_s=ans["build_s"] + query, plan_s=query, info=info)

    def supports(task: Task) -> bool:
        limit = task.params.get("epf_max_vertices")
        return task.group == "obstacles" and (limit is None or task.obstacles * sides <= limit)

    def skip_reason(task: Task) -> str:
        if task.group != "obstacles":
            return "about a minute per 1,000 stand-in vertices: obstacle-scaling tasks only"
        return f"{task.obstacles * sides:,} stand-in vertices: over the run's limit"

    return Tool(
        name=f"extremitypathfinder {sides}-gon",
        family="exact",
        run=run,
        supports=supports,
        skip_reason=skip_reason,
        separate=True,
    )


def tools() -> list[Tool]:
    """extremitypathfinder on the circumscribed 16-gons and 64-gons."""
    return [_tool(k) for k in SIDES]
