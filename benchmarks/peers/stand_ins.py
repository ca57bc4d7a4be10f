"""Polygonal stand-ins of circular obstacles for the polygon-only peers (Polyanya,
extremitypathfinder).

Each circle is first inflated by the clearance (as beadpath does: a path keeps the
clearance exactly when it avoids the inflated circle), then replaced by the regular
``sides``-gon *circumscribed* about the inflated circle. The stand-in contains the inflated
circle, so a path that avoids the stand-in keeps the clearance; its length is at least the
exact shortest path's (``beadpath tangent``), by a margin that shrinks as ``sides`` grows.
"""

from __future__ import annotations

import math

import numpy as np

#: The stand-in polygons' numbers of sides.
SIDES = (16, 64)


def circumscribed(circles: np.ndarray, clearance: float, sides: int, pad: float = 0.0) -> np.ndarray:
    """(n, sides, 2) vertices, counter-clockwise, of the regular ``sides``-gons circumscribed
    about the circles ``(x, y, r)`` inflated by ``clearance + pad``; vertex ``i`` at angle
    ``2 pi i / sides`` (the orientation the Polyanya program uses too)."""
    c = np.asarray(circles, dtype=np.float64).reshape(-1, 3)
    corner = (c[:, 2] + clearance + pad) / math.cos(math.pi / sides)
    a = 2.0 * math.pi * np.arange(sides) / sides
    xs = c[:, 0, None] + corner[:, None] * np.cos(a)[None, :]
    ys = c[:, 1, None] + corner[:, None] * np.sin(a)[None, :]
    return np.stack((xs, ys), axis=-1)
