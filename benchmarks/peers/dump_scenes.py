"""Write the headline tasks' scenes as plain-text files for the core's profiling example
(``crates/beadpath-core/examples/profile_planner.rs``), and the search-rate rasters as raw
bytes for ``grid_rate``, so a profile of the Rust core alone sees exactly the scenes and
queries the peer benchmark runs:

    python -m benchmarks.peers.dump_scenes DIR [--rasters]
    cargo run --release -p beadpath-core --example profile_planner -- astar 1000 DIR/random_open_256.txt
    cargo run --release -p beadpath-core --example grid_rate -- astar file DIR/far_4000^2 5

With ``--rasters``, each search-rate task gets ``<name>.bin`` (one byte per cell, row-major,
1 = blocked) and ``<name>.txt`` (``rows cols start_row start_col goal_row goal_col``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from .tasks import headline_tasks, search_rate_tasks


def main(argv: list[str] | None = None) -> None:
    """Write one ``<task name>.txt`` per headline task into the given folder."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--rasters", action="store_true", help="also write the 4000^2 search-rate rasters")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for task in headline_tasks():
        s = task.scene
        lines = [
            f"{s.workspace.width!r} {s.workspace.height!r} {s.effective_clearance!r} "
            f"{int(s.structure.closed)} {s.bead_width!r}"
        ]
        lines += [f"v {x!r} {y!r}" for x, y in s.structure.vertices]
        lines += [f"c {x!r} {y!r} {r!r}" for x, y, r in s.obstacles.circles]
        lines.append(f"k grid_size {task.grid_size!r}")
        if s.obstacles.polygons:
            raise SystemExit(f"{task.name}: polygons are not written by this tool")
        path = args.out / (task.name.replace(" ", "_") + ".txt")
        path.write_text("\n".join(lines) + "\n")
        print(path)
    if args.rasters:
        for task in search_rate_tasks():
            occ = np.ascontiguousarray(task.occupancy, dtype=np.uint8)
            stem = args.out / task.name.replace(" ", "_")
            occ.tofile(stem.with_suffix(".bin"))
            (sr, sc), (gr, gc) = task.start_cell, task.goal_cell
            stem.with_suffix(".txt").write_text(f"{occ.shape[0]} {occ.shape[1]} {sr} {sc} {gr} {gc}\n")
            print(stem.with_suffix(".bin"))


if __name__ == "__main__":
    main()
