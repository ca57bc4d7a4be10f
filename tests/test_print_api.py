"""bp.plan_print: the print API over the core's print planner (docs/print.md)."""

from __future__ import annotations

import itertools
import math

import beadpath as bp
import pytest
from beadpath.errors import InvalidInputError, UnknownPlannerError


def _scene(**print_options):
    return bp.Scene.from_dict(
        {
            "workspace": {"width": 2000, "height": 1400},
            "bead_width": 20,
            "clearance": 10,
            "structures": [
                {
                    "id": "outer",
                    "kind": "closed",
                    "vertices": [[100, 100], [1900, 100], [1900, 1300], [100, 1300]],
                },
                {"id": "t", "kind": "open", "vertices": [[1000, 100], [1000, 1000]]},
                {"id": "x", "kind": "open", "vertices": [[500, 700], [1500, 700]]},
                {
                    "id": "short",
                    "kind": "open",
                    "vertices": [[300, 300], [700, 300], [700, 500]],
                    "layers": 2,
                },
            ],
            "obstacles": {"circles": [[1250, 700, 30], [1000, 400, 25], [1500, 1000, 60]]},
            "print": {"layers": 4, **print_options},
        }
    )


def test_a_print_plans_every_layer_and_counts_its_parts():
    r = bp.plan_print(_scene())
    assert isinstance(r, bp.PrintResult)
    assert r.status == "exact" and r.exact
    assert len(r.layers) == 4
    # the short wall is in layers 0 and 1 only
    in_layer = [{r.plans[p.plan].stroke for p in lay.passes if p.kind == "stroke"} for lay in r.layers]
    assert [len(s) for s in in_layer] == [4, 4, 3, 3]
    assert r.metrics["starts"] == 14 == r.summary["after_join"]["starts"]
    assert r.metrics["strokes"] == 4
    # layers 1.. start with the travel from the layer below; travels join consecutive strokes
    for lay in r.layers:
        kinds = [p.kind for p in lay.passes]
        assert "travel travel" not in " ".join(kinds) and kinds[-1] == "stroke"
        for a, b in zip(lay.passes, lay.passes[1:], strict=False):
            if a.kind == "travel":
                assert b.kind == "stroke"
    assert math.isclose(r.metrics["travel_length"], sum(lay.metrics["travel_length"] for lay in r.layers))
    # the layer heights follow print.layer_height (default half the bead width)
    assert [lay.z for lay in r.layers] == [10.0, 20.0, 30.0, 40.0]
    # the T junction split the through-wall of the outer room
    outer = r.strokes[0]
    assert (1000.0, 100.0) in outer.vertices and len(outer.parts) == 5


def test_plan_dispatches_a_print_and_the_old_scene_is_unchanged():
    r = bp.plan(_scene(), "tangent")
    assert isinstance(r, bp.PrintResult)
    old = bp.Scene.paper("open", "periodic", 9)
    assert isinstance(bp.plan(old, "astar", grid_size=10), bp.PlanResult)


def test_joining_makes_fewer_strokes_and_starts():
    apart = bp.plan_print(_scene())
    joined = bp.plan_print(_scene(join=True))
    assert joined.status == "exact"
    assert joined.summary["before_join"] == apart.summary["before_join"] | {}
    assert joined.summary["after_join"]["strokes"] < apart.summary["after_join"]["strokes"]
    assert joined.metrics["starts"] < apart.metrics["starts"]

    # every structure leg is printed once per layer, joined or not
    def leg_count(r):
        return sum(len(r.plans[p.plan].legs) for lay in r.layers for p in lay.passes if p.kind == "stroke")

    assert leg_count(joined) == leg_count(apart)


@pytest.mark.parametrize("planner", ["astar", "prm", "rrt_connect"])
def test_other_planners_print_the_same_floor_plan(planner):
    r = bp.plan_print(_scene(), planner, seed=3)
    assert r.status in {"exact", "failed"}
    assert r.planner == planner
    for plan in r.plans:
        for leg in plan.legs:
            assert leg.status == "exact" or leg.cause in {"self_crossing", "gave_up"}


def test_staggered_seams_move_the_start_of_a_closed_stroke():
    r = bp.plan_print(_scene(seam="staggered"))
    starts = []
    for lay in r.layers:
        for p in lay.passes:
            if p.kind == "stroke" and r.strokes[r.plans[p.plan].stroke].closed:
                starts.append(p.start_vertex)
    n = len(r.strokes[0].vertices)
    assert [(b - a) % n for a, b in itertools.pairwise(starts)] == [1, 1, 1]
    aligned = bp.plan_print(_scene(seam="vertex", seam_vertex=2))
    for lay in aligned.layers:
        for p in lay.passes:
            if p.kind == "stroke" and aligned.strokes[aligned.plans[p.plan].stroke].closed:
                assert p.start_vertex == 2


def _pipe_scene(layer_mode: str) -> bp.Scene:
    return bp.Scene.from_dict(
        {
            "workspace": {"width": 1000, "height": 1000},
            "bead_width": 20,
            "clearance": 10,
            "structures": [{"kind": "open", "vertices": [[100, 500], [900, 500]]}],
            "obstacles": {
                "circles": [[500, 500, 40]],
                "sources": [{"kind": "circles", "first": 0, "count": 1, "z": [45, 80]}],
            },
            "print": {"layers": 6, "layer_height": 10, "layer_mode": layer_mode},
        }
    )


def test_an_obstacle_of_the_upper_layers_shifts_the_wall_and_is_reported():
    each = bp.plan_print(_pipe_scene("each"))
    assert each.status == "infeasible"
    assert len(each.plans) == 2
    (s,) = each.shifts
    assert (s.structure, s.structure_leg, s.layer) == (0, 0, 4)  # layer 4 is [40, 50]
    assert 50.0 <= s.shift <= 52.5 and s.limit == 5.0
    # mode all plans the wall around the pipe in every layer: no shift
    every = bp.plan_print(_pipe_scene("all"))
    assert every.status == "exact" and not every.shifts and len(every.plans) == 1
    assert every.plans[0].legs[0].metrics["length"] > 800.0


def test_a_closed_room_travels_out_through_its_seam_or_lifts():
    scene = bp.Scene.from_dict(
        {
            "workspace": {"width": 1000, "height": 1000},
            "bead_width": 20,
            "structures": [
                {"kind": "closed", "vertices": [[300, 300], [700, 300], [700, 700], [300, 700]]},
                {"kind": "open", "vertices": [[450, 450], [550, 550]]},
            ],
            "print": {"layers": 2, "order": "given", "travel": {"lift": "when_needed"}},
        }
    )
    r = bp.plan_print(scene)
    assert r.status == "exact"
    # the open wall inside the room: from the room's seam the travel stays in the room
    travel = next(p.travel for p in r.layers[0].passes if p.kind == "travel")
    assert travel.status == "exact" and not travel.lift
    never = bp.Scene.from_dict(
        {**scene.to_dict(), "print": {"layers": 2, "order": "given", "travel": {"lift": "always"}}}
    )
    lifted = bp.plan_print(never)
    assert lifted.layers[0].metrics["lifts"] == 1


def test_bad_input_is_named():
    with pytest.raises(UnknownPlannerError):
        bp.plan_print(_scene(), "nope")
    with pytest.raises(InvalidInputError, match="seed"):
        bp.plan_print(_scene(), seed=-1)
    with pytest.raises(InvalidInputError, match="scene"):
        bp.plan_print("scene.yaml")  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match="grid_size"):
        bp.plan_print(_scene(), "astar", grid_size=-3)


def test_a_print_too_big_to_hold_is_refused_before_planning():
    from beadpath.api import MAX_PASSES
    from beadpath.errors import ResourceLimitError

    scene = bp.Scene.from_dict(
        {
            "workspace": {"width": 1000, "height": 1000},
            "structures": [
                {"kind": "open", "vertices": [[100, 100 + 5 * i], [900, 100 + 5 * i]]} for i in range(20)
            ],
            "print": {"layers": MAX_PASSES // 20 + 1},
        }
    )
    with pytest.raises(ResourceLimitError, match=r"structures\[\*\]\.layers"):
        bp.plan_print(scene)
