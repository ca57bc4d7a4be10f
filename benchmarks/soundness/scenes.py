"""Seeded random scenes for the soundness run, a share of them degenerate on purpose.

Every scene comes from ``(family, scene_seed)`` alone (:func:`make_scene`): the same pair
gives the same scene, bit for bit, on every machine whose numpy keeps PCG64's stream. The
run numbers its scenes ``0 .. N-1``; scene ``i`` of a run with seed ``S`` has family
``FAMILIES[i % len(FAMILIES)]`` and scene seed :func:`scene_seed` ``(S, i)``.

Regular families (what random scenes look like):

- ``circles``: uniform random circles, a third of them radius-0 points;
- ``paper_random`` / ``paper_periodic``: :meth:`beadpath.Scene.paper`'s arrangements;
- ``convex_polygons``: convex hulls of random points;
- ``nonconvex_polygons``: star-shaped polygons and axis-aligned L and U shapes.

Degenerate families (built so that something sits exactly at the clearance ``c``; the
coordinates are whole numbers where the construction allows, so that "exactly" holds in
floating point too):

- ``vertex_on_circle``: structure vertices exactly ``c`` from a circle's boundary;
- ``vertex_on_edge``: vertices exactly ``c`` from a polygon edge, on its outward normal;
- ``vertex_on_corner``: vertices exactly ``c`` from a convex polygon corner, on its bisector;
- ``touching_discs``: walls and pairs of circles whose inflated discs exactly touch (gap
  ``2 c``), the touching points on the grid planners' lattice, the structure crossing the
  walls (the only way through is the touching point), or a whole lattice of such circles;
- ``corridor``: a wall with a corridor exactly ``2 c`` wide, its centre line on a lattice
  row, the vertices on both sides;
- ``chord_grazing``: circles and polygon edges exactly ``c`` from the straight chord of a
  leg (the chord itself is clear, with zero slack).

Structures are open or closed, 2 to 6 vertices.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import beadpath as bp
import numpy as np
from beadpath import generate
from beadpath.verify.obstacles import ObstacleSet
from beadpath.verify.shapes import Shapes

__all__ = [
    "DEGENERATE",
    "FAMILIES",
    "REGULAR",
    "family_of",
    "lattice_step",
    "make_scene",
    "scene_seed",
    "scenes",
]

Rng = np.random.Generator
Pt = tuple[float, float]


def scene_seed(run_seed: int, index: int) -> int:
    """The seed of scene ``index`` of a run seeded ``run_seed``."""
    return int(run_seed) * 1_000_003 + int(index)


def lattice_step() -> float:
    """The grid planners' default cell side (mm), read from the registry (the first
    planner with a ``grid_size`` parameter), or 12 when none has one."""
    for info in bp.planners():
        for p in info.params:
            if p.name == "grid_size":
                return float(p.default)
    return 12.0


def _on_lattice(value: float, step: float) -> float:
    """The lattice coordinate ``(k + 1/2) step`` nearest ``value`` (the grid planners'
    nodes sit at cell centres)."""
    return (math.floor(value / step) + 0.5) * step


# --------------------------------------------------------------------------- helpers


def _free_points(
    rng: Rng, count: int, w: float, h: float, clearance: float, circles, polygons, whole: bool = True
) -> list[Pt]:
    """``count`` random points, each at least ``clearance`` from every obstacle when a few
    tries find one (measured with verify's own geometry), else the last try."""
    arrays = [np.asarray(p, float) for p in polygons]
    obstacles = ObstacleSet(np.asarray(circles, float).reshape(-1, 3), arrays)
    out: list[Pt] = []
    for _ in range(count):
        best: Pt = (0.0, 0.0)
        for _ in range(60):
            x, y = rng.uniform(0, w), rng.uniform(0, h)
            if whole:
                x, y = float(round(x)), float(round(y))
            best = (x, y)
            if best in out:
                continue
            if len(obstacles) == 0:
                break
            d = obstacles.nearest(Shapes.of([(best, best, None)])).distance[0]
            if d > clearance:
                break
        out.append(best)
    return out


def _distinct(vertices: list[Pt], closed: bool) -> list[Pt]:
    """``vertices`` without a vertex repeating the one before it (and, when closed, the
    last repeating the first)."""
    out: list[Pt] = []
    for v in vertices:
        if not out or out[-1] != v:
            out.append(v)
    if closed and len(out) > 1 and out[-1] == out[0]:
        out.pop()
    return out


def _build(
    name: str,
    w: float,
    h: float,
    clearance: float,
    vertices: list[Pt],
    closed: bool,
    circles: list[list[float]],
    polygons: list[list[Pt]],
    meta: dict[str, Any],
) -> bp.Scene:
    """The scene, with ``closed`` dropped to open when fewer than 3 distinct vertices remain."""
    vertices = _distinct([(float(x), float(y)) for x, y in vertices], closed)
    if closed and len(vertices) < 3:
        closed = False
    return bp.Scene(
        name=name,
        workspace=bp.Workspace(width=float(w), height=float(h)),
        bead_width=2 * float(clearance),
        clearance=float(clearance),
        structure=bp.Structure(kind="closed" if closed else "open", vertices=[list(v) for v in vertices]),
        obstacles=bp.Obstacles(
            circles=[[float(x), float(y), float(r)] for x, y, r in circles],
            polygons=[[[float(x), float(y)] for x, y in p] for p in polygons],
        ),
        meta=meta,
    )


def _structure(rng: Rng, fixed: list[Pt], w, h, c, circles, polygons) -> tuple[list[Pt], bool]:
    """2 to 6 vertices holding every point of ``fixed`` (the degenerate ones), the others
    random free points, in a shuffled order; open or closed at random."""
    n = max(len(fixed), int(rng.integers(2, 7)))
    closed = bool(rng.random() < 0.5) and n >= 3
    extra = _free_points(rng, n - len(fixed), w, h, c, circles, polygons)
    vertices = list(fixed) + extra
    order = rng.permutation(len(vertices))
    return [vertices[i] for i in order], closed


def _inside(p: Pt, w: float, h: float) -> bool:
    return 0 <= p[0] <= w and 0 <= p[1] <= h


def _hull(points: np.ndarray) -> list[Pt]:
    """Convex hull, counter-clockwise, collinear points dropped (Andrew's monotone chain)."""
    pts = sorted({(float(x), float(y)) for x, y in points})
    if len(pts) < 3:
        return pts

    def cross(o: Pt, a: Pt, b: Pt) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[Pt] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[Pt] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def _convex_polygon(rng: Rng, cx: float, cy: float, size: float) -> list[Pt]:
    """A convex polygon of at least 3 corners around ``(cx, cy)``, whole-number corners."""
    while True:
        k = int(rng.integers(3, 9))
        pts = np.round(np.column_stack([cx, cy]) + rng.uniform(-size, size, (k, 2)))
        hull = _hull(pts)
        if len(hull) >= 3:
            return hull


def _star_polygon(rng: Rng, cx: float, cy: float, size: float) -> list[Pt]:
    """A simple star-shaped polygon around ``(cx, cy)``: ``k`` jittered, increasing angles
    (every gap below pi, so the centre sees every edge from inside) and random radii."""
    k = int(rng.integers(5, 11))
    angles = (np.arange(k) + rng.uniform(-0.4, 0.4, k)) * (2 * np.pi / k)
    radii = rng.uniform(0.3 * size, size, k)
    return [(cx + r * math.cos(a), cy + r * math.sin(a)) for a, r in zip(angles, radii, strict=True)]


def _l_or_u(rng: Rng, x: float, y: float, size: float) -> list[Pt]:
    """An axis-aligned L or U shape (whole numbers) with its lower left corner at ``(x, y)``."""
    s = float(round(size))
    t = float(max(2, round(size * rng.uniform(0.2, 0.4))))
    if rng.random() < 0.5:
        pts = [(0, 0), (s, 0), (s, t), (t, t), (t, s), (0, s)]
    else:
        pts = [(0, 0), (s, 0), (s, s), (s - t, s), (s - t, t), (t, t), (t, s), (0, s)]
    return [(x + px, y + py) for px, py in pts]


def _random_circles(rng: Rng, n: int, w: float, h: float, rmax: float) -> list[list[float]]:
    """``n`` circles, whole-number centres and radii, about a third radius-0 points."""
    out = []
    for _ in range(n):
        r = 0.0 if rng.random() < 0.35 else float(rng.integers(1, int(max(rmax, 1)) + 1))
        out.append([float(rng.integers(0, int(w) + 1)), float(rng.integers(0, int(h) + 1)), r])
    return out


def _size(rng: Rng) -> tuple[float, float, float]:
    """Workspace width, height (whole mm, 150 to 500) and a clearance (whole mm, 2 to 15)."""
    w = float(rng.integers(150, 501))
    h = float(rng.integers(150, 501))
    return w, h, float(rng.integers(2, 16))


# --------------------------------------------------------------------------- regular families


def _circles(rng: Rng) -> dict[str, Any]:
    w, h, c = _size(rng)
    circles = _random_circles(rng, int(rng.integers(3, 60)), w, h, 25)
    v, closed = _structure(rng, [], w, h, c, circles, [])
    return {"w": w, "h": h, "c": c, "v": v, "closed": closed, "circles": circles, "polygons": []}


def _paper(arrangement: str) -> Callable[[Rng], bp.Scene]:
    counts = (16, 32, 64, 128, 256) if arrangement == "random" else (4, 9, 16, 25, 36, 49, 64, 100, 128)

    def make(rng: Rng) -> bp.Scene:
        structure = "open" if rng.random() < 0.5 else "closed"
        count = int(rng.choice(counts))
        return bp.Scene.paper(structure, arrangement, count, seed=int(rng.integers(0, 2**31)))

    return make


def _polygons(convex: bool) -> Callable[[Rng], dict[str, Any]]:
    def make(rng: Rng) -> dict[str, Any]:
        w, h, c = _size(rng)
        polygons = []
        for _ in range(int(rng.integers(1, 9))):
            cx, cy = rng.uniform(0, w), rng.uniform(0, h)
            size = rng.uniform(8, min(w, h) / 5)
            if convex:
                polygons.append(_convex_polygon(rng, cx, cy, size))
            elif rng.random() < 0.5:
                polygons.append(_star_polygon(rng, cx, cy, size))
            else:
                polygons.append(_l_or_u(rng, float(round(cx)), float(round(cy)), 2 * size))
        circles = _random_circles(rng, int(rng.integers(0, 6)), w, h, 15)
        v, closed = _structure(rng, [], w, h, c, circles, polygons)
        return {"w": w, "h": h, "c": c, "v": v, "closed": closed, "circles": circles, "polygons": polygons}

    return make


# --------------------------------------------------------------------------- degenerate families

#: Directions (degrees) used to place points at the clearance: the axes give whole numbers.
_AXES = (0.0, 90.0, 180.0, 270.0)


def _angle(rng: Rng) -> float:
    """An axis direction (exact), a diagonal, or a random direction (radians)."""
    u = rng.random()
    if u < 0.5:
        return math.radians(float(rng.choice(_AXES)))
    if u < 0.7:
        return math.radians(45.0 + 90.0 * int(rng.integers(0, 4)))
    return float(rng.uniform(0, 2 * np.pi))


def _vertex_on_circle(rng: Rng) -> dict[str, Any]:
    w, h, c = _size(rng)
    circles = _random_circles(rng, int(rng.integers(1, 25)), w, h, 25)
    fixed: list[Pt] = []
    for _ in range(int(rng.integers(1, 4))):
        x, y, r = circles[int(rng.integers(0, len(circles)))]
        a = _angle(rng)
        p = (x + (r + c) * math.cos(a), y + (r + c) * math.sin(a))
        if a in [math.radians(d) for d in _AXES]:
            p = (float(round(p[0])), float(round(p[1])))  # exact: cos/sin are 0 or +-1
        if _inside(p, w, h) and p not in fixed:
            fixed.append(p)
    v, closed = _structure(rng, fixed, w, h, c, circles, [])
    return {"w": w, "h": h, "c": c, "v": v, "closed": closed, "circles": circles, "polygons": []}


def _rectangle(x: float, y: float, a: float, b: float) -> list[Pt]:
    return [(x, y), (x + a, y), (x + a, y + b), (x, y + b)]


def _vertex_on_edge(rng: Rng) -> dict[str, Any]:
    w, h, c = _size(rng)
    polygons = []
    fixed: list[Pt] = []
    for _ in range(int(rng.integers(1, 5))):
        cx, cy = rng.uniform(0.1 * w, 0.9 * w), rng.uniform(0.1 * h, 0.9 * h)
        size = rng.uniform(10, min(w, h) / 5)
        if rng.random() < 0.5:  # axis-aligned, whole numbers: the distance is exact
            a, b = float(round(2 * size)), float(round(size * rng.uniform(1, 2)))
            poly = _rectangle(float(round(cx)), float(round(cy)), a, b)
        else:
            poly = _convex_polygon(rng, cx, cy, size)
        polygons.append(poly)
        k = int(rng.integers(0, len(poly)))
        (ax, ay), (bx, by) = poly[k], poly[(k + 1) % len(poly)]
        t = 0.5 if rng.random() < 0.5 else float(rng.uniform(0.05, 0.95))
        length = math.hypot(bx - ax, by - ay)
        # outward normal of a counter-clockwise polygon's edge: the edge direction turned right
        nx, ny = (by - ay) / length, -(bx - ax) / length
        p = (ax + t * (bx - ax) + c * nx, ay + t * (by - ay) + c * ny)
        if _inside(p, w, h):
            fixed.append(p)
    circles = _random_circles(rng, int(rng.integers(0, 6)), w, h, 10)
    v, closed = _structure(rng, fixed[:5], w, h, c, circles, polygons)
    return {"w": w, "h": h, "c": c, "v": v, "closed": closed, "circles": circles, "polygons": polygons}


def _vertex_on_corner(rng: Rng) -> dict[str, Any]:
    w, h, c = _size(rng)
    polygons = []
    fixed: list[Pt] = []
    for _ in range(int(rng.integers(1, 5))):
        cx, cy = rng.uniform(0.1 * w, 0.9 * w), rng.uniform(0.1 * h, 0.9 * h)
        size = rng.uniform(10, min(w, h) / 5)
        poly = _convex_polygon(rng, cx, cy, size)
        polygons.append(poly)
        k = int(rng.integers(0, len(poly)))
        prev, corner, nxt = poly[k - 1], poly[k], poly[(k + 1) % len(poly)]
        u = np.subtract(corner, prev) / math.dist(corner, prev)
        v = np.subtract(corner, nxt) / math.dist(corner, nxt)
        bis = u + v  # both point away from the polygon at this convex corner
        bis /= math.hypot(*bis)
        p = (corner[0] + c * float(bis[0]), corner[1] + c * float(bis[1]))
        if _inside(p, w, h):
            fixed.append(p)
    v2, closed = _structure(rng, fixed[:5], w, h, c, [], polygons)
    return {"w": w, "h": h, "c": c, "v": v2, "closed": closed, "circles": [], "polygons": polygons}


def _touching_discs(rng: Rng) -> dict[str, Any]:
    """A wall of circles across the workspace whose inflated discs touch at lattice nodes,
    the end circles reaching past the workspace edge, plus a few random touching pairs."""
    step = lattice_step()
    w, h, c = _size(rng)
    c = float(rng.integers(2, 10))
    # radius r with r + c a multiple of step / 2, so consecutive touching points (2 (r + c)
    # apart) all fall on lattice nodes
    half = step / 2
    r = float(max(1, int(rng.integers(1, 4)) * half - c)) if half > c else float(rng.integers(1, 8))
    big = r + c
    if rng.random() < 0.3:
        return _touching_lattice(rng, w, h, c, r, step)
    vertical = rng.random() < 0.5
    span, across = (h, w) if vertical else (w, h)
    x0 = _on_lattice(rng.uniform(0.3 * across, 0.7 * across), step)
    t0 = _on_lattice(rng.uniform(0, 2 * big), step) - big  # a touching point at t0 + big
    circles = []
    t = t0
    while t - big <= span:
        circles.append([x0, t, r] if vertical else [t, x0, r])
        t += 2 * big
    # the first and last circle cover the workspace edge: the wall is closed there
    circles.insert(0, [x0, t0 - 2 * big, r + 2 * big] if vertical else [t0 - 2 * big, x0, r + 2 * big])
    for _ in range(int(rng.integers(0, 4))):
        # a random touching pair elsewhere: centres exactly 2 (r + c) + ... apart on an axis
        px, py = float(rng.integers(0, int(w))), float(rng.integers(0, int(h)))
        r1, r2 = float(rng.integers(0, 10)), float(rng.integers(0, 10))
        gap = r1 + r2 + 2 * c
        q = (px + gap, py) if rng.random() < 0.5 else (px, py + gap)
        circles += [[px, py, r1], [q[0], q[1], r2]]
    # vertices on both sides of the wall, alternating, on lattice nodes or whole numbers
    n = int(rng.integers(2, 7))
    closed = bool(rng.random() < 0.5) and n >= 3
    v: list[Pt] = []
    for i in range(n):
        side = (0.05, 0.25) if i % 2 == 0 else (0.75, 0.95)
        a = rng.uniform(side[0] * across, side[1] * across)
        b = rng.uniform(0.1 * span, 0.9 * span)
        if rng.random() < 0.5:
            a, b = _on_lattice(a, step), _on_lattice(b, step)
        else:
            a, b = float(round(a)), float(round(b))
        v.append((a, b) if vertical else (b, a))
    return {"w": w, "h": h, "c": c, "v": v, "closed": closed, "circles": circles, "polygons": []}


def _touching_lattice(rng: Rng, w: float, h: float, c: float, r: float, step: float) -> dict[str, Any]:
    """A square lattice (:func:`beadpath.generate.periodic_circles` with ``spacing``) of
    circles whose inflated discs touch their four neighbours, shifted so that the touching
    points fall on lattice nodes: the free cells between the discs meet only there."""
    big = r + c
    s = 2 * big
    nc, nr = math.floor(w / s), math.floor(h / s)
    if nc < 1 or nr < 1:
        return _circles(rng)
    first = ((w - nc * s) / 2 + s / 2, (h - nr * s) / 2 + s / 2)
    # a touching point (first + big) moved onto the node (k + 1/2) step nearest it
    offset = tuple(_on_lattice(f + big, step) - (f + big) for f in first)
    circles = generate.periodic_circles(w, h, spacing=s, offset=offset, radius=r).tolist()
    v, closed = _structure(rng, [], w, h, c, circles, [])
    return {"w": w, "h": h, "c": c, "v": v, "closed": closed, "circles": circles, "polygons": []}


def _corridor(rng: Rng) -> dict[str, Any]:
    """A wall of two rectangles across the workspace leaving a corridor exactly ``2 c`` wide
    (its centre line on a lattice row or column), vertices on both sides."""
    step = lattice_step()
    w, h, c = _size(rng)
    vertical = rng.random() < 0.5  # the wall runs along y (corridor along x) when vertical
    span, across = (h, w) if vertical else (w, h)
    mid = _on_lattice(rng.uniform(0.2 * span, 0.8 * span), step)
    if rng.random() < 0.3:
        mid = float(round(rng.uniform(0.2 * span, 0.8 * span)))
    x0 = float(round(rng.uniform(0.3 * across, 0.6 * across)))
    thick = float(rng.integers(2, int(max(3, 0.2 * across))))
    lo, hi = mid - c, mid + c
    walls = [(x0, -10.0, thick, lo + 10.0), (x0, hi, thick, span + 10.0 - hi)]
    polygons = [
        _rectangle(a, b, t, s) if vertical else [(y, x) for x, y in _rectangle(a, b, t, s)][::-1]
        for a, b, t, s in walls
    ]
    n = int(rng.integers(2, 7))
    closed = bool(rng.random() < 0.5) and n >= 3
    v: list[Pt] = []
    for i in range(n):
        a = rng.uniform(0.02 * across, 0.9 * x0) if i % 2 == 0 else rng.uniform(x0 + thick + 1, across)
        b = rng.uniform(0, span)
        if rng.random() < 0.4:  # on the corridor's centre line: a straight run exactly at c
            b = mid
        a = min(max(float(round(a)), 0.0), across)
        p = (a, float(b))
        v.append(p if vertical else (p[1], p[0]))
    return {"w": w, "h": h, "c": c, "v": v, "closed": closed, "circles": [], "polygons": polygons}


def _chord_grazing(rng: Rng) -> dict[str, Any]:
    """Random vertices; along some legs' chords, circles and polygon edges exactly ``c``
    from the chord, on either side (the chord is clear with zero slack)."""
    w, h, c = _size(rng)
    n = int(rng.integers(2, 7))
    closed = bool(rng.random() < 0.5) and n >= 3
    v = _free_points(rng, n, w, h, c, [], [])
    circles: list[list[float]] = []
    polygons: list[list[Pt]] = []
    legs = [(v[i], v[(i + 1) % n]) for i in range(n if closed else n - 1)]
    for a, b in legs:
        length = math.dist(a, b)
        if length == 0 or rng.random() < 0.3:
            continue
        ux, uy = (b[0] - a[0]) / length, (b[1] - a[1]) / length
        for _ in range(int(rng.integers(1, 3))):
            t = float(rng.uniform(0.2, 0.8)) * length
            side = 1.0 if rng.random() < 0.5 else -1.0
            nx, ny = -uy * side, ux * side
            fx, fy = a[0] + t * ux, a[1] + t * uy
            if rng.random() < 0.5:
                r = 0.0 if rng.random() < 0.3 else float(rng.integers(1, 20))
                circles.append([fx + (r + c) * nx, fy + (r + c) * ny, r])
            else:
                half, depth = float(rng.uniform(3, 0.2 * length + 4)), float(rng.uniform(3, 30))
                p0 = (fx + c * nx - half * ux, fy + c * ny - half * uy)
                p1 = (fx + c * nx + half * ux, fy + c * ny + half * uy)
                p2 = (p1[0] + depth * nx, p1[1] + depth * ny)
                p3 = (p0[0] + depth * nx, p0[1] + depth * ny)
                polygons.append([p0, p1, p2, p3])
    return {"w": w, "h": h, "c": c, "v": v, "closed": closed, "circles": circles, "polygons": polygons}


#: Regular families, by name.
REGULAR: dict[str, Callable[[Rng], Any]] = {
    "circles": _circles,
    "paper_random": _paper("random"),
    "paper_periodic": _paper("periodic"),
    "convex_polygons": _polygons(convex=True),
    "nonconvex_polygons": _polygons(convex=False),
}
#: Degenerate families, by name.
DEGENERATE: dict[str, Callable[[Rng], Any]] = {
    "vertex_on_circle": _vertex_on_circle,
    "vertex_on_edge": _vertex_on_edge,
    "vertex_on_corner": _vertex_on_corner,
    "touching_discs": _touching_discs,
    "corridor": _corridor,
    "chord_grazing": _chord_grazing,
}
#: Every family in the order scenes cycle through them.
FAMILIES: tuple[str, ...] = tuple(REGULAR) + tuple(DEGENERATE)


def make_scene(family: str, seed: int) -> bp.Scene:
    """The scene of ``family`` for ``seed`` (``meta.soundness`` records both)."""
    from benchmarks.soundness.sites import KIND_FAMILIES, site_scene

    if family in KIND_FAMILIES:
        return site_scene(family, seed)
    makers = {**REGULAR, **DEGENERATE}
    if family not in makers:
        raise ValueError(f"invalid family = {family!r}: must be one of {', '.join(makers)}")
    rng = np.random.default_rng(seed)
    meta = {"soundness": {"family": family, "scene_seed": seed, "degenerate": family in DEGENERATE}}
    out = makers[family](rng)
    name = f"soundness-{family}-{seed}"
    if isinstance(out, bp.Scene):
        return out.model_copy(update={"name": name, "meta": {**out.meta, **meta}})
    v = [p for p in out["v"] if _inside(p, out["w"], out["h"])]
    while len(_distinct(v, False)) < 2:
        v = v + _free_points(rng, 1, out["w"], out["h"], out["c"], out["circles"], out["polygons"])
    return _build(name, out["w"], out["h"], out["c"], v, out["closed"], out["circles"], out["polygons"], meta)


def family_of(index: int, families: tuple[str, ...] = FAMILIES) -> str:
    """The family of scene ``index``: the families in turn."""
    return families[index % len(families)]


def scenes(
    count: int, run_seed: int, families: tuple[str, ...] = FAMILIES
) -> list[tuple[str, int, bp.Scene]]:
    """``(family, scene seed, scene)`` for scenes ``0 .. count-1`` of a run."""
    out = []
    for i in range(count):
        family, seed = family_of(i, families), scene_seed(run_seed, i)
        out.append((family, seed, make_scene(family, seed)))
    return out
