"""Start-up wall time of the ``beadpath`` command (``--help``, ``--version``): two source
trees alternated round after round in fresh processes, median and minimum per command.

``python -m benchmarks.startup --rounds 9 old=/path/to/old/python new=python``

Each ``NAME=DIR`` runs ``python -m beadpath.cli ARGS`` with ``PYTHONPATH=DIR`` (the
package's own ``python -m beadpath`` exists only in newer trees; both start the same
app). A tree without ``--version`` exits 2 after the same imports: its time is still its
start-up. On a shared machine only times alternated in one loop are compared.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

#: The command lines timed (arguments after ``beadpath``).
COMMANDS: tuple[tuple[str, ...], ...] = (("--help",), ("--version",))


def time_once(tree: str, args: tuple[str, ...]) -> float:
    """Wall time (s) of one ``python -m beadpath.cli ARGS`` with ``PYTHONPATH=tree``."""
    env = {**os.environ, "PYTHONPATH": tree, "COLUMNS": "100"}
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "beadpath.cli", *args], env=env, capture_output=True, check=False)
    return time.perf_counter() - t0


def main(argv: list[str] | None = None) -> None:
    """Time every tree on every command, alternating; print median and minimum (ms)."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trees", nargs="+", metavar="NAME=DIR")
    ap.add_argument("--rounds", type=int, default=9)
    a = ap.parse_args(argv)
    trees = [t.split("=", 1) for t in a.trees]
    times: dict[tuple[str, tuple[str, ...]], list[float]] = {(n, c): [] for n, _ in trees for c in COMMANDS}
    for _ in range(a.rounds):
        for args in COMMANDS:
            for name, tree in trees:
                times[(name, args)].append(time_once(tree, args))
    for (name, args), ts in times.items():
        print(
            f"{name:>6} beadpath {' '.join(args):<10} median {statistics.median(ts) * 1e3:7.1f} ms, "
            f"min {min(ts) * 1e3:7.1f} ms ({len(ts)} runs)"
        )


if __name__ == "__main__":
    main()
