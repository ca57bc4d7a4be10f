"""``python -m benchmarks.peers --out DIR [--smoke] [--reps N] [--slow-reps N] [--group G ...] [--docs]``.

Runs beadpath and every installed peer on the same tasks (:mod:`benchmarks.peers.tasks`),
writes ``results.json``, ``report.md`` and the scaling plots (PNG + SVG) into ``DIR``;
``--docs`` also copies the plots to ``docs/img/`` and the report into ``docs/benchmarks.md``
between its result markers; ``--from-json FILE`` re-renders a saved run without running.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .report import write_outputs
from .runner import SLOW_REPS, SLOW_S, run_all
from .tasks import all_tasks

GROUPS = ("headline", "cells", "obstacles", "search_rate")


def main(argv: list[str] | None = None) -> int:
    """Parse the arguments, run the benchmark, write the outputs; 0 on success."""
    from .registry import all_tools

    ap = argparse.ArgumentParser(prog="python -m benchmarks.peers", description=__doc__)
    ap.add_argument("--out", required=True, type=Path, help="output directory")
    ap.add_argument("--smoke", action="store_true", help="tiny sizes, one repetition")
    ap.add_argument("--reps", type=int, default=None, help="runs per task and tool (default 5; smoke 1)")
    ap.add_argument(
        "--slow-reps",
        type=int,
        default=None,
        help=f"runs of a tool whose first run takes over {SLOW_S:g} s (default {SLOW_REPS}; "
        "1: fewer runs at the largest sizes)",
    )
    ap.add_argument("--group", action="append", choices=GROUPS, help="only these task groups")
    ap.add_argument("--tool", action="append", help="only tools whose name contains this")
    ap.add_argument("--no-memory", action="store_true", help="skip the tracemalloc and RSS runs")
    ap.add_argument("--docs", action="store_true", help="update docs/benchmarks.md and docs/img/")
    ap.add_argument("--from-json", type=Path, help="re-render the outputs of a saved results.json, no run")
    ap.add_argument(
        "--time-cap", type=float, help="obstacle scaling: cap (s) of in-process tools (default 30)"
    )
    ap.add_argument(
        "--peer-cap", type=float, help="obstacle scaling: hard cap (s) of separate programs (default 120)"
    )
    a = ap.parse_args(argv)
    if a.from_json:
        saved = json.loads(a.from_json.read_text(encoding="utf-8"))
        a.out.mkdir(parents=True, exist_ok=True)
        m = saved["meta"]
        for p in write_outputs(saved["tasks"], saved["peers"], a.out, m["smoke"], m["reps"], a.docs, meta=m):
            print(f"wrote {p}")
        return 0
    reps = a.reps or (1 if a.smoke else 5)
    slow_reps = SLOW_REPS if a.slow_reps is None else a.slow_reps
    if slow_reps < 1:
        ap.error(f"--slow-reps {slow_reps}: must be at least 1")
    tools, status = all_tools()
    if a.tool:
        tools = [t for t in tools if any(s.lower() in t.name.lower() for s in a.tool)]
    for name, st in status.items():
        print(f"peer {name}: {'ok ' + st['version'] if st['available'] else 'MISSING: ' + st['reason']}")
    tasks = all_tasks(a.smoke, tuple(a.group) if a.group else None)
    for t in tasks:
        for key, value in (("time_cap_s", a.time_cap), ("peer_cap_s", a.peer_cap)):
            if value is not None and key in t.params:
                t.params[key] = value
    records = run_all(
        tasks,
        tools,
        reps,
        memory=not a.no_memory,
        rss=not a.no_memory and not a.smoke,
        smoke=a.smoke,
        slow_reps=slow_reps,
    )
    a.out.mkdir(parents=True, exist_ok=True)
    written = write_outputs(
        records, status, a.out, smoke=a.smoke, reps=reps, docs=a.docs, slow_reps=slow_reps
    )
    for p in written:
        print(f"wrote {p}")
    json.dumps(records)  # fail loudly here rather than in a reader if something is not JSON
    return 0


if __name__ == "__main__":
    sys.exit(main())
