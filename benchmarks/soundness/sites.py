"""The site obstacle kinds measured as the user wrote them, and random site scenes.

The planners see a site's regions, thick polylines and rasters as the circles and
polygons :mod:`beadpath.primitives` lowers them to, and :mod:`benchmarks.soundness.check`
(through :mod:`beadpath.verify`) measures a path against those same primitives. This
module measures against the **original** obstacles instead, with its own formulas (no
core, no ``beadpath.primitives``, no ``beadpath.verify``), so that a lowering that made an
obstacle smaller would show up as a clearance violation:

- a **region**: its rings (outer and holes); a shape is inside when its first point is
  (even-odd over every ring), else its distance is the least to a ring edge;
- a **thick polyline** of width ``w``: the band ``{x : d(x, centre line) <= w / 2}``, so
  the distance of a shape is ``max(0, d(shape, centre line) - w / 2)``; the centre line's
  arcs are found from the DXF bulge by the sagitta (:func:`bulge_arc`); an arc flatter
  than :data:`FLAT_SAGITTA` is measured from its chord, less its sagitta;
- a **raster**: every occupied cell as its own square, corners ``origin + R(yaw) (j s, i s)``;
- circles and simple polygons as they are; an obstacle whose source's height range misses
  ``structure.z`` is left out.

Distances are exact up to rounding: every candidate is the length of a real pair of
points, one on each shape, and the candidates include every critical pair (end points,
crossings, the foot of a centre on a segment, the points on the line of two centres).

:func:`site_scene` makes the ``--kinds`` scenes of the soundness run: random regions with
holes, polylines with arcs and rasters (``site_random``), degenerate ones built so that the
shortest path runs exactly at the clearance along a kind (``site_tangent``, ``site_gap``),
and clearance-0 ones with point obstacles, some on a leg's chord (``site_zero``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "KIND_DEGENERATE",
    "KIND_FAMILIES",
    "Arc",
    "SiteGeometry",
    "arc_arcs",
    "arc_segs",
    "bulge_arc",
    "cell_squares",
    "in_sweep",
    "pt_arcs",
    "pt_segs",
    "seg_arcs",
    "seg_segs",
    "shapes_of_leg",
    "site_scene",
]

TWO_PI = 2.0 * math.pi
#: An arc whose sagitta is at most this (mm) is measured from its chord, its band's
#: half-width grown by the sagitta (a radius above ~1e12 mm has no exact centre in floats).
FLAT_SAGITTA = 1e-9

#: A shape: ``("seg", ax, ay, bx, by)`` or ``("arc", cx, cy, r, start, sweep)`` (radians).
Shape = tuple[Any, ...]


# --------------------------------------------------------------------------- arcs


@dataclass(frozen=True)
class Arc:
    """Arcs as arrays: centre, radius, start direction and signed sweep (radians, ccw > 0),
    and the two end points (given exactly when known, e.g. a polyline's points)."""

    cx: np.ndarray
    cy: np.ndarray
    r: np.ndarray
    start: np.ndarray
    sweep: np.ndarray
    ends: np.ndarray  # (m, 4): x0, y0, x1, y1

    @classmethod
    def of(cls, rows: Sequence[Sequence[float]], ends: Sequence[Sequence[float]] | None = None) -> Arc:
        a = np.asarray(rows, np.float64).reshape(-1, 5)
        cx, cy, r, s, w = a.T
        if ends is None:
            e = np.column_stack(
                (cx + r * np.cos(s), cy + r * np.sin(s), cx + r * np.cos(s + w), cy + r * np.sin(s + w))
            )
        else:
            e = np.asarray(ends, np.float64).reshape(-1, 4)
        return cls(cx, cy, r, s, w, e)

    def __len__(self) -> int:
        return len(self.cx)


def bulge_arc(
    p: Sequence[float], q: Sequence[float], bulge: float
) -> tuple[float, float, float, float, float]:
    """The arc of a DXF bulge from ``p`` to ``q`` (``p != q``, ``bulge != 0``): centre x, y,
    radius, start direction and signed sweep. By the sagitta: the arc's middle lies
    ``bulge * chord / 2`` to the right of the chord's middle (going p -> q), the radius is
    ``chord (1 + b^2) / (4 |b|)``, and the centre is one radius from the arc's middle back
    across the chord."""
    px, py = float(p[0]), float(p[1])
    qx, qy = float(q[0]), float(q[1])
    dx, dy = qx - px, qy - py
    chord = math.hypot(dx, dy)
    lx, ly = -dy / chord, dx / chord  # left unit normal of p -> q
    sag = bulge * chord / 2.0
    mx, my = (px + qx) / 2.0 - lx * sag, (py + qy) / 2.0 - ly * sag  # the arc's middle
    r = chord * (1.0 + bulge * bulge) / (4.0 * abs(bulge))
    sgn = 1.0 if bulge > 0 else -1.0
    cx, cy = mx + sgn * lx * r, my + sgn * ly * r
    start = math.atan2(py - cy, px - cx)
    # sweep: the included angle, from the sagitta (not from atan's identity)
    half = math.atan2(chord / 2.0, r - abs(sag))  # half the included angle, in (0, pi)
    return cx, cy, r, start, sgn * 2.0 * half


def in_sweep(angle: np.ndarray, start: np.ndarray, sweep: np.ndarray) -> np.ndarray:
    """True where direction ``angle`` lies on the sweep (no slack: a direction just past an
    end by rounding is measured to that end point instead, the same to rounding)."""
    off = np.where(sweep >= 0, angle - start, start - angle) % TWO_PI
    return (off <= np.abs(sweep)) | (np.abs(sweep) >= TWO_PI)


# --------------------------------------------------------------------------- distances


def pt_segs(px: float, py: float, s: np.ndarray) -> np.ndarray:
    """Distance from the point to every segment row ``ax, ay, bx, by`` of ``s``."""
    ax, ay, bx, by = s.T
    dx, dy = bx - ax, by - ay
    dd = dx * dx + dy * dy
    t = np.clip(((px - ax) * dx + (py - ay) * dy) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    return np.hypot(ax + t * dx - px, ay + t * dy - py)


def _pts_seg(px: np.ndarray, py: np.ndarray, a: Sequence[float], b: Sequence[float]) -> np.ndarray:
    return pt_segs(0.0, 0.0, np.column_stack((a[0] - px, a[1] - py, b[0] - px, b[1] - py)))


def _orient(ox, oy, ax, ay, bx, by) -> np.ndarray:
    return np.sign((ax - ox) * (by - oy) - (ay - oy) * (bx - ox))


def seg_segs(a: Sequence[float], b: Sequence[float], s: np.ndarray) -> np.ndarray:
    """Distance from segment ``a``-``b`` to every segment row of ``s`` (0 when they meet)."""
    ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])
    px, py, qx, qy = s.T
    ends = np.minimum(pt_segs(ax, ay, s), pt_segs(bx, by, s))
    ends = np.minimum(ends, np.minimum(_pts_seg(px, py, a, b), _pts_seg(qx, qy, a, b)))
    cross = (_orient(ax, ay, bx, by, px, py) * _orient(ax, ay, bx, by, qx, qy) < 0) & (
        _orient(px, py, qx, qy, ax, ay) * _orient(px, py, qx, qy, bx, by) < 0
    )
    return np.where(cross, 0.0, ends)


def pt_arcs(px: float, py: float, arcs: Arc) -> np.ndarray:
    """Distance from the point to every arc."""
    e = arcs.ends
    d = np.minimum(np.hypot(e[:, 0] - px, e[:, 1] - py), np.hypot(e[:, 2] - px, e[:, 3] - py))
    ang = np.arctan2(py - arcs.cy, px - arcs.cx)
    radial = np.abs(np.hypot(px - arcs.cx, py - arcs.cy) - arcs.r)
    return np.where(in_sweep(ang, arcs.start, arcs.sweep), np.minimum(d, radial), d)


def _pts_arc(px: np.ndarray, py: np.ndarray, arc: Arc, k: int) -> np.ndarray:
    """Distance from many points to arc ``k``."""
    cx, cy, r = arc.cx[k], arc.cy[k], arc.r[k]
    x0, y0, x1, y1 = arc.ends[k]
    d = np.minimum(np.hypot(x0 - px, y0 - py), np.hypot(x1 - px, y1 - py))
    ang = np.arctan2(py - cy, px - cx)
    radial = np.abs(np.hypot(px - cx, py - cy) - r)
    return np.where(in_sweep(ang, arc.start[k], arc.sweep[k]), np.minimum(d, radial), d)


def _seg_arc_pairs(ax, ay, bx, by, cx, cy, r, start, sweep, e0x, e0y, e1x, e1y) -> np.ndarray:
    """Distance of segment ``a``-``b`` to the arc, for arrays that broadcast (one per pair)."""
    ax, ay, bx, by, cx, cy, r, start, sweep, e0x, e0y, e1x, e1y = np.broadcast_arrays(
        *(np.asarray(v, np.float64) for v in (ax, ay, bx, by, cx, cy, r, start, sweep, e0x, e0y, e1x, e1y))
    )

    def pt_arc(px, py):
        d = np.minimum(np.hypot(e0x - px, e0y - py), np.hypot(e1x - px, e1y - py))
        on = in_sweep(np.arctan2(py - cy, px - cx), start, sweep)
        return np.where(on, np.minimum(d, np.abs(np.hypot(px - cx, py - cy) - r)), d)

    def pt_seg(px, py):
        return pt_segs(
            0.0, 0.0, np.column_stack((ax - px, ay - py, bx - px, by - py)).reshape(-1, 4)
        ).reshape(px.shape)

    out = np.minimum(
        np.minimum(pt_arc(ax, ay), pt_arc(bx, by)), np.minimum(pt_seg(e0x, e0y), pt_seg(e1x, e1y))
    )
    dx, dy = bx - ax, by - ay
    dd = dx * dx + dy * dy
    long = dd > 0
    dds = np.where(long, dd, 1.0)
    length = np.sqrt(dds)
    ux, uy = dx / length, dy / length
    nx, ny = -uy, ux
    ox, oy = ax - cx, ay - cy
    o_u, o_n = ox * ux + oy * uy, ox * nx + oy * ny  # a in the frame of the centre and the line
    # crossings with the circle, relative to the centre (no cancellation for tiny radii):
    # the points o_n n +- sqrt(r^2 - o_n^2) u, on the segment when their u-coordinate is
    # within [o_u, o_u + length]
    half2 = (r - o_n) * (r + o_n)
    chord = np.sqrt(np.maximum(half2, 0.0))
    for sgn in (-1.0, 1.0):
        along = sgn * chord
        px, py = o_n * nx + along * ux, o_n * ny + along * uy
        hit = long & (half2 >= 0) & (along >= o_u) & (along <= o_u + length)
        hit &= in_sweep(np.arctan2(py, px), start, sweep)
        out = np.where(hit, 0.0, out)
    # the foot of the centre on the segment (o_n n from the centre) against the arc points
    # along the normal: their distance is |o_n - sgn r|
    on = long & (o_u <= 0) & (o_u + length >= 0)
    for sgn in (-1.0, 1.0):
        ok = on & in_sweep(np.arctan2(sgn * ny, sgn * nx), start, sweep)
        out = np.where(ok, np.minimum(out, np.abs(o_n - sgn * r)), out)
    return out


def seg_arcs(a: Sequence[float], b: Sequence[float], arcs: Arc) -> np.ndarray:
    """Distance from segment ``a``-``b`` to every arc."""
    e = arcs.ends.T
    return _seg_arc_pairs(a[0], a[1], b[0], b[1], arcs.cx, arcs.cy, arcs.r, arcs.start, arcs.sweep, *e)


def arc_segs(arc: Arc, s: np.ndarray) -> np.ndarray:
    """Distance from the single arc ``arc`` to every segment row of ``s``."""
    ax, ay, bx, by = s.T
    e = arc.ends[0]
    return _seg_arc_pairs(ax, ay, bx, by, arc.cx[0], arc.cy[0], arc.r[0], arc.start[0], arc.sweep[0], *e)


def arc_arcs(arc: Arc, arcs: Arc) -> np.ndarray:
    """Distance from the single arc ``arc`` to every arc of ``arcs``."""
    x0, y0, x1, y1 = arc.ends[0]
    out = np.minimum(pt_arcs(x0, y0, arcs), pt_arcs(x1, y1, arcs))
    e = arcs.ends
    out = np.minimum(out, _pts_arc(e[:, 0], e[:, 1], arc, 0))
    out = np.minimum(out, _pts_arc(e[:, 2], e[:, 3], arc, 0))
    c1x, c1y, r1, s1, w1 = arc.cx[0], arc.cy[0], arc.r[0], arc.start[0], arc.sweep[0]
    dx, dy = arcs.cx - c1x, arcs.cy - c1y
    d = np.hypot(dx, dy)
    safe = np.where(d > 0, d, 1.0)
    ux, uy = dx / safe, dy / safe
    # crossings of the two circles, relative to each centre (stable for tiny radii)
    a = ((d - arcs.r) * (d + arcs.r) + r1 * r1) / (2 * safe)
    h2 = (r1 - a) * (r1 + a)
    h = np.sqrt(np.maximum(h2, 0.0))
    meet = (d > 0) & (h2 >= 0)
    for sgn in (-1.0, 1.0):
        px, py = a * ux - sgn * h * uy, a * uy + sgn * h * ux  # from centre 1
        qx, qy = (a - d) * ux - sgn * h * uy, (a - d) * uy + sgn * h * ux  # from centre 2
        on1 = in_sweep(np.arctan2(py, px), s1, w1)
        on2 = in_sweep(np.arctan2(qy, qx), arcs.start, arcs.sweep)
        out = np.where(meet & on1 & on2, 0.0, out)
    # pairs on the line of the centres
    for s_a in (-1.0, 1.0):
        for s_b in (-1.0, 1.0):
            px, py = c1x + s_a * r1 * ux, c1y + s_a * r1 * uy
            qx, qy = arcs.cx + s_b * arcs.r * ux, arcs.cy + s_b * arcs.r * uy
            ok = (d > 0) & in_sweep(np.arctan2(s_a * uy, s_a * ux), s1, w1)
            ok &= in_sweep(np.arctan2(s_b * uy, s_b * ux), arcs.start, arcs.sweep)
            out = np.where(ok, np.minimum(out, np.hypot(px - qx, py - qy)), out)
    # concentric arcs sharing a direction
    shared = in_sweep(np.full(len(arcs), s1), arcs.start, arcs.sweep) | in_sweep(arcs.start + 0.0, s1, w1)
    out = np.where((d == 0) & shared, np.minimum(out, np.abs(r1 - arcs.r)), out)
    return out


def _parity(px: float, py: float, s: np.ndarray) -> np.ndarray:
    """1 where the ray from the point towards +x crosses edge row of ``s`` (even-odd)."""
    ax, ay, bx, by = s.T
    straddle = (ay > py) != (by > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = ax + (py - ay) * (bx - ax) / (by - ay)
    return (straddle & (px < x)).astype(np.int64)


def shape_start(shape: Shape) -> tuple[float, float]:
    """The first point of a shape."""
    if shape[0] == "seg":
        return shape[1], shape[2]
    _, cx, cy, r, s, _ = shape
    return cx + r * math.cos(s), cy + r * math.sin(s)


def _to_segs(shape: Shape, s: np.ndarray) -> np.ndarray:
    if shape[0] == "seg":
        return seg_segs(shape[1:3], shape[3:5], s)
    return arc_segs(Arc.of([shape[1:]]), s)


def _to_arcs(shape: Shape, arcs: Arc) -> np.ndarray:
    if shape[0] == "seg":
        return seg_arcs(shape[1:3], shape[3:5], arcs)
    return arc_arcs(Arc.of([shape[1:]]), arcs)


def _to_points(shape: Shape, pts: np.ndarray) -> np.ndarray:
    if shape[0] == "seg":
        return _pts_seg(pts[:, 0], pts[:, 1], shape[1:3], shape[3:5])
    return _pts_arc(pts[:, 0], pts[:, 1], Arc.of([shape[1:]]), 0)


# --------------------------------------------------------------------------- the scene


def cell_squares(raster: Any) -> np.ndarray:
    """The occupied cells of a raster as squares (n, 4, 2) in scene coordinates, each
    corner ``origin + R(yaw) (col s, row s)`` (row 0 at the origin)."""
    occ = np.asarray(raster.occupied(), bool)
    rows, cols = np.nonzero(occ)
    s = float(raster.resolution)
    u = np.stack((cols, cols + 1, cols + 1, cols), axis=1).astype(np.float64) * s
    v = np.stack((rows, rows, rows + 1, rows + 1), axis=1).astype(np.float64) * s
    c, sn = math.cos(raster.yaw), math.sin(raster.yaw)
    ox, oy = raster.origin
    if raster.yaw == 0.0:
        return np.stack((ox + u, oy + v), axis=2)
    return np.stack((ox + u * c - v * sn, oy + u * sn + v * c), axis=2)


def _ring_edges(ring: np.ndarray) -> np.ndarray:
    ring = np.asarray(ring, np.float64).reshape(-1, 2)
    return np.column_stack((ring, np.roll(ring, -1, axis=0)))


@dataclass
class _Band:
    name: str
    half: float
    segs: np.ndarray
    arcs: Arc | None
    points: np.ndarray


@dataclass
class SiteGeometry:
    """A scene's obstacles as written (see the module doc): discs, sets bounded by rings
    (simple polygons, regions, raster cells) and bands of thick polylines."""

    clearance: float
    discs: np.ndarray  # (n, 3)
    disc_names: list[str]
    ring_sets: list[tuple[str, np.ndarray]]  # (name, edges (k, 4)) with even-odd inside
    bands: list[_Band] = field(default_factory=list)
    _edges: np.ndarray | None = field(default=None, repr=False)
    _starts: np.ndarray | None = field(default=None, repr=False)

    @classmethod
    def of(cls, scene: Any) -> SiteGeometry:
        """The obstacles of a :class:`beadpath.Scene` that meet its height band."""
        o = scene.obstacles
        band = scene.structure.z

        def kept(kind: str, i: int) -> bool:
            if band is None:
                return True
            for src in o.sources:
                if src.kind == kind and src.first <= i < src.first + src.count and src.z is not None:
                    return src.z[0] <= band[1] and band[0] <= src.z[1]
            return True

        discs = [(c, f"circle {i}") for i, c in enumerate(o.circles) if kept("circles", i)]
        rings: list[tuple[str, np.ndarray]] = []
        for i, p in enumerate(o.polygons):
            if kept("polygons", i):
                rings.append((f"polygon {i}", _ring_edges(np.asarray(p))))
        for i, r in enumerate(o.regions):
            if kept("regions", i):
                edges = np.concatenate([_ring_edges(np.asarray(x)) for x in [r.outer, *r.holes]])
                rings.append((f"region {i}", edges))
        for i, r in enumerate(o.rasters):
            if kept("rasters", i):
                for k, sq in enumerate(cell_squares(r)):
                    rings.append((f"raster {i} cell {k}", _ring_edges(sq)))
        bands = []
        for i, pl in enumerate(o.polylines):
            if not kept("polylines", i):
                continue
            pts = [tuple(map(float, p)) for p in pl.points]
            n = len(pts) if pl.closed else len(pts) - 1
            bulges = list(pl.bulges) or [0.0] * n
            segs, arcs, ends, flat = [], [], [], []
            for k in range(n):
                p, q, b = pts[k], pts[(k + 1) % len(pts)], float(bulges[k])
                if p == q or b == 0.0:
                    segs.append((*p, *q))
                elif abs(b) * math.dist(p, q) / 2.0 <= FLAT_SAGITTA:
                    flat.append((p, q, abs(b) * math.dist(p, q) / 2.0))
                else:
                    arcs.append(bulge_arc(p, q, b))
                    ends.append((*p, *q))
            bands.append(
                _Band(
                    f"polyline {i}",
                    float(pl.width) / 2.0,
                    np.asarray(segs, np.float64).reshape(-1, 4),
                    Arc.of(arcs, ends) if arcs else None,
                    np.asarray(pts, np.float64),
                )
            )
            for p, q, sag in flat:  # within its sagitta of the chord: measured from it, less
                bands.append(
                    _Band(
                        f"polyline {i}",
                        float(pl.width) / 2.0 + sag,
                        np.asarray([(*p, *q)], np.float64),
                        None,
                        np.asarray([p, q], np.float64),
                    )
                )
        return cls(
            float(scene.effective_clearance),
            np.asarray([c for c, _ in discs], np.float64).reshape(-1, 3),
            [n for _, n in discs],
            rings,
            bands,
        )

    def centre_line_distance(self, band: int, px: np.ndarray, py: np.ndarray) -> np.ndarray:
        """Exact distance of many points to the centre line of band ``band``."""
        b = self.bands[band]
        out = np.full(len(px), math.inf)
        for x, y in b.points:
            out = np.minimum(out, np.hypot(px - x, py - y))
        for row in b.segs:
            out = np.minimum(out, _pts_seg(px, py, row[:2], row[2:]))
        if b.arcs is not None:
            for k in range(len(b.arcs)):
                out = np.minimum(out, _pts_arc(px, py, b.arcs, k))
        return out

    def distance(self, shape: Shape) -> tuple[float, str]:
        """The least exact distance from ``shape`` to an obstacle, and that obstacle's name
        (``inf`` and "" when there is none)."""
        best, name = math.inf, ""
        if len(self.discs):
            d = np.maximum(_to_points(shape, self.discs[:, :2]) - self.discs[:, 2], 0.0)
            k = int(np.argmin(d))
            best, name = float(d[k]), self.disc_names[k]
        if self.ring_sets:
            if self._edges is None:
                self._edges = np.concatenate([e for _, e in self.ring_sets])
                counts = np.array([len(e) for _, e in self.ring_sets])
                self._starts = np.cumsum(counts) - counts
            sx, sy = shape_start(shape)
            inside = np.add.reduceat(_parity(sx, sy, self._edges), self._starts) % 2 == 1
            d = np.where(inside, 0.0, np.minimum.reduceat(_to_segs(shape, self._edges), self._starts))
            k = int(np.argmin(d))
            if d[k] < best:
                best, name = float(d[k]), self.ring_sets[k][0]
        for b in self.bands:
            d = float(_to_points(shape, b.points).min())
            if len(b.segs):
                d = min(d, float(_to_segs(shape, b.segs).min()))
            if b.arcs is not None:
                d = min(d, float(_to_arcs(shape, b.arcs).min()))
            d = max(0.0, d - b.half)
            if d < best:
                best, name = d, b.name
        return best, name


def shapes_of_leg(leg: Any) -> tuple[list[Shape], list[Shape]]:
    """A leg's elements and its points' segments as shapes."""
    elements: list[Shape] = []
    for g in leg.geometry():
        if hasattr(g, "sweep"):
            elements.append(("arc", g.cx, g.cy, g.r, g.start, g.sweep))
        else:
            elements.append(("seg", *g.start, *g.end))
    pts = np.asarray(leg.points, np.float64).reshape(-1, 2)
    points = [("seg", *pts[k], *pts[k + 1]) for k in range(len(pts) - 1)]
    if len(pts) == 1:
        points = [("seg", *pts[0], *pts[0])]
    return elements, points


# --------------------------------------------------------------------------- scenes

Rng = np.random.Generator


def _ring(rng: Rng, cx: float, cy: float, r0: float, r1: float, n: int) -> list[list[float]]:
    """A star-shaped ring around ``(cx, cy)``, radii in [r0, r1], ccw, whole numbers."""
    ang = np.sort(rng.uniform(0, TWO_PI, n))
    rad = rng.uniform(r0, r1, n)
    pts = []
    for a, r in zip(ang, rad, strict=True):
        p = [float(round(cx + r * math.cos(a))), float(round(cy + r * math.sin(a)))]
        if not pts or p != pts[-1]:
            pts.append(p)
    if len(pts) > 1 and pts[-1] == pts[0]:
        pts.pop()
    return pts


def _random_region(rng: Rng, w: float, h: float) -> dict[str, Any] | None:
    import shapely

    cx, cy = rng.uniform(0.2 * w, 0.8 * w), rng.uniform(0.2 * h, 0.8 * h)
    size = rng.uniform(0.08, 0.25) * min(w, h)
    outer = _ring(rng, cx, cy, 0.6 * size, size, int(rng.integers(5, 14)))
    holes = []
    for _ in range(int(rng.integers(0, 4))):
        a, rr = rng.uniform(0, TWO_PI), rng.uniform(0, 0.35 * size)
        hs = rng.uniform(0.08, 0.2) * size
        holes.append(
            _ring(rng, cx + rr * math.cos(a), cy + rr * math.sin(a), 0.5 * hs, hs, int(rng.integers(3, 8)))
        )
    holes = [x for x in holes if len(x) >= 3]
    if len(outer) < 3 or not shapely.Polygon(outer).is_valid or shapely.Polygon(outer).area <= 0:
        return None
    keep = []
    for hole in holes:
        trial = shapely.Polygon(outer, [*keep, hole])
        if len(hole) >= 3 and trial.is_valid and shapely.Polygon(hole).area > 0:
            keep.append(hole)
    return {"outer": outer, "holes": keep}


def _random_polyline(rng: Rng, w: float, h: float) -> dict[str, Any]:
    n = int(rng.integers(2, 6))
    x, y = rng.uniform(0.1 * w, 0.9 * w), rng.uniform(0.1 * h, 0.9 * h)
    pts = [[float(round(x)), float(round(y))]]
    for _ in range(n - 1):
        a, step = rng.uniform(0, TWO_PI), rng.uniform(0.05, 0.25) * min(w, h)
        x = float(np.clip(x + step * math.cos(a), 0, w))
        y = float(np.clip(y + step * math.sin(a), 0, h))
        pts.append([float(round(x)), float(round(y))])
    if rng.random() < 0.15:
        pts.insert(int(rng.integers(0, len(pts))), list(pts[0]))  # a repeated point
    closed = len(pts) >= 3 and rng.random() < 0.2
    segs = len(pts) if closed else len(pts) - 1
    choices = [0.0, 0.0, 1e-6, -1e-6, 0.3, -0.4, 1.0, -1.0, 0.999999, 2.0, -3.0, 0.1]
    bulges = [float(choices[int(rng.integers(0, len(choices)))]) for _ in range(segs)]
    width = float(rng.choice([0.0, 4.0, 10.0, 30.0, 80.0]))
    return {"points": pts, "width": width, "bulges": bulges, "closed": closed}


def _random_raster(rng: Rng, w: float, h: float) -> Any:
    from beadpath.scene import Raster

    rows, cols = int(rng.integers(1, 12)), int(rng.integers(1, 12))
    pattern = rng.integers(0, 5)
    if pattern == 0:
        cells = np.ones((rows, cols), bool)
    elif pattern == 1:
        cells = (np.add.outer(np.arange(rows), np.arange(cols)) % 2).astype(bool)
    else:
        cells = rng.random((rows, cols)) < rng.uniform(0.2, 0.7)
    if not cells.any():
        cells[rows // 2, cols // 2] = True
    res = float(rng.choice([5.0, 10.0, 12.0, 20.0]))
    origin = (float(round(rng.uniform(0, 0.7 * w))), float(round(rng.uniform(0, 0.7 * h))))
    yaw = float(rng.choice([0.0, 0.0, 0.3, -1.1, math.pi / 2]))
    return Raster.of(cells, res, origin, yaw)


def _free_vertices(rng: Rng, geo_of: Callable[[list[list[float]]], Any], w, h, c, n) -> list[list[float]]:
    """``n`` random whole-number points, each more than ``c`` from every obstacle when 60
    tries find one (measured with :class:`SiteGeometry`)."""
    geo = geo_of([[1.0, 1.0], [2.0, 2.0]])
    out: list[list[float]] = []
    for _ in range(n):
        best = [0.0, 0.0]
        for _ in range(60):
            best = [float(round(rng.uniform(0, w))), float(round(rng.uniform(0, h)))]
            if best in out:
                continue
            if geo.distance(("seg", *best, *best))[0] > c:
                break
        if best not in out:
            out.append(best)
    return out


def _scene(name: str, w, h, c, vertices, closed, obstacles: dict[str, Any], z=None, meta=None) -> Any:
    import beadpath as bp

    return bp.Scene(
        name=name,
        workspace=bp.Workspace(width=float(w), height=float(h)),
        bead_width=max(2.0 * c, 1.0),
        clearance=float(c),
        structure=bp.Structure(kind="closed" if closed else "open", vertices=vertices, z=z),
        obstacles=bp.Obstacles(**obstacles),
        meta=meta or {},
    )


def _site_random(rng: Rng) -> Any:
    w, h = 400.0, 300.0
    c = float(rng.choice([2.0, 5.0, 10.0]))
    regions = [r for r in (_random_region(rng, w, h) for _ in range(int(rng.integers(0, 3)))) if r]
    polylines = [_random_polyline(rng, w, h) for _ in range(int(rng.integers(0, 3)))]
    rasters = [_random_raster(rng, w, h) for _ in range(int(rng.integers(0, 3)))]
    obstacles: dict[str, Any] = {"regions": regions, "polylines": polylines, "rasters": rasters}
    z = None
    if rasters and rng.random() < 0.3:  # one raster out of the height band
        obstacles["sources"] = [{"kind": "rasters", "first": 0, "count": 1, "z": [2000.0, 3000.0]}]
        z = (0.0, 1000.0)

    def geo_of(v):
        return SiteGeometry.of(_scene("probe", w, h, c, v, False, obstacles, z))

    n = int(rng.integers(2, 6))
    v = _free_vertices(rng, geo_of, w, h, c, n)
    closed = len(v) >= 3 and rng.random() < 0.4
    return _scene("site_random", w, h, c, v, closed, obstacles, z)


def _site_zero(rng: Rng) -> Any:
    """Clearance 0: random site kinds, point obstacles and width-0 polylines, a point at the
    middle of some legs (on the chord) and vertices on obstacle boundaries' whole numbers."""
    w, h = 300.0, 300.0
    regions = [r for r in (_random_region(rng, w, h) for _ in range(int(rng.integers(0, 2)))) if r]
    polylines = [_random_polyline(rng, w, h) for _ in range(int(rng.integers(0, 3)))]
    for pl in polylines:
        if rng.random() < 0.5:
            pl["width"] = 0.0
    rasters = [_random_raster(rng, w, h) for _ in range(int(rng.integers(0, 2)))]
    points = [[float(x), float(y), 0.0] for x, y in rng.integers(10, 290, (int(rng.integers(0, 6)), 2))]
    obstacles: dict[str, Any] = {
        "circles": points,
        "regions": regions,
        "polylines": polylines,
        "rasters": rasters,
    }

    def geo_of(v):
        return SiteGeometry.of(_scene("probe", w, h, 0.0, v, False, obstacles))

    v = _free_vertices(rng, geo_of, w, h, 0.0, int(rng.integers(2, 5)))
    for a, b in itertools.pairwise(v):
        if rng.random() < 0.3:
            points.append([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0, 0.0])
    closed = len(v) >= 3 and rng.random() < 0.3
    return _scene("site_zero", w, h, 0.0, v, closed, obstacles)


def _site_tangent_pipe(rng: Rng) -> Any:
    """A straight wall whose chord passes a straight thick pipe (or a raster cell corner,
    or a region's hole edge) exactly at the clearance."""
    w, h = 300.0, 200.0
    c = float(rng.integers(2, 12))
    half = float(rng.integers(0, 20))
    y = 100.0
    kind = int(rng.integers(0, 3))
    if kind == 0:  # pipe below the chord, its top edge at y - c
        yp = y - c - half
        obstacles = {"polylines": [{"points": [[80.0, yp], [220.0, yp]], "width": 2 * half}]}
    elif kind == 1:  # raster whose top row's top edge lies at y - c
        res = 10.0
        rows = int(rng.integers(1, 5))
        cells = rng.random((rows, 8)) < 0.6
        cells[-1, :] = True
        obstacles = {
            "rasters": [_raster_of(cells, res, (100.0, y - c - rows * res))],
        }
    else:  # the wall inside a region's hole, the hole's edges at exactly c above and below
        obstacles = {
            "regions": [
                {
                    "outer": [[20.0, 20.0], [280.0, 20.0], [280.0, 180.0], [20.0, 180.0]],
                    "holes": [[[40.0, y - c], [260.0, y - c], [260.0, y + c], [40.0, y + c]]],
                }
            ]
        }
        return _scene("site_tangent_pipe", w, h, c, [[40.0 + c, y], [260.0 - c, y]], False, obstacles)
    return _scene("site_tangent_pipe", w, h, c, [[20.0, y], [280.0, y]], False, obstacles)


def _raster_of(cells: np.ndarray, res: float, origin, yaw: float = 0.0) -> Any:
    from beadpath.scene import Raster

    return Raster.of(cells, res, origin, yaw)


def _site_gap(rng: Rng) -> Any:
    """A wall through a gap exactly ``2 c`` wide: between two raster cells, two straight
    pipes, or two regions, the vertices on both sides."""
    w, h = 300.0, 300.0
    c = float(rng.integers(2, 10))
    x = 150.0
    kind = int(rng.integers(0, 3))
    if kind == 0:
        res = 2.0 * c
        cells = np.ones((1, 15), bool)
        cells[0, 7] = False  # the gap: one cell, 2c wide
        obstacles = {"rasters": [_raster_of(cells, res, (x - 7.5 * res, 150.0))]}
    elif kind == 1:
        half = float(rng.integers(1, 10))
        obstacles = {
            "polylines": [
                {"points": [[20.0, 150.0], [x - c - half, 150.0]], "width": 2 * half},
                {"points": [[x + c + half, 150.0], [280.0, 150.0]], "width": 2 * half},
            ]
        }
    else:
        obstacles = {
            "regions": [
                {"outer": [[0.0, 140.0], [x - c, 140.0], [x - c, 160.0], [0.0, 160.0]], "holes": []},
                {
                    "outer": [[x + c, 140.0], [300.0, 140.0], [300.0, 160.0], [x + c, 160.0]],
                    "holes": [[[x + c + 20, 145.0], [x + c + 40, 145.0], [x + c + 30, 155.0]]],
                },
            ]
        }
    return _scene("site_gap", w, h, c, [[x, 40.0], [x, 260.0]], False, obstacles)


#: The ``--kinds`` families, by name.
KIND_FAMILIES: dict[str, Callable[[Rng], Any]] = {
    "site_random": _site_random,
    "site_tangent": _site_tangent_pipe,
    "site_gap": _site_gap,
    "site_zero": _site_zero,
}


#: The ``--kinds`` families built so that a path runs exactly at the clearance.
KIND_DEGENERATE: tuple[str, ...] = ("site_tangent", "site_gap", "site_zero")


def site_scene(family: str, seed: int) -> Any:
    """The ``--kinds`` scene of ``family`` for ``seed``."""
    rng = np.random.default_rng(seed)
    scene = KIND_FAMILIES[family](rng)
    meta = {"soundness": {"family": family, "scene_seed": seed, "degenerate": family in KIND_DEGENERATE}}
    return scene.model_copy(update={"name": f"soundness-{family}-{seed}", "meta": meta})
