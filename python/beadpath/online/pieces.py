"""A path as pieces the nozzle runs along: each a :class:`~beadpath.toolpath.Line` or
:class:`~beadpath.toolpath.Arc` with the structure's leg it belongs to; cut at a length
(the nozzle's position, the end of the committed look-ahead), measured, sampled for the
sensor and packed for the core.

A cut keeps the geometry: the first part of a line ends at the point the core would
compute, the second starts there; an arc is cut in its sweep (same centre and radius).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from beadpath.toolpath import Arc, Element, Line, Point2

__all__ = ["Piece", "cut", "end_of", "heading_at", "length_of", "pack", "sample", "split", "start_of"]

#: An element of the path and the index of the structure's leg it prints.
Piece = tuple[Element, int]

#: Cuts closer than this to an element's end (mm) are taken at the end.
CUT_EPS = 1e-9


def start_of(e: Element) -> Point2:
    """The element's first point."""
    return e.start if isinstance(e, Line) else e.point(0.0)


def end_of(e: Element) -> Point2:
    """The element's last point."""
    return e.end if isinstance(e, Line) else e.point(1.0)


def heading_at(e: Element, t: float) -> float:
    """The direction of travel (radians) at fraction ``t`` of the element."""
    if isinstance(e, Line):
        return math.atan2(e.end[1] - e.start[1], e.end[0] - e.start[0])
    a = e.start + t * e.sweep
    return a + (math.pi / 2 if e.sweep > 0 else -math.pi / 2)


def split(e: Element, d: float) -> tuple[Element | None, Element | None]:
    """``e`` cut ``d`` mm from its start: the part before and the part after (``None``
    when empty)."""
    n = e.length
    if d <= CUT_EPS:
        return None, e
    if d >= n - CUT_EPS:
        return e, None
    t = d / n
    if isinstance(e, Line):
        (x0, y0), (x1, y1) = e.start, e.end
        p = (x0 + t * (x1 - x0), y0 + t * (y1 - y0))
        return Line(e.start, p), Line(p, e.end)
    a = e.sweep * t
    return Arc(e.cx, e.cy, e.r, e.start, a), Arc(e.cx, e.cy, e.r, e.start + a, e.sweep - a)


def cut(pieces: Sequence[Piece], d: float) -> tuple[list[Piece], list[Piece]]:
    """The first ``d`` mm of ``pieces`` and the rest."""
    head: list[Piece] = []
    left = d
    for k, (e, leg) in enumerate(pieces):
        n = e.length
        if left >= n - CUT_EPS:
            head.append((e, leg))
            left -= n
            continue
        first, second = split(e, left)
        if first is not None:
            head.append((first, leg))
        tail = [(second, leg)] if second is not None else []
        return head, tail + list(pieces[k + 1 :])
    return head, []


def length_of(pieces: Sequence[Piece]) -> float:
    """The length of the pieces (mm)."""
    return float(sum(e.length for e, _ in pieces))


def pack(elements: Sequence[Element]) -> np.ndarray:
    """The elements as the binding's packed rows (``[kind, a, b, c, d, e]``, see
    :func:`beadpath.toolpath.element_from_row`)."""
    out = np.zeros((len(elements), 6), dtype=np.float64)
    for i, e in enumerate(elements):
        if isinstance(e, Line):
            out[i] = (0.0, e.start[0], e.start[1], e.end[0], e.end[1], 0.0)
        else:
            out[i] = (1.0 if e.ccw else 2.0, e.cx, e.cy, e.r, e.start_angle, e.end_angle)
    return out


def sample(pieces: Sequence[Piece], step: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points along the pieces at most ``step`` mm apart (every element's ends
    included): ``(points (k, 2), headings (k,) radians, lengths (k,) from the start)``."""
    pts: list[np.ndarray] = []
    heads: list[np.ndarray] = []
    ss: list[np.ndarray] = []
    s0 = 0.0
    for e, _ in pieces:
        n = e.length
        k = max(1, math.ceil(n / step))
        t = np.linspace(0.0, 1.0, k + 1)
        if isinstance(e, Line):
            (x0, y0), (x1, y1) = e.start, e.end
            xy = np.column_stack((x0 + t * (x1 - x0), y0 + t * (y1 - y0)))
            h = np.full(t.shape, heading_at(e, 0.0))
        else:
            a = e.start + t * e.sweep
            xy = np.column_stack((e.cx + e.r * np.cos(a), e.cy + e.r * np.sin(a)))
            h = a + (math.pi / 2 if e.sweep > 0 else -math.pi / 2)
        pts.append(xy)
        heads.append(h)
        ss.append(s0 + t * n)
        s0 += n
    if not pts:
        return np.zeros((0, 2)), np.zeros(0), np.zeros(0)
    return np.concatenate(pts), np.concatenate(heads), np.concatenate(ss)
