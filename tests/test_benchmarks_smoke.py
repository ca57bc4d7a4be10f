"""Smoke run of the benchmark scripts: tiny sizes, one repetition, only peers that import.

Keeps ``benchmarks/`` working in CI; asserts structure and correctness facts, never timings.
Skips when none of the bench extra's peers is installed (CI installs only ``.[test]``).
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

# benchmarks/ is a top-level package of the repository, not of the installed distribution
ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

PEERS = ("ompl", "pyastar2d", "skimage", "networkx", "pathfinding", "extremitypathfinder")


def _installed() -> list[str]:
    return [m for m in PEERS if importlib.util.find_spec(m) is not None]


pytestmark = pytest.mark.skipif(
    not _installed(), reason="bench extra not installed (pip install -e .[bench])"
)


def test_peers_smoke(tmp_path, monkeypatch):
    from benchmarks.peers.__main__ import main

    # Polyanya's program is used where it is built, never built here (minutes of cargo)
    monkeypatch.setenv("BEADPATH_PEERS_NO_BUILD", "1")
    assert main(["--out", str(tmp_path), "--smoke", "--no-memory"]) == 0
    data = json.loads((tmp_path / "results.json").read_text())
    assert (tmp_path / "report.md").read_text().startswith("Run of")
    assert (tmp_path / "scaling_cells.png").stat().st_size > 0
    groups = {t["group"] for t in data["tasks"]}
    assert groups == {"headline", "cells", "obstacles", "search_rate"}
    for task in data["tasks"]:
        for rec in task["results"]:
            assert "error" not in rec, (task["name"], rec["tool"], rec.get("error"))
            # beadpath's own paths keep the full clearance on every task they solve
            if rec["tool"].startswith("beadpath") and rec.get("legs_solved"):
                assert rec["keeps_clearance"], (task["name"], rec["tool"], rec["min_clearance"])
        # tools solving the same optimal grid problem agree on its cost
        for c in task["crosscheck"]:
            assert c["agree"], (task["name"], c)
        _check_exact_peers(task)
    # the search-rate queries run a second time on the kept map, and that second run is
    # neither counted in the settled cells nor in the end-to-end time
    import beadpath as bp

    from benchmarks.peers.tasks import search_rate_tasks

    far = next(t for t in search_rate_tasks(smoke=True) if t.name.startswith("far"))
    rec_far = next(t for t in data["tasks"] if t["name"] == far.name)
    for planner in ("astar", "dijkstra"):
        rec = next(r for r in rec_far["results"] if r["tool"] == f"beadpath grid_path {planner}")
        once = bp.GridMap(far.occupancy).path(far.start_cell, far.goal_cell, planner=planner)
        assert rec["info"]["expansions"] == once.expansions
        assert rec["info"]["repeat_plan_s"] > 0
        assert rec["e2e_s"] >= rec["plan_s"]


def _check_exact_peers(task):
    """Polyanya and extremitypathfinder (where they ran and finished within their cap) keep
    the clearance, by beadpath's environment and by shapely, and are no shorter than
    ``tangent`` (their stand-ins contain the inflated circles)."""
    by_tool = {r["tool"]: r for r in task["results"]}
    tangent = by_tool.get("beadpath tangent")
    for name, rec in by_tool.items():
        if not name.startswith(("Polyanya", "extremitypathfinder")) or rec.get("over_cap"):
            continue
        assert rec["success"], (task["name"], name)
        assert rec["keeps_clearance"], (task["name"], name, rec["min_clearance"])
        assert rec["info"]["shapely"]["keeps_clearance"], (task["name"], name, rec["info"]["shapely"])
        if tangent and tangent.get("success"):
            assert rec["length"] >= tangent["length"] * (1 - 1e-6), (task["name"], name)


def test_baseline_smoke():
    from benchmarks import baseline_pythonrobotics as pr

    res = pr.run(reps=1, smoke=True)
    names = {r["planner"] for r in res["rows"]}
    assert {"astar", "dijkstra", "rrt", "prm"} <= names
    for r in res["rows"]:
        assert r["baseline_s"] > 0 and r["beadpath_s"] > 0
    # the re-implemented grid planners find a path of the optimal grid cost on both rule sets
    assert res["rows"][0]["baseline_legs_solved"] == res["rows"][0]["legs"]


def test_headline_smoke(tmp_path):
    from benchmarks import headline

    data = headline.run(reps=1, out=tmp_path / "headline.json", planners=["astar", "rrt"])
    assert set(data["cases"]) == {
        "random open 256",
        "random closed 64",
        "periodic open 128",
        "periodic closed 128",
    }
    assert (tmp_path / "headline.json").exists()
