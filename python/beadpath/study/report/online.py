"""The report's online sections (:mod:`beadpath.study.online`): per online sweep a figure
and a table against its swept axis, and after the sweeps a summary pooled over every
online trial of the study (each trial once): the competitive ratio's distribution per
planner and strategy, the re-plan latencies per planner, and why prints stopped.

Blocks as in :mod:`~beadpath.study.report.sections`; the numbers come from the stored
rows' online columns only.
"""

from __future__ import annotations

import math
import statistics
from collections import Counter, defaultdict
from typing import Any

import numpy as np

from beadpath.study.analysis import wilson
from beadpath.study.online import ONLINE_OPTIONS
from beadpath.study.report.load import StudyResults
from beadpath.study.spec import Point

__all__ = ["RATIO_QUANTILES", "online_summary", "online_sweep", "ratio_quantiles"]

Block = tuple[Any, ...]

#: The quantiles of the competitive ratio the tables give.
RATIO_QUANTILES: tuple[float, ...] = (0.05, 0.25, 0.5, 0.75, 0.95)

#: The stop causes, in the order the tables list them (see ``stop_cause``).
_CAUSES = ("lookahead", "bead_at_vertex", "bead_overlap", "vertex_blocked", "internal", "no_way", "other")


def _img(kind: str, name: str, args: dict[str, Any], caption: str) -> Block:
    from beadpath.study.report.sections import Figure

    return ("img", f"figures/{name}.png", caption, Figure(kind, name, args))


def _num(v: float | None, spec: str = ".2f") -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return format(v, spec)


def _pct(k: int, n: int) -> str:
    if not n:
        return "-"
    p, lo, hi = wilson(k, n)
    return f"{100 * p:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}]"


def _values(rows: list[dict[str, Any]], col: str) -> list[float]:
    return [float(r[col]) for r in rows if r.get(col) is not None and math.isfinite(float(r[col]))]


def _mean(rows: list[dict[str, Any]], col: str) -> float | None:
    v = _values(rows, col)
    return statistics.fmean(v) if v else None


def ratio_quantiles(rows: list[dict[str, Any]]) -> list[float] | None:
    """The :data:`RATIO_QUANTILES` of the rows' competitive ratios (completed prints
    whose offline plan is exact), ``None`` without one."""
    v = _values(rows, "online_ratio")
    return [float(q) for q in np.quantile(v, RATIO_QUANTILES)] if v else None


def _x_label(name: str, x: float) -> str:
    opt = ONLINE_OPTIONS.get(name)
    if opt is not None and opt.kind == "choice":
        return opt.choices[int(x)]
    return f"{x:g}"


def _rows(res: StudyResults, pts: list[Point]) -> list[dict[str, Any]]:
    return res.pooled(pts)


def _sweep_row(pt: Point, sweep: Any, x: float, rows: list[dict[str, Any]]) -> list[str]:
    """A table row: the trials ``rows`` of a planner and strategy at ``x``."""
    n = len(rows)
    q = ratio_quantiles(rows)
    med = _values(rows, "online_latency_median")
    mx = _values(rows, "online_latency_max")
    return [
        pt.planner,
        pt.online.get("strategy", "-"),
        _x_label(sweep.x, x) if sweep.x != "count" else str(pt.count),
        str(n),
        _pct(sum(r["status"] == "exact" for r in rows), n),
        str(sum(bool(r.get("online_stopped")) for r in rows)),
        f"{sum(r.get('feasible') == 1 for r in rows)}/{n}",
        _num(_mean(rows, "online_replans"), ".1f"),
        _num(_mean(rows, "online_changes"), ".1f"),
        _num(statistics.median(med) * 1e3 if med else None, ".2f"),
        _num(max(mx) * 1e3 if mx else None, ".2f"),
        _num(_mean(rows, "online_printed_length"), ".0f"),
        _num(_mean(rows, "online_offline_length"), ".0f"),
        "-" if q is None else f"{q[2]:.4f} [{q[0]:.4f}, {q[4]:.4f}]",
        _num((_mean(rows, "online_run_s") or math.nan) * 1e3, ".1f"),
    ]


def online_sweep(res: StudyResults, sweep: Any, pts: list[Point], make_figs: bool) -> list[Block]:
    """An online sweep's figure (success, re-plans and competitive ratio against the
    swept axis, one line per planner and strategy) and table (a row per planner, strategy
    and value: the trials of every point there, pooled over the sweep's other axes)."""
    pooled: dict[str, dict[float, list[Point]]] = defaultdict(lambda: defaultdict(list))
    for pt in pts:
        pooled[pt.label][pt.x].append(pt)
    varied = [
        k
        for k in ONLINE_OPTIONS
        if k not in (sweep.x, "strategy") and len({repr(p.online[k]) for p in pts}) > 1
    ]
    fixed = ", ".join(
        f"{k}={v}" if isinstance(v, str) else f"{k}={v:g}"
        for k, v in (pts[0].online.items() if pts else [])
        if k not in (sweep.x, "strategy", *varied)
    )
    series: dict[str, list[tuple[float, list[dict[str, Any]]]]] = {}
    table = []
    for label, by_x in pooled.items():
        line = [(x, _rows(res, by_x[x])) for x in sorted(by_x)]
        line = [(x, rows) for x, rows in line if rows]
        if line:
            series[label] = line
        table += [_sweep_row(by_x[x][0], sweep, x, rows) for x, rows in line]
    blocks: list[Block] = [
        (
            "p",
            "Online sweep: each row a planner and re-planning strategy at one value of "
            f"`{sweep.x}` (the other axes at: {fixed}"
            + (f"; each row pools the values of {', '.join(varied)}" if varied else "")
            + "). Completed: the print reached every vertex (Wilson 95 %); feasible: the oracle found "
            "a path with every obstacle known; latency: the median over the trials of each trial's "
            "median re-plan time, and the largest; printed and offline: mean lengths (mm) over every "
            "trial; competitive ratio: printed length over the offline plan's (same planner, full "
            "knowledge), median [5 %, 95 %] over the completed prints.",
        )
    ]
    if make_figs and series:
        ticks = sorted({x for v in series.values() for x, _ in v})
        args = {
            "series": series,
            "xlabel": sweep.x,
            "xticks": [(x, _x_label(sweep.x, x)) for x in ticks],
            "title": sweep.title or sweep.name,
        }
        blocks.append(
            _img(
                "online_sweep",
                f"fig-{sweep.name}",
                args,
                f"{sweep.title or sweep.name}: completed prints (band: Wilson 95 %), re-plans per print "
                f"(mean) and competitive ratio (median, band: 25-75 %) against {sweep.x}, one line per "
                "planner and strategy",
            )
        )
    head = ["planner", "strategy", sweep.x, "n", "completed", "stopped", "feasible", "re-plans",
            "changes", "latency median ms", "latency max ms", "printed mm", "offline mm",
            "competitive ratio", "run ms"]  # fmt: skip
    blocks.append(("table", head, table))
    return blocks


def online_summary(res: StudyResults, make_figs: bool) -> list[Block]:
    """Every online trial of the study pooled (each once) per planner and strategy: the
    competitive ratio's quantiles, stops by cause, re-plans and latencies; the figures of
    the ratio's distribution and of the latencies."""
    sweeps = [s for s in res.cfg.sweeps if s.is_online]
    if not sweeps:
        return []
    pts = [p for s in sweeps for p in res.points[s.name]]
    groups: dict[tuple[str, str], list[Point]] = defaultdict(list)
    for p in pts:
        groups[(p.planner, p.online["strategy"])].append(p)
    order = [(p, s) for p in res.planners for s in ONLINE_OPTIONS["strategy"].choices if (p, s) in groups]
    pooled = {k: _rows(res, groups[k]) for k in order}
    blocks: list[Block] = [
        ("h", 2, "Online printing: summary"),
        (
            "p",
            f"Every online trial of the study ({sum(len(v) for v in pooled.values())} trials of the sweeps "
            + ", ".join(f"`{s.name}`" for s in sweeps)
            + ", each once) per planner and re-planning strategy (`unclear`: re-plan when a change leaves "
            "the path ahead unclear; `always`: on every change). Competitive ratio: the printed length over "
            "the offline plan's with full knowledge (same planner), over the prints that completed. "
            "Stops by cause: `lookahead` a change left the committed look-ahead unclear, "
            "`bead_at_vertex` a re-plan from less than a bead width past a vertex put that vertex in "
            "the bead, `bead_overlap` every way on brings a bead within the bead width of another (the "
            "printed bead included), `vertex_blocked` a vertex within the clearance of an obstacle as "
            "planned (grown by the sensor's margin), `internal` the core's internal check refused a "
            "re-plan, `no_way` no clear way on otherwise.",
        ),
    ]
    if make_figs and any(pooled.values()):
        ratios = {f"{p} ({s})": _values(pooled[(p, s)], "online_ratio") for p, s in order}
        blocks.append(
            _img(
                "online_ratio",
                "fig-online-ratio",
                {"ratios": ratios},
                "Competitive ratio per planner and strategy: quantile boxes (box 25-75 %, line the "
                "median, whiskers 5-95 %, dots beyond) and the empirical distribution (ECDF)",
            )
        )
        lat = {
            f"{p} ({s})": (
                _values(pooled[(p, s)], "online_latency_median"),
                _values(pooled[(p, s)], "online_latency_max"),
            )
            for p, s in order
        }
        blocks.append(
            _img(
                "online_latency",
                "fig-online-latency",
                {"latencies": lat},
                "Re-plan latency per planner and strategy: each trial's median and largest re-plan time "
                "(ms, log scale; box 25-75 %, whiskers 5-95 %)",
            )
        )
    rows = []
    for p, s in order:
        r = pooled[(p, s)]
        n = len(r)
        if not n:
            continue
        q = ratio_quantiles(r)
        causes = Counter(x.get("online_stop_cause") or "" for x in r if x.get("online_stopped"))
        med = _values(r, "online_latency_median")
        mx = _values(r, "online_latency_max")
        rows.append(
            [
                p,
                s,
                str(n),
                _pct(sum(x["status"] == "exact" for x in r), n),
                ", ".join(f"{c} {causes[c]}" for c in _CAUSES if causes[c]) or "-",
                _num(_mean(r, "online_replans"), ".2f"),
                _num(statistics.median(med) * 1e3 if med else None, ".2f"),
                _num(float(np.quantile(mx, 0.95)) * 1e3 if mx else None, ".2f"),
                _num(max(mx) * 1e3 if mx else None, ".2f"),
                *(["-"] * len(RATIO_QUANTILES) if q is None else [f"{v:.4f}" for v in q]),
                _num(max(_values(r, "online_ratio"), default=math.nan), ".4f"),
                _num(1e3 * statistics.median(run) if (run := _values(r, "online_run_s")) else None, ".1f"),
            ]
        )
    quantiles = [f"ratio q{round(100 * q):02d}" for q in RATIO_QUANTILES]
    head = ["planner", "strategy", "n", "completed", "stopped by cause", "re-plans (mean)",
            "latency median ms", "latency max ms (95 %)", "latency max ms", *quantiles, "ratio max",
            "run ms (median)"]  # fmt: skip
    blocks.append(("table", head, rows))
    return blocks
