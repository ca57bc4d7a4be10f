"""The printed bead as an obstacle: ``bp.plan(..., avoid_beads=True)``.

Checked independently of the core: the distance between the legs' polylines (shapely),
outside the joint zones around their shared vertices, computed here from the legs'
headings (docs/beads.md).
"""

from __future__ import annotations

import math

import beadpath as bp
import pytest
import shapely
from beadpath.paper import DEMO_CASES, DEMO_SEED, demo_scene

W = 20.0


def _scene(vertices, closed, *, clearance=20.0, polylines=()):
    return bp.Scene.from_dict(
        {
            "workspace": {"width": 800, "height": 800},
            "bead_width": W,
            "clearance": clearance,
            "structure": {"kind": "closed" if closed else "open", "vertices": [list(v) for v in vertices]},
            "obstacles": {"polylines": list(polylines)},
        }
    )


ZIGZAG = [(100, 100), (600, 100), (100, 400), (600, 400)]


def _heading(points, at_start):
    """The direction (unit) of a polyline leaving its first point or reaching its last."""
    pts = points if at_start else points[::-1]
    x0, y0 = pts[0]
    for x, y in pts[1:]:
        d = math.hypot(x - x0, y - y0)
        if d > 1e-9:
            return ((x - x0) / d, (y - y0) / d)
    return None


def _zone(into_pts, out_pts, w):
    """The joint zone's radius where a leg with points ``into_pts`` ends and one with
    ``out_pts`` starts: w / (2 sin(t / 2)) in [w, 10 w], t the corner's angle."""
    back = _heading(into_pts, at_start=False)  # from the vertex back along `into`
    out = _heading(out_pts, at_start=True)
    if back is None or out is None:
        return w
    t = math.acos(max(-1.0, min(1.0, back[0] * out[0] + back[1] * out[1])))
    s = math.sin(t / 2)
    return 10 * w if 2 * s * 10 <= 1 else max(w / (2 * s), w)


def _least_gap(result, closed):
    """The least distance between two legs' polylines outside the joint zones of the
    vertices they share (shapely, no core geometry), and where."""
    legs = [leg for leg in result.legs if leg.status == "exact"]
    n = len(result.legs)
    best = (math.inf, None)
    for a in legs:
        for b in legs:
            if b.index <= a.index:
                continue
            la, lb = shapely.LineString(a.points), shapely.LineString(b.points)
            zones = []
            if b.index == a.index + 1:
                zones.append((a.goal, _zone(a.points, b.points, W)))
            if closed and a.index == 0 and b.index == n - 1:
                zones.append((a.start, _zone(b.points, a.points, W)))
            for v, z in zones:
                # circumscribed about the zone (a buffer's vertices lie on the circle and
                # its sides inside it), so what is left lies outside the true disc
                disc = shapely.Point(v).buffer(z / math.cos(math.pi / 1024), quad_segs=256)
                la, lb = la.difference(disc), lb.difference(disc)
            if la.is_empty or lb.is_empty:
                continue
            d = la.distance(lb)
            if d < best[0]:
                best = (d, (a.index, b.index))
    return best


def _demo_crossings():
    """(case, planner) of the demo whose plan has a leg failed as self_crossing today."""
    out = []
    for case, structure, arrangement, count in DEMO_CASES:
        scene, _ = demo_scene(structure, arrangement, count)
        for planner in ("prm", "rrt_connect"):
            r = bp.plan(scene, planner, seed=DEMO_SEED)
            if any(leg.cause == "self_crossing" for leg in r.legs):
                out.append((case, planner))
    return out


def test_the_demo_cases_that_cross_today_are_clear_around_the_beads():
    crossing = _demo_crossings()
    assert crossing, "no demo case crosses today: nothing to show"
    cases = {c[0]: c for c in DEMO_CASES}
    for case, planner in crossing:
        _, structure, arrangement, count = cases[case]
        scene, _ = demo_scene(structure, arrangement, count)
        r = bp.plan(scene, planner, seed=DEMO_SEED, avoid_beads=True)
        assert r.status == "exact", (case, planner, [(leg.status, leg.reason) for leg in r.legs])
        gap, pair = _least_gap(r, scene.structure.closed)
        assert gap >= W - 1e-6, (case, planner, gap, pair)


@pytest.mark.parametrize("planner", ["tangent", "astar", "theta_star", "prm"])
def test_a_closed_zigzag_detours_and_keeps_the_beads_apart(planner):
    scene = _scene(ZIGZAG, closed=True)
    plain = bp.plan(scene, planner, seed=1)
    assert plain.legs[3].cause == "self_crossing"  # the straight way back crosses leg 1
    r = bp.plan(scene, planner, seed=1, avoid_beads=True, resolution=0.5)
    assert r.status == "exact", [(leg.status, leg.reason) for leg in r.legs]
    straight = math.dist(ZIGZAG[3], ZIGZAG[0])
    assert r.legs[3].metrics["length"] > straight + 50
    gap, pair = _least_gap(r, closed=True)
    # tangent's arcs become polygons around them: up to about the resolution's sagitta
    assert gap >= W - 1e-3, (gap, pair)


def test_a_bead_across_the_workspace_makes_the_leg_infeasible():
    scene = _scene([(0, 400), (800, 400), (400, 600), (400, 200)], closed=False)
    r = bp.plan(scene, "tangent", avoid_beads=True)
    leg = r.legs[2]
    assert (leg.status, leg.cause) == ("infeasible", "self_crossing"), leg.reason
    assert r.status == "infeasible"
    assert r.legs[0].status == r.legs[1].status == "exact"
    # without avoidance the leg crosses the wall and the check fails it
    plain = bp.plan(scene, "tangent")
    assert (plain.legs[2].status, plain.legs[2].cause) == ("failed", "self_crossing")


def test_tangent_around_the_beads_is_tangent_among_them_as_obstacles():
    # leg 0 a wall, leg 1 up from its end, leg 2 from the top back below the wall: it must
    # go round one end of leg 0's bead. Clearance 10, bead 20: the bead obstacle is the
    # centre line swept by 10 mm, a thick polyline of width 20.
    vs = [(100, 400), (500, 400), (500, 700), (100, 150)]
    r = bp.plan(_scene(vs, closed=False, clearance=10.0), "tangent", avoid_beads=True)
    assert r.status == "exact", [leg.reason for leg in r.legs]
    # the same leg alone among leg 0's bead and leg 1's bead outside 10 w of their
    # shared vertex (500, 700) (the zone cut the first time), as plain obstacles
    beads = [
        {"points": [[100, 400], [500, 400]], "width": W},
        {"points": [[500, 400], [500, 500]], "width": W},
    ]
    alone = bp.plan(_scene(vs[2:], closed=False, clearance=10.0, polylines=beads), "tangent")
    assert alone.status == "exact"
    a, b = r.legs[2].metrics["length"], alone.legs[0].metrics["length"]
    assert a == pytest.approx(b, rel=1e-9, abs=1e-6)
    # and it is a detour
    assert a > math.dist(vs[2], vs[3]) + 1


def test_avoid_beads_is_off_by_default_and_a_flag():
    scene = _scene(ZIGZAG, closed=True)
    assert bp.plan(scene, "astar").legs[3].cause == "self_crossing"
    with pytest.raises(bp.errors.InvalidInputError, match="avoid_beads"):
        bp.plan(scene, "astar", avoid_beads="yes")


def test_the_cli_takes_avoid_beads(tmp_path):
    from beadpath.cli.main import app
    from typer.testing import CliRunner

    path = tmp_path / "zigzag.yaml"
    _scene(ZIGZAG, closed=True).save(path)
    runner = CliRunner()
    plain = runner.invoke(app, ["plan", str(path), "-p", "astar", "-o", str(tmp_path / "a"), "--no-plot"])
    assert plain.exit_code == 1, plain.output
    avoid = runner.invoke(
        app, ["plan", str(path), "-p", "astar", "-o", str(tmp_path / "b"), "--no-plot", "--avoid-beads"]
    )
    assert avoid.exit_code == 0, avoid.output


@pytest.mark.parametrize("case", ["random-closed-64", "periodic-closed-128"])
def test_every_planner_keeps_the_beads_apart_on_the_closed_demo_cases(case):
    _, structure, arrangement, count = next(c for c in DEMO_CASES if c[0] == case)
    scene, _ = demo_scene(structure, arrangement, count)
    for info in bp.planners():
        r = bp.plan(scene, info.name, seed=DEMO_SEED, avoid_beads=True, resolution=0.5)
        gap, pair = _least_gap(r, closed=True)
        # arcs become polygons around them: within about 2e-3 mm at this resolution
        assert gap >= W - 1e-2, (info.name, gap, pair)
        for leg in r.legs:
            assert leg.status == "exact" or leg.reason, (info.name, leg.index)
