"""The result model of a plan and its one codec.

A toolpath element is a :class:`Line` or an :class:`Arc`. Its three forms are read and
written here only: the binding's packed row (:func:`element_from_row`), toolpath.json's
dictionary (:func:`element_from_dict`, ``to_dict``) and the geometry exporters and
checkers use (``length``, ``point``, ``reversed``; an arc's centre, radius, start angle
and signed sweep in radians). The results (:class:`PlanResult`, :class:`LegResult`, :class:`Toolpath`)
write and read toolpath.json (``docs/formats.md``; :data:`TOOLPATH_FORMAT`).
"""

from __future__ import annotations

import csv
import json
import math
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from beadpath.errors import InvalidInputError

if TYPE_CHECKING:  # numpy is imported where an array is made: a plan's command line skips it
    import numpy as np

    from beadpath.scene import Scene

__all__ = [
    "TOOLPATH_FORMAT",
    "Arc",
    "Element",
    "Elements",
    "LegResult",
    "Line",
    "PlanResult",
    "Toolpath",
    "element_from_dict",
    "element_from_row",
    "elements_of",
]

#: The ``format`` value of a toolpath.json written by this version.
TOOLPATH_FORMAT = "beadpath.toolpath/1"

#: A point ``(x, y)`` (mm).
Point2 = tuple[float, float]


# --------------------------------------------------------------------------- the codec


@dataclass(frozen=True)
class Line:
    """A straight segment from ``start`` to ``end`` (mm)."""

    start: Point2
    end: Point2

    @property
    def length(self) -> float:
        """Length (mm)."""
        return math.dist(self.start, self.end)

    def point(self, t: float) -> Point2:
        """The point at fraction ``t`` in [0, 1] of the segment."""
        (x0, y0), (x1, y1) = self.start, self.end
        return (x0 + t * (x1 - x0), y0 + t * (y1 - y0))

    def reversed(self) -> Line:
        """The same segment run the other way."""
        return Line(self.end, self.start)

    def to_dict(self) -> dict[str, Any]:
        """toolpath.json's dictionary: ``type``, ``start``, ``end``."""
        return {"type": "line", "start": list(self.start), "end": list(self.end)}


@dataclass(frozen=True)
class Arc:
    """A planar circular arc: centre ``(cx, cy)``, radius ``r`` (mm), start angle and
    signed sweep (radians, > 0 counter-clockwise): the form exporters draw and G2/G3,
    MoveC and CIRC need.

    An arc read from toolpath.json or the core (:meth:`from_angles`) keeps the angles in
    degrees and the direction it was given (``deg``), so :meth:`to_dict` writes them back
    bit for bit; ``start_angle``, ``end_angle`` and ``ccw`` read them.
    """

    cx: float
    cy: float
    r: float
    start: float
    sweep: float
    deg: tuple[float, float, bool] | None = field(default=None, kw_only=True, compare=False, repr=False)

    @classmethod
    def from_angles(
        cls, center: Point2, radius: float, start_angle: float, end_angle: float, ccw: bool
    ) -> Arc:
        """The arc of toolpath.json's fields: angles in degrees, the sweep ``end - start``
        taken the way ``ccw`` says (a full turn added or taken off when needed)."""
        sweep = math.radians(end_angle - start_angle)
        if ccw and sweep < 0:
            sweep += 2 * math.pi
        elif not ccw and sweep > 0:
            sweep -= 2 * math.pi
        return cls(
            center[0], center[1], radius, math.radians(start_angle), sweep, deg=(start_angle, end_angle, ccw)
        )

    @property
    def center(self) -> Point2:
        """Centre (mm)."""
        return (self.cx, self.cy)

    @property
    def radius(self) -> float:
        """Radius (mm)."""
        return self.r

    @property
    def start_angle(self) -> float:
        """Start angle (degrees)."""
        return self.deg[0] if self.deg else math.degrees(self.start)

    @property
    def end_angle(self) -> float:
        """End angle (degrees)."""
        return self.deg[1] if self.deg else math.degrees(self.start + self.sweep)

    @property
    def ccw(self) -> bool:
        """True when the arc runs counter-clockwise."""
        return self.deg[2] if self.deg else self.sweep > 0

    @property
    def length(self) -> float:
        """Arc length (mm)."""
        return self.r * abs(self.sweep)

    def point(self, t: float) -> Point2:
        """The point at fraction ``t`` in [0, 1] of the sweep."""
        a = self.start + t * self.sweep
        return (self.cx + self.r * math.cos(a), self.cy + self.r * math.sin(a))

    def reversed(self) -> Arc:
        """The same arc run the other way."""
        deg = None if self.deg is None else (self.deg[1], self.deg[0], not self.deg[2])
        return Arc(self.cx, self.cy, self.r, self.start + self.sweep, -self.sweep, deg=deg)

    def to_dict(self) -> dict[str, Any]:
        """toolpath.json's dictionary: ``type``, ``center``, ``radius``, ``start_angle``,
        ``end_angle`` (degrees), ``ccw``."""
        return {
            "type": "arc",
            "center": [self.cx, self.cy],
            "radius": self.r,
            "start_angle": self.start_angle,
            "end_angle": self.end_angle,
            "ccw": self.ccw,
        }


#: A toolpath element: a :class:`Line` or an :class:`Arc`.
Element = Line | Arc


def element_from_row(row: Sequence[float]) -> Element:
    """An element from the binding's packed row ``[kind, a, b, c, d, e]``: kind 0 a line
    ``(a, b) -> (c, d)``; kind 1 (counter-clockwise) or 2 (clockwise) an arc of centre
    ``(a, b)``, radius ``c``, start and end angles ``d``, ``e`` in degrees."""
    kind, a, b, c, d, e = row
    if kind == 0.0:
        return Line((a, b), (c, d))
    return Arc.from_angles((a, b), c, d, e, kind == 1.0)


def element_from_dict(d: dict[str, Any], where: str = "element") -> Element:
    """An element from toolpath.json's dictionary; ``where`` names it in errors. An arc
    without ``ccw`` runs the way its angles go."""
    kind = d.get("type")
    try:
        if kind == "line":
            return Line(_pt(d["start"]), _pt(d["end"]))
        if kind == "arc":
            a0, a1 = float(d["start_angle"]), float(d["end_angle"])
            return Arc.from_angles(_pt(d["center"]), float(d["radius"]), a0, a1, bool(d.get("ccw", a1 >= a0)))
    except (KeyError, TypeError, ValueError) as exc:
        raise InvalidInputError(
            f"invalid {where} = {_short(d)}: cannot read a {kind}: {exc}", field=where, value=_short(d)
        ) from None
    raise InvalidInputError(f"invalid {where} type = {kind!r}", field=f"{where}.type", value=repr(kind))


def _pt(v: Any) -> Point2:
    x, y = v
    return (float(x), float(y))


def _short(value: Any, limit: int = 80) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


class Elements(Sequence[dict[str, Any]]):
    """Elements as toolpath.json's dictionaries, from the core's packed rows (an (n, 6)
    array or the binding's buffer of rows, see :class:`PointRows`) decoded the first time
    they are read (a caller that only wants metrics or points never builds them), or from
    a list of dictionaries. Compares equal to the same list.
    :meth:`geometry` gives them as :class:`Line` / :class:`Arc`."""

    __slots__ = ("_items", "_packed")

    def __init__(self, packed: Any = None, items: list[dict[str, Any]] | None = None) -> None:
        self._packed = packed
        self._items = items

    def __reduce__(self) -> tuple[Any, ...]:
        # pickled and copied with the rows as an array: a buffer cannot be pickled
        return (Elements, (rows_array(self._packed, 6), self._items))

    def _list(self) -> list[dict[str, Any]]:
        if self._items is None:
            self._items = [e.to_dict() for e in self.geometry()]
            self._packed = None
        return self._items

    def geometry(self) -> list[Element]:
        """The elements as :class:`Line` / :class:`Arc` (straight from the rows when
        they were not read as dictionaries yet)."""
        if self._items is None:
            rows = [] if self._packed is None else self._packed.tolist()
            return [element_from_row(row) for row in rows]
        return [element_from_dict(d) for d in self._items]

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


def elements_of(elements: Iterable[dict[str, Any]] | Elements, where: str = "elements") -> list[Element]:
    """A leg's or toolpath's elements as :class:`Line` / :class:`Arc`, whether they are
    the core's :class:`Elements` or toolpath.json's dictionaries (``where`` names them in
    errors: ``legs[2].elements``)."""
    if isinstance(elements, Elements):
        return elements.geometry()
    return [element_from_dict(d, where) for d in elements]


# --------------------------------------------------------------------------- points


class PointRows:
    """A dataclass field of (k, 2) float64 points that the binding may give as a buffer
    of rows (``_core.plan``'s ``memoryview`` of ``f64``, see ``convert.rs``) instead of a
    numpy array: the array is made from it, without a copy, the first time the field is
    read, so every reader sees the same ndarray (dtype, shape, values) as before, and a
    writer of files (:func:`points_list`) never imports numpy. Any other value is kept
    as it is given."""

    def __set_name__(self, owner: type, name: str) -> None:
        self._slot = "_" + name

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        if obj is None:  # read on the class: no default, the field is required
            raise AttributeError(self._slot[1:])
        value = obj.__dict__[self._slot]
        if isinstance(value, memoryview):
            value = rows_array(value, 2)
            obj.__dict__[self._slot] = value
        return value

    def __set__(self, obj: Any, value: Any) -> None:
        obj.__dict__[self._slot] = value


def rows_array(rows: Any, cols: int) -> Any:
    """The binding's buffer of ``cols``-column rows as the (n, cols) float64 array it
    holds (no copy: the array is writable and owns the buffer; an empty buffer, which is
    one-dimensional, as (0, cols)); any other value as it is."""
    if not isinstance(rows, memoryview):
        return rows
    import numpy as np

    return np.asarray(rows, dtype=np.float64).reshape(-1, cols)


def points_list(obj: Any, name: str = "points") -> list[list[float]]:
    """``obj``'s :class:`PointRows` field ``name`` as ``[[x, y], ...]`` (the array's
    ``tolist()``), read from the binding's buffer when it was not made an array yet."""
    return obj.__dict__["_" + name].tolist()


# --------------------------------------------------------------------------- results


@dataclass
class Toolpath:
    """The concatenated exact legs: ``points`` (k, 2) with the shared joint vertices kept
    once, and ``elements`` (line/arc dicts as in toolpath.json, angles in degrees)."""

    points: np.ndarray = PointRows()  # type: ignore[assignment]
    elements: list[dict[str, Any]]

    def __getstate__(self) -> dict[str, Any]:
        """Pickled and copied with its points as an array (a buffer cannot be pickled)."""
        _ = self.points
        return self.__dict__

    def geometry(self) -> list[Element]:
        """The elements as :class:`Line` / :class:`Arc`."""
        return elements_of(self.elements)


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
    points: np.ndarray = PointRows()  # type: ignore[assignment]
    elements: Sequence[dict[str, Any]]
    metrics: dict[str, float] | None
    stats: dict[str, Any]
    runtime_s: float
    smooth_s: float = 0.0
    cause: str = ""

    def __getstate__(self) -> dict[str, Any]:
        """Pickled and copied with its points as an array (a buffer cannot be pickled)."""
        _ = self.points
        return self.__dict__

    def geometry(self) -> list[Element]:
        """The leg's elements as :class:`Line` / :class:`Arc`."""
        return elements_of(self.elements, f"legs[{self.index}].elements")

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
                "points": points_list(self),
                "elements": list(self.elements),
                "metrics": self.metrics,
                "stats": self.stats,
                "runtime_s": self.runtime_s,
                "smooth_s": self.smooth_s,
            }
        )

    @classmethod
    def from_dict(cls, leg: dict[str, Any]) -> LegResult:
        """A leg read back from toolpath.json (``null`` metrics read as infinity)."""
        import numpy as np

        return cls(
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


@dataclass
class PlanResult:
    """A planned structure.

    ``status``: ``exact`` when every leg is, else ``infeasible`` when some leg is, else
    ``failed``. ``metrics`` aggregates the exact legs (empty when none is): the mean of
    the paper's metrics, the sum of ``length``, ``total_turning`` and ``arc_length``, the max of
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
    #: The core's concatenated toolpath (points, packed elements: arrays or the binding's
    #: buffers of rows), when planned here.
    _toolpath: tuple[Any, Any] | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.runtime_s = self.setup_s + sum([leg.runtime_s for leg in self.legs])

    def __getstate__(self) -> dict[str, Any]:
        """Pickled and copied with the core's toolpath as arrays (a buffer cannot be pickled)."""
        if self._toolpath is not None:
            points, packed = self._toolpath
            self._toolpath = (rows_array(points, 2), rows_array(packed, 6))
        return self.__dict__

    @property
    def exact(self) -> bool:
        """True when every leg has a clear path."""
        return all(leg.status == "exact" for leg in self.legs)

    @property
    def toolpath(self) -> Toolpath:
        """All exact legs' paths concatenated (see :class:`Toolpath`): the core's, or for
        a result read back from a file, the legs' joined the same way."""
        if self._toolpath is not None:
            points, packed = self._toolpath
            return Toolpath(points=points, elements=list(Elements(packed)))
        import numpy as np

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

    @classmethod
    def from_dict(cls, data: Any, source: str = "toolpath") -> PlanResult:
        """A result from toolpath.json's content (``source`` names it in errors)."""
        from beadpath.scene import Scene

        if not isinstance(data, dict) or data.get("format") != TOOLPATH_FORMAT:
            got = data.get("format") if isinstance(data, dict) else type(data).__name__
            raise InvalidInputError(
                f"invalid format = {got!r}: expected {TOOLPATH_FORMAT!r}",
                field="format",
                value=repr(got),
                reason=f"expected {TOOLPATH_FORMAT!r}",
            )
        metrics = _unnull(data["metrics"])
        metrics.pop("runtime_s", None)
        smooth = data.get("smooth") or {}
        return cls(
            status=data["status"],
            planner=data["planner"],
            params=data["params"],
            seed=int(data["seed"]),
            resolution=float(data["resolution"]),
            legs=[LegResult.from_dict(leg) for leg in data["legs"]],
            metrics=metrics,
            setup_s=float(data["setup_s"]),
            scene=Scene.from_dict(data["scene"], source=source),
            smooth=str(smooth.get("mode", "none")),
            fillet_radius=None if smooth.get("fillet_radius") is None else float(smooth["fillet_radius"]),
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
                for k, (x, y) in enumerate(points_list(leg)):
                    w.writerow([leg.index, k, repr(x), repr(y)])
        return paths

    @classmethod
    def load(cls, path: str | Path) -> PlanResult:
        """Read a toolpath.json back (``null`` metrics read as infinity)."""
        p = Path(path)
        try:
            data = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as exc:
            raise InvalidInputError(
                f"invalid toolpath path = {str(p)!r}: {exc}", field="toolpath path", value=repr(str(p))
            ) from None
        return cls.from_dict(data, source=str(p))


def _jsonable(x: Any) -> Any:
    """Plain JSON types; non-finite floats become ``None`` (numpy's arrays and scalars
    are read when numpy is imported: without it there are none)."""
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, bool):
        return x
    if isinstance(x, int):
        return int(x)
    if isinstance(x, float):
        return float(x) if math.isfinite(x) else None
    np = sys.modules.get("numpy")
    if np is None:
        return x
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.floating):
        return float(x) if math.isfinite(x) else None
    return x


def _unnull(metrics: dict[str, Any]) -> dict[str, float]:
    return {k: math.inf if v is None else float(v) for k, v in metrics.items()}
