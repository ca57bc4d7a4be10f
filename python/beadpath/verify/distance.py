"""Exact planar distances between points, segments and circular arcs, vectorised over pairs.

The verifier's own geometry, written without the core: each function takes numpy arrays
that broadcast against each other (one entry per pair, e.g. one move against one
obstacle edge) and returns the exact Euclidean distance of every pair, in floating point.

How each distance is found (every candidate is the length of a real pair of points, one
on each shape, so the least candidate is the distance once the set holds the minimiser):

- point to segment: to the foot of the perpendicular, clamped to the segment;
- segment to segment: 0 when they cross (strict orientation signs on both sides); else
  the least of the four end-point-to-segment distances (touching and collinear overlaps
  give 0 there);
- point to arc: the radial distance ``| |p - o| - r |`` when the direction of ``p`` from
  the centre ``o`` lies on the sweep, else the nearer end point;
- arc to segment: 0 when the segment meets the arc's circle at a direction on the sweep;
  else the least of: the arc's end points to the segment, the segment's end points to the
  arc, and the one interior critical pair, the foot ``F`` of the centre on the segment
  (when on it) against the arc points ``o +- r n`` (``n`` the segment's unit normal, when
  on the sweep). Both interior means the joining vector is normal to the segment and
  radial to the circle, which only that pair satisfies.

- arc to arc: 0 when the two circles meet at a direction on both sweeps; else the least
  of: each arc's end points to the other arc, and the interior critical pairs, the points
  of both circles on the line of the centres (directions ``phi`` and ``phi + pi``) where
  both lie on their sweeps (a joining vector normal to both circles lies on that line;
  concentric arcs are at ``|r1 - r2|`` wherever their sweeps share a direction, which an
  end point of one then shows).

Directions on a sweep are tested without slack: a point just past an end by rounding is
measured to that end point instead, which gives the same distance to rounding.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "arc_arc",
    "arc_boxes",
    "arc_points",
    "arc_segment",
    "in_sweep",
    "point_arc",
    "point_in_polygon_parity",
    "point_segment",
    "segment_segment",
]

TWO_PI = 2 * np.pi


def in_sweep(angle, start, sweep) -> np.ndarray:
    """True where the direction ``angle`` lies on the sweep from ``start`` by ``sweep``
    (signed radians, ccw > 0; a sweep of 2 pi or more covers every direction)."""
    offset = np.where(sweep >= 0, angle - start, start - angle) % TWO_PI
    return (offset <= np.abs(sweep)) | (np.abs(sweep) >= TWO_PI)


def arc_points(cx, cy, r, angle) -> tuple[np.ndarray, np.ndarray]:
    """The points of the circles ``(cx, cy, r)`` in the directions ``angle`` (radians)."""
    return cx + r * np.cos(angle), cy + r * np.sin(angle)


def point_segment(px, py, ax, ay, bx, by) -> np.ndarray:
    """Distance from the points ``p`` to the segments ``a``-``b`` (a zero-length segment is
    its point)."""
    dx, dy = bx - ax, by - ay
    len2 = dx * dx + dy * dy
    t = ((px - ax) * dx + (py - ay) * dy) / np.where(len2 > 0, len2, 1.0)
    t = np.clip(t, 0.0, 1.0)
    return np.hypot(ax + t * dx - px, ay + t * dy - py)


def _cross(ox, oy, ax, ay, bx, by) -> np.ndarray:
    """The cross product ``(a - o) x (b - o)``: > 0 when ``b`` lies left of ``o -> a``."""
    return (ax - ox) * (by - oy) - (ay - oy) * (bx - ox)


def segment_segment(ax, ay, bx, by, px, py, qx, qy) -> np.ndarray:
    """Distance between the segments ``a``-``b`` and ``p``-``q`` (0 when they meet)."""
    ends = np.minimum(
        np.minimum(point_segment(ax, ay, px, py, qx, qy), point_segment(bx, by, px, py, qx, qy)),
        np.minimum(point_segment(px, py, ax, ay, bx, by), point_segment(qx, qy, ax, ay, bx, by)),
    )
    sides_pq = np.sign(_cross(ax, ay, bx, by, px, py)) * np.sign(_cross(ax, ay, bx, by, qx, qy))
    sides_ab = np.sign(_cross(px, py, qx, qy, ax, ay)) * np.sign(_cross(px, py, qx, qy, bx, by))
    return np.where((sides_pq < 0) & (sides_ab < 0), 0.0, ends)


def point_arc(px, py, cx, cy, r, start, sweep) -> np.ndarray:
    """Distance from the points ``p`` to the arcs (centre, radius, start, signed sweep)."""
    ux, uy = px - cx, py - cy
    radial = np.abs(np.hypot(ux, uy) - r)
    x0, y0 = arc_points(cx, cy, r, start)
    x1, y1 = arc_points(cx, cy, r, start + sweep)
    ends = np.minimum(np.hypot(px - x0, py - y0), np.hypot(px - x1, py - y1))
    return np.where(in_sweep(np.arctan2(uy, ux), start, sweep), radial, ends)


def arc_segment(cx, cy, r, start, sweep, ax, ay, bx, by) -> np.ndarray:
    """Distance between the arcs (centre, radius, start, signed sweep) and the segments
    ``a``-``b`` (0 when they meet; see the module doc for the candidates)."""
    x0, y0 = arc_points(cx, cy, r, start)
    x1, y1 = arc_points(cx, cy, r, start + sweep)
    best = np.minimum(point_segment(x0, y0, ax, ay, bx, by), point_segment(x1, y1, ax, ay, bx, by))
    best = np.minimum(best, point_arc(ax, ay, cx, cy, r, start, sweep))
    best = np.minimum(best, point_arc(bx, by, cx, cy, r, start, sweep))
    dx, dy = bx - ax, by - ay
    len2 = dx * dx + dy * dy
    proper = len2 > 0
    len2 = np.where(proper, len2, 1.0)
    # the segment's line a + t d meets the circle where len2 t^2 + 2 b t + c = 0
    b = dx * (ax - cx) + dy * (ay - cy)
    c = (ax - cx) ** 2 + (ay - cy) ** 2 - r * r
    disc = b * b - len2 * c
    root = np.sqrt(np.maximum(disc, 0.0))
    for t in ((-b - root) / len2, (-b + root) / len2):
        angle = np.arctan2(ay + t * dy - cy, ax + t * dx - cx)
        meets = proper & (disc >= 0) & (t >= 0) & (t <= 1) & in_sweep(angle, start, sweep)
        best = np.where(meets, 0.0, best)
    # the interior critical pair: the centre's foot F on the segment, the arc at o +- r n
    tf = -b / len2
    fx, fy = ax + tf * dx, ay + tf * dy
    length = np.sqrt(len2)
    nx, ny = -dy / length, dx / length
    for side in (1.0, -1.0):
        ok = proper & (tf >= 0) & (tf <= 1) & in_sweep(np.arctan2(side * ny, side * nx), start, sweep)
        d = np.hypot(cx + side * r * nx - fx, cy + side * r * ny - fy)
        best = np.where(ok, np.minimum(best, d), best)
    return best


def arc_arc(cx, cy, r, start, sweep, dx, dy, q, qstart, qsweep) -> np.ndarray:
    """Distance between the arcs ``(cx, cy, r, start, sweep)`` and ``(dx, dy, q, qstart,
    qsweep)`` (0 when they meet; see the module doc for the candidates)."""
    x0, y0 = arc_points(cx, cy, r, start)
    x1, y1 = arc_points(cx, cy, r, start + sweep)
    u0, v0 = arc_points(dx, dy, q, qstart)
    u1, v1 = arc_points(dx, dy, q, qstart + qsweep)
    best = np.minimum(
        np.minimum(
            point_arc(x0, y0, dx, dy, q, qstart, qsweep), point_arc(x1, y1, dx, dy, q, qstart, qsweep)
        ),
        np.minimum(point_arc(u0, v0, cx, cy, r, start, sweep), point_arc(u1, v1, cx, cy, r, start, sweep)),
    )
    ex, ey = dx - cx, dy - cy
    d = np.hypot(ex, ey)
    apart = d > 0
    ds = np.where(apart, d, 1.0)
    # the circles meet at c + a e/d +- h e_perp/d when |r - q| <= d <= r + q
    a = (r * r - q * q + d * d) / (2 * ds)
    h = np.sqrt(np.maximum(r * r - a * a, 0.0))
    meet = apart & (d <= r + q) & (d >= np.abs(r - q))
    for side in (1.0, -1.0):
        px = cx + (a * ex - side * h * ey) / ds
        py = cy + (a * ey + side * h * ex) / ds
        on = in_sweep(np.arctan2(py - cy, px - cx), start, sweep) & in_sweep(
            np.arctan2(py - dy, px - dx), qstart, qsweep
        )
        best = np.where(meet & on, 0.0, best)
    # the interior critical pairs, on the line of the centres
    phi = np.arctan2(ey, ex)
    for t1 in (phi, phi + np.pi):
        on1 = in_sweep(t1, start, sweep)
        p1x, p1y = arc_points(cx, cy, r, t1)
        for t2 in (phi, phi + np.pi):
            ok = on1 & in_sweep(t2, qstart, qsweep)
            p2x, p2y = arc_points(dx, dy, q, t2)
            best = np.where(ok, np.minimum(best, np.hypot(p2x - p1x, p2y - p1y)), best)
    return best


def point_in_polygon_parity(px, py, ax, ay, bx, by) -> np.ndarray:
    """1 where the horizontal ray from ``p`` to +x crosses the edge ``a``-``b``, else 0; the
    sum over a polygon's edges is odd exactly when ``p`` lies inside (even-odd rule; on the
    boundary either answer may come, and the distance there is 0 anyway)."""
    straddles = (ay > py) != (by > py)
    dy = np.where(straddles, by - ay, 1.0)
    x_at = ax + (py - ay) * (bx - ax) / dy
    return (straddles & (px < x_at)).astype(np.int64)


def arc_boxes(cx, cy, r, start, sweep) -> np.ndarray:
    """Exact bounding boxes ``(n, 4)``: ``xmin, ymin, xmax, ymax`` of the arcs (the end
    points and every axis direction on the sweep)."""
    x0, y0 = arc_points(cx, cy, r, start)
    x1, y1 = arc_points(cx, cy, r, start + sweep)
    xmin, xmax = np.minimum(x0, x1), np.maximum(x0, x1)
    ymin, ymax = np.minimum(y0, y1), np.maximum(y0, y1)
    xmax = np.where(in_sweep(0.0, start, sweep), cx + r, xmax)
    ymax = np.where(in_sweep(np.pi / 2, start, sweep), cy + r, ymax)
    xmin = np.where(in_sweep(np.pi, start, sweep), cx - r, xmin)
    ymin = np.where(in_sweep(-np.pi / 2, start, sweep), cy - r, ymin)
    return np.column_stack(np.broadcast_arrays(xmin, ymin, xmax, ymax)).astype(np.float64)
