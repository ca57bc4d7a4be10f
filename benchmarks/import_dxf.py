"""Time the DXF importer on a 50 m x 30 m floor plan of 2,000 entities (issue 15's target:
under 1 s), beside the same import written the obvious way with shapely alone.

``python -m benchmarks.import_dxf [--rounds N] [--entities N] [--out DIR]`` writes the plan
once (ezdxf, metres, ``$INSUNITS`` 6) into DIR, then times, alternating round after round:

- ``beadpath``: ``beadpath.io.dxf.load_dxf`` (read, blocks, curves outside within 0.5 mm,
  even-odd holes, provenance);
- ``shapely``: ezdxf's reader, INSERTs expanded by ``virtual_entities``, each entity turned
  into a shapely geometry through ``ezdxf.path`` flattening (circles ``Point.buffer``, open
  shapes ``LineString.buffer`` by half their width, hatches with their holes), scaled to mm
  (no outside guarantee, no provenance, no nesting of outlines);
- ``read``: ``ezdxf.readfile`` alone, which both pay.

It prints ``CASE ... in X ms`` lines and a summary of medians and the ratio.
"""

from __future__ import annotations

import argparse
import math
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np


def write_plan(path: Path, entities: int = 2000, seed: int = 3) -> dict[str, int]:
    """A 50 m x 30 m plan (metres): outer walls with rooms as holes, a column grid as
    circles and as block inserts (rotated, scaled), pipes with widths and bulges, lines,
    arcs, ellipses, splines and hatches, plus dimensions and text to ignore."""
    import ezdxf
    from ezdxf.math import closed_uniform_bspline

    rng = np.random.default_rng(seed)
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = 6
    msp = doc.modelspace()
    col = doc.blocks.new("COL")
    col.add_lwpolyline([(-0.2, -0.2), (0.2, -0.2), (0.2, 0.2), (-0.2, 0.2)], close=True)
    col.add_circle((0, 0), 0.1)
    counts: dict[str, int] = {}

    def add(kind: str) -> None:
        counts[kind] = counts.get(kind, 0) + 1

    msp.add_lwpolyline([(0, 0), (50, 0), (50, 30), (0, 30)], close=True, dxfattribs={"layer": "WALLS"})
    add("LWPOLYLINE")
    for i in range(5):
        for j in range(3):
            x0, y0 = 0.3 + i * 9.9, 0.3 + j * 9.9
            room = [(x0, y0), (x0 + 9.6, y0), (x0 + 9.6, y0 + 9.6), (x0, y0 + 9.6)]
            msp.add_lwpolyline(room, close=True, dxfattribs={"layer": "WALLS"})
            add("LWPOLYLINE")
    n = entities - sum(counts.values())
    kinds = ["CIRCLE", "INSERT", "PIPE", "LINE", "ARC", "ELLIPSE", "SPLINE", "HATCH", "TEXT", "BOX"]
    share = [0.25, 0.15, 0.12, 0.12, 0.06, 0.05, 0.05, 0.05, 0.05, 0.10]
    picks = rng.choice(len(kinds), size=n, p=share)
    for k in picks:
        kind = kinds[k]
        x, y = rng.uniform(1, 49), rng.uniform(1, 29)
        if kind == "CIRCLE":
            msp.add_circle((x, y), rng.uniform(0.05, 0.3), dxfattribs={"layer": "COLUMNS"})
        elif kind == "INSERT":
            s = rng.uniform(0.8, 1.5)
            attrs = {"layer": "COLUMNS", "rotation": rng.uniform(0, 90), "xscale": s, "yscale": s}
            msp.add_blockref("COL", (x, y), dxfattribs=attrs)
        elif kind == "PIPE":
            pts = [(x, y, 0, 0, 0)]
            for _ in range(int(rng.integers(2, 6))):
                x, y = x + rng.uniform(-2, 2), y + rng.uniform(-2, 2)
                pts.append((x, y, 0, 0, rng.choice([0, 0, 0.3, -0.4])))
            msp.add_lwpolyline(pts, format="xyseb", dxfattribs={"layer": "PIPES", "const_width": 0.1})
        elif kind == "LINE":
            msp.add_line(
                (x, y), (x + rng.uniform(-3, 3), y + rng.uniform(-3, 3)), dxfattribs={"layer": "EXIST"}
            )
        elif kind == "ARC":
            a = rng.uniform(0, 360)
            msp.add_arc(
                (x, y), rng.uniform(0.3, 2), a, a + rng.uniform(20, 200), dxfattribs={"layer": "EXIST"}
            )
        elif kind == "ELLIPSE":
            msp.add_ellipse(
                (x, y), (rng.uniform(0.2, 1), rng.uniform(0, 0.5)), 0.5, dxfattribs={"layer": "TANKS"}
            )
        elif kind == "SPLINE":
            a = (np.arange(6) + rng.uniform(-0.2, 0.2, 6)) * math.pi / 3  # a simple blob
            r = rng.uniform(0.5, 0.8, 6)
            bs = closed_uniform_bspline(list(zip(x + r * np.cos(a), y + r * np.sin(a), strict=True)), order=4)
            sp = msp.add_spline(dxfattribs={"layer": "PLANTERS"})
            sp.apply_construction_tool(bs)
            sp.closed = True
        elif kind == "HATCH":
            h = msp.add_hatch(dxfattribs={"layer": "SLABS"})
            h.paths.add_polyline_path([(x, y), (x + 1, y), (x + 1, y + 0.6), (x, y + 0.6)], is_closed=True)
            h.paths.add_edge_path().add_arc((x + 0.5, y + 0.3), 0.15, 0, 360)
        elif kind == "TEXT":
            msp.add_text("note", dxfattribs={"layer": "TEXT"}).set_placement((x, y))
        else:
            w, d = rng.uniform(0.2, 1), rng.uniform(0.2, 1)
            msp.add_lwpolyline(
                [(x, y), (x + w, y), (x + w, y + d), (x, y + d)], close=True, dxfattribs={"layer": "BOXES"}
            )
        add(kind)
    doc.saveas(path)
    counts["total"] = len(msp)
    return counts


def load_beadpath(path: Path) -> int:
    from beadpath.io.dxf import load_dxf

    return len(load_dxf(path).obstacles)


def load_shapely(path: Path, tolerance: float = 0.5) -> int:
    """The obvious conversion: every entity a shapely geometry, in mm."""
    import ezdxf
    from ezdxf import path as dxfpath
    from ezdxf.math import Matrix44
    from shapely.geometry import LineString, Point, Polygon

    doc = ezdxf.readfile(path)
    scale = {4: 1.0, 6: 1000.0}.get(doc.header.get("$INSUNITS", 0), 1.0)
    to_mm = Matrix44.scale(scale, scale, scale)
    dist = tolerance / scale
    out = []

    def entities(layout):
        for e in layout:
            if e.dxftype() == "INSERT":
                yield from entities(e.virtual_entities())
            else:
                yield e

    for e in entities(doc.modelspace()):
        kind = e.dxftype()
        if kind in ("TEXT", "MTEXT", "DIMENSION") or e.dxf.layer.upper() in ("DIMENSIONS", "TEXT"):
            continue
        if kind == "CIRCLE":
            c = to_mm.transform(e.dxf.center)
            out.append(Point(c.x, c.y).buffer(e.dxf.radius * scale))
        elif kind == "HATCH":
            rings = []
            for p in dxfpath.from_hatch(e):
                pts = [(v.x * scale, v.y * scale) for v in p.flattening(dist)]
                rings.append(pts)
            if rings:
                out.append(Polygon(rings[0], rings[1:]))
        else:
            p = dxfpath.make_path(e)
            pts = [(v.x * scale, v.y * scale) for v in p.flattening(dist)]
            closed = kind in ("ELLIPSE", "SPLINE") or bool(getattr(e, "closed", False))
            width = e.dxf.get("const_width", 0.0) * scale if kind == "LWPOLYLINE" else 0.0
            if closed and len(pts) >= 3 and width == 0:
                out.append(Polygon(pts))
            else:
                out.append(LineString(pts).buffer(max(width, 1e-3) / 2))
    return len(out)


def read_only(path: Path) -> int:
    import ezdxf

    return len(ezdxf.readfile(path).modelspace())


CASES = {"beadpath": load_beadpath, "shapely": load_shapely, "read": read_only}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--entities", type=int, default=2000)
    ap.add_argument("--out", type=Path, default=None, help="where the plan is written (default: a temp dir)")
    args = ap.parse_args(argv)
    out = args.out or Path(tempfile.mkdtemp(prefix="import_dxf_"))
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"plan_{args.entities}.dxf"
    counts = write_plan(path, args.entities)
    print(f"plan {path} ({path.stat().st_size / 1e6:.2f} MB): {counts}")
    times: dict[str, list[float]] = {k: [] for k in CASES}
    cpu: dict[str, list[float]] = {k: [] for k in CASES}
    sizes = {}
    for _ in range(args.rounds):
        for name, fn in CASES.items():
            t, c = time.perf_counter(), time.process_time()
            sizes[name] = fn(path)
            ms = (time.perf_counter() - t) * 1000
            times[name].append(ms)
            cpu[name].append((time.process_time() - c) * 1000)
            print(f"CASE {name} ({sizes[name]} shapes) in {ms:.1f} ms (cpu {cpu[name][-1]:.1f} ms)")
    med = {k: statistics.median(v) for k, v in times.items()}
    print("\nmedian over", args.rounds, "rounds, wall (min) and cpu (min): a loaded machine's wall")
    print("time is the cpu time and the time waiting for a core")
    for k, v in times.items():
        print(
            f"  {k:9s} {med[k]:8.1f} ms  ({min(v):.1f})   "
            f"cpu {statistics.median(cpu[k]):8.1f} ms ({min(cpu[k]):.1f})"
        )
    print(
        f"  beadpath / shapely = {med['beadpath'] / med['shapely']:.2f} (wall), "
        f"{statistics.median(cpu['beadpath']) / statistics.median(cpu['shapely']):.2f} (cpu)"
    )
    print(
        f"  conversion alone (minus the read): beadpath {med['beadpath'] - med['read']:.1f} ms, "
        f"shapely {med['shapely'] - med['read']:.1f} ms"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
