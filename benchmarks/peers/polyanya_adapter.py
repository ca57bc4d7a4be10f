"""Polyanya (the ``polyanya`` Rust crate, MIT/Apache: optimal any-angle paths on a
navigation mesh) through the small program in ``benchmarks/peers/polyanya/``.

- Obstacles: every circle inflated by the clearance and replaced by its circumscribed
  16-gon or 64-gon (:mod:`benchmarks.peers.stand_ins`), built inside the program; the
  apothem gets a pad of a few ``f32`` units in the last place at the workspace's size
  (polyanya stores ``f32`` coordinates), so its paths keep the clearance in exact arithmetic.
- Mesh: ``Triangulation::from_outer_edges`` (the workspace rectangle) with the stand-ins
  as obstacles, ``as_navmesh`` (constrained Delaunay triangulation), one
  ``merge_polygons`` (the crate's recommendation before baking) and ``bake``. The mesh
  build is all of that; the query is ``Mesh::path`` on the kept mesh, the median of
  :data:`QUERY_REPS` runs per leg. End to end = build + one query per leg. The program's
  start-up and the JSON exchange are not counted.
- Checks: the path's length and clearance are measured by the runner (beadpath's exact
  environment) and again by shapely against the original circles
  (:mod:`benchmarks.peers.shapely_check`); the returned goal is polyanya's ``f32``
  rounding of it and is replaced by the exact goal (a move below one unit in the last place).
- Build: ``cargo build --release`` of the program on first use (its own lock file and
  target dir: ``benchmarks/peers/polyanya/target``, or ``$BEADPATH_POLYANYA_TARGET``) when
  cargo is on the PATH; with ``BEADPATH_PEERS_NO_BUILD=1`` an existing binary is used and
  none is built. Without a binary the adapter reports why and its tools are skipped.
- Cap: a run still going after the task's ``peer_cap_s`` is killed and reported "over cap".
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

import numpy as np

from .common import Outcome, Task, Tool
from .shapely_check import check_paths
from .stand_ins import SIDES
from .worker import run_json

NAME = "polyanya"

#: Queries per leg on the kept mesh (the median is the query time).
QUERY_REPS = 5

#: Default hard cap (s) of one run of the program.
CAP_S = 120.0

CRATE = Path(__file__).resolve().parent / "polyanya"


def _target() -> Path:
    return Path(os.environ.get("BEADPATH_POLYANYA_TARGET") or CRATE / "target")


def binary() -> Path:
    """Where the built program is."""
    return _target() / "release" / "polyanya-peer"


def crate_version() -> str:
    """The polyanya crate's version in the program's lock file."""
    lock = (CRATE / "Cargo.lock").read_text(encoding="utf-8") if (CRATE / "Cargo.lock").exists() else ""
    m = re.search(r'name = "polyanya"\nversion = "([^"]+)"', lock)
    return m.group(1) if m else "?"


def build() -> tuple[bool, str]:
    """``cargo build --release`` of the program (a no-op when it is up to date)."""
    cargo = shutil.which("cargo")
    if cargo is None:
        return False, "cargo not found"
    cmd = [cargo, "build", "--release", "-q", "--manifest-path", str(CRATE / "Cargo.toml")]
    cmd += ["--target-dir", str(_target())]
    if (CRATE / "Cargo.lock").exists():
        cmd.append("--locked")
    res = subprocess.run(cmd, capture_output=True, text=True, check=False, timeout=3600)
    if res.returncode != 0:
        return False, f"cargo build failed: {res.stderr.strip()[-300:]}"
    return True, "built"


def available() -> tuple[bool, str]:
    """Whether the program exists (built here first when cargo is there and building is
    allowed), and the crate's version."""
    if not os.environ.get("BEADPATH_PEERS_NO_BUILD"):
        ok, why = build()
        if not ok and not binary().exists():
            return False, why
    if not binary().exists():
        return False, "program not built (BEADPATH_PEERS_NO_BUILD is set)"
    return True, crate_version()


def payload(task: Task, sides: int) -> dict[str, Any]:
    """The program's input for ``task`` (circles only: the scenes of the peer run)."""
    if task.scene.obstacles.polygons:
        raise ValueError("polyanya peer: polygon obstacles are not part of the peer scenes")
    ws = task.scene.workspace
    return {
        "width": float(ws.width),
        "height": float(ws.height),
        "clearance": float(task.scene.effective_clearance),
        "sides": sides,
        "circles": task.scene.circles_array().tolist(),
        "legs": [[a[0], a[1], b[0], b[1]] for a, b in task.legs],
        "reps": QUERY_REPS,
        "merge": True,
    }


def _tool(sides: int) -> Tool:
    def run(task: Task) -> Outcome:
        cap = float(task.params.get("peer_cap_s", CAP_S))
        ans = run_json([str(binary())], payload(task, sides), cap)
        paths: list[np.ndarray | None] = []
        for (_a, b), leg in zip(task.legs, ans["legs"], strict=True):
            if not leg["found"]:
                paths.append(None)
                continue
            p = np.asarray(leg["path"], dtype=np.float64).reshape(-1, 2)
            p[-1] = b  # polyanya's f32 goal -> the exact goal
            paths.append(p)
        query = sum(leg["query_s"] for leg in ans["legs"])
        ws = task.scene.workspace
        shapely_facts = check_paths(
            task.scene.circles_array(),
            task.scene.effective_clearance,
            paths,
            tolerance=1e-6 * max(ws.width, ws.height),
        )
        info = {k: ans[k] for k in ("build_s", "triangulate_s", "merge_s", "bake_s", "vertices")}
        info.update(
            sides=sides,
            mesh_polygons=ans["mesh_polygons"],
            pad=ans["pad"],
            own_length=sum(leg["length"] or 0.0 for leg in ans["legs"]),
            shapely=shapely_facts,
        )
        return Outcome(paths=paths, e2e_s=ans["build_s"] + query, plan_s=query, info=info)

    return Tool(
        name=f"Polyanya {sides}-gon",
        family="exact",
        run=run,
        supports=lambda task: task.group in ("headline", "obstacles"),
        skip_reason=lambda task: "continuous planner: headline and obstacle-scaling tasks only",
        separate=True,
    )


def tools() -> list[Tool]:
    """Polyanya on the circumscribed 16-gons and 64-gons."""
    return [_tool(k) for k in SIDES]
