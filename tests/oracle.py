"""An independent brute-force clearance check in numpy (deliberately not the core's code).

Distances are from the toolpath to obstacle *regions* (a circle's disc, a polygon's
interior and boundary); a path is clear when each is >= clearance and it stays inside
the workspace.
"""

from __future__ import annotations

import math

import numpy as np

TOL = 1e-9


def point_segment_distance(a: np.ndarray, b: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Distance from each point of ``p`` (n, 2) to the segment a-b."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    p = np.atleast_2d(np.asarray(p, float))
    d = b - a
    dd = float(d @ d)
    t = np.zeros(len(p)) if dd == 0 else np.clip(((p - a) @ d) / dd, 0.0, 1.0)
    q = a + t[:, None] * d
    return np.hypot(*(p - q).T)


def _cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))


def segments_intersect(p1, p2, q1, q2) -> bool:
    """True when the closed segments p1-p2 and q1-q2 share a point."""
    p1, p2, q1, q2 = (np.asarray(v, float) for v in (p1, p2, q1, q2))
    d1, d2 = _cross(q1, q2, p1), _cross(q1, q2, p2)
    d3, d4 = _cross(p1, p2, q1), _cross(p1, p2, q2)
    if ((d1 > 0 > d2) or (d1 < 0 < d2)) and ((d3 > 0 > d4) or (d3 < 0 < d4)):
        return True
    return bool(
        min(point_segment_distance(q1, q2, np.array([p1, p2]))) == 0
        or min(point_segment_distance(p1, p2, np.array([q1, q2]))) == 0
    )


def point_in_polygon(p, poly: np.ndarray) -> bool:
    """Even-odd ray casting."""
    x, y = float(p[0]), float(p[1])
    inside = False
    n = len(poly)
    for i in range(n):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % n]
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            inside = not inside
    return inside


def segment_polygon_distance(a, b, poly: np.ndarray) -> float:
    """Distance from segment a-b to a polygon region (0 when they meet)."""
    poly = np.asarray(poly, float)
    if point_in_polygon(a, poly) or point_in_polygon(b, poly):
        return 0.0
    best = math.inf
    for i in range(len(poly)):
        q1, q2 = poly[i], poly[(i + 1) % len(poly)]
        if segments_intersect(a, b, q1, q2):
            return 0.0
        best = min(
            best,
            float(point_segment_distance(a, b, np.array([q1, q2])).min()),
            float(point_segment_distance(q1, q2, np.array([a, b])).min()),
        )
    return best


def segment_circle_distances(a, b, circles: np.ndarray) -> np.ndarray:
    """Distance from the segment to each circle's disc (may be negative inside)."""
    if len(circles) == 0:
        return np.zeros(0)
    return point_segment_distance(a, b, circles[:, :2]) - circles[:, 2]


def _on_arc(theta: np.ndarray, start: float, sweep: float) -> np.ndarray:
    if abs(sweep) >= 2 * math.pi:
        return np.ones_like(theta, dtype=bool)
    d = (theta - start) % (2 * math.pi) if sweep >= 0 else (start - theta) % (2 * math.pi)
    return (d <= abs(sweep) + 1e-12) | (d >= 2 * math.pi - 1e-12)


def arc_point_distance(center, radius, start, sweep, p: np.ndarray) -> np.ndarray:
    """Analytic distance from each point of ``p`` to the arc (angles in radians)."""
    c = np.asarray(center, float)
    p = np.atleast_2d(np.asarray(p, float))
    v = p - c
    rho = np.hypot(*v.T)
    theta = np.arctan2(v[:, 1], v[:, 0])
    ends = np.array([c + radius * np.array([math.cos(t), math.sin(t)]) for t in (start, start + sweep)])
    d_end = np.minimum(np.hypot(*(p - ends[0]).T), np.hypot(*(p - ends[1]).T))
    radial = np.abs(rho - radius)
    near = np.where(_on_arc(theta, start, sweep), np.minimum(radial, d_end), d_end)
    return np.where(rho > 0, near, radius)


def arc_samples(center, radius, start, sweep, step: float = 0.05) -> np.ndarray:
    """Points along the arc at most ``step`` mm apart."""
    n = max(2, math.ceil(abs(sweep) * radius / step) + 1)
    t = start + sweep * np.linspace(0.0, 1.0, n)
    return np.column_stack([center[0] + radius * np.cos(t), center[1] + radius * np.sin(t)])


def element_problems(
    elem: dict, circles: np.ndarray, polygons: list[np.ndarray], clearance: float, width: float, height: float
) -> list[str]:
    """Why an element (toolpath.json form, degrees) is not clear; empty when it is."""
    out = []
    if elem["type"] == "line":
        a, b = np.asarray(elem["start"], float), np.asarray(elem["end"], float)
        pts = np.array([a, b])
        d = segment_circle_distances(a, b, circles)
        if len(d) and d.min() < clearance - TOL:
            out.append(f"line {a}-{b} is {d.min():.6f} mm from circle {int(d.argmin())}")
        for k, poly in enumerate(polygons):
            dp = segment_polygon_distance(a, b, poly)
            if dp < clearance - TOL:
                out.append(f"line {a}-{b} is {dp:.6f} mm from polygon {k}")
    else:
        c = np.asarray(elem["center"], float)
        r = float(elem["radius"])
        start = math.radians(elem["start_angle"])
        sweep = math.radians(elem["end_angle"] - elem["start_angle"])
        if bool(elem["ccw"]) != (sweep >= 0):
            out.append(f"arc ccw={elem['ccw']} disagrees with its angles")
        pts = arc_samples(c, r, start, sweep)
        if len(circles):
            d = arc_point_distance(c, r, start, sweep, circles[:, :2]) - circles[:, 2]
            if d.min() < clearance - TOL:
                out.append(f"arc at {c} r={r} is {d.min():.6f} mm from circle {int(d.argmin())}")
            # Dense sampling as a second, independent opinion (sampling can only overestimate).
            ds = np.min(
                np.hypot(*(pts[:, None, :] - circles[None, :, :2]).transpose(2, 0, 1)) - circles[:, 2]
            )
            if ds < clearance - 1e-6:
                out.append(f"arc at {c} r={r}: a sample is {ds:.6f} mm from a circle")
        step = float(np.max(np.hypot(*np.diff(pts, axis=0).T))) if len(pts) > 1 else 0.0
        for k, poly in enumerate(polygons):
            dp = min(segment_polygon_distance(pts[i], pts[i + 1], poly) for i in range(len(pts) - 1))
            # A chord lies within step^2 / (8 r) of its arc.
            if dp < clearance - TOL - step * step / (8 * r):
                out.append(f"arc at {c} r={r} is {dp:.6f} mm from polygon {k}")
    if np.any(pts < -TOL) or np.any(pts[:, 0] > width + TOL) or np.any(pts[:, 1] > height + TOL):
        out.append(f"{elem['type']} leaves the workspace")
    return out


def element_length(elem: dict) -> float:
    """Exact length of an element (toolpath.json form)."""
    if elem["type"] == "line":
        return float(np.hypot(*(np.asarray(elem["end"], float) - np.asarray(elem["start"], float))))
    return float(elem["radius"]) * abs(math.radians(elem["end_angle"] - elem["start_angle"]))
