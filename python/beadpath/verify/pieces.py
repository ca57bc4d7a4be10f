"""One shape at a time: lengths, headings, sub-shapes and the parts outside discs.

The shapes are the verifier's ``(start, end, VArc | None)`` triples (XY only). These are
the scalar helpers of the layer checks (:mod:`beadpath.verify.layers`): splitting a move
where it passes a design vertex, trimming a piece's ends, and cutting away the joint
zones (open discs) before two pieces are measured. Every part is a sub-shape of the
shape (the same line or circle), so a distance measured on parts is a distance between
real points of the shapes.
"""

from __future__ import annotations

import math

import numpy as np

from beadpath.verify.model import VArc
from beadpath.verify.shapes import Shapes

__all__ = [
    "MAX_ZONE",
    "cut",
    "distance",
    "heading_at",
    "length",
    "nearest_t",
    "outside",
    "segment_distance",
    "sub",
    "trim",
    "zone_of_angle",
]

Pt = tuple[float, float]
Shape = tuple[Pt, Pt, "VArc | None"]

TWO_PI = 2 * math.pi
#: Largest joint zone, in bead widths (the core's ``crossing::MAX_ZONE``).
MAX_ZONE = 10.0


def length(s: Shape) -> float:
    """The shape's length (mm)."""
    return s[2].length if s[2] is not None else math.dist(s[0], s[1])


def point_at(s: Shape, t: float) -> Pt:
    """The point at fraction ``t`` of the shape."""
    if s[2] is not None:
        return s[2].point(t)
    (ax, ay), (bx, by) = s[0], s[1]
    return (ax + t * (bx - ax), ay + t * (by - ay))


def sub(s: Shape, t0: float, t1: float) -> Shape:
    """The part of ``s`` from fraction ``t0`` to ``t1`` (``t0 <= t1``)."""
    arc = s[2]
    if arc is None:
        return (point_at(s, t0), point_at(s, t1), None)
    part = VArc(arc.cx, arc.cy, arc.r, arc.start + t0 * arc.sweep, (t1 - t0) * arc.sweep)
    return (part.point(0.0), part.point(1.0), part)


def heading_at(s: Shape, t: float) -> float | None:
    """The direction of travel (radians) at fraction ``t``; ``None`` for a point."""
    arc = s[2]
    if arc is None:
        dx, dy = s[1][0] - s[0][0], s[1][1] - s[0][1]
        return math.atan2(dy, dx) if dx or dy else None
    if arc.r == 0 or arc.sweep == 0:
        return None
    return arc.start + t * arc.sweep + math.copysign(math.pi / 2, arc.sweep)


def trim(s: Shape, head: float, tail: float) -> Shape | None:
    """``s`` without its first ``head`` and last ``tail`` mm; ``None`` when nothing is left."""
    n = length(s)
    if head + tail >= n:
        return None
    return sub(s, head / n, 1.0 - tail / n)


def nearest_t(s: Shape, p: Pt) -> float:
    """The fraction of ``s`` nearest to ``p``."""
    arc = s[2]
    if arc is None:
        (ax, ay), (bx, by) = s[0], s[1]
        dx, dy = bx - ax, by - ay
        n2 = dx * dx + dy * dy
        return 0.0 if n2 == 0 else min(1.0, max(0.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / n2))
    if arc.sweep == 0:
        return 0.0
    a = math.atan2(p[1] - arc.cy, p[0] - arc.cx)
    u = ((a - arc.start) if arc.sweep > 0 else (arc.start - a)) % TWO_PI
    if u <= abs(arc.sweep):
        return u / abs(arc.sweep)
    d0, d1 = math.dist(p, arc.point(0.0)), math.dist(p, arc.point(1.0))
    return 0.0 if d0 <= d1 else 1.0


def _keep(removed: list[tuple[float, float]], total: float) -> list[tuple[float, float]]:
    """The parts of ``[0, total]`` outside the open intervals ``removed``."""
    out, at = [], 0.0
    for lo, hi in sorted((max(lo, 0.0), min(hi, total)) for lo, hi in removed if hi > 0 and lo < total):
        if lo > at:
            out.append((at, lo))
        at = max(at, hi)
    if at < total:
        out.append((at, total))
    return out


def cut(s: Shape, v: Pt, z: float) -> list[Shape]:
    """``s`` minus the open disc of radius ``z`` around ``v``: up to two parts (a point
    shape is kept when it lies outside)."""
    arc = s[2]
    if z <= 0:
        return [s]
    if arc is None:
        (ax, ay), (bx, by) = s[0], s[1]
        dx, dy = bx - ax, by - ay
        fx, fy = ax - v[0], ay - v[1]
        a2 = dx * dx + dy * dy
        if a2 == 0:
            return [s] if math.hypot(fx, fy) >= z else []
        # |f + t d|^2 < z^2 for t in (t0, t1)
        b = fx * dx + fy * dy
        c = fx * fx + fy * fy - z * z
        disc = b * b - a2 * c
        if disc <= 0:
            return [s]
        root = math.sqrt(disc)
        t0, t1 = (-b - root) / a2, (-b + root) / a2
        parts = _keep([(t0, t1)], 1.0)
    else:
        ell = math.hypot(arc.cx - v[0], arc.cy - v[1])
        if ell == 0:
            return [] if arc.r < z else [s]
        if arc.r == 0 or arc.sweep == 0:
            return [s] if math.dist(arc.point(0.0), v) >= z else []
        kappa = (arc.r * arc.r + ell * ell - z * z) / (2 * arc.r * ell)
        if kappa >= 1:
            return [s]
        span = abs(arc.sweep)
        if kappa < -1:
            return []
        alpha = math.acos(kappa)
        phi = math.atan2(v[1] - arc.cy, v[0] - arc.cx)
        # offsets along the sweep (0 at the start, span at the end) of the window around phi
        w0 = ((phi - alpha - arc.start) if arc.sweep > 0 else (arc.start - phi - alpha)) % TWO_PI
        removed = [(w0, w0 + 2 * alpha), (w0 - TWO_PI, w0 - TWO_PI + 2 * alpha)]
        parts = [(lo / span, hi / span) for lo, hi in _keep(removed, span)]
    return [sub(s, lo, hi) for lo, hi in parts if hi > lo]


def outside(s: Shape, zones: list[tuple[Pt, float]]) -> list[Shape]:
    """The parts of ``s`` outside every open disc ``(centre, radius)`` of ``zones``."""
    parts = [s]
    for v, z in zones:
        parts = [q for p in parts for q in cut(p, v, z)]
    return parts


def _point_segment(p: Pt, a: Pt, b: Pt) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    n2 = dx * dx + dy * dy
    t = 0.0 if n2 == 0 else min(1.0, max(0.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / n2))
    return math.hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1])


def _side(o: Pt, a: Pt, b: Pt) -> float:
    v = (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    return (v > 0) - (v < 0)


def segment_distance(a: Pt, b: Pt, p: Pt, q: Pt) -> float:
    """The distance between the segments ``a``-``b`` and ``p``-``q`` (as
    :func:`beadpath.verify.distance.segment_segment`, for one pair in plain floats)."""
    if _side(a, b, p) * _side(a, b, q) < 0 and _side(p, q, a) * _side(p, q, b) < 0:
        return 0.0
    return min(
        _point_segment(a, p, q), _point_segment(b, p, q), _point_segment(p, a, b), _point_segment(q, a, b)
    )


def distance(a: list[Shape], b: list[Shape]) -> float:
    """The least distance between the shapes of ``a`` and those of ``b`` (``inf`` when
    either is empty)."""
    if not a or not b:
        return math.inf
    if all(s[2] is None for s in a) and all(s[2] is None for s in b):
        return min(segment_distance(s[0], s[1], t[0], t[1]) for s in a for t in b)
    sa, sb = Shapes.of(a), Shapes.of(b)
    i = np.repeat(np.arange(len(a)), len(b))
    j = np.tile(np.arange(len(b)), len(a))
    return float(sa.shape_distance(i, sb, j).min())


def zone_of_angle(t: float, w: float) -> float:
    """Radius of the joint zone of two beads ``w`` apart leaving a point at an angle ``t``
    (radians) between them: ``w / (2 sin(t / 2))``, at least ``w``, at most
    :data:`MAX_ZONE` ``w`` (the core's ``crossing::zone_of_angle``)."""
    s = math.sin(0.5 * t)
    if s * 2.0 * MAX_ZONE <= 1.0:
        return MAX_ZONE * w
    return max(w / (2.0 * s), w) * (1.0 + 1e-9)


def angle_between(a: float, b: float) -> float:
    """The angle (radians, in ``[0, pi]``) between two headings."""
    t = (b - a) % TWO_PI
    return min(t, TWO_PI - t)
