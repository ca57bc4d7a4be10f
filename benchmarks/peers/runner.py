"""Run every tool on every task it supports; medians, memory, path facts, cross-checks.

Repetitions: ``reps`` runs per (task, tool) (5 by default, 1 in the smoke run); a tool whose
first run takes more than :data:`SLOW_S` gets ``slow_reps`` runs (:data:`SLOW_REPS` by
default; ``--slow-reps 1`` keeps the first run alone, which in practice means fewer runs at
the largest sizes only) and one over :data:`VERY_SLOW_S` gets 1, so the full run stays
within minutes on a shared machine (the JSON records the count).
Outside the smoke run, a first run shorter than :data:`WARMUP_S` is a warm-up and is not
counted: right after another tool has run, caches and branch predictors are cold, and the
first run of a sub-millisecond planner measured 2-3 times its steady time (the JSON records
``warmup``), and a run shorter than :data:`FAST_S` is repeated :data:`FAST_REPS` times as
often, since the median of 5 sub-millisecond runs still moved by +-20 % between whole runs
on the shared machine. Every tool is treated alike.

Memory: ``peak_py_bytes`` is the tracemalloc peak of one extra run (Python allocations,
numpy arrays included; native allocations of Rust / C++ are invisible to it); for the
``cells`` and ``search_rate`` tasks ``rss_delta_bytes`` is the growth of ``ru_maxrss`` over
one run (of runs under :data:`VERY_SLOW_S`) in a fresh subprocess
(:mod:`benchmarks.peers.memprobe`), which does see native allocations.

Time caps (the ``obstacles`` group, up to 65,536 obstacles): a tool run as a separate
program is killed at the task's ``peer_cap_s`` (:class:`~benchmarks.peers.worker.OverCapError`);
an in-process tool whose first run took longer than the task's ``time_cap_s`` is kept but
marked over the cap. Either way the tool is not run on the larger tasks of the group
("over cap at N"), nor where the growth of its last two sizes predicts more than
:data:`PREDICT_FACTOR` times the cap ("predicted over cap"): slow tools are reported, not
waited for.
"""

from __future__ import annotations

import math
import statistics
import subprocess
import sys
import tracemalloc
from collections.abc import Callable
from typing import Any

from .common import Outcome, Task, Tool, corner_cuts, measure_paths, octile_cost, timer
from .worker import OverCapError

SLOW_S = 4.0
#: Runs of a tool whose first run takes more than SLOW_S (at most ``reps``).
SLOW_REPS = 3
VERY_SLOW_S = 20.0
#: A first run shorter than this (s) is a warm-up, not counted (outside the smoke run).
WARMUP_S = 1.0
#: A tool whose (warm) first run is shorter than this (s) runs FAST_REPS x reps times.
FAST_S = 0.01
FAST_REPS = 5
#: A tool is not run on a larger task when its trend predicts this many caps or more.
PREDICT_FACTOR = 3.0


def _median(xs: list[float]) -> float:
    return float(statistics.median(xs)) if xs else math.nan


def run_tool(
    task: Task,
    tool: Tool,
    reps: int,
    memory: bool,
    rss: bool,
    smoke: bool = False,
    slow_reps: int = SLOW_REPS,
) -> dict[str, Any]:
    """All measurements of ``tool`` on ``task`` as a JSON-ready dict (``slow_reps``: the
    runs of a tool whose first run takes more than :data:`SLOW_S`)."""
    rec: dict[str, Any] = {"tool": tool.name, "family": tool.family, "rules": tool.rules}
    outs: list[Outcome] = []
    try:
        first = tool.run(task)
        warmup = not smoke and first.e2e_s < WARMUP_S
        if warmup:
            first = tool.run(task)
        rec["warmup"] = warmup
        outs.append(first)
        n = reps
        if not smoke and first.e2e_s < FAST_S:
            n = reps * FAST_REPS
        elif first.e2e_s > VERY_SLOW_S:
            n = 1
        elif first.e2e_s > SLOW_S:
            n = max(1, min(reps, slow_reps))
        for _ in range(n - 1):
            outs.append(tool.run(task))
    except OverCapError as exc:
        if not outs:
            rec.update({"over_cap": True, "cap_s": exc.cap_s, "success": False, "legs_solved": 0})
            return rec
    except Exception as exc:  # a tool failing is a result, not a crash of the benchmark
        rec.update({"error": f"{type(exc).__name__}: {exc}", "success": False})
        return rec
    rec["reps"] = len(outs)
    rec["e2e_s"] = _median([o.e2e_s for o in outs])
    rec["plan_s"] = _median([o.plan_s for o in outs])
    rec["e2e_all_s"] = [o.e2e_s for o in outs]
    rec["plan_all_s"] = [o.plan_s for o in outs]
    out = outs[0]
    if task.group == "search_rate":
        rec["success"] = True
        rec["found_path"] = [p is not None for p in out.paths]
        rec["costs"] = out.costs
    else:
        facts = [measure_paths(task, o.paths, o.elements) for o in outs]
        rec.update(facts[0])
        rec["success_runs"] = sum(f["success"] for f in facts)
        lengths = [f["length"] for f in facts if f["length"] is not None]
        rec["length"] = _median(lengths) if lengths else None
        clears = [f["min_clearance"] for f in facts if f["min_clearance"] is not None]
        rec["min_clearance"] = min(clears) if clears else None
        rec["keeps_clearance"] = all(f["keeps_clearance"] for f in facts if f["legs_solved"])
        rec["costs"] = out.costs
    cells = out.info.get("_cells")
    occ = out.info.get("_occ")
    if cells is not None and occ is not None:
        rec["corner_cuts"] = sum(corner_cuts(c, occ) for c in cells if c is not None)
        rec["octile_costs"] = [None if c is None else octile_cost(c) for c in cells]
    rec["info"] = _median_info([o.info for o in outs])
    cap = task.params.get("peer_cap_s" if tool.separate else "time_cap_s")
    if cap is not None and outs[0].e2e_s > cap:
        rec["over_cap"] = True
        rec["cap_s"] = cap
    if memory and rec["e2e_s"] < SLOW_S:
        tracemalloc.start()
        try:
            tool.run(task)
            rec["peak_py_bytes"] = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
    if rss and rec["e2e_s"] < VERY_SLOW_S:
        rec["rss_delta_bytes"] = memprobe(task, tool, smoke)
    return rec


def _median_info(infos: list[dict[str, Any]]) -> dict[str, Any]:
    """The first run's info without private keys; numeric top-level values as medians."""
    out: dict[str, Any] = {}
    for k, v in infos[0].items():
        if k.startswith("_"):
            continue
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            vals = [i[k] for i in infos if isinstance(i.get(k), (int, float))]
            out[k] = _median([float(x) for x in vals])
        else:
            out[k] = v
    return out


def memprobe(task: Task, tool: Tool, smoke: bool = False) -> int | None:
    """ru_maxrss growth (bytes) of one run of ``tool`` on ``task`` in a fresh subprocess
    (which rebuilds the task by group and name)."""
    cmd = [
        sys.executable,
        "-m",
        "benchmarks.peers.memprobe",
        task.group,
        task.name,
        tool.name,
        "--smoke" if smoke else "--full",
    ]
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=600, check=False)
    except subprocess.TimeoutExpired:
        return None
    for line in res.stdout.splitlines()[::-1]:
        if line.startswith("RSS_DELTA "):
            return int(line.split()[1])
    return None


def crosscheck(task: Task, results: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per rule set, compare every grid tool's per-leg cost with the first tool's.

    Returns one record per (rules, tool) with the largest absolute cost difference and
    ``agree`` (within 1e-6 relative); a disagreement is also flagged in the tool's record.
    """
    out = []
    by_rules: dict[str, list[dict[str, Any]]] = {}
    for r in results:
        if r.get("rules") and r.get("costs") is not None:
            by_rules.setdefault(r["rules"], []).append(r)
    for rules, recs in by_rules.items():
        ref = recs[0]
        for r in recs[1:]:
            diffs = []
            for a, b in zip(ref["costs"], r["costs"], strict=True):
                if math.isinf(a) and math.isinf(b):
                    diffs.append(0.0)
                else:
                    diffs.append(abs(a - b))
            worst = max(diffs) if diffs else 0.0
            scale = max([abs(c) for c in ref["costs"] if math.isfinite(c)] or [1.0])
            agree = worst <= 1e-6 * max(1.0, scale)
            r["crosscheck_agrees"] = agree
            out.append(
                {
                    "rules": rules,
                    "reference": ref["tool"],
                    "tool": r["tool"],
                    "max_abs_diff": worst,
                    "agree": agree,
                }
            )
    return out


def run_all(
    tasks: list[Task],
    tools: list[Tool],
    reps: int,
    memory: bool = True,
    rss: bool = False,
    smoke: bool = False,
    log: Callable[[str], None] = print,
    slow_reps: int = SLOW_REPS,
) -> list[dict[str, Any]]:
    """Run the matrix; one record per task with its tool results, skips and cross-check
    (``slow_reps``: see :func:`run_tool`)."""
    records = []
    capped = CapTracker()
    for task in tasks:
        t0 = timer()
        results, skipped = [], []
        for tool in tools:
            if not tool.supports(task):
                skipped.append({"tool": tool.name, "reason": tool.skip_reason(task)})
                continue
            why = capped.skip(task, tool)
            if why:
                skipped.append({"tool": tool.name, "reason": why, "over_cap": True})
                log(f"  [{task.group}] {task.name:<24} {tool.name:<34} {why}")
                continue
            want_rss = rss and task.group in ("cells", "search_rate")
            rec = run_tool(task, tool, reps, memory, want_rss, smoke, slow_reps)
            capped.note(task, tool, rec)
            results.append(rec)
            status = rec.get("error") or (
                f"over the {rec['cap_s']:g} s cap"
                if "e2e_s" not in rec
                else f"e2e {rec['e2e_s'] * 1e3:.3f} ms plan {rec['plan_s'] * 1e3:.3f} ms x{rec['reps']}"
                + (" (over cap)" if rec.get("over_cap") else "")
            )
            log(f"  [{task.group}] {task.name:<24} {tool.name:<34} {status}")
        rec_task = task.describe()
        rec_task["results"] = results
        rec_task["skipped"] = skipped
        rec_task["crosscheck"] = crosscheck(task, results)
        rec_task["wall_s"] = timer() - t0
        records.append(rec_task)
    return records


class CapTracker:
    """Per (group, tool): the times measured so far by task size, and the task where the
    tool went over its cap."""

    def __init__(self) -> None:
        self.times: dict[tuple[str, str], list[tuple[float, float]]] = {}
        self.over: dict[tuple[str, str], str] = {}

    @staticmethod
    def _size(task: Task) -> float:
        return float(task.obstacles if task.group == "obstacles" else task.cells)

    def note(self, task: Task, tool: Tool, rec: dict[str, Any]) -> None:
        """Remember the first run's time, or that the tool went over the cap."""
        key = (task.group, tool.name)
        if rec.get("over_cap"):
            self.over.setdefault(key, task.name)
        elif "e2e_s" in rec:
            self.times.setdefault(key, []).append((self._size(task), float(rec["e2e_all_s"][0])))

    def skip(self, task: Task, tool: Tool) -> str | None:
        """Why ``tool`` is not run on ``task`` (``None``: run it)."""
        key = (task.group, tool.name)
        if key in self.over:
            return f"over cap at {self.over[key]}"
        cap = float(task.params.get("peer_cap_s" if tool.separate else "time_cap_s") or 0.0)
        seen = self.times.get(key, [])
        if cap <= 0 or len(seen) < 2:
            return None
        (n0, t0), (n1, t1) = seen[-2], seen[-1]
        if t0 <= 0 or n1 <= n0:
            return None
        growth = (t1 / t0) ** (math.log(self._size(task) / n1) / math.log(n1 / n0))
        predicted = t1 * max(growth, 1.0)
        if predicted > PREDICT_FACTOR * cap:
            return f"predicted over cap ({predicted:.0f} s from the last two sizes)"
        return None
