"""A study on a real Dask cluster: a ``dask scheduler`` and two ``dask worker`` processes
started as separate commands over TCP on the loopback; its store is the serial run's (every
column but time and host), and its batches are sized from the measured cost per batch."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from beadpath.cli.study import study_app
from beadpath.study.config import parse_config
from beadpath.study.executors import DaskExecutor, SerialExecutor
from beadpath.study.runner import MAX_BATCH, MAX_OVERHEAD_SHARE, TARGET_BATCH_S, batch_target, run_study
from beadpath.study.store import Store
from typer.testing import CliRunner

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

#: A small study with a derived sweep (a stage boundary) and several planners.
SMALL = {
    "name": "small",
    "seeds": 3,
    "sweeps": [
        {
            "name": "obstacles",
            "x": "count",
            "structures": ["open", "closed"],
            "arrangements": ["random"],
            "counts": [16, 128],
            "planners": ["astar", "tangent"],
            "params": {"grid_size": 12},
        },
        {
            "name": "grid",
            "x": "grid_size",
            "structures": ["open"],
            "counts": {"near_success": 0.5, "of": "obstacles"},
            "planners": ["astar"],
            "grid": {"grid_size": [10, 20]},
        },
        {
            "name": "rrt",
            "x": "expand_dis",
            "structures": ["closed"],
            "counts": [64],
            "planners": ["rrt"],
            "grid": {"expand_dis": [20, 80]},
        },
    ],
}


def test_batch_target_keeps_the_overhead_under_its_share():
    assert batch_target(0.0) == (TARGET_BATCH_S, MAX_BATCH)
    for cost in (1e-4, 2e-3, 0.01, 0.05):
        target, biggest = batch_target(cost)
        assert target >= TARGET_BATCH_S and cost / target <= MAX_OVERHEAD_SHARE + 1e-12
        assert biggest >= MAX_BATCH
    assert batch_target(0.05)[0] == pytest.approx(1.0)


def test_batches_span_points_and_aim_at_the_target():
    from beadpath.study.runner import ANY_POINT, FIRST_BATCH, _batches

    # ten points of ten trials, 10 ms each once known: batches of 0.5 s hold 50 trials
    pending = [(f"t{p}-{k}", f"p{p}", {}) for p in range(10) for k in range(10)]
    known = {f"p{p}": 0.01 for p in range(10)}
    sizes = [len(b) for b in _batches(pending, known, target_s=0.5, max_batch=10_000)]
    assert sizes == [50, 50]
    assert [t for b in _batches(pending, known, 0.5, 10_000) for t, _ in b] == [t for t, _, _ in pending]
    # nothing known: FIRST_BATCH trials fill a batch of the default target
    assert len(next(_batches(pending, {}))) == FIRST_BATCH
    # a point not seen yet counts as the mean so far (but never below the default share)
    assert len(next(_batches(pending, {ANY_POINT: 0.05}, target_s=0.5))) == 10
    assert len(next(_batches(pending, {ANY_POINT: 1e-5}, target_s=TARGET_BATCH_S))) == FIRST_BATCH
    # the size cap holds
    assert max(len(b) for b in _batches(pending, known, target_s=10.0, max_batch=7)) == 7


def test_study_on_separate_dask_processes_equals_the_serial_run(tmp_path):
    pytest.importorskip("distributed")
    from benchmarks.cluster import LoopbackCluster, compare_stores

    cfg = parse_config(SMALL)
    serial = run_study(cfg, tmp_path / "serial", SerialExecutor(), progress=False)
    with LoopbackCluster(2) as cluster:
        assert cluster.address.startswith("tcp://127.0.0.1:")
        ex = DaskExecutor(cluster.address)
        try:
            assert len(ex.client.scheduler_info()["workers"]) == 2
            assert ex.task_overhead_s > 0
            summary = run_study(cfg, tmp_path / "dask", ex, progress=False)
        finally:
            ex.close()
        # the command line on the same cluster: a resume that finds everything done
        args = ["run", str(_write(tmp_path)), "--out", str(tmp_path / "dask"), "--no-report"]
        r = CliRunner().invoke(study_app, [*args, "--no-progress", "--scheduler", cluster.address])
        assert r.exit_code == 0, r.output
        assert f"{serial.total} already done, 0 run" in r.output
    assert summary.ran == serial.ran == serial.total
    assert summary.task_overhead_s / summary.batch_s <= MAX_OVERHEAD_SHARE + 1e-12
    assert summary.batches >= 2 and summary.work_s > 0
    assert compare_stores(tmp_path / "serial", tmp_path / "dask") == []
    with Store.in_dir(tmp_path / "dask") as s:
        assert s.count() == serial.total


def _write(tmp_path: Path) -> Path:
    import yaml

    p = tmp_path / "small.yaml"
    p.write_text(yaml.safe_dump(SMALL), encoding="utf-8")
    return p
