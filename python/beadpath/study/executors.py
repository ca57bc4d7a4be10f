"""Executors: where batches of trials run. All give the same rows (runtime aside).

Each executor has ``submit(batch) -> future`` and ``wait(futures) -> (done, pending)``
(first-completed semantics) and ``close()``. The runner keeps a bounded number of batches
in flight, so an interruption or a crash loses at most those.

- :class:`SerialExecutor`: in this process, one batch at a time (the batch runs at submit).
- :class:`ProcessExecutor`: a local process pool (``forkserver``, workers ignore SIGINT).
- :class:`DaskExecutor`: Dask distributed, an existing scheduler or a local cluster.

An executor states its cost per batch (:attr:`Executor.task_overhead_s`); the runner sizes
batches so that cost stays a small share of the work (:data:`~beadpath.study.runner.MAX_OVERHEAD_SHARE`).
The Dask executor measures it when it connects (:func:`measure_overhead`: the round trip of
an empty batch through the scheduler), after importing the trial code on every worker.

Safety of the Dask path: a local cluster listens on the loopback interface only, on
ports the system picks (never the dashboard's 8787), and serves no dashboard and only
the ``/health`` HTTP route. Any local user could still connect to a plain TCP scheduler and
run code as you, so when the ``cryptography`` package is installed the local cluster uses
TLS with a throw-away certificate held in this process only (:data:`LOCAL_TLS`). An
existing scheduler given by address is trusted code execution both ways (see
``docs/study.md``).
"""

from __future__ import annotations

import concurrent.futures as cf
import importlib.util
import os
import pickle
import statistics
import time
from collections.abc import Callable
from typing import Any

from beadpath.errors import InvalidInputError
from beadpath.study.worker import run_batch

__all__ = [
    "KINDS",
    "LOCAL_HTTP_ROUTES",
    "LOCAL_TLS",
    "DaskExecutor",
    "Executor",
    "ProcessExecutor",
    "SerialExecutor",
    "check_options",
    "make_executor",
    "measure_overhead",
    "run_packed_batch",
]

#: The only HTTP routes a local cluster's scheduler and workers serve (no dashboard, no
#: proxy, no task information).
LOCAL_HTTP_ROUTES = ["distributed.http.health"]
#: True when a local Dask cluster is secured by TLS (the ``cryptography`` package is there).
LOCAL_TLS = importlib.util.find_spec("cryptography") is not None

Batch = list[tuple[str, dict[str, Any]]]


class Executor:
    """The executor interface."""

    #: Batches kept in flight at once.
    slots: int = 1
    #: Trials that run at the same time (worker processes or threads).
    workers: int = 1
    #: A short description for the progress line.
    label: str = ""
    #: Wall time (s) one batch costs beyond its trials (submit, schedule, return): 0 when
    #: negligible; measured by the Dask executor (:func:`measure_overhead`).
    task_overhead_s: float = 0.0

    def submit(self, batch: Batch) -> Any:
        """Start running ``batch``; return a future whose ``result()`` is the rows."""
        raise NotImplementedError

    def wait(self, futures: set[Any]) -> tuple[set[Any], set[Any]]:
        """Block until at least one of ``futures`` is done; return (done, not done)."""
        raise NotImplementedError

    def rows(self, future: Any) -> list[dict[str, Any]]:
        """The rows of a finished ``future`` (raises the trial code's bug, if any)."""
        return future.result()

    def close(self) -> None:
        """Release workers (in-flight work is waited for by the runner first)."""


class SerialExecutor(Executor):
    """Run each batch in this process when submitted."""

    slots = 1
    label = "serial"

    def submit(self, batch: Batch) -> cf.Future:
        """Run ``batch`` now; return a finished future (its rows, or the trial's bug)."""
        fut: cf.Future = cf.Future()
        try:
            fut.set_result(run_batch(batch))
        except Exception as exc:  # a bug in a trial: surfaced by result()
            fut.set_exception(exc)
        return fut

    def wait(self, futures: set[Any]) -> tuple[set[Any], set[Any]]:
        """Every future is done already."""
        return set(futures), set()


class ProcessExecutor(Executor):
    """A local process pool of ``workers`` processes (default: all cores)."""

    def __init__(self, workers: int | None = None) -> None:
        import multiprocessing as mp

        n = workers or os.cpu_count() or 1
        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload(["beadpath.study.worker", "beadpath.api"])
        from beadpath.study.worker import ignore_sigint

        self.pool = cf.ProcessPoolExecutor(max_workers=n, mp_context=ctx, initializer=ignore_sigint)
        self.workers = n
        self.slots = 2 * n
        self.label = f"{n} processes"

    def submit(self, batch: Batch) -> cf.Future:
        """Queue ``batch`` on the pool."""
        return self.pool.submit(run_batch, batch)

    def wait(self, futures: set[Any]) -> tuple[set[Any], set[Any]]:
        """Block until the first of ``futures`` is done."""
        done, pending = cf.wait(futures, return_when=cf.FIRST_COMPLETED)
        return set(done), set(pending)

    def close(self) -> None:
        """Shut the pool down, cancelling queued batches."""
        self.pool.shutdown(wait=True, cancel_futures=True)


class DaskExecutor(Executor):
    """Dask distributed: connect to ``scheduler`` (``tcp://HOST:PORT``) or start a local
    cluster of ``n_workers`` single-threaded processes on 127.0.0.1."""

    def __init__(
        self, scheduler: str | None = None, n_workers: int | None = None, processes: bool = True
    ) -> None:
        try:
            import dask
            from distributed import Client, LocalCluster
        except ImportError:
            raise InvalidInputError(
                f"invalid executor = 'dask'{f' (--scheduler {scheduler})' if scheduler else ''}: "
                "Dask is not installed; install the extra: pip install 'beadpath[dask]'"
            ) from None
        self.cluster = None
        if scheduler:
            try:
                self.client = Client(scheduler, timeout=10)
            except (OSError, TimeoutError, ValueError) as exc:
                raise InvalidInputError(
                    f"invalid --scheduler = {scheduler!r}: cannot connect: {exc}"
                ) from None
        else:
            routes = {"distributed.scheduler.http.routes": LOCAL_HTTP_ROUTES}
            routes["distributed.worker.http.routes"] = LOCAL_HTTP_ROUTES
            security = None
            if LOCAL_TLS:
                from distributed.security import Security

                security = Security.temporary()
            with dask.config.set(routes):
                self.cluster = LocalCluster(
                    n_workers=n_workers or os.cpu_count() or 1,
                    threads_per_worker=1,
                    processes=processes,
                    host="127.0.0.1",
                    protocol="tls" if security else "tcp",
                    security=security,
                    # the scheduler always runs an HTTP server: loopback, a free port, no dashboard
                    dashboard_address="127.0.0.1:0",
                    scheduler_kwargs={"dashboard": False},
                    worker_dashboard_address=None,
                )
                self.client = Client(self.cluster, security=security)
        threads = sum(self.client.nthreads().values()) or 1
        self.workers = threads
        self.slots = 2 * threads
        self.label = f"dask {self.client.scheduler.address} ({threads} threads)"
        # every worker imports the trial code now, not inside the first timed batch
        self.client.run(_warm)
        self.task_overhead_s = measure_overhead(self)

    def submit(self, batch: Batch) -> Any:
        """Submit ``batch`` to the cluster (not pure: every batch runs), packed as one
        pickle: Dask then neither walks the specs for futures nor serialises them piece
        by piece, on the client or the scheduler."""
        return self.client.submit(run_packed_batch, pickle.dumps(batch, protocol=5), pure=False)

    def rows(self, future: Any) -> list[dict[str, Any]]:
        """The rows of a finished batch, unpacked."""
        return pickle.loads(future.result())

    def wait(self, futures: set[Any]) -> tuple[set[Any], set[Any]]:
        """Block until the first of ``futures`` is done."""
        from distributed import wait

        res = wait(list(futures), return_when="FIRST_COMPLETED")
        return set(res.done), set(res.not_done)

    def close(self) -> None:
        """Close the client and the local cluster, if one was started."""
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def run_packed_batch(packed: bytes) -> bytes:
    """:func:`~beadpath.study.worker.run_batch` on a pickled batch, its rows pickled (what
    a Dask worker runs)."""
    return pickle.dumps(run_batch(pickle.loads(packed)), protocol=5)


def _warm() -> None:
    """Import what a trial needs (run once on every Dask worker): the scene generator
    (numpy's random module) and the spec readers too, which a first trial would otherwise
    import inside the first timed batch."""
    import beadpath.api
    import beadpath.generate
    import beadpath.study.print_options
    import beadpath.study.spec
    import beadpath.study.worker  # noqa: F401


def measure_overhead(executor: Executor, rounds: int = 12) -> float:
    """The median wall time (s) of an empty batch sent through ``executor`` and back,
    one at a time (after two unmeasured ones): what a batch costs beyond its trials when
    nothing else is in flight, an upper bound on the cost when batches overlap."""
    times = []
    for i in range(rounds + 2):
        t0 = time.perf_counter()
        fut = executor.submit([])
        executor.wait({fut})
        executor.rows(fut)
        if i >= 2:
            times.append(time.perf_counter() - t0)
    return statistics.median(times)


#: The executor kinds :func:`make_executor` builds.
KINDS = ("serial", "process", "dask")


def check_options(kind: str = "process", workers: int | None = None, dask_workers: int | None = None) -> None:
    """Refuse an unknown executor kind, or a number of workers that is not a whole number
    >= 1 (naming the option)."""
    if kind not in KINDS:
        raise InvalidInputError(f"invalid executor = {kind!r}: must be serial, process or dask")
    for name, value in (("workers", workers), ("dask_workers", dask_workers)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int) or value < 1):
            option = "--workers/-j" if name == "workers" else "--dask-workers"
            raise InvalidInputError(f"invalid {name} = {value!r}: must be a whole number >= 1 ({option})")


def make_executor(
    kind: str = "process",
    workers: int | None = None,
    scheduler: str | None = None,
    dask_workers: int | None = None,
) -> Executor:
    """Build an executor: ``serial``, ``process`` (``workers``) or ``dask`` (``scheduler``
    or ``dask_workers``). A scheduler or dask_workers implies ``dask``."""
    check_options(kind, workers, dask_workers)
    if scheduler or dask_workers:
        kind = "dask"
    makers: dict[str, Callable[[], Executor]] = {
        "serial": SerialExecutor,
        "process": lambda: ProcessExecutor(workers),
        "dask": lambda: DaskExecutor(scheduler, dask_workers),
    }
    if kind not in makers:
        raise InvalidInputError(f"invalid executor = {kind!r}: must be serial, process or dask")
    return makers[kind]()
