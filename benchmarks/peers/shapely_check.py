"""An independent check of a peer's paths: shapely's distance from each path to every
original obstacle (circles as points with a radius), not beadpath's environment and not
the stand-in polygons the peer planned around."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def check_paths(
    circles: np.ndarray, clearance: float, paths: list[np.ndarray | None], tolerance: float
) -> dict[str, Any]:
    """``{"min_clearance", "keeps_clearance", "tolerance"}`` over the legs that have a path:
    the least shapely distance from a path to an obstacle (distance to the centre minus the
    radius), and whether it is at least ``clearance - tolerance``. ``None`` values when no
    leg has a path; an empty scene counts as clear."""
    import shapely

    c = np.asarray(circles, dtype=np.float64).reshape(-1, 3)
    centres = shapely.points(c[:, 0], c[:, 1]) if len(c) else None
    best = math.inf
    any_path = False
    for p in paths:
        if p is None or len(p) == 0:
            continue
        any_path = True
        pts = np.asarray(p, dtype=np.float64).reshape(-1, 2)
        line = shapely.LineString(pts) if len(pts) > 1 else shapely.Point(pts[0])
        if centres is not None:
            d = shapely.distance(line, centres) - c[:, 2]
            best = min(best, float(d.min()))
    if not any_path:
        return {"min_clearance": None, "keeps_clearance": None, "tolerance": tolerance}
    return {
        "min_clearance": best,
        "keeps_clearance": bool(best >= clearance - tolerance),
        "tolerance": tolerance,
    }
