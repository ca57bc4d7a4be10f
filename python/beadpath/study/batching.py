"""Cutting a study's pending trials into batches: how long a batch should be, and what a
trial is expected to cost.

An executor that costs ``task_overhead_s`` per batch (a Dask scheduler's round trip) gets
batches of about :func:`batch_target` of work, so the cost stays under
:data:`MAX_OVERHEAD_SHARE` of each batch with room for misjudged trials
(:data:`OVERHEAD_MARGIN`). Near the end of a stage the batches shrink, so the last ones
still spread over the workers (:data:`BATCHES_PER_WORKER`), but never below the length
that keeps the cost under its share (:func:`smallest_batch`).

A trial's cost is guessed from the trials already finished (:class:`TrialCosts`): the
mean wall time of the narrowest group of trials it belongs to that has finished trials
(the runner's groups: its point, then its planner with the same parameters on any scene
family, then its planner), else of every trial; before any trial has finished,
:data:`FIRST_GUESS_S`. Batches hold trials in order (the end of one
point and the start of the next may share one); how they are cut changes no result.
"""

from __future__ import annotations

import collections
from collections.abc import Iterator
from typing import Any

__all__ = [
    "BATCHES_PER_WORKER",
    "FIRST_GUESS_S",
    "MAX_BATCH",
    "MAX_OVERHEAD_SHARE",
    "MIN_BATCH_S",
    "OVERHEAD_MARGIN",
    "TARGET_BATCH_S",
    "Batcher",
    "TrialCosts",
    "batch_target",
    "smallest_batch",
]

#: Wanted wall time of one batch (s) when the executor's cost per batch is small.
TARGET_BATCH_S = 0.15
#: Largest batch (trials) at :data:`TARGET_BATCH_S`; scaled with a longer target.
MAX_BATCH = 256
#: Most of a batch's work the executor's cost per batch may take (5 %).
MAX_OVERHEAD_SHARE = 0.05
#: How much longer than the shortest batch that meets :data:`MAX_OVERHEAD_SHARE` a batch
#: aims to be, so a batch whose trials were guessed too slow still meets it.
OVERHEAD_MARGIN = 3.0
#: Batches per worker the end of a stage is cut into (so the last worker does not idle
#: while another runs one long batch).
BATCHES_PER_WORKER = 4
#: Shortest batch (s) at the end of a stage on an executor whose cost per batch is nil.
MIN_BATCH_S = 0.02
#: A trial's guessed wall time (s) before any trial has finished: small enough that the
#: first batches return quickly and teach the real times.
FIRST_GUESS_S = TARGET_BATCH_S / 8

#: A trial's cost groups, narrowest first (for example its point, then its planner).
Groups = tuple[str, ...]
#: ``(trial_id, groups, spec)``: a trial waiting to run.
Pending = tuple[str, Groups, dict[str, Any]]


def batch_target(task_overhead_s: float) -> tuple[float, int]:
    """The wanted wall time of a batch (s) and its largest size (trials), for an executor
    costing ``task_overhead_s`` per batch: at least :data:`TARGET_BATCH_S`, and
    :data:`OVERHEAD_MARGIN` times the shortest batch that keeps the cost at
    :data:`MAX_OVERHEAD_SHARE`."""
    target = max(TARGET_BATCH_S, OVERHEAD_MARGIN * smallest_batch(task_overhead_s))
    return target, int(MAX_BATCH * target / TARGET_BATCH_S)


def smallest_batch(task_overhead_s: float) -> float:
    """The shortest batch (s) whose cost per batch is at most :data:`MAX_OVERHEAD_SHARE`
    of its work (at least :data:`MIN_BATCH_S`)."""
    return max(MIN_BATCH_S, max(task_overhead_s, 0.0) / MAX_OVERHEAD_SHARE)


class TrialCosts:
    """The finished trials' wall times, summed per group and over all: a pending trial's
    guessed cost is the mean of the narrowest of its groups that has finished trials."""

    def __init__(self) -> None:
        self._sum: dict[tuple[int, str], float] = collections.defaultdict(float)
        self._n: dict[tuple[int, str], int] = collections.defaultdict(int)
        self._all_sum = 0.0
        self._all_n = 0

    def add(self, groups: Groups, wall_s: float) -> None:
        """Record a finished trial of ``groups`` (narrowest first) that took ``wall_s``."""
        for level, g in enumerate(groups):
            self._sum[level, g] += wall_s
            self._n[level, g] += 1
        self._all_sum += wall_s
        self._all_n += 1

    def guess(self, groups: Groups) -> float:
        """The guessed wall time (s) of a trial of ``groups``."""
        for level, g in enumerate(groups):
            n = self._n.get((level, g))
            if n:
                return max(self._sum[level, g] / n, 1e-6)
        if self._all_n:
            return max(self._all_sum / self._all_n, 1e-6)
        return FIRST_GUESS_S


class Batcher:
    """An iterator of batches (``[(trial_id, spec), ...]``) over ``pending``, in order.

    Each batch holds about ``target_s`` of guessed work (at most ``max_batch`` trials);
    once the guessed work not yet cut is under ``workers`` x :data:`BATCHES_PER_WORKER`
    batches, a batch holds that work's share, but at least ``floor_s``. Guesses come from
    ``costs``, which the caller updates as batches finish, so each batch is cut with what
    is known when it is asked for.
    """

    def __init__(
        self,
        pending: list[Pending],
        costs: TrialCosts,
        target_s: float = TARGET_BATCH_S,
        floor_s: float = MIN_BATCH_S,
        workers: int = 1,
        max_batch: int = MAX_BATCH,
    ) -> None:
        self.pending = pending
        self.costs = costs
        self.target_s = target_s
        self.floor_s = min(floor_s, target_s)
        self.workers = max(1, workers)
        self.max_batch = max(1, max_batch)
        self._i = 0
        #: trials not yet cut, per groups
        self._left: collections.Counter[Groups] = collections.Counter(groups for _, groups, _ in pending)

    def left_s(self) -> float:
        """The guessed work (s) of the trials not yet in a batch."""
        return sum(n * self.costs.guess(groups) for groups, n in self._left.items())

    def aim(self) -> float:
        """The work (s) the next batch aims at."""
        share = self.left_s() / (self.workers * BATCHES_PER_WORKER)
        return min(self.target_s, max(self.floor_s, share))

    def __iter__(self) -> Iterator[list[tuple[str, dict[str, Any]]]]:
        return self

    def __next__(self) -> list[tuple[str, dict[str, Any]]]:
        if self._i >= len(self.pending):
            raise StopIteration
        aim = self.aim() * (1 - 1e-9)
        batch: list[tuple[str, dict[str, Any]]] = []
        work = 0.0
        while self._i < len(self.pending) and len(batch) < self.max_batch and work < aim:
            tid, groups, spec = self.pending[self._i]
            work += self.costs.guess(groups)
            batch.append((tid, spec))
            left = self._left[groups] - 1
            if left:
                self._left[groups] = left
            else:
                del self._left[groups]
            self._i += 1
        return batch
