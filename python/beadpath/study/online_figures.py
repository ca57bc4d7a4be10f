"""The online study's figures (matplotlib through :mod:`beadpath.study.figures`; PNG and
SVG side by side), drawn from stored rows:

- :func:`online_sweep_figure`: success rate, re-plans per print and competitive ratio
  against an online sweep's axis, one line per planner and strategy;
- :func:`online_ratio_figure`: the competitive ratio's distribution per planner and
  strategy, as quantile boxes and as an ECDF;
- :func:`online_latency_figure`: each trial's median and largest re-plan time per
  planner and strategy.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from beadpath.study.analysis import wilson
from beadpath.study.figures import _colours, _plt, save

__all__ = ["online_latency_figure", "online_ratio_figure", "online_sweep_figure"]

#: Line styles per strategy (the label's part in brackets); colours per planner, in the
#: order of their names (the same planner has the same colour in every figure).
_STYLES = {"unclear": "-", "always": "--"}


def _planner(label: str) -> str:
    return label.split(" (", 1)[0]


def _style(label: str) -> str:
    return _STYLES.get(label.rsplit("(", 1)[-1].rstrip(")"), ":")


def _finite(rows: list[dict[str, Any]], col: str) -> list[float]:
    return [float(r[col]) for r in rows if r.get(col) is not None and math.isfinite(float(r[col]))]


def online_sweep_figure(
    series: dict[str, list[tuple[float, list[dict[str, Any]]]]],
    xlabel: str,
    xticks: Sequence[tuple[float, str]],
    title: str,
    stem: Path,
) -> list[Path]:
    """``series[label]`` = [(x, rows)] sorted by x: success (Wilson band), mean re-plans
    and the competitive ratio's median (25-75 % band)."""
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    fig.subplots_adjust(wspace=0.32)
    col = _colours(sorted({_planner(k) for k in series}))
    for label, pts in sorted(series.items()):
        c, ls = col[_planner(label)], _style(label)
        x = [v for v, _ in pts]
        s = [wilson(sum(r["status"] == "exact" for r in rows), len(rows)) for _, rows in pts]
        axes[0].plot(x, [v[0] for v in s], ls, marker="o", ms=3, color=c, label=label)
        axes[0].fill_between(x, [v[1] for v in s], [v[2] for v in s], color=c, alpha=0.12, lw=0)
        rp = [np.mean(_finite(rows, "online_replans") or [math.nan]) for _, rows in pts]
        axes[1].plot(x, rp, ls, marker="o", ms=3, color=c, label=label)
        q = [
            np.quantile(v, (0.25, 0.5, 0.75)) if (v := _finite(rows, "online_ratio")) else [math.nan] * 3
            for _, rows in pts
        ]
        axes[2].plot(x, [v[1] for v in q], ls, marker="o", ms=3, color=c, label=label)
        axes[2].fill_between(x, [v[0] for v in q], [v[2] for v in q], color=c, alpha=0.12, lw=0)
    for ax in axes:
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
        if xticks:
            ax.set_xticks([t for t, _ in xticks], [s for _, s in xticks])
    axes[0].set_ylabel("completed (Wilson 95 %)")
    axes[0].set_ylim(-0.03, 1.03)
    axes[1].set_ylabel("re-plans per print (mean)")
    axes[2].set_ylabel("competitive ratio (median, 25-75 %)")
    axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(title, fontsize=10)
    return save(fig, stem)


def _boxes(ax: Any, data: list[list[float]], colours: list[Any]) -> None:
    """Quantile boxes: 25-75 % box, median line, 5-95 % whiskers, the rest as dots."""
    for i, v in enumerate(data):
        if not v:
            continue
        q05, q25, q50, q75, q95 = np.quantile(v, (0.05, 0.25, 0.5, 0.75, 0.95))
        c = colours[i]
        ax.add_patch(_plt().Rectangle((i - 0.3, q25), 0.6, max(q75 - q25, 1e-12), fc=c, alpha=0.35, ec=c))
        ax.plot([i - 0.3, i + 0.3], [q50, q50], color=c, lw=2)
        ax.plot([i, i], [q05, q25], color=c, lw=1)
        ax.plot([i, i], [q75, q95], color=c, lw=1)
        out = [y for y in v if y < q05 or y > q95]
        ax.plot([i] * len(out), out, ".", color=c, ms=3)


def online_ratio_figure(ratios: dict[str, list[float]], stem: Path) -> list[Path]:
    """``ratios[label]`` = the competitive ratios of a planner and strategy: quantile
    boxes (left) and the ECDF (right)."""
    plt = _plt()
    labels = list(ratios)
    col = _colours(sorted({_planner(k) for k in labels}))
    colours = [col[_planner(k)] for k in labels]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.4))
    _boxes(a1, [ratios[k] for k in labels], colours)
    a1.set_xticks(range(len(labels)), labels, rotation=30, ha="right", fontsize=8)
    a1.set_xlim(-0.6, len(labels) - 0.4)
    a1.set_ylabel("competitive ratio (printed / offline length)")
    a1.grid(alpha=0.3, axis="y")
    for k, c in zip(labels, colours, strict=True):
        v = np.sort(ratios[k])
        if len(v):
            a2.step(v, np.arange(1, len(v) + 1) / len(v), where="post", color=c, ls=_style(k), label=k)
    a2.set_xlabel("competitive ratio")
    a2.set_ylabel("share of completed prints <= ratio")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=7, loc="lower right")
    fig.suptitle("Competitive ratio of the online prints", fontsize=10)
    return save(fig, stem)


def online_latency_figure(latencies: dict[str, tuple[list[float], list[float]]], stem: Path) -> list[Path]:
    """``latencies[label]`` = (each trial's median, each trial's largest) re-plan time
    (s), drawn in ms on a log scale as quantile boxes."""
    plt = _plt()
    labels = list(latencies)
    col = _colours(sorted({_planner(k) for k in labels}))
    colours = [col[_planner(k)] for k in labels]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.4), sharey=True)
    for ax, j, name in ((axes[0], 0, "median re-plan per print"), (axes[1], 1, "largest re-plan per print")):
        _boxes(ax, [[1e3 * x for x in latencies[k][j] if x > 0] for k in labels], colours)
        ax.set_xticks(range(len(labels)), labels, rotation=30, ha="right", fontsize=8)
        ax.set_xlim(-0.6, len(labels) - 0.4)
        ax.set_yscale("log")
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3, axis="y", which="both")
    axes[0].set_ylabel("re-plan latency (ms)")
    fig.suptitle("Re-plan latency", fontsize=10)
    return save(fig, stem)
