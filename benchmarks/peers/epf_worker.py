"""``python -m benchmarks.peers.epf_worker``: one extremitypathfinder run in its own
process (so that the runner can cap it), a JSON task on stdin, a JSON answer on stdout.

Input: ``{"width", "height", "clearance", "sides", "circles", "legs", "reps"}`` as for the
Polyanya program. Output: ``{"build_s", "vertices", "legs": [{"found", "length", "path",
"query_s", "error"}]}``; ``build_s`` is the stand-ins plus ``PolygonEnvironment.store``
(which also prepares the visibility graph), ``query_s`` the median of ``reps``
``find_shortest_path`` calls on the kept environment.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
import warnings
from typing import Any

import numpy as np

from .stand_ins import circumscribed


def run(task: dict[str, Any]) -> dict[str, Any]:
    """Build the environment once, query every leg ``reps`` times."""
    from extremitypathfinder import PolygonEnvironment

    w, h = float(task["width"]), float(task["height"])
    t0 = time.perf_counter()
    polys = circumscribed(np.asarray(task["circles"], dtype=np.float64), task["clearance"], task["sides"])
    holes = [p[::-1] for p in polys]  # extremitypathfinder wants holes clockwise
    env = PolygonEnvironment()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env.store([(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)], holes, validate=False)
    build = time.perf_counter() - t0
    legs = []
    for ax, ay, bx, by in task["legs"]:
        times, path, length, error = [], None, None, None
        for _ in range(max(1, int(task.get("reps", 1)))):
            q0 = time.perf_counter()
            try:
                path, length = env.find_shortest_path((ax, ay), (bx, by))
            except ValueError as exc:  # a vertex inside a stand-in
                error = str(exc)
            times.append(time.perf_counter() - q0)
            if error:
                break
        found = bool(path) and length is not None
        legs.append(
            {
                "found": found,
                "length": float(length) if found else None,
                "path": [[float(x), float(y)] for x, y in path] if found else [],
                "query_s": statistics.median(times),
                "error": error,
            }
        )
    return {"build_s": build, "vertices": int(polys.shape[0] * polys.shape[1]), "legs": legs}


def main() -> int:
    """Read the task, print the answer."""
    print(json.dumps(run(json.loads(sys.stdin.read()))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
