"""Time the GeoJSON import (``beadpath.io.import_file``) beside the same import written the
obvious way with shapely alone (``json.load``, ``shapely.geometry.shape`` per feature, a
validity check, coordinates to mm), alternated round after round in one process.

``python -m benchmarks.import_geojson [--features 2000] [--rounds 7] [--crs]`` writes a
50 m x 30 m site of ``--features`` features (a third each: polygons with a hole, lines
with a width, points with a radius) into a temporary file, in plane mm or (``--crs``) in
ETRS89 / UTM 32N metres with the legacy ``crs`` member, and prints the median and
minimum of each import and their ratio. Timing is a report, never a test.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np


def write_site(path: Path, n: int, crs: bool, seed: int = 3) -> None:
    from shapely.geometry import LineString, Point, Polygon, mapping

    rng = np.random.default_rng(seed)
    k, (e0, n0) = (0.001, (691_000.0, 5_335_000.0)) if crs else (1.0, (0.0, 0.0))
    feats = []
    for i in range(n):
        x, y = rng.uniform(0, 50_000), rng.uniform(0, 30_000)
        kind = i % 3
        if kind == 0:
            s = rng.uniform(200, 800)
            outer = [(x, y), (x + s, y), (x + s, y + s), (x, y + s)]
            hole = [(x + s / 4, y + s / 4), (x + s / 2, y + s / 4), (x + s / 2, y + s / 2)]
            g, props = Polygon(outer, [hole]), {"layer": "buildings", "z_max": 2.5 / k / 1000}
        elif kind == 1:
            pts = [(x + 300 * j, y + rng.uniform(-200, 200)) for j in range(5)]
            g, props = LineString(pts), {"layer": "pipes", "width": 80 * k}
        else:
            g, props = Point(x, y), {"layer": "trees", "radius": rng.uniform(50, 400) * k}
        geom = mapping(g)
        geom = json.loads(json.dumps(geom))
        _scale(geom, k, e0, n0)
        feats.append({"type": "Feature", "id": i, "properties": props, "geometry": geom})
    data = {"type": "FeatureCollection", "features": feats}
    if crs:
        data["crs"] = {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::25832"}}
    path.write_text(json.dumps(data))


def _scale(geom: dict, k: float, e0: float, n0: float) -> None:
    def walk(c):
        if isinstance(c[0], (int, float)):
            return [e0 + c[0] * k, n0 + c[1] * k]
        return [walk(v) for v in c]

    geom["coordinates"] = walk(geom["coordinates"])


def shapely_only(path: Path, crs: bool) -> int:
    """The obvious import: every feature through shapely, checked, moved to mm."""
    import shapely
    from shapely.geometry import shape

    data = json.loads(path.read_text())
    k = 1000.0 if crs else 1.0
    out = []
    for f in data["features"]:
        g = shape(f["geometry"])
        if not g.is_valid:
            raise ValueError(shapely.validation.explain_validity(g))
        out.append((shapely.transform(g, lambda xy, k=k: xy * k), f["properties"]))
    return len(out)


def beadpath_import(path: Path) -> int:
    from beadpath.io import import_file

    return len(import_file(path).obstacles)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--features", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--crs", action="store_true", help="UTM metres with a crs member (pyproj)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "site.geojson"
        write_site(path, args.features, args.crs)
        runs = {
            "beadpath": lambda: beadpath_import(path),
            "shapely-only": lambda: shapely_only(path, args.crs),
        }
        times: dict[str, list[float]] = {k: [] for k in runs}
        for _ in range(args.rounds):
            for label, fn in runs.items():
                t = time.perf_counter()
                fn()
                times[label].append((time.perf_counter() - t) * 1000)
        size = path.stat().st_size
    frame = "UTM 32N m (crs member)" if args.crs else "plane mm"
    print(f"{args.features} features, {size / 1e6:.1f} MB, {frame}")
    for label, ts in times.items():
        print(f"{label:>13}: median {statistics.median(ts):8.1f} ms  min {min(ts):8.1f} ms  n={len(ts)}")
    ratio = statistics.median(times["beadpath"]) / statistics.median(times["shapely-only"])
    print(f"ratio beadpath / shapely-only (medians): {ratio:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
