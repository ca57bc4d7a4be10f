"""The online study (issue 17, part 6): the scenario generator
(``beadpath.online.scenarios.online_events``) and the study's online sweeps: their
config, their trials (``beadpath.online.simulate`` under a drawn scenario), the store's
online columns and the report's figures and tables.

Independent checks: the hidden and kept circles against the scene's own (as multisets),
the late obstacles' distance to the first plan with shapely, the stored rows read with
sqlite3, the figures opened with Pillow, the CLI run as a real subprocess."""

from __future__ import annotations

import json
import math
import sqlite3
import subprocess
import sys
from collections import Counter
from pathlib import Path

import beadpath as bp
import pytest
import shapely
import yaml
from beadpath.errors import InvalidInputError
from beadpath.online import simulate
from beadpath.online.scenarios import online_events
from beadpath.online.world import World
from beadpath.study.config import StudyConfigError, load_config, online_config_path, parse_config
from beadpath.study.executors import SerialExecutor
from beadpath.study.online import ONLINE_COLUMNS, ONLINE_OPTIONS, stop_cause
from beadpath.study.runner import expand_study, run_study
from beadpath.study.store import COLUMNS, Store
from beadpath.study.worker import run_trial
from beadpath.toolpath import element_from_dict
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
#: Feasible seeds of the closed hexagon among 64 random obstacles (shared/data/feasible-seeds.json).
SEEDS = [5, 6, 9, 11, 13, 14, 15, 16, 17, 20]


@pytest.fixture(scope="module")
def hexagon():
    return bp.Scene.paper("closed", "random", 64, 5)


def _circles(scene) -> list[tuple[float, ...]]:
    return [tuple(float(v) for v in c) for c in scene.obstacles.circles]


# --------------------------------------------------------------------------- the generator


@pytest.mark.parametrize("share", [0.0, 0.25, 0.5, 0.7, 1.0])
def test_a_share_of_the_circles_is_hidden_and_none_is_lost(hexagon, share):
    known, ev = online_events(hexagon, hidden=share, seed=3)
    full = _circles(hexagon)
    kept = _circles(known)
    hidden = [tuple(c) for c in ev.hidden.circles]
    assert len(hidden) == math.floor(share * len(full) + 0.5)
    assert Counter(kept + hidden) == Counter(full)
    # each list keeps the scene's order
    where = {c: i for i, c in enumerate(full)}
    assert [where[c] for c in kept] == sorted(where[c] for c in kept)
    assert [where[c] for c in hidden] == sorted(where[c] for c in hidden)
    assert ev.events == [] and ev.sensor is not None and ev.sensor.range == 150.0


def test_the_ids_are_the_events_ids(hexagon):
    known, ev = online_events(hexagon, hidden=0.25, late=3, seed=1)
    w = World(known, ev)
    origins = [t.origin for t in w.obstacles]
    assert origins == ["scene"] * 48 + ["hidden"] * 16 + ["added"] * 3
    for t, c in zip(w.obstacles[48:64], ev.hidden.circles, strict=True):
        assert t.hidden and tuple(t.shape) == tuple(c)
    late = w.obstacles[64:]
    assert [t.appears_at for t in late] == sorted(t.appears_at for t in late)
    assert all(not t.hidden for t in late)


def test_the_scenario_is_a_function_of_the_seed(hexagon):
    a = online_events(hexagon, hidden=0.5, late=4, noise=2.0, seed=7)
    b = online_events(hexagon, hidden=0.5, late=4, noise=2.0, seed=7)
    c = online_events(hexagon, hidden=0.5, late=4, noise=2.0, seed=8)
    assert a[0].to_dict() == b[0].to_dict() and a[1].model_dump() == b[1].model_dump()
    assert a[1].hidden.circles != c[1].hidden.circles
    assert [e.at_length for e in a[1].events] != [e.at_length for e in c[1].events]


def _first_plan_line(known) -> shapely.LineString:
    """The first plan (nothing hidden: the plan of the known scene) densely sampled."""
    r = bp.plan(known, "tangent", avoid_beads=True)
    assert r.status == "exact"
    pts = []
    for leg in r.legs:
        for d in leg.elements:
            e = element_from_dict(d)
            pts += [e.point(i / 200) for i in range(201)]
    return shapely.LineString(pts)


def test_late_obstacles_stand_on_the_first_path_ahead_of_the_look_ahead(hexagon):
    near, radius = 15.0, 25.0
    known, ev = online_events(hexagon, hidden=0.0, late=8, seed=2, late_near=near, late_radius=radius)
    line = _first_plan_line(known)
    verts = [tuple(v) for v in known.structure.vertices]
    assert len(ev.events) == 8
    at = [e.at_length for e in ev.events]
    assert at == sorted(at) and at[0] >= 0 and at[-1] < line.length
    for e in ev.events:
        assert e.add is not None and not e.hidden and e.at_time is None
        ((x, y, r),) = e.add.circles
        assert r == radius
        p = shapely.Point(x, y)
        assert line.distance(p) <= near + 1e-6
        # it stands ahead of where the nozzle is when it appears, past the committed look-ahead
        assert line.project(p) >= e.at_length + ev.lookahead - near
        assert min(math.dist((x, y), v) for v in verts) > radius + known.effective_clearance


def test_sensor_settings_and_margin(hexagon):
    _, ev = online_events(hexagon, range=75, fov=120, noise=5, lookahead=10, speed=20)
    assert (ev.sensor.range, ev.sensor.fov, ev.sensor.noise, ev.sensor.grow) == (75, 120, 5, 5)
    assert (ev.lookahead, ev.speed) == (10, 20)
    _, ev = online_events(hexagon, noise=5, margin=8)
    assert ev.sensor.grow == 8


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"hidden": 1.5}, "hidden"),
        ({"hidden": True}, "hidden"),
        ({"late": -1}, "late"),
        ({"late": 2.5}, "late"),
        ({"range": 0}, "range"),
        ({"fov": 400}, "fov"),
        ({"noise": -1}, "noise"),
        ({"margin": float("nan")}, "margin"),
        ({"seed": -3}, "seed"),
        ({"speed": 0}, "speed"),
        ({"late_radius": -1}, "late_radius"),
    ],
)
def test_bad_arguments_name_the_argument(hexagon, kw, field):
    with pytest.raises(InvalidInputError) as info:
        online_events(hexagon, **kw)
    assert info.value.field == field


def test_a_print_scene_is_refused():
    from beadpath.generate import floor_plan

    scene = bp.Scene.from_dict(floor_plan(0, 3, 4, 0.5, rooms=0, layers=2))
    with pytest.raises(InvalidInputError) as info:
        online_events(scene)
    assert info.value.field == "scene"


def test_generate_exposes_it(hexagon):
    from beadpath.generate import online_events as from_generate

    a = from_generate(hexagon, hidden=0.5, late=1, seed=4)
    b = online_events(hexagon, hidden=0.5, late=1, seed=4)
    assert a[1].model_dump() == b[1].model_dump()


# --------------------------------------------------------------------------- the study config


def _study(online: dict, **sweep) -> dict:
    s = {"name": "o", "cases": [{"structure": "closed", "arrangement": "random", "count": 64}],
         "scene_seeds": [5, 6], "planners": ["tangent"], "x": "hidden", "online": online,
         **sweep}  # fmt: skip
    return {"name": "online-test", "oracle": "none", "sweeps": [s]}


def test_online_axes_are_validated_naming_the_field():
    for online, extra, field in [
        ({"hidden": [0, 2]}, {}, "sweeps[0].online.hidden[1]"),
        ({"hidden": [0.5], "strategy": ["never"]}, {}, "sweeps[0].online.strategy[0]"),
        ({"hidden": [0.5], "late": [1.5]}, {}, "sweeps[0].online.late[0]"),
        ({"hidden": [0.5], "range": [0]}, {}, "sweeps[0].online.range[0]"),
        ({"hidden": [0.5], "colour": [1]}, {}, "sweeps[0].online.colour"),
        ({"hidden": []}, {}, "sweeps[0].online.hidden"),
        ({"hidden": [0.5, 0.5]}, {}, "sweeps[0].online.hidden"),
        ({"range": [75]}, {}, "sweeps[0].x"),
        ({"hidden": [0.5]}, {"print": {"join": [True]}}, "sweeps[0].online"),
    ]:
        with pytest.raises(StudyConfigError) as info:
            parse_config(_study(online, **extra))
        assert f"invalid {field}" in str(info.value), (online, str(info.value))


def test_the_shipped_online_studies_are_valid_and_share_their_trials():
    cfg = load_config(online_config_path())
    pts = expand_study(cfg)
    assert {p.planner for ps in pts.values() for p in ps} == {"tangent", "astar", "theta_star"}
    ids = {t for ps in pts.values() for p in ps for t in p.trial_ids}
    # 4 + 3 + 3 + 2 values, the centre shared by the four sweeps: 9 scenarios, 2 strategies
    assert len(ids) == 9 * 2 * 3 * len(SEEDS)
    for ps in pts.values():
        for p in ps:
            assert set(p.online) == set(ONLINE_OPTIONS) and p.online["margin"] == p.online["noise"]
            assert [t.scene.seed for t in p.trials] == SEEDS
    full = load_config(online_config_path().with_name("online-full.yaml"))
    every = {t for ps in expand_study(full).values() for p in ps for t in p.trial_ids}
    assert len(every) == 4 * 3 * 3 * 2 * 2 * 3 * len(SEEDS) and ids <= every
    from conftest import shared_dir

    shared = shared_dir()
    path = None if shared is None else shared / "data" / "feasible-seeds.json"
    if path is not None and path.is_file():  # the seeds copied are the shared data's (when it is here)
        seeds = json.loads(path.read_text())
        case = next(
            c for c in seeds["cases"] if (c["structure"], c["count"], c["clearance"]) == ("closed", 64, 20.0)
        )
        assert case["feasible_seeds"] == SEEDS


def test_quick_keeps_the_first_scene_seeds():
    cfg = load_config(online_config_path()).with_seeds(2)
    assert all(s.scene_seeds == SEEDS[:2] for s in cfg.sweeps)


def test_a_trial_is_the_simulation_of_its_scenario(hexagon):
    cfg = parse_config(_study({"hidden": [0.5], "late": [2], "strategy": ["unclear"]}, x="late"))
    (pt,) = expand_study(cfg)["o"]
    spec = pt.trials[0].to_dict()
    row = run_trial(spec, pt.trial_ids[0])
    known, ev = online_events(hexagon, hidden=0.5, late=2, seed=5)
    r = simulate(known, ev, "tangent")
    assert row["online_outcome"] == r.outcome and row["online_replans"] == r.replans
    assert row["online_printed_length"] == pytest.approx(r.printed_length)
    assert row["online_changes"] == len(r.changes) and row["online_late"] == 2 and row["online_hidden"] == 32
    assert row["status"] == ("exact" if r.outcome == "completed" else "failed")
    assert row["online_stop_cause"] == stop_cause(r.outcome, r.reason)
    if r.competitive_ratio is not None:
        assert row["online_ratio"] == pytest.approx(r.competitive_ratio)
        assert row["online_offline_length"] == pytest.approx(r.offline.metrics["length"])


def test_an_older_store_gets_the_online_columns(tmp_path):
    names = [c for c, _ in COLUMNS if c not in dict(ONLINE_COLUMNS)]
    db = tmp_path / "study.sqlite"
    conn = sqlite3.connect(db)
    conn.execute(f"CREATE TABLE trials ({', '.join(f'{chr(34)}{c}{chr(34)} TEXT' for c in names)})")
    conn.execute("INSERT INTO trials (trial_id) VALUES ('old')")
    conn.commit()
    conn.close()
    with Store(db) as store:
        (row,) = store.rows()
    assert row["trial_id"] == "old" and all(row[c] is None for c, _ in ONLINE_COLUMNS)


def test_stop_causes():
    assert stop_cause("completed", "") == ""
    assert stop_cause("stopped", "seen 3: the committed look-ahead (20 mm) comes within") == "lookahead"
    why = "seen 36: no clear way on from (1, 2), the end of the look-ahead: vertex (1, 2) lies 0.0 mm"
    assert stop_cause("stopped", why + " from the bead of printed 2") == "bead_at_vertex"
    blocked = why[:60] + ": vertex (480, 700) lies 16 mm from obstacle 4; clearance is 20 mm"
    assert stop_cause("stopped", blocked) == "vertex_blocked"
    overlap = why[:60] + ": the bead of printed 2 comes within 13.0 mm of itself near (1, 2); beads need the"
    assert stop_cause("stopped", overlap + " bead width, 20 mm, between them") == "bead_overlap"
    assert stop_cause("stopped", "added 3: no clear way on from (1, 2): enclosed") == "no_way"
    assert stop_cause("stopped", "something else") == "other"


# --------------------------------------------------------------------------- end to end

TINY = {
    "name": "online-tiny",
    "oracle": "auto",
    "sweeps": [
        {
            "name": "hidden",
            "title": "Hidden obstacles",
            "x": "hidden",
            "cases": [{"structure": "closed", "arrangement": "random", "count": 64}],
            "scene_seeds": [5, 6],
            "planners": ["tangent", "theta_star"],
            "online": {"hidden": [0, 1], "range": [150], "strategy": ["unclear", "always"]},
        },
        {
            "name": "range",
            "x": "range",
            "cases": [{"structure": "closed", "arrangement": "random", "count": 64}],
            "scene_seeds": [5, 6],
            "planners": ["tangent", "theta_star"],
            "online": {"hidden": [1], "range": [75, 150], "strategy": ["unclear", "always"]},
        },
    ],
}


def test_a_tiny_online_study_runs_end_to_end(tmp_path):
    study = tmp_path / "tiny.yaml"
    study.write_text(yaml.safe_dump(TINY))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "beadpath.study", "run", str(study), "--out", str(out),
           "--executor", "serial", "--no-progress"]  # fmt: skip
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr + res.stdout
    # 2 hidden shares + 1 more range, 2 strategies, 2 planners, 2 seeds
    conn = sqlite3.connect(out / "study.sqlite")
    conn.row_factory = sqlite3.Row
    rows = [dict(r) for r in conn.execute("SELECT * FROM trials")]
    conn.close()
    assert len(rows) == 3 * 2 * 2 * 2
    for r in rows:
        o = json.loads(r["online_options"])
        assert r["online_outcome"] in ("completed", "stopped") and r["feasible"] == 1
        assert r["online_stopped"] == (r["online_outcome"] == "stopped")
        assert (r["status"] == "exact") == (r["online_outcome"] == "completed")
        assert r["online_hidden"] == 64 * o["hidden"] and r["online_late"] == 0
        assert r["online_offline_status"] == "exact" and r["online_offline_length"] > 0
        assert r["online_run_s"] > 0 and r["online_printed_length"] > 0
        if r["online_outcome"] == "completed":
            assert r["online_ratio"] == pytest.approx(r["online_printed_length"] / r["online_offline_length"])
        else:
            assert r["online_ratio"] is None and r["online_stop_cause"]
        if o["hidden"] == 0:
            # nothing to learn: the first plan is the offline plan, printed as it is
            assert r["online_outcome"] == "completed" and r["online_replans"] == 0
            assert r["online_ratio"] == pytest.approx(1.0, abs=1e-9) and r["online_latency_max"] is None
        if r["online_replans"]:
            assert 0 < r["online_latency_median"] <= r["online_latency_max"]
    md = (out / "report.md").read_text()
    for text in ("## Hidden obstacles", "## Online printing: summary", "competitive ratio", "ratio q50",
                 "| tangent | unclear | 0 | 2 | 100 % "):  # fmt: skip
        assert text in md, text
    assert "Table 1 regenerated" not in md
    for name in ("fig-hidden", "fig-range", "fig-online-ratio", "fig-online-latency"):
        png = out / "figures" / f"{name}.png"
        assert f"figures/{name}.png" in md
        with Image.open(png) as im:
            assert im.format == "PNG" and im.size[0] > 600 and im.size[1] > 300
        assert (out / "figures" / f"{name}.svg").read_text().lstrip().startswith("<?xml")
    # a rerun skips every trial
    again = run_study(load_config(study), out, SerialExecutor(), progress=False)
    assert again.ran == 0 and again.skipped == len(rows)
