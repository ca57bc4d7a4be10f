"""Replay the study runner's batching on a finished store's measured trial times: how the
batches come out for a cost per batch and a number of workers, free of the machine's load.

``python -m benchmarks.batch_replay STORE_DIR [--seeds 100] [--workers 2] [--overhead 0.025]``

The first stage of the config (default: the paper's, its seeds set to ``--seeds``) is
expanded and ordered as the runner orders it (:func:`~beadpath.study.runner._by_scene`),
and cut by :class:`~beadpath.study.batching.Batcher` while a simulated executor runs the
batches: ``--workers`` workers run the batches sent to them in turn, each batch arrives
half the cost per batch after it was sent and its rows come back half of it after it ends;
at most two batches per worker are in flight, and the guesses learn from each batch as it
comes back, as in a real run. A trial takes its wall time in STORE_DIR's ``study.sqlite``
(trials missing there are left out). Printed: the batches, their work (mean, median,
smallest), the cost per batch as a share of the work (of the mean batch, of the median
one, and the batches over 5 %), and the simulated wall time against the ideal (all work
spread evenly).
"""

from __future__ import annotations

import argparse
import heapq
import sqlite3
import statistics
from pathlib import Path
from typing import Any

__all__ = ["main", "replay"]


def replay(
    cfg: Any, times: dict[str, float], workers: int, overhead_s: float
) -> tuple[list[float], float, float]:
    """Batch the first stage of ``cfg`` with the trial times ``times`` (by trial id) on
    ``workers`` simulated workers costing ``overhead_s`` per batch: (each batch's work in
    finishing order, the simulated wall time, the total work)."""
    from beadpath.study.batching import Batcher, TrialCosts, batch_target, smallest_batch
    from beadpath.study.runner import _by_scene, cost_groups, expand_study

    todo: dict[str, Any] = {}
    for pts in expand_study(cfg, {}).values():
        for p in pts:
            for t in p.trials:
                todo.setdefault(t.trial_id, (cost_groups(p), t))
    pending = [(tid, groups, {}) for tid, (groups, _) in _by_scene(todo) if tid in times]
    groups_of = {tid: groups for tid, groups, _ in pending}
    target, biggest = batch_target(overhead_s)
    costs = TrialCosts()
    batches = Batcher(pending, costs, target, smallest_batch(overhead_s), workers, biggest)
    free = [0.0] * workers  # when each worker has run what it was sent
    back: list[tuple[float, int]] = []  # (when the rows are back, batch number)
    sent: dict[int, list[str]] = {}
    now, done, works = 0.0, False, []
    while True:
        while not done and len(back) < 2 * workers:
            b = next(batches, None)
            if b is None:
                done = True
                break
            ids = [tid for tid, _ in b]
            k = min(range(workers), key=lambda j: free[j])
            free[k] = max(free[k], now + overhead_s / 2) + sum(times[t] for t in ids)
            heapq.heappush(back, (free[k] + overhead_s / 2, len(sent)))
            sent[len(sent)] = ids
        if not back:
            break
        now, n = heapq.heappop(back)
        for t in sent[n]:
            costs.add(groups_of[t], times[t])
        works.append(sum(times[t] for t in sent[n]))
    return works, now, sum(times[t] for t, _, _ in pending)


def main(argv: list[str] | None = None) -> None:
    """Replay and print the figures."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("store", type=Path, help="a study directory whose study.sqlite holds the trials")
    ap.add_argument("--config", default=None, help="study config (default: the paper's)")
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--overhead", type=float, default=0.025, help="cost per batch (s)")
    a = ap.parse_args(argv)

    from beadpath.study.config import load_config, paper_config_path

    cfg = load_config(a.config or paper_config_path()).with_seeds(a.seeds)
    with sqlite3.connect(f"file:{a.store / 'study.sqlite'}?mode=ro", uri=True) as conn:
        times = dict(conn.execute("SELECT trial_id, wall_s FROM trials"))
    works, wall, total = replay(cfg, times, a.workers, a.overhead)
    shares = [a.overhead / w for w in works]
    mean_share = a.overhead * len(works) / total
    print(
        f"{len(works)} batches ({len(works) / a.workers:.0f} per worker) of {total:.1f} s of work: "
        f"mean {total / len(works):.3f} s, median {statistics.median(works):.3f} s, smallest "
        f"{min(works):.3f} s; cost {a.overhead * 1e3:.1f} ms per batch = {100 * mean_share:.1f} % "
        f"of the mean batch, {100 * statistics.median(shares):.1f} % of the median one, "
        f"{sum(s > 0.05 for s in shares)} batches over 5 %; wall {wall:.1f} s against "
        f"{total / a.workers:.1f} s ideal"
    )


if __name__ == "__main__":
    main()
