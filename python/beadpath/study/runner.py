"""The study runner: expand the config, skip finished trials, run the rest on an executor,
commit each finished batch, show progress, stop cleanly on Ctrl-C.

Sweeps whose counts derive from an earlier sweep's results run after that sweep.
A run that finishes records in the store's ``meta`` that this config was completed by this
code (:func:`completion_key`) with so many rows; a rerun that finds the same key and row
counts has nothing to do and returns at once, without expanding the trials again.
Batches are cut by :mod:`beadpath.study.batching` from the observed time per trial
(target :data:`TARGET_BATCH_S`), so a commit lands about every fraction of a second; on an
executor whose batches cost more (a Dask scheduler's round trip,
:attr:`Executor.task_overhead_s`) the target grows so that cost stays under
:data:`MAX_OVERHEAD_SHARE` of a batch's work (:func:`batch_target`).
"""

from __future__ import annotations

import signal
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from beadpath.study.analysis import derive_counts
from beadpath.study.batching import (
    MAX_BATCH,
    MAX_OVERHEAD_SHARE,
    TARGET_BATCH_S,
    Batcher,
    Groups,
    TrialCosts,
    batch_target,
    smallest_batch,
)
from beadpath.study.config import DerivedCount, StudyConfig, resolve_planners
from beadpath.study.examples import store_examples
from beadpath.study.executors import Executor, SerialExecutor
from beadpath.study.spec import Point, TrialSpec, expand_sweep, registry
from beadpath.study.store import DB_NAME, SCHEMA, Store

__all__ = [
    "MAX_OVERHEAD_SHARE",
    "TARGET_BATCH_S",
    "RunSummary",
    "batch_target",
    "completion_key",
    "cost_groups",
    "expand_study",
    "is_complete",
    "run_study",
]


@dataclass
class RunSummary:
    """What a run did: trials in the study, finished before, run now, time, interruption,
    and the example toolpaths planned for the report (see :mod:`beadpath.study.examples`)."""

    total: int = 0
    skipped: int = 0
    ran: int = 0
    elapsed_s: float = 0.0
    interrupted: bool = False
    executor: str = ""
    points: dict[str, list[Point]] = field(default_factory=dict)
    examples: int = 0
    #: The executor's measured cost per batch (s) and the batch wall time aimed at (s).
    task_overhead_s: float = 0.0
    batch_s: float = TARGET_BATCH_S
    #: Batches submitted, the trials' own wall time summed (s) and the wall time spent
    #: running trials (s, ``elapsed_s`` less expansion and examples): how busy workers were.
    batches: int = 0
    work_s: float = 0.0
    #: Each finished batch's work: its trials' wall times summed (s), in finishing order.
    batch_work_s: list[float] = field(default_factory=list)
    run_s: float = 0.0
    #: True when the store said this config was already completed by this code: nothing
    #: was expanded or run (``points`` is then empty).
    already_complete: bool = False

    @property
    def rate(self) -> float:
        """Trials run per second of wall time."""
        return self.ran / self.elapsed_s if self.elapsed_s > 0 else 0.0


def _stages(cfg: StudyConfig) -> list[list[int]]:
    """Sweep indices grouped so that a derived sweep runs after its source's stage."""
    stages: list[list[int]] = [[]]
    stage_of: dict[str, int] = {}
    for i, s in enumerate(cfg.sweeps):
        k = len(stages) - 1
        if isinstance(s.counts, DerivedCount) and stage_of.get(s.counts.of) == k:
            stages.append([])
            k += 1
        stages[k].append(i)
        stage_of[s.name] = k
    return [st for st in stages if st]


def expand_study(
    cfg: StudyConfig, rows_by_id: dict[str, dict[str, Any]] | None = None
) -> dict[str, list[Point]]:
    """Every sweep's points. Derived sweeps use ``rows_by_id`` (finished rows, at least their
    ``status``: :meth:`Store.statuses`) of their source; without those rows they are empty."""
    reg = registry()
    points: dict[str, list[Point]] = {}
    for s in cfg.sweeps:
        derived = None
        if isinstance(s.counts, DerivedCount):
            names = [e.name for e in resolve_planners(s, reg)]
            derived = derive_counts(
                points.get(s.counts.of, []), rows_by_id or {}, s.counts.near_success, s.counts.combine, names
            )
        points[s.name] = expand_sweep(cfg, s, reg, derived)
    return points


class _Stopper:
    """SIGINT handler: the first Ctrl-C asks to stop after the trials in flight, the second
    raises KeyboardInterrupt."""

    def __init__(self, on_stop: Callable[[], None] | None = None) -> None:
        self.stop = False
        self.on_stop = on_stop
        self._old: Any = None

    def __enter__(self) -> _Stopper:
        try:
            self._old = signal.signal(signal.SIGINT, self._handle)
        except ValueError:  # not the main thread: no handler
            self._old = None
        return self

    def _handle(self, signum: int, frame: Any) -> None:
        if self.stop:
            raise KeyboardInterrupt
        self.stop = True
        if self.on_stop:
            self.on_stop()

    def __exit__(self, *exc: object) -> None:
        if self._old is not None:
            signal.signal(signal.SIGINT, self._old)


def run_study(
    cfg: StudyConfig,
    out_dir: str | Path,
    executor: Executor | None = None,
    progress: bool = True,
    console: Any = None,
    max_trials: int | None = None,
) -> RunSummary:
    """Run (or resume) ``cfg`` into ``out_dir`` (``study.sqlite``, ``study.yaml``).

    Finished trials are skipped; each finished batch is committed at once. The first
    SIGINT stops after the batches in flight (``interrupted`` in the summary). ``max_trials``
    caps the trials run now (for tests and smoke runs). Unless interrupted, the run ends by
    storing the example toolpaths the report draws. The executor is not closed here.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    executor = executor or SerialExecutor()
    summary = RunSummary(executor=executor.label, task_overhead_s=executor.task_overhead_s)
    summary.batch_s, max_batch = batch_target(executor.task_overhead_s)
    t0 = time.perf_counter()
    with Store.in_dir(out) as store:
        old = store.get_meta("study")
        if old is not None and old != cfg.name:
            from beadpath.study.config import StudyConfigError

            raise StudyConfigError(
                f"invalid name = {cfg.name!r}: {out / 'study.sqlite'} holds study {old!r}; use another --out"
            )
        finished_key = completion_key(cfg)
        if max_trials is None and _completed(store, finished_key) and (out / "study.yaml").is_file():
            summary.total = summary.skipped = int(store.get_meta("complete")["total"])
            summary.already_complete = True
            summary.elapsed_s = time.perf_counter() - t0
            return summary
        (out / "study.yaml").write_text(cfg.to_yaml(), encoding="utf-8")
        store.set_meta("study", cfg.name)
        store.set_meta("config", cfg.model_dump(mode="json", by_alias=True))
        store.set_meta("schema", SCHEMA)
        store.set_meta("complete", None)
        done = store.done_ids()
        done_before = set(done)
        seen: set[str] = set()
        bar = _Progress(progress, console)
        with bar, _Stopper(bar.stopping) as stopper:
            rows_by_id: dict[str, dict[str, Any]] = {}
            for stage in _stages(cfg):
                if any(isinstance(cfg.sweeps[i].counts, DerivedCount) for i in stage):
                    rows_by_id = store.statuses()
                pts = expand_study(cfg, rows_by_id)
                todo: dict[str, tuple[Groups, TrialSpec]] = {}
                for i in stage:
                    for pt in pts[cfg.sweeps[i].name]:
                        groups = cost_groups(pt)
                        for t in pt.trials:
                            tid = t.trial_id
                            if tid not in todo:
                                todo[tid] = (groups, t)
                stage_total = len(todo)
                # only the trials still to run need their spec as a plain dict
                pending = [
                    (tid, groups, t.to_dict()) for tid, (groups, t) in _by_scene(todo) if tid not in done
                ]
                seen |= set(todo)
                if max_trials is not None:
                    pending = pending[: max(0, max_trials - summary.ran)]
                bar.add(stage_total, stage_total - len(pending))
                t_run = time.perf_counter()
                ran = _run_pending(pending, executor, store, cfg.name, bar, stopper, summary, max_batch)
                summary.run_s += time.perf_counter() - t_run
                summary.ran += ran
                done = store.done_ids()
                if stopper.stop or (max_trials is not None and summary.ran >= max_trials):
                    summary.interrupted = stopper.stop
                    break
        # rows are needed only by derived sweeps; reuse the ones read when nothing ran since
        derived = any(isinstance(s.counts, DerivedCount) for s in cfg.sweeps)
        if derived and (summary.ran > 0 or not rows_by_id):
            rows_by_id = store.statuses()
        summary.points = expand_study(cfg, rows_by_id)
        every = {t for pts in summary.points.values() for p in pts for t in p.trial_ids}
        summary.total = len(every | seen)
        summary.skipped = len((every | seen) & done_before)
        if not summary.interrupted:
            summary.examples = store_examples(cfg, summary.points, store)
            if summary.skipped + summary.ran >= summary.total:
                counts = {"trials": store.count(), "paths": store.path_count()}
                store.set_meta("complete", {"key": finished_key, "total": summary.total, **counts})
    summary.elapsed_s = time.perf_counter() - t0
    return summary


def completion_key(cfg: StudyConfig) -> str:
    """What a finished run of ``cfg`` is recorded under: the config and the code (the
    package version and its modules' sizes and times, the extension's included), hashed."""
    import hashlib
    import json

    from beadpath.study.fingerprint import code_digest

    h = hashlib.sha256(json.dumps(cfg.model_dump(mode="json", by_alias=True), sort_keys=True).encode())
    code_digest(h)
    return h.hexdigest()


def is_complete(cfg: StudyConfig, out_dir: str | Path) -> bool:
    """True when ``out_dir`` holds a finished run of ``cfg`` by this code (a rerun would
    do nothing): the CLI then starts no workers."""
    out = Path(out_dir)
    if not (out / "study.yaml").is_file() or not (out / DB_NAME).is_file():
        return False
    with Store.in_dir(out) as store:
        return store.get_meta("study") == cfg.name and _completed(store, completion_key(cfg))


def _completed(store: Store, key: str) -> bool:
    """True when ``store`` records a finished run under ``key`` and still holds the rows
    and toolpaths it had then (rows are only ever added, so equal counts are equal sets)."""
    mark = store.get_meta("complete")
    if not isinstance(mark, dict) or mark.get("key") != key:
        return False
    return mark.get("trials") == store.count() and mark.get("paths") == store.path_count()


def _by_scene(todo: dict[str, tuple[Groups, TrialSpec]]) -> list[tuple[str, tuple[Groups, TrialSpec]]]:
    """``todo``'s items with the trials of one scene (and oracle) next to each other, scenes
    in the order they first appear, trials in their order: a batch then holds most of a
    scene's trials, and its worker builds the scene and asks the oracle once (the worker's
    cache) where trials in sweep order would meet it again on other workers, or after the
    cache has let it go."""
    scenes: dict[Any, list[tuple[str, tuple[Groups, TrialSpec]]]] = {}
    for item in todo.items():
        t = item[1][1]
        key: Any = (t.scene, t.print_options, t.oracle, t.time_limit)
        try:
            hash(key)
        except TypeError:  # a value held in a list: compare it by its text
            key = repr(key)
        scenes.setdefault(key, []).append(item)
    return [item for g in scenes.values() for item in g]


def cost_groups(pt: Point) -> Groups:
    """The groups whose observed trial times guess the cost of ``pt``'s trials, narrowest
    first: the point (a planner and its parameters on one scene family, with its print
    options or online scenario), the same on any scene family, the planner."""
    extra = f"{sorted(pt.print_options.items())}|{sorted(pt.online.items())}"
    same = f"{pt.planner}|{sorted(pt.params.items())}|{extra}"
    return (f"{same}|{pt.case}", same, pt.planner)


def _run_pending(
    pending: list[tuple[str, Groups, dict[str, Any]]],
    executor: Executor,
    store: Store,
    study: str,
    bar: _Progress,
    stopper: _Stopper,
    summary: RunSummary,
    max_batch: int = MAX_BATCH,
) -> int:
    costs = TrialCosts()
    groups_of = {tid: groups for tid, groups, _ in pending}
    floor = smallest_batch(executor.task_overhead_s)
    batches = Batcher(pending, costs, summary.batch_s, floor, executor.workers, max_batch)
    in_flight: set[Any] = set()
    ran = 0
    exhausted = False
    while True:
        while not stopper.stop and not exhausted and len(in_flight) < executor.slots:
            b = next(batches, None)
            if b is None:
                exhausted = True
                break
            in_flight.add(executor.submit(b))
            summary.batches += 1
        if not in_flight:
            break
        finished, in_flight = executor.wait(in_flight)
        for fut in finished:
            rows = executor.rows(fut)
            store.add(rows, study)
            ran += len(rows)
            bar.advance(len(rows))
            work = 0.0
            for r in rows:
                costs.add(groups_of[r["trial_id"]], r["wall_s"])
                work += r["wall_s"]
            summary.work_s += work
            summary.batch_work_s.append(work)
    return ran


class _Progress:
    """A rich progress bar (trials, rate, ETA) on stderr, or nothing."""

    def __init__(self, enabled: bool, console: Any) -> None:
        self.enabled = enabled
        self.task: Any = None
        self.p: Any = None
        if enabled:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            self.p = Progress(
                TextColumn("[bold]{task.description}"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("{task.fields[rate]} trials/s"),
                TimeElapsedColumn(),
                TextColumn("ETA"),
                TimeRemainingColumn(),
                console=console or Console(stderr=True),
                transient=False,
            )
        self.t0 = time.perf_counter()
        self.ran = 0

    def __enter__(self) -> _Progress:
        if self.p is not None:
            self.p.start()
            self.task = self.p.add_task("trials", total=0, rate="-")
        return self

    def __exit__(self, *exc: object) -> None:
        if self.p is not None:
            self.p.stop()

    def add(self, total: int, completed: int) -> None:
        """Add a stage of ``total`` trials of which ``completed`` were already done."""
        if self.p is not None:
            t = self.p.tasks[0]
            self.p.update(self.task, total=(t.total or 0) + total, completed=t.completed + completed)

    def advance(self, n: int) -> None:
        """``n`` more trials finished."""
        self.ran += n
        if self.p is not None:
            rate = self.ran / max(time.perf_counter() - self.t0, 1e-9)
            self.p.update(self.task, advance=n, rate=f"{rate:,.0f}")

    def stopping(self) -> None:
        """Show that a stop was asked."""
        if self.p is not None:
            self.p.update(self.task, description="stopping after the trials in flight")
