"""bp.Site: a prepared site changed one obstacle at a time (issue 17, part 1)."""

from __future__ import annotations

import math

import beadpath as bp
import pytest
from beadpath.errors import InvalidInputError


def _scene() -> bp.Scene:
    return bp.Scene.from_dict(
        {
            "workspace": {"width": 800, "height": 800},
            "bead_width": 20,
            "structure": {"kind": "closed", "vertices": [[200, 200], [600, 200], [600, 600], [200, 600]]},
            "obstacles": {
                "circles": [[400, 200, 30], [600, 400, 25]],
                "polygons": [[[380, 580], [420, 580], [420, 640], [380, 640]]],
            },
        }
    )


def _same(a: bp.PlanResult, b: bp.PlanResult) -> None:
    assert a.status == b.status
    for x, y in zip(a.legs, b.legs, strict=True):
        assert (x.status, x.cause) == (y.status, y.cause)
        if x.metrics:
            assert math.isclose(x.metrics["length"], y.metrics["length"], rel_tol=1e-12)


@pytest.mark.parametrize("planner", ["tangent", "astar", "prm"])
def test_a_site_plans_what_plan_plans_on_its_scene(planner):
    site = bp.Site(_scene())
    first = site.plan(planner, seed=4)
    _same(first, bp.plan(site.scene(), planner, seed=4))
    # the planner is kept: nothing to prepare on the unchanged site
    again = site.plan(planner, seed=4)
    assert again.setup_s == 0.0
    _same(again, first)


@pytest.mark.parametrize("planner", ["tangent", "astar"])
def test_changes_are_planned_as_a_fresh_scene_would_be(planner):
    site = bp.Site(_scene())
    site.plan(planner)
    pipe = site.add_circle(200.0, 400.0, 40.0)
    box = site.add_polygon([(380, 380), (420, 380), (420, 420)])
    assert site.revision == 2 and len(site) == 5 and site.ids() == [0, 1, 2, pipe, box]
    after = site.plan(planner)
    _same(after, bp.plan(site.scene(), planner))
    assert after.legs[3].metrics["length"] > 400.0  # the closing leg goes round the pipe
    moved = site.move(pipe, 150.0, 0.0)
    assert pipe not in site.ids() and moved in site.ids()
    _same(site.plan(planner), bp.plan(site.scene(), planner))
    site.remove(moved)
    site.remove(0)
    _same(site.plan(planner), bp.plan(site.scene(), planner))
    assert len(site.scene().obstacles.circles) == 1


def test_messages_name_the_obstacles_as_the_scene_numbers_them():
    site = bp.Site(_scene())
    site.add_circle(600.0, 600.0, 5.0)  # on a vertex: scene id 2 (circles first), site id 3
    r = site.plan("tangent")
    assert r.status == "infeasible"
    reasons = " ".join(leg.reason for leg in r.legs)
    assert "obstacle 2" in reasons and "obstacle 3" not in reasons


def test_bad_input_is_named_and_leaves_the_site_unchanged():
    site = bp.Site(_scene())
    with pytest.raises(InvalidInputError, match="id"):
        site.remove(99)
    with pytest.raises(InvalidInputError, match="id"):
        site.move(True, 1.0, 1.0)
    with pytest.raises(InvalidInputError, match="radius"):
        site.add_circle(100.0, 100.0, -1.0)
    with pytest.raises(InvalidInputError, match="x"):
        site.add_circle("a", 100.0, 1.0)  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match="polygon"):
        site.add_polygon([(0, 0), (1, 1)])
    assert site.revision == 0 and len(site) == 3
    with pytest.raises(InvalidInputError, match="scene"):
        bp.Site("scene.yaml")  # type: ignore[arg-type]
    print_scene = bp.Scene.from_dict({**_scene().to_dict(), "print": {"layers": 2}})
    with pytest.raises(InvalidInputError, match="one structure"):
        bp.Site(print_scene)
    with pytest.raises(bp.UnknownPlannerError):
        site.plan("nope")


def test_a_leg_from_any_point_is_the_plan_of_that_leg():
    """A query from mid-leg: the leg bp.plan plans between the same two points."""
    scene = bp.Scene.paper("open", "periodic", 9)
    site = bp.Site(scene)
    pid = site.add_circle(400.0, 400.0, 30.0)
    for planner in ("tangent", "astar"):
        leg = site.plan_leg((160.5, 398.25), (700.0, 700.0), planner)
        d = site.scene().to_dict()
        d["structure"] = {"kind": "open", "vertices": [[160.5, 398.25], [700.0, 700.0]]}
        fresh = bp.plan(bp.Scene.from_dict(d), planner)
        assert leg.status == fresh.legs[0].status == "exact"
        assert list(leg.elements) == list(fresh.legs[0].elements)
    site.remove(pid)
    with pytest.raises(bp.InvalidInputError) as err:
        site.plan_leg((-1.0, 5.0), (700.0, 400.0))
    assert err.value.field == "start"
    with pytest.raises(bp.InvalidInputError) as err:
        site.plan_leg((1.0, 5.0), "far")
    assert err.value.field == "goal"


def test_a_site_whose_graph_is_built_plans_what_plan_plans():
    """``prepare(graph=True)`` builds tangent's whole graph; the plans are bp.plan's, bit
    for bit (an exact structure, a leg from a point on an inflated circle, an infeasible
    leg), and a bad budget or planner is named."""
    scene = bp.Scene.paper("closed", "random", 64, seed=9)
    site = bp.Site(scene)
    built = site.prepare("tangent", graph=True)
    assert built["lists"] > 0 and built["bytes"] > 0 and built["tangents"] > built["lists"]
    assert site.prepare("tangent")["setup_s"] == 0.0
    _same(site.plan("tangent"), bp.plan(scene, "tangent"))
    (x, y, r) = scene.obstacles.circles[0]
    on = (x + r + scene.effective_clearance, y)  # on its inflated circle
    inside = (x, y)  # within the clearance: infeasible
    for a, b in ((on, (700.0, 700.0)), ((100.0, 100.0), inside)):
        fresh = bp.Site(scene).plan_leg(a, b, "tangent")
        leg = site.plan_leg(a, b, "tangent")
        assert (leg.status, (leg.metrics or {}).get("length")) == (
            fresh.status,
            (fresh.metrics or {}).get("length"),
        )
    assert site.plan_leg(inside, (700.0, 700.0), "tangent").status == "infeasible"
    with pytest.raises(bp.errors.ResourceLimitError, match="max_graph_bytes"):
        bp.Site(scene).prepare("tangent", graph=True, max_graph_bytes=1000)
    with pytest.raises(InvalidInputError, match="max_graph_bytes"):
        site.prepare("tangent", graph=True, max_graph_bytes=-1)
    with pytest.raises(InvalidInputError, match="no graph"):
        site.prepare("astar", graph=True)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"seed": 2**70}, "seed"),
        ({"seed": -1}, "seed"),
        ({"seed": True}, "seed"),
        ({"graph": "yes"}, "graph"),
        ({"graph": True, "max_graph_bytes": -1.0}, "max_graph_bytes"),
        ({"graph": True, "max_graph_bytes": float("inf")}, "max_graph_bytes"),
    ],
)
def test_prepare_refuses_bad_options_by_name(kwargs: dict, field: str) -> None:
    site = bp.Site(bp.Scene.paper("open", "periodic", 9))
    with pytest.raises(bp.BeadpathError, match=field):
        site.prepare("tangent", **kwargs)
