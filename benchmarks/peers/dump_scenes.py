"""Write the headline tasks' scenes as plain-text files for the core's profiling example
(``crates/beadpath-core/examples/profile_planner.rs``), so a profile of the Rust core
alone sees exactly the scenes the peer benchmark plans:

    python -m benchmarks.peers.dump_scenes DIR
    cargo run --release -p beadpath-core --example profile_planner -- astar 1000 DIR/random_open_256.txt
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .tasks import headline_tasks


def main(argv: list[str] | None = None) -> None:
    """Write one ``<task name>.txt`` per headline task into the given folder."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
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


if __name__ == "__main__":
    main()
