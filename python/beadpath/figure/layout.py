"""Where a figure's parts go on the page: the axes (equal aspect, mm to pixels), their
ticks and labels, the legend and the scale bar right of the axes (over no data), the
title above. Sizes follow matplotlib's defaults at the figure's dpi (a point is
``dpi / 72`` pixels), so the figures look as they did when matplotlib drew them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from beadpath.figure.marks import RGBA, Area, Discs, Drawing, Stroke
from beadpath.plotmarks import nice_length

__all__ = ["BLACK", "Frame", "LegendEntry", "axes", "frame", "legend", "scale_bar", "ticks", "title"]

BLACK: RGBA = (0.0, 0.0, 0.0, 1.0)


@dataclass(frozen=True)
class Frame:
    """The axes box ``box`` (x0, y0, x1, y1 page pixels, y down) showing the scene's
    ``view`` (x0, y0, x1, y1 mm) at ``scale`` pixels per mm, y up; ``pt`` pixels per point."""

    box: tuple[float, float, float, float]
    view: tuple[float, float, float, float]
    scale: float
    pt: float

    def px(self, xy: np.ndarray | Sequence[float]) -> np.ndarray:
        """Scene points ``xy`` ((n, 2) or (2,) mm) as page pixels."""
        a = np.asarray(xy, np.float64)
        out = np.empty_like(a)
        out[..., 0] = self.box[0] + (a[..., 0] - self.view[0]) * self.scale
        out[..., 1] = self.box[3] - (a[..., 1] - self.view[1]) * self.scale
        return out

    def contains(self, x: float, y: float) -> bool:
        """True when scene point (x, y) lies in the view."""
        return self.view[0] <= x <= self.view[2] and self.view[1] <= y <= self.view[3]


def frame(
    view: tuple[float, float, float, float], area: tuple[float, float, float, float], dpi: float
) -> Frame:
    """The largest equal-aspect axes box for ``view`` (mm) inside ``area`` (page pixels),
    centred in it (matplotlib's ``set_aspect("equal")`` with the default anchor)."""
    vw, vh = max(view[2] - view[0], 1e-9), max(view[3] - view[1], 1e-9)
    aw, ah = area[2] - area[0], area[3] - area[1]
    s = min(aw / vw, ah / vh)
    w, h = vw * s, vh * s
    x0, y0 = area[0] + (aw - w) / 2, area[1] + (ah - h) / 2
    return Frame((x0, y0, x0 + w, y0 + h), view, s, dpi / 72.0)


def ticks(lo: float, hi: float, length_px: float) -> list[float]:
    """Round tick values in [lo, hi]: steps of 1, 2, 2.5 or 5 x 10^k, as many as fit one
    per ~45 pixels (at most 10)."""
    span = hi - lo
    if not (span > 0 and math.isfinite(span)):
        return []
    most = max(3, min(10, int(length_px / 45)))
    k = math.floor(math.log10(span / most))
    for m in (1, 2, 2.5, 5, 10, 20):
        step = m * 10.0**k
        first = math.ceil(lo / step - 1e-9)
        last = math.floor(hi / step + 1e-9)
        if last - first + 1 <= most:
            return [round(i * step, 10) for i in range(first, last + 1)]
    return [lo, hi]


def _tick_label(v: float) -> str:
    return f"{v:g}" if abs(v) < 1e6 else f"{v:.3g}"


def axes(d: Drawing, f: Frame, xlabel: str = "x (mm)", ylabel: str = "y (mm)") -> None:
    """The axes' outline, ticks outwards with their labels, and the axis labels."""
    pt = f.pt
    x0, y0, x1, y1 = f.box
    lay = d.layer(BLACK, clip=False)
    e = 0.8 * pt  # the outline: four bars inside the box (a ring with a hole costs a mask)
    bars = ((x0, y0, x1, y0 + e), (x0, y1 - e, x1, y1), (x0, y0, x0 + e, y1), (x1 - e, y0, x1, y1))
    for a, b, c, dd in bars:
        lay.marks.append(Area((np.array([[a, b], [c, b], [c, dd], [a, dd]]),)))
    size, tick = 10 * pt, 3.5 * pt
    for v in ticks(f.view[0], f.view[2], x1 - x0):
        x = f.px([v, f.view[1]])[0]
        lay.marks.append(Area((np.array([[x - 0.4 * pt, y1], [x + 0.4 * pt, y1], [x + 0.4 * pt, y1 + tick],
                                         [x - 0.4 * pt, y1 + tick]]),)))  # fmt: skip
        d.text(x, y1 + tick + 3.5 * pt, _tick_label(v), size, align="middle", valign="top")
    widest = 0
    for v in ticks(f.view[1], f.view[3], y1 - y0):
        y = f.px([f.view[0], v])[1]
        lay.marks.append(Area((np.array([[x0 - tick, y - 0.4 * pt], [x0, y - 0.4 * pt], [x0, y + 0.4 * pt],
                                         [x0 - tick, y + 0.4 * pt]]),)))  # fmt: skip
        label = _tick_label(v)
        widest = max(widest, len(label))
        d.text(x0 - tick - 3.5 * pt, y, label, size, align="end", valign="middle")
    d.text((x0 + x1) / 2, y1 + tick + 3.5 * pt + 1.35 * size, xlabel, size, align="middle", valign="top")
    # left of the widest tick label (its width estimated: digits are about 0.6 em wide)
    left = x0 - tick - 3.5 * pt - 0.6 * size * widest - 4 * pt
    d.text(left - 1.1 * size, (y0 + y1) / 2, ylabel, size, align="middle", valign="top", rotate=90)


def title(d: Drawing, f: Frame, lines: Sequence[str]) -> None:
    """``lines`` centred above the axes (12 points, the last line 6 points above them)."""
    size = 12 * f.pt
    x = (f.box[0] + f.box[2]) / 2
    y = f.box[1] - 6 * f.pt - 0.25 * size
    for line in reversed(lines):
        d.text(x, y, line, size, align="middle", valign="baseline")
        y -= 1.2 * size


@dataclass(frozen=True)
class LegendEntry:
    """A legend row: its ``label`` and how its sample looks: a ``line`` (``width`` points,
    ``dash`` or not), a ``marker`` (a disc) or a ``patch`` (a filled box, with an
    outline of ``edge`` when given), a ``square`` marker, in ``colour``; ``kind``
    ``none`` has no sample."""

    label: str
    kind: Literal["line", "marker", "square", "patch", "none"]
    colour: RGBA = BLACK
    width: float = 1.5
    dash: bool = False
    edge: RGBA | None = None
    dash_pattern: tuple[float, ...] | None = None


def legend(d: Drawing, f: Frame, entries: Sequence[LegendEntry], size_pt: float = 8) -> float:
    """The legend of ``entries`` right of the axes, its top at theirs (matplotlib's
    ``loc="upper left", bbox_to_anchor=(1.01, 1)`` without a frame); return its bottom
    (page pixels)."""
    pt = f.pt
    size = size_pt * pt
    x = f.box[2] + 0.01 * (f.box[2] - f.box[0]) + 0.4 * size
    y = f.box[1] + 0.4 * size + 0.5 * size
    handle = 2.0 * size
    for e in entries:
        a, b = np.array([x, y]), np.array([x + handle, y])
        if e.kind == "line":
            dash = e.dash_pattern or ((3.7, 1.6) if e.dash else None)
            dash = tuple(v * e.width * pt for v in dash) if dash else None
            d.layer(e.colour, Stroke(np.vstack((a, b)), e.width * pt, dash=dash), clip=False)
        elif e.kind == "marker":
            d.layer(e.colour, Discs(((a + b) / 2)[None], np.array([3 * pt])), clip=False)
        elif e.kind == "square":
            c, r = (a + b) / 2, 2 * pt
            square = c + r * np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
            d.layer(e.colour, Area((square,)), clip=False)
        elif e.kind == "patch":
            h = 0.7 * size
            rect = np.array([[a[0], y - h / 2], [b[0], y - h / 2], [b[0], y + h / 2], [a[0], y + h / 2]])
            d.layer(e.colour, Area((rect,)), clip=False)
            if e.edge is not None:
                d.layer(e.edge, Stroke(rect, 0.4 * pt, closed=True), clip=False)
        d.text(x + handle + 0.8 * size, y, e.label, size, valign="middle")
        y += 1.5 * size
    return y


def scale_bar(d: Drawing, f: Frame) -> float:
    """A bar of a round length (:func:`~beadpath.plotmarks.nice_length` of the view's
    width) right of the axes at their foot, its length written below it; return the
    length (mm)."""
    length = nice_length(f.view[2] - f.view[0])
    label = f"{length / 1000:g} m" if length >= 1000 else f"{length:g} mm"
    pt, size = f.pt, 8 * f.pt
    x = f.box[2] + 0.02 * (f.box[2] - f.box[0]) + 0.3 * size
    y = f.box[3] - 0.3 * size - 1.2 * size - 3 * pt
    bar = np.array([[x, y], [x + length * f.scale, y]])
    d.layer(BLACK, Stroke(bar, 1.0 * pt), clip=False)
    d.text(x + length * f.scale / 2, y + 3 * pt, label, size, align="middle", valign="top")
    return length
