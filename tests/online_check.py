"""An independent check of an online print (:class:`beadpath.online.SimulationResult`).

Numpy, shapely and plain geometry only: it never calls beadpath's planners, its core or
its checks. It walks the executed toolpath from its start, and for each element the
printed length at which it began; an obstacle of the result's history is *known* to that
element when the planner had learnt of it before the element began (``known_at``) and
had not seen it go (``gone_at``). The rules, as the issue states them:

- **clearance** (:func:`clearance_problems`): every element keeps the clearance from every
  obstacle known to it, measured to the obstacle's true shape (a circle exactly: the
  distance from a segment or an arc to a point; a polygon with shapely, arcs by chords
  less their sagitta);
- **ends** (:func:`end_problems`): a completed print runs from the first vertex through
  every vertex in order (each leg from its start vertex to its goal), and the executed
  length is the sum of its elements;
- **beads**: the bead rule of ``tests/print_check.plan_overlaps`` on the executed legs.
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
import shapely
from beadpath.toolpath import Arc, Line, elements_of

#: Slack of the distance comparisons (mm): rounding and the chords'.
TOL = 1e-6


def _seg_point(a: tuple[float, float], b: tuple[float, float], p: tuple[float, float]) -> float:
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    n = dx * dx + dy * dy
    t = 0.0 if n == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / n))
    return math.hypot(ax + t * dx - p[0], ay + t * dy - p[1])


def _arc_point(e: Arc, p: tuple[float, float]) -> float:
    ang = math.atan2(p[1] - e.cy, p[0] - e.cx)
    lo, sw = (e.start, e.sweep) if e.sweep >= 0 else (e.start + e.sweep, -e.sweep)
    if (ang - lo) % (2 * math.pi) <= sw:
        return abs(math.hypot(p[0] - e.cx, p[1] - e.cy) - e.r)
    return min(math.dist(e.point(0.0), p), math.dist(e.point(1.0), p))


def _chords(e: Arc) -> tuple[np.ndarray, float]:
    n = max(8, math.ceil(abs(e.sweep) / math.sqrt(8 * 1e-8 / max(e.r, 1e-9))))
    n = min(n, 100_000)
    t = np.linspace(0.0, 1.0, n + 1)
    a = e.start + t * e.sweep
    return np.column_stack([e.cx + e.r * np.cos(a), e.cy + e.r * np.sin(a)]), e.r * (
        1 - math.cos(abs(e.sweep) / n / 2)
    )


def distance(e: Any, kind: str, shape: Any) -> float:
    """From an element to an obstacle's true shape (mm; 0 when they meet)."""
    if kind == "circle":
        x, y, r = shape
        d = _seg_point(e.start, e.end, (x, y)) if isinstance(e, Line) else _arc_point(e, (x, y))
        return max(d - r, 0.0)
    poly = shapely.Polygon(shape)
    if isinstance(e, Line):
        return float(shapely.LineString([e.start, e.end]).distance(poly))
    pts, slack = _chords(e)
    return float(shapely.LineString(pts).distance(poly)) - slack


def executed_elements(result: Any) -> list[tuple[Any, int, float]]:
    """The executed elements in print order with their leg and the printed length at
    which each began."""
    out = []
    s = 0.0
    for leg in result.executed.legs:
        for e in elements_of(leg.elements):
            out.append((e, leg.index, s))
            s += e.length
    return out


def clearance_problems(result: Any) -> list[str]:
    """Elements closer than the clearance to an obstacle known when they began."""
    c = result.world.effective_clearance
    out = []
    for e, leg, s0 in executed_elements(result):
        for t in result.obstacles:
            if t.known_at is None or t.known_at > s0 + 1e-9:
                continue
            if t.gone_at is not None and t.gone_at <= s0 + 1e-9:
                continue
            d = distance(e, t.kind, t.shape)
            if d < c - TOL:
                out.append(f"leg {leg} at {s0:.3f} mm runs {d:.6f} mm from obstacle {t.id} (< {c:g})")
    return out


def end_problems(result: Any) -> list[str]:
    """A completed print that misses a vertex, or a length that does not add up."""
    out = []
    v = [tuple(map(float, q)) for q in result.scene.structure.vertices]
    elements = executed_elements(result)
    total = sum(e.length for e, _, _ in elements)
    if abs(total - result.printed_length) > 1e-6 * max(1.0, total):
        out.append(f"printed_length {result.printed_length} but the elements add up to {total}")
    if result.outcome != "completed":
        return out
    for leg in result.executed.legs:
        els = elements_of(leg.elements)
        a, b = v[leg.index], v[(leg.index + 1) % len(v)]
        if leg.status != "exact" or not els:
            out.append(f"leg {leg.index} is not printed")
            continue
        first = els[0].start if isinstance(els[0], Line) else els[0].point(0.0)
        last = els[-1].end if isinstance(els[-1], Line) else els[-1].point(1.0)
        if math.dist(first, a) > 1e-6 or math.dist(last, b) > 1e-6:
            out.append(f"leg {leg.index} runs {first} -> {last}, not {a} -> {b}")
        for x, y in itertools.pairwise(els):
            p = x.end if isinstance(x, Line) else x.point(1.0)
            q = y.start if isinstance(y, Line) else y.point(0.0)
            if math.dist(p, q) > 1e-6:
                out.append(f"leg {leg.index} jumps from {p} to {q}")
    return out
