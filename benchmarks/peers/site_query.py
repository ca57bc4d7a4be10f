"""``tangent``'s query on a prepared site: the counterpart of Polyanya's query on its kept
mesh (:mod:`benchmarks.peers.polyanya_adapter`).

A prepared site is the core's ``Site`` (``crates/beadpath-core/src/site.rs``, behind
:class:`beadpath.Site`) made from the task's scene, with ``tangent`` prepared on it
(``Site.prepare``: its scene of wrap discs and their bucket grid) before any leg is asked;
the tangent lists are built on demand by the queries and kept. The query is the planner's
own (``Site.query``: the vertex checks, the search, the exact check of its path), the
path only, as Polyanya's ``Mesh::path`` returns a path. Per run of the tool:

- ``build_s``: making the site and preparing ``tangent`` on it (outside the query times,
  like Polyanya's mesh build);
- ``first_query_s`` (the tool's planning time): each leg queried once, in order, on the
  freshly prepared site;
- ``again_s``: each leg queried again :data:`~benchmarks.peers.polyanya_adapter.QUERY_REPS`
  more times on the same site (the count Polyanya's query uses; the median per leg,
  summed over the legs): what a kept site answers for a leg it has seen;
- ``warmed_s``: on a second site, prepared the same way, :data:`WARM_LEGS` other legs
  first (between seeded random clear points of the workspace's inner three quarters),
  then the task's legs once each (timed): a site that has served other legs before;
- ``graph_first_s``: on a third site, prepared the same way and then with ``tangent``'s
  whole graph built (``Site.prepare_graph``: every wrap disc's two tangent lists complete,
  the counterpart of Polyanya's kept mesh; ``graph_build_s`` the seconds and
  ``graph_bytes`` the bytes it took, budget :data:`GRAPH_MAX_BYTES`), each leg queried
  once; ``graph_same`` says whether every leg had the first query's status and length,
  bit for bit. Past the budget ``graph_refused`` holds the error instead.

End to end = build + first queries. The paths are those of the first queries; the
runner measures them on the scene's exact environment (lines and arcs) like every tool's.
"""

from __future__ import annotations

import math
import statistics

import numpy as np
from beadpath import _core
from beadpath.errors import ResourceLimitError
from beadpath.toolpath import Elements

from .common import Outcome, Task, timer
from .polyanya_adapter import QUERY_REPS

#: The planner measured on the prepared site.
PLANNER = "tangent"

#: The tool's name in the results (the report and the plot look it up).
TOOL_NAME = "beadpath tangent site"

#: Other legs a site serves before the warmed query.
WARM_LEGS = 3

#: Seed of the warm legs' end points.
WARM_SEED = 7

#: Most bytes the built graph may take (4 GiB: the 65,536-obstacle site fits).
GRAPH_MAX_BYTES = 4 << 30

#: Least distance (mm) beyond the clearance of a warm leg's end point from every obstacle.
WARM_MARGIN = 1.0


def prepared_site(task: Task) -> tuple[_core.Site, float]:
    """The site of ``task``'s scene with ``tangent`` prepared on it, and the seconds that
    took (circles and polygons)."""
    scene = task.scene
    ws = scene.workspace
    t0 = timer()
    site = _core.Site(
        ws.width,
        ws.height,
        scene.effective_clearance,
        scene.circles_array(),
        [np.asarray(p, dtype=np.float64) for p in scene.obstacles.polygons],
    )
    site.prepare(PLANNER)
    return site, timer() - t0


def warm_legs(
    task: Task, count: int = WARM_LEGS, seed: int = WARM_SEED
) -> list[tuple[tuple[float, float], ...]]:
    """``count`` legs between seeded random points of the workspace's inner three quarters,
    each end clear of every obstacle by the clearance and :data:`WARM_MARGIN`, the two
    ends at least half the task's first leg apart."""
    scene = task.scene
    ws = scene.workspace
    env = scene.environment()
    need = scene.effective_clearance + WARM_MARGIN
    (a, b) = task.legs[0]
    least = 0.5 * math.dist(a, b)
    rng = np.random.default_rng(seed)

    def clear_point() -> tuple[float, float]:
        for _ in range(10_000):
            x, y = rng.uniform(0.125, 0.875, 2) * (ws.width, ws.height)
            if float(env.point_distance(x, y)) >= need:
                return (float(x), float(y))
        raise RuntimeError(f"site query: no clear warm-leg point in 10,000 draws on {task.name}")

    out: list[tuple[tuple[float, float], ...]] = []
    while len(out) < count:
        p, q = clear_point(), clear_point()
        if math.dist(p, q) >= least:
            out.append((p, q))
    return out


def _polyline(elements: Elements) -> np.ndarray:
    """The path's points: each line's ends, each arc at most 5 degrees a chord."""
    geo = elements.geometry()
    pts = [geo[0].point(0.0)]
    for e in geo:
        sweep = abs(getattr(e, "sweep", 0.0))
        n = max(1, math.ceil(math.degrees(sweep) / 5.0))
        pts += [e.point(k / n) for k in range(1, n + 1)]
    return np.asarray(pts, dtype=np.float64)


def _graph_queries(task: Task, first: list[tuple[str, float]]) -> dict:
    """The legs' first queries on a site whose whole graph is built (module docs), against
    the ``first`` queries' statuses and lengths."""
    site, build_s = prepared_site(task)
    t0 = timer()
    try:
        built = site.prepare_graph(PLANNER, max_bytes=GRAPH_MAX_BYTES)
    except ResourceLimitError as e:
        return {"graph_refused": str(e)}
    graph_build_s = timer() - t0
    graph_s = 0.0
    same = True
    for (a, b), (status0, length0) in zip(task.legs, first, strict=True):
        t0 = timer()
        status, _reason, _rows, length = site.query(a, b, PLANNER)
        graph_s += timer() - t0
        same &= status == status0 and float(length).hex() == float(length0).hex()
    return {
        "graph_build_s": build_s + graph_build_s,
        "graph_bytes": built["bytes"],
        "graph_lists": built["lists"],
        "graph_tangents": built["tangents"],
        "graph_first_s": graph_s,
        "graph_same": same,
    }


def run(task: Task) -> Outcome:
    """One run: the first, repeated and warmed queries of every leg (module docs)."""
    site, build_s = prepared_site(task)
    paths: list[np.ndarray | None] = []
    elements: list[list[dict] | None] = []
    first_s = 0.0
    statuses = []
    lengths: list[float] = []
    for a, b in task.legs:
        t0 = timer()
        status, _reason, rows, length = site.query(a, b, PLANNER)
        first_s += timer() - t0
        statuses.append(status)
        lengths.append(length)
        if status == "exact":
            els = Elements(rows)
            paths.append(_polyline(els))
            elements.append(list(els))
        else:
            paths.append(None)
            elements.append(None)
    again_s = 0.0
    for a, b in task.legs:
        times = []
        for _ in range(QUERY_REPS):
            t0 = timer()
            site.query(a, b, PLANNER)
            times.append(timer() - t0)
        again_s += statistics.median(times)
    del site
    warm, _ = prepared_site(task)
    for p, q in warm_legs(task):
        warm.query(p, q, PLANNER)
    warmed_s = 0.0
    for a, b in task.legs:
        t0 = timer()
        warm.query(a, b, PLANNER)
        warmed_s += timer() - t0
    del warm
    graph = _graph_queries(task, [(st, ln) for st, ln in zip(statuses, lengths, strict=True)])
    return Outcome(
        paths=paths,
        e2e_s=build_s + first_s,
        plan_s=first_s,
        elements=elements,
        info={
            "build_s": build_s,
            "first_query_s": first_s,
            "again_s": again_s,
            "again_reps": QUERY_REPS,
            "warmed_s": warmed_s,
            "warm_legs": WARM_LEGS,
            "statuses": statuses,
            **graph,
        },
    )
