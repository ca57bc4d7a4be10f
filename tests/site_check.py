"""An independent clearance check of a plan on an imported site: shapely against the
geometry the test wrote the file with (not the imported parts)."""

from __future__ import annotations

import math

import numpy as np
import shapely
import shapely.affinity
from beadpath.toolpath import Arc, Line


def _on_arc(theta: np.ndarray, arc: Arc) -> np.ndarray:
    if abs(arc.sweep) >= 2 * math.pi:
        return np.ones_like(theta, dtype=bool)
    d = (theta - arc.start) % (2 * math.pi) if arc.sweep >= 0 else (arc.start - theta) % (2 * math.pi)
    return (d <= abs(arc.sweep) + 1e-12) | (d >= 2 * math.pi - 1e-12)


def _arc_points_distance(arc: Arc, p: np.ndarray) -> np.ndarray:
    """Exact distance from each point of ``p`` to the arc."""
    v = p - np.array(arc.center)
    rho = np.hypot(v[:, 0], v[:, 1])
    ends = np.array([arc.point(0.0), arc.point(1.0)])
    d_end = np.minimum(np.hypot(*(p - ends[0]).T), np.hypot(*(p - ends[1]).T))
    on = _on_arc(np.arctan2(v[:, 1], v[:, 0]), arc)
    return np.where(on, np.minimum(np.abs(rho - arc.r), d_end), d_end)


def _points_segments_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from each point ``p[i]`` to each segment ``a[j] b[j]``: shape (len(p), len(a))."""
    ab = b - a
    ap = p[:, None, :] - a[None, :, :]
    t = np.clip((ap * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-300), 0.0, 1.0)
    q = a[None] + t[..., None] * ab[None]
    return np.hypot(*(p[:, None, :] - q).transpose(2, 0, 1))


def _arc_segments_distance(arc: Arc, a: np.ndarray, b: np.ndarray) -> float:
    """Exact least distance between the arc and the segments ``a[j] b[j]``: the ends of
    either, the arc's point nearest each segment's line, and where they cross (0)."""
    ends = np.array([arc.point(0.0), arc.point(1.0)])
    d = min(_arc_points_distance(arc, a).min(), _arc_points_distance(arc, b).min())
    d = min(d, _points_segments_distance(ends, a, b).min())
    c = np.array(arc.center)
    length = np.hypot(*(b - a).T)
    u = (b - a) / length[:, None]
    along = ((c - a) * u).sum(-1)
    foot = a + along[:, None] * u
    off = c - foot
    dist = np.hypot(off[:, 0], off[:, 1])
    inside = (along >= 0) & (along <= length)
    # the arc point nearest the line, along the normal through the centre
    q = c - arc.r * off / np.maximum(dist, 1e-300)[:, None]
    ok = inside & _on_arc(np.arctan2(q[:, 1] - c[1], q[:, 0] - c[0]), arc)
    if ok.any():
        d = min(d, float(np.abs(dist[ok] - arc.r).min()))
    # where the circle crosses the segment
    half = np.sqrt(np.maximum(arc.r**2 - dist**2, 0.0))
    for sign in (-1.0, 1.0):
        t = along + sign * half
        x = a + t[:, None] * u
        hit = (
            (dist <= arc.r)
            & (t >= 0)
            & (t <= length)
            & _on_arc(np.arctan2(x[:, 1] - c[1], x[:, 0] - c[0]), arc)
        )
        if hit.any():
            return 0.0
    return float(d)


def _edges(geom: shapely.Geometry) -> tuple[np.ndarray, np.ndarray]:
    """The start and end points of every edge of ``geom``'s boundary."""
    starts, ends = [], []
    for ring in shapely.get_parts(shapely.boundary(geom)):
        for part in shapely.get_parts(ring):
            xy = shapely.get_coordinates(part)
            starts.append(xy[:-1])
            ends.append(xy[1:])
    return np.concatenate(starts), np.concatenate(ends)


def min_distance(result, scene, original: shapely.Geometry) -> float:
    """The least distance from the toolpath of ``result`` (in ``scene``'s coordinates) to
    ``original`` (polygons, or a MultiPoint, in the file's coordinates: a scene point minus
    ``meta.import.offset``), exact for lines (shapely) and arcs (analytic)."""
    dx, dy = scene.meta["import"]["offset"]
    shapely.prepare(original)
    points = shapely.get_type_id(original) == 4  # a MultiPoint: a scan's points
    pts = shapely.get_coordinates(original) if points else None
    a, b = (None, None) if points else _edges(original)
    least = math.inf
    for el in result.toolpath.geometry():
        if isinstance(el, Line):
            line = shapely.LineString(
                [(el.start[0] - dx, el.start[1] - dy), (el.end[0] - dx, el.end[1] - dy)]
            )
            least = min(least, shapely.distance(line, original))
            continue
        assert isinstance(el, Arc)
        moved = Arc(el.cx - dx, el.cy - dy, el.r, el.start, el.sweep)
        if pts is not None:
            least = min(least, float(_arc_points_distance(moved, pts).min()))
            continue
        if shapely.contains(original, shapely.Point(moved.point(0.0))):
            return 0.0
        least = min(least, _arc_segments_distance(moved, a, b))
    return least


def cells_geometry(cells: np.ndarray, resolution: float, origin, yaw: float = 0.0) -> shapely.Geometry:
    """The union of the occupied ``cells`` (row 0 at ``origin``), each a square of side
    ``resolution``, rotated by ``yaw`` about ``origin``: built from the test's own numbers."""
    rows, cols = np.nonzero(cells)
    boxes = shapely.box(
        cols * resolution, rows * resolution, (cols + 1) * resolution, (rows + 1) * resolution
    )
    geom = shapely.union_all(boxes)
    c, s = math.cos(yaw), math.sin(yaw)
    return shapely.affinity.affine_transform(geom, [c, -s, s, c, origin[0], origin[1]])
