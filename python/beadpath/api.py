"""The Python API: plan a scene, list the planners, search a raw occupancy grid.

Thin over :mod:`beadpath._core`: values are converted and wrapped in typed dataclasses;
planning, geometry and metrics all happen in the core.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from beadpath import _core
from beadpath.errors import InvalidInputError
from beadpath.scene import Scene

__all__ = [
    "TOOLPATH_FORMAT",
    "Elements",
    "GridPathResult",
    "LegResult",
    "ParamInfo",
    "PlanResult",
    "PlannerInfo",
    "Toolpath",
    "grid_path",
    "plan",
    "planners",
]

#: The ``format`` value of a toolpath.json written by this version.
TOOLPATH_FORMAT = "beadpath.toolpath/1"


# --------------------------------------------------------------------------- registry


@dataclass(frozen=True)
class ParamInfo:
    """One planner parameter: name, default, inclusive range, whole-number flag, doc (unit)."""

    name: str
    default: float
    min: float
    max: float
    integer: bool
    doc: str


@dataclass(frozen=True)
class PlannerInfo:
    """A registered planner with its capabilities and parameters."""

    name: str
    summary: str
    complete: bool
    optimal: bool
    any_angle: bool
    randomized: bool
    params: list[ParamInfo]
    asymptotically_optimal: bool = False


def planners() -> list[PlannerInfo]:
    """Every registered planner, in the registry's order."""
    return [
        PlannerInfo(
            name=d["name"],
            summary=d["summary"],
            complete=bool(d["complete"]),
            optimal=bool(d["optimal"]),
            any_angle=bool(d["any_angle"]),
            randomized=bool(d["randomized"]),
            params=[ParamInfo(**p) for p in d["params"]],
            asymptotically_optimal=bool(d.get("asymptotically_optimal", False)),
        )
        for d in _core.planners()
    ]


# --------------------------------------------------------------------------- results


@dataclass
class Toolpath:
    """The concatenated exact legs: ``points`` (k, 2) with the shared joint vertices kept
    once, and ``elements`` (line/arc dicts as in toolpath.json, angles in degrees)."""

    points: np.ndarray
    elements: list[dict[str, Any]]


class Elements(Sequence[dict[str, Any]]):
    """A leg's elements as toolpath.json's dictionaries (``line``: ``start``, ``end``;
    ``arc``: ``center``, ``radius``, ``start_angle``, ``end_angle`` in degrees, ``ccw``),
    unpacked from the core's packed rows the first time they are read, so a caller that
    only wants metrics or points never builds them. Compares equal to the same list."""

    __slots__ = ("_items", "_packed")

    def __init__(self, packed: np.ndarray | None = None, items: list[dict[str, Any]] | None = None) -> None:
        self._packed = packed
        self._items = items

    def _list(self) -> list[dict[str, Any]]:
        if self._items is None:
            rows = [] if self._packed is None else self._packed.tolist()
            self._items = [_element(row) for row in rows]
            self._packed = None
        return self._items

    def __getitem__(self, i: Any) -> Any:
        return self._list()[i]

    def __len__(self) -> int:
        if self._items is None and self._packed is not None:
            return len(self._packed)
        return len(self._list())

    def __iter__(self) -> Any:
        return iter(self._list())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Elements):
            return self._list() == other._list()
        if isinstance(other, list):
            return self._list() == other
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return repr(self._list())


def _element(row: list[float]) -> dict[str, Any]:
    kind, a, b, c, d, e = row
    if kind == 0.0:
        return {"type": "line", "start": [a, b], "end": [c, d]}
    ccw = kind == 1.0
    return {"type": "arc", "center": [a, b], "radius": c, "start_angle": d, "end_angle": e, "ccw": ccw}


@dataclass
class LegResult:
    """One leg of a structure plan.

    ``status`` is ``exact`` / ``infeasible`` / ``failed`` / ``invalid``; ``reason`` says why
    when not exact, and ``cause`` says it as a word: ``vertex_in_clearance`` or ``enclosed``
    (proofs, with ``infeasible``), ``gave_up`` or ``internal_check`` (with ``failed``), ``""``
    with a path. ``points`` is (k, 2) (arcs discretised at the resolution; empty without a
    path); ``metrics`` is ``None`` without a path.
    """

    index: int
    start: tuple[float, float]
    goal: tuple[float, float]
    status: str
    reason: str
    points: np.ndarray
    elements: Sequence[dict[str, Any]]
    metrics: dict[str, float] | None
    stats: dict[str, Any]
    runtime_s: float
    smooth_s: float = 0.0
    cause: str = ""

    def to_dict(self) -> dict[str, Any]:
        """The leg as in toolpath.json (infinities as ``null``)."""
        return _jsonable(
            {
                "index": self.index,
                "start": list(self.start),
                "goal": list(self.goal),
                "status": self.status,
                "reason": self.reason,
                "cause": self.cause,
                "points": self.points.tolist(),
                "elements": list(self.elements),
                "metrics": self.metrics,
                "stats": self.stats,
                "runtime_s": self.runtime_s,
                "smooth_s": self.smooth_s,
            }
        )


@dataclass
class PlanResult:
    """A planned structure.

    ``status``: ``exact`` when every leg is, else ``infeasible`` when some leg is, else
    ``failed``. ``metrics`` aggregates the exact legs (empty when none is): the mean of
    the paper's metrics, the sum of ``length`` and ``total_turning``, the max of
    ``sharpest_corner``, the min of ``min_radius`` and ``min_clearance``.
    ``runtime_s`` = ``setup_s`` + the legs' times (smoothing included; each leg's
    ``smooth_s`` is its smoothing time alone). ``smooth`` is the smoothing mode run after
    planning (``none`` / ``shortcut`` / ``fillet`` / ``both``) and ``fillet_radius``
    its smallest fillet radius (mm; ``None`` when no fillet was asked).
    """

    status: str
    planner: str
    params: dict[str, float]
    seed: int
    resolution: float
    legs: list[LegResult]
    metrics: dict[str, float]
    setup_s: float
    scene: Scene
    smooth: str = "none"
    fillet_radius: float | None = None
    runtime_s: float = field(init=False)

    def __post_init__(self) -> None:
        self.runtime_s = self.setup_s + sum([leg.runtime_s for leg in self.legs])

    @property
    def exact(self) -> bool:
        """True when every leg has a clear path."""
        return all(leg.status == "exact" for leg in self.legs)

    @property
    def toolpath(self) -> Toolpath:
        """All exact legs' paths concatenated (see :class:`Toolpath`)."""
        chunks: list[np.ndarray] = []
        elements: list[dict[str, Any]] = []
        for leg in self.legs:
            if leg.status != "exact" or len(leg.points) == 0:
                continue
            pts = leg.points
            if chunks and np.array_equal(chunks[-1][-1], pts[0]):
                pts = pts[1:]
            chunks.append(pts)
            elements.extend(leg.elements)
        points = np.concatenate(chunks) if chunks else np.zeros((0, 2))
        return Toolpath(points=points, elements=elements)

    def to_dict(self) -> dict[str, Any]:
        """The result in the toolpath.json shape (``docs/formats.md``); infinities as ``null``."""
        from beadpath import __version__

        return _jsonable(
            {
                "format": TOOLPATH_FORMAT,
                "beadpath_version": __version__,
                "status": self.status,
                "planner": self.planner,
                "params": self.params,
                "seed": self.seed,
                "resolution": self.resolution,
                "smooth": {"mode": self.smooth, "fillet_radius": self.fillet_radius},
                "scene": self.scene.to_dict(),
                "metrics": {**self.metrics, "runtime_s": self.runtime_s},
                "setup_s": self.setup_s,
                "legs": [leg.to_dict() for leg in self.legs],
            }
        )

    def metrics_dict(self) -> dict[str, Any]:
        """The content of metrics.json: aggregate and per-leg metrics with status and time."""
        return _jsonable(
            {
                "status": self.status,
                "planner": self.planner,
                "params": self.params,
                "seed": self.seed,
                "smooth": self.smooth,
                "metrics_form": f"paper metrics on points discretised at {self.resolution:g} mm; "
                "roughness wrapped (roughness_paper literal)",
                "aggregate": {**self.metrics, "runtime_s": self.runtime_s, "setup_s": self.setup_s},
                "legs": [
                    {
                        "index": leg.index,
                        "status": leg.status,
                        "reason": leg.reason,
                        "cause": leg.cause,
                        "metrics": leg.metrics,
                        "runtime_s": leg.runtime_s,
                    }
                    for leg in self.legs
                ],
            }
        )

    def save(self, out_dir: str | Path) -> dict[str, Path]:
        """Write ``toolpath.json``, ``toolpath.csv`` (leg,index,x,y) and ``metrics.json``
        into ``out_dir`` (created); return the paths by name."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        paths = {
            "toolpath.json": out / "toolpath.json",
            "toolpath.csv": out / "toolpath.csv",
            "metrics.json": out / "metrics.json",
        }
        paths["toolpath.json"].write_text(json.dumps(self.to_dict(), indent=2) + "\n", encoding="utf-8")
        paths["metrics.json"].write_text(json.dumps(self.metrics_dict(), indent=2) + "\n", encoding="utf-8")
        with paths["toolpath.csv"].open("w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(["leg", "index", "x", "y"])
            for leg in self.legs:
                for k, (x, y) in enumerate(leg.points.tolist()):
                    w.writerow([leg.index, k, repr(x), repr(y)])
        return paths

    @classmethod
    def load(cls, path: str | Path) -> PlanResult:
        """Read a toolpath.json back (``null`` metrics read as infinity)."""
        p = Path(path)
        try:
            data = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as exc:
            raise InvalidInputError(f"invalid toolpath path = {str(p)!r}: {exc}") from None
        if not isinstance(data, dict) or data.get("format") != TOOLPATH_FORMAT:
            got = data.get("format") if isinstance(data, dict) else type(data).__name__
            raise InvalidInputError(f"invalid format = {got!r}: expected {TOOLPATH_FORMAT!r}")
        metrics = _unnull(data["metrics"])
        metrics.pop("runtime_s", None)
        smooth = data.get("smooth") or {}
        legs = [
            LegResult(
                index=int(leg["index"]),
                start=(float(leg["start"][0]), float(leg["start"][1])),
                goal=(float(leg["goal"][0]), float(leg["goal"][1])),
                status=leg["status"],
                reason=leg["reason"],
                points=np.asarray(leg["points"], dtype=np.float64).reshape(-1, 2),
                elements=leg["elements"],
                metrics=None if leg["metrics"] is None else _unnull(leg["metrics"]),
                stats=leg["stats"],
                runtime_s=float(leg["runtime_s"]),
                smooth_s=float(leg.get("smooth_s", 0.0)),
                cause=str(leg.get("cause", "")),
            )
            for leg in data["legs"]
        ]
        return cls(
            status=data["status"],
            planner=data["planner"],
            params=data["params"],
            seed=int(data["seed"]),
            resolution=float(data["resolution"]),
            legs=legs,
            metrics=metrics,
            setup_s=float(data["setup_s"]),
            scene=Scene.from_dict(data["scene"], source=str(p)),
            smooth=str(smooth.get("mode", "none")),
            fillet_radius=None if smooth.get("fillet_radius") is None else float(smooth["fillet_radius"]),
        )


def _jsonable(x: Any) -> Any:
    """Plain JSON types; non-finite floats become ``None``."""
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    return x


def _unnull(metrics: dict[str, Any]) -> dict[str, float]:
    return {k: math.inf if v is None else float(v) for k, v in metrics.items()}


# --------------------------------------------------------------------------- planning


def _float_params(params: dict[str, Any]) -> dict[str, float]:
    out = {}
    for name, value in params.items():
        if isinstance(value, bool):
            raise InvalidInputError(f"invalid {name} = {value!r}: must be a number")
        try:
            out[name] = float(value)
        except (TypeError, ValueError):
            raise InvalidInputError(f"invalid {name} = {value!r}: must be a number") from None
    return out


def plan(
    scene: Scene,
    planner: str = "astar",
    *,
    seed: int = 0,
    resolution: float | None = None,
    turn_tolerance: float = 1e-6,
    time_limit: float | None = None,
    smooth: str | None = None,
    fillet_radius: float | None = None,
    **params: Any,
) -> PlanResult:
    """Plan every leg of ``scene``'s structure with a registered planner.

    ``params`` are the planner's parameters (see :func:`planners`; unset ones take their
    defaults). ``seed`` seeds randomised planners (each leg gets a seed mixed from it).
    ``resolution`` (mm, default the bead width) discretises arcs for the paper's metrics;
    ``turn_tolerance`` (deg) is the heading change that counts as a turn; ``time_limit``
    (s) bounds each leg. ``smooth`` (``none`` / ``shortcut`` / ``fillet`` / ``both``;
    default none) smooths each exact leg after planning, re-checked exactly so it stays
    clear: greedy shortcuts, then fillet arcs of radius >= ``fillet_radius`` (mm, default
    half the bead width) where they fit (``min_radius`` is the ``tangent`` planner's own
    parameter, not the fillet radius). A leg without a path is a status, not an exception; bad input
    raises :class:`beadpath.errors.InvalidInputError` (or a subclass) naming the field.

    >>> import beadpath as bp
    >>> r = bp.plan(bp.Scene.paper("open", "periodic", 9), "astar", grid_size=10)
    >>> r.status
    'exact'
    """
    if not isinstance(scene, Scene):
        raise InvalidInputError(f"invalid scene = {type(scene).__name__}: expected a beadpath.Scene")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidInputError(f"invalid seed = {seed!r}: must be a whole number >= 0")
    res = scene.bead_width if resolution is None else float(resolution)
    mode = "none" if smooth is None else smooth
    if not isinstance(mode, str):
        raise InvalidInputError(f"invalid smooth = {mode!r}: must be one of none, shortcut, fillet, both")
    if fillet_radius is None:
        radius = scene.bead_width / 2
    elif isinstance(fillet_radius, bool) or not isinstance(
        fillet_radius, (int, float, np.integer, np.floating)
    ):
        raise InvalidInputError(f"invalid fillet_radius = {fillet_radius!r}: must be a number")
    else:
        radius = float(fillet_radius)
    status, planner_name, params_out, setup_s, smooth_out, metrics, raw_legs = _core.plan_structure_rows(
        scene.workspace.width,
        scene.workspace.height,
        scene.effective_clearance,
        # the validated lists, read by the core as they are (no arrays to build first)
        scene.obstacles.circles,
        scene.obstacles.polygons,
        scene.structure.vertices,
        scene.structure.closed,
        planner,
        _float_params(params),
        int(seed),
        res,
        float(turn_tolerance),
        None if time_limit is None else float(time_limit),
        mode,
        radius,
    )
    # The binding made these objects (floats, (x, y) tuples, str, (k, 2) float64 arrays,
    # fresh dicts) for this call alone: used as they are, no conversions. Each leg is
    # LegResult's fields after ``index``, in order; the elements are packed rows,
    # unpacked when first read.
    legs = [
        LegResult(i, start, goal, st, why, points, Elements(packed), m, stats, t, t_smooth, cause)
        for i, (start, goal, st, why, points, packed, m, stats, t, t_smooth, cause) in enumerate(raw_legs)
    ]
    return PlanResult(
        status,
        planner_name,
        params_out,
        int(seed),
        res,
        legs,
        metrics,
        setup_s,
        scene,
        smooth_out,
        radius if smooth_out in ("fillet", "both") else None,
    )


# --------------------------------------------------------------------------- raw grids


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
    raw = _core.grid_path(_occupancy(occupancy), _cell(start), _cell(goal), planner)
    return _grid_result(raw)


class GridMap:
    """An occupancy grid (bool, True = blocked) kept for many queries: the grid is read
    once, and each :meth:`path` costs what its search visits, not the grid size.

    >>> import numpy as np
    >>> m = GridMap(np.zeros((100, 100), bool))
    >>> m.path((0, 0), (99, 99)).status, m.shape
    ('exact', (100, 100))
    """

    def __init__(self, occupancy: np.ndarray) -> None:
        self._map = _core.GridMap(_occupancy(occupancy))

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        return tuple(self._map.shape)

    def path(self, start: tuple[int, int], goal: tuple[int, int], planner: str = "astar") -> GridPathResult:
        """As :func:`grid_path` on this grid."""
        return _grid_result(self._map.path(_cell(start), _cell(goal), planner))


def _occupancy(occupancy: np.ndarray) -> np.ndarray:
    occ = np.ascontiguousarray(occupancy, dtype=np.bool_)
    if occ.ndim != 2:
        raise InvalidInputError(f"invalid occupancy = array of shape {occ.shape}: must be 2-D (rows, cols)")
    return occ


def _cell(c: tuple[int, int]) -> tuple[int, int]:
    return (int(c[0]), int(c[1]))


def _grid_result(raw: dict[str, Any]) -> GridPathResult:
    cells = raw["cells"]
    return GridPathResult(
        status=raw["status"],
        cells=None if cells is None else np.asarray(cells, dtype=np.int64).reshape(-1, 2),
        cost=float(raw["cost"]),
        expansions=int(raw["expansions"]),
        reason=raw["reason"],
    )
