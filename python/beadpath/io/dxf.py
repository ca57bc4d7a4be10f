"""DXF drawings (with ``ezdxf``, the ``dxf`` extra): a floor plan's model space as obstacles,
structures and the workspace.

Each entity's layer (an entity inside a block on layer ``0`` takes its INSERT's layer) has a
role (:class:`~beadpath.io.roles.RoleMap`, option ``layers``): ``obstacle`` (the default),
``structure``, ``workspace`` or ``ignore`` (dimensions, text, grids, ``Defpoints``).
Annotation entities (TEXT, MTEXT, DIMENSION, LEADER, ...) are skipped on every layer.

Obstacles, in millimetres (``$INSUNITS``, or the ``units`` option):

- CIRCLE -> a circle (radius 0: a point); under a non-uniform block scale it is an ellipse;
- closed shapes -> polygons: a closed LWPOLYLINE / 2D POLYLINE without width (arcs from
  bulges), a full ELLIPSE, a closed SPLINE, SOLID / TRACE, and each HATCH's boundary paths
  (polyline paths with bulges; edge paths of lines, arcs, elliptic arcs and splines);
- holes: the boundary paths of a HATCH nest by the even-odd rule (a path inside another is
  its hole, a path inside that hole an island), giving ``region`` obstacles. Closed
  LWPOLYLINE / POLYLINE outlines drawn in model space on one layer, with the same height
  range, nest the same way (an outer wall outline with the room's outline inside it is a
  wall with a hole; a column outline inside the room is an obstacle again); each hole is
  named in the outer shape's provenance note. Circles, ellipses, splines and the
  outlines inside blocks (a symbol's lines) never become holes; option
  ``holes="filled"`` turns nesting off (every closed outline filled). Outlines that
  overlap without one containing the other stay separate obstacles;
- open shapes -> thick polylines: LINE, open LWPOLYLINE / POLYLINE (bulges kept as exact
  arcs), ARC (an exact arc), open ELLIPSE and SPLINE (flattened). The width is the
  entity's (LWPOLYLINE ``const_width``, else the largest start / end width; POLYLINE
  widths), else ``line_width``. A closed LWPOLYLINE with a width is a closed thick
  polyline (a ring), not a filled shape;
- INSERT: the block's entities with the insert's transform (nested to
  :data:`MAX_BLOCK_DEPTH`; MINSERT grids expanded); a non-uniform scale turns circles and
  arcs into ellipses and elliptic arcs.

Curves that are not kept exact are replaced by outlines that lie OUTSIDE the true shape,
within ``tolerance`` (mm) of it: an arc of a closed outline bulging outwards by its
circumscribed polyline (tangent segments), an arc bulging inwards by chords (the same
for elliptic arcs, through the affine map of a circle); a spline by chords within a third
of the tolerance, the outline then grown by the chords' band; an open flattened curve by
chords, its width grown by twice the chord error. The provenance note says what was done.

Heights: an entity with a ``thickness`` gets ``z = (elevation, elevation + thickness)``
(mm); the ``height`` option ``(z0, z1)`` drops obstacles whose range misses that band
(obstacles without a height are always kept).

Structures (role ``structure``): an LWPOLYLINE or POLYLINE (open or closed) or a chain of
LINEs joined end to end, its vertices in print order; a bulge there is an error (a
structure is its vertices). The workspace (role ``workspace``) is the bounding box of the
entities on those layers.

Bad files raise :class:`~beadpath.errors.SiteFileError` naming the file, the entity
(handle and layer) and what to change: unreadable, truncated or damaged files (whatever
ezdxf raises; ``ezdxf.recover`` is not tried, as a repaired drawing may have lost
obstacles: the message asks for the file to be saved again from CAD), an unknown
``$INSUNITS``, a closed outline that crosses itself (where), NaN or infinite
coordinates, a role the ``layers`` option asks for that no entity has, blocks nested
deeper than :data:`MAX_BLOCK_DEPTH`, more than :data:`MAX_ENTITIES` entities or
:data:`MAX_POINTS` curve vertices (a tolerance too small). ``$INSUNITS`` = 0 (unitless)
reads millimetres with a warning. Degenerate entities are kept with a warning: a circle
of radius 0 or a zero-length line or arc as a point, a closed outline without area as a
line.
"""

from __future__ import annotations

import bisect
import functools
import itertools
import math
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from beadpath.errors import InvalidInputError, SiteFileError, shorten
from beadpath.io.model import ImportedObstacle, ImportedStructure, Provenance, SceneParts, ThickPolyline
from beadpath.io.roles import RoleMap
from beadpath.io.units import mm_per

__all__ = [
    "INSUNITS",
    "MAX_BLOCK_DEPTH",
    "MAX_DXF_BYTES",
    "MAX_ENTITIES",
    "MAX_POINTS",
    "load_dxf",
    "sniff_dxf",
]

#: Largest DXF file read (bytes): 256 MiB.
MAX_DXF_BYTES = 256 * 1024 * 1024
#: Most entities converted, each block insert's entities counted once per insert.
MAX_ENTITIES = 200_000
#: Deepest nesting of block inserts (a block that inserts itself meets it).
MAX_BLOCK_DEPTH = 16
#: Most outline vertices made from curves (arcs, ellipses, splines) in one file (a
#: spline's subdivisions count as vertices too).
MAX_POINTS = 2_000_000

#: ``$INSUNITS`` codes -> millimetres per drawing unit (0, unitless, is not here).
INSUNITS: dict[int, tuple[str, float]] = {
    1: ("inches", 25.4),
    2: ("feet", 304.8),
    3: ("miles", 1_609_344.0),
    4: ("millimeters", 1.0),
    5: ("centimeters", 10.0),
    6: ("meters", 1000.0),
    7: ("kilometers", 1_000_000.0),
    8: ("microinches", 25.4e-6),
    9: ("mils", 0.0254),
    10: ("yards", 914.4),
    11: ("angstroms", 1e-7),
    12: ("nanometers", 1e-6),
    13: ("microns", 1e-3),
    14: ("decimeters", 100.0),
    15: ("decameters", 10_000.0),
    16: ("hectometers", 100_000.0),
    21: ("US survey feet", 1200.0 / 3937.0 * 1000.0),
    22: ("US survey inches", 100.0 / 3937.0 * 1000.0),
    23: ("US survey yards", 3600.0 / 3937.0 * 1000.0),
    24: ("US survey miles", 6336000.0 / 3937.0 * 1000.0),
}

#: Entities that carry no site geometry: skipped on every layer.
_ANNOTATION_NAMES = (
    "TEXT MTEXT DIMENSION ARC_DIMENSION LARGE_RADIAL_DIMENSION LEADER MLEADER MULTILEADER "
    "TOLERANCE ATTRIB ATTDEF VIEWPORT IMAGE WIPEOUT PDFUNDERLAY DWFUNDERLAY DGNUNDERLAY "
    "ACAD_TABLE OLE2FRAME XLINE RAY ACAD_PROXY_ENTITY SHAPE"
)
ANNOTATIONS = frozenset(_ANNOTATION_NAMES.split())
_TAU = 2.0 * math.pi

Point = tuple[float, float]

#: What numpy and ezdxf raise on bad data (besides ezdxf's DXFError and shapely's errors).
_LIBRARY_ERRORS = (ValueError, ArithmeticError, IndexError, KeyError, TypeError, AttributeError)


def sniff_dxf(head: bytes) -> bool:
    """True when the first bytes of a file look like DXF: binary DXF's sentinel, or ASCII
    group code 0 with ``SECTION`` first (after 999 comments)."""
    if head.startswith(b"AutoCAD Binary DXF"):
        return True
    lines = head.decode("latin-1").splitlines()
    i = 0
    while i + 1 < len(lines):
        code, value = lines[i].strip(), lines[i + 1].strip()
        if code == "999":
            i += 2
            continue
        return code == "0" and value == "SECTION"
    return False


# ---------------------------------------------------------------------------------------
# transforms


@dataclass(frozen=True)
class _Xf:
    """An affine map of 3D points, row-vector convention like ezdxf's Matrix44: rows
    ``x``, ``y``, ``z`` are the images of the unit vectors, ``t`` of the origin."""

    m: tuple[float, ...]  # 12 floats: x row, y row, z row, translation

    @staticmethod
    def of(mat: Any) -> _Xf:
        rows = [mat.get_row(i) for i in range(4)]
        return _Xf(tuple(v for r in rows for v in r[:3]))

    @staticmethod
    def scale_shift(f: float, ox: float, oy: float) -> _Xf:
        """Subtract ``(ox, oy)`` then scale by ``f``."""
        return _Xf((f, 0.0, 0.0, 0.0, f, 0.0, 0.0, 0.0, f, -ox * f, -oy * f, 0.0))

    def then(self, other: _Xf) -> _Xf:
        """This map, then ``other``."""
        a, b = self.m, other.m
        out = []
        for r in range(4):
            x, y, z = a[3 * r], a[3 * r + 1], a[3 * r + 2]
            for c in range(3):
                v = x * b[c] + y * b[3 + c] + z * b[6 + c]
                if r == 3:
                    v += b[9 + c]
                out.append(v)
        return _Xf(tuple(out))

    def pt(self, x: float, y: float, z: float = 0.0) -> tuple[float, float, float]:
        m = self.m
        return (
            x * m[0] + y * m[3] + z * m[6] + m[9],
            x * m[1] + y * m[4] + z * m[7] + m[10],
            x * m[2] + y * m[5] + z * m[8] + m[11],
        )

    def xy(self, x: float, y: float, z: float = 0.0) -> Point:
        m = self.m
        return (float(x * m[0] + y * m[3] + z * m[6] + m[9]), float(x * m[1] + y * m[4] + z * m[7] + m[10]))

    def vec(self, x: float, y: float, z: float = 0.0) -> tuple[float, float, float]:
        m = self.m
        return (
            x * m[0] + y * m[3] + z * m[6],
            x * m[1] + y * m[4] + z * m[7],
            x * m[2] + y * m[5] + z * m[8],
        )

    def linear2(self) -> tuple[float, float, float, float]:
        """The plan part ``(a, b, c, d)``: x' = a x + b y, y' = c x + d y (+ shift)."""
        m = self.m
        return m[0], m[3], m[1], m[4]

    def similarity(self) -> tuple[float, int] | None:
        """``(scale, +1 or -1)`` when the plan part is a similarity (a mirror: -1), else None."""
        a, b, c, d = self.linear2()
        s1, s2 = math.hypot(a, c), math.hypot(b, d)
        big = max(s1, s2)
        if big == 0.0 or abs(s1 - s2) > 1e-9 * big or abs(a * b + c * d) > 1e-9 * big * big:
            return None
        return s1, (1 if a * d - b * c > 0 else -1)

    def stretch(self) -> float:
        """The largest factor the plan part scales a length by."""
        return _norm2(*self.linear2())

    def tilted(self) -> bool:
        """Whether the map's plane is not the plan (x or y axis gets a z part, or z gets xy)."""
        m = self.m
        big = max(abs(v) for v in m[:9]) or 1.0
        return max(abs(m[2]), abs(m[5]), abs(m[6]), abs(m[7])) > 1e-9 * big


def _norm2(a: float, b: float, c: float, d: float) -> float:
    """The spectral norm of [[a, b], [c, d]]."""
    s = a * a + b * b + c * c + d * d
    det = a * d - b * c
    return math.sqrt(max(0.0, (s + math.sqrt(max(0.0, s * s - 4 * det * det))) / 2))


# ---------------------------------------------------------------------------------------
# curve pieces and their outside approximations


@dataclass
class _Conic:
    """An elliptic (or circular) arc ``c + u cos t + v sin t`` from ``t0`` to ``t1``."""

    c: Point
    u: Point
    v: Point
    t0: float
    t1: float
    bulge: float | None = None  # the DXF bulge it was drawn with (in its own plane)
    p: Point | None = None  # exact start and end (a polyline's vertices), when known
    q: Point | None = None

    def at(self, t: float, k: float = 1.0) -> Point:
        ct, st = math.cos(t) * k, math.sin(t) * k
        return (self.c[0] + self.u[0] * ct + self.v[0] * st, self.c[1] + self.u[1] * ct + self.v[1] * st)

    @property
    def start(self) -> Point:
        return self.p if self.p is not None else self.at(self.t0)

    @property
    def end(self) -> Point:
        return self.q if self.q is not None else self.at(self.t1)

    def reversed(self) -> _Conic:
        b = None if self.bulge is None else -self.bulge
        return _Conic(self.c, self.u, self.v, self.t1, self.t0, b, self.q, self.p)

    def det(self) -> float:
        return self.u[0] * self.v[1] - self.u[1] * self.v[0]

    def turns_left(self) -> bool:
        return self.det() * (self.t1 - self.t0) > 0

    def area2(self) -> float:
        """Twice the signed area swept from the origin (Green's theorem), exact."""
        (cx, cy), (ux, uy), (vx, vy) = self.c, self.u, self.v
        dc, ds = math.cos(self.t1) - math.cos(self.t0), math.sin(self.t1) - math.sin(self.t0)
        dx, dy = ux * dc + vx * ds, uy * dc + vy * ds
        return cx * dy - cy * dx + self.det() * (self.t1 - self.t0)

    def amax(self) -> float:
        return _norm2(self.u[0], self.v[0], self.u[1], self.v[1])

    def steps(self, tol: float, outside: bool, budget: _Budget) -> int:
        """Pieces of the parameter span so that the tangent (``outside``) or chord
        polyline stays within ``tol`` of the arc."""
        span, a = abs(self.t1 - self.t0), self.amax()
        if a <= tol:
            phi = math.pi / 2
        elif outside:
            phi = 2 * math.acos(a / (a + tol))
        else:
            phi = 2 * math.acos(1 - tol / a)
        n = max(1, math.ceil(span / min(phi, math.pi / 2) - 1e-12))
        budget.take(n)
        return n

    def inner(self, tol: float, outside: bool, budget: _Budget) -> list[Point]:
        """The vertices strictly between start and end: tangent-line corners (outside the
        arc) or chord points (inside the arc's bulge)."""
        n = self.steps(tol, outside, budget)
        dt = (self.t1 - self.t0) / n
        if outside:
            k = 1.0 / math.cos(dt / 2)
            t = self.t0 + (np.arange(n) + 0.5) * dt
        else:
            k = 1.0
            t = self.t0 + np.arange(1, n) * dt
        if n < 8:
            return [self.at(float(ti), k) for ti in t]
        ct, st = np.cos(t) * k, np.sin(t) * k
        xs = self.c[0] + self.u[0] * ct + self.v[0] * st
        ys = self.c[1] + self.u[1] * ct + self.v[1] * st
        return list(zip(xs.tolist(), ys.tolist(), strict=True))


def _arc_ends(c: _Conic, p: Point, q: Point, bulge: float) -> _Conic:
    """The arc ``c`` from vertex ``p`` to vertex ``q`` (exactly), drawn with ``bulge``."""
    return _Conic(c.c, c.u, c.v, c.t0, c.t1, bulge, p, q)


@dataclass
class _Line:
    p: Point
    q: Point

    @property
    def start(self) -> Point:
        return self.p

    @property
    def end(self) -> Point:
        return self.q

    def reversed(self) -> _Line:
        return _Line(self.q, self.p)

    def area2(self) -> float:
        return self.p[0] * self.q[1] - self.p[1] * self.q[0]


@dataclass
class _Chords:
    """A curve (spline) flattened to ``points``: the curve lies within ``dev`` of them."""

    points: list[Point]
    dev: float

    @property
    def start(self) -> Point:
        return self.points[0]

    @property
    def end(self) -> Point:
        return self.points[-1]

    def reversed(self) -> _Chords:
        return _Chords(self.points[::-1], self.dev)

    def area2(self) -> float:
        p = np.asarray(self.points, dtype=float)
        return float((p[:-1, 0] * p[1:, 1] - p[:-1, 1] * p[1:, 0]).sum())


_Piece = _Conic | _Line | _Chords


class _Budget:
    """Counts the vertices made from curves against :data:`MAX_POINTS`."""

    def __init__(self, source: str) -> None:
        self.left = MAX_POINTS
        self.source = source
        self.item = ""

    def take(self, n: int) -> None:
        self.left -= n
        if self.left < 0:
            raise SiteFileError(
                self.source,
                self.item,
                "tolerance",
                "too small",
                f"the curves need more than {MAX_POINTS:,} vertices at this tolerance: "
                "raise the tolerance option (mm)",
            )


def _bulge_conic(p: Point, q: Point, b: float) -> _Conic:
    """The arc from ``p`` to ``q`` of DXF bulge ``b`` (tan of a quarter of its angle, + ccw)."""
    theta = 4.0 * math.atan(b)
    dx, dy = q[0] - p[0], q[1] - p[1]
    chord = math.hypot(dx, dy)
    r = chord / (2.0 * math.sin(abs(theta) / 2.0))
    # the centre lies on the chord's bisector, at signed distance h to its left
    h = r * math.cos(theta / 2.0) * (1 if b > 0 else -1)
    mx, my = (p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0
    cx, cy = mx - dy / chord * h, my + dx / chord * h
    a0 = math.atan2(p[1] - cy, p[0] - cx)
    return _Conic((cx, cy), (r, 0.0), (0.0, r), a0, a0 + theta)


def _conic_through(xf: _Xf, cx: float, cy: float, z: float, r1: Point, r2: Point, t0: float, t1: float):
    """The image under ``xf`` of the arc ``c + r1 cos t + r2 sin t`` (in the entity's plane)."""
    u, v = xf.vec(r1[0], r1[1]), xf.vec(r2[0], r2[1])
    return _Conic(xf.xy(cx, cy, z), (u[0], u[1]), (v[0], v[1]), t0, t1)


def _ring_outline(
    pieces: list[_Piece], as_hole: bool, tol: float, budget: _Budget
) -> tuple[list[Point], list[list[Point]]]:
    """The vertices of a closed ring of ``pieces`` approximated outside the region it bounds
    (``as_hole``: the region is outside the ring), and the chord polylines of its splines
    (whose band of half-width ``dev`` the caller adds to, or cuts from, the region)."""
    area2 = sum(p.area2() for p in pieces)
    if not _close(pieces[-1].end, pieces[0].start):
        area2 += _Line(pieces[-1].end, pieces[0].start).area2()
    # the region on the left: an outer ring counter-clockwise, a hole clockwise
    if (area2 > 0) == as_hole:
        pieces = [p.reversed() for p in reversed(pieces)]
    out: list[Point] = []
    bands: list[list[Point]] = []
    for p in pieces:
        if not out or not _close(out[-1], p.start):
            out.append(p.start)
        if isinstance(p, _Conic):
            out.extend(p.inner(tol, p.turns_left(), budget))
        elif isinstance(p, _Chords):
            out.extend(p.points[1:-1])
            bands.append(p.points)
        out.append(p.end)
    if len(out) > 1 and _close(out[-1], out[0]):
        out.pop()
    return out, bands


def _open_chords(pieces: list[_Piece], tol: float, budget: _Budget) -> tuple[list[Point], float]:
    """An open chain of pieces as chord vertices, and the largest distance of the true
    curve from them (conics: sagitta <= ``tol``; splines: their ``dev``)."""
    out: list[Point] = []
    dev = 0.0
    for p in pieces:
        if not out or not _close(out[-1], p.start):
            out.append(p.start)
        if isinstance(p, _Conic):
            out.extend(p.inner(tol, False, budget))
            dev = max(dev, tol)
        elif isinstance(p, _Chords):
            out.extend(p.points[1:-1])
            dev = max(dev, p.dev)
        out.append(p.end)
    return out, dev


# ---------------------------------------------------------------------------------------
# B-splines: Bezier pieces by knot insertion, flattened with the convex-hull bound


def _bspline_beziers(ctrl: np.ndarray, knots: list[float], p: int) -> list[np.ndarray]:
    """The Bezier pieces (each ``(p + 1, dim)``) of the B-spline of degree ``p`` with
    control points ``ctrl`` (homogeneous rows for a rational spline) and ``knots``."""
    cps = [row for row in ctrl]
    t = list(knots)
    lo, hi = t[p], t[len(cps)]
    for u in sorted({v for v in t if lo <= v <= hi}):
        while bisect.bisect_right(t, u) - bisect.bisect_left(t, u) < p:
            # the span the insertion works in: t[k] <= u < t[k+1] (at the end: t[k] < u)
            k = min(len(cps), bisect.bisect_left(t, u) if u == hi else bisect.bisect_right(t, u)) - 1
            new = cps[: k - p + 1]
            for i in range(k - p + 1, k + 1):
                den = t[i + p] - t[i]
                a = 0.0 if den == 0 else (u - t[i]) / den
                new.append((1 - a) * cps[i - 1] + a * cps[i])
            new.extend(cps[k:])
            cps = new
            t.insert(k + 1, u)
    return [np.array(cps[k - p : k + 1]) for k in range(p, len(cps)) if t[k] < t[k + 1]]


def _split_matrices(p: int) -> tuple[np.ndarray, np.ndarray]:
    """The de Casteljau matrices of a degree-``p`` Bezier's halves: ``left = L @ b``, ``right = R @ b``."""
    left = np.zeros((p + 1, p + 1))
    right = np.zeros((p + 1, p + 1))
    for i in range(p + 1):
        for k in range(i + 1):
            left[i, k] = math.comb(i, k) / 2**i
        for k in range(i, p + 1):
            right[i, k] = math.comb(p - i, k - i) / 2 ** (p - i)
    return left, right


@functools.lru_cache(maxsize=64)
def _uniform_split(p: int, m: int) -> np.ndarray:
    """``(m, p + 1, p + 1)``: the matrices of a degree-``p`` Bezier's pieces on
    ``[k / m, (k + 1) / m]`` (the right part after ``a``, then the left part of that)."""

    def bern(n: int, k: int, t: float) -> float:
        return math.comb(n, k) * t**k * (1 - t) ** (n - k)

    out = np.zeros((m, p + 1, p + 1))
    for k in range(m):
        a, b = k / m, (k + 1) / m
        right = np.zeros((p + 1, p + 1))
        for i in range(p + 1):
            for j in range(i, p + 1):
                right[i, j] = bern(p - i, j - i, a)
        t = (b - a) / (1 - a)
        left = np.zeros((p + 1, p + 1))
        for i in range(p + 1):
            for j in range(i + 1):
                left[i, j] = bern(i, j, t)
        out[k] = left @ right
    return out


def _hull_devs(xy: np.ndarray) -> np.ndarray:
    """Per piece ``(n, p + 1, 2)``: the largest distance of its inner control points from
    the segment between its end points."""
    a, b = xy[:, :1, :], xy[:, -1:, :]
    d = b - a
    len2 = (d**2).sum(axis=2)
    mid = xy[:, 1:-1, :] - a
    s = np.clip((mid * d).sum(axis=2) / np.where(len2 > 0, len2, 1.0), 0.0, 1.0)
    s = np.where(len2 > 0, s, 0.0)
    return np.sqrt(((mid - s[:, :, None] * d) ** 2).sum(axis=2)).max(axis=1, initial=0.0)


def _flatten_spline(
    hctrl: np.ndarray, knots: list[float], p: int, dev: float, budget: _Budget
) -> list[Point]:
    """Chord vertices of the (rational, homogeneous ``(w x, w y, w)``) B-spline such that the
    curve lies within ``dev`` of them: each Bezier piece is halved until its control points
    (whose convex hull holds it, weights > 0) lie within ``dev`` of its chord. All pieces
    of a level are split at once; ``keys`` keep their order along the curve."""
    cur = np.array(_bspline_beziers(hctrl, knots, p))
    start = cur[0, 0, :2] / cur[0, 0, 2]
    left, right = _split_matrices(p)
    keys = np.arange(len(cur), dtype=float)
    size = 1.0
    if p > 1:
        # a first uniform split into m pieces each (a piece's deviation falls as 1/m^2),
        # then halving where that is not enough
        worst = float(_hull_devs(cur[:, :, :2] / cur[:, :, 2:3]).max())
        m = int(min(256, max(1, math.ceil(math.sqrt(worst / dev)))))
        if m > 1:
            budget.take(len(cur) * m)
            cur = np.einsum("mij,njk->nmik", _uniform_split(p, m), cur).reshape(-1, p + 1, cur.shape[2])
            keys = (keys[:, None] + np.arange(m)[None, :] / m).reshape(-1)
            size = 1.0 / m
    got_keys: list[np.ndarray] = []
    got_ends: list[np.ndarray] = []
    while len(cur):
        budget.take(len(cur))
        xy = cur[:, :, :2] / cur[:, :, 2:3]
        ok = _hull_devs(xy) <= dev if p > 1 else np.ones(len(cur), dtype=bool)
        got_keys.append(keys[ok])
        got_ends.append(xy[ok, -1, :])
        bad = cur[~ok]
        size /= 2
        cur = np.concatenate([np.einsum("ij,njk->nik", left, bad), np.einsum("ij,njk->nik", right, bad)])
        keys = np.concatenate([keys[~ok], keys[~ok] + size])
    order = np.argsort(np.concatenate(got_keys), kind="stable")
    pts = np.concatenate([start[None, :], np.concatenate(got_ends)[order]])
    keep = np.ones(len(pts), dtype=bool)
    keep[1:] = np.abs(np.diff(pts, axis=0)).max(axis=1) > 1e-9 * np.maximum(1.0, np.abs(pts[1:]).max(axis=1))
    return list(map(tuple, pts[keep].tolist()))


# ---------------------------------------------------------------------------------------
# the importer


@dataclass
class _Ctx:
    """Where an entity sits: its transform (entity plane -> plan, mm), the INSERT handles
    above it, the layer an entity on layer 0 takes, and the nesting depth."""

    xf: _Xf
    path: tuple[str, ...] = ()
    layer: str | None = None
    depth: int = 0
    block: str | None = None


@dataclass
class _Closed:
    """A closed shape before nesting: its ring of pieces, or an exact circle."""

    pieces: list[_Piece]
    prov: Provenance
    z: tuple[float, float] | None
    group: tuple[Any, ...] | None  # shapes of one group nest (None: alone)
    circle: tuple[float, float, float] | None = None
    outer: Any = None  # shapely polygon outside the shape
    ring: list[Point] | None = None  # its vertices, while they are the polygon as it is
    seq: int = 0  # the entity's place in the drawing (the obstacles keep the drawing's order)
    bands: list[list[Point]] = field(default_factory=list)


def _check_options(units, layers, height, line_width, tolerance, origin, holes):
    if units is not None:
        mm_per(units)
    roles = RoleMap.of(layers)

    def number(name: str, value: Any, minimum: float | None = None, strict: bool = False) -> float:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
        if ok and minimum is not None:
            ok = value > minimum if strict else value >= minimum
        if not ok:
            bound = "" if minimum is None else (" > " if strict else " >= ") + f"{minimum:g}"
            raise InvalidInputError.of(name, repr(value), f"must be a finite number{bound}")
        return float(value)

    def pair(name: str, value: Any) -> tuple[float, float] | None:
        if value is None:
            return None
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            raise InvalidInputError.of(name, repr(value), "must be a pair of numbers")
        return number(f"{name}[0]", value[0]), number(f"{name}[1]", value[1])

    band = pair("height", height)
    if band is not None and band[0] > band[1]:
        raise InvalidInputError.of("height", repr(height), "must read (z0, z1) with z0 <= z1")
    if holes not in ("nested", "filled"):
        raise InvalidInputError.of("holes", repr(holes), "must be 'nested' or 'filled'")
    return (
        roles,
        band,
        number("line_width", line_width, 0.0),
        number("tolerance", tolerance, 0.0, strict=True),
        pair("origin", origin) or (0.0, 0.0),
    )


def load_dxf(
    path: str | Path,
    *,
    units: str | None = None,
    layers: Iterable[str] | Mapping[str, Any] | None = None,
    height: tuple[float, float] | None = None,
    line_width: float = 0.0,
    tolerance: float = 0.5,
    origin: tuple[float, float] | None = None,
    holes: str = "nested",
) -> SceneParts:
    """Read the DXF drawing ``path`` (see the module doc) into :class:`SceneParts`.

    ``units`` overrides ``$INSUNITS``; ``layers`` are ``ROLE=PATTERN`` role patterns;
    ``height`` the band (mm) an obstacle's height range must meet; ``line_width`` (mm) the
    width of open shapes that have none; ``tolerance`` (mm) the largest distance of an
    approximated curve from the true one (always outside it); ``origin`` (drawing units)
    is subtracted first; ``holes`` ``"nested"`` or ``"filled"`` (closed shapes on a layer
    nesting into regions, or not)."""
    roles, band, width0, tol, (ox, oy) = _check_options(
        units, layers, height, line_width, tolerance, origin, holes
    )
    try:
        import ezdxf
        from ezdxf.lldxf.const import DXFError
    except ImportError:
        raise InvalidInputError.of(
            "format", "'dxf'", "needs the optional extra: pip install 'beadpath[dxf]'"
        ) from None
    p = Path(path)
    src = str(p)
    try:
        size = p.stat().st_size
    except OSError as exc:
        raise SiteFileError(src, "", "path", repr(src), f"cannot read: {exc.strerror or exc}") from None
    if size > MAX_DXF_BYTES:
        raise SiteFileError(
            src,
            "",
            "file",
            f"{size:,} bytes",
            f"over the limit of {MAX_DXF_BYTES:,} bytes: split the drawing",
        )
    try:
        doc = ezdxf.readfile(src)
    except (MemoryError, RecursionError):
        raise SiteFileError(src, "", "file", "not readable DXF", "too large or nested too deeply") from None
    except Exception as exc:  # ezdxf raises many kinds on a damaged file: never a traceback
        reason = shorten(str(exc).strip()) or type(exc).__name__
        raise SiteFileError(
            src,
            "",
            "file",
            "not readable DXF",
            f"{reason} (the file is truncated or damaged: save it again from the CAD program, "
            "e.g. after AUDIT/RECOVER)",
        ) from None
    reader = _Reader(src, doc, roles, band, width0, tol, holes, units, (ox, oy), DXFError)
    return reader.run()


class _Reader:
    def __init__(self, src, doc, roles, band, width0, tol, holes, units, origin, dxferror):
        self.src, self.doc, self.roles, self.band = src, doc, roles, band
        self.width0, self.tol, self.holes = width0, tol, holes
        self.explicit = roles.patterns
        self.DXFError = dxferror
        from shapely.errors import ShapelyError

        self.errors = (*_LIBRARY_ERRORS, dxferror, ShapelyError)
        self.parts = SceneParts(source=src, format="dxf")
        self.budget = _Budget(src)
        self.count = 0
        self.seq = 0
        self.order: list[int] = []
        self.closed: list[_Closed] = []
        self.lines: list[tuple[Point, Point, Provenance]] = []  # structure LINEs to chain
        self.workspace: list[tuple[float, float, float, float]] = []
        self.layers_seen: dict[str, str] = {}
        self.skipped: dict[str, list[str]] = {}
        self.dropped_by_height = 0
        self.tilted: list[str] = []
        self.factor, self.unit_name = self._units(units)
        self.root = _Xf.scale_shift(self.factor, origin[0], origin[1])

    # -- header -------------------------------------------------------------------------
    def _units(self, units: str | None) -> tuple[float, str]:
        code = self.doc.header.get("$INSUNITS", 0)
        if units is not None:
            f = mm_per(units)
            if isinstance(code, int) and code in INSUNITS and abs(INSUNITS[code][1] - f) > 1e-12 * f:
                self.parts.warnings.append(
                    f"units {units!r} given: the drawing's $INSUNITS = {code} "
                    f"({INSUNITS[code][0]}) is overridden"
                )
            return f, units
        if not isinstance(code, int) or isinstance(code, bool):
            raise SiteFileError(self.src, "header", "$INSUNITS", repr(code), "must be an integer unit code")
        if code == 0:
            self.parts.warnings.append(
                "$INSUNITS = 0 (unitless): the drawing is read in millimetres; "
                "give units (e.g. units='m') if not"
            )
            return 1.0, "mm"
        if code not in INSUNITS:
            raise SiteFileError(
                self.src,
                "header",
                "$INSUNITS",
                str(code),
                "not a unit code of a site drawing (1-16, 21-24): set $INSUNITS in the drawing "
                "(4 = mm, 6 = m) or give the units option",
            )
        return INSUNITS[code][1], INSUNITS[code][0]

    # -- the walk -----------------------------------------------------------------------
    def run(self) -> SceneParts:
        msp = self.doc.modelspace()
        ctx = _Ctx(self.root)
        n_any = 0
        for e in msp:
            n_any += 1
            try:
                self.entity(e, ctx)
            except (SiteFileError, InvalidInputError):
                raise
            except self.errors as exc:  # a damaged entity the reader let through
                h = getattr(e.dxf, "handle", None) or "?"
                raise SiteFileError(
                    self.src,
                    f"handle {h}",
                    "entity",
                    type(e).__name__.upper(),
                    f"cannot read it ({exc}): the file is damaged, save it again from the CAD program",
                ) from None
        if n_any == 0:
            raise SiteFileError(
                self.src, "", "model space", "empty", "the drawing has no entities in model space"
            )
        self.finish_closed()
        self.finish_lines()
        self.finish()
        return self.parts

    def where(self, e: Any, ctx: _Ctx, layer: str) -> str:
        return f"handle {self.handle(e, ctx)} on layer {layer}"

    def handle(self, e: Any, ctx: _Ctx) -> str:
        h = e.dxf.get("handle", None) or "?"
        return "/".join((*ctx.path, h))

    def prov(self, e: Any, ctx: _Ctx, layer: str, note: str = "") -> Provenance:
        if ctx.block is not None:
            inblock = f"in block {ctx.block!r}"
            note = f"{inblock}; {note}" if note else inblock
        return Provenance(self.src, "dxf", e.dxftype(), self.handle(e, ctx), note, layer)

    def error(self, e: Any, ctx: _Ctx, layer: str, field: str, value: Any, reason: str) -> SiteFileError:
        return SiteFileError(self.src, self.where(e, ctx, layer), field, value, reason)

    def entity(self, e: Any, ctx: _Ctx) -> None:
        kind = e.dxftype()
        if kind in ANNOTATIONS:
            return
        layer = e.dxf.get("layer", "0")
        if ctx.layer is not None and layer == "0":
            layer = ctx.layer
        if kind == "INSERT":
            self.insert(e, ctx, layer)
            return
        role = self.layers_seen.get(layer)
        if role is None:
            role = self.layers_seen[layer] = self.roles.role(layer)
        self.count += 1
        self.seq += 1
        if self.count > MAX_ENTITIES:
            raise self.error(
                e,
                ctx,
                layer,
                "entities",
                f"over {MAX_ENTITIES:,}",
                "the drawing (with its block inserts) is too large",
            )
        if role == "ignore":
            return
        self.budget.item = self.where(e, ctx, layer)
        n_closed = len(self.closed)
        try:
            if role == "structure":
                self.structure(e, ctx, layer, kind)
            elif role == "workspace":
                before = len(self.parts.obstacles), len(self.closed)
                self.obstacle(e, ctx, layer, kind)
                self.take_workspace(before)
            else:
                self.obstacle(e, ctx, layer, kind)
        except (SiteFileError, InvalidInputError):
            raise
        except self.errors as exc:
            raise self.error(
                e, ctx, layer, kind, "unreadable", f"cannot read its geometry ({exc}): redraw or explode it"
            ) from None
        for c in self.closed[n_closed:]:
            c.seq = self.seq
            if not all(_finite(q) for q in c.pieces):
                raise self.bad_numbers(c.prov)

    def skip(self, kind: str, where: str) -> None:
        self.skipped.setdefault(kind, []).append(where)

    def insert(self, e: Any, ctx: _Ctx, layer: str) -> None:
        if ctx.depth >= MAX_BLOCK_DEPTH:
            raise self.error(
                e,
                ctx,
                layer,
                "block nesting",
                f"deeper than {MAX_BLOCK_DEPTH}",
                "blocks insert each other too deeply (does a block insert itself?): explode the inner blocks",
            )
        block = e.block()
        name = e.dxf.get("name", "?")
        if block is None:
            self.parts.warnings.append(
                f"{self.where(e, ctx, layer)}: INSERT of a missing block {name!r}, skipped"
            )
            return
        if block.block is not None and (block.block.is_xref or block.block.is_xref_overlay):
            self.parts.warnings.append(
                f"{self.where(e, ctx, layer)}: external reference {name!r} not loaded, "
                "skipped (bind it in CAD)"
            )
            return
        inserts = list(e.multi_insert()) if e.mcount > 1 else [e]
        if len(inserts) > MAX_ENTITIES:
            raise self.error(e, ctx, layer, "MINSERT", f"{len(inserts):,} copies", "too many copies")
        h = e.dxf.get("handle", "?")
        for k, ins in enumerate(inserts):
            xf = _Xf.of(ins.matrix44()).then(ctx.xf)
            a, b, c, d = xf.linear2()
            if abs(a * d - b * c) <= 1e-12 * max(abs(a), abs(b), abs(c), abs(d), 1e-300) ** 2:
                self.parts.warnings.append(
                    f"{self.where(e, ctx, layer)}: INSERT of {name!r} with a zero scale "
                    "(flat in the plan), skipped"
                )
                return
            sub = _Ctx(xf, (*ctx.path, h if len(inserts) == 1 else f"{h}[{k}]"), layer, ctx.depth + 1, name)
            for child in block:
                self.entity(child, sub)

    # -- obstacles ----------------------------------------------------------------------
    def ocs_xf(self, e: Any, ctx: _Ctx) -> _Xf:
        """Entity plane (OCS) -> plan."""
        ext = e.dxf.get("extrusion", None)
        if ext is None or (abs(ext[0]) < 1e-12 and abs(ext[1]) < 1e-12 and ext[2] > 0):
            return ctx.xf
        from ezdxf.math import Matrix44

        ocs = e.ocs()
        return _Xf.of(Matrix44.ucs(ocs.ux, ocs.uy, ocs.uz)).then(ctx.xf)

    def plane(self, e: Any, xf: _Xf, ctx: _Ctx, layer: str) -> None:
        if xf.tilted():
            self.tilted.append(self.where(e, ctx, layer))

    def zrange(self, e: Any, xf: _Xf, z: float) -> tuple[float, float] | None:
        """The height range of a planar entity at OCS elevation ``z`` with its thickness."""
        t = e.dxf.get("thickness", 0.0) if e.dxf.is_supported("thickness") else 0.0
        if not t:
            return None
        z0, z1 = xf.pt(0.0, 0.0, z)[2], xf.pt(0.0, 0.0, z + t)[2]
        return (min(z0, z1), max(z0, z1))

    def width_of(self, w: float, xf: _Xf) -> tuple[float, str]:
        if w > 0:
            sim = xf.similarity()
            if sim is not None:
                return w * sim[0], ""
            return w * xf.stretch(), "width scaled by the block's largest stretch"
        return self.width0, ""

    def obstacle(self, e: Any, ctx: _Ctx, layer: str, kind: str) -> None:
        if kind == "CIRCLE":
            self.circle(e, ctx, layer)
        elif kind == "ARC":
            self.arc(e, ctx, layer)
        elif kind == "LINE":
            xf = ctx.xf
            s, t = e.dxf.start, e.dxf.end
            self.plane(e, xf, ctx, layer)
            p, q = xf.xy(s[0], s[1], s[2]), xf.xy(t[0], t[1], t[2])
            th = e.dxf.get("thickness", 0.0)
            z = None
            if th:
                zs = [xf.pt(v[0], v[1], v[2])[2] for v in (s, t)]
                zt = [xf.pt(v[0], v[1], v[2] + th)[2] for v in (s, t)]
                z = (min(zs + zt), max(zs + zt))
            self.open_path(
                e, ctx, layer, [] if _close(p, q) else [_Line(p, q)], self.width0, z, "", zero_at=p
            )
        elif kind == "LWPOLYLINE":
            xf = self.ocs_xf(e, ctx)
            elev = e.dxf.get("elevation", 0.0)
            pts = _lwpoints(e)
            widths = [w for q in pts for w in q[2:4]]
            cw = e.dxf.get("const_width", 0.0)
            self.poly2d(
                e,
                ctx,
                layer,
                xf,
                pts,
                elev,
                bool(e.closed),
                cw if cw > 0 else max(widths, default=0.0),
                cw <= 0 and len(set(widths)) > 1,
            )
        elif kind == "POLYLINE":
            self.polyline(e, ctx, layer)
        elif kind == "ELLIPSE":
            self.ellipse(e, ctx, layer)
        elif kind == "SPLINE":
            self.spline(e, ctx, layer)
        elif kind == "HATCH":
            self.hatch(e, ctx, layer)
        elif kind in ("SOLID", "TRACE"):
            xf = self.ocs_xf(e, ctx)
            self.plane(e, xf, ctx, layer)
            vs = [e.dxf.get(f"vtx{i}", None) for i in range(4)]
            vs = [v for v in (vs[0], vs[1], vs[3], vs[2]) if v is not None]
            z = vs[0][2]
            ring = _dedupe([xf.xy(v[0], v[1], z) for v in vs])
            pieces: list[_Piece] = [_Line(a, b) for a, b in zip(ring, ring[1:] + ring[:1], strict=True)]
            self.add_closed(e, ctx, layer, pieces, self.zrange(e, xf, z), group=None)
        elif kind == "POINT":
            xf = ctx.xf
            loc = e.dxf.location
            x, y = xf.xy(loc[0], loc[1], loc[2])
            self.emit(
                ImportedObstacle("circle", (x, y, self.width0 / 2), None, self.prov(e, ctx, layer)), None
            )
        else:
            self.skip(kind, self.where(e, ctx, layer))

    def emit(self, ob: ImportedObstacle, z: tuple[float, float] | None, seq: int | None = None) -> None:
        if z is not None:
            ob = ImportedObstacle(
                ob.kind, ob.circle, ob.polygon, ob.provenance, ob.holes, ob.polyline, ob.raster, z
            )
            if self.band is not None and (z[1] < self.band[0] or z[0] > self.band[1]):
                self.dropped_by_height += 1
                return
        if ob.circle is not None:
            total = sum(ob.circle)
        elif ob.polyline is not None:
            tp = ob.polyline
            total = sum(x + y for x, y in tp.points) + tp.width + sum(tp.bulges)
        else:
            total = sum(x + y for x, y in ob.polygon or ()) + sum(x + y for h in ob.holes for x, y in h)
        if not math.isfinite(total):  # a NaN or an infinity anywhere makes the sum one
            raise self.bad_numbers(ob.provenance)
        self.parts.obstacles.append(ob)
        self.order.append(self.seq if seq is None else seq)

    def bad_numbers(self, prov: Provenance) -> SiteFileError:
        return SiteFileError(
            self.src,
            f"handle {prov.id} on layer {prov.layer}",
            "coordinates",
            "not finite",
            f"the {prov.item} has NaN or infinite coordinates (or overflows in mm): redraw it",
        )

    def circle(self, e: Any, ctx: _Ctx, layer: str) -> None:
        xf = self.ocs_xf(e, ctx)
        self.plane(e, xf, ctx, layer)
        c, r = e.dxf.center, e.dxf.radius
        z = self.zrange(e, xf, c[2])
        if r < 0:
            raise self.error(e, ctx, layer, "radius", f"{r:g}", "must be >= 0")
        sim = xf.similarity()
        if sim is not None or r == 0:
            x, y = xf.xy(c[0], c[1], c[2])
            rr = r * (sim[0] if sim is not None else 0.0)
            if r == 0:
                self.parts.warnings.append(
                    f"{self.where(e, ctx, layer)}: CIRCLE of radius 0, kept as a point"
                )
                note = "radius 0: a point"
                self.emit(ImportedObstacle("circle", (x, y, 0.0), None, self.prov(e, ctx, layer, note)), z)
                return
            conic = _conic_through(xf, c[0], c[1], c[2], (r, 0), (0, r), 0.0, _TAU)
            self.closed.append(_Closed([conic], self.prov(e, ctx, layer), z, None, circle=(x, y, rr)))
            return
        conic = _conic_through(xf, c[0], c[1], c[2], (r, 0), (0, r), 0.0, _TAU)
        note = f"a circle under a non-uniform block scale: an ellipse, circumscribed within {self.tol:g} mm"
        self.closed.append(_Closed([conic], self.prov(e, ctx, layer, note), z, None))

    def arc(self, e: Any, ctx: _Ctx, layer: str) -> None:
        xf = self.ocs_xf(e, ctx)
        self.plane(e, xf, ctx, layer)
        c, r = e.dxf.center, e.dxf.radius
        a0 = math.radians(e.dxf.start_angle)
        span = (e.dxf.end_angle - e.dxf.start_angle) % 360.0
        z = self.zrange(e, xf, c[2])
        if span < 1e-9 or r <= 0:
            x, y = xf.xy(c[0] + r * math.cos(a0), c[1] + r * math.sin(a0), c[2])
            self.parts.warnings.append(f"{self.where(e, ctx, layer)}: ARC of zero length, kept as a point")
            prov = self.prov(e, ctx, layer, "zero length: a point")
            self.emit(ImportedObstacle("circle", (x, y, self.width0 / 2), None, prov), z)
            return
        conic = _conic_through(xf, c[0], c[1], c[2], (r, 0), (0, r), a0, a0 + math.radians(span))
        self.open_path(e, ctx, layer, [conic], self.width0, z, "")

    def ellipse(self, e: Any, ctx: _Ctx, layer: str) -> None:
        xf = ctx.xf
        self.plane(e, xf, ctx, layer)
        c, major, minor = e.dxf.center, e.dxf.major_axis, e.minor_axis
        u, v = xf.vec(*major), xf.vec(*minor)
        t0, t1 = e.dxf.start_param, e.dxf.end_param
        span = (t1 - t0) % _TAU
        full = span < 1e-9 or abs(span - _TAU) < 1e-9
        conic = _Conic(xf.xy(*c), (u[0], u[1]), (v[0], v[1]), t0, t0 + (_TAU if full else span))
        if full:
            note = f"ellipse circumscribed (tangent polygon) within {self.tol:g} mm"
            self.closed.append(_Closed([conic], self.prov(e, ctx, layer, note), None, None))
        else:
            self.open_path(e, ctx, layer, [conic], self.width0, None, "")

    def spline(self, e: Any, ctx: _Ctx, layer: str) -> None:
        xf = ctx.xf
        self.plane(e, xf, ctx, layer)
        try:
            bs = e.construction_tool()
        except (ValueError, self.DXFError) as exc:
            raise self.error(e, ctx, layer, "SPLINE", "undefined", f"{exc}: redraw the spline") from None
        dev = self.tol / 3.0
        pts = self.flatten(bs, xf, dev, e, ctx, layer)
        closed = e.closed or (len(pts) > 2 and _close(pts[0], pts[-1]))
        if closed:
            note = (
                f"spline flattened outside, tolerance {self.tol:g} mm "
                f"(chords within {dev:.3g} mm, then grown)"
            )
            self.closed.append(_Closed([_Chords(pts, dev)], self.prov(e, ctx, layer, note), None, None))
        else:
            self.open_path(e, ctx, layer, [_Chords(pts, dev)], self.width0, None, "", spline_dev=True)

    def flatten(self, bs: Any, xf: _Xf, dev: float, e: Any, ctx: _Ctx, layer: str) -> list[Point]:
        ctrl = [xf.pt(*v) for v in bs.control_points]
        w = list(bs.weights()) if bs.is_rational else [1.0] * len(ctrl)
        if any(not (wi > 0 and math.isfinite(wi)) for wi in w):
            raise self.error(
                e, ctx, layer, "weights", "<= 0", "spline weights must be > 0: redraw the spline"
            )
        p = bs.order - 1
        knots = list(bs.knots())
        if p < 1 or len(ctrl) < p + 1 or len(knots) != len(ctrl) + p + 1 or knots != sorted(knots):
            raise self.error(e, ctx, layer, "SPLINE", f"degree {p}", "inconsistent control points and knots")
        h = np.array([(x * wi, y * wi, wi) for (x, y, _), wi in zip(ctrl, w, strict=True)], dtype=float)
        if not np.isfinite(h).all() or not all(math.isfinite(k) for k in knots):
            raise self.error(e, ctx, layer, "coordinates", "not finite", "NaN or infinite numbers: redraw it")
        return _flatten_spline(h, knots, p, dev, self.budget)

    def poly2d(self, e, ctx, layer, xf, pts, elev, closed, width, varying) -> None:
        """An LWPOLYLINE's or 2D POLYLINE's vertices ``(x, y, start_w, end_w, bulge)`` in its plane."""
        self.plane(e, xf, ctx, layer)
        z = self.zrange(e, xf, elev)
        if not pts:
            self.parts.warnings.append(
                f"{self.where(e, ctx, layer)}: {e.dxftype()} without vertices, skipped"
            )
            return
        xy = [xf.xy(q[0], q[1], elev) for q in pts]
        bulges = [q[4] for q in pts]
        if not closed and len(xy) > 2 and _close(xy[0], xy[-1]):
            closed = True
            xy, bulges, pts = xy[:-1], bulges[:-1], pts[:-1]
        w, wnote = self.width_of(width, xf)
        note = "; ".join(s for s in (wnote, "varying widths: the largest used" if varying else "") if s)
        pieces = self.pieces_of(xy, bulges, closed, xf, elev, pts)
        if closed and width <= 0:
            self.add_closed(e, ctx, layer, pieces, z, self.group(ctx, layer, z), note=note)
            return
        self.open_path(e, ctx, layer, pieces, w, z, note, closed=closed, zero_at=xy[0])

    def pieces_of(self, xy, bulges, closed, xf, elev, pts) -> list[_Piece]:
        """The pieces (lines, arcs through ``xf``) of a polyline with bulges."""
        n = len(xy)
        pieces: list[_Piece] = []
        for i in range(n if closed else n - 1):
            j = (i + 1) % n
            b = bulges[i]
            if abs(b) < 1e-12 or _close(xy[i], xy[j]):
                if not _close(xy[i], xy[j]):
                    pieces.append(_Line(xy[i], xy[j]))
                continue
            arc = _bulge_conic((pts[i][0], pts[i][1]), (pts[j][0], pts[j][1]), b)
            conic = _conic_through(xf, arc.c[0], arc.c[1], elev, (arc.u[0], 0), (0, arc.v[1]), arc.t0, arc.t1)
            # exact ends (the vertices) and the drawn bulge, for arcs kept as arcs
            pieces.append(_arc_ends(conic, xy[i], xy[j], b))
        return pieces

    def point_or_line(self, e, ctx, layer, xy, w, z) -> None:
        self.parts.warnings.append(
            f"{self.where(e, ctx, layer)}: {e.dxftype()} of zero length, kept as a point"
        )
        prov = self.prov(e, ctx, layer, "zero length: a point")
        self.emit(ImportedObstacle("circle", (xy[0][0], xy[0][1], w / 2), None, prov), z)

    def polyline(self, e: Any, ctx: _Ctx, layer: str) -> None:
        if e.is_poly_face_mesh or e.is_polygon_mesh:
            self.skip("POLYLINE mesh", self.where(e, ctx, layer))
            return
        verts = [v for v in e.vertices if not (v.dxf.get("flags", 0) & 16)]  # no spline frame points
        if e.is_3d_polyline:
            xf = ctx.xf
            xy = _dedupe([xf.xy(*v.dxf.location) for v in verts])
            self.plane(e, xf, ctx, layer)
            if e.is_closed and len(xy) >= 3:
                pieces: list[_Piece] = [
                    _Line(a, b) for a, b in zip(xy, xy[1:] + xy[:1], strict=True) if a != b
                ]
                self.add_closed(e, ctx, layer, pieces, None, self.group(ctx, layer, None))
            else:
                pieces = [_Line(a, b) for a, b in itertools.pairwise(xy) if a != b]
                self.open_path(e, ctx, layer, pieces, self.width0, None, "", zero_at=xy[0] if xy else None)
            return
        xf = self.ocs_xf(e, ctx)
        elev = e.dxf.get("elevation", (0, 0, 0))[2]
        dsw, dew = e.dxf.get("default_start_width", 0.0), e.dxf.get("default_end_width", 0.0)
        pts = []
        for v in verts:
            loc = v.dxf.location
            sw, ew = v.dxf.get("start_width", dsw), v.dxf.get("end_width", dew)
            pts.append((loc[0], loc[1], sw, ew, v.dxf.get("bulge", 0.0)))
        widths = [w for q in pts for w in q[2:4]]
        self.poly2d(e, ctx, layer, xf, pts, elev, e.is_closed, max(widths, default=0.0), len(set(widths)) > 1)

    def hatch(self, e: Any, ctx: _Ctx, layer: str) -> None:
        xf = self.ocs_xf(e, ctx)
        self.plane(e, xf, ctx, layer)
        elev = e.dxf.get("elevation", (0, 0, 0))[2]
        group = ("HATCH", self.handle(e, ctx))
        notes: list[str] = []
        for k, path in enumerate(e.paths):
            pieces = self.hatch_path(path, xf, elev, notes, e, ctx, layer)
            if not pieces:
                continue
            prov = self.prov(e, ctx, layer, "; ".join(dict.fromkeys(notes)))
            prov = Provenance(prov.source, prov.format, f"HATCH paths[{k}]", prov.id, prov.note, prov.layer)
            self.add_closed(e, ctx, layer, pieces, None, group, prov=prov)

    def hatch_path(self, path, xf, elev, notes, e, ctx, layer) -> list[_Piece]:
        from ezdxf.entities.boundary_paths import EdgeType, PolylinePath

        if isinstance(path, PolylinePath):
            vs = list(path.vertices)
            xy = [xf.xy(v[0], v[1], elev) for v in vs]
            bulges = [v[2] if len(v) > 2 else 0.0 for v in vs]
            if len(xy) > 2 and _close(xy[0], xy[-1]):
                xy, bulges, vs = xy[:-1], bulges[:-1], vs[:-1]
            pts = [(v[0], v[1], 0.0, 0.0, b) for v, b in zip(vs, bulges, strict=True)]
            if any(bulges):
                notes.append(f"arcs outside within {self.tol:g} mm")
            return self.pieces_of(xy, bulges, True, xf, elev, pts)
        pieces: list[_Piece] = []
        for edge in path.edges:
            if edge.type == EdgeType.LINE:
                p, q = xf.xy(edge.start[0], edge.start[1], elev), xf.xy(edge.end[0], edge.end[1], elev)
                if not _close(p, q):
                    pieces.append(_Line(p, q))
            elif edge.type == EdgeType.ARC:
                r, c = edge.radius, edge.center
                a0, a1 = math.radians(edge.start_angle), math.radians(edge.end_angle)
                if a1 <= a0:
                    a1 += _TAU
                arc = _conic_through(xf, c[0], c[1], elev, (r, 0), (0, r), a0, a1)
                pieces.append(arc if edge.ccw else arc.reversed())
                notes.append(f"arcs outside within {self.tol:g} mm")
            elif edge.type == EdgeType.ELLIPSE:
                ce = edge.construction_tool()
                t0, t1 = ce.start_param, ce.end_param
                if t1 <= t0:
                    t1 += _TAU
                maj, mnr = ce.major_axis, ce.minor_axis
                arc = _conic_through(
                    xf, ce.center[0], ce.center[1], elev, (maj[0], maj[1]), (mnr[0], mnr[1]), t0, t1
                )
                pieces.append(arc if edge.ccw else arc.reversed())
                notes.append(f"elliptic arcs outside within {self.tol:g} mm")
            elif edge.type == EdgeType.SPLINE:
                bs = edge.construction_tool()
                exf = _Xf((1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, elev)).then(xf)
                pts = self.flatten(bs, exf, self.tol / 3.0, e, ctx, layer)
                pieces.append(_Chords(pts, self.tol / 3.0))
                notes.append(f"spline flattened outside, tolerance {self.tol:g} mm")
        return pieces

    def group(self, ctx: _Ctx, layer: str, z: tuple[float, float] | None) -> tuple[Any, ...] | None:
        """The nesting group of a closed polyline outline: its layer and height range, in
        model space only (a block's outlines are a symbol's lines: each stays filled)."""
        if self.holes == "filled" or ctx.path:
            return None
        return ("layer", layer, z)

    def add_closed(
        self, e, ctx, layer, pieces, z, group, note: str = "", prov: Provenance | None = None
    ) -> None:
        if not pieces:
            return
        if prov is None:
            if any(isinstance(p, _Conic) for p in pieces):
                note = "; ".join(s for s in (note, f"arcs outside within {self.tol:g} mm") if s)
            prov = self.prov(e, ctx, layer, note)
        self.closed.append(_Closed(pieces, prov, z, group))

    def open_path(
        self, e, ctx, layer, pieces, width, z, note, closed=False, spline_dev=False, zero_at=None
    ) -> None:
        """An open chain of pieces as a thick polyline: exact arcs where the plan map is a
        similarity (bulges), else chords with the width grown by twice their error."""
        if not pieces:
            if zero_at is not None:
                self.point_or_line(e, ctx, layer, [zero_at], width, z)
            else:
                self.parts.warnings.append(
                    f"{self.where(e, ctx, layer)}: {e.dxftype()} of zero length, skipped"
                )
            return
        exact = all(isinstance(p, _Line) or (isinstance(p, _Conic) and _is_circular(p)) for p in pieces)
        if exact:
            pts: list[Point] = [pieces[0].start]
            bl: list[float] = []
            for p in pieces:
                if isinstance(p, _Line):
                    pts.append(p.end)
                    bl.append(0.0)
                    continue
                # split an arc into pieces of at most a half turn (finite bulges)
                span = p.t1 - p.t0
                n = max(1, math.ceil(abs(span) / math.pi - 1e-9))
                sign = 1 if p.det() > 0 else -1
                if n == 1 and p.bulge is not None:  # the vertices and bulge as drawn
                    pts.append(p.end)
                    bl.append(sign * p.bulge)
                    continue
                for k in range(1, n + 1):
                    pts.append(p.end if k == n else p.at(p.t0 + span * k / n))
                    bl.append(sign * math.tan(span / n / 4))
            if closed:
                if _close(pts[-1], pts[0]):
                    pts.pop()
                else:
                    bl.append(0.0)
                if len(pts) < 3:  # a ring of two arcs: written open, back to its start
                    pts.append(pts[0])
                    bl = bl[: len(pts) - 1]
                    closed = False
            elif len(pts) > 3 and _close(pts[-1], pts[0]):
                pts.pop()
                closed = True
            if len(pts) < 2:
                self.point_or_line(e, ctx, layer, pts, width, z)
                return
            tp = ThickPolyline(tuple(pts), width, tuple(bl) if any(bl) else (), closed)
            self.emit(
                ImportedObstacle("polyline", None, None, self.prov(e, ctx, layer, note), polyline=tp), z
            )
            return
        if closed and pieces[-1].end != pieces[0].start:
            pieces = [*pieces, _Line(pieces[-1].end, pieces[0].start)]
        pts, dev = _open_chords(pieces, self.tol, self.budget)
        if closed and _close(pts[-1], pts[0]):
            pts.pop()
        what = "spline" if spline_dev else "curve"
        grown = f"{what} flattened to chords within {dev:.3g} mm, width grown by {2 * dev:.3g} mm (outside)"
        note = "; ".join(s for s in (note, grown) if s)
        tp = ThickPolyline(tuple(pts), width + 2 * dev, (), closed and len(pts) >= 3)
        self.emit(ImportedObstacle("polyline", None, None, self.prov(e, ctx, layer, note), polyline=tp), z)

    # -- closed shapes: validity, nesting, regions --------------------------------------
    def finish_closed(self) -> None:
        import shapely

        keep: list[_Closed] = []
        for s in self.closed:
            self.budget.item = s.prov.label()
            self.seq = s.seq
            if s.group is None and s.circle is not None:
                self.emit(ImportedObstacle("circle", s.circle, None, s.prov), s.z)
                continue
            s.ring, s.bands = _ring_outline(s.pieces, False, self.tol, self.budget)
            if s.group is None and len(s.pieces) == 1 and isinstance(s.pieces[0], _Conic):
                # a whole ellipse: its tangent polygon is convex, nothing to check
                self.emit(ImportedObstacle("polygon", None, tuple(s.ring), s.prov), s.z)
                continue
            keep.append(s)
        # every outline's polygon and validity in one pass of shapely
        polys = np.full(len(keep), None, dtype=object)
        full = [i for i, s in enumerate(keep) if len(s.ring) >= 3]
        if full:
            coords = np.concatenate([np.asarray(keep[i].ring, dtype=float) for i in full])
            idx = np.repeat(np.arange(len(full)), [len(keep[i].ring) for i in full])
            polys[full] = shapely.polygons(shapely.linearrings(coords, indices=idx))
        good = np.zeros(len(keep), dtype=bool)
        if full:
            good[full] = shapely.is_valid(polys[full]) & (shapely.area(polys[full]) > 0)
        done: list[_Closed] = []
        for s, poly, ok in zip(keep, polys, good, strict=True):
            self.budget.item = s.prov.label()
            self.seq = s.seq
            if not ok:
                poly = self.repair(s, s.ring, poly)
                if poly is None:
                    continue
                s.ring = None
            if s.bands:
                if all(isinstance(q, _Chords) for q in s.pieces):  # all curve: grow it all
                    dev = max(q.dev for q in s.pieces if isinstance(q, _Chords))
                    poly = poly.buffer(dev, join_style="mitre", mitre_limit=2.0)
                else:
                    poly = poly.union(_band(s.bands, s.pieces))
                s.ring = None
            s.outer = poly
            done.append(s)
        keep = done
        self.closed = keep
        groups: dict[Any, list[int]] = {}
        for i, s in enumerate(keep):
            groups.setdefault(s.group if s.group is not None else ("alone", i), []).append(i)
        parent: dict[int, int] = {}
        depth = [0] * len(keep)
        for members in groups.values():
            if len(members) < 2:
                continue
            polys = [keep[i].outer for i in members]
            tree = shapely.STRtree(polys)
            a, b = tree.query(polys, predicate="contains_properly")
            inside: dict[int, list[int]] = {}
            for i, j in zip(a.tolist(), b.tolist(), strict=True):
                inside.setdefault(members[j], []).append(members[i])
            for j, outs in inside.items():
                depth[j] = len(outs)
            for j, outs in inside.items():
                parent[j] = max(outs, key=lambda k: depth[k])
        # even-odd: a shape at odd depth is a hole of its innermost container (when that
        # one is at even depth; overlapping outlines that break the nesting stay filled)
        children: dict[int, list[int]] = {}
        is_hole: set[int] = set()
        for j, i in parent.items():
            if depth[j] % 2 == 1 and depth[i] % 2 == 0:
                children.setdefault(i, []).append(j)
                is_hole.add(j)
        for i, s in enumerate(keep):
            self.seq = s.seq
            if i in is_hole:
                continue
            kids = children.get(i, [])
            if not kids:
                if s.circle is not None:
                    self.emit(ImportedObstacle("circle", s.circle, None, s.prov), s.z)
                elif s.ring is not None:  # valid as it is
                    self.emit(ImportedObstacle("polygon", None, tuple(s.ring), s.prov), s.z)
                else:
                    self.emit_polygons(s.outer, s.prov, s.z)
                continue
            holes = [self.hole(keep[j]) for j in kids]
            geom = s.outer.difference(shapely.unary_union(holes))
            ids = ", ".join(f"{keep[j].prov.item} #{keep[j].prov.id}" for j in kids)
            note = "; ".join(x for x in (s.prov.note, f"holes: {ids} (inside, on the same layer)") if x)
            if s.group is not None and s.group[0] == "HATCH":
                note = "; ".join(x for x in (s.prov.note, "holes: the inner boundary paths (even-odd)") if x)
            prov = Provenance(s.prov.source, s.prov.format, s.prov.item, s.prov.id, note, s.prov.layer)
            self.emit_polygons(geom, prov, s.z)

    def hole(self, s: _Closed) -> Any:
        from shapely.geometry import Polygon

        ring, bands = _ring_outline(s.pieces, True, self.tol, self.budget)
        poly = Polygon(ring) if len(ring) >= 3 else Polygon()
        if not poly.is_valid:
            poly = _make_valid(poly)
        if bands:
            poly = poly.difference(_band(bands, s.pieces))
        return poly

    def repair(self, s: _Closed, ring: list[Point], poly: Any) -> Any:
        """A closed outline whose outside approximation is not a valid polygon: an error
        when the shape itself crosses itself (its chord outline, within the tolerance, is
        invalid), a closed thick polyline when it has no area, else the approximation
        made valid."""
        from shapely.geometry import Polygon
        from shapely.validation import explain_validity

        chords, _ = _open_chords(s.pieces, self.tol / 4, self.budget)
        if len(chords) > 1 and _close(chords[-1], chords[0]):
            chords.pop()
        if _flat(chords):
            w = self.width0
            self.parts.warnings.append(
                f"{s.prov.label()}: a closed outline without area, imported as a line of width {w:g} mm"
            )
            note = "; ".join(x for x in (s.prov.note, "closed outline without area: a line") if x)
            prov = Provenance(s.prov.source, s.prov.format, s.prov.item, s.prov.id, note, s.prov.layer)
            pts = tuple(_dedupe(chords))
            if len(pts) == 1:
                self.emit(ImportedObstacle("circle", (pts[0][0], pts[0][1], w / 2), None, prov), s.z)
            else:
                self.emit(ImportedObstacle("polyline", None, None, prov, polyline=ThickPolyline(pts, w)), s.z)
            return None
        true = Polygon(chords)
        if not true.is_valid:
            why = explain_validity(true)
            at = ""
            if "[" in why:
                try:
                    x, y = (float(v) for v in why[why.index("[") + 1 : why.index("]")].split()[:2])
                    at = f" near ({(x / self.factor):.6g}, {(y / self.factor):.6g}) in drawing units"
                except ValueError:
                    at = ""
            where = f"handle {s.prov.id} on layer {s.prov.layer}"
            raise SiteFileError(
                self.src,
                where,
                "boundary",
                why.split("[")[0],
                f"the closed outline ({s.prov.item}) crosses itself{at}: redraw it as a simple outline, "
                "or as several closed outlines that do not cross",
            )
        return _make_valid(poly if poly is not None else Polygon(ring))

    def emit_polygons(self, geom: Any, prov: Provenance, z: tuple[float, float] | None) -> None:
        for poly in _polygons(geom):
            outer = tuple(_ring_coords(poly.exterior))
            holes = tuple(tuple(_ring_coords(r)) for r in poly.interiors)
            kind = "region" if holes else "polygon"
            self.emit(ImportedObstacle(kind, None, outer, prov, holes=holes), z)

    # -- structures ---------------------------------------------------------------------
    def structure(self, e: Any, ctx: _Ctx, layer: str, kind: str) -> None:
        prov = self.prov(e, ctx, layer)
        if kind == "LINE":
            s, t = e.dxf.start, e.dxf.end
            p, q = ctx.xf.xy(*s), ctx.xf.xy(*t)
            if not _close(p, q):
                self.lines.append((p, q, prov))
            return
        if kind == "LWPOLYLINE":
            xf = self.ocs_xf(e, ctx)
            elev = e.dxf.get("elevation", 0.0)
            raw = [(x, y, b) for x, y, _, _, b in _lwpoints(e)]
            closed = bool(e.closed)
        elif kind == "POLYLINE" and not (e.is_poly_face_mesh or e.is_polygon_mesh):
            xf = ctx.xf if e.is_3d_polyline else self.ocs_xf(e, ctx)
            elev = 0.0 if e.is_3d_polyline else e.dxf.get("elevation", (0, 0, 0))[2]
            raw = [(v.dxf.location[0], v.dxf.location[1], v.dxf.get("bulge", 0.0)) for v in e.vertices]
            closed = bool(e.is_closed)
        else:
            raise self.error(
                e,
                ctx,
                layer,
                "entity",
                kind,
                "a structure is an LWPOLYLINE, a POLYLINE or a chain of LINEs (its vertices): "
                "redraw it so, or move the entity off the structure layer",
            )
        for i, (_, _, b) in enumerate(raw):
            if b and (closed or i < len(raw) - 1):
                raise self.error(
                    e,
                    ctx,
                    layer,
                    f"bulge[{i}]",
                    f"{b:g}",
                    "a structure is its vertices, without arcs: replace the arc by vertices along it",
                )
        self.plane(e, xf, ctx, layer)
        pts = _dedupe([xf.xy(x, y, elev) for x, y, _ in raw])
        if len(pts) > 2 and _close(pts[0], pts[-1]):
            pts.pop()
            closed = True
        if len(pts) < 2 or (closed and len(pts) < 3):
            raise self.error(
                e, ctx, layer, "vertices", str(len(pts)), "a structure needs >= 2 distinct vertices"
            )
        if not all(math.isfinite(v) for pt in pts for v in pt):
            raise self.bad_numbers(prov)
        self.parts.structures.append(ImportedStructure("closed" if closed else "open", tuple(pts), prov))

    def finish_lines(self) -> None:
        """Chain the structure LINEs end to end (from a free end, the first LINE's way)."""
        left = list(range(len(self.lines)))
        while left:
            first = left[0]
            chain = [first]
            used = {first}
            # forward from the first line's end, then backward from its start
            for forward in (True, False):
                while True:
                    end = self.lines[chain[-1]][1] if forward else self.lines[chain[0]][0]
                    nxt = [
                        (k, flip)
                        for k in left
                        if k not in used
                        for flip in (False, True)
                        if _close(
                            self.lines[k][1 if flip else 0] if forward else self.lines[k][0 if flip else 1],
                            end,
                        )
                    ]
                    if not nxt:
                        break
                    if len(nxt) > 1:
                        prov = self.lines[nxt[1][0]][2]
                        raise SiteFileError(
                            self.src,
                            f"handle {prov.id} on layer {prov.layer}",
                            "structure",
                            "a branch",
                            "three or more structure LINEs meet at one point: a structure is one chain",
                        )
                    k, flip = nxt[0]
                    if flip:
                        p, q, pv = self.lines[k]
                        self.lines[k] = (q, p, pv)
                    used.add(k)
                    if forward:
                        chain.append(k)
                    else:
                        chain.insert(0, k)
            left = [k for k in left if k not in used]
            pts = [self.lines[chain[0]][0]] + [self.lines[k][1] for k in chain]
            closed = len(pts) > 3 and _close(pts[0], pts[-1])
            if closed:
                pts.pop()
            p0 = self.lines[first][2]
            note = f"a chain of {len(chain)} LINEs" if len(chain) > 1 else ""
            prov = Provenance(p0.source, p0.format, "LINE", p0.id, note, p0.layer)
            if not all(math.isfinite(v) for pt in pts for v in pt):
                raise self.bad_numbers(prov)
            self.parts.structures.append(ImportedStructure("closed" if closed else "open", tuple(pts), prov))

    # -- workspace and the end ----------------------------------------------------------
    def take_workspace(self, before: tuple[int, int]) -> None:
        obs, shapes = before
        boxes = [o.bounds() for o in self.parts.obstacles[obs:]]
        for s in self.closed[shapes:]:
            ring, _ = _ring_outline(s.pieces, False, self.tol, self.budget)
            xs, ys = [p[0] for p in ring], [p[1] for p in ring]
            boxes.append((min(xs), min(ys), max(xs), max(ys)))
        del self.parts.obstacles[obs:]
        del self.order[obs:]
        del self.closed[shapes:]
        self.workspace.extend(boxes)

    def finish(self) -> None:
        ranked = sorted(range(len(self.order)), key=self.order.__getitem__)
        self.parts.obstacles = [self.parts.obstacles[i] for i in ranked]
        w = self.parts.warnings
        if self.workspace:
            xs0, ys0, xs1, ys1 = zip(*self.workspace, strict=True)
            self.parts.workspace = (float(min(xs0)), float(min(ys0)), float(max(xs1)), float(max(ys1)))
        for kind, where in self.skipped.items():
            w.append(f"{len(where)} {kind} skipped (not a plan shape beadpath reads), e.g. {where[0]}")
        if self.tilted:
            w.append(
                f"{len(self.tilted)} entities not parallel to the plan (tilted), their projection used, "
                f"e.g. {self.tilted[0]}"
            )
        if self.dropped_by_height:
            w.append(f"{self.dropped_by_height} obstacles outside the height band {self.band} mm, dropped")
        off = [
            name
            for name in self.layers_seen
            if self.layers_seen[name] != "ignore" and _layer_hidden(self.doc, name)
        ]
        if off:
            w.append(
                f"layers off or frozen in the drawing but imported: {', '.join(off)} "
                "(ignore them with layers)"
            )
        found = ", ".join(f"{n} ({r})" for n, r in self.layers_seen.items()) or "none"
        for role, pat in self.explicit:
            from fnmatch import fnmatchcase

            hit = [n for n in self.layers_seen if fnmatchcase(n.lower(), pat.lower())]
            if hit:
                continue
            if role in ("structure", "workspace"):
                raise SiteFileError(
                    self.src,
                    f"layers {role}={pat}",
                    "layers",
                    f"{role}={pat}",
                    f"no entity is on a layer matching {pat!r} (layers with entities: {found}): "
                    "fix the pattern",
                )
            w.append(f"layers {role}={pat}: no entity is on a matching layer (layers with entities: {found})")
        if not self.parts.obstacles and not self.parts.structures and self.parts.workspace is None:
            raise SiteFileError(
                self.src,
                "",
                "layers",
                "nothing to import",
                f"no obstacle, structure or workspace in model space (layers with entities: {found}): "
                "give layer roles, e.g. layers=['obstacle=WALLS']",
            )


def _lwpoints(e: Any) -> list[tuple[float, float, float, float, float]]:
    """An LWPOLYLINE's vertices ``(x, y, start width, end width, bulge)``, from its array."""
    vals = np.asarray(e.lwpoints.values, dtype=float).reshape(-1, 5)
    return list(map(tuple, vals.tolist()))


def _layer_hidden(doc: Any, name: str) -> bool:
    try:
        layer = doc.layers.get(name)
    except Exception:  # a layer missing from the table: the entity's own layer name
        return False
    return bool(layer.is_off() or layer.is_frozen())


def _finite(piece: _Piece) -> bool:
    if isinstance(piece, _Conic):
        nums = [*piece.c, *piece.u, *piece.v, piece.t0, piece.t1]
    elif isinstance(piece, _Line):
        nums = [*piece.p, *piece.q]
    else:
        return bool(np.isfinite(np.asarray(piece.points, dtype=float)).all())
    return all(math.isfinite(v) for v in nums)


def _is_circular(c: _Conic) -> bool:
    (ux, uy), (vx, vy) = c.u, c.v
    a, b = math.hypot(ux, uy), math.hypot(vx, vy)
    return abs(a - b) <= 1e-9 * max(a, b) and abs(ux * vx + uy * vy) <= 1e-9 * max(a, b) ** 2


def _close(p: Point, q: Point) -> bool:
    return abs(p[0] - q[0]) <= 1e-9 * max(1.0, abs(p[0])) and abs(p[1] - q[1]) <= 1e-9 * max(1.0, abs(p[1]))


def _flat(pts: list[Point]) -> bool:
    """Whether the points enclose no area (fewer than 3 distinct, or all on one line)."""
    if len(set(pts)) < 3:
        return True
    a = np.asarray(pts, dtype=float)
    sv = np.linalg.svd(a - a.mean(axis=0), compute_uv=False)
    return bool(sv[1] <= 1e-12 * sv[0])


def _dedupe(pts: list[Point]) -> list[Point]:
    out: list[Point] = []
    for p in pts:
        if not out or not _close(out[-1], p):
            out.append(p)
    return out


def _band(bands: list[list[Point]], pieces: list[_Piece]) -> Any:
    """The band (half-width = the spline's chord error) around spline chord polylines, mitred
    and square-capped so it holds every point within that distance of the chords."""
    import shapely
    from shapely.geometry import LineString

    dev = max(p.dev for p in pieces if isinstance(p, _Chords))
    lines = [LineString(b) for b in bands if len(b) >= 2]
    return shapely.unary_union(
        [ln.buffer(dev, cap_style="square", join_style="mitre", mitre_limit=2.0) for ln in lines]
    )


def _make_valid(poly: Any) -> Any:
    import shapely

    try:
        fixed = shapely.make_valid(poly, method="structure")
    except TypeError:  # shapely < 2.1
        fixed = shapely.make_valid(poly)
    return shapely.unary_union([g for g in _polygons(fixed)])


def _polygons(geom: Any) -> Iterator[Any]:
    if geom.is_empty:
        return
    if geom.geom_type == "Polygon":
        yield geom
    elif hasattr(geom, "geoms"):
        for g in geom.geoms:
            yield from _polygons(g)


def _ring_coords(ring: Any) -> list[Point]:
    import shapely

    pts = list(map(tuple, shapely.get_coordinates(ring).tolist()))
    return pts[:-1] if len(pts) > 1 and pts[0] == pts[-1] else pts
