"""The pieces of the exact-peer benchmark that need no peer installed: the polygonal
stand-ins, the shapely path check, the hard cap of a separate program and the runner's
over-cap rules (run in CI; no timings asserted)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.peers.common import Tool  # noqa: E402
from benchmarks.peers.runner import CapTracker  # noqa: E402
from benchmarks.peers.shapely_check import check_paths  # noqa: E402
from benchmarks.peers.stand_ins import circumscribed  # noqa: E402
from benchmarks.peers.tasks import density_scene, obstacle_tasks  # noqa: E402
from benchmarks.peers.worker import OverCapError, run_json  # noqa: E402


@pytest.mark.parametrize("sides", [16, 64])
def test_stand_ins_contain_the_inflated_circles(sides):
    circles = np.array([[10.0, 20.0, 0.0], [-5.0, 3.0, 7.5]])
    polys = circumscribed(circles, clearance=2.0, sides=sides)
    assert polys.shape == (2, sides, 2)
    for (x, y, r), p in zip(circles, polys, strict=True):
        poly = shapely.Polygon(p)
        assert poly.is_valid and poly.exterior.is_ccw
        disc = shapely.Point(x, y).buffer(r + 2.0, quad_segs=256)
        assert poly.buffer(1e-9).contains(disc)
        # circumscribed: every edge touches the inflated circle
        assert poly.exterior.distance(shapely.Point(x, y)) == pytest.approx(r + 2.0, rel=1e-12)


def test_shapely_check_measures_distance_to_the_circles():
    circles = np.array([[5.0, 5.0, 1.0]])
    path = np.array([[0.0, 0.0], [10.0, 0.0]])
    facts = check_paths(circles, clearance=4.0, paths=[path, None], tolerance=1e-9)
    assert facts["min_clearance"] == pytest.approx(4.0)
    assert facts["keeps_clearance"]
    tight = check_paths(circles, clearance=4.5, paths=[path], tolerance=1e-9)
    assert not tight["keeps_clearance"]
    assert check_paths(circles, 1.0, [None], 0.0)["min_clearance"] is None


def test_a_separate_program_is_killed_at_its_cap():
    sleeper = [sys.executable, "-c", "import time; time.sleep(30)"]
    with pytest.raises(OverCapError) as err:
        run_json(sleeper, {}, cap_s=0.5)
    assert err.value.cap_s == 0.5
    echo = [sys.executable, "-c", "import sys, json; print(json.dumps(json.load(sys.stdin)))"]
    assert run_json(echo, {"a": [1, 2]}, cap_s=30) == {"a": [1, 2]}
    fails = [sys.executable, "-c", "import sys; sys.exit('no')"]
    with pytest.raises(RuntimeError, match="exited 1"):
        run_json(fails, {}, cap_s=30)


def _tool(separate: bool) -> Tool:
    return Tool(name="t", family="exact", run=lambda t: None, supports=lambda t: True, separate=separate)


def test_over_cap_skips_the_larger_tasks():
    small, large = obstacle_tasks(smoke=True)
    tracker = CapTracker()
    tool = _tool(separate=True)
    tracker.note(small, tool, {"over_cap": True, "cap_s": 3.0})
    assert tracker.skip(large, tool) == f"over cap at {small.name}"
    # another tool is not affected
    assert tracker.skip(large, Tool("u", "exact", lambda t: None, lambda t: True)) is None


def test_the_trend_predicts_over_cap():
    tasks = obstacle_tasks(smoke=True)
    tracker = CapTracker()
    tool = _tool(separate=False)
    cap = tasks[0].params["time_cap_s"]
    # two sizes x16 apart, time x64 (n^1.5): the next x4 in size is predicted at x8
    a = density_scene(4, 1)
    b = density_scene(64, 1)
    ta = type(tasks[0])(name="a", group="obstacles", scene=a, params=tasks[0].params)
    tb = type(tasks[0])(name="b", group="obstacles", scene=b, params=tasks[0].params)
    tracker.note(ta, tool, {"e2e_s": 1.0, "e2e_all_s": [cap / 64]})
    tracker.note(tb, tool, {"e2e_s": 1.0, "e2e_all_s": [cap]})
    tc = type(tasks[0])(name="c", group="obstacles", scene=density_scene(256, 1), params=tasks[0].params)
    why = tracker.skip(tc, tool)
    assert why is not None and why.startswith("predicted over cap")
    assert math.isclose(float(why.split("(")[1].split()[0]), 8 * cap, rel_tol=0.01)


def test_each_tool_answers_to_its_own_cap():
    from benchmarks.peers.common import Outcome
    from benchmarks.peers.runner import run_tool

    task = obstacle_tasks(smoke=True)[0]
    task.params = {**task.params, "time_cap_s": 30.0, "peer_cap_s": 120.0}
    a, b = task.legs[0]
    slow = Outcome(paths=[np.array([a, b])], e2e_s=45.0, plan_s=1.0)
    for separate, over in ((True, False), (False, True)):
        tool = Tool("t", "exact", lambda t: slow, lambda t: True, separate=separate)
        rec = run_tool(task, tool, reps=1, memory=False, rss=False, smoke=True)
        assert bool(rec.get("over_cap")) is over, separate
