"""Shared pieces of the peer benchmark: tasks, outcomes, rasterising, measuring paths.

Every tool gets the same :class:`Task` (the same scene: obstacles, clearance, start and goal
vertices, and for grid tools the same cell size). A tool's adapter turns the task into the
tool's own input the way that tool's user has to (for example a numpy raster for
pyastar2d), runs it, and returns an :class:`Outcome` with one world-space polyline per leg.
The measurements that decide correctness (path length, minimum clearance) are computed here,
from the returned polylines and the scene's exact environment, independently of the tool.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import beadpath as bp
import numpy as np

#: Slack (mm) below the clearance that still counts as "keeps the full clearance":
#: floating-point noise only.
CLEARANCE_EPS = 1e-6


@dataclass
class Task:
    """One planning task given identically to every tool.

    ``group`` is ``headline`` (the paper's four cases), ``obstacles`` (obstacle-count
    scaling), ``cells`` (grid-size scaling) or ``search_rate`` (exhaustive grid search on a
    raw occupancy). ``grid_size`` (mm) is the cell side grid tools use. ``params`` holds
    per-group knobs (iteration caps, time budgets) that the adapters read.
    """

    name: str
    group: str
    scene: bp.Scene
    grid_size: float = 12.0
    seed: int = 0
    params: dict[str, Any] = field(default_factory=dict)
    occupancy: np.ndarray | None = None
    start_cell: tuple[int, int] | None = None
    goal_cell: tuple[int, int] | None = None

    @property
    def legs(self) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """Consecutive vertex pairs of the structure (closed: last back to first)."""
        v = [(float(x), float(y)) for x, y in self.scene.structure.vertices]
        pairs = list(itertools.pairwise(v))
        if self.scene.structure.closed:
            pairs.append((v[-1], v[0]))
        return pairs

    @property
    def grid_shape(self) -> tuple[int, int]:
        """(rows, cols) of the raster at ``grid_size``: ceil(height / g) x ceil(width / g)."""
        g = self.grid_size
        ws = self.scene.workspace
        return (math.ceil(ws.height / g - 1e-9), math.ceil(ws.width / g - 1e-9))

    @property
    def cells(self) -> int:
        """Number of grid cells at ``grid_size`` (or of the raw occupancy)."""
        if self.occupancy is not None:
            return int(self.occupancy.size)
        r, c = self.grid_shape
        return r * c

    @property
    def obstacles(self) -> int:
        """Number of obstacles in the scene."""
        return len(self.scene.obstacles.circles) + len(self.scene.obstacles.polygons)

    def describe(self) -> dict[str, Any]:
        """The task as plain JSON (no obstacle list: the scene is reproducible from its meta)."""
        return {
            "name": self.name,
            "group": self.group,
            "scene": self.scene.name,
            "scene_meta": self.scene.meta,
            "workspace": [self.scene.workspace.width, self.scene.workspace.height],
            "clearance": self.scene.effective_clearance,
            "obstacles": self.obstacles,
            "legs": len(self.legs),
            "grid_size": self.grid_size,
            "cells": self.cells,
            "params": self.params,
        }


@dataclass
class Outcome:
    """What one run of one tool on one task produced.

    ``paths``: one (k, 2) world polyline per leg from its start vertex to its goal vertex,
    or ``None`` where the tool found none. ``e2e_s``: scene to paths, including the input
    the tool needs (raster, graph, validity checker). ``plan_s``: the planning calls alone.
    ``costs``: per-leg path cost in the tool's own grid units (grid tools only), for the
    cross-check. ``info``: anything else worth keeping (iterations, expansions, notes).
    ``elements``: per leg the exact geometry (beadpath's line/arc dicts) where the tool
    returns arcs, so that clearance and length are measured on the arcs, not on chords of
    their discretisation.
    """

    paths: list[np.ndarray | None]
    e2e_s: float
    plan_s: float
    costs: list[float] | None = None
    info: dict[str, Any] = field(default_factory=dict)
    elements: list[list[dict[str, Any]] | None] | None = None


@dataclass
class Tool:
    """A runnable tool variant: ``run(task) -> Outcome``.

    ``rules`` names the optimisation problem a grid tool solves exactly (``octile-nocut``,
    ``octile-cut``, ``chebyshev-cut``) so that tools with the same rules are cross-checked;
    ``None`` for tools that are not exact grid searches. ``supports(task)`` says whether the
    tool is run on a task at all, and ``skip_reason(task)`` why not. ``separate`` marks a
    tool run as a separate program under the task's hard ``peer_cap_s`` (in-process tools
    answer to ``time_cap_s``).
    """

    name: str
    family: str
    run: Callable[[Task], Outcome]
    supports: Callable[[Task], bool]
    rules: str | None = None
    skip_reason: Callable[[Task], str] = lambda task: "not applicable"
    separate: bool = False


def timer() -> float:
    """The benchmark's clock (``time.perf_counter``)."""
    return time.perf_counter()


# --------------------------------------------------------------------------- rasterising


def rasterize(scene: bp.Scene, grid_size: float) -> np.ndarray:
    """The occupancy a numpy user builds: True where a cell centre lies closer than the
    clearance to an obstacle (circle: distance to centre - radius < clearance).

    Cell (r, c) has its centre at ((c + 0.5) g, (r + 0.5) g); row 0 is y = 0. Each obstacle
    stamps a disc into its bounding window (cost ~ obstacles x footprint, no
    cells x obstacles array). Polygons are not used by the paper's scenes and are rejected.
    """
    if scene.obstacles.polygons:
        raise ValueError("rasterize: polygon obstacles are not supported by the peer raster")
    g = float(grid_size)
    rows = math.ceil(scene.workspace.height / g - 1e-9)
    cols = math.ceil(scene.workspace.width / g - 1e-9)
    occ = np.zeros((rows, cols), dtype=bool)
    circles = scene.circles_array()
    if len(circles) == 0:
        return occ
    c = scene.effective_clearance
    xs = (np.arange(cols) + 0.5) * g
    ys = (np.arange(rows) + 0.5) * g
    for x, y, r in circles:
        reach = r + c
        c0 = max(0, math.floor((x - reach) / g - 0.5))
        c1 = min(cols, math.ceil((x + reach) / g + 0.5))
        r0 = max(0, math.floor((y - reach) / g - 0.5))
        r1 = min(rows, math.ceil((y + reach) / g + 0.5))
        if c0 >= c1 or r0 >= r1:
            continue
        dx = xs[c0:c1] - x
        dy = ys[r0:r1] - y
        occ[r0:r1, c0:c1] |= (dy[:, None] ** 2 + dx[None, :] ** 2) < reach * reach
    return occ


def world_to_cell(p: tuple[float, float], grid_size: float, shape: tuple[int, int]) -> tuple[int, int]:
    """The (row, col) of the cell that holds world point ``p`` (clamped to the grid)."""
    r = min(shape[0] - 1, max(0, int(p[1] // grid_size)))
    c = min(shape[1] - 1, max(0, int(p[0] // grid_size)))
    return r, c


def cells_to_world(
    cells: np.ndarray, grid_size: float, start: tuple[float, float], goal: tuple[float, float]
) -> np.ndarray:
    """World polyline: the start vertex, the cell centres, the goal vertex (how a grid
    tool's user turns a cell path back into a toolpath with the given endpoints)."""
    cells = np.asarray(cells, dtype=np.float64).reshape(-1, 2)
    centres = np.column_stack(((cells[:, 1] + 0.5) * grid_size, (cells[:, 0] + 0.5) * grid_size))
    return np.vstack(([start], centres, [goal]))


def octile_cost(cells: np.ndarray) -> float:
    """Cost of a cell path with straight steps 1 and diagonal steps sqrt 2 (in cells)."""
    cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    if len(cells) < 2:
        return 0.0
    d = np.abs(np.diff(cells, axis=0))
    diag = int(np.count_nonzero((d[:, 0] == 1) & (d[:, 1] == 1)))
    return float(len(d) - diag) + diag * math.sqrt(2.0)


def corner_cuts(cells: np.ndarray, occ: np.ndarray) -> int:
    """Diagonal steps of a cell path that pass between two cells of which one is blocked
    (what "no corner cutting" forbids)."""
    cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    n = 0
    for (r0, c0), (r1, c1) in itertools.pairwise(cells):
        if r0 != r1 and c0 != c1 and (occ[r0, c1] or occ[r1, c0]):
            n += 1
    return n


# --------------------------------------------------------------------------- measuring


def polyline_length(points: np.ndarray) -> float:
    """Euclidean length of a polyline."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    return float(np.hypot(*np.diff(p, axis=0).T).sum()) if len(p) > 1 else 0.0


def min_clearance(env: Any, points: np.ndarray) -> float:
    """Least distance from the polyline to any obstacle, by the scene's exact environment
    (``segment_distance`` over every segment): independent of the tool that made it."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(p) == 1:
        return float(env.point_distance(p[0, 0], p[0, 1]))
    best = math.inf
    for (x0, y0), (x1, y1) in itertools.pairwise(p):
        best = min(best, float(env.segment_distance(x0, y0, x1, y1)))
    return best


def element_facts(env: Any, elements: list[dict[str, Any]]) -> tuple[float, float]:
    """(length, minimum clearance) of exact line/arc elements (angles in degrees, as in
    toolpath.json), by ``segment_distance`` and ``arc_distance``."""
    length = 0.0
    best = math.inf
    for e in elements:
        if e["type"] == "line":
            (x0, y0), (x1, y1) = e["start"], e["end"]
            length += math.hypot(x1 - x0, y1 - y0)
            best = min(best, float(env.segment_distance(x0, y0, x1, y1)))
        else:
            start = math.radians(e["start_angle"])
            sweep = math.radians(e["end_angle"] - e["start_angle"])
            length += float(e["radius"]) * abs(sweep)
            best = min(
                best, float(env.arc_distance(e["center"][0], e["center"][1], e["radius"], start, sweep))
            )
    return length, best


def inside_workspace(scene: bp.Scene, points: np.ndarray) -> bool:
    """True when every vertex (hence every segment) lies in the workspace rectangle."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    ws = scene.workspace
    return bool(np.all((p[:, 0] >= 0) & (p[:, 0] <= ws.width) & (p[:, 1] >= 0) & (p[:, 1] <= ws.height)))


def measure_paths(
    task: Task, paths: list[np.ndarray | None], elements: list[list[dict[str, Any]] | None] | None = None
) -> dict[str, Any]:
    """Per-structure path facts: success (every leg has a path with the right endpoints),
    total length, minimum clearance, whether the full clearance is kept, legs solved.
    With ``elements`` (exact lines and arcs per leg) length and clearance come from them."""
    env = task.scene.environment()
    c = task.scene.effective_clearance
    lengths, clears = [], []
    solved = 0
    endpoints_ok = True
    inside = True
    for k, ((a, b), path) in enumerate(zip(task.legs, paths, strict=True)):
        if path is None or len(path) == 0:
            continue
        solved += 1
        p = np.asarray(path, dtype=np.float64).reshape(-1, 2)
        endpoints_ok &= bool(np.allclose(p[0], a, atol=1e-6) and np.allclose(p[-1], b, atol=1e-6))
        inside &= inside_workspace(task.scene, p)
        elems = elements[k] if elements is not None else None
        if elems:
            length, clear = element_facts(env, elems)
        else:
            length, clear = polyline_length(p), min_clearance(env, p)
        lengths.append(length)
        clears.append(clear)
    success = solved == len(task.legs)
    min_clear = min(clears) if clears else None
    return {
        "success": success,
        "legs_solved": solved,
        "legs": len(task.legs),
        "length": sum(lengths) if success else None,
        "leg_lengths": lengths,
        "min_clearance": min_clear,
        "keeps_clearance": bool(min_clear is not None and min_clear >= c - CLEARANCE_EPS),
        "clearance_deficit": None if min_clear is None else max(0.0, c - min_clear),
        "endpoints_ok": endpoints_ok,
        "inside_workspace": inside,
    }


def free_memory_bytes() -> int:
    """MemAvailable from /proc/meminfo (bytes); a large number where it cannot be read."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 1 << 40
