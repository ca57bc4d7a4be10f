"""An independent check of a planned print (:class:`beadpath.print_result.PrintResult`).

Shapely and numpy only: it never calls beadpath's planners, its core or its own checks;
it reads the result's strokes, plans, layers and travels and the scene's obstacles (with
their ``obstacles.sources[*].z`` height ranges) and measures them again. The rules, as
the issue states them (``w`` a bead width, ``c`` a clearance, ``h`` the layer height):

- **beads** (:func:`bead_problems`): in every layer, the centre lines of two legs keep the
  mean of their bead widths apart, except inside the *joint zone* around each point where
  the two share an end (a design vertex of both, or one's end on the other's design leg):
  a disc of radius ``min(10 w, max(w, w / sin t))`` for the design angle ``t`` between
  the two legs there; inside it the centre lines still do not cross (but within
  ``1e-3 w`` of the point). (The core reads ``t`` as the corner the planned paths make,
  which a path can make sharper than the design's; ``zone="path"`` checks that reading.)
  Within one leg, two points closer than ``w`` with more than ``pi w / 2`` of path
  between them are an overlap (sampled every ``w / 8``);
- **layer shifts** (:func:`shift_problems`): a leg whose paths in two consecutive layers
  lie farther apart than ``max_layer_shift`` (Hausdorff distance, from densified points:
  a lower bound) is reported in ``result.shifts`` with a shift at least that large, and
  the print is then not ``exact``;
- **strokes** (:func:`stroke_problems`): every exact leg keeps its stroke's clearance from
  every obstacle that meets a layer of its plan (an obstacle meets layer ``k`` when its
  height range overlaps the band ``[z0 + k h, z0 + (k + 1) h]``; no range: every layer),
  and runs from its design vertex to the next;
- **travels** (:func:`travel_problems`): every exact travel runs from where the nozzle is
  to where the next stroke starts, stays in the workspace, keeps the travel clearance
  from the obstacles that meet its layer's band extended up by ``lift_height`` (when
  lifts are allowed), and, unless it is lifted, from the edge of every bead printed
  earlier in the layer (centre line + ``w / 2``) except within ``w / 2 + c`` of its ends
  (the beads' parts there, the zone opened to ``(w / 2 + c) / sin(t / 2)`` where beads
  meet at an angle ``t`` at the end: :func:`end_zone`; ``ends="travel"``: the travel's
  parts within ``w / 2 + c``, stricter);
- **order** (:func:`order_problems`): the chosen order's travel (straight distances from
  one stroke's end to the next one's start, and from a layer's last stroke to the next
  layer's first, summed over the layers) is no longer than a nearest-neighbour order's
  that starts each layer where the chosen one does and enters each stroke at its nearest
  start (any vertex of a closed stroke, unless the seam is a given vertex; either end of
  an open one; with staggered seams, where the chosen order enters it in that layer);
- **layers** (:func:`layer_problems`): each layer prints exactly the strokes whose layers
  include it, each once, with a plan that covers that layer.

Arcs are replaced by chords within :data:`SLACK` of them; distances are compared with
:data:`TOL` of slack. :func:`check_print` runs every check and returns the problems as
sentences (empty: the print keeps every rule).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from beadpath.toolpath import Arc, Line, element_from_dict, elements_of
from shapely.geometry import LineString, MultiLineString, Point, Polygon

#: Most an arc's chords lie from the arc (mm).
SLACK = 1e-5
#: Slack of every distance comparison (mm): the chords' and rounding's.
TOL = 1e-4
#: Largest joint zone, in bead widths.
MAX_ZONE = 10.0
#: Radius around a shared point (in bead widths) where two centre lines may meet.
VERTEX_ZONE = 1e-3


# --------------------------------------------------------------------------- geometry


def arc_points(arc: Arc) -> np.ndarray:
    """The arc as chord points within :data:`SLACK` of it (ends exact)."""
    step = math.sqrt(8 * SLACK / max(arc.r, 1e-12))
    n = min(100_000, max(2, math.ceil(abs(arc.sweep) / step)))
    a = arc.start + np.linspace(0.0, 1.0, n + 1) * arc.sweep
    pts = np.column_stack([arc.cx + arc.r * np.cos(a), arc.cy + arc.r * np.sin(a)])
    pts[0], pts[-1] = arc.point(0.0), arc.point(1.0)
    return pts


def polyline(elements: Sequence[Any], points: np.ndarray | None = None) -> np.ndarray:
    """A path's elements (:class:`Line`/:class:`Arc` or toolpath.json dicts) as one
    polyline (k, 2); its ``points`` when it has no elements."""
    geo = [element_from_dict(e) if isinstance(e, dict) else e for e in elements]
    if not geo:
        return np.zeros((0, 2)) if points is None else np.asarray(points, np.float64).reshape(-1, 2)
    chunks = []
    for e in geo:
        pts = np.array([e.start, e.end], np.float64) if isinstance(e, Line) else arc_points(e)
        chunks.append(pts if not chunks else pts[1:])
    return np.concatenate(chunks)


def line_of(pts: np.ndarray) -> LineString | Point:
    """Shapely geometry of a polyline (a point when it has one distinct point)."""
    if len(pts) >= 2 and np.ptp(pts, axis=0).max() > 0:
        return LineString(pts)
    return Point(pts[0]) if len(pts) else Point()


def outside(pts: np.ndarray, discs: Iterable[tuple[float, float, float]]) -> list[np.ndarray]:
    """The pieces of the polyline ``pts`` outside every open disc ``(x, y, r)``, exactly
    (each segment cut at its crossings with the circles), as 2-point segments."""
    discs = [d for d in discs if d[2] > 0]
    out: list[np.ndarray] = []
    for a, b in itertools.pairwise(pts):
        d = b - a
        a2 = float(d @ d)
        cuts: list[tuple[float, float]] = []
        for cx, cy, r in discs:
            f = a - (cx, cy)
            if a2 == 0.0:
                if float(f @ f) < r * r:
                    cuts.append((0.0, 1.0))
                continue
            bq, cq = float(f @ d), float(f @ f) - r * r
            disc = bq * bq - a2 * cq
            if disc <= 0.0:
                continue
            s = math.sqrt(disc)
            t0, t1 = (-bq - s) / a2, (-bq + s) / a2
            if t1 > 0.0 and t0 < 1.0:
                cuts.append((max(t0, 0.0), min(t1, 1.0)))
        at = 0.0
        for t0, t1 in sorted(cuts):
            if t0 > at:
                out.append(np.array([a + at * d, a + t0 * d]))
            at = max(at, t1)
        if at < 1.0:
            out.append(np.array([a + at * d, b]))
    return out


def pieces_geometry(pieces: list[np.ndarray]) -> MultiLineString | None:
    """The pieces as one shapely geometry (None when there are none)."""
    pieces = [p for p in pieces if np.ptp(p, axis=0).max() > 0] or pieces[:1]
    if not pieces:
        return None
    return MultiLineString([p if np.ptp(p, axis=0).max() > 0 else p[:1].repeat(2, 0) for p in pieces])


# --------------------------------------------------------------------------- obstacles


@dataclass
class Obstacles:
    """The scene's obstacles as shapely shapes: ``shapes[i]`` grown by ``grow[i]`` (a
    circle's radius about its centre, a thick line's half width about its centre line),
    with their height ranges ``z`` (rows ``[lo, hi]``; ``-inf, inf`` without one)."""

    shapes: list[Any]
    grow: np.ndarray
    z: np.ndarray
    names: list[str]
    tree: shapely.STRtree

    @classmethod
    def of(cls, scene: Any) -> Obstacles:
        obs = scene.obstacles
        shapes: list[Any] = []
        grow: list[float] = []
        names: list[str] = []
        z: list[tuple[float, float]] = []

        def add(kind: str, i: int, shape: Any, g: float) -> None:
            src = obs.source_of(kind, i)
            zz = (-math.inf, math.inf) if src is None or src.z is None else (float(src.z[0]), float(src.z[1]))
            shapes.append(shape)
            grow.append(g)
            names.append(f"{kind}[{i}]")
            z.append(zz)

        for i, (x, y, r) in enumerate(obs.circles):
            add("circles", i, Point(x, y), r)
        for i, p in enumerate(obs.polygons):
            add("polygons", i, Polygon(p), 0.0)
        for i, reg in enumerate(obs.regions):
            add("regions", i, Polygon(reg.outer, reg.holes), 0.0)
        for i, pl in enumerate(obs.polylines):
            pts = [tuple(p) for p in pl.points]
            segs = list(itertools.pairwise(pts + pts[:1] if pl.closed else pts))
            bulges = pl.bulges or [0.0] * len(segs)
            chain = []
            for (p, q), bulge in zip(segs, bulges, strict=True):
                if bulge == 0.0 or p == q:
                    chain.append(np.array([p, q], np.float64))
                    continue
                theta = 4.0 * math.atan(bulge)
                chord = math.dist(p, q)
                hh = chord / (2.0 * math.tan(theta / 2.0))
                mx, my = (p[0] + q[0]) / 2, (p[1] + q[1]) / 2
                cx, cy = mx - hh * (q[1] - p[1]) / chord, my + hh * (q[0] - p[0]) / chord
                arc = Arc(
                    cx, cy, chord / (2 * abs(math.sin(theta / 2))), math.atan2(p[1] - cy, p[0] - cx), theta
                )
                chain.append(arc_points(arc))
            add("polylines", i, MultiLineString(chain), pl.width / 2)
        for i, ras in enumerate(obs.rasters):
            rows, cols = np.nonzero(ras.occupied())
            cs, sn = math.cos(ras.yaw), math.sin(ras.yaw)
            ox, oy, s = ras.origin[0], ras.origin[1], ras.resolution
            boxes = []
            for r, c in zip(rows.tolist(), cols.tolist(), strict=True):
                corners = [
                    (c * s, r * s),
                    ((c + 1) * s, r * s),
                    ((c + 1) * s, (r + 1) * s),
                    (c * s, (r + 1) * s),
                ]
                boxes.append(Polygon([(ox + u * cs - v * sn, oy + u * sn + v * cs) for u, v in corners]))
            add("rasters", i, shapely.union_all(boxes), 0.0)
        return cls(
            shapes,
            np.asarray(grow, np.float64),
            np.asarray(z, np.float64).reshape(-1, 2),
            names,
            shapely.STRtree(shapes),
        )

    def meeting(self, lo: float, hi: float) -> np.ndarray:
        """Which obstacles meet the band of heights ``[lo, hi]``."""
        return (self.z[:, 0] <= hi) & (lo <= self.z[:, 1])

    def closest(self, geom: Any, clearance: float, mask: np.ndarray) -> tuple[float, str] | None:
        """The obstacle of ``mask`` nearest ``geom`` when it comes closer than
        ``clearance`` (by more than :data:`TOL`), or touches it: ``(distance, name)``."""
        if not len(self.shapes):
            return None
        reach = clearance + (float(self.grow.max()) if len(self.grow) else 0.0) + 1.0
        worst: tuple[float, str] | None = None
        for i in self.tree.query(geom, predicate="dwithin", distance=reach):
            if not mask[i]:
                continue
            d = float(geom.distance(self.shapes[i])) - self.grow[i]
            if (d < clearance - TOL or d <= 0.0) and (worst is None or d < worst[0]):
                worst = (d, self.names[i])
        return worst


# --------------------------------------------------------------------------- the print


@dataclass(frozen=True)
class LegPath:
    """A planned leg in a layer: plan ``plan``, leg ``leg`` of stroke ``stroke``, its
    polyline, its design ends and its bead width."""

    plan: int
    stroke: int
    leg: int
    pts: np.ndarray
    a: tuple[float, float]
    b: tuple[float, float]
    w: float


def _options(result: Any) -> dict[str, Any]:
    """The print options, nested (``travel: {...}``) whichever way the result holds them."""
    opts = dict(result.options or {})
    travel = dict(opts.get("travel") or {})
    for key in ("clearance", "lift", "lift_height"):
        flat = opts.get(f"travel_{key}")
        if key not in travel and flat is not None:
            travel[key] = flat
    opts["travel"] = travel
    return opts


class Print:
    """The result's geometry, measured once: legs per plan, layer bands, obstacles."""

    def __init__(self, result: Any) -> None:
        self.result = result
        self.scene = result.scene
        self.opts = _options(result)
        w0 = float(self.scene.bead_width)
        h = self.opts.get("layer_height")
        self.h = float(w0 / 2 if h is None else h)
        self.z0 = float(self.opts.get("z0") or 0.0)
        self.obstacles = Obstacles.of(self.scene)
        c = self.opts["travel"].get("clearance")
        self.travel_clearance = float(self.scene.effective_clearance if c is None else c)
        lift = self.opts["travel"].get("lift", "when_needed")
        lh = self.opts["travel"].get("lift_height")
        self.lift_height = 0.0 if lift == "never" else float(2 * self.h if lh is None else lh)
        self._legs: dict[int, list[LegPath]] = {}
        self._self: dict[tuple[int, int], str | None] = {}
        self._geom: dict[tuple[int, int], Any] = {}

    def self_problem(self, leg: LegPath) -> str | None:
        """:func:`_self_problem` of ``leg``, once per plan and leg."""
        key = (leg.plan, leg.leg)
        if key not in self._self:
            self._self[key] = _self_problem(leg)
        return self._self[key]

    def geom(self, leg: LegPath) -> Any:
        """The shapely line of ``leg``, once per plan and leg."""
        key = (leg.plan, leg.leg)
        if key not in self._geom:
            self._geom[key] = line_of(leg.pts)
        return self._geom[key]

    def band(self, k: int) -> tuple[float, float]:
        return (self.z0 + k * self.h, self.z0 + (k + 1) * self.h)

    def legs(self, p: int) -> list[LegPath]:
        """The exact legs of plan ``p``."""
        if p not in self._legs:
            plan = self.result.plans[p]
            s = self.result.strokes[plan.stroke]
            v = [tuple(map(float, q)) for q in s.vertices]
            out = []
            for k, leg in enumerate(plan.legs):
                if leg.status != "exact":
                    continue
                pts = polyline(elements_of(leg.elements), leg.points)
                if len(pts) == 0:
                    continue
                out.append(LegPath(p, plan.stroke, k, pts, v[k], v[(k + 1) % len(v)], float(s.bead_width)))
            self._legs[p] = out
        return self._legs[p]

    def entry_exit(self, pas: Any) -> tuple[tuple[float, float], tuple[float, float]]:
        """Where a stroke pass starts and ends."""
        s = self.result.strokes[self.result.plans[pas.plan].stroke]
        v = [tuple(map(float, q)) for q in s.vertices]
        if s.closed:
            return v[pas.start_vertex], v[pas.start_vertex]
        return (v[-1], v[0]) if pas.reversed else (v[0], v[-1])


def _close(p: Sequence[float], q: Sequence[float], scale: float = 1.0) -> bool:
    return math.dist(p, q) <= 1e-6 * max(1.0, scale)


# --------------------------------------------------------------------------- beads


def joint_zone(w: float, t: float) -> float:
    """The joint zone's radius for legs meeting at the design angle ``t`` (radians)."""
    s = abs(math.sin(t))
    if s * MAX_ZONE <= 1.0:
        return MAX_ZONE * w
    return min(MAX_ZONE * w, max(w, w / s))


def _direction(p: tuple[float, float], q: tuple[float, float]) -> np.ndarray:
    d = np.subtract(q, p)
    return d / max(float(np.hypot(*d)), 1e-300)


def _on_segment(p: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> bool:
    ab, ap = np.subtract(b, a), np.subtract(p, a)
    length = float(np.hypot(*ab))
    if length == 0:
        return False
    t = float(ap @ ab) / length**2
    return 0.0 < t < 1.0 and abs(float(ab[0] * ap[1] - ab[1] * ap[0])) / length <= 1e-6 * max(1.0, length)


def joints(x: LegPath, y: LegPath) -> list[tuple[tuple[float, float], float]]:
    """Where legs ``x`` and ``y`` share an end, with the design angle there (radians):
    an end of both, or an end of one on the other's design leg (the acute angle to it)."""
    out = []
    for p, q in ((x.a, x.b), (x.b, x.a)):
        for r, s in ((y.a, y.b), (y.b, y.a)):
            if _close(p, r):
                u, v = _direction(p, q), _direction(r, s)
                out.append((p, math.acos(max(-1.0, min(1.0, float(u @ v))))))
    for (p, q), (a, b) in (
        ((x.a, x.b), (y.a, y.b)),
        ((x.b, x.a), (y.a, y.b)),
        ((y.a, y.b), (x.a, x.b)),
        ((y.b, y.a), (x.a, x.b)),
    ):
        if _on_segment(p, a, b):
            u, v = _direction(p, q), _direction(a, b)
            out.append((p, math.acos(min(1.0, abs(float(u @ v))))))
    return out


def _heading(pts: np.ndarray, p: tuple[float, float]) -> np.ndarray | None:
    """The direction in which the polyline ``pts`` leaves its end at ``p``."""
    seq = pts if _close(pts[0], p, 1e3) else pts[::-1] if _close(pts[-1], p, 1e3) else None
    if seq is None:
        return None
    for q in seq[1:]:
        if math.dist(q, p) > 1e-9:
            return _direction(p, tuple(q))
    return None


def path_zone(w: float, x: LegPath, y: LegPath, p: tuple[float, float]) -> float:
    """The joint zone of the corner the two *paths* make at ``p`` (the core's reading,
    ``crates/beadpath-core/src/crossing.rs``): ``w / (2 sin(t / 2))`` for the angle ``t``
    between the directions they leave ``p`` in, at least ``w``, at most ``10 w``."""
    u, v = _heading(x.pts, p), _heading(y.pts, p)
    if u is None or v is None:
        return w
    t = math.acos(max(-1.0, min(1.0, float(u @ v))))
    s = math.sin(t / 2)
    return MAX_ZONE * w if s * 2 * MAX_ZONE <= 1 else min(MAX_ZONE * w, max(w, w / (2 * s)))


def _pair_problem(x: LegPath, y: LegPath, zone: str = "design") -> str | None:
    w = (x.w + y.w) / 2
    zones = [(p, joint_zone(w, t)) for p, t in joints(x, y)]
    if zone == "path":
        zones = [(p, max(r, path_zone(w, x, y, p))) for p, r in zones]
    discs = [(p[0], p[1], r) for p, r in zones]
    gx, gy = pieces_geometry(outside(x.pts, discs)), pieces_geometry(outside(y.pts, discs))
    if gx is not None and gy is not None:
        d = float(gx.distance(gy))
        if d < w - TOL:
            return f"{_name(x)} and {_name(y)} run {d:.4f} mm apart (< {w:g})"
    if zones:
        tiny = [(p[0], p[1], VERTEX_ZONE * w) for p, _ in zones]
        gx, gy = pieces_geometry(outside(x.pts, tiny)), pieces_geometry(outside(y.pts, tiny))
        if gx is not None and gy is not None and gx.distance(gy) <= 1e-9:
            return f"{_name(x)} and {_name(y)} cross inside their joint zone"
    return None


def _name(x: LegPath) -> str:
    return f"stroke {x.stroke} leg {x.leg} (plan {x.plan})"


def _self_problem(x: LegPath) -> str | None:
    """Two points of one leg closer than ``w`` with more than ``pi w / 2`` between them."""
    from scipy.spatial import cKDTree

    step = x.w / 8
    line = line_of(x.pts)
    if not isinstance(line, LineString) or line.length <= math.pi * x.w / 2:
        return None
    n = max(2, math.ceil(line.length / step) + 1)
    s = np.linspace(0.0, line.length, n)
    pts = shapely.get_coordinates(shapely.line_interpolate_point(line, s))
    pairs = cKDTree(pts).query_pairs(x.w - step - TOL, output_type="ndarray")
    if len(pairs) == 0:
        return None
    i, j = pairs[:, 0], pairs[:, 1]
    bad = np.abs(s[i] - s[j]) > math.pi * x.w / 2 + 2 * step
    if bad.any():
        d = np.hypot(*(pts[i[bad]] - pts[j[bad]]).T)
        return f"{_name(x)} folds onto itself ({float(d.min()):.3f} mm < {x.w:g})"
    return None


def _layer_beads(pr: Print, plans: tuple[int, ...], zone: str = "design") -> list[str]:
    legs = [leg for p in plans for leg in pr.legs(p)]
    out = [m for leg in legs if (m := pr.self_problem(leg))]
    if len(legs) < 2:
        return out
    geoms = [pr.geom(leg) for leg in legs]
    tree = shapely.STRtree(geoms)
    reach = max(leg.w for leg in legs)
    left, right = tree.query(geoms, predicate="dwithin", distance=reach)
    for i, j in zip(left.tolist(), right.tolist(), strict=True):
        if i < j and (m := _pair_problem(legs[i], legs[j], zone)):
            out.append(m)
    return out


def bead_problems(result: Any, pr: Print | None = None, zone: str = "design") -> list[str]:
    """Beads of one layer closer than the rule allows (see the module doc). ``zone``
    ``"path"`` widens each joint zone to the one of the corner the planned paths make
    there when that is larger (the core's reading of the rule; the design's is the
    default)."""
    pr = pr or Print(result)
    seen: dict[tuple[int, ...], list[str]] = {}
    out = []
    for layer in result.layers:
        plans = tuple(sorted(p.plan for p in layer.passes if p.kind == "stroke"))
        if plans not in seen:
            seen[plans] = _layer_beads(pr, plans, zone)
        out.extend(f"layer {layer.index}: {m}" for m in seen[plans])
    return out


# --------------------------------------------------------------------------- layer shifts


def hausdorff(a: np.ndarray, b: np.ndarray, step: float) -> float:
    """The Hausdorff distance of two polylines, from points every ``step`` or closer on
    each to the other polyline (a lower bound, within ``step / 2`` of it)."""
    la, lb = line_of(a), line_of(b)

    def one_way(x: Any, y: Any) -> float:
        if not isinstance(x, LineString):
            return float(x.distance(y))
        n = max(2, math.ceil(x.length / step) + 1)
        pts = shapely.line_interpolate_point(x, np.linspace(0.0, x.length, n))
        pts = np.concatenate([pts, shapely.points(shapely.get_coordinates(x))])  # and its corners
        return float(shapely.distance(pts, y).max())

    return max(one_way(la, lb), one_way(lb, la))


def _plan_of(result: Any) -> dict[tuple[int, int], int]:
    out = {}
    for p in result.plans:
        for k in p.layers:
            out[(p.stroke, k)] = p.index
    return out


def shift_problems(result: Any, pr: Print | None = None) -> list[str]:
    """Legs that move more than ``max_layer_shift`` between consecutive layers without
    being reported, reports that do not hold, and an exact print with shifts."""
    pr = pr or Print(result)
    limit_opt = pr.opts.get("max_layer_shift")
    plan_of = _plan_of(result)
    reported = {(s.stroke, s.leg, s.layer): s for s in result.shifts}
    out = []
    found = set()
    for s in result.strokes:
        limit = float(s.bead_width / 4 if limit_opt is None else limit_opt)
        step = max(limit / 20, 1e-3)
        for k in range(s.first_layer + 1, s.first_layer + s.layers):
            p0, p1 = plan_of.get((s.index, k - 1)), plan_of.get((s.index, k))
            if p0 is None or p1 is None or p0 == p1:
                continue
            legs0 = {leg.leg: leg for leg in pr.legs(p0)}
            for leg in pr.legs(p1):
                if leg.leg not in legs0:
                    continue
                d = hausdorff(legs0[leg.leg].pts, leg.pts, step)
                if d > limit + TOL:
                    found.add((s.index, leg.leg, k))
                    rep = reported.get((s.index, leg.leg, k))
                    if rep is None:
                        out.append(
                            f"stroke {s.index} leg {leg.leg} shifts {d:.3f} mm into layer {k} "
                            f"(limit {limit:g}), not reported"
                        )
                    elif rep.shift < d - step - TOL:
                        out.append(
                            f"stroke {s.index} leg {leg.leg} layer {k}: reported shift {rep.shift:.3f} "
                            f"< measured {d:.3f}"
                        )
    for key, rep in reported.items():
        if rep.shift <= rep.limit:
            out.append(f"reported shift {key} of {rep.shift:.3f} mm is within its limit {rep.limit:g}")
    if result.status == "exact" and result.shifts:
        out.append(f"status exact with {len(result.shifts)} layer shifts over the limit")
    return out


# --------------------------------------------------------------------------- strokes


def stroke_problems(result: Any, pr: Print | None = None) -> list[str]:
    """Exact legs that come too close to an obstacle of their layers, or leave their
    design vertices."""
    pr = pr or Print(result)
    out = []
    for plan in result.plans:
        s = result.strokes[plan.stroke]
        if not plan.layers:
            continue
        mask = np.zeros(len(pr.obstacles.shapes), bool)
        for k in plan.layers:
            mask |= pr.obstacles.meeting(*pr.band(k))
        for leg in pr.legs(plan.index):
            if not (_close(leg.pts[0], leg.a, 1e3) and _close(leg.pts[-1], leg.b, 1e3)):
                out.append(f"plan {plan.index} leg {leg.leg} does not run from {leg.a} to {leg.b}")
            hit = pr.obstacles.closest(line_of(leg.pts), float(s.clearance), mask)
            if hit:
                out.append(
                    f"plan {plan.index} (stroke {s.index}) leg {leg.leg} is {hit[0]:.4f} mm from {hit[1]} "
                    f"(clearance {s.clearance:g})"
                )
    return out


# --------------------------------------------------------------------------- travels


def end_zone(printed: Sequence[LegPath], p: tuple[float, float], r: float) -> float:
    """The radius around a travel's end ``p`` within which the wet beads are not its
    obstacles: ``r = w / 2 + c`` (``w`` the widest wet bead) where at most one bead ends
    at ``p``; where several do (a corner, a junction), ``r / sin(t / 2)`` for the
    narrowest angle ``t`` between the directions their paths leave ``p`` in (a travel
    leaving along the middle of it keeps its clearance past the zone), at most ``10``
    times the larger of ``w`` and ``r``."""
    widest = max(leg.w for leg in printed)
    headings = []
    for leg in printed:
        for end in (leg.a, leg.b):
            if _close(end, p, 1e3):
                u = _heading(leg.pts, p)
                if u is not None:
                    headings.append(math.atan2(u[1], u[0]) % (2 * math.pi))
    if len(headings) < 2:
        return r
    headings.sort()
    gaps = [b - a for a, b in itertools.pairwise(headings)] + [headings[0] + 2 * math.pi - headings[-1]]
    narrowest = min(math.pi, *gaps)
    s = math.sin(narrowest / 2)
    cap = MAX_ZONE * max(widest, r)
    return cap if s * cap <= r else r / s


def travel_problems(result: Any, pr: Print | None = None, ends: str = "beads") -> list[str]:
    """Travels that do not join the strokes, leave the workspace, or come too close to
    an obstacle of their layer or a wet bead (see the module doc). Near its ends
    ``ends`` ``"beads"`` leaves out the beads' parts within :func:`end_zone` of the
    travel's ends (the core's reading: the nozzle leaves the bead it ends and reaches the
    one it starts; ``r = w / 2 + c``, more where beads meet at an angle), ``"travel"`` the
    travel's own parts within ``r = w / 2 + c`` of them (every other part of the travel
    keeps the clearance from every bead: stricter)."""
    pr = pr or Print(result)
    c = pr.travel_clearance
    ws = pr.scene.workspace
    out = []
    here: tuple[float, float] | None = None
    for layer in result.layers:
        lo, hi = pr.band(layer.index)
        mask = pr.obstacles.meeting(lo, hi + pr.lift_height)
        printed: list[LegPath] = []
        for i, pas in enumerate(layer.passes):
            if pas.kind == "stroke":
                here = pr.entry_exit(pas)[1]
                printed.extend(pr.legs(pas.plan))
                continue
            t = pas.travel
            where = f"layer {layer.index} pass {i}"
            nxt = next((q for q in layer.passes[i + 1 :] if q.kind == "stroke"), None)
            if nxt is None:
                out.append(f"{where}: a travel with no stroke after it")
                continue
            goal = pr.entry_exit(nxt)[0]
            if here is not None and not _close(t.start, here, 1e3):
                out.append(f"{where}: travel starts at {t.start}, the nozzle is at {here}")
            if not _close(t.goal, goal, 1e3):
                out.append(f"{where}: travel ends at {t.goal}, the next stroke starts at {goal}")
            if t.status != "exact":
                continue
            pts = polyline(t.geometry(), t.points)
            if len(pts) == 0:
                out.append(f"{where}: exact travel without a path")
                continue
            if not (_close(pts[0], t.start, 1e3) and _close(pts[-1], t.goal, 1e3)):
                out.append(f"{where}: the travel's path does not run from its start to its goal")
            if (
                (pts[:, 0] < -TOL).any()
                or (pts[:, 1] < -TOL).any()
                or (pts[:, 0] > ws.width + TOL).any()
                or (pts[:, 1] > ws.height + TOL).any()
            ):
                out.append(f"{where}: travel leaves the workspace")
            geom = line_of(pts)
            hit = pr.obstacles.closest(geom, c, mask)
            if hit:
                out.append(f"{where}: travel is {hit[0]:.4f} mm from {hit[1]} (clearance {c:g})")
            if t.lift or not printed:
                continue
            r = max(leg.w for leg in printed) / 2 + c
            if ends == "travel":
                discs = [(t.start[0], t.start[1], r), (t.goal[0], t.goal[1], r)]
                free = pieces_geometry(outside(pts, discs))
                if free is None:
                    continue
                geoms = [pr.geom(leg) for leg in printed]
            else:
                discs = [(q[0], q[1], end_zone(printed, q, r)) for q in (t.start, t.goal)]
                free = geom
                geoms = [pieces_geometry(outside(leg.pts, discs)) or Point() for leg in printed]
            d = shapely.distance(free, geoms) - np.array([leg.w / 2 for leg in printed])
            d = np.where(np.isnan(d), np.inf, d)
            k = int(np.argmin(d))
            if d[k] < c - TOL:
                bead = _name(printed[k])
                out.append(f"{where}: travel is {d[k]:.4f} mm from the wet bead of {bead} (clearance {c:g})")
    return out


# --------------------------------------------------------------------------- order


def _entries(pr: Print, stroke: Any) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    v = [tuple(map(float, q)) for q in stroke.vertices]
    if stroke.closed:
        if pr.opts.get("seam") == "vertex":
            k = int(pr.opts.get("seam_vertex") or 0) % len(v)
            return [(v[k], v[k])]
        return [(p, p) for p in v]
    return [(v[0], v[-1]), (v[-1], v[0])]


def order_lengths(result: Any, pr: Print | None = None) -> tuple[float, float]:
    """The chosen order's travel and the nearest-neighbour order's: straight distances
    from each stroke's end to the next one's start within each layer, and from a layer's
    last stroke to the next layer's first, summed over the layers. The nearest-neighbour
    order of a layer starts with the layer's chosen first stroke and entry."""
    pr = pr or Print(result)
    chosen = nearest = 0.0
    seqs = []
    for layer in result.layers:
        passes = [p for p in layer.passes if p.kind == "stroke"]
        if passes:
            seqs.append(([pr.entry_exit(p) for p in passes], [result.plans[p.plan].stroke for p in passes]))
    for n, (seq, strokes) in enumerate(seqs):
        after = seqs[n + 1][0][0][0] if n + 1 < len(seqs) else None  # the next layer's first point
        chosen += sum(math.dist(a[1], b[0]) for a, b in itertools.pairwise(seq))
        if pr.opts.get("seam") == "staggered":  # the seam rule moves the entries layer by layer
            left = {k: [e] for k, e in zip(strokes[1:], seq[1:], strict=True)}
        else:
            left = {k: _entries(pr, result.strokes[k]) for k in strokes[1:]}
        here = seq[0][1]
        while left:
            d, k, e = min((math.dist(here, en[0]), k, en) for k, ens in left.items() for en in ens)
            nearest += d
            here = e[1]
            del left[k]
        if after is not None:
            chosen += math.dist(seq[-1][1], after)
            nearest += math.dist(here, after)
    return chosen, nearest


def order_problems(result: Any, pr: Print | None = None) -> list[str]:
    """The chosen order's travel longer than the nearest-neighbour order's (order
    ``auto`` only)."""
    pr = pr or Print(result)
    if pr.opts.get("order", "auto") != "auto":
        return []
    chosen, nearest = order_lengths(result, pr)
    if chosen > nearest * (1 + 1e-9) + TOL:
        return [f"the chosen order travels {chosen:.1f} mm, nearest neighbour {nearest:.1f} mm"]
    return []


# --------------------------------------------------------------------------- layers


def layer_problems(result: Any, pr: Print | None = None) -> list[str]:
    """Layers that do not print exactly the strokes of their layer, each once, with a
    plan that covers it."""
    out = []
    for k, layer in enumerate(result.layers):
        if layer.index != k:
            out.append(f"layers[{k}] has index {layer.index}")
        want = sorted(
            s.index for s in result.strokes if s.first_layer <= layer.index < s.first_layer + s.layers
        )
        got = []
        for p in layer.passes:
            if p.kind != "stroke":
                continue
            plan = result.plans[p.plan]
            got.append(plan.stroke)
            if layer.index not in plan.layers:
                out.append(f"layer {layer.index} prints plan {plan.index}, which covers layers {plan.layers}")
        if sorted(got) != want:
            out.append(f"layer {layer.index} prints strokes {sorted(got)}, its strokes are {want}")
        kinds = [p.kind for p in layer.passes]
        if any(a == b == "travel" for a, b in itertools.pairwise(kinds)):
            out.append(f"layer {layer.index} has two travels in a row")
    return out


def check_print(result: Any, *, order: bool = True, zone: str = "design", ends: str = "beads") -> list[str]:
    """Every check of the module on ``result``: the problems found (empty: none).
    ``order=False`` leaves the order check out; ``zone``: see :func:`bead_problems`;
    ``ends``: see :func:`travel_problems`."""
    pr = Print(result)
    out = layer_problems(result, pr)
    out += stroke_problems(result, pr)
    out += bead_problems(result, pr, zone)
    out += shift_problems(result, pr)
    out += travel_problems(result, pr, ends)
    if order:
        out += order_problems(result, pr)
    return out


def plan_overlaps(plan: Any, zone: str = "design") -> list[str]:
    """The bead rule on a one-structure plan (:class:`beadpath.toolpath.PlanResult`): its
    exact legs as one layer of one stroke."""
    s = plan.scene.print_structures()[0] if hasattr(plan.scene, "print_structures") else plan.scene.structure
    v = [tuple(map(float, q)) for q in s.vertices]
    w = float(getattr(s, "bead_width", None) or plan.scene.bead_width)
    legs = []
    for k, leg in enumerate(plan.legs):
        if leg.status != "exact":
            continue
        pts = polyline(elements_of(leg.elements), leg.points)
        if len(pts):
            legs.append(LegPath(0, 0, k, pts, v[k], v[(k + 1) % len(v)], w))
    out = [m for leg in legs if (m := _self_problem(leg))]
    for i in range(len(legs)):
        for j in range(i + 1, len(legs)):
            if m := _pair_problem(legs[i], legs[j], zone):
                out.append(m)
    return out
