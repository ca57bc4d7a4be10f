"""A scene's obstacles in the verifier's own arrays, and the nearest obstacle to each move.

Obstacles are numbered as the scene lists them: circles first (``circle i``), then
polygons (``polygon j``, index ``len(circles) + j``). Distances are to the obstacle
*regions* (a disc, radius 0 = a point; a simple polygon with its interior) and are exact
(:mod:`beadpath.verify.distance`):

- to a circle: ``max(0, d(shape, centre) - radius)``, the disc being the centre's
  ``radius``-neighbourhood;
- to a polygon: 0 when the shape's first point lies inside (even-odd rule); otherwise the
  least distance to its edges, which is 0 exactly when the shape meets or crosses one
  (so a shape that enters, crosses or lies inside the polygon is at 0).

To keep site-scale programs fast, :meth:`ObstacleSet.nearest` only measures the pairs
whose bounding boxes come within ``reach`` of each other, found through a uniform grid
of cells (:func:`box_pairs`); every obstacle within ``reach`` of a shape is among them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from beadpath.errors import InvalidInputError, ResourceLimitError
from beadpath.verify.distance import point_in_polygon_parity
from beadpath.verify.shapes import Shapes

__all__ = ["MAX_BOX_CELLS", "MAX_GRID", "Nearest", "ObstacleSet", "box_pairs"]

#: Most grid cells per side used to pair boxes.
MAX_GRID = 256
#: A box covering more cells than this is tested against every box instead.
MAX_BOX_CELLS = 256
#: Most candidate pairs :func:`box_pairs` lists (about 1 GB of index arrays): a program
#: whose moves lie on one another by the thousand (a block of lines repeated) would ask
#: for the square of their count.
MAX_PAIRS = 20_000_000
#: Most pairs of moves the layer checks (crossing, wet-bead) examine one by one in Python
#: (about 20 s): past it, moves lie on one another by the thousand.
MAX_CLOSE_PAIRS = 1_000_000


def _ranges(starts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """The concatenation of ``arange(s, s + n)`` for every ``(s, n)`` of the arguments."""
    total = int(counts.sum())
    offsets = np.cumsum(counts) - counts
    return np.repeat(starts - offsets, counts) + np.arange(total)


def _span(boxes: np.ndarray, origin: np.ndarray, cell: float, side: int) -> tuple[np.ndarray, ...]:
    """The first cell ``(ix, iy)`` and the number of columns and rows of cells each box
    covers, clamped to the grid (which keeps overlapping boxes on a shared cell)."""
    lo = np.clip(np.floor((boxes[:, :2] - origin) / cell), 0, side - 1).astype(np.int64)
    hi = np.clip(np.floor((boxes[:, 2:] - origin) / cell), 0, side - 1).astype(np.int64)
    return lo[:, 0], lo[:, 1], hi[:, 0] - lo[:, 0] + 1, hi[:, 1] - lo[:, 1] + 1


def _cells(span: tuple[np.ndarray, ...], side: int) -> tuple[np.ndarray, np.ndarray]:
    """``(item, cell number)`` for every cell of every box's span."""
    ix, iy, cols, rows = span
    counts = cols * rows
    local = _ranges(np.zeros(len(ix), np.int64), counts)
    width = np.repeat(cols, counts)
    x = np.repeat(ix, counts) + local % width
    y = np.repeat(iy, counts) + local // width
    return np.repeat(np.arange(len(ix)), counts), y * side + x


def _near(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Where the boxes ``a`` and ``b`` (broadcast row against row) overlap, edges included."""
    return (
        (a[..., 0] <= b[..., 2])
        & (b[..., 0] <= a[..., 2])
        & (a[..., 1] <= b[..., 3])
        & (b[..., 1] <= a[..., 3])
    )


def _median(values: np.ndarray) -> float:
    """``np.median`` of a non-empty 1-D array, the same bits, without importing
    ``numpy.ma`` (which ``np.median`` does, for its check of NaN)."""
    s = np.sort(values)
    n = len(s)
    if math.isnan(s[-1]):  # NaN sorts last; numpy's median is then NaN
        return math.nan
    return float(s[n // 2]) if n % 2 else float((s[n // 2 - 1] + s[n // 2]) / 2)


def box_pairs(a: np.ndarray, b: np.ndarray, reach: float) -> tuple[np.ndarray, np.ndarray]:
    """All ``(i, j)``, sorted, where box ``a[i]`` comes within ``reach`` of box ``b[j]``
    (per axis; boxes are ``xmin, ymin, xmax, ymax`` rows).

    ``b``'s boxes, grown by ``reach``, are listed in the cells of a uniform grid (about one
    box per cell, at most :data:`MAX_GRID` cells a side); each of ``a``'s boxes looks up
    the cells it covers, or, when it covers more than :data:`MAX_BOX_CELLS` (a long
    travel move), is tested against every box. The pairs found are de-duplicated and
    tested exactly. More than :data:`MAX_PAIRS` candidates is a
    :class:`~beadpath.errors.ResourceLimitError`, before they are listed.
    """
    if len(a) == 0 or len(b) == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    grown = b + np.array([-reach, -reach, reach, reach])
    origin = np.minimum(a[:, :2].min(0), grown[:, :2].min(0))
    extent = float(max((np.maximum(a[:, 2:].max(0), grown[:, 2:].max(0)) - origin).max(), 1e-9))
    typical = _median(np.maximum(grown[:, 2] - grown[:, 0], grown[:, 3] - grown[:, 1]))
    cell = max(typical, extent / math.sqrt(len(b)), extent / MAX_GRID)
    side = min(MAX_GRID, int(extent / cell) + 1)
    span, b_span = _span(a, origin, cell, side), _span(grown, origin, cell, side)
    small = span[2] * span[3] <= MAX_BOX_CELLS
    a_item, a_cell = _cells(tuple(x[small] for x in span), side)
    a_item = np.nonzero(small)[0][a_item]
    b_item, b_cell = _cells(b_span, side)
    order = np.argsort(b_cell, kind="stable")
    b_cell, b_item = b_cell[order], b_item[order]
    first = np.searchsorted(b_cell, a_cell, "left")
    counts = np.searchsorted(b_cell, a_cell, "right") - first
    within_budget(int(counts.sum()))
    i, j, at = np.repeat(a_item, counts), b_item[_ranges(first, counts)], np.repeat(a_cell, counts)
    # a pair shares a block of cells: keep it once, in the block's lowest cell
    once = at == np.maximum(span[1][i], b_span[1][j]) * side + np.maximum(span[0][i], b_span[0][j])
    pairs = [i[once] * len(b) + j[once]]
    listed = len(pairs[0])
    for k in np.nonzero(~small)[0].tolist():
        pairs.append(k * len(b) + np.nonzero(_near(a[k], grown))[0])
        listed += len(pairs[-1])
        within_budget(listed)
    pair = np.sort(np.concatenate(pairs))
    i, j = pair // len(b), pair % len(b)
    near = _near(a[i], grown[j])
    return i[near], j[near]


def within_budget(pairs: int, limit: int = MAX_PAIRS, what: str = "pairs of boxes within reach") -> None:
    """:class:`~beadpath.errors.ResourceLimitError` naming ``moves`` when ``pairs`` (of
    ``what``) is more than ``limit``: the work a program's piled-up moves would ask for."""
    if pairs > limit:
        raise ResourceLimitError.of(
            "moves",
            f"{pairs:,} {what}",
            f"more than verify compares ({limit:,}): moves lie on one another by the thousand "
            "(a block of lines repeated?)",
        )


def _bad(field: str, value: str, reason: str) -> InvalidInputError:
    return InvalidInputError(f"invalid {field} = {value}: {reason}")


def _array(value, field: str, width: int) -> np.ndarray:
    """``value`` as a finite float array of ``width`` columns, or an error naming ``field``."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise _bad(field, repr(value)[:80], "must be numbers") from None
    if arr.size == 0:
        return arr.reshape(0, width)
    if arr.ndim != 2 or arr.shape[1] != width:
        raise _bad(field, f"shape {arr.shape}", f"must be rows of {width} numbers")
    if not np.isfinite(arr).all():
        row = int(np.flatnonzero(~np.isfinite(arr).all(axis=1))[0])
        raise _bad(f"{field}[{row}]", repr(arr[row].tolist()), "must be finite")
    return arr


@dataclass(frozen=True)
class Nearest:
    """Per shape: ``distance`` to the nearest obstacle (``inf`` when none was within the
    reach asked) and its ``index`` (-1 then); ties go to the lower index."""

    distance: np.ndarray
    index: np.ndarray


class ObstacleSet:
    """Circles ``(n, 3)`` (x, y, radius >= 0) and simple polygons (each ``(k, 2)``, k >= 3),
    with every polygon edge in flat arrays and one bounding box per obstacle."""

    def __init__(self, circles: np.ndarray, polygons: Sequence[np.ndarray]) -> None:
        self.circles = _array(circles, "obstacles.circles", 3)
        self.polygons = [_array(p, f"obstacles.polygons[{j}]", 2) for j, p in enumerate(polygons)]
        for j, p in enumerate(self.polygons):
            if len(p) < 3:
                raise _bad(f"obstacles.polygons[{j}]", f"{len(p)} vertices", "a polygon needs >= 3")
        negative = np.flatnonzero(self.circles[:, 2] < 0)
        if len(negative):
            i = int(negative[0])
            raise _bad(f"obstacles.circles[{i}][2]", f"{self.circles[i, 2]:g}", "a radius must be >= 0")
        self.edge_count = np.array([len(p) for p in self.polygons], dtype=np.int64)
        self.edge_start = np.cumsum(self.edge_count) - self.edge_count
        corners = np.concatenate(self.polygons) if self.polygons else np.zeros((0, 2))
        following = np.arange(1, len(corners) + 1)
        following[self.edge_start + self.edge_count - 1] = self.edge_start  # each ring closes
        #: every polygon edge as ``ax, ay, bx, by``, polygon after polygon
        self.edges = np.column_stack([corners, corners[following]])
        x, y, r = self.circles.T
        boxes = [np.column_stack([x - r, y - r, x + r, y + r])]
        if self.polygons:
            lo = np.minimum.reduceat(corners, self.edge_start)
            boxes.append(np.column_stack([lo, np.maximum.reduceat(corners, self.edge_start)]))
        #: one bounding box per obstacle, ``xmin, ymin, xmax, ymax``
        self.boxes = np.concatenate(boxes)

    #: For a site scene: ``(primitive kind, index) -> what the user wrote`` (see :meth:`name`).
    owners: Callable[[str, int], str] | None = None

    @classmethod
    def from_scene(cls, scene) -> ObstacleSet:
        """The obstacles of a :class:`~beadpath.scene.Scene`: its circles and polygons, or,
        for a site, the circles and polygons its regions, polylines and rasters become
        (:mod:`beadpath.primitives`: each the obstacle exactly, or around it), named after
        the obstacle they come from."""
        if scene.is_plain():
            return cls(scene.circles_array(), scene.polygons_arrays())
        prims = scene.primitives()
        out = cls(prims.circles, prims.polygons)

        def owner(kind: str, index: int) -> str:
            lst, i = prims.owner(kind, index)
            src = scene.obstacles.source_of(lst, i)
            return f"obstacles.{lst}[{i}]" + (f" ({src.label()})" if src is not None else "")

        out.owners = owner
        return out

    def __len__(self) -> int:
        """The number of obstacles."""
        return len(self.boxes)

    def name(self, index: int) -> str:
        """How reports name obstacle ``index``: ``circle i (x, y, r R)`` or ``polygon j``."""
        if index < len(self.circles):
            x, y, r = self.circles[index].tolist()
            head = f"circle {index} ({x:g}, {y:g}, r {r:g})"
            return head if self.owners is None else f"{head} of {self.owners('circles', index)}"
        j = index - len(self.circles)
        return f"polygon {j}" if self.owners is None else f"polygon {j} of {self.owners('polygons', j)}"

    def pair_distances(self, shapes: Shapes, si: np.ndarray, oi: np.ndarray) -> np.ndarray:
        """Exact distance from shape ``si[k]`` to the region of obstacle ``oi[k]``, for every k."""
        si, oi = np.asarray(si, np.int64), np.asarray(oi, np.int64)
        out = np.empty(len(si))
        circle = oi < len(self.circles)
        if circle.any():
            s, (x, y, r) = si[circle], self.circles[oi[circle]].T
            out[circle] = np.maximum(shapes.point_distance(s, x, y) - r, 0.0)
        poly = ~circle
        if poly.any():
            out[poly] = self._polygon_distances(shapes, si[poly], oi[poly] - len(self.circles))
        return out

    def _polygon_distances(self, shapes: Shapes, si: np.ndarray, pi: np.ndarray) -> np.ndarray:
        counts = self.edge_count[pi]
        edge = _ranges(self.edge_start[pi], counts)
        s = np.repeat(si, counts)
        ax, ay, bx, by = self.edges[edge].T
        d = np.minimum.reduceat(shapes.segment_distance(s, ax, ay, bx, by), np.cumsum(counts) - counts)
        parity = point_in_polygon_parity(shapes.x0[s], shapes.y0[s], ax, ay, bx, by)
        inside = np.add.reduceat(parity, np.cumsum(counts) - counts) % 2 == 1
        return np.where(inside, 0.0, d)

    def nearest(self, shapes: Shapes, reach: float = math.inf) -> Nearest:
        """The nearest obstacle to every shape among those within ``reach`` (mm; every
        obstacle when infinite) and its exact distance."""
        n = len(shapes)
        if math.isinf(reach):
            si, oi = np.repeat(np.arange(n), len(self)), np.tile(np.arange(len(self)), n)
        else:
            si, oi = box_pairs(shapes.boxes(), self.boxes, reach)
        dist, index = np.full(n, math.inf), np.full(n, -1, dtype=np.int64)
        if len(si):
            d = self.pair_distances(shapes, si, oi)
            # the pairs come sorted by shape, then obstacle: per shape, the least distance
            # and the first (lowest) obstacle at it
            starts = np.flatnonzero(np.r_[True, si[1:] != si[:-1]])
            least = np.minimum.reduceat(d, starts)
            group = np.repeat(np.arange(len(starts)), np.diff(np.r_[starts, len(si)]))
            hit = np.flatnonzero(d == least[group])
            first = hit[np.r_[True, group[hit][1:] != group[hit][:-1]]]
            dist[si[starts]], index[si[starts]] = least, oi[first]
        return Nearest(dist, index)
