"""Write the slab-scan example: a LAZ scan (laspy) of a 6 m x 4 m concrete slab before the
pour, with rebar chairs (small cylinders) on it, two column starter cages, the slab's
stray points (dust, a passing bird: noise), and the wall to print (wall.geojson, shapely).

The scan is in a local site grid (an engineering CRS in metres, stored in the file) with
the slab's top at z = 112.400 m; SLAB holds every number (metres). Points are sampled on
the surfaces a terrestrial scanner sees, 1 mm quantised (the LAS scale).

    python examples/sites/slab-scan/make_slab_scan.py
"""

from __future__ import annotations

import json
from pathlib import Path

import laspy
import numpy as np
import pyproj
import shapely

HERE = Path(__file__).resolve().parent

SLAB = {
    "size": (6.0, 4.0),  # m
    "top": 112.400,  # the slab's top (m, site height)
    "floor_step": 0.025,  # floor points every 25 mm
    "floor_noise": 0.002,  # m, the scanner's range noise
    "chair_radius": 0.025,  # m
    "chair_height": 0.060,  # m
    "chairs": [(0.8 + 1.1 * i, 0.7 + 1.3 * j) for i in range(5) for j in range(3)],  # centres, m
    "cages": [(1.35, 3.3, 0.3, 0.3, 1.2), (4.65, 0.5, 0.3, 0.3, 1.2)],  # x, y (lower left), w, d, height, m
    "noise": 150,  # stray points in the band, anywhere over the slab
    "seed": 15,
}

# the wall to print (mm, the site grid): along the slab between the rows of chairs
WALL_MM = [(500.0, 1350.0), (5600.0, 1350.0), (5600.0, 3300.0), (2400.0, 3300.0)]

CRS = (
    'ENGCRS["site grid",EDATUM["slab 3 survey point"],CS[Cartesian,3],'
    'AXIS["easting (X)",east,LENGTHUNIT["metre",1]],AXIS["northing (Y)",north,LENGTHUNIT["metre",1]],'
    'AXIS["height (Z)",up,LENGTHUNIT["metre",1]]]'
)


def points(rng: np.random.Generator) -> np.ndarray:
    """The scan's points (n, 3), metres."""
    w, d = SLAB["size"]
    top, step = SLAB["top"], SLAB["floor_step"]
    gx, gy = np.meshgrid(np.arange(0.0, w + 1e-9, step), np.arange(0.0, d + 1e-9, step))
    floor = np.column_stack([gx.ravel(), gy.ravel(), top + rng.normal(0, SLAB["floor_noise"], gx.size)])
    out = [floor]
    r, h = SLAB["chair_radius"], SLAB["chair_height"]
    t, z = np.meshgrid(np.linspace(0, 2 * np.pi, 48, endpoint=False), np.arange(0.005, h + 1e-9, 0.011))
    for cx, cy in SLAB["chairs"]:
        ring = np.column_stack([cx + r * np.cos(t.ravel()), cy + r * np.sin(t.ravel()), top + z.ravel()])
        out.append(ring)
    for x0, y0, cw, cd, ch in SLAB["cages"]:
        # four corner bars and the stirrups of a starter cage, sampled on its outside
        n = 2500
        side = rng.integers(0, 4, n)
        u = rng.uniform(0, 1, n)
        px = np.where(side < 2, x0 + u * cw, np.where(side == 2, x0, x0 + cw))
        py = np.where(side >= 2, y0 + u * cd, np.where(side == 0, y0, y0 + cd))
        out.append(np.column_stack([px, py, top + rng.uniform(0.0, ch, n)]))
    k = SLAB["noise"]
    out.append(np.column_stack([rng.uniform(0, w, k), rng.uniform(0, d, k), top + rng.uniform(0.1, 1.4, k)]))
    return np.vstack(out)


def main() -> None:
    rng = np.random.default_rng(SLAB["seed"])
    xyz = points(rng)
    header = laspy.LasHeader(point_format=6, version="1.4")
    header.add_crs(pyproj.CRS(CRS))
    header.scales = np.array([0.001, 0.001, 0.001])
    header.offsets = np.array([0.0, 0.0, 100.0])
    las = laspy.LasData(header)
    las.x, las.y, las.z = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    las.intensity = rng.integers(200, 4000, len(xyz)).astype(np.uint16)
    las.write(HERE / "slab.laz")
    wall = shapely.LineString(WALL_MM)
    feature = {
        "type": "Feature",
        "properties": {"role": "structure"},
        "geometry": shapely.geometry.mapping(wall),
    }
    text = json.dumps({"type": "FeatureCollection", "features": [feature]}, indent=1)
    (HERE / "wall.geojson").write_text(text + "\n")


if __name__ == "__main__":
    main()
