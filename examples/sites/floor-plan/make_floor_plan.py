"""Write floor-plan.dxf with ezdxf: a 12 m x 8 m building site drawn in metres.

Run from the repository root:  python examples/sites/floor-plan/make_floor_plan.py

The numbers below are the truth the example's checks compare against (the test suite and
the README's shapely check import SITE from this file).
"""

from __future__ import annotations

import math
from pathlib import Path

import ezdxf
from ezdxf.math import BSpline

HERE = Path(__file__).resolve().parent
OUT = HERE / "floor-plan.dxf"

#: Everything the drawing holds, in metres (the drawing's unit, $INSUNITS = 6).
SITE = {
    "outer_wall": [(0, 0), (12, 0), (12, 8), (0, 8)],
    "room": [(0.3, 0.3), (11.7, 0.3), (11.7, 7.7), (0.3, 7.7)],
    "columns": [(4.0, 2.3, 0.2), (8.0, 5.6, 0.2)],  # CIRCLEs (x, y, r)
    # block COL-SQ (a 0.3 m square column) inserted: (x, y, rotation deg, scale)
    "square_columns": [(2.6, 5.9, 0.0, 1.0), (6.0, 1.6, 30.0, 1.0), (9.4, 2.4, 45.0, 1.2)],
    # block COL-RND (a round column r 0.15 m) inserted with a non-uniform scale: an ellipse
    "oval_column": (10.4, 6.2, 1.6, 1.0),  # x, y, xscale, yscale
    "existing_wall": ([(1.0, 1.0), (1.0, 3.4), (2.6, 3.4)], 0.15),  # an L, as a thick line
    "pipes": [
        ([(5.0, 7.3), (7.2, 7.3), (7.7, 6.8)], 0.10),
        ([(11.2, 0.8), (11.2, 3.6)], 0.08),
    ],
    # an existing curved wall: an annular sector (inner radius, outer radius, from, to deg)
    "curved_wall": ((6.0, 4.0), 1.8, 2.0, 200.0, 250.0),
    "tank": ((2.4, 6.8), (0.5, 0.0), 0.5),  # ELLIPSE: centre, major axis, ratio
    "planter": [(5.2, 5.0), (6.0, 4.7), (6.6, 5.2), (6.3, 5.9), (5.5, 6.0)],  # closed SPLINE
    # a concrete plinth (HATCH) with a round opening for a drain
    "plinth": ([(8.6, 0.6), (10.2, 0.6), (10.2, 1.4), (8.6, 1.4)], (9.4, 1.0, 0.2)),
    # the wall to print (open LWPOLYLINE on layer STRUCTURE)
    "structure": [(1.8, 1.8), (4.6, 3.4), (7.4, 2.9), (10.6, 4.4), (9.6, 6.8)],
    "workspace": [(0, 0), (12, 0), (12, 8), (0, 8)],
}


def square_column_block(doc):
    blk = doc.blocks.new("COL-SQ")
    blk.add_lwpolyline([(-0.15, -0.15), (0.15, -0.15), (0.15, 0.15), (-0.15, 0.15)], close=True)
    return blk


def main(out: Path = OUT) -> Path:
    doc = ezdxf.new("R2010", setup=True)
    doc.header["$INSUNITS"] = 6  # metres
    for name, color in (
        ("WALLS", 7),
        ("COLUMNS", 1),
        ("EXISTING-WALL", 3),
        ("PIPES", 5),
        ("TANK", 4),
        ("PLANTER", 3),
        ("PLINTH", 8),
        ("STRUCTURE", 6),
        ("WORKSPACE", 2),
        ("DIMENSIONS", 9),
        ("TEXT", 9),
        ("GRID", 9),
    ):
        doc.layers.add(name, color=color)
    msp = doc.modelspace()
    s = SITE
    msp.add_lwpolyline(s["outer_wall"], close=True, dxfattribs={"layer": "WALLS"})
    msp.add_lwpolyline(s["room"], close=True, dxfattribs={"layer": "WALLS"})
    for x, y, r in s["columns"]:
        msp.add_circle((x, y), r, dxfattribs={"layer": "COLUMNS"})
    square_column_block(doc)
    for x, y, rot, k in s["square_columns"]:
        attrs = {"layer": "COLUMNS", "rotation": rot, "xscale": k, "yscale": k}
        msp.add_blockref("COL-SQ", (x, y), dxfattribs=attrs)
    rnd = doc.blocks.new("COL-RND")
    rnd.add_circle((0, 0), 0.15)
    x, y, sx, sy = s["oval_column"]
    msp.add_blockref("COL-RND", (x, y), dxfattribs={"layer": "COLUMNS", "xscale": sx, "yscale": sy})
    pts, width = s["existing_wall"]
    msp.add_lwpolyline(pts, dxfattribs={"layer": "EXISTING-WALL", "const_width": width})
    for pts, width in s["pipes"]:
        msp.add_lwpolyline(pts, dxfattribs={"layer": "PIPES", "const_width": width})
    (cx, cy), r0, r1, a0, a1 = s["curved_wall"]
    b = math.tan(math.radians(a1 - a0) / 4)
    p = [
        (cx + r0 * math.cos(math.radians(a0)), cy + r0 * math.sin(math.radians(a0)), 0.0),
        (cx + r1 * math.cos(math.radians(a0)), cy + r1 * math.sin(math.radians(a0)), b),
        (cx + r1 * math.cos(math.radians(a1)), cy + r1 * math.sin(math.radians(a1)), 0.0),
        (cx + r0 * math.cos(math.radians(a1)), cy + r0 * math.sin(math.radians(a1)), -b),
    ]
    msp.add_lwpolyline(p, format="xyb", close=True, dxfattribs={"layer": "EXISTING-WALL"})
    centre, major, ratio = s["tank"]
    msp.add_ellipse(centre, major, ratio, dxfattribs={"layer": "TANK"})
    spline = msp.add_spline(dxfattribs={"layer": "PLANTER"})
    spline.apply_construction_tool(_closed_spline(s["planter"]))
    spline.closed = True
    ring, (hx, hy, hr) = s["plinth"]
    hatch = msp.add_hatch(color=8, dxfattribs={"layer": "PLINTH"})
    hatch.set_pattern_fill("ANSI31", scale=0.02)
    hatch.paths.add_polyline_path(ring, is_closed=True, flags=ezdxf.const.BOUNDARY_PATH_EXTERNAL)
    hole = hatch.paths.add_edge_path(flags=ezdxf.const.BOUNDARY_PATH_OUTERMOST)
    hole.add_arc((hx, hy), hr, 0, 360)
    msp.add_lwpolyline(s["structure"], dxfattribs={"layer": "STRUCTURE"})
    msp.add_lwpolyline(s["workspace"], close=True, dxfattribs={"layer": "WORKSPACE"})
    # what a real plan also holds, and the import must ignore: grid lines, dimensions, text
    for i, gx in enumerate((0.15, 4.0, 8.0, 11.85)):
        msp.add_line((gx, -0.8), (gx, 8.8), dxfattribs={"layer": "GRID"})
        msp.add_text("ABCD"[i], height=0.3, dxfattribs={"layer": "GRID"}).set_placement((gx, 9.0))
    msp.add_linear_dim(base=(0, -0.5), p1=(0, 0), p2=(12, 0), dxfattribs={"layer": "DIMENSIONS"}).render()
    msp.add_linear_dim(
        base=(-0.5, 0), p1=(0, 0), p2=(0, 8), angle=90, dxfattribs={"layer": "DIMENSIONS"}
    ).render()
    msp.add_text("ROOM 1 (print area)", height=0.25, dxfattribs={"layer": "TEXT"}).set_placement((4.6, 4.4))
    msp.add_text("C1", height=0.2, dxfattribs={"layer": "TEXT"}).set_placement((4.3, 2.3))
    doc.saveas(out)
    return out


def _closed_spline(points):
    """A closed, smooth cubic B-spline whose control polygon is ``points`` (periodic)."""
    from ezdxf.math import closed_uniform_bspline

    bs: BSpline = closed_uniform_bspline(points, order=4)
    return bs


if __name__ == "__main__":
    print(main())
