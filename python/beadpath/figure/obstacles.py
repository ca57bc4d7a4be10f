"""A scene's obstacles as marks (:mod:`beadpath.figure.marks`), drawn as the scene lists
them, as :func:`beadpath.plot.draw_obstacles` draws them with matplotlib:

- circles as discs with a darker outline, points (radius 0) as dots;
- polygons and regions (their holes left open) filled, outlined;
- thick polylines as their band: the centre line (arcs cut into short chords) stroked
  with round caps and joins at the polyline's width (at least a hairline);
- rasters as images placed by their origin, resolution and yaw, reduced by blocks when
  larger than :data:`beadpath.plot.MAX_RASTER_SIDE` (a block with any occupied cell is
  occupied);
- the clearance zones beneath, in one opaque light colour: discs of radius ``r + c``,
  polygons and regions filled and stroked at ``2c`` with round joins (their Minkowski sum
  with the disc of radius ``c``), polylines stroked at ``width + 2c``, rasters dilated.

:func:`obstacle_ids` writes each obstacle's scene id beside it (the ids errors cite).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from beadpath.figure.marks import RGBA, Area, Discs, Drawing, Picture, Stroke

if TYPE_CHECKING:
    from beadpath.figure.layout import Frame
    from beadpath.scene import Polyline, Raster, Scene

__all__ = ["DIM_GREY", "LEFT_OUT", "ZONE", "draw_obstacles", "obstacle_ids", "polyline_points"]

#: Fill of the obstacles the planners see, of those left out by height, of the zones.
DIM_GREY: RGBA = (105 / 255, 105 / 255, 105 / 255, 1.0)
LEFT_OUT: RGBA = (0.82, 0.82, 0.82, 1.0)
ZONE: RGBA = (1.0, 0.86, 0.86, 1.0)
#: Largest angle (rad) of one chord of an arc as drawn.
ARC_STEP = math.pi / 48


def _edge(rgba: RGBA) -> RGBA:
    return (rgba[0] * 0.55, rgba[1] * 0.55, rgba[2] * 0.55, 1.0)


def polyline_points(pl: Polyline) -> np.ndarray:
    """The centre line of ``pl`` as points (mm): arcs cut into chords of at most
    :data:`ARC_STEP`; a closed polyline ends where it starts."""
    from beadpath.primitives import arc_of
    from beadpath.sceneinfo import polyline_segments

    out = [tuple(pl.points[0])]
    for p, q, b in polyline_segments(pl):
        if b != 0.0 and p != q:
            cx, cy, r, start, sweep = arc_of(p, q, b)
            n = max(2, math.ceil(abs(sweep) / ARC_STEP))
            a = start + sweep * np.arange(1, n) / n
            out.extend(zip((cx + r * np.cos(a)).tolist(), (cy + r * np.sin(a)).tolist(), strict=True))
        out.append(tuple(q))
    return np.asarray(out, np.float64)


def _raster_picture(f: Frame, r: Raster, cells: np.ndarray, margin: int, side: float, rgba: RGBA) -> Picture:
    """``cells`` (a raster's grid, row 0 at its origin, ``margin`` cells of padding on
    every side, cells ``side`` mm) as a picture in ``rgba``, placed by the raster's yaw."""
    rows, cols = cells.shape
    img = np.zeros((rows, cols, 4), np.uint8)
    img[cells[::-1]] = np.round(np.asarray(rgba) * 255).astype(np.uint8)
    x0, y0 = r.origin
    c, s = math.cos(r.yaw), math.sin(r.yaw)

    def page(u: float, v: float) -> np.ndarray:  # image (column, row from the top) -> page
        lx, ly = (u - margin) * side, (rows - margin - v) * side
        return f.px([x0 + c * lx - s * ly, y0 + s * lx + c * ly])

    o, pu, pv = page(0, 0), page(1, 0), page(0, 1)
    a, d = pu - o, pv - o
    return Picture(img, (float(a[0]), float(d[0]), float(o[0]), float(a[1]), float(d[1]), float(o[1])))


def _rasters(dr: Drawing, f: Frame, scene: Scene, colours: np.ndarray, kept: np.ndarray, c: float) -> None:
    from beadpath.plot import MAX_RASTER_SIDE, _dilate, _reduce

    for r, rgba, keep in zip(scene.obstacles.rasters, colours, kept, strict=True):
        block = max(1, -(-max(r.rows, r.cols) // MAX_RASTER_SIDE))
        img = _reduce(r.occupied(), block)
        side = r.resolution * block
        if c > 0 and keep:
            fine = max(1, min(math.ceil(4 * side / c), MAX_RASTER_SIDE // max(img.shape)))
            sub = np.repeat(np.repeat(img, fine, axis=0), fine, axis=1) if fine > 1 else img
            grown, margin = _dilate(sub, c / (side / fine))
            dr.layer((1.0, 1.0, 1.0, 1.0), _raster_picture(f, r, grown, margin, side / fine, ZONE))
        dr.layer((1.0, 1.0, 1.0, 1.0), _raster_picture(f, r, img, 0, side, tuple(rgba)))  # type: ignore[arg-type]


def _groups(colours: np.ndarray) -> list[tuple[RGBA, np.ndarray]]:
    """``(rgba, indices)`` of the obstacles of each colour, in order of first use."""
    out: dict[RGBA, list[int]] = {}
    for i, rgba in enumerate(np.asarray(colours, np.float64).reshape(-1, 4).tolist()):
        out.setdefault(tuple(rgba), []).append(i)  # type: ignore[arg-type]
    return [(k, np.asarray(v, np.int64)) for k, v in out.items()]


def draw_obstacles(
    dr: Drawing, f: Frame, scene: Scene, colours: dict[str, np.ndarray], kept: dict[str, np.ndarray], c: float
) -> None:
    """Add every obstacle of ``scene`` to ``dr`` (see the module doc), filled with
    ``colours`` (per list, (n, 4) RGBA), with the clearance zones of ``c`` mm (none when
    0) beneath, around the obstacles ``kept`` (per list) says the planners see."""
    o = scene.obstacles
    s = f.scale
    zone = dr.layer(ZONE)
    circles = np.asarray(o.circles, np.float64).reshape(-1, 3)
    rings = [[np.asarray(p, np.float64)] for p in o.polygons]
    for g in o.regions:
        rings.append([np.asarray(g.outer, np.float64), *(np.asarray(h, np.float64) for h in g.holes)])
    lines = [polyline_points(pl) for pl in o.polylines]
    widths = np.array([pl.width for pl in o.polylines], np.float64)
    if c > 0:
        keep = kept["circles"]
        if keep.any():
            zone.marks.append(Discs(f.px(circles[keep, :2]), (circles[keep, 2] + c) * s))
        keep_shapes = np.concatenate((kept["polygons"], kept["regions"])).astype(bool)
        for shape, k in zip(rings, keep_shapes, strict=True):
            if k:
                px = [f.px(r) for r in shape]
                zone.marks.append(Area(tuple(px)))
                zone.marks.extend(Stroke(r, 2 * c * s, closed=True) for r in px)
        for pts, w, pl, k in zip(lines, widths, o.polylines, kept["polylines"], strict=True):
            if k:
                zone.marks.append(Stroke(f.px(pts), (w + 2 * c) * s, closed=pl.closed))
    if o.rasters:
        _rasters(dr, f, scene, colours["rasters"], kept["rasters"], c)
    pt = f.pt
    solid = circles[:, 2] > 0
    for rgba, idx in _groups(colours["circles"]):
        disc = idx[solid[idx]]
        if len(disc):
            xy, r = f.px(circles[disc, :2]), circles[disc, 2] * s
            dr.layer(_edge(rgba), Discs(xy, r + 0.2 * pt))
            dr.layer(rgba, Discs(xy, np.maximum(r - 0.2 * pt, 0.0)))
        dots = idx[~solid[idx]]
        if len(dots):
            dr.layer(rgba, Discs(f.px(circles[dots, :2]), np.full(len(dots), 1.0 * pt)))
    fill = np.concatenate((colours["polygons"], colours["regions"])).reshape(-1, 4)
    for rgba, idx in _groups(fill):
        px_shapes = [[f.px(r) for r in rings[i]] for i in idx]
        dr.layer(rgba, *(Area(tuple(p)) for p in px_shapes))
        dr.layer(_edge(rgba), *(Stroke(r, 0.5 * pt, closed=True) for p in px_shapes for r in p))
    for rgba, idx in _groups(colours["polylines"]):
        bands = [
            Stroke(f.px(lines[i]), max(widths[i] * s, 0.6 * pt), closed=o.polylines[i].closed) for i in idx
        ]
        dr.layer(rgba, *bands)


def obstacle_ids(dr: Drawing, f: Frame, scene: Scene, keep: Sequence[bool] | None = None) -> int:
    """Write each obstacle's scene id up and right of it (a disc: at 45 degrees on its
    rim; a polygon: at its centre), for the obstacles ``keep`` says (default all) whose
    anchor is in the view, at most :data:`beadpath.plotmarks.MAX_IDS` (beyond, every
    k-th, and the figure says so); return how many were written."""
    from beadpath.plotmarks import MAX_IDS, _anchors

    anchors = _anchors(scene)
    if keep is not None:
        anchors = [a for a, k in zip(anchors, keep, strict=True) if k]
    anchors = [a for a in anchors if f.contains(a[1], a[2])]
    step = max(1, math.ceil(len(anchors) / MAX_IDS))
    grey: RGBA = (0.2, 0.2, 0.2, 1.0)
    pt = f.pt
    n = 0
    for i, (k, x, y, size) in enumerate(anchors):
        if i % step:
            continue
        dd = size / math.sqrt(2)
        px, py = f.px([x + dd, y + dd])
        dr.text(px + 2 * pt, py - 2 * pt, str(k), 7 * pt, grey, box=True)
        n += 1
    if step > 1:
        dr.text(f.box[2] - 3, f.box[3] - 3, f"ids: every {step}th of {len(anchors)} obstacles", 7 * pt, grey,
                align="end", valign="bottom")  # fmt: skip
    return n
