"""A study on a real Dask cluster: a ``dask scheduler`` and two ``dask worker`` processes
started as separate commands over TCP on the loopback; its store is the serial run's (every
column but time and host), and its batches are sized from the measured cost per batch."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from beadpath.cli.study import study_app
from beadpath.study.batching import (
    FIRST_GUESS_S,
    MAX_BATCH,
    MAX_OVERHEAD_SHARE,
    MIN_BATCH_S,
    OVERHEAD_MARGIN,
    TARGET_BATCH_S,
    Batcher,
    TrialCosts,
    batch_target,
    smallest_batch,
)
from beadpath.study.config import parse_config
from beadpath.study.executors import DaskExecutor, SerialExecutor
from beadpath.study.runner import _by_scene, cost_groups, expand_study, run_study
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


def test_batch_target_keeps_the_overhead_under_its_share_with_a_margin():
    assert batch_target(0.0) == (TARGET_BATCH_S, MAX_BATCH)
    for cost in (1e-4, 2e-3, 0.01, 0.05):
        target, biggest = batch_target(cost)
        assert target >= TARGET_BATCH_S and cost / target <= MAX_OVERHEAD_SHARE / OVERHEAD_MARGIN + 1e-12
        assert biggest >= MAX_BATCH
        assert smallest_batch(cost) * MAX_OVERHEAD_SHARE == pytest.approx(max(cost, MIN_BATCH_S * 0.05))
    assert batch_target(0.05)[0] == pytest.approx(3.0)


def _pending(points: int, trials: int, planner: str = "p") -> list:
    return [
        (f"t{p}-{k}", (f"pt{p}", f"fam{p % 2}", planner), {}) for p in range(points) for k in range(trials)
    ]


def test_trial_costs_guess_from_the_narrowest_group_with_finished_trials():
    costs = TrialCosts()
    assert costs.guess(("a", "f", "p")) == FIRST_GUESS_S
    costs.add(("a", "f", "p"), 0.010)
    costs.add(("a", "f", "p"), 0.030)
    costs.add(("b", "g", "q"), 0.100)
    assert costs.guess(("a", "f", "p")) == pytest.approx(0.020)  # its point
    assert costs.guess(("c", "f", "p")) == pytest.approx(0.020)  # its family
    assert costs.guess(("c", "h", "p")) == pytest.approx(0.020)  # its planner
    assert costs.guess(("c", "h", "r")) == pytest.approx(0.140 / 3)  # every trial


def test_batches_span_points_aim_at_the_target_and_keep_the_order():
    pending = _pending(10, 10)
    costs = TrialCosts()
    for p in range(10):
        costs.add((f"pt{p}", f"fam{p % 2}", "p"), 0.01)
    # 10 ms each: batches of 0.5 s hold 50 trials (one worker, a floor as long as the target)
    sizes = [len(b) for b in Batcher(pending, costs, 0.5, 0.5, 1, 10_000)]
    assert sizes == [50, 50]
    assert [t for b in Batcher(pending, costs, 0.5, 0.5) for t, _ in b] == [t for t, _, _ in pending]
    # nothing known: each trial counts FIRST_GUESS_S
    fresh = TrialCosts()
    assert len(next(Batcher(pending, fresh, 0.15, 0.15))) == round(0.15 / FIRST_GUESS_S)
    # a point not run yet counts as its planner's trials so far (2 ms: 250 per 0.5 s)
    other = TrialCosts()
    other.add(("elsewhere", "x", "p"), 0.002)
    assert len(next(Batcher(pending, other, 0.5, 0.5))) == 250 or len(pending) < 250
    assert len(next(Batcher(_pending(10, 40), other, 0.5, 0.5))) == 250
    # the size cap holds
    assert max(len(b) for b in Batcher(pending, costs, 10.0, 10.0, 1, 7)) == 7


def test_the_end_of_a_stage_spreads_over_the_workers_but_not_below_the_floor():
    costs = TrialCosts()
    for p in range(10):
        costs.add((f"pt{p}", f"fam{p % 2}", "p"), 0.01)
    pending = _pending(10, 100)  # 10 s of work
    # two workers, target 1 s, floor 0.4 s: 1 s batches until 8 batches' worth is left,
    # then shares of what is left, never guessed under 0.4 s but for the very last
    works = [0.01 * len(b) for b in Batcher(pending, costs, 1.0, 0.4, workers=2)]
    assert sum(works) == pytest.approx(10.0)
    assert max(works) == pytest.approx(1.0)
    assert all(w >= 0.4 - 1e-9 for w in works[:-1])
    assert len(works) >= 4 * 2
    tail = works[works.index(next(w for w in works if w < 1.0 - 1e-9)) :]
    assert tail == sorted(tail, reverse=True)[: len(tail) - 1] + tail[-1:]
    # a study with too little work for the floor: batches of the floor
    small = _pending(2, 10)  # 0.2 s
    assert [len(b) for b in Batcher(small, costs, 1.0, 0.1, workers=2)] == [10, 10]


def test_trials_of_one_scene_are_run_together_in_order():
    cfg = parse_config(SMALL)
    pts = expand_study(cfg)
    todo = {}
    for p in pts["obstacles"]:
        for t in p.trials:
            todo.setdefault(t.trial_id, (cost_groups(p), t))
    grouped = [tid for tid, _ in _by_scene(todo)]
    assert sorted(grouped) == sorted(todo)
    scenes = [todo[tid][1].scene for tid in grouped]
    # each scene's trials are contiguous, scenes in first-seen order, trials in their order
    firsts = list(dict.fromkeys(t.scene for _, t in todo.values()))
    assert [s for i, s in enumerate(scenes) if i == 0 or scenes[i - 1] != s] == firsts
    for s in firsts:
        mine = [tid for tid in todo if todo[tid][1].scene == s]
        assert [tid for tid in grouped if todo[tid][1].scene == s] == mine
    assert len(firsts) < len(grouped)  # astar and tangent share each scene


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


def test_replayed_batches_keep_the_cost_under_its_share_and_spread_over_the_workers():
    from benchmarks.batch_replay import replay

    cfg = parse_config({**SMALL, "seeds": 40})
    ids = [t.trial_id for p in expand_study(cfg)["obstacles"] + expand_study(cfg)["rrt"] for t in p.trials]
    # a trial of the first planner of each scene pays for the scene (4x), the others not
    times = {tid: (0.02 if k % 4 == 0 else 0.005) for k, tid in enumerate(dict.fromkeys(ids))}
    works, wall, total = replay(cfg, times, workers=2, overhead_s=0.002)
    assert sum(works) == pytest.approx(total)
    assert 0.002 * len(works) / total <= MAX_OVERHEAD_SHARE  # the mean batch
    assert len(works) >= 4 * 2  # spread over the workers
    assert wall <= 1.1 * total / 2 + 0.1  # the last worker hardly idles
    # past the first batches (cut before any trial came back), under 5 % but for the end
    assert sum(0.002 / w > MAX_OVERHEAD_SHARE for w in works[4:-4]) <= len(works) // 10
