"""What a person needs to read a figure of a site (issue 18, part 6): a scale bar, the
obstacles' ids (the numbers errors cite: ``obstacle 56``), the bead's footprint, and a
legend placed where it covers no data. matplotlib is imported by the callers
(:mod:`beadpath.plot`); nothing here imports it at module level.

- :func:`scale_bar`: a bar of a round length (1, 2 or 5 x 10^k mm, about a fifth of the
  view) right of the axes at their foot, where it covers no data;
- :func:`obstacle_ids`: each obstacle's scene id (``beadpath scene info``'s numbering:
  circles, polygons, regions, polylines, rasters) next to it, at most :data:`MAX_IDS`
  (beyond that every k-th, and the figure says so);
- :func:`bead_footprint`: a path drawn as wide as the bead, in data units;
- :func:`legend_outside`: the legend right of the axes (never over the data).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from beadpath.scene import Scene

__all__ = ["MAX_IDS", "bead_footprint", "legend_outside", "nice_length", "obstacle_ids", "scale_bar"]

#: Most obstacle ids written in one figure (beyond it, every k-th).
MAX_IDS = 150


def nice_length(span: float) -> float:
    """A round length (1, 2 or 5 x 10^k) near a fifth of ``span`` (mm)."""
    if not (span > 0 and math.isfinite(span)):
        return 1.0
    target = span / 5
    k = math.floor(math.log10(target))
    for m in (5, 2, 1):
        if m * 10**k <= target:
            return float(m * 10**k)
    return float(10**k)


def scale_bar(ax: Any, span: float | None = None) -> Any:
    """Draw a scale bar of :func:`nice_length` (of ``span``, default the view's width), in
    data units (mm), right of the axes at their foot (below the legend: it covers no
    data); return its artist."""
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    x0, x1 = ax.get_xlim()
    length = nice_length(span if span is not None else abs(x1 - x0))
    label = f"{length / 1000:g} m" if length >= 1000 else f"{length:g} mm"
    bar = AnchoredSizeBar(
        ax.transData, length, label, "lower left", pad=0.3, borderpad=0.0, sep=3, frameon=False,
        size_vertical=0, fontproperties={"size": 8}, color="black",
        bbox_to_anchor=(1.02, 0.0), bbox_transform=ax.transAxes,
    )  # fmt: skip
    bar.set_zorder(8)
    ax.add_artist(bar)
    return bar


def _anchors(scene: Scene) -> list[tuple[int, float, float, float]]:
    """``(id, x, y, size)`` of each obstacle: where its id is written and how big it is."""
    o = scene.obstacles
    out: list[tuple[int, float, float, float]] = []
    k = 0
    for x, y, r in np.asarray(o.circles, np.float64).reshape(-1, 3):
        out.append((k, float(x), float(y), float(r)))
        k += 1
    for poly in o.polygons:
        p = np.asarray(poly, np.float64)
        out.append((k, float(p[:, 0].mean()), float(p[:, 1].mean()), float(np.ptp(p, axis=0).max()) / 2))
        k += 1
    for reg in o.regions:
        p = np.asarray(reg.outer, np.float64)
        out.append((k, float(p[:, 0].mean()), float(p[:, 1].mean()), float(np.ptp(p, axis=0).max()) / 2))
        k += 1
    for pl in o.polylines:
        p = np.asarray(pl.points, np.float64)
        mid = p[len(p) // 2]
        out.append((k, float(mid[0]), float(mid[1]), float(pl.width) / 2))
        k += 1
    for r in o.rasters:
        out.append((k, float(r.origin[0]), float(r.origin[1]), 0.0))
        k += 1
    return out


def obstacle_ids(ax: Any, scene: Scene, keep: Sequence[bool] | None = None) -> int:
    """Write each obstacle's scene id beside it (up and right of a disc, on a polygon's
    centre), for the obstacles ``keep`` says (default all) whose anchor lies in the view
    (call it once the limits are set); at most :data:`MAX_IDS`
    labels (every k-th beyond). Return how many were written."""
    anchors = _anchors(scene)
    if keep is not None:
        anchors = [a for a, k in zip(anchors, keep, strict=True) if k]
    # only the obstacles in view, decided here once (matplotlib would test each label's
    # point against the axes at every draw)
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    anchors = [a for a in anchors if x0 <= a[1] <= x1 and y0 <= a[2] <= y1]
    step = max(1, math.ceil(len(anchors) / MAX_IDS))
    n = 0
    for i, (k, x, y, size) in enumerate(anchors):
        if i % step:
            continue
        d = size / math.sqrt(2)
        ax.annotate(
            str(k), (x + d, y + d), textcoords="offset points", xytext=(2, 2), fontsize=7, color="#333333",
            zorder=7, bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.7},
            annotation_clip=False,
        )  # fmt: skip
        n += 1
    if step > 1:
        ax.text(
            0.99, 0.01, f"ids: every {step}th of {len(anchors)} obstacles", transform=ax.transAxes,
            ha="right", va="bottom", fontsize=7, color="#333333", zorder=8,
        )  # fmt: skip
    return n


def bead_footprint(ax: Any, xy: np.ndarray, width: float, colour: Any, alpha: float = 0.25) -> Any:
    """Draw the path ``xy`` (n, 2) as wide as the bead (``width`` mm, in data units, round
    ends and joins) beneath its centre line; return the artist."""
    from matplotlib.collections import PathCollection
    from matplotlib.path import Path as MplPath

    from beadpath.plot import _data_width_collection

    path = MplPath(np.asarray(xy, np.float64))
    coll = _data_width_collection(
        [path], np.array([width]), facecolors="none", edgecolors=[colour], alpha=alpha, zorder=3.5
    )
    assert isinstance(coll, PathCollection)
    ax.add_collection(coll, autolim=False)
    return coll


def legend_outside(ax: Any, handles: list[Any], fontsize: float = 8) -> Any:
    """The legend of ``handles`` right of ``ax``, outside the data."""
    return ax.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=fontsize, frameon=False
    )
