"""The report's sections as data: a list of blocks per section, built from the loaded study.

A block is ``("h", level, text)``, ``("p", text)``, ``("ul", items)``, ``("table", head,
rows)`` or ``("img", path, caption, figure)``, where ``figure`` (a :class:`Figure`) says
what :mod:`~beadpath.study.report.render` draws into ``path``. Nothing here plans, draws
or writes: the numbers come from the stored rows, the example paths from the store.
"""

from __future__ import annotations

import math
import statistics
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any

from beadpath.study.analysis import (
    PointStats,
    density_limits,
    mean_ci,
    paper_form,
    paper_form_label,
    select_value,
)
from beadpath.study.config import DerivedCount
from beadpath.study.examples import SMOOTH_MODES, example_cases, wanted_keys
from beadpath.study.print_options import print_label
from beadpath.study.report.load import StoredPath, StudyResults
from beadpath.study.spec import Point, SceneSpec
from beadpath.study.worker import METRICS, PRINT_METRICS

__all__ = ["Block", "Figure", "report_blocks"]

_INCOMPLETE = "incomplete: rerun the same command to resume"
_METRIC_COLS = ("roughness", "roughness_paper", "turns", "offset", "rmse", "deviation", "runtime_s")
#: Table headers of the metric columns.
_HEADS = {
    "roughness": "roughness deg",
    "roughness_paper": "roughness (paper form) deg",
    "turns": "turns (mean per leg)",
    "offset": "offset mm",
    "rmse": "RMSE mm",
    "deviation": "deviation",
    "runtime_s": "run time ms",
}
#: Said in place of the example sections when the store lacks their toolpaths.
_NO_PATHS = (
    "The study store holds no toolpaths of the example trials (a study written by an older "
    "beadpath, or a run stopped before it stored them): rerun the same `beadpath study run` "
    "command (finished trials are skipped) to add them."
)

Block = tuple[Any, ...]

#: Header of the turns counted as the paper counts them (a total per structure).
_TURNS_TOTAL = "turns (total per structure, as the paper)"


@dataclass(frozen=True)
class Figure:
    """A figure to draw: ``kind`` (``sweep``, ``case``, ``summary`` or ``example``: the
    function of :mod:`beadpath.study.figures`; ``online_sweep``, ``online_ratio`` or
    ``online_latency``: of :mod:`beadpath.study.online_figures`), file ``name`` (the stem in ``figures/``)
    and the function's other arguments."""

    kind: str
    name: str
    args: dict[str, Any] = field(default_factory=dict)


def _img(fig: Figure, caption: str) -> Block:
    return ("img", f"figures/{fig.name}.png", caption, fig)


# ---------------------------------------------------------------------------- formatting


def _pct(ci: tuple[float, float, float]) -> str:
    p, lo, hi = ci
    if math.isnan(p):
        return "-"
    return f"{100 * p:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}]"


def _num(v: float | None, spec: str = ".2f") -> str:
    if v is None or (isinstance(v, float) and (math.isnan(v))):
        return "-"
    if isinstance(v, float) and math.isinf(v):
        return "inf"
    return format(v, spec)


def _g(v: float) -> str:
    return f"{v:g}"


# ---------------------------------------------------------------------------- sections


def _family(pt: Point) -> str:
    return f"{pt.structure}-{pt.arrangement}"


def _sweep_section(res: StudyResults, sweep: Any, make_figs: bool) -> list[Block]:
    pts = res.points[sweep.name]
    blocks: list[Block] = [
        ("h", 2, f"{sweep.figure + ': ' if sweep.figure else ''}{sweep.title or sweep.name}")
    ]
    if not pts:
        blocks.append(("p", "No points (a derived sweep whose source has no results yet)."))
        return blocks
    params = ", ".join(f"{k}={_g(v)}" for k, v in sweep.params.items())
    blocks.append(
        (
            "p",
            f"Sweep `{sweep.name}` ({sweep.kind}); "
            + (
                ""
                if sweep.x == "count" and sweep.counts is None and sweep.cases is None
                else f"x = `{sweep.x}`; "
            )
            + f"{len(res.pooled(pts))} trials"
            + (f"; fixed {params}" if params else "")
            + ".",
        )
    )
    if sweep.is_online:
        from beadpath.study.report.online import online_sweep

        return blocks + online_sweep(res, sweep, pts, make_figs)
    if sweep.is_print:
        return blocks + _print_sweep(res, sweep, pts)
    if sweep.kind == "performance":
        return blocks + _performance(res, sweep, pts, make_figs)
    series: dict[tuple[str, str], list[tuple[float, PointStats]]] = defaultdict(list)
    table = []
    derived = {}
    for pt in pts:
        st = res.stats(pt)
        if not st.n:
            continue
        series[(pt.planner, _family(pt))].append((pt.x, st))
        if sweep.x != "count":
            derived[(pt.planner, _family(pt))] = pt.count
        table.append(
            [
                pt.planner,
                _family(pt),
                _g(pt.x) if sweep.x != "count" else str(pt.count),
                str(st.n),
                _pct(st.success),
                _pct(st.solved_feasible),
                f"{st.feasible}/{st.n}",
                _num(st.runtime[0] * 1e3, ".3f"),
                _num(st.metrics["rmse"][0]),
                _num(st.metrics["roughness"][0]),
            ]
        )
    for v in series.values():
        v.sort(key=lambda t: t[0])
    if make_figs:
        args = {
            "series": series,
            "xlabel": sweep.x,
            "title": sweep.title or sweep.name,
            "planners": res.planners,
        }
        blocks.append(
            _img(
                Figure("sweep", f"fig-{sweep.name}", args),
                f"{sweep.figure or sweep.name}: success rate (band: Wilson 95 %; grey: the oracle's "
                f"feasible share) and run time against {sweep.x}",
            )
        )
    if derived and isinstance(sweep.counts, DerivedCount):
        blocks.append(
            (
                "p",
                "Obstacle counts derived from `" + sweep.counts.of + "` (success nearest "
                f"{100 * sweep.counts.near_success:.0f} %): "
                + ", ".join(f"{p} {f}: {n}" for (p, f), n in sorted(derived.items()))
                + ".",
            )
        )
    blocks.append(
        (
            "table",
            [
                "planner",
                "scenes",
                sweep.x,
                "n",
                "success (raw)",
                "solved / feasible",
                "feasible",
                "run time ms",
                "RMSE mm",
                "roughness deg",
            ],
            table,
        )
    )
    if sweep.kind == "density":
        blocks += _density(res, sweep, pts)
    return blocks


def _print_sweep(res: StudyResults, sweep: Any, pts: list[Point]) -> list[Block]:
    """A print sweep: per point (planner, scenes, print options) the success and the
    print's means over every trial that planned: layers, strokes, pump starts (before
    joining -> after), travels, the tour's travel estimate (before -> after), the planned
    travel length, lifts, layer shifts over the limit."""
    table = []
    for pt in pts:
        st = res.stats(pt)
        if not st.n:
            continue
        rows = res.pooled([pt])
        # over every trial that planned, exact or not (a print's shifts say why it is not)
        m = {c: mean_ci([r.get(c) for r in rows])[0] for c in PRINT_METRICS}
        judged = any(r.get("feasible") is not None for r in rows)
        table.append(
            [
                pt.planner,
                pt.case,
                print_label(pt.print_options) or "-",
                str(st.n),
                _pct(st.success),
                f"{st.feasible}/{st.n}" if judged else "-",
                _num(st.runtime[0] * 1e3, ".1f"),
                _num(m.get("print_layers"), ".0f"),
                _num(m.get("print_strokes"), ".1f"),
                f"{_num(m.get('print_starts_before_join'), '.1f')} -> {_num(m.get('print_starts'), '.1f')}",
                _num(m.get("print_travels"), ".1f"),
                f"{_num(m.get('print_travel_estimate_before_join'), '.0f')} -> "
                f"{_num(m.get('print_travel_estimate'), '.0f')}",
                _num(m.get("print_travel_length"), ".0f"),
                _num(m.get("print_lifts"), ".1f"),
                _num(m.get("print_shifts"), ".1f"),
            ]
        )
    head = ["planner", "scenes", "print options", "n", "success (raw)", "feasible", "run time ms", "layers",
            "strokes", "starts (before -> after join)", "travels",
            "travel estimate mm (before -> after join)", "travel mm", "lifts",
            "shifts over limit"]  # fmt: skip
    return [
        (
            "p",
            "Print sweep: each row a planner with one set of print options on one scene family; the print "
            "columns (layers to shifts) are means over every trial that planned, exact or not (the shifts "
            "over max_layer_shift say why a print is not); travel lengths are summed over the layers, "
            "over the trials whose travels all have a clear path.",
        ),
        ("table", head, table),
        *_path_metrics(res, pts),
    ]


#: The path metrics of a sweep of scene files: (metric, header, format).
_PATH_METRICS = (
    ("length", "length mm", ".1f"),
    ("min_clearance", "min clearance mm", ".2f"),
    ("sharpest_corner", "sharpest corner deg", ".1f"),
    ("roughness", "roughness deg", ".2f"),
    ("turns", "turns", ".1f"),
    ("rmse", "rmse mm", ".2f"),
)


def _path_metrics(res: StudyResults, pts: list[Point]) -> list[Block]:
    """The toolpath's own metrics per point (means over exact trials), for the sweeps of
    scene files and floor plans; nothing when no point has an exact trial with them."""
    table = []
    for pt in pts:
        st = res.stats(pt)
        if not st.exact or not any(k in st.metrics for k, _, _ in _PATH_METRICS):
            continue
        cells = [_num(st.metrics[k][0], spec) if k in st.metrics else "-" for k, _, spec in _PATH_METRICS]
        table.append([pt.planner, pt.case, print_label(pt.print_options) or "-", str(st.exact), *cells])
    if not table:
        return []
    head = ["planner", "scenes", "print options", "exact", *(h for _, h, _ in _PATH_METRICS)]
    return [
        ("p", "Path metrics: means over the exact trials (a print's: over its structures and layers)."),
        ("table", head, table),
    ]


def _density(res: StudyResults, sweep: Any, pts: list[Point]) -> list[Block]:
    stats = {(p.planner, p.structure, p.arrangement, p.count): res.stats(p) for p in pts}
    lim = density_limits(stats, sweep.limit_success)
    rows = []
    for (s, a), d in sorted(lim.items()):
        paper = sweep.paper.get(f"{s}-{a}")
        rows.append(
            [
                f"{s}-{a}",
                _num(d["count"], "d") if d["count"] is not None else "none",
                ", ".join(d["planners"]) or "-",
                str(d["any_count"]),
                "-" if paper is None else _g(paper),
            ]
        )
    return [
        ("h", 3, "Highest density where some planner still succeeds"),
        (
            "p",
            f"A planner 'succeeds' at a count when its success rate is >= {100 * sweep.limit_success:.0f} % "
            "over the seeds; the paper ran one instance per density and used 'finds a path'.",
        ),
        (
            "table",
            [
                "scenes",
                f"highest count (>= {100 * sweep.limit_success:.0f} %)",
                "planners there",
                "highest count with any success",
                "paper",
            ],
            rows,
        ),
    ]


def _performance(res: StudyResults, sweep: Any, pts: list[Point], make_figs: bool) -> list[Block]:
    blocks: list[Block] = []
    by_case: dict[str, dict[str, PointStats]] = defaultdict(dict)
    for pt in pts:
        st = res.stats(pt)
        if st.n:
            by_case[pt.case][pt.planner] = st
    for case, stats in by_case.items():
        blocks.append(("h", 3, f"Case {case}"))
        if make_figs:
            fig = Figure(
                "case", f"fig-{sweep.name}-{case}", {"stats": stats, "title": case, "planners": res.planners}
            )
            blocks.append(
                _img(fig, f"{case}: success and metrics per planner (mean over exact trials, 95 %)")
            )
        rows = []
        for p in res.planners:
            if p not in stats:
                continue
            st = stats[p]
            m = st.metrics
            rows.append(
                [
                    p,
                    str(st.n),
                    _pct(st.success),
                    _pct(st.solved_feasible),
                    f"{st.feasible}/{st.n}",
                    *(_num(m[k][0], ".3f" if k == "deviation" else ".2f") for k in _METRIC_COLS[:-1]),
                    _num(st.paper["turns"][0]),
                    _num(m["runtime_s"][0] * 1e3, ".3f"),
                ]
            )
        blocks.append(
            (
                "table",
                [
                    "planner",
                    "n",
                    "success (raw)",
                    "solved / feasible",
                    "feasible",
                    *(_HEADS[k] for k in _METRIC_COLS[:-1]),
                    _TURNS_TOTAL,
                    _HEADS["runtime_s"],
                ],
                rows,
            )
        )
        reasons: dict[str, int] = defaultdict(int)
        for r in res.pooled([p for p in pts if p.case == case]):
            if r.get("feasible") == 0:
                reasons[r["feasible_reason"]] += 1
        if reasons:
            blocks.append(
                (
                    "p",
                    "Infeasible trials (oracle): "
                    + ", ".join(f"{k} {v}" for k, v in sorted(reasons.items()))
                    + ".",
                )
            )
    return blocks


def _table1(res: StudyResults) -> list[Block]:
    if not res.cfg.table1 and all(s.is_online for s in res.cfg.sweeps):
        return []  # an online study: nothing of the paper's Table 1
    rows = []
    for row in res.cfg.table1:
        if row.sweep is None:
            rows.append(
                [
                    row.label,
                    _g(row.value) if row.value is not None else "-",
                    "fixed (not swept)",
                    "",
                    _g(row.paper),
                    "",
                ]
            )
            continue
        pts = [p for p in res.points.get(row.sweep, []) if not row.planners or p.planner in row.planners]
        by_value: dict[float, list[dict[str, Any]]] = defaultdict(list)
        for v in sorted({p.x for p in pts}):
            by_value[v] = res.pooled([p for p in pts if p.x == v])
        chosen, best = select_value(by_value, row.tie)
        if chosen is None:
            rows.append([row.label, "-", "no results", "", _g(row.paper), ""])
            continue
        rate = sum(r["status"] == "exact" for r in by_value[chosen]) / len(by_value[chosen])
        rows.append(
            [
                row.label,
                _g(chosen),
                f"{100 * rate:.0f} %",
                ", ".join(_g(v) for v in best),
                _g(row.paper),
                "same" if chosen == row.paper else "differs",
            ]
        )
    return [
        ("h", 2, "Table 1 regenerated"),
        (
            "p",
            "Rule (the paper's): among the swept values, those with the highest success rate (pooled over "
            "the sweep's scenes and planners); ties broken as configured: grid size the largest (coarser "
            "is faster), RRT / PRM the fastest (least mean run time).",
        ),
        ("table", ["parameter", "beadpath", "success there", "values tied at the top", "paper", ""], rows),
    ]


def _summary(res: StudyResults, make_figs: bool) -> list[Block]:
    perf = [s for s in res.cfg.sweeps if s.kind == "performance" and not s.is_print]
    if not perf:
        return []
    acc: dict[str, dict[str, dict[str, list[float]]]] = defaultdict(
        lambda: defaultdict(lambda: defaultdict(list))
    )
    # the first performance sweep (the planners' defaults); a later one (another node
    # placement, say) would pool two configurations of one planner
    for pt in res.points[perf[0].name]:
        st = res.stats(pt)
        for m in ("roughness", "turns", "offset", "rmse", "deviation", "runtime_s"):
            # counted as the paper counts it (turns: total per structure)
            v = st.paper[m][0]
            if not math.isnan(v):
                acc[pt.structure][pt.planner][m].append(v)
    table = {
        st: {p: {m: statistics.fmean(v) for m, v in ms.items()} for p, ms in ps.items()}
        for st, ps in acc.items()
    }
    blocks: list[Block] = [
        ("h", 2, "Fig. 7: summary per planner"),
        (
            "p",
            f"Sweep `{perf[0].name}`, each metric counted as the paper counts it (turns: the total per "
            "structure; the other structural metrics: per leg, mean over legs), then the mean over the "
            "cases of a structure.",
        ),
    ]
    if make_figs and table:
        blocks.append(
            _img(
                Figure("summary", "fig7-summary", {"table": table, "planners": res.planners}),
                "Fig. 7: each metric (mean over the cases of a structure) divided by its largest value "
                "among the planners",
            )
        )
    rows = []
    for st, ps in table.items():
        for p in res.planners:
            if p in ps:
                m = ps[p]
                rows.append(
                    [
                        st,
                        p,
                        *(
                            _num(m.get(k), ".3f" if k == "deviation" else ".2f")
                            for k in ("roughness", "turns", "offset", "rmse", "deviation")
                        ),
                        _num(m.get("runtime_s", math.nan) * 1e3, ".3f"),
                    ]
                )
    blocks.append(
        (
            "table",
            [
                "structure",
                "planner",
                *(
                    _TURNS_TOTAL if k == "turns" else _HEADS[k]
                    for k in _METRIC_COLS
                    if k != "roughness_paper"
                ),
            ],
            rows,
        )
    )
    return blocks


def _claims(res: StudyResults) -> list[Block]:
    """The paper's numbers beside beadpath's: one pair of columns (value, verdict) per
    performance sweep that has the claim's planners (the default node placement, and
    the paper's library's placement when the config has that sweep), every value counted
    as the paper counts it (:data:`~beadpath.study.analysis.PAPER_FORMS`)."""
    if not res.cfg.paper_claims:
        return []
    perf = [s for s in res.cfg.sweeps if s.kind == "performance" and not s.is_print]
    by_sweep = {s.name: res.points[s.name] for s in perf}

    def mean(pts: list[Point], planners: list[str], metric: str, case: str) -> float:
        vals = [
            v
            for r in res.pooled([p for p in pts if p.case == case and p.planner in planners])
            if (v := paper_form(r, metric)) is not None
        ]
        return statistics.fmean(vals) if vals else math.nan

    def verdict(ours: float, c: Any) -> str:
        if math.isnan(ours):
            return "no exact trials"
        if c.versus and (ours > 0) != (c.value > 0):
            return "opposite sign"
        if abs(ours - c.value) <= 0.25 * abs(c.value):
            return "within 25 %"
        return f"differs ({ours / c.value:.2g}x)" if c.value else "differs"

    # the versus planner (PRM) does not depend on the grid planners' node placement: a sweep
    # without it takes it from the first sweep that has it
    def versus_pts(name: str, planner: str) -> list[Point]:
        if any(p.planner == planner for p in by_sweep[name]):
            return by_sweep[name]
        return next((pts for pts in by_sweep.values() if any(p.planner == planner for p in pts)), [])

    used = [
        n for n in by_sweep if any(p.planner in c.planner for c in res.cfg.paper_claims for p in by_sweep[n])
    ]
    rows = []
    for c in res.cfg.paper_claims:
        row = [
            c.case,
            c.text or c.metric,
            paper_form_label(c.metric),
            "+".join(c.planner) + (f" vs {c.versus}" if c.versus else ""),
            _g(c.value),
        ]
        for name in used:
            pts = by_sweep[name]
            if not any(p.planner in c.planner and p.case == c.case for p in pts):
                row += ["-", ""]
                continue
            ours = mean(pts, c.planner, c.metric, c.case)
            if c.versus:
                ours = mean(versus_pts(name, c.versus), [c.versus], c.metric, c.case) - ours
            row += [_num(ours, ".4g"), verdict(ours, c)]
        rows.append(row)
    head = ["case", "quantity", "counted as (like the paper)", "planners", "paper"]
    for name in used:
        head += [f"beadpath `{name}`", "verdict"]
    return [
        ("h", 2, "The paper's numbers beside beadpath's"),
        (
            "p",
            "Each row is a number from the paper's section IV and the same quantity from this study, "
            "counted the way the paper counts it: turns are a total per structure (the sum of its legs' "
            "turns; the per-structure `turns` of the rows is the mean over legs), run time the time to "
            "plan the whole structure (s, measured in-process in the Rust core), roughness, offset and "
            "RMSE per leg and averaged over the legs; then the mean over the exact trials of the case. "
            "One column per performance sweep: "
            + "; ".join(f"`{n}`: {next(s.title for s in perf if s.name == n) or n}" for n in used)
            + ".",
        ),
        ("table", head, rows),
    ]


def _grid_floor(res: StudyResults) -> list[str]:
    out = []
    for p in res.planners:
        rs = [
            r
            for r in res.rows.values()
            if r["planner"] == p and r["status"] == "exact" and r.get("rmse") is not None
        ]
        if rs:
            best = min(rs, key=lambda r: r["rmse"])
            out.append(
                f"{p}: least RMSE over {len(rs)} exact trials {best['rmse']:.2f} mm "
                f"({best['structure']}-{best['arrangement']}-{best['count']})"
            )
    return out


def _stored(res: StudyResults) -> list[tuple[Any, dict[str, dict[str, StoredPath]]]] | None:
    """The example cases with each planner's stored paths by smooth mode; ``[]`` without
    performance sweeps, ``None`` when the store lacks some of the paths."""
    cases = example_cases(res.cfg, res.points, res.rows)
    if not wanted_keys(cases) <= set(res.paths):
        return None
    return [
        (ex, {name: {m: res.paths[(t.trial_id, m)] for m in SMOOTH_MODES} for name, t in ex.trials.items()})
        for ex in cases
    ]


def _examples(res: StudyResults) -> list[Block]:
    cases = _stored(res)
    if cases == [] or not res.cfg.examples:
        return []
    blocks: list[Block] = [("h", 2, "Example scenes")]
    if cases is None:
        return [*blocks, ("p", _NO_PATHS)]
    for ex, paths in cases:
        scene = SceneSpec.from_dict(ex.scene.to_dict()).build()
        results = {name: by_mode["none"] for name, by_mode in paths.items()}
        title = f"{ex.case}, scene seed {ex.scene.seed}"
        fig = Figure(
            "example",
            f"example-{ex.sweep.name}-{ex.case}",
            {"scene": scene, "results": results, "title": title},
        )
        blocks.append(
            _img(
                fig,
                f"{ex.case} (scene seed {ex.scene.seed}): each planner's path; dashed: a leg without a path",
            )
        )
    return blocks


#: Metric columns of the smoothing comparison: every trial metric but the paper's literal roughness.
_SMOOTH_METRICS = tuple(m for m in METRICS if m != "roughness_paper")


def _smoothing(res: StudyResults) -> list[Block]:
    """Each headline case's example scene planned by every planner without and with
    smoothing (shortcuts + fillets of radius >= half the bead width), every metric (the
    runner stored those paths)."""
    cases = _stored(res)
    if cases == []:
        return []
    blocks: list[Block] = [
        ("h", 2, "Smoothing: every planner without and with `smooth=both`"),
        (
            "p",
            "The example scene of each case (the first feasible scene seed), planned again by every planner "
            "with its trial parameters, then with shortcutting and corner fillets of radius >= half the bead "
            "width, every element re-checked exactly (`beadpath plan --smooth both`). Structure aggregates "
            "as in the tables above; `total_turning`, `sharpest_corner` and `min_radius` are exact (arcs "
            "are not discretised), the paper's metrics are on points at the bead width, so smoothing can "
            "raise the point-based roughness while it lowers the exact turning.",
        ),
    ]
    if cases is None:
        return [*blocks, ("p", _NO_PATHS)]
    head = ["case", "planner", "smooth", "legs exact", *_SMOOTH_METRICS]
    rows = []
    several = len({ex.sweep.name for ex, _ in cases}) > 1
    for ex, paths in cases:
        label = f"{ex.case} (`{ex.sweep.name}`)" if several else ex.case
        for name, by_mode in paths.items():
            for mode, r in by_mode.items():
                exact = sum(leg.status == "exact" for leg in r.legs)
                m = r.metrics or {}
                rows.append(
                    [
                        label,
                        name,
                        mode,
                        f"{exact}/{len(r.legs)}",
                        *(_num(m.get(k)) if exact == len(r.legs) else "-" for k in _SMOOTH_METRICS),
                    ]
                )
    blocks.append(("table", head, rows))
    return blocks


def _notes(res: StudyResults) -> list[Block]:
    floor = _grid_floor(res)
    return [
        ("h", 2, "Where beadpath differs from the paper, and why"),
        (
            "ul",
            [
                "Run time: the paper timed PythonRobotics in Python (section IV: A* 0.75 s on the random "
                "and 0.82 s on the periodic closed hexagon; PRM ~0.4 s and ~0.06 s slower than Dijkstra/A* "
                "on the open walls); beadpath's planners "
                "run in the Rust core with exact collision checks, so run times here are milliseconds. "
                "Differences "
                "of run time are therefore orders of magnitude apart; only orderings can be compared.",
                "Clearance: the scenes use the paper's 20 mm bead and a 20 mm clearance from the centre "
                "line to each "
                "point obstacle. Many random instances are infeasible outright (a vertex lies within an "
                "obstacle's "
                "clearance); the paper's success rates mix these with planner failures. Here the oracle "
                f"(`{next(iter({r['oracle'] for r in res.rows.values()}), 'none')}`) separates them: "
                "'solved / feasible' is the planners' own success.",
                "Seeds: the paper reports one instance per case; here every point has many scene seeds "
                "(random "
                "arrangements) and planner seeds (randomised planners), so the numbers are means with 95 % "
                "intervals. "
                "Periodic scenes do not depend on the seed: a deterministic planner has one trial there.",
                "Roughness: `roughness` is the mean wrapped heading change; `roughness (paper form)` is the "
                "paper's "
                "literal |th_i+1| - |th_i|, as the core computes it. Both are on the path's points at the "
                "bead width; a "
                "grid path with many collinear points has a lower mean roughness than a sparse any-angle "
                "path.",
                "RMSE floor of grid paths: an 8-connected grid path between vertices that are not on one "
                "grid line "
                "deviates from the chord by up to a cell; "
                + ("; ".join(floor) if floor else "no exact trials")
                + ". RMSE values of grid planners below a few mm at 12 mm cells, as the paper reports for "
                "A*, "
                "are only possible on nearly empty scenes.",
            ],
        ),
    ]


def report_blocks(res: StudyResults, figures_on: bool = True) -> list[Block]:
    """Every block of the report, in order (images only with ``figures_on``)."""
    rows = list(res.rows.values())
    total = len({t for pts in res.points.values() for p in pts for t in p.trial_ids})
    wall = sum(r["wall_s"] or 0 for r in rows)
    span = ""
    if rows:
        first, last = min(r["started_at"] for r in rows), max(r["finished_at"] for r in rows)
        span = f"; first trial started {first}, last finished {last}"
    blocks: list[Block] = [
        ("h", 1, f"Study `{res.cfg.name}`"),
        ("p", res.cfg.description or ""),
        (
            "ul",
            [
                f"{len(rows)} trial rows of {total} in the config "
                f"({'complete' if len(rows) >= total else _INCOMPLETE}){span}.",
                f"Planners: {', '.join(res.planners)}; oracle: "
                f"{', '.join(sorted({r['oracle'] for r in rows})) or '-'}; "
                f"beadpath {', '.join(sorted({r['version'] for r in rows})) or '-'}; hosts: "
                f"{', '.join(sorted({r['host'] for r in rows})) or '-'}.",
                f"Compute: {wall:.1f} s of trial wall time in workers (scene generation, oracle and "
                "planner).",
                _METRICS_NOTE if res.cfg.on_paper_scenes else _OWN_METRICS_NOTE,
            ],
        ),
    ]
    for s in res.cfg.sweeps:
        blocks += _sweep_section(res, s, figures_on)
    from beadpath.study.report.online import online_summary

    blocks += online_summary(res, figures_on)
    if not res.cfg.on_paper_scenes:  # the user's own scenes: nothing to compare with the paper
        if figures_on:
            blocks += _examples(res)
        return blocks + _smoothing(res)
    blocks += _table1(res)
    blocks += _summary(res, figures_on)
    blocks += _claims(res)
    if figures_on:
        blocks += _examples(res)
    blocks += _smoothing(res)
    if not all(s.is_online for s in res.cfg.sweeps):
        blocks += _notes(res)
    return blocks


#: The intro's note on metrics of a study on the paper's scenes.
_METRICS_NOTE = (
    "Metrics: means over exact trials of the structure aggregates (mean over legs), except "
    "where a table says it counts as the paper does (turns: the total per structure, the sum "
    "over its legs); paper metrics on the path's "
    "points discretised at the bead width (20 mm); roughness wrapped to (-180, 180], the "
    "paper's literal form "
    "beside it. Success: raw = exact / all trials (the paper's); solved / feasible = exact / "
    "trials the oracle "
    "found feasible. Brackets: Wilson 95 % intervals."
)

#: The intro's note on metrics of a study on the user's own scene files.
_OWN_METRICS_NOTE = (
    "Metrics: means over exact trials of the structure aggregates (mean over legs), on the path's "
    "points discretised at each scene's bead width. Success: raw = exact / all trials; solved / "
    "feasible = exact / trials the oracle found feasible. Brackets: Wilson 95 % intervals."
)
