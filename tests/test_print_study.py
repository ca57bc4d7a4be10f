"""Studies of prints: a sweep over print scenes (files, generated floor plans) with the
print options as axes, its trials recording the print's metrics, the store's print
columns (added to an older store), and the report's print table.

``bp.plan_print`` is replaced by the hand-built prints of ``test_print_cli`` (straight
walls) where a test needs known numbers."""

from __future__ import annotations

import json
import sqlite3

import pytest
import yaml
from beadpath.study.config import StudyConfigError, load_config, parse_config
from beadpath.study.executors import SerialExecutor
from beadpath.study.print_options import PRINT_OPTIONS, with_print_options
from beadpath.study.runner import expand_study, run_study
from beadpath.study.spec import FileSceneSpec, FloorPlanSpec, print_x
from beadpath.study.store import COLUMNS, Store
from beadpath.study.worker import PRINT_COLUMNS, run_trial
from test_print_cli import PRINT_SCENE, hand_print


@pytest.fixture
def scene_file(tmp_path):
    p = tmp_path / "walls.yaml"
    p.write_text(yaml.safe_dump(PRINT_SCENE))
    return p


@pytest.fixture
def fake_plan_print(monkeypatch):
    """``api.plan_print``: a hand-built print whose travel length follows the options
    (joined: half the travel; lifts always: every travel lifted), so the rows tell them apart."""
    from beadpath import api

    calls = []

    def fake(scene, planner="tangent", **kw):
        calls.append(scene)
        walls = [(list(map(tuple, s.vertices)), s.kind == "closed") for s in scene.print_structures()]
        lift = scene.print.travel.lift if scene.print else "when_needed"
        res = hand_print(
            scene, walls, layers=scene.layer_count(), lifts=set(range(10)) if lift == "always" else set()
        )
        before = dict(res.summary["before_join"])
        if scene.print is not None and scene.print.join:
            res.metrics["travel_length"] /= 2
            res.metrics["starts"] -= 1
        res.summary["before_join"] = before
        res.planner = planner
        return res

    monkeypatch.setattr(api, "plan_print", fake, raising=False)
    return calls


def _study(sweep: dict, **top) -> dict:
    return {"name": "prints", "seeds": 2, "oracle": "none", "sweeps": [{"name": "opts", **sweep}], **top}


# --------------------------------------------------------------------------- config


def test_print_axes_are_validated_naming_the_field(scene_file):
    base = {"scenes": [str(scene_file)], "planners": ["tangent"]}
    for change, field in [
        ({"print": {"join": [False, "yes"]}}, "sweeps[0].print.join[1]"),
        ({"print": {"lift": ["never", "sometimes"]}}, "sweeps[0].print.lift[1]"),
        ({"print": {"max_layer_shift": [-1]}}, "sweeps[0].print.max_layer_shift[0]"),
        ({"print": {"colour": ["red"]}}, "sweeps[0].print.colour"),
        ({"print": {"join": []}}, "sweeps[0].print.join"),
        ({"print": {"seam": ["aligned", "aligned"]}}, "sweeps[0].print.seam"),
        ({"x": "seam", "print": {"join": [True]}}, "sweeps[0].x"),
        ({"counts": [4]}, "sweeps[0]"),
    ]:
        with pytest.raises(StudyConfigError) as info:
            parse_config(_study({**base, **change}))
        assert f"invalid {field}" in str(info.value), (change, str(info.value))
    cfg = parse_config(_study({**base, "x": "join", "print": {"join": [False, True]}}))
    assert cfg.sweeps[0].print_axes == {"join": [False, True]} and cfg.sweeps[0].is_print
    assert "print:" in cfg.to_yaml() and parse_config(yaml.safe_load(cfg.to_yaml())) == cfg


def test_the_shipped_print_study_is_valid():
    from beadpath.study.config import print_config_path

    cfg = load_config(print_config_path())
    assert all(s.is_print and s.floor_plans is not None for s in cfg.sweeps)
    pts = expand_study(cfg)
    assert len(pts["join-order"]) == 2 * 4 and len(pts["lift"]) == 3 and len(pts["layers"]) == 2 * 4
    assert all(len(p.trials) == cfg.seeds for ps in pts.values() for p in ps)


def test_scene_files_are_relative_to_the_study_file(tmp_path, scene_file):
    (tmp_path / "sub").mkdir()
    study = tmp_path / "sub" / "study.yaml"
    study.write_text(yaml.safe_dump(_study({"scenes": ["../walls.yaml"], "planners": ["tangent"]})))
    cfg = load_config(study)
    assert cfg.sweeps[0].scenes == [str(scene_file.resolve())]


def test_expansion_products_the_print_axes(scene_file):
    cfg = parse_config(
        _study(
            {"scenes": [str(scene_file)], "planners": ["tangent", "astar"], "x": "lift",
             "print": {"join": [False, True], "lift": ["never", "always"]}}
        )
    )  # fmt: skip
    pts = expand_study(cfg)["opts"]
    assert len(pts) == 2 * 2 * 2  # planners x join x lift
    assert {(p.print_options["join"], p.print_options["lift"]) for p in pts} == {
        (False, "never"), (False, "always"), (True, "never"), (True, "always"),
    }  # fmt: skip
    assert {p.x for p in pts} == {print_x("lift", "never"), print_x("lift", "always")} == {0.0, 2.0}
    for p in pts:
        assert len(p.trials) == 1  # a file is one scene whatever the seeds
        t = p.trials[0]
        assert t.to_dict()["print"] == p.print_options
        assert (p.structure, p.arrangement, p.count) == ("print", "walls", 3)
        assert p.case == "print-walls-3" and "join=" in p.label
    assert len({t for p in pts for t in p.trial_ids}) == 8


def test_paper_trials_keep_their_ids():
    from beadpath.study.spec import SceneSpec, TrialSpec, resolve_oracle

    t = TrialSpec(
        SceneSpec("open", "random", 4, 1), "astar", (("grid_size", 10.0),), None, resolve_oracle("none", {})
    )
    assert "print" not in t.to_dict()
    assert (
        t.trial_id
        == TrialSpec(*[getattr(t, f) for f in ("scene", "planner", "params", "seed", "oracle")]).trial_id
    )


def test_floor_plan_sweeps_take_the_scene_seeds():
    cfg = parse_config(
        _study({"floor_plans": {"walls": [4, 6], "obstacles": [10], "layers": 3}, "planners": ["tangent"],
                "print": {"join": [True]}})
    )  # fmt: skip
    pts = expand_study(cfg)["opts"]
    assert [p.case for p in pts] == ["floor_plan-walls4-10", "floor_plan-walls6-10"]
    specs = [t.scene for t in pts[0].trials]
    assert specs == [FloorPlanSpec(4, 10, 0.5, 1, 3, s) for s in (0, 1)]


def test_with_print_options_changes_a_copy(scene_file):
    from beadpath.errors import InvalidInputError
    from beadpath.scene import Scene

    scene = Scene.load(scene_file)
    out = with_print_options(scene, {"join": True, "lift": "always", "seam": None})
    assert out.print.join and out.print.travel.lift == "always" and out.print.seam == "aligned"
    assert scene.print.join is False and with_print_options(scene, {}) is scene
    with pytest.raises(InvalidInputError, match="invalid order = 'random'"):
        with_print_options(scene, {"order": "random"})
    assert set(PRINT_OPTIONS) >= {"layer_mode", "join", "order", "seam", "lift"}


# --------------------------------------------------------------------------- trials and runs


def test_a_print_trial_records_the_print_columns(scene_file, fake_plan_print):
    cfg = parse_config(
        _study({"scenes": [str(scene_file)], "planners": ["tangent"], "print": {"join": [True]}})
    )
    (pt,) = expand_study(cfg)["opts"]
    row = run_trial(pt.trials[0].to_dict(), pt.trial_ids[0])
    assert row["status"] == "exact", row["reason"]
    assert json.loads(row["print_options"]) == {"join": True}
    assert (row["print_layers"], row["print_layers_exact"], row["print_strokes"]) == (3, 3, 3)
    assert row["print_starts"] == 8 and row["print_starts_before_join"] == 9
    assert row["print_travel_length"] == pytest.approx(row["print_travel_estimate_before_join"] / 2)
    assert row["print_travel_estimate"] == row["print_travel_estimate_before_join"]  # hand-built: no estimate
    assert row["print_shifts"] == 0 and row["print_lifts"] == 0
    assert row["legs"] == row["legs_exact"] == 6 and row["length"] > 0
    assert fake_plan_print[0].print.join is True  # the option reached the planned scene


def test_a_print_study_runs_and_reports(tmp_path, scene_file, fake_plan_print):
    from beadpath.study.report import write_report

    cfg = parse_config(
        _study({"scenes": [str(scene_file)], "planners": ["tangent"], "x": "join",
                "print": {"join": [False, True], "lift": ["never", "always"]}})
    )  # fmt: skip
    out = tmp_path / "study"
    summary = run_study(cfg, out, SerialExecutor(), progress=False)
    assert summary.ran == summary.total == 4 and summary.examples == 0
    with Store.in_dir(out) as store:
        rows = store.rows()
    assert {r["status"] for r in rows} == {"exact"}
    by = {(json.loads(r["print_options"])["join"], json.loads(r["print_options"])["lift"]): r for r in rows}
    assert by[(True, "never")]["print_travel_length"] < by[(False, "never")]["print_travel_length"]
    assert by[(False, "always")]["print_lifts"] > 0 == by[(False, "never")]["print_lifts"]
    md = write_report(out, figures_on=False)["md"].read_text()
    assert "| tangent | print-walls-3 | join=true, lift=always | 1 |" in md
    assert "starts (before -> after join)" in md and "9.0 -> 8.0" in md and "travel estimate mm" in md
    again = run_study(cfg, out, SerialExecutor(), progress=False)
    assert again.ran == 0 and again.skipped == 4


def test_a_changed_scene_file_is_another_scene(tmp_path, scene_file):
    a = FileSceneSpec.of(scene_file)
    data = dict(PRINT_SCENE, name="changed")
    scene_file.write_text(yaml.safe_dump(data))
    b = FileSceneSpec.of(scene_file)
    assert a.sha256 != b.sha256 and a.hash != b.hash
    row = run_trial({**_spec_of(a), "planner": "tangent"})
    assert row["status"] == "invalid" and "changed since the study was expanded" in row["reason"]


def _spec_of(scene) -> dict:
    return {"scene": scene.to_dict(), "params": {}, "seed": None, "oracle": {"planner": None, "params": {}},
            "time_limit": None}  # fmt: skip


def test_an_older_store_gets_the_print_columns(tmp_path):
    names = [c for c, _ in COLUMNS if c not in dict(PRINT_COLUMNS)]
    db = tmp_path / "study.sqlite"
    conn = sqlite3.connect(db)
    conn.execute(f"CREATE TABLE trials ({', '.join(f'{chr(34)}{c}{chr(34)} TEXT' for c in names)})")
    conn.execute("INSERT INTO trials (trial_id) VALUES ('old')")
    conn.commit()
    conn.close()
    with Store(db) as store:
        (row,) = store.rows()
    assert row["trial_id"] == "old" and all(row[c] is None for c, _ in PRINT_COLUMNS)


def test_a_print_study_with_the_core(tmp_path, scene_file):
    cfg = parse_config(
        _study({"scenes": [str(scene_file)], "planners": ["tangent"], "print": {"join": [False, True]}},
               oracle="auto")
    )  # fmt: skip
    summary = run_study(cfg, tmp_path / "study", SerialExecutor(), progress=False)
    assert summary.ran == 2
    with Store.in_dir(tmp_path / "study") as store:
        rows = store.rows()
    for r in rows:
        assert r["status"] == "exact" and r["feasible"] == 1, r["reason"]
        assert r["print_layers"] == 3 and r["print_starts"] >= 3 and r["print_travel_length"] > 0


@pytest.mark.skipif(
    not hasattr(__import__("beadpath.generate").generate, "floor_plan"),
    reason="generate.floor_plan lands with H4 (remove this mark at that merge)",
)
def test_a_floor_plan_study_with_the_core(tmp_path):
    from beadpath.study.report import write_report

    cfg = parse_config(
        _study({"floor_plans": {"walls": [4], "obstacles": [12], "layers": 3}, "planners": ["tangent"],
                "x": "join", "print": {"join": [False, True]}}, seeds=1)
    )  # fmt: skip
    out = tmp_path / "study"
    assert run_study(cfg, out, SerialExecutor(), progress=False).ran == 2
    with Store.in_dir(out) as store:
        rows = {json.loads(r["print_options"])["join"]: r for r in store.rows()}
    for r in rows.values():
        assert r["status"] == "exact", r["reason"]
        assert r["structure"] == "floor_plan" and r["arrangement"] == "walls4" and r["count"] == 12
    assert (
        rows[True]["print_starts"] <= rows[False]["print_starts"] == rows[False]["print_starts_before_join"]
    )
    assert (
        "| tangent | floor_plan-walls4-12 | join=true |"
        in write_report(out, figures_on=False)["md"].read_text()
    )
