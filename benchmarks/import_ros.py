"""Importing a 4000 x 4000 ROS map (issue 15's target: under 0.5 s), beside the obvious way
with shapely alone, and planning a 10-leg structure across it with ``tangent``.

A floor of rooms as a SLAM run leaves it (walls with doors, furniture, clutter, unknown
space round the building) is written once with numpy + Pillow (PGM, map_saver's values).
Then, alternately, round after round in one process:

- ``beadpath``: :func:`beadpath.io.ros_map.load_ros_map` on the whole map;
- ``shapely``: the obvious import: Pillow + numpy thresholds (map_server's rule, unknown
  as obstacle), one ``shapely.box`` per obstacle cell and ``shapely.union_all``. That
  takes minutes on the whole map, so it runs on a ``--crop`` x ``--crop`` window of it,
  and ``beadpath`` runs on the same window too (``beadpath crop``): the ratio is on the
  same cells.

``python -m benchmarks.import_ros --rounds 5`` prints lines ``LABEL ... in X ms``; ``--plan``
also plans a 10-leg open structure across the map with ``tangent`` (issue 15's target:
under 50 ms; the map's raster becomes some 21,000 rectangles).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

FREE, OCCUPIED, UNKNOWN = 254, 0, 205


def floor_map(size: int, seed: int = 0) -> np.ndarray:
    """The image (rows top first) of a floor of rooms, ``size`` x ``size`` cells."""
    rng = np.random.default_rng(seed)
    img = np.full((size, size), UNKNOWN, np.uint8)
    a, b = size // 10, size - size // 10
    img[a:b, a:b] = FREE
    step = max(40, size // 16)
    for k in range(a, b + 1, step):  # walls 3 cells thick, a door in each room's wall
        img[k : k + 3, a:b] = OCCUPIED
        img[a:b, k : k + 3] = OCCUPIED
    for k in range(a, b, step):
        for m in range(a, b, step):
            img[k + step // 2 : k + step // 2 + 20, m : m + 3] = FREE
            img[k : k + 3, m + step // 2 : m + step // 2 + 20] = FREE
    for _ in range(size // 4):  # furniture
        y, x = rng.integers(a, b - 30, 2)
        h, w = rng.integers(4, 25, 2)
        img[y : y + h, x : x + w] = OCCUPIED
    noise = rng.random((b - a, b - a)) < 0.002  # clutter: single cells
    img[a:b, a:b][noise] = OCCUPIED
    return img


def write(directory: Path, name: str, img: np.ndarray) -> Path:
    from PIL import Image

    Image.fromarray(img).save(directory / f"{name}.pgm")
    yaml = directory / f"{name}.yaml"
    yaml.write_text(
        f"image: {name}.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    return yaml


def shapely_import(yaml: Path) -> object:
    """The obvious way: threshold with numpy, a box per obstacle cell, their union."""
    import shapely
    from PIL import Image

    img = np.asarray(Image.open(yaml.with_suffix(".pgm")), dtype=np.float64)
    p = (255.0 - img) / 255.0
    obstacle = ~(p < 0.196)  # occupied or unknown
    rows, cols = np.nonzero(obstacle[::-1])
    r = 50.0
    return shapely.union_all(shapely.box(cols * r, rows * r, (cols + 1) * r, (rows + 1) * r))


def plan_across(yaml: Path, size: int, time_limit: float) -> tuple[float, str, int]:
    """``tangent`` on a 10-leg structure through the rooms' doors: (ms, status, obstacles)."""
    import beadpath as bp
    from beadpath.io.model import ImportedStructure, Provenance
    from beadpath.io.ros_map import load_ros_map

    parts = load_ros_map(yaml)
    a, b = size // 10 * 50.0, (size - size // 10) * 50.0
    xs = np.linspace(a + 400, b - 400, 11)
    ys = [a + 400 + (b - a - 800) * (0.3 if i % 2 else 0.7) for i in range(11)]
    verts = tuple((float(x), float(y)) for x, y in zip(xs, ys, strict=True))
    parts.structures.append(ImportedStructure("open", verts, Provenance("bench", "bench", "structure")))
    scene = parts.to_scene(bead_width=40, clearance=30)
    t = time.perf_counter()
    res = bp.plan(scene, planner="tangent", check_overlap=False, time_limit=time_limit)
    return (time.perf_counter() - t) * 1000, res.status, len(scene.primitives().polygons)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", type=int, default=4000, help="map side in cells (default 4000)")
    ap.add_argument("--crop", type=int, default=600, help="window side for the shapely way (default 600)")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--plan", action="store_true", help="also plan 10 legs across the map with tangent")
    ap.add_argument("--time-limit", type=float, default=120.0, help="the plan's time limit (s)")
    args = ap.parse_args(argv)
    from beadpath.io.ros_map import load_ros_map

    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        img = floor_map(args.size)
        full = write(d, "floor", img)
        c0 = args.size // 10
        crop = write(d, "crop", img[c0 : c0 + args.crop, c0 : c0 + args.crop])
        n_obst = int(np.count_nonzero(img != FREE))
        print(f"map {args.size} x {args.size}: {n_obst:,} obstacle cells (occupied + unknown)")
        times: dict[str, list[float]] = {"beadpath": [], "beadpath crop": [], "shapely crop": []}
        runs = {
            "beadpath": lambda: load_ros_map(full),
            "beadpath crop": lambda: load_ros_map(crop),
            "shapely crop": lambda: shapely_import(crop),
        }
        for r in range(args.rounds):
            for label, fn in runs.items():
                t = time.perf_counter()
                fn()
                times[label].append((time.perf_counter() - t) * 1000)
                print(f"round {r + 1} {label} import in {times[label][-1]:.1f} ms")
        med = {k: statistics.median(v) for k, v in times.items()}
        crop_cells = int(np.count_nonzero(img[c0 : c0 + args.crop, c0 : c0 + args.crop] != FREE))
        print(f"median: beadpath {args.size}^2 {med['beadpath']:.1f} ms (target < 500 ms)")
        print(
            f"median on the {args.crop}^2 window ({crop_cells:,} obstacle cells): beadpath "
            f"{med['beadpath crop']:.1f} ms, shapely {med['shapely crop']:.1f} ms, "
            f"ratio {med['shapely crop'] / med['beadpath crop']:.0f}x"
        )
        per_cell = med["shapely crop"] / max(crop_cells, 1)
        print(
            f"shapely on the whole map, extrapolated linearly (a lower bound: the union grows "
            f"faster): {per_cell * n_obst / 1000:.0f} s, {per_cell * n_obst / med['beadpath']:.0f}x beadpath"
        )
        if args.plan:
            ms, status, polys = plan_across(full, args.size, args.time_limit)
            print(f"tangent 10 legs across the map ({polys:,} rectangles): {status} in {ms:.1f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
