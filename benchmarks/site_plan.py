"""Plans on a site scene against plans on the same obstacles written by hand.

A site scene (regions with holes, thick polylines with arcs, a raster) is planned as it
is, and as the hand-written scene of the circles and polygons it becomes
(:mod:`beadpath.primitives`), alternately, in one process; the ratio is the cost of the
site kinds (their lowering, once per plan) over the plan itself.

``python -m benchmarks.site_plan --rounds 7 --planner tangent``
"""

from __future__ import annotations

import argparse
import statistics
import time

import beadpath as bp
import numpy as np
from beadpath.scene import Raster


def site_scene(seed: int = 0) -> bp.Scene:
    """A 12 m x 8 m site: rooms as regions with holes, pipes with bends, a cluttered raster."""
    rng = np.random.default_rng(seed)
    regions = []
    for i in range(6):
        x, y = 1000 + 1800 * i, 5200 + 400 * (i % 2)
        outer = [[x, y], [x + 1200, y], [x + 1200, y + 1500], [x, y + 1500]]
        hole = [[x + 150, y + 150], [x + 1050, y + 150], [x + 1050, y + 1350], [x + 150, y + 1350]]
        regions.append({"outer": outer, "holes": [hole]})
    polylines = []
    for i in range(8):
        x = 800 + 1400 * i
        pts = [[x, 900], [x + 300, 1800], [x + 100, 2700]]
        polylines.append({"points": pts, "width": 80, "bulges": [0.0, 0.35 * (1 if i % 2 else -1)]})
    cells = np.zeros((30, 240), bool)
    for _ in range(120):
        r, c = rng.integers(0, 28), rng.integers(0, 236)
        cells[r : r + 2, c : c + 3] = True
    raster = Raster.of(cells, 50.0, (0.0, 2950.0))
    structure = [[300, 2000], [3550, 4600], [7000, 2300], [10500, 4600], [11700, 7800]]
    return bp.Scene.from_dict(
        {
            "name": "site-bench",
            "workspace": {"width": 12000, "height": 8000},
            "bead_width": 40,
            "structure": {"kind": "open", "vertices": structure},
            "obstacles": {"regions": regions, "polylines": polylines, "rasters": [raster.model_dump()]},
        }
    )


def hand_written(scene: bp.Scene) -> bp.Scene:
    """The same scene with its primitives written as plain circles and polygons."""
    p = scene.primitives()
    data = scene.to_dict()
    data["obstacles"] = {"circles": p.circles.tolist(), "polygons": [q.tolist() for q in p.polygons]}
    return bp.Scene.from_dict(data)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--planner", default="tangent")
    args = ap.parse_args(argv)
    site = site_scene()
    plain = hand_written(site)
    prims = site.primitives()
    print(f"primitives: {len(prims.circles)} circles, {len(prims.polygons)} polygons")
    times: dict[str, list[float]] = {"site": [], "hand-written": []}
    for _ in range(args.rounds):
        for label, scene in (("site", site), ("hand-written", plain)):
            fresh = bp.Scene.from_dict(scene.to_dict())  # no lowering kept from a previous round
            t = time.perf_counter()
            r = bp.plan(fresh, args.planner)
            times[label].append(time.perf_counter() - t)
        status = r.status
    med = {k: statistics.median(v) * 1e3 for k, v in times.items()}
    for k, v in med.items():
        print(f"{k:>12}: median {v:8.2f} ms  min {min(times[k]) * 1e3:8.2f} ms  ({args.planner}, {status})")
    print(f"ratio site / hand-written: {med['site'] / med['hand-written']:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
