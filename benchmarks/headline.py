"""Headline benchmark: every registered planner on the paper's four headline cases.

For each case (the ``beadpath demo`` scene and seed) and planner: the median over runs of
the time per leg (inside the core, ``runtime_s``), per structure (setup + legs, the core's
``runtime_s``), the environment/grid/roadmap build time (``setup_s``) and the wall time of
the ``bp.plan`` call from Python; printed as a rich table and written as JSON.

Run: ``python -m benchmarks.headline [--reps 20] [--out headline.json]``. The pure-Rust
counterpart is ``cargo bench -p beadpath-core --bench headline``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path
from typing import Any

import beadpath as bp
from beadpath.cli import demo_scene

#: (arrangement, structure, count) of the paper's headline cases.
CASES = (
    ("random", "open", 256),
    ("random", "closed", 64),
    ("periodic", "open", 128),
    ("periodic", "closed", 128),
)


def run(reps: int = 20, out: Path | None = None, planners: list[str] | None = None) -> dict[str, Any]:
    """Measure, optionally write JSON to ``out``, and return the data."""
    names = planners or [p.name for p in bp.planners()]
    data: dict[str, Any] = {"reps": reps, "beadpath": bp.__version__, "cases": {}}
    for arrangement, structure, count in CASES:
        scene, seed = demo_scene(structure, arrangement, count)
        case: dict[str, Any] = {"scene": scene.name, "scene_seed": seed, "planners": {}}
        for name in names:
            per_leg, structure_s, setup, wall = [], [], [], []
            status = ""
            for k in range(reps):
                t0 = time.perf_counter()
                r = bp.plan(scene, name, seed=k)
                wall.append(time.perf_counter() - t0)
                per_leg.extend(leg.runtime_s for leg in r.legs)
                structure_s.append(r.runtime_s)
                setup.append(r.setup_s)
                status = r.status
            case["planners"][name] = {
                "status": status,
                "legs": len(r.legs),
                "leg_s": statistics.median(per_leg),
                "structure_s": statistics.median(structure_s),
                "setup_s": statistics.median(setup),
                "wall_s": statistics.median(wall),
            }
        data["cases"][f"{arrangement} {structure} {count}"] = case
    if out is not None:
        Path(out).write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    return data


def print_table(data: dict[str, Any]) -> None:
    """The results as a rich table (ms)."""
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"headline cases, median of {data['reps']} runs (ms; core times unless 'wall')")
    for col in ("case", "planner", "status", "per leg", "setup", "structure", "wall (bp.plan)"):
        t.add_column(col, justify="left" if col in ("case", "planner", "status") else "right")
    for case, c in data["cases"].items():
        for name, p in c["planners"].items():
            t.add_row(
                case,
                name,
                p["status"],
                f"{p['leg_s'] * 1e3:.4f}",
                f"{p['setup_s'] * 1e3:.4f}",
                f"{p['structure_s'] * 1e3:.4f}",
                f"{p['wall_s'] * 1e3:.3f}",
            )
    Console(width=140).print(t)


def main() -> None:
    """Command line: run, print, write."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=20)
    ap.add_argument("--out", type=Path)
    ap.add_argument("--planner", action="append", help="only these planners")
    a = ap.parse_args()
    data = run(a.reps, a.out, a.planner)
    print_table(data)


if __name__ == "__main__":
    main()
