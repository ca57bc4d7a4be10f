"""``tangent`` on a prepared site in the peer benchmark (the counterpart of Polyanya's query
on its kept mesh): the core's ``Site.prepare``, the tool's paths and times, the report's
columns and targets, the plot's lines, and the runner's ``slow_reps`` (no peer needed; no
timings asserted)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
from beadpath import _core

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.peers import report, site_query  # noqa: E402
from benchmarks.peers.beadpath_adapter import tools  # noqa: E402
from benchmarks.peers.common import Outcome, Tool, measure_paths  # noqa: E402
from benchmarks.peers.runner import run_tool  # noqa: E402
from benchmarks.peers.tasks import obstacle_tasks  # noqa: E402


@pytest.fixture(scope="module")
def task():
    """The smoke run's 64-obstacle task (one open leg that wraps obstacles)."""
    return obstacle_tasks(smoke=True)[1]


def test_prepare_keeps_the_planner_for_the_next_plan(task):
    scene = task.scene
    ws = scene.workspace
    verts = scene.structure.vertices

    def site():
        return _core.Site(ws.width, ws.height, scene.effective_clearance, scene.circles_array(), [])

    fresh = site().plan(verts, False, "tangent", {}, scene.bead_width)
    assert fresh[3] > 0.0  # setup_s: prepared by the plan itself
    prepared = site()
    assert prepared.prepare("tangent") > 0.0
    assert prepared.prepare("tangent") == 0.0  # ready: nothing to do
    kept = prepared.plan(verts, False, "tangent", {}, scene.bead_width)
    assert kept[3] == 0.0
    assert kept[0] == fresh[0] == "exact"
    assert np.array_equal(np.asarray(kept[8][0][5]), np.asarray(fresh[8][0][5]))
    with pytest.raises(bp.BeadpathError, match="no_such"):
        prepared.prepare("no_such")
    with pytest.raises(bp.BeadpathError):
        prepared.prepare("tangent", {"bogus_param": 1.0})


def test_the_site_tool_finds_tangents_paths(task):
    out = site_query.run(task)
    plan = bp.plan(task.scene, "tangent")
    assert out.info["statuses"] == ["exact"]
    facts = measure_paths(task, out.paths, out.elements)
    ref = measure_paths(task, [leg.points for leg in plan.legs], [leg.elements for leg in plan.legs])
    assert facts["success"] and facts["keeps_clearance"] and facts["endpoints_ok"]
    assert facts["inside_workspace"]
    # the same path as bp.plan: the same length, bit for bit
    assert facts["length"] == ref["length"]
    assert facts["min_clearance"] == ref["min_clearance"]
    assert facts["length"] > math.dist(*task.legs[0]) + 1.0  # it goes round obstacles
    info = out.info
    assert out.plan_s == info["first_query_s"] > 0.0
    assert out.e2e_s == pytest.approx(info["build_s"] + info["first_query_s"])
    assert info["again_s"] > 0.0 and info["warmed_s"] > 0.0
    assert info["again_reps"] == site_query.QUERY_REPS and info["warm_legs"] == site_query.WARM_LEGS
    # the site whose graph is built answers as the first queries did, bit for bit
    assert info["graph_same"] is True and info["graph_first_s"] > 0.0
    assert info["graph_bytes"] > 0 and info["graph_build_s"] > 0.0


def test_warm_legs_are_clear_long_and_seeded(task):
    legs = site_query.warm_legs(task)
    assert legs == site_query.warm_legs(task)
    assert len(legs) == site_query.WARM_LEGS
    env = task.scene.environment()
    least = 0.5 * math.dist(*task.legs[0])
    for p, q in legs:
        assert math.dist(p, q) >= least
        for x, y in (p, q):
            assert env.point_distance(x, y) >= task.scene.effective_clearance + site_query.WARM_MARGIN


def test_the_tool_is_registered_for_the_obstacle_scaling_only(task):
    tool = next(t for t in tools() if t.name == site_query.TOOL_NAME)
    assert tool.family == "exact" and not tool.separate
    assert tool.supports(task)
    head = type(task)(name="h", group="headline", scene=task.scene)
    assert not tool.supports(head)


def _records() -> list[dict]:
    """Two sizes: the site's queries, tangent end to end, Polyanya 16-gon and 64-gon."""

    def rec(tool, e2e, plan, length=100.0, **info):
        return {
            "tool": tool,
            "family": "exact",
            "e2e_s": e2e,
            "plan_s": plan,
            "e2e_all_s": [e2e],
            "success": True,
            "keeps_clearance": True,
            "length": length,
            "legs_solved": 1,
            "legs": 1,
            "info": info,
        }

    out = []
    for n, k in ((64, 1.0), (65536, 100.0)):
        out.append(
            {
                "name": f"{n} obstacles",
                "group": "obstacles",
                "obstacles": n,
                "params": {"time_cap_s": 30.0, "peer_cap_s": 120.0},
                "skipped": [],
                "crosscheck": [],
                "results": [
                    rec("beadpath tangent", 0.004 * k, 0.003 * k),
                    rec(
                        site_query.TOOL_NAME,
                        0.003 * k,
                        0.002 * k,
                        build_s=0.001 * k,
                        again_s=0.0005 * k,
                        again_reps=5.0,
                        warmed_s=0.0015 * k,
                        warm_legs=3.0,
                        graph_build_s=0.004 * k,
                        graph_bytes=3.0 * (1 << 20),
                        graph_first_s=0.001 * k,
                        graph_same=True,
                    ),
                    rec("Polyanya 16-gon", 0.5 * k, 0.0008 * k, 100.01, build_s=0.5 * k),
                    rec("Polyanya 64-gon", 0.002 * k, 0.004 * k, 100.0, build_s=0.002 * k),
                ],
            }
        )
    return out


def test_report_sets_the_peers_query_against_the_sites():
    rows = report.exact_peers(_records())
    assert [r["obstacles"] for r in rows] == [64, 65536]
    for r in rows:
        site = r["site"]
        assert site["same_length_as_tangent"] and site["again_reps"] == 5 and site["warm_legs"] == 3
        p16 = r["peers"]["Polyanya 16-gon"]
        assert p16["query_vs_site_first"] == pytest.approx(0.4)  # 0.0008 / 0.002
        assert p16["query_vs_site_again"] == pytest.approx(1.6)  # 0.0008 / 0.0005
        assert p16["query_vs_site_warmed"] == pytest.approx(0.0008 / 0.0015)
        assert p16["query_vs_site_graph_first"] == pytest.approx(0.8)  # 0.0008 / 0.001
        assert p16["query_vs_tangent"] == pytest.approx(0.2)  # against tangent end to end
    md = "\n".join(report._exact_peers_md(rows))
    assert "| query / site first | query / site again | query / site graph |" in md
    assert (
        "| `tangent`, prepared site | 3.000 (1.000 build) |  | first 2.000, again 0.500, warmed 1.500, "
        "graph 1.000 (4.000 build, 3 MiB) |" in md
    )
    assert "| x0.40 | x1.6 | x0.80 |" in md
    # the targets against Polyanya 16-gon: e2e faster (x125), first query not within x2
    # (x0.40), the same query again within x2 (x1.6)
    assert "faster than its build + query: 64 yes (x125); 65,536 yes (x125)" in md
    assert "first query within x2 of its query: 64 no (x0.40); 65,536 no (x0.40)" in md
    assert "again within x2 of its query: 64 yes (x1.6); 65,536 yes (x1.6)" in md
    assert "graph built, first query within x2 of its query: 64 yes (x0.80); 65,536 yes (x0.80)" in md


def test_report_without_the_site_tool_has_no_site_columns_filled():
    recs = _records()
    for t in recs:
        t["results"] = [r for r in t["results"] if r["tool"] != site_query.TOOL_NAME]
    rows = report.exact_peers(recs)
    assert all("site" not in r for r in rows)
    assert all("query_vs_site_first" not in p for r in rows for p in r["peers"].values())
    assert "prepared site, first query within x2 of its query: -" in "\n".join(report._exact_peers_md(rows))


def test_plot_draws_the_prepared_site_query(tmp_path):
    import matplotlib

    with matplotlib.rc_context({"svg.fonttype": "none"}):
        paths = report.plot_scaling(_records(), "obstacles", tmp_path)
    svg = next(p for p in paths if p.suffix == ".svg").read_text()
    assert "tangent, prepared site query" in svg
    assert "tangent, prepared site, same query again" in svg
    assert "tangent, site with its graph built, first query" in svg
    assert "beadpath tangent site" not in svg  # not drawn as a tool of its own


def test_slow_reps_sets_the_runs_of_a_slow_tool(task):
    a, b = task.legs[0]
    slow = Outcome(paths=[np.array([a, b])], e2e_s=5.0, plan_s=1.0)
    tool = Tool("t", "exact", lambda t: slow, lambda t: True)
    for slow_reps, runs in ((None, 3), (1, 1), (5, 5), (9, 5)):
        kw = {} if slow_reps is None else {"slow_reps": slow_reps}
        rec = run_tool(task, tool, reps=5, memory=False, rss=False, **kw)
        assert rec["reps"] == runs, slow_reps
