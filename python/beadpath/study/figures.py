"""Study figures (matplotlib, imported only here; PNG and SVG side by side).

- :func:`sweep_figure`: success rate (Wilson band; the oracle's feasible share dashed)
  and run time (median, band from the first to the third quartile: it cannot go below
  zero) against the swept variable, one line per planner and scene family (the paper's
  Figs. 3-4, and the density sweep).
- :func:`case_figure`: per-metric bars per planner for one case (Figs. 5-6): horizontal
  bars, the planners named once down the left, medians with the interquartile range.
- :func:`summary_figure`: every planner's metrics, normalised per structure (Fig. 7).
- :func:`example_figure`: one scene with each planner's path.

Legends sit outside the axes (right of them, or below), so they never cover data, and
labels get room for 11 planners and more; the ``*_fig`` functions build the figure
without saving it (for tests, which measure it with matplotlib's renderer).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

__all__ = [
    "case_fig",
    "case_figure",
    "example_figure",
    "save",
    "summary_fig",
    "summary_figure",
    "sweep_fig",
    "sweep_figure",
]

#: Metrics drawn per case: (column, label).
CASE_METRICS: tuple[tuple[str, str], ...] = (
    ("roughness", "roughness (deg)"),
    ("turns", "turns"),
    ("offset", "offset (mm)"),
    ("rmse", "RMSE (mm)"),
    ("deviation", "deviation (-)"),
    ("runtime_s", "run time (ms)"),
)


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig: Any, stem: Path) -> list[Path]:
    """Save ``fig`` as ``stem.png`` and ``stem.svg``; close it; return the paths."""
    plt = _plt()
    paths = [stem.with_suffix(".png"), stem.with_suffix(".svg")]
    try:
        fig.savefig(paths[0], dpi=110, bbox_inches="tight")
        fig.savefig(paths[1], bbox_inches="tight")
    finally:
        plt.close(fig)
    return paths


def _colours(names: Sequence[str]) -> dict[str, Any]:
    plt = _plt()
    cmap = plt.get_cmap("tab10" if len(names) <= 10 else "tab20")
    return {n: cmap(i % cmap.N) for i, n in enumerate(names)}


def _spread(st: Any, name: str, fallback: tuple[float, float, float]) -> tuple[float, float, float]:
    """``(median, q25, q75)`` of ``name`` from ``st.spread``, else ``fallback`` (a mean and its
    interval) with its low end kept at zero or above."""
    got = getattr(st, "spread", {}).get(name)
    if got is not None:
        return got
    m, lo, hi = fallback
    return m, max(0.0, lo) if math.isfinite(lo) else lo, hi


def sweep_figure(
    series: dict[tuple[str, str], list[tuple[float, Any]]],
    xlabel: str,
    title: str,
    stem: Path,
    planners: Sequence[str],
) -> list[Path]:
    """``series[(planner, family)]`` = [(x, PointStats)] sorted by x."""
    return save(sweep_fig(series, xlabel, title, planners), stem)


def sweep_fig(
    series: dict[tuple[str, str], list[tuple[float, Any]]],
    xlabel: str,
    title: str,
    planners: Sequence[str],
) -> Any:
    """The figure of :func:`sweep_figure`, not saved."""
    plt = _plt()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    col = _colours(planners)
    families = sorted({f for _, f in series})
    styles = ["-", "--", ":", "-."]
    xs_all = [x for pts in series.values() for x, _ in pts]
    logx = bool(xs_all) and min(xs_all) > 0 and max(xs_all) / min(xs_all) > 20
    for (p, fam), pts in sorted(series.items()):
        ls = styles[families.index(fam) % len(styles)]
        x = [v for v, _ in pts]
        label = f"{p} ({fam})" if len(families) > 1 else p
        s = [st.success for _, st in pts]
        a1.plot(x, [v[0] for v in s], ls, marker="o", ms=3, color=col[p], label=label)
        a1.fill_between(x, [v[1] for v in s], [v[2] for v in s], color=col[p], alpha=0.15, lw=0)
        r = [_spread(st, "runtime", st.runtime) for _, st in pts]
        a2.plot(x, [v[0] * 1e3 for v in r], ls, marker="o", ms=3, color=col[p], label=label)
        a2.fill_between(x, [v[1] * 1e3 for v in r], [v[2] * 1e3 for v in r], color=col[p], alpha=0.15, lw=0)
    for fam in families:
        # the oracle's feasible share is the ceiling of any planner's success
        pts = next(v for (_, f), v in sorted(series.items()) if f == fam)
        feas = [(x, st.feasible / st.n) for x, st in pts if st.n]
        if feas and any(st.feasible for _, st in pts):
            ls = styles[families.index(fam) % len(styles)]
            a1.plot(
                [f[0] for f in feas], [f[1] for f in feas], ls, color="grey", lw=1, label=f"feasible ({fam})"
            )
    for ax in (a1, a2):
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
        if logx:
            ax.set_xscale("log", base=2)
    a1.set_ylabel("success rate (Wilson 95 %)")
    a1.set_ylim(-0.03, 1.03)
    a2.set_ylabel("run time per structure (ms, median, quartiles)")
    a2.set_ylim(bottom=0)
    handles, labels = a1.get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(0.99, 0.95), fontsize=7, frameon=False)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0, 0.99, 1))
    return fig


def case_figure(stats: dict[str, Any], title: str, stem: Path, planners: Sequence[str]) -> list[Path]:
    """``stats[planner]`` = PointStats of one case: success plus per-metric bars."""
    return save(case_fig(stats, title, planners), stem)


def case_fig(stats: dict[str, Any], title: str, planners: Sequence[str]) -> Any:
    """The figure of :func:`case_figure`, not saved: one row per planner (named once, on
    the left), success rate with its Wilson interval, each metric's median with its
    interquartile range."""
    plt = _plt()
    names = [p for p in planners if p in stats and stats[p].n]
    col = _colours(planners)
    rows = max(len(names), 1)
    height = max(3.0, 0.26 * rows + 1.3)
    fig, axes = plt.subplots(
        1, len(CASE_METRICS) + 1, figsize=(1.75 * (len(CASE_METRICS) + 1) + 1.2, height), sharey=True
    )
    y = list(range(len(names)))
    s = [stats[p].success for p in names]
    axes[0].barh(y, [v[0] for v in s], color=[col[p] for p in names])
    axes[0].errorbar([v[0] for v in s], y, xerr=_err(s), fmt="none", ecolor="black", lw=0.8)
    axes[0].set_title("success rate", fontsize=8)
    axes[0].set_xlim(0, 1.05)
    for ax, (m, label) in zip(axes[1:], CASE_METRICS, strict=True):
        scale = 1e3 if m == "runtime_s" else 1.0
        vals = [tuple(v * scale for v in _spread(stats[p], m, stats[p].metrics[m])) for p in names]
        mid = [0 if math.isnan(v[0]) else v[0] for v in vals]
        ax.barh(y, mid, color=[col[p] for p in names])
        ax.errorbar(mid, y, xerr=_err(vals), fmt="none", ecolor="black", lw=0.8)
        ax.set_title(label, fontsize=8)
        ax.set_xlim(left=0)
    axes[0].set_yticks(y, names, fontsize=7)
    axes[0].invert_yaxis()
    for ax in axes:
        ax.tick_params(axis="x", labelsize=6)
        ax.xaxis.get_major_locator().set_params(nbins=3)
    fig.suptitle(title + " (bars: median, lines: quartiles; success: Wilson 95 %)", fontsize=9)
    fig.tight_layout()
    return fig


def _err(vals: Sequence[tuple[float, float, float]]) -> list[list[float]]:
    lo = [0.0 if math.isnan(m) else max(0.0, m - a) for m, a, _ in vals]
    hi = [0.0 if math.isnan(m) else max(0.0, b - m) for m, _, b in vals]
    return [lo, hi]


def summary_figure(
    table: dict[str, dict[str, dict[str, float]]], stem: Path, planners: Sequence[str]
) -> list[Path]:
    """``table[structure][planner][metric]`` = mean over that structure's cases; each
    metric normalised by its largest value among the planners (the paper's Fig. 7)."""
    return save(summary_fig(table, planners), stem)


def summary_fig(table: dict[str, dict[str, dict[str, float]]], planners: Sequence[str]) -> Any:
    """The figure of :func:`summary_figure`, not saved; one legend right of the axes."""
    plt = _plt()
    structures = list(table)
    col = _colours(planners)
    fig, axes = plt.subplots(1, len(structures), figsize=(6.5 * len(structures), 3.8), squeeze=False)
    metrics = [m for m, _ in CASE_METRICS]
    for ax, st in zip(axes[0], structures, strict=True):
        names = [p for p in planners if p in table[st]]
        width = 0.8 / max(len(names), 1)
        for i, p in enumerate(names):
            vals = []
            for m in metrics:
                top = max((table[st][q].get(m, math.nan) for q in names), default=math.nan)
                v = table[st][p].get(m, math.nan)
                vals.append(v / top if top and math.isfinite(top) and math.isfinite(v) else 0.0)
            ax.bar([j + i * width for j in range(len(metrics))], vals, width, color=col[p], label=p)
        ax.set_xticks(
            [j + 0.4 - width / 2 for j in range(len(metrics))],
            [lb for _, lb in CASE_METRICS],
            fontsize=7,
            rotation=20,
        )
        ax.set_ylabel("metric / largest among planners (lower is better)", fontsize=7)
        ax.set_title(f"{st} structures", fontsize=9)
    handles, labels = axes[0][0].get_legend_handles_labels()
    right = 0.86 if len(structures) < 2 else 0.93  # the axes end here, the legend starts here
    fig.tight_layout(rect=(0, 0, right, 1))
    fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(right, 0.95), fontsize=7, frameon=False)
    return fig


def example_figure(scene: Any, results: dict[str, Any], title: str, stem: Path) -> list[Path]:
    """One scene (obstacles with their clearance zones) and each planner's path."""
    plt = _plt()
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle, Rectangle

    n = len(results)
    cols = min(n, 4)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols, 3.4 * rows), squeeze=False)
    c = scene.effective_clearance
    circles = scene.circles_array()
    for ax in axes.ravel():
        ax.axis("off")
    for ax, (name, r) in zip(axes.ravel(), results.items(), strict=False):
        ax.axis("on")
        ax.add_patch(Rectangle((0, 0), scene.workspace.width, scene.workspace.height, fill=False, lw=0.8))
        if len(circles):
            ax.add_collection(
                PatchCollection(
                    [Circle((x, y), rad + c) for x, y, rad in circles],
                    facecolor="tab:red",
                    alpha=0.12,
                    edgecolor="none",
                )
            )
            ax.plot(circles[:, 0], circles[:, 1], "k.", ms=1.5)
        for leg in r.legs:
            if leg.status == "exact" and len(leg.points):
                ax.plot(leg.points[:, 0], leg.points[:, 1], "-", color="tab:blue", lw=1.2)
            else:
                ax.plot(
                    [leg.start[0], leg.goal[0]], [leg.start[1], leg.goal[1]], "--", color="tab:orange", lw=0.8
                )
        v = scene.vertices_array()
        ax.plot(v[:, 0], v[:, 1], "o", color="tab:green", ms=3)
        m = r.metrics
        extra = f"\nrmse {m['rmse']:.1f} mm, rough {m['roughness']:.1f} deg" if r.status == "exact" else ""
        ax.set_title(f"{name}: {r.status}{extra}", fontsize=7)
        ax.set_aspect("equal")
        ax.set_xlim(0, scene.workspace.width)
        ax.set_ylim(0, scene.workspace.height)
        ax.tick_params(labelsize=6)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return save(fig, stem)
