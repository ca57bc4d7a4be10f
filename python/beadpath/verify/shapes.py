"""Moves (segments and arcs) as flat arrays, measured against points and segments.

A segment of zero length is its point; an arc is centre, radius, start angle and signed
sweep in radians (:class:`~beadpath.verify.model.VArc`), its end points computed from those.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from beadpath.verify.distance import (
    arc_arc,
    arc_boxes,
    arc_segment,
    point_arc,
    point_segment,
    segment_segment,
)
from beadpath.verify.model import VArc

__all__ = ["Shapes"]

_Pt = tuple[float, float]


@dataclass(frozen=True)
class Shapes:
    """``n`` shapes: start ``(x0, y0)``, end ``(x1, y1)``, and where ``arc`` is true the arc
    ``cx, cy, r, start, sweep`` (zeros elsewhere)."""

    x0: np.ndarray
    y0: np.ndarray
    x1: np.ndarray
    y1: np.ndarray
    arc: np.ndarray
    cx: np.ndarray
    cy: np.ndarray
    r: np.ndarray
    start: np.ndarray
    sweep: np.ndarray

    @classmethod
    def of(cls, items: Sequence[tuple[_Pt, _Pt, VArc | None]]) -> Shapes:
        """Shapes from ``(start, end, arc or None)`` triples (only x and y are read)."""
        ends = np.array([(*s[:2], *e[:2]) for s, e, _ in items], dtype=np.float64).reshape(-1, 4)
        zero = (0.0, 0.0, 0.0, 0.0, 0.0)
        arcs = [zero if a is None else (a.cx, a.cy, a.r, a.start, a.sweep) for _, _, a in items]
        arcs = np.array(arcs, dtype=np.float64).reshape(-1, 5)
        is_arc = np.array([a is not None for _, _, a in items], dtype=bool)
        return cls(*ends.T, is_arc, *arcs.T)

    def __len__(self) -> int:
        """The number of shapes."""
        return len(self.x0)

    def boxes(self) -> np.ndarray:
        """Exact bounding boxes ``(n, 4)``: ``xmin, ymin, xmax, ymax`` (arcs by their extent)."""
        out = np.column_stack(
            [
                np.minimum(self.x0, self.x1),
                np.minimum(self.y0, self.y1),
                np.maximum(self.x0, self.x1),
                np.maximum(self.y0, self.y1),
            ]
        )
        a = self.arc
        out[a] = arc_boxes(self.cx[a], self.cy[a], self.r[a], self.start[a], self.sweep[a])
        return out

    def _by_kind(
        self,
        si: np.ndarray,
        line: Callable[[np.ndarray, np.ndarray], np.ndarray],
        arc: Callable[[np.ndarray, np.ndarray], np.ndarray],
    ) -> np.ndarray:
        """``line(shape indices, pair mask)`` for the segment pairs, ``arc(...)`` for the arcs."""
        out = np.empty(len(si))
        is_arc = self.arc[si]
        for mask, fn in ((~is_arc, line), (is_arc, arc)):
            if mask.any():
                out[mask] = fn(si[mask], mask)
        return out

    def _segment(self, s: np.ndarray) -> tuple[np.ndarray, ...]:
        return self.x0[s], self.y0[s], self.x1[s], self.y1[s]

    def _arc(self, s: np.ndarray) -> tuple[np.ndarray, ...]:
        return self.cx[s], self.cy[s], self.r[s], self.start[s], self.sweep[s]

    def point_distance(self, si: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
        """Exact distance from shape ``si[k]`` to the point ``(px[k], py[k])``."""
        return self._by_kind(
            si,
            lambda s, m: point_segment(px[m], py[m], *self._segment(s)),
            lambda s, m: point_arc(px[m], py[m], *self._arc(s)),
        )

    def segment_distance(self, si: np.ndarray, ax, ay, bx, by) -> np.ndarray:
        """Exact distance from shape ``si[k]`` to the segment ``(ax, ay)-(bx, by)[k]``."""
        return self._by_kind(
            si,
            lambda s, m: segment_segment(*self._segment(s), ax[m], ay[m], bx[m], by[m]),
            lambda s, m: arc_segment(*self._arc(s), ax[m], ay[m], bx[m], by[m]),
        )

    def shape_distance(self, si: np.ndarray, other: Shapes, oi: np.ndarray) -> np.ndarray:
        """Exact distance from shape ``si[k]`` to shape ``oi[k]`` of ``other``, for every k."""
        si, oi = np.asarray(si, np.int64), np.asarray(oi, np.int64)
        out = np.empty(len(si))
        mine, theirs = self.arc[si], other.arc[oi]
        seg = ~theirs
        if seg.any():
            o = oi[seg]
            out[seg] = self.segment_distance(si[seg], other.x0[o], other.y0[o], other.x1[o], other.y1[o])
        flip = theirs & ~mine
        if flip.any():
            s = si[flip]
            out[flip] = arc_segment(*other._arc(oi[flip]), self.x0[s], self.y0[s], self.x1[s], self.y1[s])
        both = theirs & mine
        if both.any():
            out[both] = arc_arc(*self._arc(si[both]), *other._arc(oi[both]))
        return out
