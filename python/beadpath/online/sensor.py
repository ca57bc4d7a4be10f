"""When the sensor on the head first sees each hidden obstacle along a path.

A hidden obstacle is seen at the first point of the path where some point of it lies
within the sensor's range of the nozzle and, for a field of view under 360 degrees,
within half of it of the heading (the direction to the obstacle's nearest point). All
round, the core finds that point exactly (``crates/beadpath-core/src/sensing.rs``). A
narrower view is sampled at most :data:`STEP` mm apart (and at most a tenth of the
range) and the first sample that sees is refined to :data:`REFINE` mm: a path that
grazes the view between two samples by less than ``step² / (8 range)`` (under 1e-3 mm
at the defaults) is not seen there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import shapely

from beadpath import _core
from beadpath.online.events import Sensor
from beadpath.online.pieces import Piece, pack, sample
from beadpath.toolpath import Arc

__all__ = ["REFINE", "STEP", "first_seen"]

#: The longest step between two points where the sensor looks (mm).
STEP = 1.0

#: The precision of the length at which an obstacle is first seen (mm).
REFINE = 1e-6


def _distances(shape: tuple[str, Any], xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distance from each point to the obstacle (0 inside) and the direction (radians)
    to its nearest point."""
    kind, geom = shape
    if kind == "circle":
        cx, cy, r = geom
        dx, dy = cx - xy[:, 0], cy - xy[:, 1]
        d = np.hypot(dx, dy)
        return np.maximum(d - r, 0.0), np.arctan2(dy, dx)
    pts = shapely.points(xy)
    d = shapely.distance(pts, geom)
    lines = shapely.shortest_line(pts, geom)
    coords = shapely.get_coordinates(lines).reshape(-1, 2, 2)
    v = coords[:, 1] - coords[:, 0]
    return np.asarray(d, dtype=np.float64), np.arctan2(v[:, 1], v[:, 0])


def _sees(sensor: Sensor, d: np.ndarray, direction: np.ndarray, heading: np.ndarray) -> np.ndarray:
    ok = d <= sensor.range
    if sensor.fov < 360.0:
        diff = np.abs((direction - heading + math.pi) % (2 * math.pi) - math.pi)
        ok &= (diff <= math.radians(sensor.fov) / 2) | (d == 0.0)
    return ok


def first_seen(
    pieces: Sequence[Piece],
    hidden: Sequence[tuple[int, str, Any]],
    sensor: Sensor,
) -> dict[int, float]:
    """For each hidden obstacle ``(id, kind, shape)`` (a circle ``(x, y, r)`` or a
    polygon's points) seen along ``pieces``, the length from their start where it is
    first seen; the others are left out. All round (``fov`` 360) the core answers
    exactly (:func:`beadpath._core.first_within`); a narrower view is sampled."""
    if not pieces or not hidden:
        return {}
    if sensor.fov >= 360.0:
        circles = [tuple(shape) for _, kind, shape in hidden if kind == "circle"]
        polygons = [np.asarray(shape, dtype=np.float64) for _, kind, shape in hidden if kind == "polygon"]
        ids = [i for i, kind, _ in hidden if kind == "circle"] + [
            i for i, kind, _ in hidden if kind == "polygon"
        ]
        found = _core.first_within(pack([e for e, _ in pieces]), circles, polygons, sensor.range)
        return {i: s for i, s in zip(ids, found, strict=True) if s is not None}
    step = min(STEP, sensor.range / 10)
    xy, heads, ss = sample(pieces, step)
    lo, hi = xy.min(axis=0) - sensor.range, xy.max(axis=0) + sensor.range
    along = _Along(pieces)
    out: dict[int, float] = {}
    for oid, kind, raw in hidden:
        shape = (kind, tuple(raw) if kind == "circle" else shapely.Polygon(raw))
        bx0, by0, bx1, by1 = _bounds(shape)
        if bx1 < lo[0] or by1 < lo[1] or bx0 > hi[0] or by0 > hi[1]:
            continue
        d, direction = _distances(shape, xy)
        seen = _sees(sensor, d, direction, heads)
        if not seen.any():
            continue
        k = int(np.argmax(seen))
        if k == 0:
            out[oid] = 0.0
            continue
        out[oid] = _refine(along, float(ss[k - 1]), float(ss[k]), shape, sensor)
    return out


def _bounds(shape: tuple[str, Any]) -> tuple[float, float, float, float]:
    kind, geom = shape
    if kind == "circle":
        x, y, r = geom
        return x - r, y - r, x + r, y + r
    b = geom.bounds
    return b[0], b[1], b[2], b[3]


class _Along:
    """Points and headings at lengths along the pieces, many at once."""

    def __init__(self, pieces: Sequence[Piece]) -> None:
        n = len(pieces)
        self.kind = np.zeros(n, dtype=bool)  # True: an arc
        self.p = np.zeros((n, 5))  # line: x0 y0 x1 y1 -; arc: cx cy r start sweep
        lengths = np.zeros(n)
        for k, (e, _) in enumerate(pieces):
            lengths[k] = e.length
            if isinstance(e, Arc):
                self.kind[k] = True
                self.p[k] = (e.cx, e.cy, e.r, e.start, e.sweep)
            else:
                self.p[k] = (e.start[0], e.start[1], e.end[0], e.end[1], 0.0)
        self.ends = np.cumsum(lengths)
        self.before = self.ends - lengths
        self.lengths = lengths

    def at(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        i = np.minimum(np.searchsorted(self.ends, s), len(self.ends) - 1)
        ln = self.lengths[i]
        t = np.clip(np.divide(s - self.before[i], ln, out=np.zeros_like(s), where=ln > 0), 0.0, 1.0)
        p = self.p[i]
        arc = self.kind[i]
        ang = p[:, 3] + t * p[:, 4]
        xy = np.where(
            arc[:, None],
            np.column_stack((p[:, 0] + p[:, 2] * np.cos(ang), p[:, 1] + p[:, 2] * np.sin(ang))),
            np.column_stack((p[:, 0] + t * (p[:, 2] - p[:, 0]), p[:, 1] + t * (p[:, 3] - p[:, 1]))),
        )
        h = np.where(
            arc,
            ang + np.where(p[:, 4] > 0, math.pi / 2, -math.pi / 2),
            np.arctan2(p[:, 3] - p[:, 1], p[:, 2] - p[:, 0]),
        )
        return xy, h


#: Points per round of the refinement (each round divides the interval by this).
_ROUND = 1024


def _refine(along: _Along, a: float, b: float, shape: tuple[str, Any], sensor: Sensor) -> float:
    """The first length in ``(a, b]`` where the sensor sees (it does at ``b``, not at ``a``)."""
    while b - a > REFINE:
        s = np.linspace(a, b, _ROUND + 1)
        xy, h = along.at(s)
        d, direction = _distances(shape, xy)
        seen = _sees(sensor, d, direction, h)
        seen[-1] = True
        k = max(int(np.argmax(seen)), 1)
        a, b = float(s[k - 1]), float(s[k])
    return b
