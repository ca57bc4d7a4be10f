"""Shortest paths on a raw occupancy grid (the core's 8-connected A* and Dijkstra): one
query (:func:`grid_path`) or a grid kept for many (:class:`GridMap`).

Imported on first use (``beadpath.grid_path``, ``beadpath.api.GridMap``, ...), so that a
plan's start-up does not build these classes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from beadpath import _core
from beadpath.api import _name, _number
from beadpath.errors import InvalidInputError, ResourceLimitError
from beadpath.scalars import is_whole

if TYPE_CHECKING:
    import numpy as np

__all__ = ["MAX_GRID_CELLS", "GridMap", "GridPathResult", "grid_path"]


@dataclass
class GridPathResult:
    """A path on an occupancy grid: ``status`` (``exact``/``infeasible``), ``cells`` (k, 2)
    int64 (row, col) from start to goal (``None`` without a path), ``cost`` (straight 1,
    diagonal sqrt 2; infinity without a path), ``expansions`` and ``reason``."""

    status: str
    cells: np.ndarray | None
    cost: float
    expansions: int
    reason: str


def grid_path(
    occupancy: np.ndarray,
    start: tuple[int, int],
    goal: tuple[int, int],
    planner: str = "astar",
) -> GridPathResult:
    """Shortest 8-connected path on a bool grid (True = blocked), no corner cutting.

    ``start`` and ``goal`` are ``(row, col)``; ``planner`` is ``astar`` or ``dijkstra``.

    >>> import numpy as np
    >>> grid_path(np.zeros((3, 3), bool), (0, 0), (2, 2)).cost
    2.8284271247461903
    """
    occ = _occupancy(occupancy)
    raw = _core.grid_path(occ, _cell("start", start), _cell("goal", goal), _name("planner", planner))
    return _grid_result(raw)


class GridMap:
    """An occupancy grid (bool, True = blocked) kept for many queries: the grid is read
    once, and each :meth:`path` costs what its search visits, not the grid size.

    >>> import numpy as np
    >>> m = GridMap(np.zeros((100, 100), bool))
    >>> m.path((0, 0), (99, 99)).status, m.shape
    ('exact', (100, 100))
    """

    def __init__(self, occupancy: np.ndarray, landmarks: int = 0) -> None:
        """Read ``occupancy`` (2-D, True = blocked); :class:`InvalidInputError` naming it
        when it is not such an array, :class:`ResourceLimitError` past
        :data:`MAX_GRID_CELLS` cells. ``landmarks`` (0 to 16) keeps that many landmark
        distance fields for A* (``docs/planners.md``): that many full searches of the grid
        now, 4 bytes per cell each, the same costs with fewer expansions later."""
        k = _number("landmarks", landmarks, lenient=False)
        if k is None or not (0 <= k <= 16) or k != int(k):
            raise InvalidInputError.of("landmarks", repr(landmarks), "must be a whole number from 0 to 16")
        self._map = _core.GridMap(_occupancy(occupancy), int(k))

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        return tuple(self._map.shape)

    def path(self, start: tuple[int, int], goal: tuple[int, int], planner: str = "astar") -> GridPathResult:
        """As :func:`grid_path` on this grid."""
        raw = self._map.path(_cell("start", start), _cell("goal", goal), _name("planner", planner))
        return _grid_result(raw)


#: Most cells of an occupancy grid (:func:`grid_path`, :class:`GridMap`): the core
#: keeps about 26 bytes per cell, so this is the 4 GiB limit of :func:`plan`'s grids.
MAX_GRID_CELLS = 4 * 1024**3 // 26


def _occupancy(occupancy: Any) -> np.ndarray:
    """``occupancy`` as a C-contiguous bool array, its shape, size and dtype checked
    before anything is copied: bool, or integers / floats that are all 0 or 1."""
    import numpy as np

    if not isinstance(occupancy, np.ndarray):
        try:
            occupancy = np.asarray(occupancy)
        except (TypeError, ValueError) as exc:
            raise InvalidInputError.of(
                "occupancy", type(occupancy).__name__, f"not an array: {exc}"
            ) from None
    shape = occupancy.shape
    if occupancy.ndim != 2 or 0 in shape:
        raise InvalidInputError.of(
            "occupancy", f"array of shape {shape}", "must be a non-empty 2-D array (rows, cols)"
        )
    cells = shape[0] * shape[1]
    if cells > MAX_GRID_CELLS:
        raise ResourceLimitError.of(
            "occupancy",
            f"a {shape[0]} x {shape[1]} grid",
            f"{cells:,} cells, over the limit of {MAX_GRID_CELLS:,} (about 4 GiB): use a coarser grid",
        )
    kind = occupancy.dtype.kind
    if kind not in "biuf":
        raise InvalidInputError.of(
            "occupancy", f"array of dtype {occupancy.dtype}", "must be bool (True = blocked)"
        )
    if kind != "b" and not np.all((occupancy == 0) | (occupancy == 1)):
        raise InvalidInputError.of(
            "occupancy", f"array of dtype {occupancy.dtype}", "must be bool, or numbers that are all 0 or 1"
        )
    return np.ascontiguousarray(occupancy, dtype=np.bool_)


def _cell(field: str, c: Any) -> tuple[int, int]:
    """``c`` as a ``(row, col)`` pair of whole numbers (not bools, not floats)."""
    try:
        pair = tuple(c)
    except TypeError:
        pair = ()
    if len(pair) != 2 or not all(_whole(v) for v in pair):
        raise InvalidInputError.of(field, repr(c), "must be (row, col), two whole numbers")
    return (int(pair[0]), int(pair[1]))


def _whole(v: Any) -> bool:
    # a negative cell is the core's to name ("outside the grid"), as any cell outside
    return is_whole(v) and -(2**63) <= v < 2**63


def _grid_result(raw: dict[str, Any]) -> GridPathResult:
    import numpy as np

    cells = raw["cells"]
    return GridPathResult(
        status=raw["status"],
        cells=None if cells is None else np.asarray(cells, dtype=np.int64).reshape(-1, 2),
        cost=float(raw["cost"]),
        expansions=int(raw["expansions"]),
        reason=raw["reason"],
    )
