"""A site's obstacles as exact circles and simple polygons, on the Python side.

The core plans among discs and simple polygons, and lowers a scene's regions, thick
polylines and rasters into them itself (``crates/beadpath-core/src/env/kinds.rs``;
:func:`core_inputs` is what it is given). This module does the same on its own, for what
must not depend on the core — ``verify``, whose checks are independent of the planner's
geometry — and for plots and reports: every kind becomes a set of circles and polygons
whose union is the obstacle itself (exact) or contains it (never smaller):

- a **region** (polygon with holes): its constrained Delaunay triangles (GEOS, through
  shapely; the core uses ear clipping instead), whose corners are the region's own
  vertices, bit for bit: the union is the region exactly;
- a **thick polyline** of width ``w``: a disc of radius ``w / 2`` at every point and, per
  straight segment, the rectangle of half-width ``w / 2`` along it (grown by
  :data:`GROW` so rounding never makes it narrower): the union is the swept band exactly;
  an arc segment's band (an annular sector) is replaced by a polygon around it, its
  outer side circumscribed and its inner side inscribed, lying outside the band by at
  most :data:`ARC_TOLERANCE` and never inside it;
- a **raster**: its occupied cells merged into rectangles (runs along each row, equal runs
  of consecutive rows joined), each the exact union of its cells.

An obstacle whose source gives a height range that misses the structure's band
(``structure.z``; for a print, the band of all its layers: :meth:`Scene.height_band`) is
left out. Each primitive keeps its owner (list and index in the scene), so that a message
about a primitive names the obstacle the user wrote.

**Layers.** A print's layer ``k`` occupies the band :meth:`Scene.layer_band` ``(z0 + k h,
z0 + (k + 1) h)``; an obstacle meets it when every source of it that gives a height range
overlaps the band (ranges closed: touching counts), and a travel of the layer meets it when
it overlaps the band extended up by the lift height. :func:`layer_groups` groups the layers
that meet the same obstacles.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

if TYPE_CHECKING:  # numpy is imported where an array is made: a plan's command line skips it
    import numpy as np

    from beadpath.scene import Polyline, Raster, Region, Scene

__all__ = [
    "ARC_TOLERANCE",
    "GROW",
    "KIND_CODES",
    "LayerGroup",
    "Primitives",
    "arc_of",
    "check_regions",
    "core_ids",
    "core_inputs",
    "kept",
    "layer_groups",
    "lower",
    "raster_rectangles",
]

#: Largest distance (mm) by which the polygon replacing an arc's band lies outside it.
ARC_TOLERANCE = 0.05
#: Relative growth of a thick polyline's rectangles and arc polygons, so that rounding
#: never puts their sides inside the band (1e-12 of the width, plus 1e-12 mm).
GROW = 1e-12
#: Most sides of the polygon around one arc (a larger arc then lies further outside).
MAX_ARC_SIDES = 4096
#: The code of each obstacle list in :attr:`Primitives.circle_owner` and ``polygon_owner``.
KIND_CODES: dict[str, int] = {"circles": 0, "polygons": 1, "regions": 2, "polylines": 3, "rasters": 4}


@dataclass(frozen=True)
class Primitives:
    """The planners' obstacles: ``circles`` (n, 3) and ``polygons`` (a list of (k, 2)
    arrays), with each one's owner: ``(list code, index)`` rows of ``circle_owner`` and
    ``polygon_owner`` (codes: :data:`KIND_CODES`)."""

    circles: np.ndarray
    polygons: list[np.ndarray]
    circle_owner: np.ndarray
    polygon_owner: np.ndarray

    def owner(self, kind: str, index: int) -> tuple[str, int]:
        """The scene obstacle (list name, index) of primitive ``index`` of ``kind``
        (``"circles"`` or ``"polygons"``)."""
        rows = self.circle_owner if kind == "circles" else self.polygon_owner
        code, i = rows[index]
        return next(k for k, c in KIND_CODES.items() if c == code), int(i)


def check_regions(regions: Sequence[Region]) -> tuple[str, str, str] | None:
    """The first region whose rings cross, touch along an edge, or whose holes leave its
    outer ring (shapely's validity, which names the place), as ``(field, value, reason)``
    naming ``obstacles.regions[i]``; ``None`` when every region is valid."""
    if not regions:
        return None
    import shapely
    from shapely.validation import explain_validity

    for i, r in enumerate(regions):
        poly = shapely.Polygon(r.outer, r.holes)
        if not poly.is_valid or poly.area <= 0:
            why = explain_validity(poly) if not poly.is_valid else "area is 0"
            return (
                f"obstacles.regions[{i}]",
                f"{len(r.outer)} + {sum(len(h) for h in r.holes)} vertices",
                f"not a valid polygon with holes ({why}): rings must not cross, and holes lie inside",
            )
    return None


def _region_pieces(r: Region) -> list[np.ndarray]:
    """The region's constrained Delaunay triangles (corners: its own vertices)."""
    import numpy as np
    import shapely

    if not r.holes:
        return [np.asarray(r.outer, np.float64)]  # already a simple polygon (checked)
    tris = shapely.get_parts(shapely.constrained_delaunay_triangles(shapely.Polygon(r.outer, r.holes)))
    # every triangle is a closed ring of 4 coordinates: (n, 4, 2), the last the first again
    c = shapely.get_coordinates(tris).reshape(-1, 4, 2)[:, :3]
    u, v = c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]
    keep = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0] != 0  # GEOS may return slivers of area 0
    return list(np.ascontiguousarray(c[keep]))


def arc_of(
    p: tuple[float, float], q: tuple[float, float], bulge: float
) -> tuple[float, float, float, float, float]:
    """Centre x, y, radius, start angle and signed sweep of the arc of ``bulge`` from p to q."""
    theta = 4.0 * math.atan(bulge)  # signed sweep, + counter-clockwise
    dx, dy = q[0] - p[0], q[1] - p[1]
    chord = math.hypot(dx, dy)
    radius = chord / (2.0 * abs(math.sin(theta / 2.0)))
    # the centre lies on the chord's bisector, at signed distance chord / (2 tan(theta / 2))
    h = chord / (2.0 * math.tan(theta / 2.0))
    mx, my = (p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0
    cx, cy = mx - h * dy / chord, my + h * dx / chord
    start = math.atan2(p[1] - cy, p[0] - cx)
    return cx, cy, radius, start, theta


def _arc_band(
    cx: float, cy: float, radius: float, start: float, sweep: float, half: float
) -> list[np.ndarray]:
    """Polygons around the band of half-width ``half`` along an arc (each spans <= pi/2)."""
    import numpy as np

    outer = (radius + half) * (1.0 + GROW) + GROW
    inner = max((radius - half) * (1.0 - GROW) - GROW, 0.0)
    pieces = max(1, math.ceil(abs(sweep) / (math.pi / 2)))
    # sides so that the circumscribed outer chain lies within the tolerance of the circle
    step_max = 2.0 * math.acos(outer / (outer + ARC_TOLERANCE))
    if not step_max > 0.0:  # a radius so large that the tolerance is below its rounding
        step_max = math.pi / 2 / MAX_ARC_SIDES
    out = []
    for k in range(pieces):
        a0 = start + sweep * k / pieces
        span = sweep / pieces
        n = min(MAX_ARC_SIDES, max(1, math.ceil(abs(span) / step_max)))
        pad = math.copysign(1e-12, span)  # a sliver past each radial side
        ang = np.linspace(a0 - pad, a0 + span + pad, n + 1)
        # the circumscribed chain: corners at radius outer / cos(step / 2), each side
        # tangent to the outer circle halfway between two corners' angles
        r_out = outer / math.cos(abs(span + 2 * pad) / n / 2.0)
        xs, ys = cx + r_out * np.cos(ang), cy + r_out * np.sin(ang)
        if inner > 0.0:
            ia = ang[::-1]
            ix, iy = cx + inner * np.cos(ia), cy + inner * np.sin(ia)
        else:
            ix, iy = np.array([cx]), np.array([cy])
        out.append(np.column_stack((np.concatenate((xs, ix)), np.concatenate((ys, iy)))))
    return out


def _polyline_parts(pl: Polyline) -> tuple[list[list[float]], list[np.ndarray]]:
    """Discs and polygons whose union is (around) the band of the thick polyline."""
    import numpy as np

    half = pl.width / 2.0
    pts = [tuple(p) for p in pl.points]
    circles = [[x, y, half] for x, y in pts]
    segs = list(zip(pts, pts[1:] + pts[:1], strict=True)) if pl.closed else list(itertools.pairwise(pts))
    bulges = pl.bulges or [0.0] * len(segs)
    polys: list[np.ndarray] = []
    for (p, q), b in zip(segs, bulges, strict=True):
        if p == q:
            continue  # a zero-length segment: its disc is at the point already
        dx, dy = q[0] - p[0], q[1] - p[1]
        length = math.hypot(dx, dy)
        grow = 0.0
        if b != 0.0:
            sagitta = abs(b) * length / 2.0  # how far the arc leaves its chord
            if sagitta > ARC_TOLERANCE:
                polys.extend(_arc_band(*arc_of(p, q, b), half))
                continue
            # an arc this flat lies within its sagitta of the chord: the band of the
            # chord grown by it (ends included) holds the arc's band
            grow = sagitta
            circles.extend([[p[0], p[1], half + grow], [q[0], q[1], half + grow]])
        w = (half + grow) * (1.0 + GROW) + GROW
        nx, ny = -dy / length * w, dx / length * w
        polys.append(
            np.array(
                [
                    [p[0] + nx, p[1] + ny],
                    [p[0] - nx, p[1] - ny],
                    [q[0] - nx, q[1] - ny],
                    [q[0] + nx, q[1] + ny],
                ]
            )
        )
    return circles, polys


def raster_rectangles(cells: np.ndarray) -> np.ndarray:
    """The occupied cells of a boolean ``(rows, cols)`` array as rectangles ``[c0, r0, c1,
    r1]`` (half-open cell ranges): the runs of each row, equal runs of consecutive rows
    joined. The rectangles do not overlap and cover the occupied cells exactly."""
    import numpy as np

    rows, cols = cells.shape
    pad = np.zeros((rows, cols + 2), np.int8)
    pad[:, 1:-1] = cells
    d = np.diff(pad, axis=1)
    r_start, c_start = np.nonzero(d == 1)
    _, c_end = np.nonzero(d == -1)  # row-major order pairs each run's start with its end
    if r_start.size == 0:
        return np.zeros((0, 4), np.int64)
    order = np.lexsort((r_start, c_end, c_start))
    cs, ce, rs = c_start[order], c_end[order], r_start[order]
    new = np.ones(cs.size, bool)
    new[1:] = (cs[1:] != cs[:-1]) | (ce[1:] != ce[:-1]) | (rs[1:] != rs[:-1] + 1)
    first = np.flatnonzero(new)
    last = np.append(first[1:], cs.size) - 1
    return np.column_stack((cs[first], rs[first], ce[first], rs[last] + 1)).astype(np.int64)


def _raster_parts(r: Raster) -> list[np.ndarray]:
    """The raster's rectangles as 4-point polygons in scene coordinates."""
    import numpy as np

    rect = raster_rectangles(r.occupied()).astype(np.float64) * r.resolution
    u0, v0, u1, v1 = rect.T
    corners_u = np.stack((u0, u1, u1, u0), axis=1)
    corners_v = np.stack((v0, v0, v1, v1), axis=1)
    c, s = math.cos(r.yaw), math.sin(r.yaw)
    if r.yaw == 0.0:
        xs, ys = r.origin[0] + corners_u, r.origin[1] + corners_v
    else:
        xs = r.origin[0] + corners_u * c - corners_v * s
        ys = r.origin[1] + corners_u * s + corners_v * c
    quads = np.stack((xs, ys), axis=2)
    return list(quads)


def _meets(z: tuple[float, float] | None, band: tuple[float, float] | None) -> bool:
    return z is None or band is None or (z[0] <= band[1] and band[0] <= z[1])


def kept(scene: Scene) -> dict[str, np.ndarray]:
    """Per obstacle list, which obstacles meet the scene's band of heights
    (:meth:`Scene.height_band`: the structure's, or for a print all its layers')."""
    import numpy as np

    return {kind: np.array(mask, bool) for kind, mask in _kept_in(scene, scene.height_band()).items()}


def _kept_in(scene: Scene, band: tuple[float, float] | None) -> dict[str, list[bool]]:
    """:func:`kept`'s masks as lists (no numpy: a plan's command line skips it)."""
    obs = scene.obstacles
    keep: dict[str, list[bool]] = {}
    for kind in KIND_CODES:
        mask = [True] * len(getattr(obs, kind))
        if band is not None:
            for src in obs.sources:
                if src.kind == kind and not _meets(src.z, band):
                    span = slice(src.first, src.first + src.count)
                    mask[span] = [False] * len(mask[span])
        keep[kind] = mask
    return keep


class LayerGroup(NamedTuple):
    """Layers that meet the same obstacles (:func:`layer_groups`): the ``layers`` (sorted
    indices, not always consecutive), the obstacles a stroke of them is planned among
    (``kept``, per list a boolean mask as :func:`kept` gives) and those a travel of them
    avoids (``travel_kept``: meeting the bands extended up by the lift)."""

    layers: list[int]
    kept: dict[str, np.ndarray]
    travel_kept: dict[str, np.ndarray]


def layer_groups(scene: Scene, layers: int, lift: float) -> list[LayerGroup]:
    """The layers ``0 .. layers - 1`` of ``scene`` grouped by the obstacles that meet them.

    Layer ``k``'s band is :meth:`Scene.layer_band` ``(b_k, t_k)``: an obstacle is kept for
    printing it when each of its sources' height ranges ``[z_min, z_max]`` meets the band
    (``z_min <= t_k`` and ``b_k <= z_max``; a source without ``z`` meets every layer), and
    kept for travelling it when they meet ``(b_k, t_k + lift)`` (a lifted nozzle passes up
    to ``lift`` mm above the layer). Two layers are in one group when both masks are the
    same. ``lift = 0`` groups by the printing mask alone (the travel masks are then the
    same). Groups come in the order of their first layer; every layer is in exactly one.
    A scene whose sources give no heights has one group of every layer.

    >>> # for layers, keep, travel_keep in layer_groups(scene, scene.layer_count(), scene.lift_height()): ...
    """
    import numpy as np

    from beadpath.errors import InvalidInputError
    from beadpath.scene import MAX_LAYERS

    if isinstance(layers, bool) or not isinstance(layers, (int, np.integer)) or not 0 <= layers <= MAX_LAYERS:
        raise InvalidInputError.of("layers", repr(layers), f"must be a whole number in [0, {MAX_LAYERS:,}]")
    if isinstance(lift, bool) or not isinstance(lift, (int, float, np.floating, np.integer)):
        raise InvalidInputError.of("lift", repr(lift), "must be a finite number >= 0 (mm)")
    lift = float(lift)
    if not (math.isfinite(lift) and lift >= 0.0):
        raise InvalidInputError.of("lift", repr(lift), "must be a finite number >= 0 (mm)")
    n = int(layers)
    if n == 0:
        return []
    obs = scene.obstacles
    sized = [(src, len(getattr(obs, src.kind))) for src in obs.sources if src.z is not None]
    full = {kind: np.ones(len(getattr(obs, kind)), bool) for kind in KIND_CODES}
    if not sized:
        return [LayerGroup(list(range(n)), full, {k: m.copy() for k, m in full.items()})]
    # the bands exactly as Scene.layer_band computes them (the same float operations)
    z0 = scene.print.z0 if scene.print is not None else 0.0
    h = scene.layer_height()
    k = np.arange(n, dtype=np.float64)
    bottoms = z0 + k * h
    tops = z0 + (k + 1.0) * h
    lifted = tops + lift
    lo = np.array([src.z[0] for src, _ in sized], np.float64)  # type: ignore[index]
    hi = np.array([src.z[1] for src, _ in sized], np.float64)  # type: ignore[index]
    # layers meeting a source are a run: bottom_k <= z_max (k < end) and z_min <= top_k
    # (k >= start); for travels z_min <= top_k + lift (k >= travel start)
    end = np.searchsorted(bottoms, hi, side="right")
    start = np.searchsorted(tops, lo, side="left")
    tstart = np.searchsorted(lifted, lo, side="left")
    cuts = np.unique(np.concatenate(([0, n], start, end, tstart)).clip(0, n))
    # segments [a, b) of layers between the cuts: every source meets all of one or none;
    # their masks are made a chunk of segments at a time (segments x obstacles booleans)
    bounds = cuts.tolist()
    chunk = max(1, _CHUNK_CELLS // max(1, len(sized) + sum(len(m) for m in full.values())))
    groups: dict[bytes, LayerGroup] = {}
    for c0 in range(0, len(bounds) - 1, chunk):
        a = cuts[c0 : min(c0 + chunk, len(bounds) - 1)]
        seg_keep = _masks_of(sized, full, (start[None, :] <= a[:, None]) & (a[:, None] < end[None, :]))
        seg_travel = _masks_of(sized, full, (tstart[None, :] <= a[:, None]) & (a[:, None] < end[None, :]))
        for j in range(a.size):
            first, stop = bounds[c0 + j], bounds[c0 + j + 1]
            keep = {kind: m[j] for kind, m in seg_keep.items()}
            tkeep = {kind: m[j] for kind, m in seg_travel.items()}
            key = b"".join(np.packbits(m).tobytes() for m in (*keep.values(), *tkeep.values()))
            group = groups.get(key)
            if group is None:
                copies = ({k: m.copy() for k, m in keep.items()}, {k: m.copy() for k, m in tkeep.items()})
                groups[key] = LayerGroup(list(range(first, stop)), *copies)
            else:
                group.layers.extend(range(first, stop))
    return sorted(groups.values(), key=lambda g: g.layers[0])


#: Most cells (segments x (sources + obstacles)) :func:`layer_groups` holds at once.
_CHUNK_CELLS = 1 << 22


def _masks_of(
    sized: list[tuple[Any, int]], full: dict[str, np.ndarray], meets: np.ndarray
) -> dict[str, np.ndarray]:
    """Per list, a (segments, obstacles) array: True where no source of the obstacle
    misses the segment (``meets[j, i]`` False: source ``i`` of ``sized`` misses segment ``j``)."""
    import numpy as np

    out: dict[str, np.ndarray] = {}
    for kind, mask in full.items():
        idx = [i for i, (src, _) in enumerate(sized) if src.kind == kind]
        if not idx:
            out[kind] = np.broadcast_to(mask, (meets.shape[0], mask.size)).copy()
            continue
        first = np.array([sized[i][0].first for i in idx], np.int64)
        stop = first + np.array([sized[i][0].count for i in idx], np.int64)
        miss = (~meets[:, idx]).astype(np.int32).T  # (sources of the list, segments)
        # how many missing sources cover each obstacle: +1 at a source's first, -1 past it
        diff = np.zeros((mask.size + 1, meets.shape[0]), np.int32)
        np.add.at(diff, first, miss)
        np.add.at(diff, stop, -miss)
        out[kind] = np.ascontiguousarray((np.cumsum(diff[:-1], axis=0) == 0).T)
    return out


def core_inputs(
    scene: Scene, keep: dict[str, Sequence[bool]] | None = None
) -> tuple[list[Any], list[Any], tuple[list[Any], list[Any], list[Any]]]:
    """What the core plans among: the circles, the polygons and the site obstacles
    ``(regions, polylines, rasters)`` that meet the band of heights (or those ``keep``
    says, per list a boolean mask as :func:`kept` and :func:`layer_groups` give, an array
    or a list), as the core's binding reads them (the core lowers the site obstacles
    itself)."""
    obs = scene.obstacles
    keep = _kept_in(scene, scene.height_band()) if keep is None else keep
    circles = list(itertools.compress(obs.circles, keep["circles"]))
    polygons = list(itertools.compress(obs.polygons, keep["polygons"]))
    regions = [(r.outer, r.holes) for r in itertools.compress(obs.regions, keep["regions"])]
    polylines = [
        (p.points, p.width, p.bulges, p.closed) for p in itertools.compress(obs.polylines, keep["polylines"])
    ]
    rasters = [
        (r.origin[0], r.origin[1], r.resolution, r.yaw, r.rows, r.cols, r.packed())
        for r in itertools.compress(obs.rasters, keep["rasters"])
    ]
    return circles, polygons, (regions, polylines, rasters)


def core_ids(scene: Scene, keep: dict[str, Sequence[bool]] | None = None) -> list[int] | None:
    """The scene id (``beadpath scene info``'s numbering: circles, polygons, regions,
    polylines, rasters) of each obstacle :func:`core_inputs` gives the core (with the same
    ``keep``), in the core's numbering of them; ``None`` when the two agree (no obstacle
    left out)."""
    keep = _kept_in(scene, scene.height_band()) if keep is None else keep
    if all(all(m) for m in keep.values()):
        return None
    ids: list[int] = []
    offset = 0
    for kind in KIND_CODES:
        mask = keep[kind]
        ids.extend(offset + i for i, k in enumerate(mask) if k)
        offset += len(mask)
    return ids


def lower(scene: Scene, keep: dict[str, np.ndarray] | None = None) -> Primitives:
    """The planners' circles and polygons of ``scene`` (see the module doc): of the
    obstacles that meet its band of heights, or of those ``keep`` says (per list a boolean
    mask, as :func:`kept` and :func:`layer_groups` give)."""
    import numpy as np

    obs = scene.obstacles
    keep = kept(scene) if keep is None else keep
    circles: list[list[float]] = []
    c_owner: list[tuple[int, int]] = []
    polys: list[np.ndarray] = []
    p_owner: list[tuple[int, int]] = []
    for i in np.flatnonzero(keep["circles"]):
        circles.append(list(obs.circles[i]))
        c_owner.append((0, int(i)))
    for i in np.flatnonzero(keep["polygons"]):
        polys.append(np.asarray(obs.polygons[i], np.float64).reshape(-1, 2))
        p_owner.append((1, int(i)))
    for i in np.flatnonzero(keep["regions"]):
        pieces = _region_pieces(obs.regions[i])
        polys.extend(pieces)
        p_owner.extend([(2, int(i))] * len(pieces))
    for i in np.flatnonzero(keep["polylines"]):
        discs, pieces = _polyline_parts(obs.polylines[i])
        circles.extend(discs)
        c_owner.extend([(3, int(i))] * len(discs))
        polys.extend(pieces)
        p_owner.extend([(3, int(i))] * len(pieces))
    for i in np.flatnonzero(keep["rasters"]):
        pieces = _raster_parts(obs.rasters[i])
        polys.extend(pieces)
        p_owner.extend([(4, int(i))] * len(pieces))
    return Primitives(
        np.asarray(circles, np.float64).reshape(-1, 3),
        polys,
        np.asarray(c_owner, np.int64).reshape(-1, 2),
        np.asarray(p_owner, np.int64).reshape(-1, 2),
    )
