"""Grid planners at site scale: build, first query, warm query, page faults and memory per
cell on a 16 M-cell site and on a 4000 x 4000 raster, for one or more builds side by side.

``python -m benchmarks.grid_scale --rounds 3 --build base=/tmp/base/python --build new=python``

A build given as ``LABEL=PYTHONPATH@K`` runs its A* with ``K`` landmarks (``astar``'s
``landmarks`` parameter on the site, ``bp.GridMap(occ, landmarks=K)`` on the raster; see
``docs/planners.md``): their build is part of ``build`` and also reported alone
(``landmarks_ms``), ``first`` and ``warm`` are the queries on the kept fields.

Cases (``--case``, default all):

- ``site``: a 20 m x 20 m site at the paper's density (64 point obstacles per 800 x 800 mm,
  so 40,000 of them; clearance 20 mm) at 5 mm cells, 4000 x 4000 = 16 M nodes, planned on a
  ``bp.Site`` (the lattice kept between queries) for the open leg from 1/8 to 7/8 of the
  diagonal (a far query, 17 m; the first seed whose vertices are clear). ``build`` is the
  plan's ``setup_s`` (the lattice of the environment), ``first`` the first query's time in
  the core, ``warm`` the same query again on the kept lattice.
- ``raster``: the 0.2 mm raster of the peers' search-rate task (the random closed hexagon,
  4000 x 4000 cells, one byte per cell), as ``bp.GridMap`` (``build``), and the ``far``
  query between opposite hexagon corners (``first``, then ``warm``).

Each (build, case, planner) runs in a fresh process per round, the builds alternated within
a round (wall times on a shared machine move from process to process, so only builds run
in one loop are compared). A process reports its times, the minor page faults of each step
(``getrusage``: the operating system's first touch of fresh memory), and its resident set
after the build and after the first query (``/proc/self/statm``), per node of the grid.
The table gives medians over the rounds; ``--out FILE`` writes every round as JSON.
``--dump DIR`` writes the site for the Rust example alone (``cargo run --release -p
beadpath-core --example grid_site -- astar DIR/site_16M.txt 4``).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

CASES = ("site", "raster")
PLANNERS = ("astar", "dijkstra")
SITE_COUNT = 40_000
SITE_CELL = 5.0


def _rss() -> int:
    """Resident set of this process now, in bytes."""
    with open("/proc/self/statm", encoding="ascii") as fh:
        return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def _faults() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt


def site_scene() -> Any:
    """The 20 m site: the first seed from 1 whose vertices are clear."""
    from benchmarks.peers.tasks import density_scene

    scenes = (density_scene(SITE_COUNT, seed) for seed in range(1, 1000))
    return next(sc for sc in scenes if not sc.blocked_vertices())


def dump_site(directory: Path) -> Path:
    """Write the site as ``site_16M.txt`` in ``directory`` in the scene format of the Rust
    examples ``profile_planner`` and ``grid_site`` (an existing file is not overwritten)."""
    scene = site_scene()
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / "site_16M.txt"
    if path.exists():
        raise SystemExit(f"--dump: {path} exists (not overwritten)")
    w, h = scene.workspace.width, scene.workspace.height
    lines = [f"{w!r} {h!r} {scene.effective_clearance!r} 0 {scene.bead_width!r}"]
    lines += [f"v {x!r} {y!r}" for x, y in scene.structure.vertices]
    lines += [f"c {x!r} {y!r} {r!r}" for x, y, r in scene.obstacles.circles]
    lines.append(f"k grid_size {SITE_CELL!r}")
    path.write_text("\n".join(lines) + "\n")
    return path


def _site(planner: str, landmarks: int) -> dict[str, Any]:
    import beadpath as bp

    scene = site_scene()
    site = bp.Site(scene)
    extra = {"landmarks": landmarks} if landmarks and planner == "astar" else {}
    base, f0 = _rss(), _faults()
    first = site.plan(planner, grid_size=SITE_CELL, check_overlap=False, **extra)
    f1, rss1 = _faults(), _rss()
    warm = site.plan(planner, grid_size=SITE_CELL, check_overlap=False, **extra)
    f2 = _faults()
    legs = (first.legs[0], warm.legs[0])
    if any(leg.status != "exact" for leg in legs):
        raise SystemExit(f"site {planner}: {[leg.reason for leg in legs]}")
    if abs(legs[0].metrics["length"] - legs[1].metrics["length"]) > 1e-6:
        raise SystemExit(f"site {planner}: the warm query's length differs")
    side = scene.workspace.width
    nodes = round(side / SITE_CELL) ** 2
    return {
        "nodes": nodes,
        "build_ms": first.setup_s * 1e3,
        "first_ms": legs[0].runtime_s * 1e3,
        "warm_ms": legs[1].runtime_s * 1e3,
        "first_faults": f1 - f0,
        "warm_faults": f2 - f1,
        "bytes_per_node": (rss1 - base) / nodes,
        "length_mm": legs[0].metrics["length"],
        "expansions": legs[0].stats.get("expansions"),
    }


def _raster(planner: str, landmarks: int) -> dict[str, Any]:
    import beadpath as bp

    from benchmarks.peers.tasks import search_rate_tasks

    task = next(t for t in search_rate_tasks() if t.name.startswith("far"))
    occ = task.occupancy
    base, f0 = _rss(), _faults()
    t0 = time.perf_counter()
    grid = bp.GridMap(occ)
    t1 = time.perf_counter()
    lm_ms = 0.0
    if landmarks and planner == "astar":
        # the plain map's build, then the map with fields (its build less the plain one)
        plain_ms = (t1 - t0) * 1e3
        del grid
        base, f0 = _rss(), _faults()
        t0 = time.perf_counter()
        grid = bp.GridMap(occ, landmarks=landmarks)
        t1 = time.perf_counter()
        lm_ms = (t1 - t0) * 1e3 - plain_ms
    f1, rss1 = _faults(), _rss()
    first = grid.path(task.start_cell, task.goal_cell, planner=planner)
    t2 = time.perf_counter()
    f2, rss2 = _faults(), _rss()
    warm = grid.path(task.start_cell, task.goal_cell, planner=planner)
    t3 = time.perf_counter()
    f3 = _faults()
    if first.cells is None or abs(first.cost - warm.cost) > 1e-9 * first.cost:
        raise SystemExit(f"raster {planner}: no path or the warm query differs")
    nodes = occ.size
    return {
        "nodes": nodes,
        "build_ms": (t1 - t0) * 1e3,
        "first_ms": (t2 - t1) * 1e3,
        "warm_ms": (t3 - t2) * 1e3,
        "build_faults": f1 - f0,
        "first_faults": f2 - f1,
        "warm_faults": f3 - f2,
        "bytes_per_node": (rss2 - base) / nodes,
        "build_bytes_per_node": (rss1 - base) / nodes,
        "cost": first.cost,
        "expansions": first.expansions,
        "landmarks_ms": lm_ms,
    }


def _child(case: str, planner: str, landmarks: int) -> None:
    out = _site(planner, landmarks) if case == "site" else _raster(planner, landmarks)
    print("RESULT " + json.dumps(out))


def _run(pythonpath: str, case: str, planner: str, landmarks: int) -> dict[str, Any]:
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parent.parent)
    env["PYTHONPATH"] = os.pathsep.join([str(Path(pythonpath).resolve()), root])
    done = subprocess.run(
        [sys.executable, "-m", "benchmarks.grid_scale", "--child", case, planner, str(landmarks)],
        capture_output=True,
        text=True,
        env=env,
        cwd=root,
        check=False,
    )
    for line in done.stdout.splitlines():
        if line.startswith("RESULT "):
            return json.loads(line[len("RESULT ") :])
    raise SystemExit(f"{case} {planner} with PYTHONPATH={pythonpath}: exit {done.returncode}\n{done.stderr}")


def _table(rows: dict[tuple[str, str, str], list[dict[str, Any]]], labels: list[str]) -> str:
    keys = ("build_ms", "first_ms", "warm_ms", "expansions", "first_faults", "warm_faults", "bytes_per_node")
    head = "| case | planner | build | " + " | ".join(keys) + " |"
    lines = [head, "|" + "---|" * (3 + len(keys))]
    for (case, planner, label), runs in rows.items():
        med = {k: statistics.median(r[k] for r in runs) for k in keys}
        whole = ("faults", "expansions")
        cells = [f"{med[k]:,.0f}" if k.endswith(whole) else f"{med[k]:,.1f}" for k in keys]
        lines.append(f"| {case} | {planner} | {label} | " + " | ".join(cells) + " |")
        if label != labels[0] and (case, planner, labels[0]) in rows:
            ref = rows[(case, planner, labels[0])]
            ratio = []
            for k in keys[:3]:
                a, b = statistics.median(r[k] for r in ref), med[k]
                ratio.append(f"x{a / b:.2f}" if b > 0 else "-")
            blank = " |" * (len(keys) - len(ratio))
            head = f"| {case} | {planner} | {labels[0]} / {label} | "
            lines.append(head + " | ".join(ratio) + " |" + blank)
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    builds_help = "LABEL=PYTHONPATH[@K] (K landmarks for A*; default: this=python)"
    ap.add_argument("--build", action="append", default=[], help=builds_help)
    ap.add_argument("--case", action="append", choices=CASES, help="site or raster (default both)")
    ap.add_argument("--planner", action="append", choices=PLANNERS, help="astar or dijkstra (default both)")
    ap.add_argument("--rounds", type=int, default=3, help="rounds (default 3)")
    ap.add_argument("--out", type=Path, help="write every round as JSON here")
    ap.add_argument("--dump", type=Path, metavar="DIR", help="write the site for the Rust examples and stop")
    ap.add_argument("--child", nargs=3, metavar=("CASE", "PLANNER", "LANDMARKS"), help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.child:
        _child(a.child[0], a.child[1], int(a.child[2]))
        return 0
    if a.dump is not None:
        print(f"wrote {dump_site(a.dump)}")
        return 0
    if a.rounds < 1:
        ap.error(f"--rounds = {a.rounds}: must be at least 1")
    builds: list[tuple[str, str, int]] = []
    for spec in a.build or ["this=python"]:
        label, sep, rest = spec.partition("=")
        path, _, count = rest.rpartition("@") if "@" in rest else (rest, "", "0")
        if not sep or not label or not path or not count.isdigit() or int(count) > 16:
            ap.error(f"--build = {spec!r}: expected LABEL=PYTHONPATH or LABEL=PYTHONPATH@K, K 0 to 16")
        builds.append((label, path, int(count)))
    if a.out is not None and a.out.exists():
        ap.error(f"--out = {a.out}: exists (not overwritten)")
    rows: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for r in range(a.rounds):
        for case in a.case or CASES:
            for planner in a.planner or PLANNERS:
                for label, path, landmarks in builds:
                    rows.setdefault((case, planner, label), []).append(_run(path, case, planner, landmarks))
        print(f"round {r + 1}/{a.rounds} done", file=sys.stderr)
    print(_table(rows, [b[0] for b in builds]))
    if a.out is not None:
        a.out.write_text(json.dumps({" ".join(k): v for k, v in rows.items()}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
