"""The site obstacle kinds are sound: lowered exactly (or, for arcs, never smaller), and
every planner's paths keep the clearance from the obstacles as the user wrote them.

1. Lowering (:mod:`beadpath.primitives`), checked with shapely and our own formulas:

   - a region's triangles: their union is the region (symmetric difference of area 0 up to
     1e-9 relative), they do not overlap, and every corner is one of the region's own
     vertices, bit for bit; degenerate rings (holes touching the outer ring or each other
     at a point, collinear points, concave rings, many holes) and what ``check_regions``
     refuses;
   - a thick polyline's discs and polygons: every sample point within ``w / 2`` of the
     centre line (segments and true arcs from the bulge, by the sagitta:
     :func:`benchmarks.soundness.sites.bulge_arc`) lies in their union, and every point of
     the union (samples and the polygons' corners) lies within ``w / 2 + ARC_TOLERANCE +
     1e-9`` of it; bulges of both signs, tiny, semicircles, major arcs, ``w / 2 >= R``,
     zero width, closed polylines, repeated points;
   - a raster's rectangles: each occupied cell covered once, no free cell covered, the
     corners the cells' own corners bit for bit, at any yaw.

2. Planning: scenes where the shortest path runs exactly at the clearance along a kind
   (a wall passing a straight pipe, a raster row or a region's hole edges; gaps exactly
   ``2 c`` wide between raster cells, bands and regions; touching kinds), and random site
   scenes; every planner's elements and points measured against the original obstacles
   with :class:`benchmarks.soundness.sites.SiteGeometry` (own exact distances, not the
   core, not ``beadpath.verify``); ``tangent`` no longer than any clear path found and
   equal to the known optimum, and the same on a region as on another decomposition of
   it; ``beadpath verify`` on a site scene's exported program.

Defects found here were fixed; a new one is written as ``xfail(strict=True)`` with its reason.
"""

from __future__ import annotations

import itertools
import json
import math

import beadpath as bp
import numpy as np
import pytest
import shapely
from beadpath.errors import SceneError
from beadpath.primitives import ARC_TOLERANCE, lower, raster_rectangles
from beadpath.scene import Raster

from benchmarks.soundness.sites import (
    Arc,
    SiteGeometry,
    _random_polyline,
    _random_region,
    arc_arcs,
    arc_segs,
    bulge_arc,
    cell_squares,
    seg_arcs,
    seg_segs,
    shapes_of_leg,
    site_scene,
)

PLANNERS = [p.name for p in bp.planners()]
#: Slack of the clearance check against the original geometry (mm).
TOL = 1e-6


def _scene(obstacles: dict, vertices=((1.0, 1.0), (2.0, 2.0)), c=1.0, w=1e6, h=1e6, closed=False, z=None):
    return bp.Scene(
        workspace=bp.Workspace(width=float(w), height=float(h)),
        bead_width=max(2.0 * c, 1.0),
        clearance=float(c),
        structure=bp.Structure(
            kind="closed" if closed else "open", vertices=[list(map(float, v)) for v in vertices], z=z
        ),
        obstacles=bp.Obstacles(**obstacles),
    )


# =========================================================================== the checker itself


def test_exact_distances_agree_with_dense_sampling():
    """Our segment/arc distances are never above a dense sampling's, and within its
    resolution of it: the checker below is exact."""
    rng = np.random.default_rng(5)

    def samples(kind, row, n=401):
        t = np.linspace(0.0, 1.0, n)
        if kind == "seg":
            return row[:2] + t[:, None] * (row[2:] - row[:2])
        cx, cy, r, s, w = row
        a = s + t * w
        return np.column_stack((cx + r * np.cos(a), cy + r * np.sin(a)))

    for _ in range(150):
        kinds = rng.choice(["seg", "arc"], 2)
        rows = [
            rng.uniform(-10, 10, 4)
            if k == "seg"
            else np.array(
                [*rng.uniform(-5, 5, 2), rng.uniform(0.5, 8), rng.uniform(-4, 4), rng.uniform(-6.5, 6.5)]
            )
            for k in kinds
        ]
        a, b = rows
        if kinds[0] == "seg" and kinds[1] == "seg":
            d = seg_segs(a[:2], a[2:], b[None])[0]
        elif kinds[0] == "seg":
            d = seg_arcs(a[:2], a[2:], Arc.of([b]))[0]
        elif kinds[1] == "seg":
            d = arc_segs(Arc.of([a]), b[None])[0]
        else:
            d = arc_arcs(Arc.of([a]), Arc.of([b]))[0]
        pa, pb = samples(kinds[0], a), samples(kinds[1], b)
        sampled = np.sqrt(((pa[:, None, :] - pb[None, :, :]) ** 2).sum(-1).min())
        assert d <= sampled + 1e-9 and sampled - d < 0.2, (kinds, a, b, d, sampled)


def test_exact_distances_are_stable_for_tiny_radii():
    """An arc of radius 1e-10 (tangent's wrap at clearance 0) round a corner far from the
    origin is 1e-10 from the corner's edges, not 0 by cancellation; one across an edge is 0."""
    x0, y0 = 284.08872806439535, 165.78324016861185
    edges = np.array([[x0 - 17.8, y0 - 9.07, x0, y0], [x0, y0, x0 - 9.07, y0 + 17.8]])
    out = math.atan2(-9.07, -17.8) + math.pi  # away from both edges
    wrap = Arc.of([[x0, y0, 1e-10, out - 0.5, 1.0]])
    # the edges are perpendicular: the first meets the sweep's directions only at the corner,
    # the second's normal is 0.5 rad from the nearest direction of the sweep
    assert arc_segs(wrap, edges) == pytest.approx([1e-10, 1e-10 * math.cos(0.5)], rel=1e-4)
    across = Arc.of([[x0, y0, 1e-10, out - 0.5, 2 * math.pi - 0.1]])
    assert arc_segs(across, edges).tolist() == [0.0, 0.0]
    big = Arc.of([[x0 - 20.0, y0, 20.0, -0.5, 1.0]])  # through the small arc's centre
    assert 0.0 < arc_arcs(wrap, big)[0] <= 1e-10
    assert arc_arcs(across, big)[0] == 0.0


@pytest.mark.parametrize("bulge", [1e-6, 0.3, -0.4, 1.0, -1.0, 0.999999, 2.0, -3.0, 1e3])
def test_bulge_arc_passes_through_its_points(bulge):
    p, q = (3.0, 4.0), (10.0, -2.0)
    cx, cy, r, s, w = bulge_arc(p, q, bulge)
    assert math.isclose(w, 4 * math.atan(bulge), rel_tol=1e-9)
    for x, y in (p, q):
        assert abs(math.hypot(x - cx, y - cy) - r) <= 1e-9 * r
    end = (cx + r * math.cos(s + w), cy + r * math.sin(s + w))
    assert math.dist(end, q) <= 1e-9 * max(1.0, r)


def test_checker_sees_a_path_into_each_kind():
    """A planted shape inside (or too near) each kind is measured as such."""
    scene = _scene(
        {
            "regions": [
                {
                    "outer": [[0, 0], [50, 0], [50, 50], [0, 50]],
                    "holes": [[[10, 10], [40, 10], [40, 40], [10, 40]]],
                }
            ],
            "polylines": [{"points": [[100, 0], [100, 50]], "width": 10, "bulges": [0.5]}],
            "rasters": [Raster.of(np.array([[True, False], [False, True]]), 10.0, (200.0, 0.0), 0.4)],
        },
        c=2.0,
    )
    geo = SiteGeometry.of(scene)
    assert geo.distance(("seg", 25.0, 25.0, 25.0, 26.0))[0] == pytest.approx(14.0)  # in the hole
    assert geo.distance(("seg", 25.0, 25.0, 25.0, 45.0))[0] == 0.0  # into the ring
    assert geo.distance(("seg", 5.0, 5.0, 6.0, 6.0))[0] == 0.0  # inside the ring
    cx, cy, r, s, w = bulge_arc((100, 0), (100, 50), 0.5)
    mid = (cx + r * math.cos(s + w / 2), cy + r * math.sin(s + w / 2))
    assert mid == pytest.approx((112.5, 25.0))  # the arc's middle, its normal along x
    d, name = geo.distance(("seg", mid[0] + 6.0, mid[1], mid[0] + 7.0, mid[1]))
    assert name == "polyline 0" and d == pytest.approx(1.0, abs=1e-9)
    sq = cell_squares(scene.obstacles.rasters[0])
    centre = sq[0].mean(axis=0)
    assert geo.distance(("seg", *centre, *centre))[0] == 0.0
    assert geo.distance(("arc", *centre, 3.0, 0.0, 1.0))[0] == 0.0


# =========================================================================== regions


def _many_holes(n: int) -> tuple[list, list]:
    outer = [[0.0, 0.0], [10.0 * n + 10, 0.0], [10.0 * n + 10, 40.0], [0.0, 40.0]]
    holes = []
    for k in range(n):
        x = 10.0 * k + 10
        holes.append([[x, 10.0], [x + 5, 10.0], [x + 5, 20.0], [x + 2.5, 15.0], [x, 20.0]])  # concave
        holes.append([[x, 25.0], [x + 5, 25.0], [x + 2.5, 30.0]])
    return outer, holes


def _comb(teeth: int) -> list:
    pts = [[0.0, 0.0], [float(4 * teeth), 0.0]]
    for k in range(teeth - 1, -1, -1):
        x = 4.0 * k
        pts += [[x + 3, 20.0], [x + 2, 20.0], [x + 2, 5.0], [x + 1, 5.0], [x + 1, 20.0], [x, 20.0]]
    return [*pts[:-1], [0.0, 20.0]]


SQUARE = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]
SQUARE_40 = [[40.0, 40.0], [60.0, 40.0], [60.0, 60.0], [40.0, 60.0]]
REGIONS = {
    "square_no_hole": (SQUARE, []),
    "hole_touches_outer_at_a_vertex": (SQUARE, [[[0.0, 0.0], [5.0, 2.0], [2.0, 5.0]]]),
    "hole_vertex_on_outer_edge": (SQUARE, [[[5.0, 0.0], [7.0, 3.0], [3.0, 3.0]]]),
    "holes_touch_each_other": (
        SQUARE,
        [[[2.0, 2.0], [5.0, 2.0], [5.0, 5.0]], [[5.0, 5.0], [8.0, 5.0], [8.0, 8.0]]],
    ),
    "collinear_points": (
        [[0.0, 0.0], [5.0, 0.0], [10.0, 0.0], [10.0, 5.0], [10.0, 10.0], [0.0, 10.0]],
        [[[2.0, 2.0], [4.0, 2.0], [6.0, 2.0], [6.0, 6.0], [2.0, 6.0], [2.0, 4.0]]],
    ),
    "closing_point_in_hole": (SQUARE, [[[2.0, 2.0], [6.0, 2.0], [4.0, 6.0], [2.0, 2.0]]]),
    "repeated_point_in_hole": (SQUARE, [[[2.0, 2.0], [6.0, 2.0], [6.0, 2.0], [4.0, 6.0]]]),
    "clockwise_rings": (SQUARE[::-1], [[[2.0, 2.0], [4.0, 6.0], [6.0, 2.0]]]),
    "comb_concave": (_comb(6), []),
    "comb_with_holes": (
        _comb(6),
        [[[4.0 * k + 1.2, 1.0], [4.0 * k + 2.8, 1.0], [4.0 * k + 2.0, 3.0]] for k in range(6)],
    ),
    "forty_holes": _many_holes(20),
    "off_grid": (
        [[0.1, 0.3], [10.7, 0.2], [10.9, 9.7], [0.3, 10.1]],
        [[[1 + 1 / 3, 1 + 1 / 7], [5.0, 1 + 2 / 3], [2.0, math.pi]], [[6.1, 6.2], [9.3, 6.25], [7.7, 9.1]]],
    ),
}


def _random_regions(count: int) -> dict[str, tuple[list, list]]:
    out = {}
    rng = np.random.default_rng(11)
    while len(out) < count:
        r = _random_region(rng, 1000.0, 1000.0)
        if r is not None:
            out[f"random{len(out)}"] = (r["outer"], r["holes"])
    return out


def _check_region_lowering(outer, holes):
    scene = _scene({"regions": [{"outer": outer, "holes": holes}]})
    prims = lower(scene)
    region = shapely.Polygon(outer, holes)
    assert prims.polygon_owner.tolist() == [[2, 0]] * len(prims.polygons)
    assert len(prims.circles) == 0
    if not holes:
        assert len(prims.polygons) == 1 and np.array_equal(prims.polygons[0], np.asarray(outer, float))
        return
    own = {(float(x), float(y)) for ring in [outer, *holes] for x, y in ring}
    area = 0.0
    for tri in prims.polygons:
        assert tri.shape == (3, 2)
        for x, y in tri.tolist():
            assert (x, y) in own, f"corner {(x, y)} is not a vertex of the region"
        (ax, ay), (bx, by), (cx, cy) = tri.tolist()
        signed = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
        assert signed != 0.0
        area += abs(signed) / 2
    union = shapely.union_all([shapely.Polygon(t) for t in prims.polygons])
    assert shapely.symmetric_difference(union, region).area <= 1e-9 * region.area
    assert area == pytest.approx(region.area, rel=1e-9)  # no two triangles overlap


@pytest.mark.parametrize("name", list(REGIONS))
def test_region_lowering_is_exact_degenerate(name):
    outer, holes = REGIONS[name]
    _check_region_lowering(outer, holes)


def test_region_lowering_is_exact_random():
    for outer, holes in _random_regions(40).values():
        _check_region_lowering(outer, holes)


@pytest.mark.parametrize(
    "outer, holes, why",
    [
        (SQUARE, [[[0.0, 0.0], [5.0, 0.0], [2.0, 3.0]]], "Self-intersection"),  # hole shares an edge
        (SQUARE, [[[5.0, 0.0], [6.0, 5.0], [5.0, 10.0], [4.0, 5.0]]], "Interior is disconnected"),
        ([[0, 0], [10, 0], [5, 5], [10, 10], [0, 10], [5, 5]], [], "Ring Self-intersection"),
        (SQUARE, [[[20.0, 20.0], [25.0, 20.0], [22.0, 25.0]]], "Hole lies outside shell"),
        (SQUARE, [[[2.0, 2.0], [12.0, 2.0], [5.0, 5.0]]], "Self-intersection"),  # hole crosses outer
        ([[0, 0], [10, 0], [20, 0]], [], "Self-intersection"),  # area 0
        (SQUARE, [[[2.0, 2.0], [4.0, 2.0], [6.0, 2.0]]], "Self-intersection"),  # a flat hole
    ],
)
def test_check_regions_refuses(outer, holes, why):
    data = _scene({}).to_dict()
    data["obstacles"] = {"regions": [{"outer": outer, "holes": holes}]}
    with pytest.raises(SceneError) as exc:
        bp.Scene.from_dict(data)
    assert "obstacles.regions[0]" in str(exc.value) and why.split()[0] in str(exc.value)


@pytest.mark.parametrize(
    "outer",
    [
        [[40.0, 40.0], [60.0, 40.0], [60.0, 60.0], [40.0, 60.0], [40.0, 40.0]],
        [[40.0, 40.0], [60.0, 40.0], [60.0, 40.0], [60.0, 60.0], [40.0, 60.0]],
    ],
    ids=["closing_point", "repeated_point"],
)
def test_region_ring_with_a_repeated_point_plans(outer):
    """A ring that repeats a point (GeoJSON and shapely close their rings) passes
    check_regions; the core's ear clipping takes it as it is."""
    scene = _scene({"regions": [{"outer": outer}]}, [(5, 50), (95, 50)], c=1.0, w=100, h=100)
    result = bp.plan(scene, "tangent")
    assert result.status == "exact"
    _check_plan(scene, result, SiteGeometry.of(scene))
    square = _scene({"polygons": [SQUARE_40]}, [(5, 50), (95, 50)], c=1.0, w=100, h=100)
    assert _leg_length(result.legs[0]) == pytest.approx(
        _leg_length(bp.plan(square, "tangent").legs[0]), rel=1e-12
    )


# =========================================================================== thick polylines


def _band_samples(geo: SiteGeometry, rng, half: float, lo, hi, n=6000) -> np.ndarray:
    """Random points over the box and points on / just inside / just outside the band's
    boundary (offsets of every centre-line piece)."""
    pts = [np.column_stack((rng.uniform(lo[0], hi[0], n), rng.uniform(lo[1], hi[1], n)))]
    b = geo.bands[0]
    for off in (half, half * (1 - 1e-9), half * (1 + 1e-6) + 1e-9, 0.5 * half):
        for ax, ay, bx, by in b.segs:
            t = rng.uniform(0, 1, 200)[:, None]
            base = np.array([ax, ay]) + t * np.array([bx - ax, by - ay])
            length = math.hypot(bx - ax, by - ay)
            if length > 0:
                nrm = np.array([-(by - ay), bx - ax]) / length
                pts += [base + off * nrm, base - off * nrm]
        for x, y in b.points:
            a = rng.uniform(0, 2 * math.pi, 100)
            pts.append(np.column_stack((x + off * np.cos(a), y + off * np.sin(a))))
        if b.arcs is not None:
            for k in range(len(b.arcs)):
                a = b.arcs.start[k] + rng.uniform(0, 1, 300) * b.arcs.sweep[k]
                u = np.column_stack((np.cos(a), np.sin(a)))
                c = np.array([b.arcs.cx[k], b.arcs.cy[k]])
                for rad in (b.arcs.r[k] + off, b.arcs.r[k] - off):
                    pts.append(c + rad * u)
    return np.concatenate(pts)


def _check_polyline_lowering(pl: dict, seed=0):
    scene = _scene({"polylines": [pl]}, w=1e9, h=1e9)
    prims = lower(scene)
    geo = SiteGeometry.of(scene)
    half = pl["width"] / 2
    polys = [shapely.Polygon(p) for p in prims.polygons]
    for p in polys:
        shapely.prepare(p)
    for p in prims.polygons:
        assert shapely.Polygon(p).is_valid, "a lowered piece is not a simple polygon"

    def member(x, y):
        m = np.zeros(len(x), bool)
        for cx, cy, r in prims.circles:
            m |= np.hypot(x - cx, y - cy) <= r
        for p in polys:
            m |= shapely.intersects_xy(p, x, y)
        return m

    corners = np.concatenate([*prims.polygons, prims.circles[:, :2]])
    lo, hi = corners.min(0) - half - 1, corners.max(0) + half + 1
    pts = _band_samples(geo, np.random.default_rng(seed), half, lo, hi)
    d = geo.centre_line_distance(0, pts[:, 0], pts[:, 1])
    m = member(pts[:, 0], pts[:, 1])
    # inside for sure: a sample on a disc's boundary (radius exactly w/2) is in or out by
    # rounding, and our distance to an arc of radius R is exact to about 1e-16 R
    big = 0.0 if geo.bands[0].arcs is None else float(geo.bands[0].arcs.r.max())
    missed = pts[(d <= half - 1e-12 * (1 + half) - 1e-15 * big) & ~m]
    assert len(missed) == 0, f"{len(missed)} points of the band outside the lowered union, e.g. {missed[:3]}"
    limit = half + ARC_TOLERANCE + 1e-9
    over = d[m] - limit
    assert over.max(initial=-1.0) <= 0, f"a point of the union {over.max():.3g} mm beyond w/2 + tolerance"
    dv = geo.centre_line_distance(0, corners[:, 0], corners[:, 1])
    assert dv.max() <= limit, f"a corner {dv.max() - half:.3g} mm outside the band"
    # a disc at every point; a flat arc's chord also has discs of half + sagitta at its ends
    own = {(float(x), float(y)) for x, y in pl["points"]}
    assert all((x, y) in own for x, y in prims.circles[:, :2].tolist())
    assert (prims.circles[:, 2] >= half).all() and (prims.circles[:, 2] <= half + ARC_TOLERANCE).all()
    return prims


POLYLINES = {
    "straight": {"points": [[0, 0], [100, 0], [100, 50], [30, 80]], "width": 10},
    "tiny_bulge": {"points": [[0, 0], [100, 0]], "width": 10, "bulges": [1e-6]},
    "tiny_bulge_negative": {"points": [[0, 0], [100, 0]], "width": 10, "bulges": [-1e-6]},
    "semicircle": {"points": [[0, 0], [100, 0]], "width": 10, "bulges": [1.0]},
    "semicircle_cw": {"points": [[0, 0], [100, 0]], "width": 10, "bulges": [-1.0]},
    "near_semicircle": {"points": [[0, 0], [100, 0]], "width": 10, "bulges": [0.999999]},
    "just_major": {"points": [[0, 0], [100, 0]], "width": 10, "bulges": [-1.000001]},
    "major_arc": {"points": [[0, 0], [100, 0]], "width": 10, "bulges": [3.0]},
    "major_arc_cw": {"points": [[0, 0], [100, 0]], "width": 10, "bulges": [-2.0]},
    "nearly_full_circle": {"points": [[0, 0], [10, 0]], "width": 2, "bulges": [1e3]},
    "width_above_radius": {"points": [[0, 0], [10, 0]], "width": 40, "bulges": [0.5]},
    "width_equals_diameter": {"points": [[0, 0], [10, 0]], "width": 20, "bulges": [1.0]},
    "width_above_radius_major": {"points": [[0, 0], [10, 0]], "width": 40, "bulges": [-2.5]},
    "zero_width": {"points": [[0, 0], [100, 0], [50, 50]], "width": 0, "bulges": [0.4, 0]},
    "closed_mixed": {
        "points": [[0, 0], [100, 0], [50, 50]],
        "width": 6,
        "bulges": [0.4, -1, 2.0],
        "closed": True,
    },
    "closed_straight": {"points": [[0, 0], [100, 0], [50, 50]], "width": 6, "closed": True},
    "repeated_points": {
        "points": [[0, 0], [0, 0], [50, 0], [50, 0], [50, 40]],
        "width": 8,
        "bulges": [0.7, 0.3, -0.5, 0.2],
    },
    "all_one_point": {"points": [[5, 5], [5, 5], [5, 5]], "width": 8, "bulges": [0.3, 0.4]},
    "zigzag_arcs": {
        "points": [[0, 0], [20, 10], [40, 0], [60, 10], [80, 0]],
        "width": 12,
        "bulges": [0.5, -0.5, 0.9, -1.5],
    },
    "off_grid": {
        "points": [[0.1, 1 / 3], [math.pi, 7.77], [19.9, -3.3]],
        "width": 2.2,
        "bulges": [-0.37, 1.7],
    },
}


@pytest.mark.parametrize("name", list(POLYLINES))
def test_polyline_lowering_contains_the_band(name):
    _check_polyline_lowering(POLYLINES[name])


def test_polyline_lowering_contains_the_band_random():
    rng = np.random.default_rng(3)
    for seed in range(30):
        _check_polyline_lowering(_random_polyline(rng, 400.0, 300.0), seed)


@pytest.mark.parametrize("bulge", [1e-7, -1e-9, 1e-12, -1e-15, 1e-300])
def test_polyline_flat_bulges_lower_around_their_chord(bulge):
    """An arc too flat for an exact centre in floats (radius up to 1e300 mm) lies within its
    sagitta ``s`` of its chord: the union holds every point within ``w/2 - s`` of the chord
    and lies within ``w/2 + s + ARC_TOLERANCE`` of it (no ZeroDivisionError, no polygon
    tens of mm wide)."""
    pl = {"points": [[0.0, 0.0], [100.0, 0.0]], "width": 10.0, "bulges": [bulge]}
    prims = lower(_scene({"polylines": [pl]}))
    sag, half = abs(bulge) * 50.0, 5.0
    polys = [shapely.Polygon(p) for p in prims.polygons]
    rng = np.random.default_rng(1)
    pts = np.column_stack((rng.uniform(-10, 110, 20000), rng.uniform(-10, 10, 20000)))
    edge = np.column_stack((rng.uniform(-5, 105, 2000), np.full(2000, half - sag - 1e-9)))
    pts = np.concatenate([pts, edge, edge * [1, -1]])
    d = pt_segs_points(pts, (0.0, 0.0), (100.0, 0.0))
    m = np.zeros(len(pts), bool)
    for cx, cy, r in prims.circles:
        m |= np.hypot(pts[:, 0] - cx, pts[:, 1] - cy) <= r
    for p in polys:
        m |= shapely.intersects_xy(p, pts[:, 0], pts[:, 1])
    assert not ((d <= half - sag - 1e-12) & ~m).any()
    assert d[m].max() <= half + sag + ARC_TOLERANCE + 1e-9
    corners = np.concatenate(prims.polygons)
    assert pt_segs_points(corners, (0.0, 0.0), (100.0, 0.0)).max() <= half + sag + ARC_TOLERANCE + 1e-9


def pt_segs_points(pts: np.ndarray, a, b) -> np.ndarray:
    """Exact distance from many points to the segment a-b."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    t = np.clip(((pts[:, 0] - ax) * dx + (pts[:, 1] - ay) * dy) / (dx * dx + dy * dy), 0, 1)
    return np.hypot(ax + t * dx - pts[:, 0], ay + t * dy - pts[:, 1])


def test_polyline_large_radius_within_tolerance():
    _check_polyline_lowering({"points": [[0, 0], [100000, 0]], "width": 100, "bulges": [0.4]})


# =========================================================================== rasters


def _masks() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(7)
    out = {
        f"random{k}": rng.random((int(rng.integers(1, 14)), int(rng.integers(1, 14)))) < rng.uniform(0.1, 0.9)
        for k in range(12)
    }
    out.update(
        all=np.ones((6, 9), bool),
        checkerboard=(np.add.outer(np.arange(7), np.arange(8)) % 2).astype(bool),
        single_1x1=np.ones((1, 1), bool),
        single_in_7x5=np.eye(1, 35, 17, dtype=bool).reshape(7, 5),
        one_row=np.array([[1, 1, 0, 1, 1, 1, 0, 0, 1]], bool),
        one_column=np.array([[1], [1], [0], [1], [0], [1], [1]], bool),
        stripes=np.tile(np.array([[1], [0], [1], [1]], bool), (1, 6)),
        staircase=np.tril(np.ones((6, 6), bool)),
        empty=np.zeros((4, 5), bool),
    )
    return out


MASKS = _masks()


@pytest.mark.parametrize("name", list(MASKS))
def test_raster_rectangles_cover_exactly_the_occupied_cells(name):
    cells = MASKS[name]
    count = np.zeros(cells.shape, np.int64)
    for c0, r0, c1, r1 in raster_rectangles(cells).tolist():
        assert 0 <= c0 < c1 <= cells.shape[1] and 0 <= r0 < r1 <= cells.shape[0]
        count[r0:r1, c0:c1] += 1
    assert np.array_equal(count, cells.astype(np.int64))


@pytest.mark.parametrize("yaw", [0.0, 0.3, -2.0, math.pi / 2, math.pi])
@pytest.mark.parametrize(
    "name", ["random0", "random5", "all", "checkerboard", "single_1x1", "one_row", "one_column", "empty"]
)
def test_raster_lowering_is_the_cells(name, yaw):
    cells = MASKS[name]
    raster = Raster.of(cells, 2.5, (13.0, -4.0), yaw)
    prims = lower(_scene({"rasters": [raster]}))
    squares = cell_squares(raster)
    assert len(squares) == int(cells.sum())
    if not cells.any():
        assert prims.polygons == []
        return
    own = {(x, y) for sq in squares.tolist() for x, y in sq}
    for quad in prims.polygons:
        assert quad.shape == (4, 2)
        for x, y in quad.tolist():
            assert (x, y) in own, "a rectangle corner that is no cell corner"
    mine = shapely.union_all([shapely.Polygon(s) for s in squares])
    union = shapely.union_all([shapely.Polygon(q) for q in prims.polygons])
    total = sum(shapely.Polygon(q).area for q in prims.polygons)
    assert shapely.symmetric_difference(mine, union).area <= 1e-9 * mine.area
    assert total == pytest.approx(cells.sum() * 2.5**2, rel=1e-9)  # no overlap
    assert prims.polygon_owner.tolist() == [[4, 0]] * len(prims.polygons)


def test_heights_leave_out_what_misses_the_band():
    """An obstacle whose source height misses structure.z is left out by the lowering and
    by our geometry alike, and a planner goes through it."""
    obstacles = {
        "rasters": [Raster.of(np.ones((1, 1), bool), 40.0, (30.0, 30.0))],
        "polylines": [{"points": [[50, 0], [50, 100]], "width": 6}],
        "sources": [
            {"kind": "rasters", "first": 0, "z": [2000.0, 2500.0]},
            {"kind": "polylines", "first": 0, "z": [0.0, 500.0]},
        ],
    }
    low = _scene(obstacles, [(5, 50), (95, 50)], c=2, w=100, h=100, z=(0.0, 400.0))
    high = _scene(obstacles, [(5, 50), (95, 50)], c=2, w=100, h=100, z=(1000.0, 3000.0))
    assert [len(low.primitives().polygons), len(high.primitives().polygons)] == [1, 1]
    assert [b.name for b in SiteGeometry.of(low).bands] == ["polyline 0"]
    assert len(SiteGeometry.of(high).bands) == 0 and len(SiteGeometry.of(high).ring_sets) == 1
    assert bp.plan(low, "tangent").status == "infeasible"  # the pipe crosses the workspace
    r = bp.plan(high, "tangent")
    assert r.status == "exact" and r.metrics["length"] > 90.0  # around the raster cell


# =========================================================================== planning


def _leg_length(leg) -> float:
    return sum(g.length for g in leg.geometry())


def _check_plan(scene, result, geo: SiteGeometry) -> dict[int, float]:
    """Every exact leg keeps the clearance from the original obstacles (elements and
    points), starts and ends at its vertices and is continuous; its length by leg."""
    c = scene.effective_clearance
    lengths = {}
    for leg in result.legs:
        if leg.status != "exact":
            continue
        elements, points = shapes_of_leg(leg)
        assert elements and len(leg.points) >= 1
        for label, shapes in (("element", elements), ("point segment", points)):
            for k, shape in enumerate(shapes):
                d, name = geo.distance(shape)
                assert d >= c - TOL and d > 0.0, (
                    f"{result.planner} leg {leg.index} {label} {k} is {d!r} mm from {name}; clearance {c}"
                )
        geom = leg.geometry()
        first = geom[0].point(0.0)
        last = geom[-1].point(1.0)
        assert math.dist(first, leg.start) <= 1e-9 and math.dist(last, leg.goal) <= 1e-9
        for g0, g1 in itertools.pairwise(geom):
            assert math.dist(g0.point(1.0), g1.point(0.0)) <= 1e-9
        assert np.allclose(leg.points[0], leg.start, atol=1e-9) and np.allclose(
            leg.points[-1], leg.goal, atol=1e-9
        )
        lengths[leg.index] = _leg_length(leg)
    return lengths


def _pipe_tangent():
    c, half = 5.0, 7.0
    return _scene(
        {"polylines": [{"points": [[80.0, 100 - c - half], [220.0, 100 - c - half]], "width": 2 * half}]},
        [(20, 100), (280, 100)],
        c=c,
        w=300,
        h=200,
    ), 260.0


def _pipe_both_sides():
    """Two straight pipes, one each side, each exactly c from the chord (a corridor)."""
    c, half = 4.0, 3.0
    pls = [
        {"points": [[60.0, 100 - c - half], [240.0, 100 - c - half]], "width": 2 * half},
        {
            "points": [[60.0, 100 + c + half], [150.0, 100 + c + half], [240.0, 100 + c + half]],
            "width": 2 * half,
        },
    ]
    return _scene({"polylines": pls}, [(100, 100), (200, 100)], c=c, w=300, h=200), 100.0


def _raster_row_tangent():
    c, res = 6.0, 10.0
    cells = np.array([[1, 0, 1, 1, 0, 0, 1, 1], [1, 1, 1, 1, 1, 1, 1, 1]], bool)
    return _scene(
        {"rasters": [Raster.of(cells, res, (100.0, 100 - c - 2 * res))]},
        [(20, 100), (280, 100)],
        c=c,
        w=300,
        h=200,
    ), 260.0


def _raster_corner_vertex():
    """A structure vertex exactly c = 5 from a raster cell's corner (3-4-5), the chord
    grazing nothing else."""
    cells = np.ones((3, 3), bool)
    return _scene(
        {"rasters": [Raster.of(cells, 10.0, (70.0, 70.0))]}, [(103, 104), (190, 160)], c=5.0, w=200, h=200
    ), math.dist((103, 104), (190, 160))


def _region_hole_corridor():
    c, y = 5.0, 100.0
    region = {
        "outer": [[20.0, 20.0], [280.0, 20.0], [280.0, 180.0], [20.0, 180.0]],
        "holes": [[[40.0, y - c], [260.0, y - c], [260.0, y + c], [40.0, y + c]]],
    }
    return _scene({"regions": [region]}, [(40 + c, y), (260 - c, y)], c=c, w=300, h=200), 210.0


def _region_hole_edge_vertex():
    """Vertices inside a region's (concave) hole, each exactly c from a hole edge on its
    normal."""
    region = {
        "outer": [[0.0, 0.0], [300.0, 0.0], [300.0, 300.0], [0.0, 300.0]],
        "holes": [[[50.0, 50.0], [250.0, 50.0], [250.0, 250.0], [150.0, 150.0], [50.0, 250.0]]],
    }
    return _scene({"regions": [region]}, [(150, 60), (60, 100)], c=10.0, w=300, h=300), None


def _gap_cells():
    c = 5.0
    cells = np.ones((1, 15), bool)
    cells[0, 7] = False
    return _scene(
        {"rasters": [Raster.of(cells, 2 * c, (150 - 7.5 * 2 * c, 150.0))]},
        [(150, 40), (150, 260)],
        c=c,
        w=300,
        h=300,
    ), 220.0


def _gap_cells_rotated():
    """The one-cell gap of a raster turned a quarter turn (yaw pi/2): the gap along y."""
    c = 5.0
    cells = np.ones((1, 15), bool)
    cells[0, 7] = False
    raster = Raster.of(cells, 2 * c, (150.0, 150 - 7.5 * 2 * c), math.pi / 2)
    return _scene({"rasters": [raster]}, [(40, 150), (260, 150)], c=c, w=300, h=300), None


def _gap_bands():
    c, half = 4.0, 6.0
    pls = [
        {"points": [[20.0, 150.0], [150 - c - half, 150.0]], "width": 2 * half},
        {"points": [[150 + c + half, 150.0], [280.0, 150.0]], "width": 2 * half},
    ]
    return _scene({"polylines": pls}, [(150, 40), (150, 260)], c=c, w=300, h=300), 220.0


def _gap_regions():
    c = 6.0
    regions = [
        {"outer": [[0.0, 140.0], [150 - c, 140.0], [150 - c, 160.0], [0.0, 160.0]]},
        {
            "outer": [[150 + c, 140.0], [300.0, 140.0], [300.0, 160.0], [150 + c, 160.0]],
            "holes": [[[180.0, 145.0], [200.0, 145.0], [190.0, 155.0]]],
        },
    ]
    return _scene({"regions": regions}, [(150, 40), (150, 260)], c=c, w=300, h=300), 220.0


def _gap_raster_region():
    """A gap exactly 2 c between a raster cell and a region's edge, and a band touching both."""
    c = 5.0
    region = {"outer": [[0.0, 140.0], [145.0, 140.0], [145.0, 160.0], [0.0, 160.0]], "holes": []}
    raster = Raster.of(np.ones((2, 10), bool), 10.0, (155.0, 140.0))
    pl = {"points": [[60.0, 160.0], [60.0, 200.0]], "width": 8.0}
    return _scene(
        {"regions": [region], "rasters": [raster], "polylines": [pl]},
        [(150, 40), (150, 260)],
        c=c,
        w=300,
        h=300,
    ), 220.0


def _touching_kinds():
    """A raster sharing an edge with a region, a pipe lying on both, a closed structure
    around them."""
    region = {
        "outer": [[100.0, 100.0], [150.0, 100.0], [150.0, 200.0], [100.0, 200.0]],
        "holes": [[[110.0, 110.0], [140.0, 110.0], [125.0, 190.0]]],
    }
    raster = Raster.of(np.array([[1, 1, 0], [1, 1, 1], [0, 1, 1]], bool), 20.0, (150.0, 120.0))
    pl = {"points": [[100.0, 200.0], [210.0, 200.0], [210.0, 180.0]], "width": 10.0, "bulges": [0.0, 0.8]}
    return _scene(
        {"regions": [region], "rasters": [raster], "polylines": [pl]},
        [(60, 60), (280, 60), (280, 260), (60, 260)],
        c=8.0,
        w=320,
        h=320,
        closed=True,
    ), None


def _arc_pipe():
    """A curved pipe (bulge 0.5) the wall has to round, and a thick short arc (w/2 > R)."""
    pls = [
        {"points": [[100.0, 60.0], [200.0, 60.0]], "width": 10.0, "bulges": [-0.5]},
        {"points": [[240.0, 120.0], [250.0, 120.0]], "width": 30.0, "bulges": [1.5]},
    ]
    return _scene(
        {"polylines": pls}, [(20, 80), (280, 80), (150, 180)], c=5.0, w=300, h=200, closed=True
    ), None


SCENES = {
    f.__name__.lstrip("_"): f
    for f in (
        _pipe_tangent,
        _pipe_both_sides,
        _raster_row_tangent,
        _raster_corner_vertex,
        _region_hole_corridor,
        _region_hole_edge_vertex,
        _gap_cells,
        _gap_cells_rotated,
        _gap_bands,
        _gap_regions,
        _gap_raster_region,
        _touching_kinds,
        _arc_pipe,
    )
}


def _plan_all(scene):
    geo = SiteGeometry.of(scene)
    out = {}
    for name in PLANNERS:
        r = bp.plan(scene, name, check_overlap=False, time_limit=10.0)
        out[name] = (r, _check_plan(scene, r, geo))
    return out


def _compare_with_tangent(results, expected=None):
    tangent, t_len = results["tangent"]
    for name, (_r, lengths) in results.items():
        for i, length in lengths.items():
            assert tangent.legs[i].status == "exact", (
                f"{name} found leg {i}, tangent says {tangent.legs[i].status}"
            )
            assert t_len[i] <= length + 1e-6, f"{name} leg {i}: {length} < tangent {t_len[i]}"
    assert all(leg.status != "failed" for leg in tangent.legs)
    if expected is not None:
        assert tangent.status == "exact"
        assert t_len[0] == pytest.approx(expected, abs=1e-6)


@pytest.mark.parametrize("name", list(SCENES))
def test_planners_keep_the_clearance_at_the_clearance(name):
    scene, expected = SCENES[name]()
    results = _plan_all(scene)
    _compare_with_tangent(results, expected)


@pytest.mark.parametrize("seed", range(6))
def test_planners_keep_the_clearance_random_sites(seed):
    scene = site_scene("site_random", 1000 + seed)
    _compare_with_tangent(_plan_all(scene))


def _ring_region():
    return {
        "outer": [[100.0, 100.0], [200.0, 100.0], [200.0, 200.0], [100.0, 200.0]],
        "holes": [[[130.0, 130.0], [170.0, 130.0], [170.0, 170.0], [130.0, 170.0]]],
    }


def test_tangent_same_on_a_region_and_on_other_decompositions():
    """A square ring as a region (CDT triangles), as its own triangles given as plain
    polygons, and as four rectangles (our decomposition): the same shortest paths."""
    vertices = [(60, 60), (240, 150), (150, 240), (150, 150)]
    region = _scene({"regions": [_ring_region()]}, vertices, c=6.0, w=300, h=300, closed=True)
    tris = [t.tolist() for t in region.primitives().polygons]
    plain = _scene({"polygons": tris}, vertices, c=6.0, w=300, h=300, closed=True)
    rects = [
        [[100, 100], [200, 100], [200, 130], [100, 130]],
        [[100, 170], [200, 170], [200, 200], [100, 200]],
        [[100, 130], [130, 130], [130, 170], [100, 170]],
        [[170, 130], [200, 130], [200, 170], [170, 170]],
    ]
    four = _scene({"polygons": rects}, vertices, c=6.0, w=300, h=300, closed=True)
    runs = [bp.plan(s, "tangent", check_overlap=False) for s in (region, plain, four)]
    assert [leg.status for leg in runs[0].legs] == ["exact", "exact", "infeasible", "infeasible"]
    geo = SiteGeometry.of(region)
    for r in runs:
        _check_plan(region, r, geo)
        assert [leg.status for leg in r.legs] == [leg.status for leg in runs[0].legs]
    for i, leg in enumerate(runs[0].legs):
        if leg.status == "exact":
            assert _leg_length(runs[1].legs[i]) == _leg_length(leg)
            assert _leg_length(runs[2].legs[i]) == pytest.approx(_leg_length(leg), rel=1e-9)


def test_tangent_same_on_a_raster_and_on_its_cells():
    cells = np.random.default_rng(2).random((8, 9)) < 0.45
    raster = Raster.of(cells, 10.0, (100.0, 80.0), 0.25)
    vertices = [(40, 40), (260, 250), (40, 250)]
    a = _scene({"rasters": [raster]}, vertices, c=3.0, w=300, h=300)
    b = _scene({"polygons": [s.tolist() for s in cell_squares(raster)]}, vertices, c=3.0, w=300, h=300)
    ra, rb = (bp.plan(s, "tangent", check_overlap=False) for s in (a, b))
    _check_plan(a, ra, SiteGeometry.of(a))
    assert [leg.status for leg in ra.legs] == [leg.status for leg in rb.legs]
    for la, lb in zip(ra.legs, rb.legs, strict=True):
        if la.status == "exact":
            assert _leg_length(la) == pytest.approx(_leg_length(lb), rel=1e-9)


def test_verify_cli_on_an_exported_site_program(tmp_path):
    from beadpath.cli import app
    from typer.testing import CliRunner

    scene, _ = _touching_kinds()
    scene = scene.model_copy(update={"bead_width": 10.0})
    scene_path = scene.save(tmp_path / "site.yaml")
    runner = CliRunner()
    for planner in ("tangent", "astar"):
        result = bp.plan(bp.Scene.load(scene_path), planner)
        assert result.exact, [leg.reason for leg in result.legs]
        _check_plan(scene, result, SiteGeometry.of(scene))
        out = tmp_path / planner
        result.save(out)
        program = tmp_path / f"{planner}.gcode"
        r = runner.invoke(
            app, ["export", str(out / "toolpath.json"), "--format", "gcode", "-o", str(program)]
        )
        assert r.exit_code == 0, r.output
        r = runner.invoke(
            app,
            ["verify", str(program), "--scene", str(scene_path), "--toolpath", str(out / "toolpath.json")],
        )
        assert r.exit_code == 0 and "clean" in r.output, r.output


# =========================================================================== clearance 0: a reference


def _visibility_length(union, start, goal, vertices) -> float:
    """The shortest path from start to goal avoiding the interior of ``union`` (clearance 0):
    Dijkstra over the visibility graph of start, goal and the obstacles' vertices, a
    segment allowed when its interior misses the union's interior (shapely's DE-9IM)."""
    import heapq

    nodes = list(dict.fromkeys([tuple(start), tuple(goal), *map(tuple, np.asarray(vertices).tolist())]))
    pts = np.asarray(nodes, float)
    shapely.prepare(union)
    ii, jj = np.triu_indices(len(nodes), 1)
    ok = shapely.relate_pattern(shapely.linestrings(np.stack([pts[ii], pts[jj]], axis=1)), union, "F********")
    adj: list[list[tuple[int, float]]] = [[] for _ in nodes]
    for a, b in zip(ii[ok].tolist(), jj[ok].tolist(), strict=True):
        w = math.dist(nodes[a], nodes[b])
        adj[a].append((b, w))
        adj[b].append((a, w))
    dist = [math.inf] * len(nodes)
    dist[0] = 0.0
    heap = [(0.0, 0)]
    while heap:
        d, u = heapq.heappop(heap)
        if d > dist[u]:
            continue
        for v, w in adj[u]:
            if d + w < dist[v]:
                dist[v] = d + w
                heapq.heappush(heap, (d + w, v))
    return dist[1]


def _zero_clearance_scene(seed: int):
    rng = np.random.default_rng(seed)
    cells = rng.random((6, 7)) < 0.4
    raster = Raster.of(cells, 10.0, (60.0, 60.0))
    region = {
        "outer": [[150.0, 40.0], [230.0, 40.0], [230.0, 140.0], [190.0, 100.0], [150.0, 140.0]],
        "holes": [[[160.0, 50.0], [220.0, 50.0], [190.0, 80.0]]],
    }
    squares = cell_squares(raster)
    union = shapely.union_all(
        [shapely.Polygon(region["outer"], region["holes"]), *(shapely.Polygon(s) for s in squares)]
    )
    ends = []
    while len(ends) < 2:
        p = rng.integers(20, 280, 2).astype(float)
        if not union.intersects(shapely.Point(p)):
            ends.append(p.tolist())
    vertices = np.concatenate([squares.reshape(-1, 2), region["outer"], region["holes"][0]])
    scene = _scene({"rasters": [raster], "regions": [region]}, ends, c=0.0, w=300, h=300)
    return scene, union, vertices


@pytest.mark.parametrize("seed", range(8))
def test_tangent_equals_a_visibility_graph_at_clearance_0(seed):
    """At clearance 0 the shortest path among a raster and a region is (the limit of clear
    paths along) a visibility-graph path over their vertices: ``tangent`` equals it to 1e-9,
    and its elements never touch an obstacle. (These seeds have no passage of width 0,
    where the graph would pass and a clear path cannot: see the next tests.)"""
    scene, union, vertices = _zero_clearance_scene(seed)
    ref = _visibility_length(union, *scene.structure.vertices, vertices)
    r = bp.plan(scene, "tangent", check_overlap=False)
    assert r.status == "exact", r.legs[0].reason
    assert _leg_length(r.legs[0]) == pytest.approx(ref, rel=1e-9)
    line = shapely.LineString(r.legs[0].points)
    assert shapely.relate_pattern(line, union, "F********"), "the path enters an obstacle"
    _check_plan(scene, r, SiteGeometry.of(scene))  # d > 0: never touching


@pytest.mark.parametrize("others", [[], [[150.0, 250.0, 20.0]]], ids=["alone", "with_a_circle"])
def test_tangent_point_obstacle_on_the_chord_at_clearance_0(others):
    scene = _scene({"circles": [[150.0, 150.0, 0.0], *others]}, [(100, 150), (200, 150)], c=0.0, w=300, h=300)
    other = bp.plan(scene, "theta_star", check_overlap=False)
    assert other.status == "exact"
    _check_plan(scene, other, SiteGeometry.of(scene))
    r = bp.plan(scene, "tangent", check_overlap=False)
    assert r.status == "exact", r.legs[0].reason
    assert _leg_length(r.legs[0]) <= _leg_length(other.legs[0]) + 1e-6


def test_tangent_passes_a_width_0_polyline_end_on_the_chord_at_clearance_0():
    scene = _scene(
        {"polylines": [{"points": [[150, 150], [150, 250]], "width": 0}]},
        [(100, 150), (200, 150)],
        c=0.0,
        w=300,
        h=300,
    )
    r = bp.plan(scene, "tangent", check_overlap=False)
    _check_plan(scene, r, SiteGeometry.of(scene))
    assert _leg_length(r.legs[0]) == pytest.approx(100.0, abs=1e-6)


def test_obstacles_touching_at_a_point_close_the_passage_at_clearance_0():
    """A path keeps the clearance when ``d >= c - 1e-9`` *and* ``d > 0``
    (``env::keeps_clearance``: never touching an obstacle), so a passage of width 0 where
    two obstacles touch is closed even at clearance 0: ``tangent`` goes round a bow tie of
    two square regions (not through the shared corner) and proves a checkerboard raster's
    free cell enclosed; no other planner finds a way out either."""
    bowtie = _scene(
        {
            "regions": [
                {"outer": [[100.0, 100.0], [150.0, 100.0], [150.0, 150.0], [100.0, 150.0]]},
                {"outer": [[150.0, 150.0], [200.0, 150.0], [200.0, 200.0], [150.0, 200.0]]},
            ]
        },
        [(120, 180), (180, 120)],
        c=0.0,
        w=300,
        h=300,
    )
    assert not bowtie.environment().segment_clear(120.0, 180.0, 180.0, 120.0)
    r = bp.plan(bowtie, "tangent", check_overlap=False)
    _check_plan(bowtie, r, SiteGeometry.of(bowtie))
    assert _leg_length(r.legs[0]) == pytest.approx(100 + 2 * math.sqrt(1300), abs=1e-6)  # round a square
    cells = (np.add.outer(np.arange(6), np.arange(7)) % 2).astype(bool)
    board = _scene(
        {"rasters": [Raster.of(cells, 10.0, (60.0, 60.0))]}, [(95, 115), (85, 85)], c=0.0, w=300, h=300
    )
    results = _plan_all(board)
    assert results["tangent"][0].legs[0].cause == "enclosed"
    assert all(r.legs[0].status != "exact" for r, _ in results.values())


# =========================================================================== the soundness run


def test_soundness_kinds_counts_a_path_into_an_obstacle_as_written():
    """The run's site check fails a leg that crosses a thick pipe, through the record."""
    from benchmarks.soundness.check import SceneGeometry
    from benchmarks.soundness.run import leg_record

    scene, _ = _pipe_tangent()
    start, goal = (20.0, 100.0), (280.0, 80.0)
    leg = bp.LegResult(
        0,
        start,
        goal,
        "exact",
        "",
        np.array([start, goal]),
        [{"type": "line", "start": list(start), "end": list(goal)}],
        {"length": math.dist(start, goal)},
        {},
        0.0,
    )
    rec = leg_record(SceneGeometry.of(scene), leg, SiteGeometry.of(scene))
    assert rec["violation_kinds"].get("site_clearance") == 1
    assert rec["point_violation_kinds"].get("site_clearance") == 1
    assert "polyline 0 as written" in rec["examples"][-1]["detail"]


def test_soundness_kinds_run(tmp_path):
    from benchmarks.soundness.run import main

    code = main(
        [
            "--kinds",
            "--families",
            "site_random,site_tangent,site_gap",
            "--scenes",
            "6",
            "--out",
            str(tmp_path),
            "--planners",
            "tangent,astar",
            "--quiet",
        ]
    )
    data = json.loads((tmp_path / "soundness.json").read_text())
    assert data["families"] == ["site_random", "site_tangent", "site_gap"]
    t = data["summary"]["totals"]
    assert t["scenes"] == 6 and t["degenerate_scenes"] == 4
    assert code == 0 and t["violations"] == 0 and t["crashes"] == 0


# =========================================================================== the core's own lowering


def _core_distances(scene, pts: np.ndarray) -> np.ndarray:
    """The core's exact distance from each point to the obstacles it lowered (clearance 0)."""
    env = scene.model_copy(update={"clearance": 0.0}).environment()
    return np.array([env.point_distance(float(x), float(y)) for x, y in pts])


def _our_distances(scene, pts: np.ndarray) -> np.ndarray:
    geo = SiteGeometry.of(scene)
    if geo.bands and not geo.ring_sets and not len(geo.discs):  # bands alone: vectorised
        x, y = pts[:, 0], pts[:, 1]
        d = [np.maximum(geo.centre_line_distance(k, x, y) - b.half, 0.0) for k, b in enumerate(geo.bands)]
        return np.minimum.reduce(d)
    return np.array([geo.distance(("seg", x, y, x, y))[0] for x, y in pts.tolist()])


def _samples_near(vertices: np.ndarray, rng, n: int, pad: float) -> np.ndarray:
    lo, hi = vertices.min(0) - pad, vertices.max(0) + pad
    box = np.column_stack((rng.uniform(lo[0], hi[0], n), rng.uniform(lo[1], hi[1], n)))
    near = vertices[rng.integers(0, len(vertices), n)] + rng.normal(0, pad / 4, (n, 2))
    return np.concatenate([box, near, vertices])


def _core_region_matches(outer, holes, seed=0):
    scene = _scene({"regions": [{"outer": outer, "holes": holes}]}, c=0.0)
    rings = [np.asarray(r, float) for r in [outer, *holes]]
    edges = [(r, np.roll(r, -1, axis=0)) for r in rings]
    rng = np.random.default_rng(seed)
    along = [a + rng.uniform(0, 1, (len(a), 1)) * (b - a) for a, b in edges]
    pts = np.concatenate([_samples_near(np.concatenate(rings), rng, 300, 2.0), *along])
    core, ours = _core_distances(scene, pts), _our_distances(scene, pts)
    scale = 1 + np.abs(np.concatenate(rings)).max()
    worst = int(np.argmax(np.abs(core - ours)))
    assert abs(core[worst] - ours[worst]) <= 1e-9 * scale, (
        f"at {pts[worst].tolist()} the core's region is {core[worst]!r} mm away, the region {ours[worst]!r}"
    )


@pytest.mark.parametrize(
    "name",
    [n for n in REGIONS],
)
def test_core_lowers_regions_exactly(name):
    """The core's ear clipping: its distance from points inside, on and around the rings
    equals the region's (so its triangles are the region, no more, no less)."""
    _core_region_matches(*REGIONS[name])


def test_core_lowers_random_regions_exactly():
    for k, (outer, holes) in enumerate(_random_regions(8).values()):
        _core_region_matches(outer, holes, k)


@pytest.mark.parametrize("yaw", [0.0, 0.3, -2.0, math.pi / 2])
@pytest.mark.parametrize(
    "name", ["random0", "random5", "all", "checkerboard", "single_1x1", "one_row", "one_column"]
)
def test_core_lowers_rasters_exactly(name, yaw):
    raster = Raster.of(MASKS[name], 2.5, (13.0, -4.0), yaw)
    scene = _scene({"rasters": [raster]}, c=0.0)
    pts = _samples_near(cell_squares(raster).reshape(-1, 2), np.random.default_rng(2), 300, 3.0)
    core, ours = _core_distances(scene, pts), _our_distances(scene, pts)
    assert np.abs(core - ours).max() <= 1e-9 * 100


def _core_polyline_within(pl: dict, seed=0):
    """The core's band never smaller than the true band (its distance <= ours) and
    within ARC_TOLERANCE of it."""
    scene = _scene({"polylines": [pl]}, c=0.0, w=1e9, h=1e9)
    geo = SiteGeometry.of(scene)
    pts = np.asarray(pl["points"], float)
    rng = np.random.default_rng(seed)
    samples = [_samples_near(pts, rng, 300, pl["width"] + 5.0)]
    for b in geo.bands:  # on and just off the band's boundary
        if b.arcs is not None:
            for k in range(len(b.arcs)):
                a = b.arcs.start[k] + rng.uniform(0, 1, 100) * b.arcs.sweep[k]
                u = np.column_stack((np.cos(a), np.sin(a)))
                for rad in (b.arcs.r[k] + b.half, max(b.arcs.r[k] - b.half, 0.0)):
                    for eps in (-1e-6, 1e-6, 0.01):
                        samples.append(np.array([b.arcs.cx[k], b.arcs.cy[k]]) + (rad + eps) * u)
    pts = np.concatenate(samples)
    core, ours = _core_distances(scene, pts), _our_distances(scene, pts)
    over = core - ours
    assert over.max() <= 1e-9 * (1 + np.abs(pts).max()), f"the core's band is thinner by {over.max():.3g} mm"
    assert over.min() >= -(ARC_TOLERANCE + 1e-9), f"the core's band is {-over.min():.3g} mm too wide"


@pytest.mark.parametrize("name", list(POLYLINES))
def test_core_lowers_polylines_around_the_band(name):
    _core_polyline_within(POLYLINES[name])


def test_core_lowers_random_polylines_around_the_band():
    rng = np.random.default_rng(4)
    for seed in range(12):
        _core_polyline_within(_random_polyline(rng, 400.0, 300.0), seed)


@pytest.mark.parametrize("bulge", [1e-7, 1e-12, -1e-15])
def test_core_lowers_flat_bulges_around_the_band(bulge):
    _core_polyline_within({"points": [[0.0, 0.0], [100.0, 0.0]], "width": 10.0, "bulges": [bulge]})


def test_python_lowering_follows_an_in_place_edit():
    scene = _scene(
        {"polylines": [{"points": [[150, 100], [150, 140]], "width": 4}]},
        [(20, 150), (280, 150)],
        c=5.0,
        w=300,
        h=300,
    )
    assert scene.circles_array()[:, 2].tolist() == [2.0, 2.0]
    scene.obstacles.polylines[0].width = 40.0
    assert bp.plan(scene, "tangent").metrics["length"] > 260.0  # the core sees the new width
    assert scene.circles_array()[:, 2].tolist() == [20.0, 20.0]


def test_verify_geometry_agrees_with_the_core_on_flat_arcs():
    from benchmarks.soundness.check import SceneGeometry, check_leg

    pipe = {"points": [[50.0, 100.0], [150.0, 100.0]], "width": 10.0, "bulges": [1e-4]}  # sagitta 5e-3 mm
    scene = _scene({"polylines": [pipe]}, [(160, 50), (160, 150)], c=5.0, w=300, h=300)
    r = bp.plan(scene, "tangent")
    assert r.status == "exact" and _leg_length(r.legs[0]) == pytest.approx(100.0, abs=1e-6)
    _check_plan(scene, r, SiteGeometry.of(scene))  # clear of the pipe as written
    leg = r.legs[0]
    assert check_leg(SceneGeometry.of(scene), leg.start, leg.goal, list(leg.elements), leg.points).clear
