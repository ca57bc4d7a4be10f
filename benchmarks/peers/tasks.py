"""The benchmark's tasks: the same scenes for every tool.

- ``headline``: the paper's four headline cases (random open 256, random closed 64,
  periodic open 128, periodic closed 128) on the scene and seed ``beadpath demo`` uses
  (:func:`beadpath.cli.demo_scene`: the first seed whose vertices are all clear), 12 mm
  grid, the paper's RRT ``max_iter`` 500, anytime planners 0.5 s per leg.
- ``cells``: the random closed hexagon with 64 obstacles at grid cells of 12 mm (67^2),
  1 mm (800^2), 0.2 mm (4000^2) and 0.08 mm (10000^2).
- ``obstacles``: 64 ... 65536 random point obstacles at the *fixed density* of the paper's
  64-obstacle case (workspace side 800 * sqrt(N / 64) mm, clearance 20 mm), an open leg
  from (1/8, 1/8) to (7/8, 7/8) of the workspace, 12 mm grid; RRT-type iteration caps and
  PRM sample counts scaled with the area so the problem stays alike; time caps
  (``time_cap_s`` for in-process tools, a hard ``peer_cap_s`` for tools run as a separate
  program: :mod:`benchmarks.peers.runner`) so slow tools are reported "over cap".
- ``search_rate``: the 0.2 mm raster (4000^2) of the closed-hexagon scene as a raw
  occupancy: ``exhaust`` walls in the goal so every search settles the start's whole
  component (cells per second), ``trivial`` asks for a neighbour cell (the fixed cost of a
  query).
"""

from __future__ import annotations

import math

import beadpath as bp
import numpy as np
from beadpath.cli import demo_scene
from beadpath.generate import random_circles

from .common import Task, rasterize, world_to_cell

#: The paper's headline cases: (arrangement, structure, count).
HEADLINE_CASES: tuple[tuple[str, str, int], ...] = (
    ("random", "open", 256),
    ("random", "closed", 64),
    ("periodic", "open", 128),
    ("periodic", "closed", 128),
)

#: Cell sizes (mm) of the grid-size scaling, and the smoke subset's.
CELL_SIZES = (12.0, 1.0, 0.2, 0.08)
SMOKE_CELL_SIZES = (12.0, 6.0)

#: Obstacle counts of the obstacle scaling, and the smoke subset's.
OBSTACLE_COUNTS = (64, 256, 1024, 4096, 16384, 65536)
SMOKE_OBSTACLE_COUNTS = (4, 64)

#: Obstacle scaling: the time (s) over which an in-process tool is not run on larger
#: tasks, and the hard cap (s) of a tool run as a separate program.
TIME_CAP_S = 30.0
PEER_CAP_S = 120.0
#: The smoke run's hard cap (s).
SMOKE_PEER_CAP_S = 20.0
#: The smoke run gives extremitypathfinder only its smallest case (seconds, not minutes).
SMOKE_EPF_MAX_VERTICES = 64


def headline_tasks(smoke: bool = False) -> list[Task]:
    """The paper's four headline cases (two in the smoke subset)."""
    cases = HEADLINE_CASES[:2] if smoke else HEADLINE_CASES
    out = []
    for arrangement, structure, count in cases:
        scene, seed = demo_scene(structure, arrangement, count)
        out.append(
            Task(
                name=f"{arrangement} {structure} {count}",
                group="headline",
                scene=scene,
                grid_size=12.0,
                params={"max_iter": 500, "anytime_s": 0.02 if smoke else 0.5, "scene_seed": seed},
            )
        )
    return out


def cells_tasks(smoke: bool = False) -> list[Task]:
    """The random closed hexagon (64 obstacles) at every cell size."""
    scene, seed = demo_scene("closed", "random", 64)
    sizes = SMOKE_CELL_SIZES if smoke else CELL_SIZES
    return [
        Task(
            name=f"closed 64 @ {g:g} mm",
            group="cells",
            scene=scene,
            grid_size=g,
            params={"scene_seed": seed},
        )
        for g in sizes
    ]


def density_scene(count: int, seed: int) -> bp.Scene:
    """``count`` random point obstacles at the paper's 64-per-800^2 density, open leg."""
    side = 800.0 * math.sqrt(count / 64.0)
    circles = random_circles(count, side, side, seed)
    return bp.Scene.from_dict(
        {
            "name": f"density-{count}-seed{seed}",
            "workspace": {"width": side, "height": side},
            "bead_width": 20.0,
            "clearance": 20.0,
            "structure": {"kind": "open", "vertices": [[side / 8, side / 8], [side * 7 / 8, side * 7 / 8]]},
            "obstacles": {"circles": circles.tolist()},
            "meta": {"generator": {"arrangement": "random", "count": count, "seed": seed, "side": side}},
        }
    )


def obstacle_tasks(smoke: bool = False) -> list[Task]:
    """Obstacle-count scaling at fixed density (first seed from 1 with clear vertices)."""
    out = []
    for n in SMOKE_OBSTACLE_COUNTS if smoke else OBSTACLE_COUNTS:
        for seed in range(1, 1000):
            scene = density_scene(n, seed)
            if not scene.blocked_vertices():
                break
        scale = n / 64.0
        out.append(
            Task(
                name=f"{n} obstacles",
                group="obstacles",
                scene=scene,
                grid_size=12.0,
                params={
                    "max_iter": int(2000 * scale),
                    "time_cap_s": TIME_CAP_S,
                    "peer_cap_s": SMOKE_PEER_CAP_S if smoke else PEER_CAP_S,
                    **({"epf_max_vertices": SMOKE_EPF_MAX_VERTICES} if smoke else {}),
                    "scene_seed": seed,
                    "beadpath": {"prm": {"n_sample": int(500 * scale)}},
                },
            )
        )
    return out


def search_rate_tasks(smoke: bool = False) -> list[Task]:
    """Queries on the raw 4000^2 raster (134^2 in the smoke run): ``exhaust`` (the goal
    walled in: a one-sided search settles the start's whole component), ``far`` (the same
    two cells, reachable: opposite corners of the hexagon) and ``trivial`` (a neighbour)."""
    scene, seed = demo_scene("closed", "random", 64)
    g = 6.0 if smoke else 0.2
    occ = rasterize(scene, g)
    v = scene.structure.vertices
    s = world_to_cell((v[0][0], v[0][1]), g, occ.shape)
    goal = world_to_cell((v[3][0], v[3][1]), g, occ.shape)
    occ[s] = False
    walled = occ.copy()
    r, c = goal
    walled[max(0, r - 1) : r + 2, max(0, c - 1) : c + 2] = True
    walled[goal] = False
    free_nbr = (s[0], s[1] + 1) if not occ[s[0], s[1] + 1] else (s[0] + 1, s[1])
    base = {"scene_seed": seed, "grid_cells": f"{occ.shape[0]}x{occ.shape[1]}"}
    return [
        Task(
            name=f"exhaust {occ.shape[0]}^2",
            group="search_rate",
            scene=scene,
            grid_size=g,
            occupancy=walled,
            start_cell=s,
            goal_cell=goal,
            params={**base, "component": component_sizes(walled, s)},
        ),
        Task(
            name=f"far {occ.shape[0]}^2",
            group="search_rate",
            scene=scene,
            grid_size=g,
            occupancy=occ,
            start_cell=s,
            goal_cell=goal,
            params=base,
        ),
        Task(
            name=f"trivial {occ.shape[0]}^2",
            group="search_rate",
            scene=scene,
            grid_size=g,
            occupancy=occ,
            start_cell=s,
            goal_cell=free_nbr,
            params=base,
        ),
    ]


def component_sizes(occ: np.ndarray, start: tuple[int, int]) -> dict[str, int | None]:
    """Cells reachable from ``start``: 4-connected (no corner cutting allows exactly the
    4-connected component) and 8-connected (corner cutting). ``None`` without scipy."""
    try:
        from scipy import ndimage
    except ImportError:
        return {"nocut": None, "cut": None}
    free = ~occ
    out: dict[str, int | None] = {}
    for key, structure in (("nocut", None), ("cut", np.ones((3, 3), bool))):
        labels, _ = ndimage.label(free, structure=structure)
        out[key] = int(np.count_nonzero(labels == labels[start]))
    return out


def all_tasks(smoke: bool = False, groups: tuple[str, ...] | None = None) -> list[Task]:
    """Every task of the run (the smoke subset with ``smoke``), optionally by group."""
    builders = {
        "headline": headline_tasks,
        "cells": cells_tasks,
        "obstacles": obstacle_tasks,
        "search_rate": search_rate_tasks,
    }
    out: list[Task] = []
    for name, build in builders.items():
        if groups is None or name in groups:
            out.extend(build(smoke))
    return out
