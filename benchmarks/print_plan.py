"""Issue 16's targets: a floor plan of 40 walls (about 200 legs), 500 obstacles, 30 layers.

Three tables:

1. **the floor plan** (:func:`beadpath.generate.floor_plan`, seed 0): ``bp.plan_print``
   with ``tangent`` (plan + order + travels; median wall time of ``--rounds`` runs) with
   lifts ``always`` (travels among the obstacles only), then G-code export
   (``beadpath.export.render``), against the target of 1 s for all three, and its travel
   planning per layer (target < 10 ms: the print's ``meta`` timing when it has one, else
   an upper bound, the print's time less its stroke legs' per layer); then the travels
   kept on the layer around the wet beads (lift ``when_needed``, the default) on a plan
   of ``--travel-walls`` walls, 100 obstacles and 3 layers, and with ``--full-layers N``
   on the target plan's first ``N`` layers (minutes today);
2. **the independent check** (``tests/print_check.py``) of each print planned above: the
   problems it finds (beads, shifts, travels, order) and the order's travel against
   nearest neighbour;
3. **crossings** on the demo cases (the four headline scenes of ``beadpath demo``) with
   ``prm`` and ``rrt_connect``, bead avoidance off and on: the legs the core fails as
   ``self_crossing`` and the overlaps the independent check finds in the exact legs (both
   readings of the joint zone), then the same two planners on a smaller floor plan with
   ``plan_print`` (beads of a layer always avoided).

``python -m benchmarks.print_plan [--rounds 3] [--walls 40] [--obstacles 500] [--layers 30]``
(about a minute on a 2-core machine; ``--full-layers 30`` adds 10 to 15 s). Timings are
wall times on a shared machine: figures, not thresholds.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import beadpath as bp
from beadpath.generate import floor_plan, junctions

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT / "tests") not in sys.path:
    sys.path.insert(0, str(ROOT / "tests"))

from print_check import Print, check_print, order_lengths, plan_overlaps  # noqa: E402

#: (arrangement, structure, count) of the headline (demo) cases.
DEMO_CASES = (
    ("random", "open", 256),
    ("random", "closed", 64),
    ("periodic", "open", 128),
    ("periodic", "closed", 128),
)


def table(rows: list[list[Any]], head: list[str]) -> str:
    """A plain text table (markdown pipes)."""
    cells = [[str(c) for c in r] for r in [head, *rows]]
    widths = [max(len(r[i]) for r in cells) for i in range(len(head))]
    line = lambda r: "| " + " | ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) + " |"  # noqa: E731
    return "\n".join(
        [line(cells[0]), "|" + "|".join("-" * (w + 2) for w in widths) + "|", *map(line, cells[1:])]
    )


def _ms(s: float) -> str:
    return f"{1e3 * s:.1f}"


def scene_of(
    walls: int, obstacles: int, layers: int, seed: int = 0, lift: str = "when_needed"
) -> tuple[bp.Scene, dict[str, Any]]:
    """The benchmark's floor plan: ``walls`` walls and six rooms (about 5 legs a wall)."""
    data = floor_plan(
        seed,
        walls=walls,
        obstacles=obstacles,
        layers=layers,
        rooms=6 if walls >= 20 else 1,
        partial=0.5,
        print_options={"travel": {"lift": lift}},
    )
    return bp.Scene.from_dict(data), data


def _export(res: Any) -> tuple[float, str]:
    try:
        from beadpath.export import load_settings, render
    except ImportError as exc:
        return float("nan"), f"no export ({exc})"
    t0 = time.perf_counter()
    try:
        files = render(res, "gcode", load_settings("generic-marlin"))
    except Exception as exc:  # a figure, not a test: say why
        return time.perf_counter() - t0, f"export failed: {type(exc).__name__}: {exc}"[:160]
    return time.perf_counter() - t0, f"{sum(len(t) for t in files.values()) / 1e6:.1f} MB G-code"


def _travel_per_layer(res: Any) -> tuple[float, str]:
    meta = getattr(res, "meta", {}) or {}
    for key in ("travel_s", "travels_s", "travel_runtime_s"):
        if key in meta:
            return float(meta[key]) / max(1, len(res.layers)), f"meta[{key!r}] / layers"
    legs = sum(leg.runtime_s for p in res.plans for leg in p.legs)
    return max(0.0, res.runtime_s - res.setup_s - legs) / max(1, len(res.layers)), (
        "upper bound: (runtime - setup - stroke legs) / layers"
    )


def _plan(scene: bp.Scene, rounds: int, planner: str = "tangent", **kw: Any) -> tuple[float, Any]:
    times, res = [], None
    for _ in range(rounds):
        t0 = time.perf_counter()
        res = bp.plan_print(scene, planner, **kw)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), res


def _travels(res: Any) -> tuple[int, int]:
    ts = [p.travel for x in res.layers for p in x.passes if p.kind == "travel"]
    return len(ts), sum(1 for t in ts if t.lift)


def floor_plan_rows(
    walls: int, obstacles: int, layers: int, rounds: int, travel_walls: int, full_layers: int
) -> tuple[str, Any]:
    """The target scene planned with lifts ``always`` (travels among the obstacles only),
    then the travels kept on the layer around the wet beads (``when_needed``, the default)
    on a smaller plan, and, with ``full_layers``, on the target scene's first layers."""
    scene, data = scene_of(walls, obstacles, layers, lift="always")
    legs = sum(len(s["vertices"]) - (s["kind"] == "open") for s in data["structures"])
    j = junctions(data)
    plan_s, res = _plan(scene, rounds)
    export_s, export_note = _export(res)
    per_layer, per_layer_note = _travel_per_layer(res)
    n_travel, _ = _travels(res)
    n_obst = len(data["obstacles"].get("circles", [])) + len(data["obstacles"].get("polygons", []))
    head = (
        f"floor plan: {len(data['structures'])} structures ({walls} walls, shell, rooms), {legs} legs, "
        f"junctions T {j['T']} / L {j['L']} / X {j['X']}, {n_obst} obstacles "
        f"({len(data['obstacles'].get('sources', []))} with a height range), {scene.layer_count()} layers"
    )
    rows = [
        [
            "plan_print tangent, lift always",
            _ms(plan_s),
            f"{res.status}, {len(res.plans)} plans, {n_travel} travels",
        ],
        ["export G-code", _ms(export_s), export_note],
        ["plan + order + export", _ms(plan_s + export_s), "target < 1000 ms"],
        ["travel planning per layer, lift always", _ms(per_layer), f"{per_layer_note}; target < 10 ms"],
    ]
    cases = [(travel_walls, 100, 3)]
    if full_layers:
        cases.append((walls, obstacles, full_layers))
    prints = [("lift always", res)]
    for w, o, n in cases:
        sc, _ = scene_of(w, o, n)
        dt, r = _plan(sc, 1)
        prints.append((f"lift when_needed, {w} walls, {n} layers", r))
        t, lifted = _travels(r)
        stroke_s = sum(leg.runtime_s for p in r.plans for leg in p.legs)
        rows.append(
            [
                f"plan_print tangent, lift when_needed: {w} walls, {o} obstacles, {n} layers",
                _ms(dt),
                f"{r.status}; {t} travels ({lifted} lifted): {_ms((dt - stroke_s) / max(1, n))} ms a layer, "
                f"{_ms((dt - stroke_s) / max(1, t))} ms a travel (all but the stroke legs)",
            ]
        )
    return head + "\n\n" + table(rows, ["what", "ms", "note"]), prints


def check_rows(name: str, res: Any) -> str:
    t0 = time.perf_counter()
    design = check_print(res)
    check_s = time.perf_counter() - t0
    path = check_print(res, zone="path")
    chosen, nearest = order_lengths(res, Print(res))
    kinds: dict[str, int] = {}
    for m in design:
        key = (
            "beads"
            if "apart" in m or "cross" in m or "folds" in m
            else "travel"
            if "travel" in m
            else "other"
        )
        kinds[key] = kinds.get(key, 0) + 1
    rows = [
        [
            "problems (design-angle joint zones)",
            len(design),
            ", ".join(f"{k} {v}" for k, v in kinds.items()) or "-",
        ],
        ["problems (zones of the paths' corners)", len(path), (path[0][:90] if path else "-")],
        [
            "order travel: chosen / nearest neighbour (mm)",
            f"{chosen:.0f} / {nearest:.0f}",
            f"{chosen / max(nearest, 1e-9):.3f}",
        ],
        ["check time (ms)", _ms(check_s), "shapely"],
    ]
    out = table(rows, [f"independent check: {name}", "value", "note"])
    if design:
        out += "\n\nfirst problems:\n" + "\n".join(f"  {m}" for m in design[:5])
    return out


def crossing_rows(walls: int, layers: int) -> str:
    from beadpath.cli import demo_scene

    rows = []
    for arrangement, structure, count in DEMO_CASES:
        scene, seed = demo_scene(structure, arrangement, count)
        for planner in ("prm", "rrt_connect"):
            for avoid in (False, True):
                r = bp.plan(scene, planner, seed=seed, avoid_beads=avoid)
                failed = sum(1 for leg in r.legs if leg.cause == "self_crossing")
                rows.append(
                    [
                        scene.name,
                        planner,
                        "on" if avoid else "off",
                        r.status,
                        failed,
                        len(plan_overlaps(r)),
                        len(plan_overlaps(r, "path")),
                    ]
                )
    out = table(
        rows,
        [
            "demo case",
            "planner",
            "avoid",
            "status",
            "self_crossing legs",
            "overlaps (design)",
            "overlaps (path)",
        ],
    )
    data = floor_plan(1, walls=walls, obstacles=60, layers=layers, rooms=1, cell=(1000.0, 1600.0))
    scene = bp.Scene.from_dict(data)
    rows = []
    for planner in ("prm", "rrt_connect"):
        t0 = time.perf_counter()
        res = bp.plan_print(scene, planner)
        dt = time.perf_counter() - t0
        failed = sum(1 for p in res.plans for leg in p.legs if leg.cause == "self_crossing")
        beads = [m for m in check_print(res, order=False) if "apart" in m or "cross" in m or "folds" in m]
        beads_path = [m for m in check_print(res, order=False, zone="path") if "apart" in m or "cross" in m]
        rows.append([planner, res.status, _ms(dt), failed, len(beads), len(beads_path)])
    out += f"\n\nfloor plan of {walls} walls, {layers} layers, plan_print:\n\n" + table(
        rows, ["planner", "status", "ms", "self_crossing legs", "bead problems (design)", "(path)"]
    )
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--walls", type=int, default=40)
    ap.add_argument("--obstacles", type=int, default=500)
    ap.add_argument("--layers", type=int, default=30)
    ap.add_argument("--small-walls", type=int, default=8, help="walls of the plan for prm / rrt_connect")
    ap.add_argument("--travel-walls", type=int, default=10, help="walls of the plan for travels on the layer")
    ap.add_argument(
        "--full-layers", type=int, default=0, help="plan N layers of the target with lift when_needed"
    )
    args = ap.parse_args(argv)
    if not hasattr(bp, "plan_print"):
        print("bp.plan_print is not there yet (issue 16's core)")
        return 1
    t0 = time.perf_counter()
    text, prints = floor_plan_rows(
        args.walls, args.obstacles, args.layers, args.rounds, args.travel_walls, args.full_layers
    )
    print(text, end="\n\n", flush=True)
    for name, res in prints:
        print(check_rows(name, res), end="\n\n", flush=True)
    print(crossing_rows(args.small_walls, 3), end="\n\n", flush=True)
    print(f"total {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
