"""Do two source trees write the same files? ``beadpath plan --no-plot --out`` on the
paper's four headline cases (the scenes :mod:`benchmarks.startup` times), the examples
``paper-*.yaml``, ``site-columns-and-walls.yaml`` and ``floor-plan.yaml`` (a print), once
per tree, then every written file compared byte for byte.

``python -m benchmarks.same_outputs old=/path/to/old/python new=python`` (``--planner
NAME`` plans every case with NAME instead of the scene's own planner; ``--keep DIR``
keeps the outputs there)

The measured times (``runtime_s``, ``setup_s``, ``smooth_s``: wall clock, different at
every run) are the one difference allowed: their numbers are replaced by ``<time>`` in
both files before they are compared; every other byte, the timing keys' place and
spelling included, must be the same. Exit 0 when every file of every case is the same in
every tree, 1 otherwise (the differing files are named).
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
#: The example scenes planned besides the headline cases.
EXAMPLE_CASES = (
    *sorted(EXAMPLES.glob("paper-*.yaml")),
    EXAMPLES / "site-columns-and-walls.yaml",
    EXAMPLES / "floor-plan.yaml",
)
#: A measured time in toolpath.json or metrics.json: the key, then its number.
TIME = re.compile(rb'("(?:runtime_s|setup_s|smooth_s)": )-?[0-9][0-9.e+-]*')


def masked(data: bytes) -> bytes:
    """``data`` with the numbers of its measured times replaced by ``<time>``."""
    return TIME.sub(rb"\1<time>", data)


def plan(tree: str, scene: Path, out: Path, planner: str | None) -> int:
    """Run ``beadpath plan SCENE --no-plot --out OUT`` with ``PYTHONPATH=tree``; its exit code."""
    env = {**os.environ, "PYTHONPATH": tree}
    args = [sys.executable, "-m", "beadpath.cli", "plan", str(scene), "--no-plot", "--out", str(out)]
    if planner:
        args += ["--planner", planner]
    return subprocess.run(args, env=env, capture_output=True, check=False).returncode


def compare(dirs: list[Path]) -> list[str]:
    """The files that differ between the first directory and another (or are missing)."""
    names = sorted({p.name for d in dirs for p in d.iterdir()})
    bad = []
    for name in names:
        first = dirs[0] / name
        for d in dirs[1:]:
            other = d / name
            if not (first.exists() and other.exists()) or masked(first.read_bytes()) != masked(
                other.read_bytes()
            ):
                bad.append(f"{first} != {other}")
    return bad


def main(argv: list[str] | None = None) -> int:
    """Plan every case with every tree, compare the outputs; print one line per case."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trees", nargs="+", metavar="NAME=DIR")
    ap.add_argument("--planner", default=None, help="plan every case with this planner")
    ap.add_argument("--keep", type=Path, default=None, help="write the outputs here (kept)")
    a = ap.parse_args(argv)
    trees = [t.split("=", 1) for t in a.trees]
    work = a.keep or Path(tempfile.mkdtemp(prefix="beadpath-same-"))
    from benchmarks.startup import write_cases

    cases = write_cases(work) + [(p.stem, p) for p in EXAMPLE_CASES]
    failed = 0
    for label, scene in cases:
        dirs, codes = [], []
        for name, tree in trees:
            out = work / "out" / label.replace(" ", "-") / name
            codes.append(plan(tree, scene, out, a.planner))
            dirs.append(out)
        bad = compare(dirs)
        if len(set(codes)) > 1:
            bad.append(f"exit codes {codes}")
        files = sorted(p.name for p in dirs[0].iterdir()) if dirs[0].exists() else []
        verdict = "same" if not bad else "DIFFERENT"
        print(f"{label:<32} exit {codes[0]}  {verdict}: {', '.join(files) or 'no files'}")
        for line in bad:
            print(f"    {line}")
        failed += bool(bad) or not files
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
