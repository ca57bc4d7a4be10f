"""Issue 17's targets: queries on a prepared site, re-plans after an obstacle appears, and
the online print of the paper's hexagon.

Three tables:

1. **repeated leg queries on a prepared site** (``_core.Site``, the planner kept): random
   point obstacles at the paper's density (64 per 800 x 800 mm, clearance 20) on a square
   site of ``n`` obstacles, legs between random clear points 400 to 800 mm apart; the
   median time of a query once the site is prepared, as a structure's leg (``Site.plan``:
   the planner, its exact check, the metrics and the machine points) and as the
   planner's own query (``Site.query``: the path only, as Polyanya's query gives it)
   (target for ``tangent``: 0.05 ms at 256 obstacles, 3 ms at 4,096);
2. **a re-plan after one obstacle appears** on the leg's path 40 % along it, from the
   point 20 mm past the nozzle (the end of the look-ahead) to the goal: on the kept site
   (one repairing site for the whole run, the obstacles that appeared kept; the obstacle
   inserted in place; ``tangent``'s scene and the lists that have not seen it kept, the
   grid planners' lattice repaired and their D* Lite search towards the goal repaired)
   against planning from scratch (``_core.plan``, what ``bp.plan`` runs: environment,
   preparation, the planner's own search); and when the
   obstacle appears off the path, the simulator's exact check that the path ahead is
   still clear (no re-plan: for an optimal planner an obstacle added never shortens the
   path, so a clear path stays optimal) against the same scratch plan (target: x10 at
   1,024 obstacles and more);
3. **the sampling planners' kept trees and roadmap**: the same re-plan (an obstacle on
   the path 30 mm past the look-ahead's end) for ``rrt``, ``rrt_connect`` and ``prm`` on
   a site that keeps its searches (``repair=True``: the RRTs keep their trees, pruned by
   the change and re-rooted at the new start; prm its roadmap) against the same query on
   a site that keeps nothing (a fresh tree), both timed from the obstacle's insertion
   to the answer; every kept re-plan is checked clear by the core's exact check;
4. **the online hexagon** (``examples/online-hexagon.yaml`` with
   ``examples/online-events.yaml``: 32 known, 32 hidden, a bucket put down, an obstacle
   taken away): ``Simulator.run`` without the animation and without the offline plan,
   median of ``--rounds`` (target < 50 ms), per planner and strategy.

``python -m benchmarks.online [--rounds 5] [--queries 40]`` (a minute on a 2-core
machine). Wall times on a shared machine: figures, not thresholds.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path
from typing import Any

import beadpath as bp
import numpy as np
from beadpath import _core
from beadpath.online import Simulator, load_events
from beadpath.online.pieces import cut, end_of, pack
from beadpath.toolpath import element_from_row

ROOT = Path(__file__).resolve().parents[1]
DENSITY = 64 / 800.0**2
CLEARANCE = 20.0
BEAD = 20.0


def table(rows: list[list[Any]], head: list[str]) -> str:
    """A plain text table (markdown pipes)."""
    cells = [[str(c) for c in r] for r in [head, *rows]]
    widths = [max(len(r[i]) for r in cells) for i in range(len(head))]

    def line(r: list[str]) -> str:
        return "| " + " | ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) + " |"

    return "\n".join(
        [line(cells[0]), "|" + "|".join("-" * (w + 2) for w in widths) + "|"] + [line(r) for r in cells[1:]]
    )


def site_of(n: int, seed: int = 1) -> tuple[float, list[tuple[float, float, float]]]:
    """A square site of ``n`` random point obstacles at the paper's density."""
    side = math.sqrt(n / DENSITY)
    rng = np.random.default_rng(seed)
    return side, [(float(x), float(y), 0.0) for x, y in rng.uniform(0, side, (n, 2))]


def clear_pairs(side: float, circles: list, k: int, seed: int = 2) -> list[tuple[tuple, tuple]]:
    """``k`` pairs of clear points 400 to 800 mm apart."""
    env = _core.Environment(side, side, CLEARANCE, circles, [])
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < k:
        a = tuple(float(v) for v in rng.uniform(50, side - 50, 2))
        ang, d = rng.uniform(0, 2 * math.pi), rng.uniform(400, 800)
        b = (a[0] + d * math.cos(ang), a[1] + d * math.sin(ang))
        if 0 < b[0] < side and 0 < b[1] < side and env.point_clear(*a) and env.point_clear(*b):
            out.append((a, b))
    return out


def _plan(site: Any, a: tuple, b: tuple, planner: str) -> tuple:
    return site.plan([a, b], False, planner, {}, BEAD)


def queries(sizes: list[int], planners: list[str], k: int) -> str:
    rows = []
    for n in sizes:
        side, circles = site_of(n)
        pairs = clear_pairs(side, circles, k)
        for planner in planners:
            site = _core.Site(side, side, CLEARANCE, circles, [])
            t0 = time.perf_counter()
            _plan(site, *pairs[0], planner)
            first = time.perf_counter() - t0
            times, lean, exact = [], [], 0
            for a, b in pairs:
                t0 = time.perf_counter()
                raw = _plan(site, a, b, planner)
                times.append(time.perf_counter() - t0)
                exact += raw[0] == "exact"
                t0 = time.perf_counter()
                q = site.query(a, b, planner)
                lean.append(time.perf_counter() - t0)
                assert q[0] == raw[0]
            target = {256: "0.05", 4096: "3"}.get(n, "") if planner == "tangent" else ""
            rows.append(
                [
                    n,
                    planner,
                    f"{first * 1e3:.2f}",
                    f"{statistics.median(times) * 1e3:.3f}",
                    f"{statistics.median(lean) * 1e3:.3f}",
                    f"{max(times) * 1e3:.2f}",
                    f"{exact}/{len(pairs)}",
                    target,
                ]
            )
    head = [
        "obstacles",
        "planner",
        "first (prepare + query) ms",
        "leg as a structure, median ms",
        "planner's query, median ms",
        "structure max ms",
        "exact",
        "target ms",
    ]
    return table(rows, head)


def replans(sizes: list[int], planners: list[str], k: int) -> str:
    rows = []
    for n in sizes:
        side, circles = site_of(n)
        pairs = clear_pairs(side, circles, k, seed=3)
        for planner in planners:
            kept_t, scratch_t, check_t, ratio_ok = [], [], [], 0
            # one site for the whole run, as a print keeps it: the obstacles that appear
            # stay (a repairing site: the planners update what they keep)
            site = _core.Site(side, side, CLEARANCE, circles, [], repair=True)
            now = list(circles)
            for a, b in pairs:
                raw = _plan(site, a, b, planner)
                if raw[0] != "exact":
                    continue
                elements = [element_from_row(r) for r in raw[8][0][5]]
                pieces = [(e, 0) for e in elements]
                total = sum(e.length for e in elements)
                head, _ = cut(pieces, 0.4 * total)
                nozzle = end_of(head[-1][0])
                buf, rest = cut(pieces, 0.4 * total + 20.0)
                start = end_of(buf[-1][0])
                # on the path 30 mm past the look-ahead's end: the path ahead is blocked
                on, _ = cut(pieces, 0.4 * total + 50.0)
                x, y = end_of(on[-1][0])
                # an obstacle off the path: the exact check says the path ahead holds
                off = (nozzle[0] + 200.0, nozzle[1] + 200.0)
                t0 = time.perf_counter()
                site.add_circle(off[0], off[1], 2.0)
                clear = site.first_unclear(pack([e for e, _ in rest])) is None
                check_t.append(time.perf_counter() - t0)
                now.append((off[0], off[1], 2.0))
                if not clear:
                    check_t.pop()
                # kept site: insert, plan from the look-ahead's end
                t0 = time.perf_counter()
                site.add_circle(x, y, 5.0)
                blocked = site.first_unclear(pack([e for e, _ in rest])) is not None
                again = _plan(site, start, b, planner)
                kept_t.append(time.perf_counter() - t0)
                now.append((x, y, 5.0))
                # from scratch: the one-shot plan (bp.plan's: environment, preparation,
                # the planner's own search) with every obstacle
                t0 = time.perf_counter()
                scratch = _core.plan(side, side, CLEARANCE, BEAD, now, [], [start, b], False, planner, {})
                scratch_t.append(time.perf_counter() - t0)
                assert again[0] == scratch[0] and blocked
                ratio_ok += again[0] == scratch[0]
            if not kept_t:
                continue
            mk, ms = statistics.median(kept_t), statistics.median(scratch_t)
            mc = statistics.median(check_t) if check_t else float("nan")
            rows.append(
                [
                    n,
                    planner,
                    len(kept_t),
                    f"{mk * 1e3:.2f}",
                    f"{ms * 1e3:.2f}",
                    f"x{ms / mk:.2f}",
                    f"{mc * 1e3:.3f}",
                    f"x{ms / mc:.0f}",
                    "x10",
                ]
            )
    head = [
        "obstacles",
        "planner",
        "legs",
        "re-plan on the kept site ms",
        "from scratch ms",
        "gain (blocked)",
        "still-clear check ms",
        "gain (clear)",
        "target",
    ]
    return table(rows, head)


def tree_replans(sizes: list[int], planners: list[str], k: int) -> str:
    """Table 3 of the module docs."""
    rows = []
    for n in sizes:
        side, circles = site_of(n)
        pairs = clear_pairs(side, circles, k, seed=3)
        for planner in planners:
            times: dict[bool, list[float]] = {True: [], False: []}
            lengths: dict[bool, list[float]] = {True: [], False: []}
            iters: dict[bool, list[int]] = {True: [], False: []}
            exact = {True: 0, False: 0}
            tried = 0
            for a, b in pairs:
                sites = {k: _core.Site(side, side, CLEARANCE, circles, [], repair=k) for k in (True, False)}
                first = {keep: _plan(site, a, b, planner) for keep, site in sites.items()}
                if first[True][0] != "exact":
                    continue
                elements = [element_from_row(r) for r in first[True][8][0][5]]
                pieces = [(e, 0) for e in elements]
                total = sum(e.length for e in elements)
                buf, _ = cut(pieces, 0.4 * total + 20.0)
                start = end_of(buf[-1][0])
                on, _ = cut(pieces, 0.4 * total + 50.0)
                x, y = end_of(on[-1][0])
                tried += 1
                for keep, site in sites.items():
                    t0 = time.perf_counter()
                    site.add_circle(x, y, 5.0)
                    again = _plan(site, start, b, planner)
                    times[keep].append(time.perf_counter() - t0)
                    iters[keep].append(int(again[8][0][7]["iterations"]))
                    if again[0] == "exact":
                        exact[keep] += 1
                        rows_ = again[8][0][5]
                        assert site.first_unclear(np.asarray(rows_, dtype=np.float64)) is None
                        lengths[keep].append(sum(element_from_row(r).length for r in rows_))
            if not tried:
                continue
            mk, mf = statistics.median(times[True]), statistics.median(times[False])
            lk = statistics.median(lengths[True]) if lengths[True] else math.nan
            lf = statistics.median(lengths[False]) if lengths[False] else math.nan
            rows.append(
                [
                    n,
                    planner,
                    tried,
                    f"{mk * 1e3:.2f}",
                    f"{mf * 1e3:.2f}",
                    f"x{mf / mk:.2f}",
                    f"{exact[True]}/{tried}",
                    f"{exact[False]}/{tried}",
                    f"{lk:.0f} / {lf:.0f}",
                    f"{statistics.median(iters[True]):.0f} / {statistics.median(iters[False]):.0f}",
                ]
            )
    head = [
        "obstacles",
        "planner",
        "legs",
        "kept re-plan ms",
        "fresh tree ms",
        "gain",
        "exact kept",
        "exact fresh",
        "median length kept / fresh mm",
        "median iterations kept / fresh",
    ]
    return table(rows, head)


def hexagon(rounds: int) -> str:
    scene = bp.Scene.load(ROOT / "examples/online-hexagon.yaml")
    events = load_events(ROOT / "examples/online-events.yaml")
    rows = []
    for planner in ["tangent", "astar", "theta_star"]:
        for strategy in ["unclear", "always"]:
            times, sim = [], None
            for _ in range(rounds):
                sim = Simulator(scene, events, planner, strategy=strategy)
                t0 = time.perf_counter()
                sim.start()
                while not sim.done:
                    sim.step()
                times.append(time.perf_counter() - t0)
            assert sim is not None
            rows.append(
                [
                    planner,
                    strategy,
                    sim.outcome,
                    len(sim.changes),
                    sim.replans,
                    f"{sim.plan_s * 1e3:.1f}",
                    f"{statistics.median(times) * 1e3:.1f}",
                    "< 50",
                ]
            )
    head = [
        "planner",
        "strategy",
        "outcome",
        "changes",
        "re-plans",
        "planning ms",
        "run ms (median)",
        "target ms",
    ]
    return table(rows, head)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--queries", type=int, default=40)
    ap.add_argument("--sizes", type=int, nargs="+", default=[256, 1024, 4096])
    ap.add_argument("--planners", nargs="+", default=["tangent", "astar", "dijkstra"])
    ap.add_argument("--tree-sizes", type=int, nargs="+", default=[256, 1024])
    ap.add_argument("--tree-planners", nargs="+", default=["rrt", "rrt_connect", "prm"])
    ap.add_argument("--only-trees", action="store_true", help="only the sampling planners' table")
    a = ap.parse_args(argv)
    if a.only_trees:
        print(tree_replans(a.tree_sizes, a.tree_planners, max(5, a.queries // 4)))
        return
    print("## Repeated leg queries on a prepared site\n")
    print(queries(a.sizes, a.planners, a.queries))
    print("\n## A re-plan after one obstacle appears\n")
    print(replans([n for n in a.sizes if n >= 1024] or a.sizes, a.planners, max(5, a.queries // 4)))
    print("\n## Sampling planners: the kept tree or roadmap against a fresh one\n")
    print(tree_replans(a.tree_sizes, a.tree_planners, max(5, a.queries // 4)))
    print("\n## The online hexagon (64 obstacles, half hidden)\n")
    print(hexagon(a.rounds))


if __name__ == "__main__":
    main()
