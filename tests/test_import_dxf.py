"""The DXF importer against drawings written by ezdxf itself.

Geometry is checked against the numbers the drawings were written with, and curves
against ezdxf's own exact points on them (arcs, ellipses, splines, and INSERTs expanded by
ezdxf's ``virtual_entities``, not by the importer's matrix walk): the imported outline
must hold the true shape and stay within the tolerance of it.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ezdxf = pytest.importorskip("ezdxf")
shapely = pytest.importorskip("shapely")

from beadpath.errors import InvalidInputError, SiteFileError  # noqa: E402
from beadpath.io import IMPORTERS, import_file, importer_for  # noqa: E402
from beadpath.io.dxf import MAX_BLOCK_DEPTH, load_dxf, sniff_dxf  # noqa: E402
from ezdxf.math import closed_uniform_bspline  # noqa: E402
from shapely.geometry import LineString, Point, Polygon  # noqa: E402


def _doc(insunits: int | None = 4):
    doc = ezdxf.new("R2010")
    if insunits is not None:
        doc.header["$INSUNITS"] = insunits
    return doc, doc.modelspace()


def _save(doc, tmp_path, name="plan.dxf"):
    path = tmp_path / name
    doc.saveas(path)
    return path


def _geom(ob):
    """The imported obstacle as a shapely geometry (thick polylines without arcs)."""
    if ob.kind == "circle":
        x, y, r = ob.circle
        # circumscribed: the 1024-gon outside the circle
        return Point(x, y).buffer(r / math.cos(math.pi / 1024), quad_segs=256) if r > 0 else Point(x, y)
    if ob.kind in ("polygon", "region"):
        return Polygon(ob.polygon, ob.holes)
    assert ob.kind == "polyline" and not ob.polyline.bulges
    # circumscribed round ends and joins (the buffer's arcs outside the true ones)
    return LineString(ob.polyline.points).buffer(
        ob.polyline.width / 2 / math.cos(math.pi / 256), quad_segs=64
    )


def _dense(points):
    return [(float(p[0]), float(p[1])) for p in points]


def _arc_points(center, r, a0, a1, n=4000):
    t = np.linspace(a0, a1, n)
    return list(zip(center[0] + r * np.cos(t), center[1] + r * np.sin(t), strict=True))


def _true_boundary(e):
    """Dense points exactly on the boundary of an ezdxf entity (in drawing units)."""
    kind = e.dxftype()
    if kind in ("CIRCLE", "ARC", "ELLIPSE"):
        if kind == "ELLIPSE":
            return _dense(e.vertices(np.linspace(e.dxf.start_param, e.dxf.end_param, 8000)))
        if kind == "CIRCLE":
            return _dense(e.vertices(np.linspace(0, 360, 8000)))
        return _dense(e.vertices(np.linspace(e.dxf.start_angle, e.dxf.end_angle, 8000)))
    if kind == "SPLINE":
        return _dense(e.construction_tool().approximate(20000))
    if kind == "LWPOLYLINE":
        out = []
        for part in e.virtual_entities():  # ezdxf's LINE / ARC pieces
            if part.dxftype() == "LINE":
                out += [tuple(part.dxf.start)[:2], tuple(part.dxf.end)[:2]]
            else:  # an ARC runs counter-clockwise: follow the polyline's way
                arc = _dense(part.vertices(np.linspace(part.dxf.start_angle, part.dxf.end_angle, 4000)))
                if out and math.dist(out[-1], arc[-1]) < math.dist(out[-1], arc[0]):
                    arc.reverse()
                out += arc
        return out
    raise AssertionError(kind)


def _hatch_rings(hatch):
    """Dense boundary points of each of a HATCH's paths (ezdxf's construction tools)."""
    rings = []
    for path in hatch.paths:
        pts = []
        if hasattr(path, "vertices"):
            vs = list(path.vertices)
            for i, v in enumerate(vs):
                w = vs[(i + 1) % len(vs)]
                if v[2]:
                    c, a0, a1, r = ezdxf.math.bulge_to_arc(v[:2], w[:2], v[2])
                    if a1 < a0:
                        a1 += 2 * math.pi
                    arc = _arc_points(c, r, a0, a1)
                    pts += arc if v[2] > 0 else arc[::-1]
                else:
                    pts.append((v[0], v[1]))
        else:
            for edge in path.edges:
                kind = type(edge).__name__
                if kind == "LineEdge":
                    pts += [tuple(edge.start), tuple(edge.end)]
                elif kind == "ArcEdge":
                    a0, a1 = math.radians(edge.start_angle), math.radians(edge.end_angle)
                    if a1 <= a0:
                        a1 += 2 * math.pi
                    arc = _arc_points(edge.center, edge.radius, a0, a1)
                    pts += arc if edge.ccw else arc[::-1]
                elif kind == "EllipseEdge":
                    ce = edge.construction_tool()
                    arc = _dense(ce.vertices(ce.params(8000)))
                    pts += arc if edge.ccw else arc[::-1]
                else:
                    pts += _dense(edge.construction_tool().approximate(20000))
        rings.append(pts)
    return rings


def _check_outside(geom, rings, tol, scale=1.0, region=None):
    """``geom`` holds every true boundary point and the true region, and every vertex of
    its boundary lies within ``tol`` (+ the dense sampling's error) of the true boundary."""
    rings = [[(x * scale, y * scale) for x, y in r] for r in rings]
    grown = geom.buffer(1e-6)
    for r in rings:
        pts = shapely.points(np.array(r))
        assert shapely.covers(grown, pts).all(), "a true boundary point lies outside the import"
    if region is not None:
        assert grown.contains(region.buffer(-1e-3))
    truth = shapely.MultiLineString([r + r[:1] for r in rings])
    verts = shapely.get_coordinates(geom.boundary)
    far = shapely.distance(truth, shapely.points(verts)).max()
    assert far <= tol + 1e-3, far


# ---------------------------------------------------------------------------------------
# format detection, units, options


def test_sniff_and_registry(tmp_path):
    doc, msp = _doc()
    msp.add_circle((0, 0), 5)
    path = _save(doc, tmp_path)
    assert sniff_dxf(path.read_bytes()[:4096])
    bin_path = tmp_path / "plan.bin"
    doc.saveas(bin_path, fmt="bin")
    assert sniff_dxf(bin_path.read_bytes()[:4096])
    assert not sniff_dxf(b'{"type": "FeatureCollection"}') and not sniff_dxf(b"")
    assert importer_for(bin_path).name == "dxf" and importer_for(path).name == "dxf"
    assert IMPORTERS["dxf"].extra == "dxf"
    assert import_file(bin_path).obstacles[0].circle == (0, 0, 5)
    with pytest.raises(InvalidInputError, match="default_radius"):
        import_file(path, default_radius=3)


@pytest.mark.parametrize(
    ("code", "units", "factor"), [(4, None, 1.0), (6, None, 1000.0), (1, None, 25.4), (6, "cm", 10.0)]
)
def test_insunits_to_millimetres(tmp_path, code, units, factor):
    doc, msp = _doc(code)
    msp.add_circle((2, 3), 0.5, dxfattribs={"layer": "COL"})
    msp.add_lwpolyline([(0, 0), (4, 0), (4, 1)], dxfattribs={"layer": "PIPE", "const_width": 0.1})
    parts = load_dxf(_save(doc, tmp_path), units=units)
    circle, pipe = parts.obstacles
    assert circle.circle == pytest.approx((2 * factor, 3 * factor, 0.5 * factor))
    assert np.allclose(pipe.polyline.points, [(0, 0), (4 * factor, 0), (4 * factor, factor)])
    assert pipe.polyline.width == pytest.approx(0.1 * factor)
    assert any("overridden" in w for w in parts.warnings) == (units is not None)


def test_unitless_is_mm_with_a_warning_and_unknown_units_are_an_error(tmp_path):
    doc, msp = _doc(0)
    msp.add_circle((2, 3), 1)
    parts = load_dxf(_save(doc, tmp_path))
    assert parts.obstacles[0].circle == (2, 3, 1)
    assert any("$INSUNITS = 0" in w and "millimetres" in w for w in parts.warnings)
    assert load_dxf(_save(doc, tmp_path), units="m").obstacles[0].circle == (2000, 3000, 1000)
    doc.header["$INSUNITS"] = 99
    with pytest.raises(SiteFileError, match=r"invalid \$INSUNITS = 99") as err:
        load_dxf(_save(doc, tmp_path, "bad.dxf"))
    assert err.value.field == "$INSUNITS" and "bad.dxf" in str(err.value)
    assert load_dxf(tmp_path / "bad.dxf", units="mm").obstacles  # the option overrides it


@pytest.mark.parametrize(
    ("opts", "field"),
    [
        ({"tolerance": 0}, "tolerance"),
        ({"line_width": -1}, "line_width"),
        ({"units": "furlong"}, "units"),
        ({"height": (5, 1)}, "height"),
        ({"layers": ["nonsense"]}, "layers[0]"),
        ({"holes": "maybe"}, "holes"),
    ],
)
def test_bad_options(tmp_path, opts, field):
    doc, msp = _doc()
    msp.add_circle((0, 0), 1)
    with pytest.raises(InvalidInputError) as err:
        load_dxf(_save(doc, tmp_path), **opts)
    assert err.value.field == field


def test_missing_extra_names_it(tmp_path, monkeypatch):
    doc, msp = _doc()
    msp.add_circle((0, 0), 1)
    path = _save(doc, tmp_path)
    monkeypatch.setitem(sys.modules, "ezdxf", None)
    with pytest.raises(InvalidInputError, match=r"pip install 'beadpath\[dxf\]'"):
        load_dxf(path)


# ---------------------------------------------------------------------------------------
# entities


def test_entities_layers_and_provenance(tmp_path):
    doc, msp = _doc()
    col = msp.add_circle((100, 200), 30, dxfattribs={"layer": "COLUMNS"})
    wall = msp.add_lwpolyline([(0, 0), (50, 0), (50, 20), (0, 20)], close=True, dxfattribs={"layer": "WALLS"})
    pipe = msp.add_lwpolyline(
        [(0, 100, 0, 0, 0), (300, 100, 0, 0, 0.5), (400, 200)],
        format="xyseb",
        dxfattribs={"layer": "PIPES", "const_width": 12},
    )
    taper = msp.add_lwpolyline([(0, 300, 4, 10), (100, 300, 10, 6), (200, 350)], format="xyse")
    line = msp.add_line((500, 0), (500, 400), dxfattribs={"layer": "EXISTING"})
    arc = msp.add_arc((600, 600), 50, 10, 300, dxfattribs={"layer": "EXISTING"})
    msp.add_text("Room 1", dxfattribs={"layer": "WALLS"})  # annotation: skipped on any layer
    msp.add_line((0, 0), (900, 900), dxfattribs={"layer": "DIMENSIONS"})  # role ignore
    msp.add_linear_dim(base=(0, -50), p1=(0, 0), p2=(50, 0), dxfattribs={"layer": "WALLS"}).render()
    parts = load_dxf(_save(doc, tmp_path), line_width=8)
    by_id = {o.provenance.id: o for o in parts.obstacles}
    assert set(by_id) == {e.dxf.handle for e in (col, wall, pipe, taper, line, arc)}
    c = by_id[col.dxf.handle]
    assert c.kind == "circle" and c.circle == (100, 200, 30)
    assert (c.provenance.item, c.provenance.layer, c.provenance.format) == ("CIRCLE", "COLUMNS", "dxf")
    w = by_id[wall.dxf.handle]
    assert w.kind == "polygon" and w.polygon == ((0, 0), (50, 0), (50, 20), (0, 20))
    p = by_id[pipe.dxf.handle].polyline
    assert p.points == ((0, 100), (300, 100), (400, 200)) and p.width == 12 and p.bulges == (0, 0.5)
    t = by_id[taper.dxf.handle]
    assert t.polyline.width == 10 and "largest" in t.provenance.note  # varying widths: the largest
    ln = by_id[line.dxf.handle].polyline
    assert ln.points == ((500, 0), (500, 400)) and ln.width == 8 and not ln.bulges
    a = by_id[arc.dxf.handle].polyline  # 290 degrees: two arcs of 145
    assert len(a.points) == 3 and a.bulges == pytest.approx([math.tan(math.radians(145) / 4)] * 2)
    assert a.points[0] == pytest.approx(
        (600 + 50 * math.cos(math.radians(10)), 600 + 50 * math.sin(math.radians(10)))
    )
    assert a.points[-1] == pytest.approx(
        (600 + 50 * math.cos(math.radians(300)), 600 + 50 * math.sin(math.radians(300)))
    )


def test_layer_roles_structures_and_workspace(tmp_path):
    doc, msp = _doc()
    msp.add_lwpolyline(
        [(0, 0), (4000, 0), (4000, 3000), (0, 3000)], close=True, dxfattribs={"layer": "Workspace"}
    )
    msp.add_lwpolyline([(500, 500), (1500, 900), (2500, 500)], dxfattribs={"layer": "STRUCTURE"})
    msp.add_lwpolyline([(100, 2000), (600, 2000), (600, 2500)], close=True, dxfattribs={"layer": "print-2"})
    # a chain of LINEs, drawn out of order and partly reversed
    for a, b in (((1000, 1000), (2000, 1000)), ((3000, 2000), (2000, 2000)), ((2000, 1000), (2000, 2000))):
        msp.add_line(a, b, dxfattribs={"layer": "WALL-NEW"})
    msp.add_circle((3500, 2500), 100, dxfattribs={"layer": "COL"})
    parts = load_dxf(_save(doc, tmp_path), layers=["structure=wall-new", "ignore=COL"])
    assert parts.workspace == (0, 0, 4000, 3000)
    assert parts.obstacles == []
    open1, closed, chain = parts.structures
    assert open1.kind == "open" and open1.vertices == ((500, 500), (1500, 900), (2500, 500))
    assert closed.kind == "closed" and closed.vertices == ((100, 2000), (600, 2000), (600, 2500))
    assert chain.kind == "open" and chain.vertices == ((1000, 1000), (2000, 1000), (2000, 2000), (3000, 2000))
    assert "chain of 3 LINEs" in chain.provenance.note


def test_structure_with_a_bulge_or_a_circle_is_an_error(tmp_path):
    doc, msp = _doc()
    e = msp.add_lwpolyline(
        [(0, 0, 0), (100, 0, 0.3), (200, 100, 0)], format="xyb", dxfattribs={"layer": "STRUCTURE"}
    )
    with pytest.raises(SiteFileError, match=rf"handle {e.dxf.handle} on layer STRUCTURE: invalid bulge\[1\]"):
        load_dxf(_save(doc, tmp_path))
    doc, msp = _doc()
    msp.add_circle((0, 0), 100, dxfattribs={"layer": "STRUCTURE"})
    with pytest.raises(SiteFileError, match="a structure is an LWPOLYLINE"):
        load_dxf(_save(doc, tmp_path))


def test_nested_outlines_on_a_layer_are_a_region_and_hatch_holes(tmp_path):
    doc, msp = _doc(6)  # metres
    outer = msp.add_lwpolyline([(0, 0), (12, 0), (12, 8), (0, 8)], close=True, dxfattribs={"layer": "WALLS"})
    room = msp.add_lwpolyline(
        [(0.3, 0.3), (11.7, 0.3), (11.7, 7.7), (0.3, 7.7)], close=True, dxfattribs={"layer": "WALLS"}
    )
    island = msp.add_lwpolyline([(5, 3), (6, 3), (6, 4), (5, 4)], close=True, dxfattribs={"layer": "WALLS"})
    other = msp.add_lwpolyline([(1, 1), (2, 1), (2, 2), (1, 2)], close=True, dxfattribs={"layer": "PLINTH"})
    parts = load_dxf(_save(doc, tmp_path))
    by_id = {o.provenance.id: o for o in parts.obstacles}
    assert set(by_id) == {outer.dxf.handle, island.dxf.handle, other.dxf.handle}
    wall = by_id[outer.dxf.handle]
    assert wall.kind == "region" and f"#{room.dxf.handle}" in wall.provenance.note
    assert Polygon(wall.polygon, wall.holes).area == pytest.approx(12000 * 8000 - 11400 * 7400)
    assert by_id[island.dxf.handle].kind == "polygon" and by_id[other.dxf.handle].kind == "polygon"
    filled = load_dxf(_save(doc, tmp_path), holes="filled")
    assert len(filled.obstacles) == 4 and {o.kind for o in filled.obstacles} == {"polygon"}


def test_hatch_paths_polyline_and_edges_outside(tmp_path):
    doc, msp = _doc()
    hatch = msp.add_hatch(dxfattribs={"layer": "SLAB"})
    hatch.paths.add_polyline_path([(0, 0, 0), (400, 0, 0.4), (400, 300, 0), (0, 300, -0.3)], is_closed=True)
    edges = hatch.paths.add_edge_path()  # a hole of lines, an arc, an elliptic arc and a spline
    edges.add_line((100, 100), (200, 100))
    edges.add_arc((200, 150), 50, -90, 90)
    edges.add_line((200, 200), (150, 200))
    edges.add_ellipse((150, 175), (0, 25), 0.6, 0, 180)
    edges.add_spline(control_points=[(150, 150), (130, 140), (110, 130), (100, 100)], degree=3)
    doc.saveas(tmp_path / "h.dxf")
    hatch = ezdxf.readfile(tmp_path / "h.dxf").modelspace().query("HATCH")[0]
    for tol in (0.5, 0.01):
        (region,) = load_dxf(tmp_path / "h.dxf", tolerance=tol).obstacles
        assert region.kind == "region" and len(region.holes) == 1
        assert region.provenance.item == "HATCH paths[0]" and region.provenance.id == hatch.dxf.handle
        rings = _hatch_rings(hatch)
        truth = Polygon(rings[0], [rings[1]])
        _check_outside(_geom(region), rings, tol, region=truth)


def test_outline_arcs_bulging_out_and_in_stay_outside(tmp_path):
    doc, msp = _doc()
    # a curved wall: an annular sector (outer arc bulges out, inner arc bulges in)
    r0, r1 = 3000.0, 3300.0
    a0, a1 = math.radians(20), math.radians(110)
    b = math.tan((a1 - a0) / 4)
    pts = [
        (r0 * math.cos(a0), r0 * math.sin(a0), 0),
        (r1 * math.cos(a0), r1 * math.sin(a0), b),
        (r1 * math.cos(a1), r1 * math.sin(a1), 0),
        (r0 * math.cos(a1), r0 * math.sin(a1), -b),
    ]
    for layer, sign in (("CCW", 1), ("CW", -1)):  # both drawing directions
        vs = (
            pts
            if sign == 1
            else [
                (x, y, -bb) for (x, y, _), (_, _, bb) in zip(pts[::-1], pts[-2::-1] + pts[-1:], strict=True)
            ]
        )
        msp.add_lwpolyline(vs, format="xyb", close=True, dxfattribs={"layer": layer})
    msp.add_circle((9000, 0), 700, dxfattribs={"layer": "C"})
    msp.add_ellipse((9000, 5000), (900, 300), 0.35, dxfattribs={"layer": "E"})
    bs = closed_uniform_bspline([(0, 6000), (1500, 5000), (3000, 6500), (2500, 8000), (500, 7500)], order=4)
    spline = msp.add_spline(dxfattribs={"layer": "S"})
    spline.apply_construction_tool(bs)
    spline.closed = True
    path = _save(doc, tmp_path)
    ents = {e.dxf.handle: e for e in ezdxf.readfile(path).modelspace()}
    for tol in (0.5, 0.02):
        parts = load_dxf(path, tolerance=tol)
        assert len(parts.obstacles) == 5
        for ob in parts.obstacles:
            e = ents[ob.provenance.id]
            if ob.kind == "circle":
                assert ob.circle == (9000, 0, 700)
                continue
            assert ob.kind == "polygon", ob.provenance
            ring = _true_boundary(e)
            _check_outside(_geom(ob), [ring], tol, region=Polygon(ring))
            assert "outside" in ob.provenance.note or "circumscribed" in ob.provenance.note


def test_open_curves_become_thick_polylines_that_cover_them(tmp_path):
    doc, msp = _doc()
    bs = ezdxf.math.BSpline([(0, 0), (500, 900), (1000, -300), (1500, 400), (2000, 0)], order=4)
    s = msp.add_spline(dxfattribs={"layer": "PIPE"})
    s.apply_construction_tool(bs)
    rat = msp.add_rational_spline([(0, 1000), (600, 1800), (1200, 1000)], [1, 0.4, 1], degree=2)
    ell = msp.add_ellipse((3000, 3000), (800, 200), 0.5, start_param=0.3, end_param=4.0)
    path = _save(doc, tmp_path)
    ents = {e.dxf.handle: e for e in ezdxf.readfile(path).modelspace()}
    for tol in (0.5, 0.05):
        for width in (0.0, 30.0):
            parts = load_dxf(path, tolerance=tol, line_width=width)
            assert {o.provenance.id for o in parts.obstacles} == {
                s.dxf.handle,
                rat.dxf.handle,
                ell.dxf.handle,
            }
            for ob in parts.obstacles:
                tp = ob.polyline
                assert ob.kind == "polyline" and not tp.bulges and width < tp.width <= width + 2 * tol
                truth = np.array(_true_boundary(ents[ob.provenance.id]))
                centre = LineString(tp.points)
                d = shapely.distance(centre, shapely.points(truth))
                # the swept true curve (width) lies inside the swept import (its width)
                assert d.max() + width / 2 <= tp.width / 2 + 1e-9
                assert d.max() <= tol


def test_inserts_with_rotation_scale_nesting_and_minsert(tmp_path):
    doc, msp = _doc()
    col = doc.blocks.new("COL", base_point=(10, 10))
    col.add_circle((10, 10), 150)  # layer 0: takes the INSERT's layer
    col.add_lwpolyline(
        [(-90, -90), (110, -90), (110, 110), (-90, 110)], close=True, dxfattribs={"layer": "BOX"}
    )
    pair = doc.blocks.new("PAIR")
    pair.add_blockref("COL", (0, 0))
    pair.add_blockref("COL", (1000, 0), dxfattribs={"rotation": 90, "xscale": 0.5, "yscale": 0.5})
    cols = {"layer": "COLUMNS"}
    msp.add_blockref("COL", (2000, 1000), dxfattribs={**cols, "rotation": 30})
    msp.add_blockref("COL", (4000, 1000), dxfattribs={**cols, "xscale": 2, "yscale": 2})
    msp.add_blockref("COL", (6000, 1000), dxfattribs={**cols, "xscale": 2, "yscale": 1, "rotation": 45})
    msp.add_blockref("COL", (8000, 1000), dxfattribs={**cols, "xscale": -1})  # mirrored
    msp.add_blockref("PAIR", (0, 5000), dxfattribs={"layer": "PAIRS", "rotation": -20})
    grid = msp.add_blockref("COL", (0, 9000), dxfattribs={"layer": "GRID-COLS"})
    grid.grid(size=(2, 3), spacing=(2000, 3000))
    path = _save(doc, tmp_path)
    parts = load_dxf(path, layers=["obstacle=GRID-COLS"])
    # the truth: ezdxf expands each INSERT itself (virtual_entities, nested)
    rdoc = ezdxf.readfile(path)

    def expand(e):
        for v in e.virtual_entities() if e.dxftype() == "INSERT" else [e]:
            if v.dxftype() == "INSERT":
                yield from expand(v)
            else:
                yield v

    truth = []
    for ins in rdoc.modelspace().query("INSERT"):
        for m in ins.multi_insert() if ins.mcount > 1 else [ins]:
            truth += list(expand(m))
    assert len(parts.obstacles) == len(truth) == 2 * (4 + 2 + 6)
    for ob in parts.obstacles:
        assert ob.provenance.id.count("/") >= 1 and "in block" in ob.provenance.note
    circles = [o for o in parts.obstacles if o.provenance.item == "CIRCLE"]
    assert {o.provenance.layer for o in circles} == {"COLUMNS", "PAIRS", "GRID-COLS"}
    assert {o.provenance.layer for o in parts.obstacles if o.provenance.item == "LWPOLYLINE"} == {"BOX"}
    # every true shape is covered by one imported shape, within the tolerance
    imported = [_geom(o) for o in parts.obstacles]
    for t in truth:
        if t.dxftype() == "CIRCLE":
            ring = _dense(t.vertices(np.linspace(0, 360, 4000)))
        elif t.dxftype() == "ELLIPSE":  # ezdxf: a circle under a non-uniform scale
            ring = _dense(t.vertices(np.linspace(0, 2 * math.pi, 4000)))
        else:
            ring = _dense(t.vertices_in_wcs())
        hits = [g for g in imported if g.buffer(1e-6).covers(Polygon(ring))]
        assert hits, t.dxftype()
        _check_outside(min(hits, key=lambda g: g.area), [ring], 0.5)
    # the exact circles of the similar inserts
    assert (2000, 1000, 150) in [tuple(round(v, 9) for v in o.circle) for o in circles if o.kind == "circle"]
    assert sum(o.kind == "polygon" for o in circles) == 1  # the non-uniform one: an ellipse


def test_blocks_nested_too_deeply(tmp_path):
    doc, msp = _doc()
    loop = doc.blocks.new("LOOP")
    loop.add_circle((0, 0), 1)
    loop.add_blockref("LOOP", (10, 0))  # a block inserting itself
    e = msp.add_blockref("LOOP", (0, 0))
    with pytest.raises(SiteFileError, match=f"deeper than {MAX_BLOCK_DEPTH}") as err:
        load_dxf(_save(doc, tmp_path))
    assert e.dxf.handle in str(err.value)


def test_heights_from_thickness_and_the_height_band(tmp_path):
    doc, msp = _doc(6)
    low = msp.add_circle((1, 1, 0.2), 0.1, dxfattribs={"thickness": 0.5})  # 200..700 mm
    high = msp.add_lwpolyline(
        [(0, 0), (1, 0), (1, 1)], dxfattribs={"elevation": 2.5, "thickness": 0.5, "const_width": 0.1}
    )
    flat = msp.add_line((0, 0), (3, 0))
    path = _save(doc, tmp_path)
    by_id = {o.provenance.id: o for o in load_dxf(path).obstacles}
    assert by_id[low.dxf.handle].z == pytest.approx((200, 700))
    assert by_id[high.dxf.handle].z == pytest.approx((2500, 3000))
    assert by_id[flat.dxf.handle].z is None
    parts = load_dxf(path, height=(0, 1000))
    assert {o.provenance.id for o in parts.obstacles} == {low.dxf.handle, flat.dxf.handle}
    assert any("height band" in w for w in parts.warnings)


def test_degenerate_entities(tmp_path):
    doc, msp = _doc()
    dot = msp.add_circle((10, 10), 0)
    stub = msp.add_line((50, 50), (50, 50))
    flat = msp.add_lwpolyline([(0, 0), (100, 0), (200, 0)], close=True)  # no area
    parts = load_dxf(_save(doc, tmp_path), line_width=6)
    by_id = {o.provenance.id: o for o in parts.obstacles}
    assert by_id[dot.dxf.handle].circle == (10, 10, 0)
    assert by_id[stub.dxf.handle].circle == (50, 50, 3)
    assert by_id[flat.dxf.handle].kind == "polyline" and by_id[flat.dxf.handle].polyline.width == 6
    assert len(parts.warnings) == 3 and all(" on layer 0" in w for w in parts.warnings)


# ---------------------------------------------------------------------------------------
# bad files


def test_self_intersecting_outline_names_handle_and_layer(tmp_path):
    doc, msp = _doc(6)
    bow = msp.add_lwpolyline([(0, 0), (2, 2), (2, 0), (0, 2)], close=True, dxfattribs={"layer": "WALLS"})
    with pytest.raises(SiteFileError) as err:
        load_dxf(_save(doc, tmp_path))
    msg = str(err.value)
    assert f"handle {bow.dxf.handle} on layer WALLS" in msg and "crosses itself near (1, 1)" in msg
    assert "redraw it as a simple outline" in msg and err.value.field == "boundary"
    doc, msp = _doc()
    hatch = msp.add_hatch(dxfattribs={"layer": "SLAB"})
    hatch.paths.add_polyline_path([(0, 0), (2, 2), (2, 0), (0, 2)])
    with pytest.raises(SiteFileError, match=f"handle {hatch.dxf.handle} on layer SLAB"):
        load_dxf(_save(doc, tmp_path))


@pytest.mark.parametrize("cut", [0.3, 0.6, 0.95])
def test_truncated_and_corrupt_files(tmp_path, cut):
    doc, msp = _doc()
    for i in range(50):
        msp.add_circle((i * 10, 0), 3)
    good = _save(doc, tmp_path).read_bytes()
    bad = tmp_path / "cut.dxf"
    bad.write_bytes(good[: int(len(good) * cut)])
    with pytest.raises(SiteFileError) as err:
        load_dxf(bad)
    assert str(bad) in str(err.value) and "truncated or damaged" in str(err.value)
    junk = tmp_path / "junk.dxf"
    junk.write_bytes(b"  0\nSECTION\n  2\nHEADER\n  9\n$INSUNITS\n 70\nnot a number\n  0\nENDSEC\n")
    with pytest.raises(SiteFileError):
        load_dxf(junk)
    noise = tmp_path / "noise.dxf"
    noise.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(SiteFileError):
        load_dxf(noise)


def test_empty_drawing_layers_and_roles(tmp_path):
    doc, msp = _doc()
    with pytest.raises(SiteFileError, match="no entities in model space"):
        load_dxf(_save(doc, tmp_path))
    msp.add_text("only text", dxfattribs={"layer": "NOTES"})
    msp.add_line((0, 0), (1, 1), dxfattribs={"layer": "DIM"})
    with pytest.raises(SiteFileError, match="nothing to import"):
        load_dxf(_save(doc, tmp_path))
    msp.add_circle((0, 0), 5, dxfattribs={"layer": "COL"})
    path = _save(doc, tmp_path)
    with pytest.raises(SiteFileError, match=r"structure=WALL-NEW.*no entity is on a layer matching") as err:
        load_dxf(path, layers=["structure=WALL-NEW"])
    assert "COL (obstacle)" in str(err.value)
    parts = load_dxf(path, layers=["obstacle=PIPES*"])
    assert any("obstacle=PIPES*: no entity" in w for w in parts.warnings)


# ---------------------------------------------------------------------------------------
# the shipped example: examples/sites/floor-plan

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "sites" / "floor-plan"


def _example_site():
    spec = importlib.util.spec_from_file_location("make_floor_plan", EXAMPLE / "make_floor_plan.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def site_truth(site):
    """The example's obstacles as shapely geometries in mm, from the numbers the drawing
    was written with (not from the drawing): ``{name: geometry}``."""
    from shapely import affinity

    k = 1000.0
    out = {
        "walls": Polygon(
            [(x * k, y * k) for x, y in site["outer_wall"]], [[(x * k, y * k) for x, y in site["room"]]]
        )
    }
    for i, (x, y, r) in enumerate(site["columns"]):
        out[f"column{i}"] = Point(x * k, y * k).buffer(r * k, quad_segs=512)
    for i, (x, y, rot, s) in enumerate(site["square_columns"]):
        sq = Polygon([(-150, -150), (150, -150), (150, 150), (-150, 150)])
        out[f"square{i}"] = affinity.translate(
            affinity.rotate(affinity.scale(sq, s, s, origin=(0, 0)), rot, origin=(0, 0)), x * k, y * k
        )
    x, y, sx, sy = site["oval_column"]
    out["oval"] = affinity.translate(
        affinity.scale(Point(0, 0).buffer(150, quad_segs=512), sx, sy, origin=(0, 0)), x * k, y * k
    )
    pts, w = site["existing_wall"]
    out["l_wall"] = LineString([(x * k, y * k) for x, y in pts]).buffer(w * k / 2, quad_segs=256)
    for i, (pts, w) in enumerate(site["pipes"]):
        out[f"pipe{i}"] = LineString([(x * k, y * k) for x, y in pts]).buffer(w * k / 2, quad_segs=256)
    (cx, cy), r0, r1, a0, a1 = site["curved_wall"]
    t = np.radians(np.linspace(a0, a1, 4000))
    outer = list(zip(cx * k + r1 * k * np.cos(t), cy * k + r1 * k * np.sin(t), strict=True))
    inner = list(zip(cx * k + r0 * k * np.cos(t[::-1]), cy * k + r0 * k * np.sin(t[::-1]), strict=True))
    out["curved_wall"] = Polygon(outer + inner)
    (cx, cy), (mx, my), ratio = site["tank"]
    t = np.linspace(0, 2 * math.pi, 8000)
    a, b = math.hypot(mx, my) * k, math.hypot(mx, my) * ratio * k
    out["tank"] = Polygon(list(zip(cx * k + a * np.cos(t), cy * k + b * np.sin(t), strict=True)))
    bs = closed_uniform_bspline([(x * k, y * k) for x, y in site["planter"]], order=4)
    out["planter"] = Polygon([(p[0], p[1]) for p in bs.approximate(20000)])
    ring, (hx, hy, hr) = site["plinth"]
    hole = Point(hx * k, hy * k).buffer(hr * k, quad_segs=512)
    out["plinth"] = Polygon([(x * k, y * k) for x, y in ring]).difference(hole)
    return out


def test_floor_plan_example_against_the_numbers_it_was_drawn_with(tmp_path):
    mod = _example_site()
    fresh = mod.main(tmp_path / "floor-plan.dxf")  # the script still writes the drawing
    for path in (EXAMPLE / "floor-plan.dxf", fresh):
        parts = load_dxf(path)
        assert parts.warnings == [] and parts.workspace == (0, 0, 12000, 8000)
        (wall,) = parts.structures
        assert wall.kind == "open" and np.allclose(wall.vertices, np.array(mod.SITE["structure"]) * 1000)
        layers = {o.provenance.layer for o in parts.obstacles}
        assert layers == {"WALLS", "COLUMNS", "EXISTING-WALL", "PIPES", "TANK", "PLANTER", "PLINTH"}
        assert len(parts.obstacles) == 14
        imported = [
            _geom(o) if o.kind != "polyline" or not o.polyline.bulges else None for o in parts.obstacles
        ]
        assert all(g is not None for g in imported)  # the example has no bulged thick lines
        # every true obstacle is covered by an imported one, which stays within 0.5 mm of it
        for name, truth in site_truth(mod.SITE).items():
            hits = [g for g in imported if g.buffer(1e-6).covers(truth.buffer(-1e-3))]
            assert hits, name
            g = min(hits, key=lambda h: h.area)
            assert g.hausdorff_distance(truth) <= 0.5 + 0.05, name


def test_polyline_2d_3d_mirrored_ocs_points_origin_and_hidden_layers(tmp_path):
    doc, msp = _doc(6)
    p2 = msp.add_polyline2d(
        [(0, 0, 0.02, 0.04, 0), (1, 0, 0.04, 0.02, 0.5), (1, 1, 0, 0, 0)],
        format="xyseb",
        dxfattribs={"layer": "PIPES"},
    )
    p3 = msp.add_polyline3d([(2, 0, 0), (3, 0, 1), (3, 1, 2)], dxfattribs={"layer": "PIPES"})
    # drawn with the extrusion pointing down (a mirrored view): OCS x is WCS -x
    mir = msp.add_lwpolyline(
        [(1, 1, 0), (2, 1, 0.4), (2, 2, 0)],
        format="xyb",
        dxfattribs={"layer": "MIRRORED", "extrusion": (0, 0, -1), "const_width": 0.05},
    )
    circ = msp.add_circle((1, 2), 0.5, dxfattribs={"layer": "MIRRORED", "extrusion": (0, 0, -1)})
    dot = msp.add_point((5, 5), dxfattribs={"layer": "REBAR"})
    tilt = msp.add_circle((0, 0), 1, dxfattribs={"layer": "TILTED", "extrusion": (1, 0, 0)})
    doc.layers.add("REBAR").off()
    path = _save(doc, tmp_path)
    parts = load_dxf(path, origin=(1, 1), line_width=10)
    by_id = {o.provenance.id: o for o in parts.obstacles}
    a = by_id[p2.dxf.handle].polyline
    assert np.allclose(a.points, [(-1000, -1000), (0, -1000), (0, 0)]) and a.bulges == (0, 0.5)
    assert a.width == pytest.approx(40) and "largest" in by_id[p2.dxf.handle].provenance.note
    b = by_id[p3.dxf.handle].polyline
    assert np.allclose(b.points, [(1000, -1000), (2000, -1000), (2000, 0)]) and b.width == 10
    # the mirrored LWPOLYLINE against ezdxf's own WCS vertices and arc
    rdoc = ezdxf.readfile(path)
    wcs = np.array([(v[0] - 1, v[1] - 1) for v in rdoc.entitydb[mir.dxf.handle].vertices_in_wcs()]) * 1000
    m = by_id[mir.dxf.handle].polyline
    assert np.allclose(m.points, wcs) and m.width == pytest.approx(50)
    (arc,) = [e for e in rdoc.entitydb[mir.dxf.handle].virtual_entities() if e.dxftype() == "ARC"]
    mid = np.array(next(iter(arc.vertices([(arc.dxf.start_angle + arc.dxf.end_angle) / 2]))))[:2]
    (p, q), bulge = m.points[1:3], m.bulges[1]
    c = math.dist(p, q)
    right = np.array([q[1] - p[1], p[0] - q[0]]) / c  # a positive bulge bulges to the chord's right
    ours = (np.array(p) + np.array(q)) / 2 + bulge * c / 2 * right
    assert np.allclose(ours, (mid - 1) * 1000)
    cc = by_id[circ.dxf.handle].circle
    centre = rdoc.entitydb[circ.dxf.handle].ocs().to_wcs((1, 2, 0))
    assert cc == pytest.approx(((centre[0] - 1) * 1000, (centre[1] - 1) * 1000, 500))
    assert by_id[dot.dxf.handle].circle == (4000, 4000, 5)
    assert tilt.dxf.handle in by_id  # projected, with a warning
    assert any("tilted" in w for w in parts.warnings)
    assert any("off or frozen" in w and "REBAR" in w for w in parts.warnings)


def test_damaged_copies_of_the_example_are_refused_cleanly(tmp_path):
    """Lines of the example replaced, dropped, repeated or cut (a fixed seed): each copy
    imports or raises InvalidInputError (SiteFileError), never a library's exception."""
    import random

    lines = (EXAMPLE / "floor-plan.dxf").read_bytes().split(b"\n")
    rng = random.Random(15)
    junk = [b"nan", b"1e308", b"-1", b"0", b"xyz", b"inf", b"  0", b"SECTION", b"ENDSEC", b"EOF"]
    refused = 0
    for i in range(40):
        ls = list(lines)
        for _ in range(rng.randint(1, 4)):
            j = rng.randrange(len(ls))
            op = rng.random()
            if op < 0.4:
                ls[j] = rng.choice(junk)
            elif op < 0.7:
                del ls[j]
            elif op < 0.85:
                ls.insert(j, rng.choice(ls))
            else:
                ls[j] = ls[j][: len(ls[j]) // 2]
        path = tmp_path / f"damaged{i}.dxf"
        path.write_bytes(b"\n".join(ls))
        try:
            load_dxf(path)
        except InvalidInputError as exc:
            refused += 1
            assert str(path) in str(exc)
    assert refused > 0


def _dense_outer(points, sag):
    """A polygon through points on a closed curve, grown by ``sag`` (the most the curve
    leaves its chords): it holds the curve's region."""
    return Polygon(points).buffer(sag, join_style="mitre", mitre_limit=2.0)


def _arc(cx, cy, r, a0, a1, sag):
    """Points on an arc (radians) whose chords stay within ``sag`` of it."""
    n = max(2, math.ceil(abs(a1 - a0) / (2 * math.acos(1 - sag / r))) + 1)
    t = np.linspace(a0, a1, n)
    return list(zip(cx + r * np.cos(t), cy + r * np.sin(t), strict=True))


def _closed_cubic(control, n):
    """``n`` points per span of the closed uniform cubic B-spline of ``control`` (the
    curve ezdxf's ``closed_uniform_bspline`` makes; spans in order, as 1/6 of the
    uniform basis), and the midpoints between them."""
    p = np.asarray(control, dtype=float)
    m = len(p)
    t = np.arange(2 * n) / (2 * n)
    basis = (
        np.column_stack([(1 - t) ** 3, 3 * t**3 - 6 * t**2 + 4, -3 * t**3 + 3 * t**2 + 3 * t + 1, t**3]) / 6
    )
    pts = np.concatenate([basis @ p[[(i + k) % m for k in range(4)]] for i in range(m)])
    return pts[0::2], pts[1::2]


def site_outer_truth(site, sag=5e-8):
    """The example's obstacles from its numbers, each as ``name -> (make, inflate)``:
    ``make()`` gives an exact shape, or a polygon holding a curved one within ``sag`` mm;
    the obstacle is that grown by ``inflate`` (a disc's radius, a thick line's half width)."""
    from shapely import affinity

    k = 1000.0
    out = {}
    walls = Polygon(
        [(x * k, y * k) for x, y in site["outer_wall"]], [[(x * k, y * k) for x, y in site["room"]]]
    )
    out["walls"] = (lambda: walls, 0.0)
    for i, (x, y, r) in enumerate(site["columns"]):
        out[f"column{i}"] = (lambda x=x, y=y: Point(x * k, y * k), r * k)
    for i, (x, y, rot, s) in enumerate(site["square_columns"]):
        sq = Polygon([(-150, -150), (150, -150), (150, 150), (-150, 150)])
        sq = affinity.translate(
            affinity.rotate(affinity.scale(sq, s, s, origin=(0, 0)), rot, origin=(0, 0)), x * k, y * k
        )
        out[f"square{i}"] = (lambda sq=sq: sq, 0.0)

    def ellipse(cx, cy, a, b):
        big = max(a, b)
        pts = _arc(0, 0, big, 0, 2 * math.pi, sag * min(a, b) / big)
        return _dense_outer([(cx + px * a / big, cy + py * b / big) for px, py in pts], sag)

    x, y, sx, sy = site["oval_column"]
    out["oval"] = (lambda: ellipse(x * k, y * k, 150 * sx, 150 * sy), 0.0)
    pts, w = site["existing_wall"]
    out["l_wall"] = (lambda: LineString([(x * k, y * k) for x, y in pts]), w * k / 2)
    for i, (pts, w) in enumerate(site["pipes"]):
        out[f"pipe{i}"] = (lambda pts=pts: LineString([(x * k, y * k) for x, y in pts]), w * k / 2)
    (cx, cy), r0, r1, a0, a1 = site["curved_wall"]
    a0, a1 = math.radians(a0), math.radians(a1)
    ring = lambda: _arc(cx * k, cy * k, r1 * k, a0, a1, sag) + _arc(cx * k, cy * k, r0 * k, a1, a0, sag)  # noqa: E731
    out["curved_wall"] = (lambda: _dense_outer(ring(), sag), 0.0)
    (tx, ty), (mx, my), ratio = site["tank"]
    a = math.hypot(mx, my) * k
    out["tank"] = (lambda: ellipse(tx * k, ty * k, a, a * ratio), 0.0)

    def planter():
        n = max(50, int(40 * math.sqrt(5e-4 / sag)))  # points per span
        pts, mids = _closed_cubic([(x * k, y * k) for x, y in site["planter"]], n)
        a, b = pts, np.roll(pts, -1, axis=0)
        d = b - a
        s = np.clip(((mids - a) * d).sum(axis=1) / (d**2).sum(axis=1), 0, 1)
        dev = float(np.hypot(*(mids - a - s[:, None] * d).T).max())  # the curve's sagitta: ~4/3 of it
        return _dense_outer([tuple(p) for p in pts], 2 * dev + 1e-9)

    out["planter"] = (planter, 0.0)
    ring_p, _ = site["plinth"]
    plinth = Polygon([(x * k, y * k) for x, y in ring_p])  # (the drain hole left out: no path runs in it)
    out["plinth"] = (lambda: plinth, 0.0)
    return out


def _path_pieces(res, offset, sag=1e-8):
    """The toolpath's elements in the file's coordinates: lines exact, arcs as chords within
    ``sag`` of them; ``[(geometry, slack)]`` (slack: how much the true element may be nearer)."""
    from beadpath.toolpath import Arc

    dx, dy = offset
    out = []
    for el in res.toolpath.geometry():
        if isinstance(el, Arc):
            pts = _arc(el.cx, el.cy, el.r, el.start, el.start + el.sweep, sag)
            out.append((LineString([(x - dx, y - dy) for x, y in pts]), sag))
        else:
            (x0, y0), (x1, y1) = el.start, el.end
            out.append((LineString([(x0 - dx, y0 - dy), (x1 - dx, y1 - dy)]), 0.0))
    return out


def _distances(lines, geom):
    """shapely.distance of each of ``lines`` to ``geom`` (a large polygon or a line),
    through an STRtree of short pieces of its boundary (GEOS' own is pairwise)."""
    out = np.zeros(len(lines))
    if geom.geom_type in ("Point", "LineString"):
        return shapely.distance(lines, geom)
    inside = shapely.intersects(lines, geom)
    parts = []
    for ring in [geom.exterior, *geom.interiors]:
        xy = shapely.get_coordinates(ring)
        parts += [LineString(xy[i : i + 33]) for i in range(0, len(xy) - 1, 32)]
    tree = shapely.STRtree(parts)
    for i, line in enumerate(lines):
        if inside[i]:
            continue
        xy = shapely.get_coordinates(line)
        segs = shapely.linestrings(np.stack([xy[:-1], xy[1:]], axis=1))
        _, dist = tree.query_nearest(segs, return_distance=True, all_matches=False)
        out[i] = dist.min()
    return out


@pytest.mark.parametrize("planner", ["tangent", "astar"])
def test_floor_plan_plans_clear_of_the_true_obstacles(planner):
    import beadpath as bp

    mod = _example_site()
    parts = load_dxf(EXAMPLE / "floor-plan.dxf")
    scene = parts.to_scene(bead_width=40, clearance=30)
    res = bp.plan(scene, planner=planner)
    assert res.status == "exact"
    offset = scene.meta["import"]["offset"]  # scene = file + offset
    pieces = _path_pieces(res, offset)
    c = scene.clearance
    verts = [(x - offset[0], y - offset[1]) for x, y in scene.structure.vertices]
    assert np.allclose(verts, np.array(mod.SITE["structure"]) * 1000)
    geoms = np.array([g for g, _ in pieces])
    slack = np.array([sl for _, sl in pieces])
    fine = site_outer_truth(mod.SITE)
    for name, (make, inflate) in site_outer_truth(mod.SITE, sag=0.5).items():
        # a coarse outer shape first (it holds the fine one), the fine one where it is near
        d = shapely.distance(geoms, make()) - inflate - slack
        near = d < c - 1e-6
        if near.any():
            make_fine, _ = fine[name]
            d[near] = _distances(geoms[near], make_fine()) - inflate - slack[near]
        assert d.min() >= c - 1e-6, (name, planner, d.min())


def test_floor_plan_import_plan_export_verify_from_the_command_line(tmp_path):
    from beadpath.cli import app
    from typer.testing import CliRunner

    runner = CliRunner()
    scene = tmp_path / "floor-plan.yaml"
    steps = [
        ["scene", "import", str(EXAMPLE / "floor-plan.dxf"), "--bead-width", "40", "--clearance", "30"],
        ["plan", str(scene), "--planner", "tangent", "--out", str(tmp_path / "plan")],
        ["export", str(tmp_path / "plan" / "toolpath.json"), "--format", "gcode"],
        ["verify", str(tmp_path / "plan" / "print.gcode"), "--scene", str(scene)],
    ]
    steps[0] += ["-o", str(scene)]
    for args in steps:
        res = runner.invoke(app, args)
        assert res.exit_code == 0, (args[0], res.output)
    assert "clean" in res.output
    text = scene.read_text()
    assert "floor-plan.dxf" in text and "regions" in text and "COLUMNS" in text
