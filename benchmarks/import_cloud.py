"""Importing a 10^7-point LAS scan into a raster (issue 15's target: under 3 s), beside the
obvious way with shapely alone.

A 50 m x 30 m site is written once with laspy (a floor with range noise, a few hundred
objects: columns, crates, chairs, sampled on their surfaces, and stray points), then,
alternately, round after round in one process:

- ``beadpath``: :func:`beadpath.io.cloud.load_las` (ground estimated, band 50..3000 mm,
  20 mm cells);
- ``shapely``: the obvious import: laspy + numpy for the band (ground given, so it does
  less), one ``shapely.box`` per occupied cell and ``shapely.union_all``. The union of a
  whole site's cells takes minutes, so it runs on the points of a ``--window`` m square of
  the site, and ``beadpath`` runs on a file of the same points too (``beadpath window``).

``python -m benchmarks.import_cloud --rounds 3`` prints lines ``LABEL ... in X ms``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

CELL, BAND = 20.0, (50.0, 3000.0)


def site_points(n: int, seed: int = 0) -> np.ndarray:
    """``n`` points (metres) of a 50 m x 30 m site: 80 % floor, 20 % objects and strays."""
    rng = np.random.default_rng(seed)
    n_floor = int(n * 0.8)
    floor = np.column_stack(
        [rng.uniform(0, 50, n_floor), rng.uniform(0, 30, n_floor), rng.normal(0.0, 0.003, n_floor)]
    )
    n_obj = n - n_floor - 2000
    k = 400
    cx, cy = rng.uniform(1, 49, k), rng.uniform(1, 29, k)
    half = rng.uniform(0.05, 0.6, k)
    tall = rng.uniform(0.1, 2.5, k)
    which = rng.integers(0, k, n_obj)
    side = rng.integers(0, 4, n_obj)
    u = rng.uniform(-1, 1, n_obj)
    h = half[which]
    x = cx[which] + np.where(side < 2, u * h, np.where(side == 2, -h, h))
    y = cy[which] + np.where(side >= 2, u * h, np.where(side == 0, -h, h))
    z = rng.uniform(0, 1, n_obj) * tall[which]
    stray = np.column_stack([rng.uniform(0, 50, 2000), rng.uniform(0, 30, 2000), rng.uniform(0.1, 2.8, 2000)])
    return np.vstack([floor, np.column_stack([x, y, z]), stray])


def write(path: Path, xyz: np.ndarray) -> Path:
    import laspy

    header = laspy.LasHeader(point_format=0, version="1.2")
    header.scales = np.array([0.001, 0.001, 0.001])
    header.offsets = np.zeros(3)
    las = laspy.LasData(header)
    las.x, las.y, las.z = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    las.write(path)
    return path


def shapely_import(path: Path) -> object:
    """The obvious way: the band with numpy, a box per occupied cell, their union."""
    import laspy
    import shapely

    las = laspy.read(path)
    x, y, z = (np.asarray(a) * 1000.0 for a in (las.x, las.y, las.z))
    keep = (z >= BAND[0]) & (z <= BAND[1])
    cells = np.unique(np.column_stack([np.floor(x[keep] / CELL), np.floor(y[keep] / CELL)]), axis=0)
    i, j = cells[:, 0], cells[:, 1]
    return shapely.union_all(shapely.box(i * CELL, j * CELL, (i + 1) * CELL, (j + 1) * CELL))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", type=int, default=10**7, help="points of the scan (default 10^7)")
    ap.add_argument("--window", type=float, default=20.0, help="side (m) of the shapely way's window")
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args(argv)
    from beadpath.io.cloud import load_las

    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        xyz = site_points(args.points)
        full = write(d / "site.las", xyz)
        w = args.window
        part = xyz[(xyz[:, 0] < w) & (xyz[:, 1] < w)]
        window = write(d / "window.las", part)
        print(
            f"scan: {len(xyz):,} points, {full.stat().st_size / 1e6:.0f} MB; "
            f"window {w:g} m: {len(part):,} points"
        )
        runs = {
            "beadpath": lambda: load_las(full, cell=CELL, height=BAND),
            "beadpath window": lambda: load_las(window, cell=CELL, height=BAND, ground=0.0),
            "shapely window": lambda: shapely_import(window),
        }
        times: dict[str, list[float]] = {k: [] for k in runs}
        cells = 0
        for r in range(args.rounds):
            for label, fn in runs.items():
                t = time.perf_counter()
                out = fn()
                times[label].append((time.perf_counter() - t) * 1000)
                print(f"round {r + 1} {label} import in {times[label][-1]:.1f} ms")
                if label == "beadpath window":
                    cells = int(out.obstacles[0].raster.cells.sum())
        med = {k: statistics.median(v) for k, v in times.items()}
        print(f"median: beadpath {len(xyz):,} points {med['beadpath']:.0f} ms (target < 3000 ms)")
        print(
            f"median on the {w:g} m window ({cells:,} occupied cells): "
            f"beadpath {med['beadpath window']:.1f} ms, shapely {med['shapely window']:.1f} ms, "
            f"ratio {med['shapely window'] / med['beadpath window']:.0f}x"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
