"""Everyday latency from a cold start: ``import beadpath``, ``beadpath --help`` and
``--version``, ``beadpath plan`` without plots on the paper's four headline cases and on
``examples/site-columns-and-walls.yaml`` (:data:`PLOT_CASE`), and with its figures on the
latter; source trees alternated round after round in fresh processes, median and minimum
per command.

``python -m benchmarks.startup --rounds 9 old=/path/to/old/python new=python``
(``--plot-cases``: the headline cases also with their figures)

Each ``NAME=DIR`` runs ``python -m beadpath.cli ARGS`` (and ``python -c "import beadpath"``)
with ``PYTHONPATH=DIR`` (the package's own ``python -m beadpath`` exists only in newer
trees; both start the same app). A tree without ``--version`` exits 2 after the same
imports: its time is still its start-up. A bare ``python -c pass`` is timed in the same
rounds (the machine's speed then) and the load average printed. ``import beadpath`` is also timed by the
interpreter itself (``python -X importtime``: the package's cumulative import time, which
leaves out the interpreter's own start). The headline scenes are written once, by the tree
this script runs in, into a temporary directory; ``plan`` writes into another (``--planner``,
default ``tangent``). The children may write bytecode (``PYTHONDONTWRITEBYTECODE`` is
dropped from their environment, as an installed package has its ``.pyc`` files) and one
untimed round per tree comes first (``--warmup``), so no tree is timed compiling its sources.
On a shared machine only times alternated in one loop are compared; ``--instructions``
also counts each command's instructions once per tree under valgrind's cachegrind (the
same on a busy machine as on an idle one).
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: The command lines timed (arguments after ``beadpath``), besides ``plan``.
COMMANDS: tuple[tuple[str, ...], ...] = (("--help",), ("--version",))
#: (arrangement, structure, count) of the paper's headline cases (``benchmarks.headline``).
CASES = (
    ("random", "open", 256),
    ("random", "closed", 64),
    ("periodic", "open", 128),
    ("periodic", "closed", 128),
)
#: The case planned with its figures (``plot.png``, ``plot.svg``, ``view.html``): issue 18's
#: "``beadpath plan`` on a headline case, plots included, under 1 s".
PLOT_CASE = Path(__file__).resolve().parents[1] / "examples" / "site-columns-and-walls.yaml"
#: The label of ``import beadpath`` timed from outside and by ``-X importtime``.
IMPORT = "import beadpath"
IMPORTTIME = "import beadpath (-X importtime)"
#: The label of a bare interpreter's start (``python -c pass``), timed in the same rounds:
#: the machine's speed at the time (about 0.02 s on a quiet machine).
BARE = "python -c pass"


def _env(tree: str) -> dict[str, str]:
    env = {**os.environ, "PYTHONPATH": tree, "COLUMNS": "100"}
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def time_once(tree: str, args: tuple[str, ...]) -> float:
    """Wall time (s) of one ``python -m beadpath.cli ARGS`` with ``PYTHONPATH=tree``."""
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "beadpath.cli", *args], env=_env(tree), capture_output=True, check=False
    )
    return time.perf_counter() - t0


def time_bare() -> float:
    """Wall time (s) of one ``python -c pass`` (no source tree: the interpreter alone)."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], env=_env(""), check=True)
    return time.perf_counter() - t0


def time_import(tree: str) -> tuple[float, float]:
    """Wall time (s) of ``python -c "import beadpath"`` and the package's cumulative import
    time (s) as ``-X importtime`` reports it, in two fresh processes."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import beadpath"], env=_env(tree), check=True)
    wall = time.perf_counter() - t0
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", "import beadpath"],
        env=_env(tree),
        capture_output=True,
        text=True,
        check=True,
    )
    match = re.search(r"^import time:\s+\d+ \|\s+(\d+) \| beadpath$", proc.stderr, re.M)
    return wall, (int(match.group(1)) * 1e-6 if match else float("nan"))


def instructions(tree: str, argv: list[str]) -> int:
    """Instructions one ``python ARGV`` executes with ``PYTHONPATH=tree`` (cachegrind's
    ``I refs``), or -1 when valgrind is missing or says nothing."""
    cmd = ["valgrind", "--tool=cachegrind", "--cache-sim=no", "--cachegrind-out-file=/dev/null"]
    try:
        proc = subprocess.run([*cmd, sys.executable, *argv], env=_env(tree), capture_output=True, text=True)
    except FileNotFoundError:
        return -1
    match = re.search(r"I\s+refs:\s+([\d,]+)", proc.stderr)
    return int(match.group(1).replace(",", "")) if match else -1


def write_cases(directory: Path) -> list[tuple[str, Path]]:
    """The headline scenes as scene files in ``directory``: (label, path)."""
    from beadpath.cli import demo_scene

    out = []
    for arrangement, structure, count in CASES:
        scene, _seed = demo_scene(structure, arrangement, count)
        path = directory / f"{arrangement}-{structure}-{count}.yaml"
        scene.save(path)
        out.append((f"{arrangement} {structure} {count}", path))
    return out


def main(argv: list[str] | None = None) -> None:
    """Time every tree on every command, alternating; print median and minimum (ms)."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trees", nargs="+", metavar="NAME=DIR")
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--warmup", type=int, default=1, help="untimed rounds first")
    ap.add_argument("--planner", default="tangent", help="planner of the timed plan runs")
    ap.add_argument("--no-plan", action="store_true", help="time only import, --help and --version")
    ap.add_argument("--plot-cases", action="store_true", help="also plan the headline cases with plots")
    ap.add_argument("--instructions", action="store_true", help="also count instructions (valgrind)")
    a = ap.parse_args(argv)
    trees = [t.split("=", 1) for t in a.trees]
    work = Path(tempfile.mkdtemp(prefix="beadpath-startup-"))
    cases = [] if a.no_plan else write_cases(work)
    runs: list[tuple[str, tuple[str, ...]]] = [(" ".join(c), c) for c in COMMANDS]
    runs += [(f"plan {label}", ("plan", str(p), "--no-plot", "--planner", a.planner)) for label, p in cases]
    if a.plot_cases:
        runs += [(f"plan {label} + plots", ("plan", str(p), "--planner", a.planner)) for label, p in cases]
    if not a.no_plan:
        runs.append((f"plan {PLOT_CASE.stem}", ("plan", str(PLOT_CASE), "--no-plot", "--planner", a.planner)))
        runs.append((f"plan {PLOT_CASE.stem} + plots", ("plan", str(PLOT_CASE), "--planner", a.planner)))
    labels = [BARE, IMPORT, IMPORTTIME, *(r[0] for r in runs)]
    times: dict[tuple[str, str], list[float]] = {(n, lab): [] for n, _ in trees for lab in labels}
    load = [os.getloadavg()[0]]
    for k in range(a.warmup + a.rounds):
        if k == a.warmup:
            times = {key: [] for key in times}  # the warm-up rounds are not counted
        for name, _ in trees:
            times[(name, BARE)].append(time_bare())
        for name, tree in trees:
            wall, own = time_import(tree)
            times[(name, IMPORT)].append(wall)
            times[(name, IMPORTTIME)].append(own)
        for label, args in runs:
            for name, tree in trees:
                extra = ("-o", str(work / f"out-{name}")) if args[0] == "plan" else ()
                times[(name, label)].append(time_once(tree, (*args, *extra)))
    load.append(os.getloadavg()[0])
    print(f"load average (1 min) {load[0]:.2f} at the start, {load[1]:.2f} at the end")
    width = max(len(lab) for lab in labels)
    for label in labels:
        for name, _ in trees:
            ts = times[(name, label)]
            print(
                f"{name:>6} {label:<{width}} median {statistics.median(ts) * 1e3:7.1f} ms, "
                f"min {min(ts) * 1e3:7.1f} ms ({len(ts)} runs)"
            )
    if a.instructions:
        counted = [(BARE, ["-c", "pass"]), (IMPORT, ["-c", "import beadpath"])]
        for label, args in runs:
            extra = ["-o", str(work / "out-instructions")] if args[0] == "plan" else []
            counted.append((label, ["-m", "beadpath.cli", *args, *extra]))
        for label, argv in counted:
            for name, tree in trees:
                print(f"{name:>6} {label:<{width}} {instructions(tree, argv):>15,} instructions")


if __name__ == "__main__":
    main()
