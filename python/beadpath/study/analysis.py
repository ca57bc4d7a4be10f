"""Analysis of trial rows: success rates with Wilson intervals, per-point statistics, the
paper's selection rule (Table 1), derived counts, density limits and the summary.

Pure functions of plain rows (dicts as stored), so they can be tested on hand-made rows.
"""

from __future__ import annotations

import math
import statistics
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from beadpath.study.worker import METRICS, PRINT_METRICS

__all__ = [
    "PAPER_FORMS",
    "PointStats",
    "density_limits",
    "derive_counts",
    "mean_ci",
    "paper_form",
    "paper_form_label",
    "point_stats",
    "select_value",
    "wilson",
]

#: z for 95 % two-sided intervals.
Z95 = 1.959963984540054


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float, float]:
    """Success rate ``k / n`` and its Wilson score interval ``(p, lo, hi)``.

    ``n == 0`` gives ``(nan, 0, 1)``.

    >>> [round(v, 4) for v in wilson(5, 10)]
    [0.5, 0.2366, 0.7634]
    """
    if n < 0 or k < 0 or k > n:
        raise ValueError(f"invalid k, n = {k}, {n}: need 0 <= k <= n")
    if n == 0:
        return math.nan, 0.0, 1.0
    p = k / n
    z2 = z * z
    den = 1 + z2 / n
    centre = (p + z2 / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / den
    return p, max(0.0, centre - half), min(1.0, centre + half)


def mean_ci(values: Sequence[float], z: float = Z95) -> tuple[float, float, float]:
    """Mean and normal-approximation 95 % interval ``(mean, lo, hi)`` of finite values;
    ``(nan, nan, nan)`` when empty; a single value has a zero-width interval."""
    vals = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    if not vals:
        return math.nan, math.nan, math.nan
    m = statistics.fmean(vals)
    if len(vals) < 2:
        return m, m, m
    half = z * statistics.stdev(vals) / math.sqrt(len(vals))
    return m, m - half, m + half


#: How the paper counts each of its metrics for one structure (Table 2 and section IV),
#: so that beadpath's figure set beside the paper's is computed the same way:
#:
#: - ``total``: summed over the structure's legs. The paper's turns are a count ("counts as
#:   a turn if ..."): its 20 (Dijkstra, random closed 64) and 17 (periodic closed 128) are
#:   per hexagon, about 3 per leg; the core's per-structure ``turns`` is the *mean* over
#:   legs, so the total is that mean times the exact legs (the sum of the legs' counts).
#:   Its run time is the time to plan the structure, its legs in sequence: the row's
#:   ``runtime_s`` already is that total (setup plus every leg).
#: - ``mean``: the paper defines these per pair of vertices as an average (roughness), a
#:   maximum (offset), an RMSE or a ratio (deviation) of that leg, and gives one number per
#:   structure: read as the mean over the legs, which is the core's structure aggregate.
PAPER_FORMS: dict[str, str] = {
    "turns": "total",
    "runtime_s": "total",
    "roughness": "mean",
    "roughness_paper": "mean",
    "offset": "mean",
    "rmse": "mean",
    "deviation": "mean",
}

_FORM_LABELS = {
    "turns": "total per structure (sum over legs)",
    "runtime_s": "total per structure (s)",
    "offset": "per leg (its max), mean over legs",
    "rmse": "per leg, mean over legs",
    "deviation": "per leg, mean over legs",
}


def paper_form_label(metric: str) -> str:
    """How :func:`paper_form` counts ``metric``, in words (for table headers).

    >>> paper_form_label("turns")
    'total per structure (sum over legs)'
    """
    return _FORM_LABELS.get(metric, "per leg, mean over legs" if metric in PAPER_FORMS else "as stored")


def paper_form(row: dict[str, Any], metric: str) -> float | None:
    """``metric`` of one trial row counted as the paper counts it (:data:`PAPER_FORMS`):
    for ``total`` metrics other than run time the stored mean over legs times the exact
    legs (rounded for the integer ``turns``); ``None`` unless the row is exact and has it.

    >>> paper_form({"status": "exact", "turns": 5.5, "legs_exact": 6}, "turns")
    33.0
    >>> paper_form({"status": "exact", "rmse": 3.0, "legs_exact": 6}, "rmse")
    3.0
    """
    v = row.get(metric)
    if row.get("status") != "exact" or v is None:
        return None
    v = float(v)
    if PAPER_FORMS.get(metric) == "total" and metric != "runtime_s":
        v *= int(row.get("legs_exact") or 0)
        if metric == "turns":
            v = float(round(v))
    return v


@dataclass
class PointStats:
    """Statistics of one point's trials.

    ``success`` = exact / all trials (the paper's raw rate); ``solved_feasible`` = exact /
    trials the oracle found feasible (``nan`` with none); each with its Wilson interval.
    ``metrics[name] = (mean, lo, hi)`` over exact trials (``runtime_s`` included) of the
    stored structure aggregates and the print columns
    (:data:`~beadpath.study.worker.PRINT_METRICS`); ``paper[name]`` the same of
    :func:`paper_form` (the paper's way of counting: turns summed over legs); ``runtime``
    over all trials that ran, whatever their status.
    """

    n: int
    exact: int
    feasible: int
    exact_feasible: int
    infeasible_reasons: dict[str, int]
    success: tuple[float, float, float]
    solved_feasible: tuple[float, float, float]
    runtime: tuple[float, float, float]
    metrics: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    statuses: dict[str, int] = field(default_factory=dict)
    paper: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    #: ``(median, q25, q75)`` of the run time over all trials that ran (``runtime``) and of
    #: every metric over exact trials: the spread the figures draw (never below the data).
    spread: dict[str, tuple[float, float, float]] = field(default_factory=dict)


def quantiles(values: Sequence[float], lo: float = 0.25, hi: float = 0.75) -> tuple[float, float, float]:
    """``(median, q_lo, q_hi)`` of the finite ``values`` (linear interpolation); ``nan``
    three times when there are none. Unlike a mean's interval it stays inside the data."""
    vals = sorted(float(v) for v in values if v is not None and math.isfinite(float(v)))
    if not vals:
        return math.nan, math.nan, math.nan

    def at(p: float) -> float:  # numpy's default (linear) rule
        x = p * (len(vals) - 1)
        k = math.floor(x)
        return vals[k] if k + 1 >= len(vals) else vals[k] + (x - k) * (vals[k + 1] - vals[k])

    return at(0.5), at(lo), at(hi)


def point_stats(rows: Iterable[dict[str, Any]]) -> PointStats:
    """:class:`PointStats` of ``rows`` (one point's trials)."""
    rows = list(rows)
    n = len(rows)
    exact = [r for r in rows if r["status"] == "exact"]
    feas = [r for r in rows if r.get("feasible") == 1]
    exact_feas = sum(1 for r in feas if r["status"] == "exact")
    reasons: dict[str, int] = defaultdict(int)
    statuses: dict[str, int] = defaultdict(int)
    for r in rows:
        statuses[r["status"]] += 1
        if r.get("feasible") == 0:
            reasons[r.get("feasible_reason") or "unknown"] += 1
    return PointStats(
        n=n,
        exact=len(exact),
        feasible=len(feas),
        exact_feasible=exact_feas,
        infeasible_reasons=dict(reasons),
        success=wilson(len(exact), n),
        solved_feasible=wilson(exact_feas, len(feas)),
        runtime=mean_ci([r["runtime_s"] for r in rows if r.get("runtime_s") is not None]),
        metrics={m: mean_ci([r.get(m) for r in exact]) for m in (*METRICS, *PRINT_METRICS, "runtime_s")},
        statuses=dict(statuses),
        paper={m: mean_ci([paper_form(r, m) for r in exact]) for m in PAPER_FORMS},
        spread={
            "runtime": quantiles([r["runtime_s"] for r in rows if r.get("runtime_s") is not None]),
            **{m: quantiles([r.get(m) for r in exact]) for m in (*METRICS, *PRINT_METRICS, "runtime_s")},
        },
    )


def select_value(
    by_value: dict[float, list[dict[str, Any]]],
    tie: str = "largest",
) -> tuple[float | None, list[float]]:
    """The paper's rule: the swept values with the highest success rate, one chosen by
    ``tie`` (``largest`` / ``smallest`` value, or ``fastest`` = least mean run time).

    ``by_value`` maps each swept value to its pooled rows. Returns ``(chosen, best)`` where
    ``best`` lists every value sharing the highest rate; ``(None, [])`` without rows.

    >>> rows = lambda k, n: [{"status": "exact"}] * k + [{"status": "failed"}] * (n - k)
    >>> select_value({10: rows(8, 10), 12: rows(8, 10), 14: rows(6, 10)})
    (12, [10, 12])
    """
    rates = {v: sum(r["status"] == "exact" for r in rs) / len(rs) for v, rs in by_value.items() if rs}
    if not rates:
        return None, []
    top = max(rates.values())
    best = sorted(v for v, p in rates.items() if p == top)
    if tie == "largest":
        return best[-1], best
    if tie == "smallest":
        return best[0], best
    if tie == "fastest":

        def speed(v: float) -> float:
            m = mean_ci([r.get("runtime_s") for r in by_value[v]])[0]
            return math.inf if math.isnan(m) else m

        return min(best, key=lambda v: (speed(v), v)), best
    raise ValueError(f"invalid tie = {tie!r}: must be largest, smallest or fastest")


def derive_counts(
    points: Sequence[Any],
    rows_by_id: dict[str, dict[str, Any]],
    target: float,
    combine: str,
    planners: Iterable[str],
) -> dict[tuple[str, str, str], int]:
    """Counts for a derived sweep: per (planner, structure, arrangement) of the source
    ``points`` (:class:`beadpath.study.spec.Point`), the count whose success rate is nearest
    ``target`` (ties: the larger count). ``combine`` ``min``/``max`` gives every one of
    ``planners`` the least/greatest of those counts per structure and arrangement; with
    ``per_planner`` a planner absent from the source gets none."""
    rate: dict[tuple[str, str, str], dict[int, float]] = defaultdict(dict)
    for pt in points:
        rs = [rows_by_id[t] for t in pt.trial_ids if t in rows_by_id]
        if rs:
            rate[(pt.planner, pt.structure, pt.arrangement)][pt.count] = sum(
                r["status"] == "exact" for r in rs
            ) / len(rs)
    chosen = {
        key: min(by.items(), key=lambda kv: (abs(kv[1] - target), -kv[0]))[0] for key, by in rate.items()
    }
    out: dict[tuple[str, str, str], int] = {}
    planners = list(planners)
    if combine == "per_planner":
        for p in planners:
            for (q, s, a), n in chosen.items():
                if q == p:
                    out[(p, s, a)] = n
        return out
    fam: dict[tuple[str, str], list[int]] = defaultdict(list)
    for (_, s, a), n in chosen.items():
        fam[(s, a)].append(n)
    pick = min if combine == "min" else max
    for p in planners:
        for (s, a), ns in fam.items():
            out[(p, s, a)] = pick(ns)
    return out


def density_limits(
    stats: dict[tuple[str, str, str, int], PointStats],
    limit: float,
) -> dict[tuple[str, str], dict[str, Any]]:
    """Per (structure, arrangement): the highest count at which some planner's success
    rate reaches ``limit`` (``count``, with ``planners`` = those that do), and the highest
    count with any success at all (``any_count``). ``stats`` is keyed by
    (planner, structure, arrangement, count)."""
    fam: dict[tuple[str, str], dict[int, dict[str, float]]] = defaultdict(lambda: defaultdict(dict))
    for (p, s, a, n), st in stats.items():
        fam[(s, a)][n][p] = st.success[0]
    out = {}
    for key, by_count in fam.items():
        ok = [n for n, rates in by_count.items() if any(v >= limit for v in rates.values())]
        anyok = [n for n, rates in by_count.items() if any(v > 0 for v in rates.values())]
        best = max(ok) if ok else None
        out[key] = {
            "count": best,
            "planners": sorted(p for p, v in by_count[best].items() if v >= limit)
            if best is not None
            else [],
            "any_count": max(anyok) if anyok else None,
        }
    return out
