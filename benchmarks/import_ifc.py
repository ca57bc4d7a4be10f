"""Time the IFC import (``beadpath.io.ifc.load_ifc``) beside the same cut written the
obvious way with shapely alone (every element meshed by ``ifcopenshell.geom.create_shape``,
the projections of the triangles of an element that meets the band united by
``shapely.union_all``, no clipping), alternated round after round in one process.

``python -m benchmarks.import_ifc [--columns 40x25] [--rounds 5] [--cache DIR]`` writes
(once, with ifcopenshell.api) a 50 m x 30 m floor: a grid of columns (every fifth one
round), walls along the grid lines between them, a slab with openings per bay and beams
overhead, and prints each import's median and minimum and their ratio. Timing is a
report, never a test.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np


def write_floor(path: Path, nx: int, ny: int) -> int:
    import ifcopenshell.api.aggregate
    import ifcopenshell.api.context
    import ifcopenshell.api.feature
    import ifcopenshell.api.geometry
    import ifcopenshell.api.project
    import ifcopenshell.api.root
    import ifcopenshell.api.spatial
    import ifcopenshell.api.unit

    api = ifcopenshell.api
    f = api.project.create_file(version="IFC4")
    proj = api.root.create_entity(f, ifc_class="IfcProject", name="floor")
    api.unit.assign_unit(f, length={"is_metric": True, "raw": "MILLIMETERS"})
    ctx = api.context.add_context(f, context_type="Model")
    body = api.context.add_context(
        f, context_type="Model", context_identifier="Body", target_view="MODEL_VIEW", parent=ctx
    )
    site = api.root.create_entity(f, ifc_class="IfcSite", name="site")
    bld = api.root.create_entity(f, ifc_class="IfcBuilding", name="b")
    st = api.root.create_entity(f, ifc_class="IfcBuildingStorey", name="L0")
    api.aggregate.assign_object(f, relating_object=proj, products=[site])
    api.aggregate.assign_object(f, relating_object=site, products=[bld])
    api.aggregate.assign_object(f, relating_object=bld, products=[st])
    placed: list = []

    def add(cls, name, rep, x, y, z=0.0, yaw=0.0, rot=None):
        e = api.root.create_entity(f, ifc_class=cls, name=name)
        api.geometry.assign_representation(f, product=e, representation=rep)
        m = np.eye(4)
        c, s = np.cos(yaw), np.sin(yaw)
        m[:2, :2] = [[c, -s], [s, c]]
        if rot is not None:
            m[:3, :3] = rot
        m[:3, 3] = [x, y, z]
        api.geometry.edit_object_placement(f, product=e, matrix=m, is_si=False)
        placed.append(e)
        return e

    sq = f.create_entity("IfcRectangleProfileDef", ProfileType="AREA", XDim=300.0, YDim=300.0)
    rd = f.create_entity("IfcCircleProfileDef", ProfileType="AREA", Radius=180.0)
    col_sq = api.geometry.add_profile_representation(f, context=body, profile=sq, depth=3.5)
    col_rd = api.geometry.add_profile_representation(f, context=body, profile=rd, depth=3.5)
    dx, dy = 50_000 / nx, 30_000 / ny
    for i in range(nx):
        for j in range(ny):
            x, y = (i + 0.5) * dx, (j + 0.5) * dy
            add("IfcColumn", f"C{i}.{j}", col_rd if (i + j) % 5 == 0 else col_sq, x, y)
            if j % 3 == 0 and i + 1 < nx:
                wall = api.geometry.add_wall_representation(
                    f, context=body, length=(dx - 600) / 1000, height=3.0, thickness=0.15
                )
                add("IfcWall", f"W{i}.{j}", wall, x + 300, y - 75)
    for i in range(nx // 5):
        w = 50_000 / (nx // 5)
        outline = [(0, 0), (w / 1000 - 0.2, 0), (w / 1000 - 0.2, 1.0), (0, 1.0)]
        rep = api.geometry.add_slab_representation(f, context=body, depth=0.1, polyline=outline)
        slab = add("IfcSlab", f"bench{i}", rep, i * w, 100, 900)
        hole = f.create_entity("IfcRectangleProfileDef", ProfileType="AREA", XDim=300.0, YDim=300.0)
        orep = api.geometry.add_profile_representation(f, context=body, profile=hole, depth=0.5)
        api.feature.add_feature(
            f, feature=add("IfcOpeningElement", "o", orep, i * w + w / 2, 600, 700), element=slab
        )
        placed.pop()
    beam = f.create_entity("IfcRectangleProfileDef", ProfileType="AREA", XDim=300.0, YDim=500.0)
    brep = api.geometry.add_profile_representation(f, context=body, profile=beam, depth=30.0)
    along_y = [[1, 0, 0], [0, 0, 1], [0, -1, 0]]  # the extrusion (local z) along world y
    for i in range(nx):
        add("IfcBeam", f"B{i}", brep, (i + 0.5) * dx, 0, 3400, rot=along_y)  # overhead: 3250..3550 mm
    api.spatial.assign_container(f, relating_structure=st, products=placed)
    f.write(str(path))
    return len(placed)


def shapely_only(path: Path, z0: float, z1: float) -> int:
    """The obvious cut: every element meshed; one whose mesh meets the band: the projections
    of its triangles (but the vertical ones) united (no clipping, no sections)."""
    import ifcopenshell
    import ifcopenshell.geom
    import shapely

    model = ifcopenshell.open(str(path))
    settings = ifcopenshell.geom.settings()
    settings.set("use-world-coords", True)
    n = 0
    for e in model.by_type("IfcElement"):
        if e.is_a("IfcOpeningElement") or not e.Representation:
            continue
        geom = ifcopenshell.geom.create_shape(settings, e).geometry
        v = np.asarray(geom.verts).reshape(-1, 3) * 1000
        tri = v[np.asarray(geom.faces).reshape(-1, 3)]
        if not (v[:, 2].max() > z0 and v[:, 2].min() < z1):
            continue
        polys = shapely.polygons(tri[:, :, :2])
        fp = shapely.union_all(polys[shapely.area(polys) > 1e-9])
        n += not fp.is_empty
    return n


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--columns", default="40x25", help="the column grid, NXxNY (default 40x25)")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--cache", type=Path, default=None, help="keep the model in DIR")
    args = ap.parse_args(argv)
    nx, ny = (int(v) for v in args.columns.lower().split("x"))
    from beadpath.io.ifc import load_ifc

    with tempfile.TemporaryDirectory() as tmp:
        d = args.cache or Path(tmp)
        d.mkdir(parents=True, exist_ok=True)
        path = d / f"floor_{nx}x{ny}.ifc"
        if not path.exists():
            t = time.perf_counter()
            write_floor(path, nx, ny)
            print(f"wrote {path} in {time.perf_counter() - t:.1f} s")
        runs = {
            "beadpath": lambda: len(load_ifc(path).obstacles),
            "shapely-only": lambda: shapely_only(path, 0, 3000),
        }
        times: dict[str, list[float]] = {k: [] for k in runs}
        counts = {}
        for _ in range(args.rounds):
            for label, fn in runs.items():
                t = time.perf_counter()
                counts[label] = fn()
                times[label].append((time.perf_counter() - t) * 1000)
        size = path.stat().st_size
    print(f"{nx}x{ny} columns, {size / 1e6:.1f} MB; footprints: {counts}")
    for label, ts in times.items():
        print(f"{label:>13}: median {statistics.median(ts):8.1f} ms  min {min(ts):8.1f} ms  n={len(ts)}")
    ratio = statistics.median(times["beadpath"]) / statistics.median(times["shapely-only"])
    print(f"ratio beadpath / shapely-only (medians): {ratio:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
