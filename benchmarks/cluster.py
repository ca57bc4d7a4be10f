"""A study on a real Dask cluster: per-batch overhead, batch size, throughput with 1 and 2
workers, and the stores compared with a local run.

``python -m benchmarks.cluster [--seeds 10] [--workers 1 2] [--rounds 1] [--out DIR]``

Each run starts a ``dask scheduler`` and N ``dask worker`` processes (one thread each) on
127.0.0.1 (:class:`LoopbackCluster`), runs the paper study (its seeds cut to ``--seeds``)
into a fresh directory through ``--scheduler``, and stops them. Printed per run: the
measured cost of one batch through the scheduler (the runner's
:attr:`~beadpath.study.executors.Executor.task_overhead_s`), the batch wall time aimed at,
the batches and their mean work, the trial throughput (trials per second of the trial
phase), and how busy the workers were (the trials' own time over workers x wall time).
With ``--rounds`` > 1 the worker counts alternate round after round. Then every store is
compared with a local run (``--local``: the process executor) on every column but the
volatile ones (time, host); a difference is an error.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

__all__ = ["LoopbackCluster", "compare_stores", "main", "run_once"]


def _dask_command() -> list[str]:
    """The ``dask`` command of this interpreter's environment."""
    script = Path(sys.executable).with_name("dask")
    return [str(script)] if script.exists() else [sys.executable, "-m", "dask"]


class LoopbackCluster:
    """A Dask scheduler and ``workers`` worker processes started as separate commands on
    127.0.0.1 (ports chosen by the system, no dashboard), one thread per worker. A context
    manager: ``address`` is the scheduler's ``tcp://`` address once entered; leaving
    stops every process it started."""

    def __init__(self, workers: int, timeout: float = 60.0, env: dict[str, str] | None = None) -> None:
        self.workers = workers
        self.timeout = timeout
        self.env = env
        self.procs: list[subprocess.Popen[bytes]] = []
        self.address = ""
        self._dir = ""

    def __enter__(self) -> LoopbackCluster:
        self._dir = tempfile.mkdtemp(prefix="beadpath-cluster-")
        info = Path(self._dir) / "scheduler.json"
        dask = _dask_command()
        common = ["--host", "127.0.0.1", "--no-dashboard"]
        try:
            self._start([*dask, "scheduler", *common, "--port", "0", "--scheduler-file", str(info)])
            self.address = self._wait_for_file(info)
            one = ["--nthreads", "1", "--nworkers", "1", "--no-nanny", "--memory-limit", "0"]
            for i in range(self.workers):
                self._start([*dask, "worker", *common, "--scheduler-file", str(info), *one, f"--name=w{i}"])
            self._wait_for_workers()
        except BaseException:
            self.__exit__()
            raise
        return self

    def _start(self, argv: list[str]) -> None:
        log = open(Path(self._dir) / f"p{len(self.procs)}.log", "wb")  # noqa: SIM115 (closed with the dir)
        env = {**os.environ, **(self.env or {})}
        self.procs.append(subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=env))

    def _check_alive(self) -> None:
        for p in self.procs:
            if p.poll() is not None:
                log = (Path(self._dir) / f"p{self.procs.index(p)}.log").read_text(errors="replace")
                raise RuntimeError(f"{' '.join(map(str, p.args))} exited {p.returncode}:\n{log[-2000:]}")

    def _wait_for_file(self, info: Path) -> str:
        end = time.monotonic() + self.timeout
        while time.monotonic() < end:
            self._check_alive()
            if info.exists():
                try:
                    return str(json.loads(info.read_text())["address"])
                except (ValueError, KeyError):
                    pass  # being written
            time.sleep(0.05)
        raise TimeoutError(f"no Dask scheduler after {self.timeout:g} s")

    def _wait_for_workers(self) -> None:
        from distributed import Client

        with Client(self.address, timeout=self.timeout) as client:
            end = time.monotonic() + self.timeout
            while len(client.scheduler_info()["workers"]) < self.workers:
                self._check_alive()
                if time.monotonic() > end:
                    raise TimeoutError(f"fewer than {self.workers} Dask workers after {self.timeout:g} s")
                time.sleep(0.1)

    def __exit__(self, *exc: object) -> None:
        for p in reversed(self.procs):  # workers first, then the scheduler
            if p.poll() is None:
                p.terminate()
        for p in self.procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        self.procs.clear()
        if self._dir:
            shutil.rmtree(self._dir, ignore_errors=True)


def compare_stores(a: str | Path, b: str | Path) -> list[str]:
    """Differences between two study stores' rows on every column but the volatile ones
    (empty when equal)."""
    from beadpath.study.store import Store
    from beadpath.study.worker import VOLATILE_COLUMNS

    def stable(d: str | Path) -> dict[str, dict[str, Any]]:
        with Store.in_dir(d) as s:
            return {
                r["trial_id"]: {k: v for k, v in r.items() if k not in VOLATILE_COLUMNS} for r in s.rows()
            }

    ra, rb = stable(a), stable(b)
    out = [f"trial {t} only in {a}" for t in sorted(ra.keys() - rb.keys())]
    out += [f"trial {t} only in {b}" for t in sorted(rb.keys() - ra.keys())]
    for t in sorted(ra.keys() & rb.keys()):
        diff = [k for k in ra[t] if ra[t][k] != rb[t][k]]
        if diff:
            out.append(f"trial {t}: {', '.join(diff)} differ")
    return out


def _cpu_s(pids: list[int]) -> float:
    """User + system CPU time (s) used so far by the processes ``pids`` (0 without psutil)."""
    try:
        import psutil
    except ImportError:
        return 0.0
    total = 0.0
    for pid in pids:
        try:
            t = psutil.Process(pid).cpu_times()
        except psutil.Error:
            continue
        total += t.user + t.system
    return total


def run_once(
    cfg: Any, out: Path, executor: Any, workers: int, pids: list[int] | None = None
) -> dict[str, Any]:
    """Run ``cfg`` into ``out`` on ``executor``; the run's figures. ``pids``: the cluster's
    processes (scheduler first, then the workers), whose CPU time is reported."""
    from beadpath.study.runner import run_study

    pids = pids or []
    load0 = os.getloadavg()[0]
    cpu0 = [_cpu_s([p]) for p in pids]
    me0 = time.process_time()
    s = run_study(cfg, out, executor, progress=False)
    me = time.process_time() - me0
    cpu = [_cpu_s([p]) - c for p, c in zip(pids, cpu0, strict=True)]
    shares = sorted(s.task_overhead_s / max(w, 1e-12) for w in s.batch_work_s)
    return {
        "workers": workers,
        "executor": s.executor,
        "trials": s.ran,
        "elapsed_s": s.elapsed_s,
        "run_s": s.run_s,
        "rate": s.ran / s.run_s if s.run_s > 0 else 0.0,
        "task_overhead_s": s.task_overhead_s,
        "batch_s": s.batch_s,
        "batches": s.batches,
        "batch_work_s": s.work_s / max(s.batches, 1),
        "work_s": s.work_s,
        "overhead_share": s.task_overhead_s / max(s.work_s / max(s.batches, 1), 1e-12),
        "busy": s.work_s / max(workers * s.run_s, 1e-12),
        "batch_work_median_s": statistics.median(s.batch_work_s) if s.batch_work_s else 0.0,
        "batch_work_min_s": min(s.batch_work_s, default=0.0),
        "share_median": statistics.median(shares) if shares else 0.0,
        "share_over_5pc": sum(x > 0.05 for x in shares),
        "client_cpu_s": me,
        "scheduler_cpu_s": cpu[0] if cpu else 0.0,
        "workers_cpu_s": sum(cpu[1:]),
        "load_before": load0,
        "load_after": os.getloadavg()[0],
    }


def main(argv: list[str] | None = None) -> None:
    """Run the study on 1 and 2 loopback workers (alternating), then compare the stores."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=10, help="scene seeds per point (paper: 100)")
    ap.add_argument("--config", default=None, help="study config (default: the paper's)")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--local", type=int, default=2, help="local processes of the reference run (0: none)")
    ap.add_argument("--out", type=Path, default=None, help="keep the stores here (default: a temporary dir)")
    ap.add_argument("--json", type=Path, default=None, help="write the figures as JSON")
    a = ap.parse_args(argv)

    from beadpath.study.config import load_config, paper_config_path
    from beadpath.study.executors import DaskExecutor, ProcessExecutor

    cfg = load_config(a.config or paper_config_path()).with_seeds(a.seeds)
    base = a.out or Path(tempfile.mkdtemp(prefix="beadpath-cluster-bench-"))
    runs: list[dict[str, Any]] = []
    dirs: list[Path] = []
    for k in range(a.rounds):
        for n in a.workers:
            out = base / f"dask-{n}w-{k}"
            shutil.rmtree(out, ignore_errors=True)
            with LoopbackCluster(n) as cluster:
                ex = DaskExecutor(cluster.address)
                try:
                    r = run_once(cfg, out, ex, n, [p.pid for p in cluster.procs])
                finally:
                    ex.close()
            runs.append(r)
            dirs.append(out)
            print(
                f"{n} worker(s): {r['trials']} trials in {r['run_s']:.1f} s = {r['rate']:.1f} trials/s; "
                f"overhead {r['task_overhead_s'] * 1e3:.1f} ms per batch, target {r['batch_s']:.2f} s, "
                f"{r['batches']} batches of {r['batch_work_s'] * 1e3:.0f} ms work "
                f"(overhead {100 * r['overhead_share']:.1f} %), workers busy {100 * r['busy']:.0f} %",
                flush=True,
            )
            print(
                f"    batch work median {r['batch_work_median_s'] * 1e3:.0f} ms, smallest "
                f"{r['batch_work_min_s'] * 1e3:.0f} ms; overhead share median "
                f"{100 * r['share_median']:.1f} %, {r['share_over_5pc']} of {r['batches']} batches over 5 %; "
                f"CPU s: workers {r['workers_cpu_s']:.1f} (trials' wall {r['work_s']:.1f}), "
                f"scheduler {r['scheduler_cpu_s']:.1f}, client {r['client_cpu_s']:.1f}; "
                f"load {r['load_before']:.2f} -> {r['load_after']:.2f}",
                flush=True,
            )
    rates = {n: [r["rate"] for r in runs if r["workers"] == n] for n in a.workers}
    med = {n: statistics.median(v) for n, v in rates.items()}
    one = med.get(1)
    for n, m in med.items():
        ratio = f", x{m / one:.2f} one worker" if one else ""
        print(f"median {n} worker(s): {m:.1f} trials/s{ratio}")
    problems: list[str] = []
    if a.local:
        ref = base / "local"
        shutil.rmtree(ref, ignore_errors=True)
        ex = ProcessExecutor(a.local)
        try:
            r = run_once(cfg, ref, ex, a.local)
        finally:
            ex.close()
        print(f"local {a.local} processes: {r['trials']} trials in {r['run_s']:.1f} s, {r['rate']:.1f}/s")
        for d in dirs:
            diff = compare_stores(ref, d)
            print(f"{d.name} vs local: {'identical' if not diff else f'{len(diff)} differences'}")
            problems += diff
    if a.json:
        a.json.write_text(json.dumps({"seeds": a.seeds, "runs": runs, "median_rate": med}, indent=2))
    if problems:
        print("\n".join(problems[:20]), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
