"""Prints of random floor plans, checked independently (``tests/print_check.py``).

Three parts: the floor-plan generator (:func:`beadpath.generate.floor_plan`); the checker
itself, on prints built by hand (straight walls, straight travels) with faults put in;
and ``bp.plan_print`` on random floor plans with T, L and X junctions and partial-height
obstacles, for the planners ``tangent``, ``astar``, ``prm`` and ``rrt_connect``.
"""

from __future__ import annotations

import copy
import importlib.util
import itertools
import math
from pathlib import Path
from typing import Any

import beadpath as bp
import numpy as np
import pytest
import shapely
from beadpath import generate
from beadpath.errors import InvalidInputError
from beadpath.print_result import Layer, LayerShift, Pass, PrintResult, Stroke, StrokePart, StrokePlan, Travel
from beadpath.toolpath import LegResult
from print_check import (
    bead_problems,
    check_print,
    hausdorff,
    joint_zone,
    layer_problems,
    order_lengths,
    order_problems,
    outside,
    shift_problems,
    stroke_problems,
    travel_problems,
)
from shapely.geometry import LineString, Point, Polygon

# --------------------------------------------------------------------------- helpers


def _legs_of(s: dict[str, Any]) -> list[tuple[list[float], list[float]]]:
    v = s["vertices"]
    ring = v + v[:1] if s["kind"] == "closed" else v
    return list(itertools.pairwise(ring))


def _scene_of(data: dict[str, Any]) -> bp.Scene:
    """The scene of a print dict; before the print scene model lands, the same obstacles
    with the first structure as the old ``structure:``."""
    try:
        return bp.Scene.from_dict(data)
    except InvalidInputError:
        if "structures" not in data:
            raise
    old = {k: v for k, v in data.items() if k not in ("structures", "print")}
    first = data["structures"][0]
    old["structure"] = {"kind": first["kind"], "vertices": first["vertices"]}
    return bp.Scene.from_dict(old)


def _has_print_scenes() -> bool:
    try:
        bp.Scene.from_dict(
            {
                "workspace": {"width": 100, "height": 100},
                "structures": [{"kind": "open", "vertices": [[10, 10], [90, 10]]}],
            }
        )
    except InvalidInputError:
        return False
    return True


def _leg(k: int, a: tuple[float, float], b: tuple[float, float], pts: np.ndarray | None = None) -> LegResult:
    pts = np.array([a, b], np.float64) if pts is None else np.asarray(pts, np.float64)
    elements = [{"type": "line", "start": list(p), "end": list(q)} for p, q in itertools.pairwise(pts)]
    return LegResult(
        index=k,
        start=tuple(a),
        goal=tuple(b),
        status="exact",
        reason="",
        points=pts,
        elements=elements,
        metrics={"length": float(np.hypot(*np.diff(pts, axis=0).T).sum())},
        stats={},
        runtime_s=0.0,
    )


def _travel(
    a: tuple[float, float], b: tuple[float, float], *, via: list | None = None, lift: bool = False
) -> Travel:
    pts = np.array([a, *(via or []), b], np.float64)
    elements = [{"type": "line", "start": list(p), "end": list(q)} for p, q in itertools.pairwise(pts)]
    return Travel(
        start=tuple(a),
        goal=tuple(b),
        status="exact",
        reason="",
        cause="",
        lift=lift,
        elements=elements,
        points=pts,
        length=float(np.hypot(*np.diff(pts, axis=0).T).sum()),
    )


def straight_print(
    data: dict[str, Any],
    order: list[int] | None = None,
    *,
    reverse: set[int] = frozenset(),
    start: dict[int, int] | None = None,
    lift: bool = False,
    via: dict[int, list] | None = None,
) -> PrintResult:
    """A print of ``data``'s structures built by hand: each structure one stroke planned
    straight (one line element per leg) for all its layers, printed in ``order`` (default
    the list's), travels straight (through ``via[i]`` points for the i-th travel of each
    layer), closed strokes from vertex ``start[i]`` (default 0), open ones reversed when
    their index is in ``reverse``."""
    scene = _scene_of(data)
    w0 = float(data.get("bead_width", 20.0))
    opts = data.get("print", {})
    n_layers = int(opts.get("layers", 1))
    h = float(opts.get("layer_height") or w0 / 2)
    strokes, plans = [], []
    for i, s in enumerate(data["structures"]):
        w = float(s.get("bead_width", w0))
        v = [tuple(map(float, p)) for p in s["vertices"]]
        first, count = int(s.get("start_layer", 0)), int(s.get("layers", n_layers))
        legs = _legs_of(s)
        strokes.append(
            Stroke(
                i,
                v,
                s["kind"] == "closed",
                [StrokePart(i, k) for k in range(len(legs))],
                w,
                w / 2,
                first,
                count,
            )
        )
        plans.append(
            StrokePlan(
                i,
                i,
                list(range(first, first + count)),
                "exact",
                [_leg(k, tuple(a), tuple(b)) for k, (a, b) in enumerate(legs)],
                {},
            )
        )
    order = list(range(len(strokes))) if order is None else order
    top = max(s.first_layer + s.layers for s in strokes)
    layers = []
    here = None
    for k in range(top):
        passes = []
        n_travel = 0
        for i in order:
            s = strokes[i]
            if not s.first_layer <= k < s.first_layer + s.layers:
                continue
            v = s.vertices
            sv = (start or {}).get(i, 0)
            entry, exit_ = (v[sv], v[sv]) if s.closed else ((v[-1], v[0]) if i in reverse else (v[0], v[-1]))
            if here is not None and here != entry:
                passes.append(
                    Pass("travel", travel=_travel(here, entry, via=(via or {}).get(n_travel), lift=lift))
                )
                n_travel += 1
            passes.append(Pass("stroke", plan=i, start_vertex=sv, reversed=i in reverse))
            here = exit_
        layers.append(Layer(k, (k + 1) * h, (k * h, (k + 1) * h), "exact", passes, {}))
    return PrintResult(
        status="exact",
        planner="straight",
        params={},
        seed=0,
        resolution=1.0,
        scene=scene,
        strokes=strokes,
        plans=plans,
        layers=layers,
        shifts=[],
        metrics={},
        structure_metrics=[{} for _ in strokes],
        summary={},
        options={
            "layers": n_layers,
            "layer_height": h,
            "z0": 0.0,
            "order": opts.get("order", "auto"),
            "max_layer_shift": opts.get("max_layer_shift"),
            "travel": dict(opts.get("travel", {})),
        },
        setup_s=0.0,
        runtime_s=0.0,
    )


def house(**print_options: Any) -> dict[str, Any]:
    """A small hand-drawn plan: a closed shell 0..2000 x 0..1200 with a vertex at every
    junction, an inner wall meeting it in two T junctions (x = 1000), a short wall from
    the inner wall's middle (T) to an L with a second short wall, a free-standing pier."""
    return {
        "workspace": {"width": 3000, "height": 2000},
        "bead_width": 40,
        "structures": [
            {
                "id": "shell",
                "kind": "closed",
                "vertices": [[500, 400], [1500, 400], [2500, 400], [2500, 1600], [1500, 1600], [500, 1600]],
            },
            {"id": "inner", "kind": "open", "vertices": [[1500, 400], [1500, 1000], [1500, 1600]]},
            {"id": "stub", "kind": "open", "vertices": [[1500, 1000], [2000, 1000]]},
            {"id": "spur", "kind": "open", "vertices": [[2000, 1000], [2000, 1300]]},
            {"id": "pier", "kind": "open", "vertices": [[800, 800], [1100, 800]]},
        ],
        "print": {"layers": 3, "layer_height": 20, **print_options},
        "obstacles": {"circles": [[1000, 1200, 100], [2200, 700, 60]]},
    }


#: The house printed in nearest-neighbour order, every straight travel clear of the wet
#: beads: pier, stub, spur, inner backwards, the shell from vertex 1.
CLEAN = {"order": [4, 2, 3, 1, 0], "reverse": {1}, "start": {0: 1}}


def clean(data: dict[str, Any] | None = None, **kwargs: Any) -> PrintResult:
    """The house (or ``data``) printed in the :data:`CLEAN` order, structures added to
    the house after it."""
    data = house() if data is None else data
    order = CLEAN["order"] + list(range(len(CLEAN["order"]), len(data["structures"])))
    return straight_print(data, **{**CLEAN, "order": order, **kwargs})


# --------------------------------------------------------------------------- the generator


def test_floor_plan_is_deterministic_and_counts_its_walls():
    a = generate.floor_plan(3, walls=10, obstacles=30)
    assert a == generate.floor_plan(3, walls=10, obstacles=30)
    assert a != generate.floor_plan(4, walls=10, obstacles=30)
    walls = [s for s in a["structures"] if s["id"].startswith("w")]
    assert len(walls) == 10 and all(s["kind"] == "open" for s in walls)
    assert a["structures"][0]["id"] == "shell" and a["structures"][0]["kind"] == "closed"
    assert any(s["id"].startswith("room") and s["kind"] == "closed" for s in a["structures"])
    n = len(a["obstacles"].get("circles", [])) + len(a["obstacles"].get("polygons", []))
    assert n == 30
    ids = [s["id"] for s in a["structures"]]
    assert len(set(ids)) == len(ids)


def test_floor_plans_have_t_l_and_x_junctions():
    seen = {"T": 0, "L": 0, "X": 0}
    for seed in range(6):
        j = generate.junctions(generate.floor_plan(seed, walls=10, obstacles=0))
        for k in seen:
            seen[k] += j[k]
    assert all(v > 0 for v in seen.values()), seen


def test_floor_plan_designs_are_valid_prints():
    """Independent of the planners: every vertex keeps the clearance from every obstacle,
    legs of different structures meet only at shared vertices, parallel walls are apart."""
    for seed in range(5):
        data = generate.floor_plan(seed, walls=12, obstacles=60, partial=0.5)
        w = data["bead_width"]
        c = data.get("clearance", w / 2)
        shapes = [Point(x, y).buffer(r, 64) for x, y, r in data["obstacles"].get("circles", [])]
        shapes += [Polygon(p) for p in data["obstacles"].get("polygons", [])]
        obstacles = shapely.union_all(shapes)
        legs = [(i, LineString(ab)) for i, s in enumerate(data["structures"]) for ab in _legs_of(s)]
        verts = {tuple(p) for s in data["structures"] for p in s["vertices"]}
        for p in verts:
            assert obstacles.distance(Point(p)) > c + w, (seed, p)
        ws = data["workspace"]
        assert all(0 < x < ws["width"] and 0 < y < ws["height"] for x, y in verts)
        for a in range(len(legs)):
            for b in range(a + 1, len(legs)):
                (i, la), (j, lb) = legs[a], legs[b]
                if i == j:
                    continue
                inter = la.intersection(lb)
                if inter.is_empty:
                    assert la.distance(lb) >= 8 * w, (seed, i, j)
                else:
                    pts = {tuple(np.round(q, 9)) for q in shapely.get_coordinates(inter)}
                    assert pts <= {tuple(np.round(v, 9)) for v in verts}, (seed, i, j, pts)


def test_floor_plan_partial_obstacles_meet_some_layers():
    data = generate.floor_plan(2, walls=8, obstacles=80, partial=0.6, layers=12)
    h = data["print"]["layer_height"]
    top = data["print"]["layers"] * h
    srcs = data["obstacles"]["sources"]
    assert 0.4 * 80 < len(srcs) < 0.8 * 80
    forms = {s["note"] for s in srcs}
    assert forms == {"low", "high", "band", "above"}
    for s in srcs:
        lo, hi = s["z"]
        meets = [k for k in range(data["print"]["layers"]) if lo <= (k + 1) * h and k * h <= hi]
        if s["note"] == "above":
            assert hi > lo > top and not meets
        else:
            assert 0 < len(meets) < data["print"]["layers"], s
    # some obstacles stand across a wall's leg (the wall must go round them)
    walls = [LineString(ab) for s in data["structures"] for ab in _legs_of(s)]
    across = [
        (x, y, r)
        for x, y, r in data["obstacles"]["circles"]
        if any(Point(x, y).distance(seg) < r for seg in walls)
    ]
    assert across


def test_floor_plan_varied_layers_and_bad_arguments():
    data = generate.floor_plan(1, walls=12, obstacles=5, layers=10)
    layers = {s.get("layers", 10) for s in data["structures"]}
    assert 5 in layers and 10 in layers
    assert any(s.get("start_layer", 0) > 0 for s in data["structures"])
    plain = generate.floor_plan(1, walls=12, obstacles=5, layers=10, varied=False)
    assert all("layers" not in s and "start_layer" not in s for s in plain["structures"])
    for kwargs, field in (
        ({"walls": -1}, "walls"),
        ({"partial": 1.5}, "partial"),
        ({"cell": (10, 20)}, "cell"),
        ({"bead_width": 0}, "bead_width"),
        ({"layers": 0}, "layers"),
    ):
        with pytest.raises(InvalidInputError) as err:
            generate.floor_plan(0, **kwargs)
        assert err.value.field == field


@pytest.mark.skipif(not _has_print_scenes(), reason="the print scene model (structures:) has not landed")
def test_floor_plans_are_scenes():
    for seed in range(3):
        data = generate.floor_plan(seed, walls=8, obstacles=30)
        scene = bp.Scene.from_dict(data)
        assert scene.is_print()
        assert len(scene.print_structures()) == len(data["structures"])


# --------------------------------------------------------------------------- the checker


def test_checker_geometry_helpers():
    pts = np.array([[0.0, 0.0], [10.0, 0.0]])
    pieces = outside(pts, [(0.0, 0.0, 2.0), (10.0, 0.0, 3.0)])
    assert len(pieces) == 1 and np.allclose(pieces[0], [[2, 0], [7, 0]])
    assert outside(pts, [(5.0, 0.0, 20.0)]) == []
    assert len(outside(pts, [(5.0, 0.0, 1.0)])) == 2
    assert joint_zone(40, math.pi / 2) == pytest.approx(40)
    assert joint_zone(40, math.pi / 6) == pytest.approx(80)
    assert joint_zone(40, math.pi) == pytest.approx(400)
    a = np.array([[0.0, 0.0], [100.0, 0.0]])
    b = np.array([[0.0, 0.0], [50.0, 7.0], [100.0, 0.0]])
    assert hausdorff(a, b, 0.5) == pytest.approx(7.0, abs=1e-9)


def test_checker_end_zone_opens_at_corners():
    from print_check import LegPath, end_zone

    def leg(k, a, b):
        return LegPath(0, 0, k, np.array([a, b], np.float64), a, b, 40.0)

    corner = [leg(0, (0.0, 0.0), (100.0, 0.0)), leg(1, (0.0, 0.0), (0.0, 100.0))]
    assert end_zone(corner[:1], (0.0, 0.0), 40.0) == 40.0
    assert end_zone(corner, (0.0, 0.0), 40.0) == pytest.approx(40.0 / math.sin(math.pi / 4))
    straight = [corner[0], leg(2, (0.0, 0.0), (-100.0, 0.0))]
    assert end_zone(straight, (0.0, 0.0), 40.0) == pytest.approx(40.0)
    sharp = [corner[0], leg(3, (0.0, 0.0), (100.0, 1.0))]
    assert end_zone(sharp, (0.0, 0.0), 40.0) == pytest.approx(400.0)


def test_checker_passes_a_clean_print():
    res = clean()
    assert check_print(res) == []
    chosen, nearest = order_lengths(res)
    assert chosen == pytest.approx(nearest)
    # the house's straight travels in the list's order run along wet beads
    assert any("wet bead" in m for m in travel_problems(straight_print(house())))


def test_checker_finds_beads_too_close():
    data = house()
    # a wall 30 mm beside the pier, not sharing an end with it: closer than one bead width
    data["structures"].append({"id": "twin", "kind": "open", "vertices": [[800, 830], [1100, 830]]})
    found = bead_problems(clean(data))
    assert len(found) == 3 and all("30.0000 mm apart" in m for m in found)  # one per layer
    # 40 mm apart is allowed
    data["structures"][-1]["vertices"] = [[800, 840], [1100, 840]]
    assert bead_problems(clean(data)) == []


def test_checker_finds_crossing_walls_and_allows_joints():
    data = house()
    # an X made of two walls that do not share a vertex: the beads cross
    data["structures"].append({"id": "cross", "kind": "open", "vertices": [[950, 600], [950, 1000]]})
    assert bead_problems(clean(data))
    # the same X with a vertex of both at the crossing: joint zones, allowed
    data["structures"][-1]["vertices"] = [[950, 600], [950, 800], [950, 1000]]
    data["structures"][4]["vertices"] = [[800, 800], [950, 800], [1100, 800]]
    assert bead_problems(clean(data)) == []
    # a T whose stem ends on the bar's leg (no vertex there): a joint at the stem's end
    data["structures"][-1]["vertices"] = [[1000, 800], [1000, 1000]]
    assert bead_problems(clean(data)) == []
    # ... but a stem that stops 10 mm short of the bar is too close to it
    data["structures"][-1]["vertices"] = [[1000, 810], [1000, 1000]]
    assert bead_problems(clean(data))


def test_checker_finds_a_sharp_corner_too_close():
    data = house()
    data["structures"][4]["vertices"] = [[800, 800], [1400, 800]]
    # a wall leaving the pier's start at 10 degrees: its zone max(w, w / sin t) = 5.8 w
    # is where it comes within w of the pier
    t = math.radians(10)
    data["structures"].append(
        {
            "id": "sharp",
            "kind": "open",
            "vertices": [[800, 800], [800 + 600 * math.cos(t), 800 + 600 * math.sin(t)]],
        }
    )
    assert bead_problems(clean(data)) == []
    # at 3 degrees the zone is capped at 10 w = 400 mm, where the wall is 21 mm off
    t = math.radians(3)
    data["structures"][-1]["vertices"] = [[800, 800], [800 + 600 * math.cos(t), 800 + 600 * math.sin(t)]]
    found = bead_problems(clean(data))
    assert found and "20.9" in found[0]


def test_checker_zone_of_the_design_or_of_the_paths():
    data = house()
    data["structures"].append({"id": "up", "kind": "open", "vertices": [[1100, 800], [1100, 1000]]})
    res = clean(data)
    assert bead_problems(res) == []
    # the leg leaves the pier's end almost back along it (20.6 degrees), 15 mm off it at
    # 42.7 mm from the vertex: outside the design's zone (90 degrees: w = 40 mm), inside
    # the zone of the corner the paths make (40 / (2 sin 10.3 deg) = 112 mm)
    a, b = (1100.0, 800.0), (1100.0, 1000.0)
    res.plans[5].legs[0] = _leg(0, a, b, np.array([a, (1060.0, 815.0), b]))
    assert bead_problems(res) and bead_problems(res, zone="path") == []


def test_checker_finds_a_leg_folding_onto_itself():
    res = clean()
    a, b = (800.0, 800.0), (1100.0, 800.0)
    zig = np.array([a, (1000.0, 800.0), (1000.0, 830.0), (900.0, 830.0), (900.0, 790.0), b])
    res.plans[4].legs[0] = _leg(0, a, b, zig)
    assert any("folds" in m for m in bead_problems(res))


def test_checker_finds_a_leg_in_an_obstacle_of_its_layers_only():
    data = house()
    # a circle across the pier, only between 25 and 35 mm (layer 1 of 20 mm layers)
    data["obstacles"]["circles"].append([950, 800, 30])
    data["obstacles"]["sources"] = [{"kind": "circles", "first": 2, "count": 1, "z": [25, 35]}]
    found = stroke_problems(clean(data))
    assert len(found) == 1 and "circles[2]" in found[0]
    # above the print: nothing meets it
    data["obstacles"]["sources"][0]["z"] = [100, 200]
    assert stroke_problems(clean(data)) == []


def test_checker_finds_unreported_layer_shifts():
    res = clean()
    # the pier planned again for layers 1 and 2, 15 mm off the line in its middle
    res.plans[4].layers = [0]
    a, b = (800.0, 800.0), (1100.0, 800.0)
    res.plans.append(StrokePlan(5, 4, [1, 2], "exact", [_leg(0, a, b, np.array([a, (950.0, 815.0), b]))], {}))
    for layer in res.layers[1:]:
        for p in layer.passes:
            if p.kind == "stroke" and p.plan == 4:
                p.plan = 5
    found = shift_problems(res)
    assert len(found) == 1 and "not reported" in found[0] and "layer 1" in found[0]
    res.shifts = [LayerShift(4, 0, 4, 0, 1, 15.0, 10.0)]
    assert any("status exact" in m for m in shift_problems(res))
    res.status = "failed"
    assert shift_problems(res) == []
    res.shifts = [LayerShift(4, 0, 4, 0, 1, 12.0, 10.0)]
    assert any("reported shift 12.000 < measured 15.000" in m for m in shift_problems(res))
    # within the limit (10 mm = w / 4) nothing is due
    res.shifts, res.status = [], "exact"
    res.plans[5].legs[0] = _leg(0, a, b, np.array([a, (950.0, 809.0), b]))
    assert shift_problems(res) == []
    assert layer_problems(res) == []
    res.plans[5].layers = [2]
    assert any("covers layers [2]" in m for m in layer_problems(res))


def _replace_travel(res: PrintResult, layer: int, goal: tuple[float, float], via: list, **kw: Any) -> None:
    for p in res.layers[layer].passes:
        if p.kind == "travel" and p.travel.goal == goal:
            p.travel = _travel(p.travel.start, goal, via=via, **kw)
            return
    raise AssertionError(f"no travel to {goal}")


def test_checker_finds_travels_through_obstacles_and_wet_beads():
    res = clean()
    # pier -> stub by way of the circle at (2200, 700), radius 60
    _replace_travel(res, 0, (1500.0, 1000.0), [(2150.0, 700.0)])
    found = travel_problems(res)
    assert len(found) == 1 and "circles[1]" in found[0] and found[0].startswith("layer 0 pass 1")
    # spur -> inner by way of (1700, 900): across the stub's wet bead; lifted it may
    res = clean()
    _replace_travel(res, 1, (1500.0, 1600.0), [(1700.0, 900.0)])
    found = travel_problems(res)
    assert len(found) == 1 and "wet bead of stroke 2" in found[0] and found[0].startswith("layer 1")
    res = clean()
    _replace_travel(res, 1, (1500.0, 1600.0), [(1700.0, 900.0)], lift=True)
    assert travel_problems(res) == []
    # leaving the workspace
    res = clean()
    _replace_travel(res, 2, (1500.0, 1600.0), [(2000.0, 2100.0)])
    assert any("leaves the workspace" in m for m in travel_problems(res))


def test_checker_travel_obstacles_by_height():
    data = house()
    data["obstacles"]["circles"].append([1300, 900, 30])  # on the travel pier -> stub
    data["obstacles"]["sources"] = [{"kind": "circles", "first": 2, "count": 1, "z": [0, 10]}]

    def layers_hit(data: dict[str, Any]) -> set[str]:
        res = clean(data)
        assert stroke_problems(res) == []
        return {m.split(" pass")[0] for m in travel_problems(res) if "circles[2]" in m}

    assert layers_hit(data) == {"layer 0"}
    # above layer 0's band + the lift height (2 h = 40 mm): layers 1 and 2 only
    data["obstacles"]["sources"][0]["z"] = [70, 80]
    assert layers_hit(data) == {"layer 1", "layer 2"}
    data["print"]["travel"] = {"lift": "never"}
    assert layers_hit(data) == set()
    data["print"]["travel"] = {"lift_height": 100}
    assert layers_hit(data) == {"layer 0", "layer 1", "layer 2"}


def test_checker_finds_travels_that_do_not_join():
    res = clean()
    t = res.layers[0].passes[1].travel
    res.layers[0].passes[1].travel = _travel((t.start[0] + 5, t.start[1]), t.goal)
    assert any("nozzle is at" in m for m in travel_problems(res))
    res = clean()
    res.layers[1].passes = [p for p in res.layers[1].passes if p.kind == "travel" or p.plan != 4]
    assert any("layer 1 prints strokes [0, 1, 2, 3]" in m for m in layer_problems(res))


def test_checker_finds_an_order_worse_than_nearest_neighbour():
    res = straight_print(house(), order=[4, 3, 2, 1, 0], start={0: 1})
    chosen, nearest = order_lengths(res)
    assert chosen > nearest
    assert order_problems(res)
    res.options["order"] = "given"
    assert order_problems(res) == []


# --------------------------------------------------------------------------- plan_print

EXAMPLE_SCRIPT = Path(__file__).resolve().parents[1] / "examples" / "floor-plan.py"

PLANNERS = ("tangent", "astar", "prm", "rrt_connect")


def _small_plan(seed: int, **kwargs: Any) -> dict[str, Any]:
    """A small random floor plan: 6 walls, a shell, a room, 24 obstacles, 4 layers."""
    base = {"walls": 6, "obstacles": 24, "partial": 0.5, "layers": 4, "rooms": 1, "cell": (1000.0, 1600.0)}
    base.update(kwargs)
    return generate.floor_plan(seed, **base)


#: Options per planner (none today: rrt_connect's raw paths, hundreds of short segments,
#: plan in about 2 s; they took minutes before the core planned travels among the
#: nearby beads first).
PLANNER_OPTIONS: dict[str, dict[str, Any]] = {}


def _print(seed: int, planner: str = "tangent", **kwargs: Any) -> PrintResult:
    scene = bp.Scene.from_dict(_small_plan(seed, **kwargs))
    return bp.plan_print(scene, planner, seed=seed, **PLANNER_OPTIONS.get(planner, {}))


def _why(res: PrintResult) -> list[Any]:
    bad = [
        (p.index, p.stroke, [(leg.index, leg.cause) for leg in p.legs if leg.status != "exact"])
        for p in res.plans
    ]
    return [b for b in bad if b[2]]


def _cases() -> list[Any]:
    out = []
    for seed in (0, 1, 2):
        for planner in PLANNERS:
            out.append(pytest.param(seed, planner, id=f"{seed}-{planner}"))
    return out


@pytest.mark.parametrize(("seed", "planner"), _cases())
def test_plan_print_keeps_every_rule(seed, planner):
    """Every part of the print that has a path keeps the rules (joint zones as the core
    reads them: of the corner the planned paths make); tangent plans every part."""
    res = _print(seed, planner)
    assert res.status in ("exact", "infeasible", "failed")
    assert check_print(res, order=False, zone="path") == []
    assert layer_problems(res) == []
    if planner == "tangent":
        assert res.status == "exact", _why(res)
        # tangent keeps the joint zones of the design's corners too
        assert bead_problems(res) == []


@pytest.mark.xfail(
    strict=False,
    reason="the core's joint zone is the corner the planned paths make, which grid and sampling "
    "paths make sharper than the design's: their beads come closer than w outside the design's zone",
)
@pytest.mark.parametrize("planner", ["astar", "prm"])
def test_plan_print_beads_keep_the_design_zone(planner):
    assert bead_problems(_print(2, planner)) == []


@pytest.mark.parametrize("seed", range(4))
def test_plan_print_order_no_longer_than_nearest_neighbour(seed):
    res = _print(seed, varied=False)
    chosen, nearest = order_lengths(res)
    assert chosen <= nearest + 1e-6
    assert order_problems(res) == []


@pytest.mark.xfail(
    strict=False,
    reason="the core's tour is one order of every stroke, its cost that of a layer of them all: "
    "layers that print fewer strokes (low walls, a late start) can travel further than nearest neighbour",
)
@pytest.mark.parametrize("seed", [1, 4, "example"])
def test_plan_print_order_with_layers_of_fewer_strokes(seed):
    res = bp.plan_print(_example(), "tangent") if seed == "example" else _print(seed)
    assert order_problems(res) == []


@pytest.mark.parametrize("seed", [3, 4])
def test_plan_print_each_mode_reports_shifts(seed):
    """layer_mode each: walls go round the obstacles across them only in the layers
    those meet; the shifts over max_layer_shift are reported (and checked)."""
    res = _print(seed, on_walls=0.4, varied=False, print_options={"layer_mode": "each"})
    assert check_print(res) == []
    regrouped = [p for p in res.plans if len(p.layers) < res.strokes[p.stroke].layers]
    if res.shifts:
        assert res.status != "exact"
        assert all(sh.shift > sh.limit for sh in res.shifts)
    assert regrouped or not res.shifts


@pytest.mark.parametrize(
    "options",
    [
        {"join": True},
        {"seam": "staggered"},
        {"seam": "vertex", "seam_vertex": 1},
        {"order": "given"},
        {"travel": {"lift": "never"}},
        {"travel": {"lift": "always"}},
        {"travel": {"clearance": 35}},
    ],
)
def test_plan_print_options_keep_every_rule(options):
    res = _print(5, varied=False, print_options=copy.deepcopy(options))
    assert check_print(res, zone="path") == []
    if options.get("travel", {}).get("lift") == "always":
        # every travel with wet beads before it in its layer lifts (the first of a layer
        # has none: it stays down)
        after = [
            p.travel
            for x in res.layers
            for i, p in enumerate(x.passes)
            if p.kind == "travel" and any(q.kind == "stroke" for q in x.passes[:i])
        ]
        assert after and all(t.lift for t in after if t.length > 0)


def _example() -> bp.Scene:
    return bp.Scene.load(Path(__file__).resolve().parents[1] / "examples" / "floor-plan.yaml")


def test_the_example_is_its_script_output():
    spec = importlib.util.spec_from_file_location("floor_plan_example", EXAMPLE_SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert bp.Scene.from_dict(module.scene_dict()) == _example()


def test_the_example_plans_exact_with_tangent(tmp_path):
    scene = _example()
    res = bp.plan_print(scene, "tangent")
    assert res.status == "exact", _why(res)
    assert check_print(res, order=False) == []  # the order: see the xfail above
    # the same print read back from its toolpath.json (format beadpath.toolpath/2)
    res.save(tmp_path)
    back = PrintResult.load(tmp_path / "toolpath.json")
    assert check_print(back, order=False) == []
    assert order_lengths(back) == pytest.approx(order_lengths(res))
    # what the example is meant to show: several structures and layers, partial heights
    assert len(res.strokes) >= 8 and len(res.layers) >= 8
    tops = {s.first_layer + s.layers for s in res.strokes}
    assert len(tops) > 1
    assert any(src.z is not None for src in scene.obstacles.sources)
