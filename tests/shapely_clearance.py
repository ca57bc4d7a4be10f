"""An independent check of a plan on an imported site: shapely distances from the toolpath
to the ORIGINAL geometry (the shapes a test wrote its file with, not the imported parts).

A line is checked exactly (a shapely LineString); an arc by its chord polyline, less the
chords' sagitta (the arc lies within it of the chords), so the bound never overstates.
"""

from __future__ import annotations

import math

import numpy as np
from beadpath.toolpath import Arc, Line
from shapely import affinity
from shapely.geometry import LineString

#: The most an arc lies from its chords in the check (mm).
SLACK = 1e-7


def least_clearance(res, scene, originals) -> float:
    """The least distance from ``res``'s toolpath to ``originals`` (``[(shapely geometry,
    grow)]`` in the file's coordinates; ``grow`` added around it, e.g. a circle's radius
    around its centre, a thick line's half width around its centre line)."""
    dx, dy = scene.meta["import"]["offset"]
    moved = [(affinity.translate(g, dx, dy), grow) for g, grow in originals]
    least = math.inf
    for el in res.toolpath.geometry():
        if isinstance(el, Line):
            piece, slack = LineString([el.start, el.end]), 0.0
        else:
            assert isinstance(el, Arc)
            # chords of sagitta r (1 - cos(step / 2)) <= SLACK: step = sqrt(8 SLACK / r)
            n = min(200_000, max(8, math.ceil(abs(el.sweep) / math.sqrt(8 * SLACK / max(el.r, 1e-9)))))
            t = np.linspace(0.0, 1.0, n + 1)
            a = el.start + t * el.sweep
            piece = LineString(np.column_stack([el.cx + el.r * np.cos(a), el.cy + el.r * np.sin(a)]))
            slack = el.r * (1 - math.cos(abs(el.sweep) / n / 2))
        for g, grow in moved:
            least = min(least, piece.distance(g) - grow - slack)
    pts = res.toolpath.points  # the exported machine points, joined by straight moves
    path = LineString(pts)
    for g, grow in moved:
        least = min(least, path.distance(g) - grow)
    return least
