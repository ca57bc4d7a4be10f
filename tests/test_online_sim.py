"""The online print (issue 17, parts 3, 4 and 7): the simulator keeps the guarantees at
every change, re-plans like a fresh plan, and answers the worst moments and bad events
with a defined outcome. Checked by ``tests/online_check.py`` (independent geometry) and
``tests/print_check.plan_overlaps`` (the bead rule)."""

from __future__ import annotations

import math
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
from beadpath import _core
from beadpath.errors import InvalidInputError
from beadpath.online import Events, Simulator, load_events, parse_event, simulate
from beadpath.online.pieces import cut, end_of, length_of, pack
from online_check import clearance_problems, end_problems
from print_check import plan_overlaps

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
HEXAGON = EXAMPLES / "online-hexagon.yaml"
EVENTS = EXAMPLES / "online-events.yaml"


def _checked(r, *, beads: bool = True) -> None:
    assert clearance_problems(r) == []
    assert end_problems(r) == []
    if beads:
        assert plan_overlaps(r.executed, zone="path") == []


@pytest.fixture(scope="module")
def hexagon() -> bp.Scene:
    return bp.Scene.load(HEXAGON)


@pytest.mark.parametrize("strategy", ["unclear", "always"])
def test_the_example_prints_clear_around_what_it_learns(hexagon, strategy):
    r = simulate(hexagon, EVENTS, "tangent", strategy=strategy)
    assert r.outcome == "completed", r.reason
    assert r.executed.status == "exact"
    _checked(r)
    # half the obstacles were hidden and the sensor saw some of them; a bucket appeared
    seen = [i for c in r.changes for i in c.seen]
    assert len(seen) >= 10 and len(set(seen)) == len(seen)
    assert any(c.added for c in r.changes) and any(c.removed == [3] for c in r.changes)
    assert r.replans >= 1 and all(c.status == "exact" for c in r.changes if c.action == "replanned")
    # every obstacle of the world, removed ones too, is kept clear here
    world = r.world.environment()
    for e in r.executed.toolpath.geometry():
        if hasattr(e, "sweep"):
            continue
        assert world.segment_clear(*e.start, *e.end)
    assert r.competitive_ratio is not None and r.competitive_ratio >= 1 - 1e-9


def test_a_perfect_map_prints_the_offline_plan(hexagon):
    """Without events the machine prints the plan it made, which is the offline one."""
    r = simulate(hexagon, None, "tangent")
    assert r.outcome == "completed" and r.changes == [] and r.replans == 0
    assert r.competitive_ratio == pytest.approx(1.0, abs=1e-12)
    _checked(r)


def _random_events(scene: bp.Scene, rng: np.random.Generator) -> dict:
    """Hidden circles and obstacles that appear near the first plan's path."""
    sim = Simulator(scene, Events(), "tangent")
    sim.start()
    total = length_of(sim.rest)
    hidden = []
    for _ in range(int(rng.integers(0, 6))):
        s = float(rng.uniform(0.1, 0.95)) * total
        head, _ = cut(sim.rest, s)
        x, y = end_of(head[-1][0])
        hidden.append([x + float(rng.normal(0, 30)), y + float(rng.normal(0, 30)), float(rng.uniform(0, 20))])
    events = []
    for _ in range(int(rng.integers(0, 4))):
        at = float(rng.uniform(0, 0.9)) * total
        ahead = at + float(rng.uniform(0, 200))
        head, _ = cut(sim.rest, min(ahead, total - 1))
        x, y = end_of(head[-1][0])
        events.append({"at_length": at, "add": {"circles": [[x, y, float(rng.uniform(2, 25))]]}})
    return {
        "sensor": {"range": float(rng.uniform(40, 250))},
        "lookahead": float(rng.uniform(0, 40)),
        "hidden": {"circles": hidden},
        "events": events,
    }


@pytest.mark.parametrize("planner", ["tangent", "astar"])
def test_random_changes_keep_every_guarantee(planner):
    """Random scenes and events: whatever the outcome, the executed path keeps the
    clearance from what was known when it was printed, the bead rule, and reaches every
    vertex when it completes."""
    rng = np.random.default_rng(17)
    outcomes = {"completed": 0, "stopped": 0}
    for k in range(12):
        scene = bp.Scene.paper("closed", "random", 48, int(rng.integers(0, 10_000)))
        if not bp.plan(scene, "tangent").exact:
            continue
        ev = _random_events(scene, rng)
        r = simulate(scene, ev, planner, strategy="always" if k % 2 else "unclear", offline=False)
        outcomes[r.outcome] += 1
        assert r.outcome in ("completed", "stopped")
        assert (r.outcome == "stopped") == bool(r.reason)
        _checked(r, beads=planner == "tangent")
    assert outcomes["completed"] >= 3


class _Twin(Simulator):
    """A simulator that plans every re-plan twice: on its kept site and on a fresh one
    built from the obstacles it knows then, and records both."""

    pairs: list

    def _plan(self, verts, closed, printed, avoid, continues=False):
        raw, latency = super()._plan(verts, closed, printed, avoid, continues)
        ws = self.scene.workspace
        known = self.known()
        circles = [tuple(t.planned) for t in known if t.kind == "circle"]
        polygons = [np.asarray(t.planned) for t in known if t.kind == "polygon"]
        c = self.scene.effective_clearance
        fresh = _core.Site(ws.width, ws.height, c, circles, polygons, repair=True)
        again = fresh.plan(verts, closed, *self._plan_args, avoid, printed=printed, continues=continues)
        self.__dict__.setdefault("pairs", []).append((raw, again))
        return raw, latency


@pytest.mark.parametrize("planner", ["tangent", "astar", "dijkstra"])
def test_a_replan_is_the_fresh_plan(planner):
    """Re-planned on the kept site (the grid planners' lattice and D* Lite searches
    repaired) = planned afresh with the same knowledge on a new site (status and path),
    over many random changes; and the length of bp.plan's fresh plan (tested in
    crates/beadpath-core/src/site.rs for the grids)."""
    rng = np.random.default_rng(5)
    pairs = 0
    for _ in range(6):
        scene = bp.Scene.paper("closed", "random", 40, int(rng.integers(0, 10_000)))
        if not bp.plan(scene, "tangent").exact:
            continue
        sim = _Twin(scene, Events.from_dict(_random_events(scene, rng)), planner, strategy="always")
        sim.run()
        for raw, again in sim.__dict__.get("pairs", []):
            assert raw[0] == again[0]
            for a, b in zip(raw[8], again[8], strict=True):
                assert a[2] == b[2]
                # a repaired D* Lite search traces the path a fresh one traces
                assert np.array_equal(a[5], b[5])
            pairs += 1
    assert pairs >= 5


def _two_walls() -> bp.Scene:
    return bp.Scene.from_dict(
        {
            "workspace": {"width": 800, "height": 400},
            "bead_width": 20,
            "clearance": 20,
            "structure": {"kind": "open", "vertices": [[100, 200], [400, 200], [700, 200]]},
        }
    )


def test_an_obstacle_on_the_next_millimetre_stops_the_machine():
    """Inside the committed look-ahead: the machine stops where the nozzle is."""
    ev = {"lookahead": 20, "events": [{"at_length": 100, "add": {"circles": [[201, 200, 5]]}}]}
    r = simulate(_two_walls(), ev, "tangent")
    assert r.outcome == "stopped" and "look-ahead" in r.reason
    assert r.printed_length == pytest.approx(100.0)
    assert r.changes[-1].action == "stopped"
    _checked(r)


def test_an_obstacle_enclosing_the_nozzle_stops_it():
    ev = {"events": [{"at_length": 50, "add": {"circles": [[150, 200, 60]]}}]}
    r = simulate(_two_walls(), ev, "tangent")
    assert r.outcome == "stopped" and r.printed_length == pytest.approx(50.0)
    _checked(r)


def test_an_obstacle_on_a_vertex_ahead_stops_after_the_look_ahead():
    """No clear way can reach the vertex: the look-ahead is printed, then the machine
    stops; the legs not reached are reported, the reason names the vertex."""
    ev = {"lookahead": 20, "events": [{"at_length": 150, "add": {"circles": [[400, 210, 10]]}}]}
    r = simulate(_two_walls(), ev, "tangent")
    assert r.outcome == "stopped"
    assert "no clear way" in r.reason and "vertex" in r.reason
    assert r.printed_length == pytest.approx(170.0)
    assert r.executed.status == "failed" and r.executed.legs[1].status == "failed"
    _checked(r)


def test_a_later_removal_opens_the_way_again():
    """A re-plan that failed stops at the end of the look-ahead unless a change opens a
    way before the nozzle gets there."""
    ev = {
        "lookahead": 30,
        "events": [
            {"at_length": 150, "add": {"circles": [[400, 210, 10]]}},
            {"at_length": 160, "remove": [0]},
        ],
    }
    r = simulate(_two_walls(), ev, "tangent")
    assert r.outcome == "completed", r.reason
    assert [c.action for c in r.changes] == ["stopped", "replanned"]
    _checked(r)


def test_an_obstacle_across_the_path_ahead_is_planned_around():
    ev = {"lookahead": 20, "events": [{"at_length": 60, "add": {"circles": [[300, 200, 30]]}}]}
    r = simulate(_two_walls(), ev, "tangent")
    assert r.outcome == "completed" and r.replans == 1
    c = r.changes[0]
    assert c.action == "replanned" and c.from_point == pytest.approx((180.0, 200.0))
    # the offline plan leaves the first vertex already bending round the post; the
    # machine learnt of it with 80 mm printed straight: a little longer, never shorter
    assert 1.0 < r.competitive_ratio < 1.02
    _checked(r)


def test_a_replan_just_past_a_vertex_continues_the_leg():
    """The look-ahead ends 5 mm past a vertex: the rest is planned as the leg's own
    continuation (no false overlap with the bead that ends at the vertex)."""
    ev = {"lookahead": 20, "events": [{"at_length": 285, "add": {"circles": [[550, 200, 30]]}}]}
    r = simulate(_two_walls(), ev, "tangent")
    assert r.outcome == "completed", r.reason
    assert r.changes[0].from_point == pytest.approx((405.0, 200.0))
    _checked(r)


def test_the_sensor_sees_from_the_start_and_along_the_path():
    ev = {
        "sensor": {"range": 100},
        "hidden": {"circles": [[150, 230, 5], [500, 200, 10], [500, 390, 2]]},
    }
    r = simulate(_two_walls(), ev, "tangent")
    assert r.outcome == "completed"
    first = r.changes[0]
    assert first.action == "planned" and first.seen == [0]  # 56 mm from the first vertex
    later = r.changes[1]
    # circle 1 (radius 10 at x = 500) comes within 100 mm when the nozzle is at x = 390
    assert later.seen == [1] and later.at_length == pytest.approx(290.0, abs=1e-6)
    assert all(2 not in c.seen for c in r.changes)  # never within range
    _checked(r)


def test_a_narrow_field_of_view_sees_only_ahead():
    """A post 60 mm beside the wall at x = 300: in range (150 mm to its edge) from
    x = 300 - sqrt(155^2 - 60^2); there its bearing, 22.8 degrees, is inside a 60 degree
    view but not a 30 degree one (and nearer, the bearing only grows)."""
    hidden = {"circles": [[300, 260, 5]]}
    r = simulate(_two_walls(), {"sensor": {"range": 150, "fov": 60}, "hidden": hidden}, "tangent")
    (c,) = [c for c in r.changes if c.seen]
    assert c.at_length == pytest.approx(200 - math.sqrt(155**2 - 60**2), abs=1e-5)
    r = simulate(_two_walls(), {"sensor": {"range": 150, "fov": 30}, "hidden": hidden}, "tangent")
    assert not [c for c in r.changes if c.seen]
    r = simulate(_two_walls(), {"sensor": {"range": 150}, "hidden": hidden}, "tangent")
    (c,) = [c for c in r.changes if c.seen]
    assert c.at_length == pytest.approx(200 - math.sqrt(155**2 - 60**2), abs=1e-6)


def test_noise_with_a_margin_keeps_the_true_obstacles_clear():
    ev = {
        "sensor": {"range": 150, "noise": 5},
        "hidden": {
            "circles": [[400, 250, 10], [600, 175, 5]],
            "polygons": [[[250, 150], [270, 150], [260, 178]]],
        },
    }
    r = simulate(_two_walls(), ev, "tangent", seed=3)
    assert r.outcome == "completed", r.reason
    planned = [t for t in r.obstacles if t.origin == "hidden"]
    assert all(t.planned != t.shape for t in planned)
    _checked(r)


def test_events_at_the_start_and_past_the_end():
    ev = {
        "events": [
            {"at_length": 0, "add": {"circles": [[300, 200, 20]]}},
            {"at_length": 10_000, "add": {"circles": [[600, 200, 20]]}},
        ]
    }
    r = simulate(_two_walls(), ev, "tangent")
    assert r.outcome == "completed" and r.replans == 0
    assert r.changes[0].action == "planned" and r.changes[0].added == [0]
    assert len(r.changes) == 1
    _checked(r)


def test_at_time_is_length_at_the_speed():
    ev = {"speed": 25, "events": [{"at_time": 4, "add": {"circles": [[300, 200, 20]]}}]}
    r = simulate(_two_walls(), ev, "tangent")
    assert r.changes[0].at_length == pytest.approx(100.0) and r.changes[0].at_time == pytest.approx(4.0)


def test_a_move_is_a_new_id_known_at_once():
    scene = _two_walls().model_copy()
    d = scene.to_dict()
    d["obstacles"] = {"circles": [[300, 300, 10]]}
    ev = {"events": [{"at_length": 50, "move": {"id": 0, "by": [0, -95]}}]}
    r = simulate(bp.Scene.from_dict(d), ev, "tangent")
    assert r.changes[0].moved == [(0, 1)] and r.changes[0].action == "replanned"
    assert r.obstacles[0].gone_at == pytest.approx(50.0) and r.obstacles[1].known_at == pytest.approx(50.0)
    _checked(r)


def test_the_saved_files_read_back(tmp_path, hexagon):
    r = simulate(hexagon, EVENTS, "tangent")
    paths = r.save(tmp_path / "sim")
    for name in ("toolpath.json", "world.yaml", "replans.json", "simulation.json", "offline/toolpath.json"):
        assert paths[name].is_file()
    back = bp.PlanResult.load(paths["toolpath.json"])
    assert back.status == "exact" and len(back.legs) == 6
    world = bp.Scene.load(paths["world.yaml"])
    assert len(world.obstacles.circles) == 32 + 32 + 1
    import json

    summary = json.loads(paths["simulation.json"].read_text())
    assert summary["outcome"] == "completed" and summary["replans"] == r.replans
    assert summary["competitive_ratio"] == pytest.approx(r.competitive_ratio)


# ----------------------------------------------------------------- hostile events


@pytest.mark.parametrize(
    ("data", "field"),
    [
        ({"events": [{"at_length": -1, "remove": [0]}]}, "events[0].at_length"),
        ({"events": [{"at_length": float("nan"), "remove": [0]}]}, "events[0].at_length"),
        ({"events": [{"at_length": 5}]}, "add"),
        ({"events": [{"at_length": 5, "at_time": 1, "remove": [0]}]}, "at_time"),
        ({"events": [{"at_length": 5, "add": {"circles": [[1, 2]]}}]}, "events[0].add.circles[0][2]"),
        ({"sensor": {"range": 0}}, "sensor.range"),
        ({"sensor": {"range": 10, "fov": 400}}, "sensor.fov"),
        ({"hidden": {"circles": [[1, 2, 3]]}}, "hidden"),
        ({"lookahead": "far"}, "lookahead"),
        ({"bogus": 1}, "bogus"),
        ({"events": [{"at_length": 5, "add": {"circles": [[1, 2, 3]]}, "hidden": True}]}, "events[0].hidden"),
    ],
)
def test_bad_events_name_the_field(data, field):
    with pytest.raises(InvalidInputError) as err:
        Events.from_dict(data)
    assert err.value.field == field, str(err.value)


def test_removing_an_id_that_is_not_there_names_the_event():
    ev = Events.from_dict({"events": [{"at_length": 5, "remove": [0]}, {"at_length": 9, "remove": [0]}]})
    scene = _two_walls()
    d = scene.to_dict()
    d["obstacles"] = {"circles": [[300, 300, 10]]}
    with pytest.raises(InvalidInputError) as err:
        Simulator(bp.Scene.from_dict(d), ev, "tangent")
    assert err.value.field == "events[1].remove[0]"
    # an id added only later is not there yet either
    ev = Events.from_dict(
        {"events": [{"at_length": 9, "add": {"circles": [[1, 1, 1]]}}, {"at_length": 5, "remove": [1]}]}
    )
    with pytest.raises(InvalidInputError) as err:
        Simulator(bp.Scene.from_dict(d), ev, "tangent")
    assert err.value.field == "events[1].remove[0]"


@pytest.mark.parametrize(
    ("line", "field"),
    [
        ("{", "stdin line 3"),
        ("[1, 2]", "stdin line 3"),
        ('{"remove": [-1]}', "stdin line 3.remove[0]"),
        ('{"add": {"circles": [[1, 2, "x"]]}}', "stdin line 3.add.circles[0][2]"),
        ('{"add": {"circles": [[1, 2, NaN]]}}', "stdin line 3"),
        ("x" * 2_000_000, "stdin line 3"),
    ],
)
def test_a_bad_stream_line_names_the_line_and_field(line, field):
    with pytest.raises(InvalidInputError) as err:
        parse_event(line, "stdin line 3")
    assert err.value.field == field, str(err.value)


def test_a_bad_events_file_names_it(tmp_path):
    p = tmp_path / "ev.yaml"
    p.write_text("events: [{at_length: 5, remove: [x]}]\n")
    with pytest.raises(InvalidInputError) as err:
        load_events(p)
    assert "ev.yaml" in str(err.value) and err.value.field == "events[0].remove[0]"
    with pytest.raises(InvalidInputError):
        load_events(tmp_path / "ev.txt")


def test_the_simulator_refuses_what_it_cannot_print():
    with pytest.raises(InvalidInputError) as err:
        Simulator(_two_walls(), None, "tangent", strategy="sometimes")
    assert err.value.field == "strategy"
    with pytest.raises(InvalidInputError):
        Simulator(_two_walls(), None, "no-such-planner")
    with pytest.raises(InvalidInputError):
        Simulator("scene.yaml", None, "tangent")  # type: ignore[arg-type]


def test_first_unclear_and_first_within_refuse_bad_rows():
    site = _core.Site(800, 400, 20, [], [])
    with pytest.raises(InvalidInputError):
        site.first_unclear(np.array([[7, 0, 0, 1, 1, 0]], dtype=float))
    with pytest.raises(InvalidInputError):
        site.first_unclear(np.array([[1, 0, 0, -1, 0, 90]], dtype=float))
    with pytest.raises(InvalidInputError):
        _core.first_within(pack([]), [(0, 0, float("inf"))], [], 10.0)
    with pytest.raises(InvalidInputError):
        _core.first_within(pack([]), [], [], -1.0)
