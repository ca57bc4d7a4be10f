"""A rerun of a finished study skips the report when nothing it is built from changed: the
fingerprint beside the report follows the store, the config and the report's files."""

from __future__ import annotations

import sqlite3

import yaml
from beadpath.cli.study import study_app
from beadpath.study import fingerprint
from beadpath.study.config import parse_config
from beadpath.study.executors import SerialExecutor
from beadpath.study.runner import run_study
from typer.testing import CliRunner

STUDY = {
    "name": "rerun",
    "seeds": 2,
    "sweeps": [
        {
            "name": "obstacles",
            "x": "count",
            "structures": ["open"],
            "arrangements": ["random"],
            "counts": [16, 64],
            "planners": ["astar", "tangent"],
            "params": {"grid_size": 12},
        }
    ],
}


def _fake_report(d):
    (d / "report.md").write_text("# r\n")
    (d / "report.html").write_text("<p>r</p>\n")
    (d / "figures").mkdir(exist_ok=True)
    (d / "figures" / "a.png").write_bytes(b"png")


def test_fingerprint_follows_the_store_config_and_files(tmp_path):
    cfg = parse_config(STUDY)
    run_study(cfg, tmp_path, SerialExecutor(), progress=False)
    first = fingerprint.fingerprint(tmp_path)
    assert not fingerprint.report_is_current(tmp_path)  # no report yet
    _fake_report(tmp_path)
    fingerprint.save(tmp_path)
    assert fingerprint.report_is_current(tmp_path)
    # a rerun finds the run recorded as complete: nothing expanded, nothing run, nothing changed
    again = run_study(cfg, tmp_path, SerialExecutor(), progress=False)
    assert again.already_complete and again.ran == 0 and again.skipped == again.total > 0
    assert fingerprint.fingerprint(tmp_path) == first and fingerprint.report_is_current(tmp_path)
    # the report's options are part of it
    assert fingerprint.fingerprint(tmp_path, figures_on=False) != first
    # a trial deleted and run again: its times differ, the report is stale
    with sqlite3.connect(tmp_path / "study.sqlite") as conn:
        conn.execute("DELETE FROM trials WHERE rowid = (SELECT MAX(rowid) FROM trials)")
    conn.close()
    redo = run_study(cfg, tmp_path, SerialExecutor(), progress=False)
    assert redo.ran == 1 and not redo.already_complete
    assert run_study(cfg, tmp_path, SerialExecutor(), progress=False).already_complete
    assert fingerprint.fingerprint(tmp_path) != first and not fingerprint.report_is_current(tmp_path)
    fingerprint.save(tmp_path)
    assert fingerprint.report_is_current(tmp_path)
    # a file of the report gone, or the fingerprint file damaged: stale
    (tmp_path / "figures" / "a.png").unlink()
    assert not fingerprint.report_is_current(tmp_path)
    _fake_report(tmp_path)
    (tmp_path / fingerprint.FINGERPRINT_NAME).write_text("{not json")
    assert not fingerprint.report_is_current(tmp_path)
    # more seeds: another config, another fingerprint
    fingerprint.save(tmp_path)
    more = run_study(cfg.with_seeds(3), tmp_path, SerialExecutor(), progress=False)
    assert not more.already_complete and more.ran > 0
    assert not fingerprint.report_is_current(tmp_path)


def test_cli_rerun_keeps_the_report_until_the_store_changes(tmp_path):
    cfg = tmp_path / "s.yaml"
    cfg.write_text(yaml.safe_dump(STUDY), encoding="utf-8")
    out = tmp_path / "out"
    run = ["run", str(cfg), "--out", str(out), "--no-progress", "--executor", "serial"]
    r = CliRunner().invoke(study_app, run)
    assert r.exit_code == 0, r.output
    assert "wrote" in r.output and (out / fingerprint.FINGERPRINT_NAME).is_file()
    html = out / "report.html"
    stamp = html.stat().st_mtime_ns
    r = CliRunner().invoke(study_app, run)
    assert r.exit_code == 0, r.output
    assert "report up to date" in r.output and "0 run" in r.output
    assert html.stat().st_mtime_ns == stamp
    # the explicit command always rebuilds
    r = CliRunner().invoke(study_app, ["report", str(out)])
    assert r.exit_code == 0 and "wrote" in r.output, r.output
    assert html.stat().st_mtime_ns != stamp
