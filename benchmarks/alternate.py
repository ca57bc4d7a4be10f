"""Compare builds by wall time on a noisy machine: run each command in turn, round after
round, and report the median and minimum of the times each one prints.

``python -m benchmarks.alternate --rounds 6 --skip 1 'old=/tmp/old/grid_rate dijkstra file
DIR/far_4000^2 4' 'new=target/release/examples/grid_rate dijkstra file DIR/far_4000^2 4'``

Each command runs in a fresh process per round. Its output lines that read ``... in X ms``
(the format of the ``grid_rate`` example) are its times. ``--skip K`` drops the first K
times of each process (a query on a new map also pays for fresh memory). On a shared
machine, the same binary's times move from process to process. So only builds alternated
in one loop are compared, never runs made minutes apart.
"""

from __future__ import annotations

import argparse
import re
import shlex
import statistics
import subprocess
import sys

TIME = re.compile(r"\bin ([0-9]+(?:\.[0-9]+)?) ms\b")


def times_of(output: str) -> list[float]:
    """The ``in X ms`` times of a command's output, in order."""
    return [float(m.group(1)) for m in TIME.finditer(output)]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("commands", nargs="+", help="LABEL=COMMAND (one shell word list each)")
    ap.add_argument("--rounds", type=int, default=5, help="rounds of every command (default 5)")
    ap.add_argument("--skip", type=int, default=0, help="times to drop at the start of each process")
    args = ap.parse_args(argv)
    if args.rounds < 1:
        ap.error(f"--rounds = {args.rounds}: must be at least 1")
    if args.skip < 0:
        ap.error(f"--skip = {args.skip}: must be at least 0")
    runs: list[tuple[str, list[str]]] = []
    for spec in args.commands:
        label, sep, command = spec.partition("=")
        if not sep or not label or not command.strip():
            ap.error(f"command = {spec!r}: expected LABEL=COMMAND")
        runs.append((label, shlex.split(command)))
    got: dict[str, list[float]] = {label: [] for label, _ in runs}
    for r in range(args.rounds):
        for label, command in runs:
            done = subprocess.run(command, capture_output=True, text=True, check=False)
            if done.returncode != 0:
                print(f"{label}: exit {done.returncode}\n{done.stderr}", file=sys.stderr)
                return 1
            got[label] += times_of(done.stdout)[args.skip :]
        print(f"round {r + 1}/{args.rounds} done", file=sys.stderr)
    for label, ts in got.items():
        if not ts:
            print(f"{label:>10}: no times (lines 'in X ms') in its output")
            continue
        print(f"{label:>10}: median {statistics.median(ts):10.3f} ms  min {min(ts):10.3f} ms  n={len(ts)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
