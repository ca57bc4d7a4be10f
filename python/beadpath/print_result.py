"""The result model of a print: many structures, many layers, travels between strokes.

A *print* is what :func:`beadpath.plan_print` returns for a scene with ``structures:``
(or a ``print:`` section): the structures joined into *strokes* (each printed without a
pump stop), each stroke planned once per group of layers that meet the same obstacles
(a :class:`StrokePlan`), and per layer the strokes in print order with the *travels*
between them (:class:`Layer`). toolpath.json of a print has the format
:data:`PRINT_FORMAT` (``docs/formats.md``); a one-structure plan keeps
``beadpath.toolpath/1`` (:class:`beadpath.toolpath.PlanResult`).

The codec: :meth:`PrintResult.to_dict` / :meth:`PrintResult.from_dict` (every field read
back is checked and named when wrong: ``layers[3].passes[2].travel.lift``),
:meth:`PrintResult.save` (toolpath.json, toolpath.csv, metrics.json) and
:meth:`PrintResult.load`; :func:`load_result` reads either version.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from beadpath.errors import InvalidInputError
from beadpath.toolpath import (
    TOOLPATH_FORMAT,
    Element,
    LegResult,
    PlanResult,
    Point2,
    _jsonable,
    _unnull,
    element_from_dict,
    elements_of,
)

if TYPE_CHECKING:
    from beadpath.scene import Scene

__all__ = [
    "PRINT_FORMAT",
    "Layer",
    "LayerShift",
    "Pass",
    "PrintResult",
    "Stroke",
    "StrokePart",
    "StrokePlan",
    "Travel",
    "load_result",
]

#: The ``format`` value of a print's toolpath.json.
PRINT_FORMAT = "beadpath.toolpath/2"


@dataclass(frozen=True)
class StrokePart:
    """Where a stroke's leg comes from: leg ``leg`` of structure ``structure`` (indices
    into the scene's structures and that structure's legs), run from its goal to its
    start when ``reversed``. A structure leg split at a T junction gives two parts with
    the same ``leg``."""

    structure: int
    leg: int
    reversed: bool = False

    def to_dict(self) -> dict[str, Any]:
        """toolpath.json's form."""
        return {"structure": self.structure, "leg": self.leg, "reversed": self.reversed}

    @classmethod
    def from_dict(cls, d: Any, where: str = "part") -> StrokePart:
        """A part read back (``where`` names it in errors)."""
        r = _Reader(d, where)
        return cls(r.integer("structure"), r.integer("leg"), r.flag("reversed", False))


@dataclass
class Stroke:
    """One continuous bead: design ``vertices`` in print order, ``closed`` (back to the
    first), stroke leg ``k`` from ``vertices[k]`` to ``vertices[k + 1]`` is ``parts[k]``.
    ``bead_width`` and ``clearance`` (mm) are its structures'; it is printed in layers
    ``first_layer`` to ``first_layer + layers - 1``."""

    index: int
    vertices: list[Point2]
    closed: bool
    parts: list[StrokePart]
    bead_width: float
    clearance: float
    first_layer: int
    layers: int

    def to_dict(self) -> dict[str, Any]:
        """toolpath.json's form."""
        return {
            "index": self.index,
            "vertices": [list(v) for v in self.vertices],
            "closed": self.closed,
            "parts": [p.to_dict() for p in self.parts],
            "bead_width": self.bead_width,
            "clearance": self.clearance,
            "first_layer": self.first_layer,
            "layers": self.layers,
        }

    @classmethod
    def from_dict(cls, d: Any, where: str = "stroke") -> Stroke:
        """A stroke read back (``where`` names it in errors)."""
        r = _Reader(d, where)
        vertices = [_point(v, f"{where}.vertices[{k}]") for k, v in enumerate(r.items("vertices"))]
        parts = [StrokePart.from_dict(p, f"{where}.parts[{k}]") for k, p in enumerate(r.items("parts"))]
        closed = r.flag("closed")
        legs = len(vertices) if closed else len(vertices) - 1
        if len(parts) != max(legs, 0):
            raise _bad(
                f"{where}.parts",
                f"{len(parts)} parts",
                f"a stroke of {len(vertices)} vertices has {legs} legs",
            )
        return cls(
            index=r.integer("index"),
            vertices=vertices,
            closed=closed,
            parts=parts,
            bead_width=r.number("bead_width"),
            clearance=r.number("clearance"),
            first_layer=r.integer("first_layer"),
            layers=r.integer("layers"),
        )

    @property
    def legs(self) -> int:
        """The number of stroke legs."""
        return len(self.parts)


@dataclass
class StrokePlan:
    """A stroke's planned legs for the layers ``layers`` (they meet the same obstacles):
    ``legs[k]`` runs from ``stroke.vertices[k]`` to the next vertex (the planned path, not
    yet rotated to the layer's seam). ``status`` as a structure's (``exact`` when every
    leg is); ``metrics`` aggregates the exact legs."""

    index: int
    stroke: int
    layers: list[int]
    status: str
    legs: list[LegResult]
    metrics: dict[str, float]

    def to_dict(self) -> dict[str, Any]:
        """toolpath.json's form (infinities as ``null``)."""
        return {
            "index": self.index,
            "stroke": self.stroke,
            "layers": list(self.layers),
            "status": self.status,
            "metrics": _jsonable(self.metrics),
            "legs": [leg.to_dict() for leg in self.legs],
        }

    @classmethod
    def from_dict(cls, d: Any, where: str = "plan") -> StrokePlan:
        """A stroke plan read back (``where`` names it in errors)."""
        r = _Reader(d, where)
        legs = []
        for k, leg in enumerate(r.items("legs")):
            legs.append(_leg(leg, f"{where}.legs[{k}]"))
        return cls(
            index=r.integer("index"),
            stroke=r.integer("stroke"),
            layers=[_int(v, f"{where}.layers[{k}]") for k, v in enumerate(r.items("layers"))],
            status=r.text("status"),
            legs=legs,
            metrics=r.metrics("metrics"),
        )


@dataclass
class Travel:
    """A move without printing from ``start`` to ``goal`` (mm). ``status`` ``exact`` (a
    clear path: ``elements``, ``points`` (k, 2), ``length`` mm), ``infeasible`` or
    ``failed`` with ``reason`` and ``cause``. ``lift``: the nozzle rises by the print's
    ``lift_height`` for it (over the wet beads; obstacles are still avoided)."""

    start: Point2
    goal: Point2
    status: str
    reason: str
    cause: str
    lift: bool
    elements: list[dict[str, Any]]
    points: np.ndarray
    length: float

    def geometry(self) -> list[Element]:
        """The elements as :class:`~beadpath.toolpath.Line` / :class:`~beadpath.toolpath.Arc`."""
        return elements_of(self.elements, "travel.elements")

    def to_dict(self) -> dict[str, Any]:
        """toolpath.json's form."""
        return _jsonable(
            {
                "start": list(self.start),
                "goal": list(self.goal),
                "status": self.status,
                "reason": self.reason,
                "cause": self.cause,
                "lift": self.lift,
                "length": self.length,
                "points": np.asarray(self.points, dtype=np.float64).reshape(-1, 2).tolist(),
                "elements": list(self.elements),
            }
        )

    @classmethod
    def from_dict(cls, d: Any, where: str = "travel") -> Travel:
        """A travel read back (``where`` names it in errors); its elements are checked."""
        r = _Reader(d, where)
        elements = r.items("elements")
        _elements(elements, f"{where}.elements")
        length = r.get("length")
        return cls(
            start=_point(r.get("start"), f"{where}.start"),
            goal=_point(r.get("goal"), f"{where}.goal"),
            status=r.text("status"),
            reason=r.text("reason", ""),
            cause=r.text("cause", ""),
            lift=r.flag("lift", False),
            elements=elements,
            points=_points(r.items("points", []), f"{where}.points"),
            length=math.inf if length is None else _num(length, f"{where}.length"),
        )


@dataclass
class Pass:
    """One item of a layer, in print order: a stroke (``kind == "stroke"``: the
    :class:`StrokePlan` ``plan``, from stroke vertex ``start_vertex`` for a closed
    stroke, from its last vertex backwards when ``reversed`` for an open one) or a
    ``travel``."""

    kind: Literal["stroke", "travel"]
    plan: int = -1
    start_vertex: int = 0
    reversed: bool = False
    travel: Travel | None = None

    def to_dict(self) -> dict[str, Any]:
        """toolpath.json's form: a stroke's ``plan``, ``start_vertex``, ``reversed``, or a
        travel's ``travel``."""
        if self.kind == "travel":
            return {"kind": "travel", "travel": None if self.travel is None else self.travel.to_dict()}
        return {
            "kind": "stroke",
            "plan": self.plan,
            "start_vertex": self.start_vertex,
            "reversed": self.reversed,
        }

    @classmethod
    def from_dict(cls, d: Any, where: str = "pass") -> Pass:
        """A pass read back (``where`` names it in errors)."""
        r = _Reader(d, where)
        kind = r.text("kind")
        if kind == "travel":
            t = r.get("travel")
            if not isinstance(t, dict):
                raise _bad(f"{where}.travel", t, "a travel pass needs its travel (an object)")
            return cls("travel", travel=Travel.from_dict(t, f"{where}.travel"))
        if kind != "stroke":
            raise _bad(f"{where}.kind", kind, "must be 'stroke' or 'travel'")
        return cls(
            "stroke",
            plan=r.integer("plan"),
            start_vertex=r.integer("start_vertex", 0),
            reversed=r.flag("reversed", False),
        )


@dataclass
class Layer:
    """Layer ``index``: printed with the nozzle at ``z`` (mm), its beads in the band
    ``band`` = (bottom, top) mm; ``passes`` in print order (the first pass is the stroke
    the layer starts with; the travel from the previous layer is its first travel when
    there is one). ``status`` ``exact`` when every stroke plan and travel of it is;
    ``metrics`` aggregates its strokes' exact legs, with ``travel_length`` (mm),
    ``travels``, ``lifts`` and ``starts`` (pump starts)."""

    index: int
    z: float
    band: tuple[float, float]
    status: str
    passes: list[Pass]
    metrics: dict[str, float]

    @property
    def height(self) -> float:
        """The layer's height (mm): the band's top less its bottom."""
        return self.band[1] - self.band[0]

    def to_dict(self) -> dict[str, Any]:
        """toolpath.json's form."""
        return {
            "index": self.index,
            "z": self.z,
            "band": list(self.band),
            "status": self.status,
            "metrics": _jsonable(self.metrics),
            "passes": [p.to_dict() for p in self.passes],
        }

    @classmethod
    def from_dict(cls, d: Any, where: str = "layer") -> Layer:
        """A layer read back (``where`` names it in errors)."""
        r = _Reader(d, where)
        band = _point(r.get("band"), f"{where}.band")
        if not band[0] <= band[1]:
            raise _bad(f"{where}.band", list(band), "must be [bottom, top] with bottom <= top")
        return cls(
            index=r.integer("index"),
            z=r.number("z"),
            band=band,
            status=r.text("status"),
            passes=[Pass.from_dict(p, f"{where}.passes[{k}]") for k, p in enumerate(r.items("passes"))],
            metrics=r.metrics("metrics"),
        )


@dataclass(frozen=True)
class LayerShift:
    """A leg whose path in ``layer`` lies farther than ``limit`` (``max_layer_shift``, mm)
    from its path in ``layer - 1``: ``shift`` (mm, an upper bound of the Hausdorff distance
    between the two centre lines) for leg ``leg`` of stroke ``stroke`` (``structure`` its
    structure, ``structure_leg`` that structure's leg)."""

    stroke: int
    leg: int
    structure: int
    structure_leg: int
    layer: int
    shift: float
    limit: float

    def to_dict(self) -> dict[str, Any]:
        """toolpath.json's form."""
        return {
            "stroke": self.stroke,
            "leg": self.leg,
            "structure": self.structure,
            "structure_leg": self.structure_leg,
            "layer": self.layer,
            "shift": self.shift,
            "limit": self.limit,
        }

    @classmethod
    def from_dict(cls, d: Any, where: str = "shift") -> LayerShift:
        """A layer shift read back (``where`` names it in errors)."""
        r = _Reader(d, where)
        return cls(
            *(r.integer(k) for k in ("stroke", "leg", "structure", "structure_leg", "layer")),
            shift=r.number("shift"),
            limit=r.number("limit"),
        )


@dataclass
class PrintResult:
    """A planned print.

    ``status``: ``exact`` when every stroke plan and travel is and no layer shift is over
    its limit; else ``infeasible`` when some part is; else ``failed``. ``metrics`` is the
    whole print's (every layer's legs aggregated as a structure's, lengths summed over
    layers; with ``travel_length``, ``travels``, ``lifts``, ``starts``, ``strokes``);
    ``structure_metrics[i]`` is structure ``i``'s over all its layers; ``summary`` has the
    counts before and after joining (``strokes``, ``starts``, ``travel_length`` under
    ``before_join`` and ``after_join``) and the chosen ``order`` (stroke indices).
    ``options`` are the resolved print options (``docs/print.md``).
    """

    status: str
    planner: str
    params: dict[str, float]
    seed: int
    resolution: float
    scene: Scene
    strokes: list[Stroke]
    plans: list[StrokePlan]
    layers: list[Layer]
    shifts: list[LayerShift]
    metrics: dict[str, float]
    structure_metrics: list[dict[str, float]]
    summary: dict[str, Any]
    options: dict[str, Any]
    setup_s: float
    runtime_s: float
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def exact(self) -> bool:
        """True when the whole print can be printed as planned."""
        return self.status == "exact"

    # ------------------------------------------------------------------ reading a pass

    def stroke_of(self, p: Pass) -> Stroke:
        """The stroke a stroke pass prints."""
        return self.strokes[self.plans[p.plan].stroke]

    def pass_legs(self, p: Pass) -> list[tuple[int, LegResult, bool]]:
        """The legs a stroke pass prints, in print order: ``(stroke leg k, leg, reversed)``.

        An open stroke runs its legs forwards, or from its last vertex backwards when
        ``p.reversed``; a closed one starts at vertex ``p.start_vertex`` and runs forwards
        (legs ``s, s + 1, ...``), or backwards when ``p.reversed`` (legs ``s - 1, s - 2, ...``,
        each reversed)."""
        plan = self.plans[p.plan]
        stroke = self.strokes[plan.stroke]
        n = len(plan.legs)
        if stroke.closed:
            s = p.start_vertex % n if n else 0
            order = [((s - 1 - i) % n) for i in range(n)] if p.reversed else [((s + i) % n) for i in range(n)]
        else:
            order = list(range(n - 1, -1, -1)) if p.reversed else list(range(n))
        return [(k, plan.legs[k], p.reversed) for k in order]

    # ------------------------------------------------------------------ the codec

    def to_dict(self) -> dict[str, Any]:
        """The print in the toolpath.json shape, format :data:`PRINT_FORMAT`
        (``docs/formats.md``); infinities as ``null``."""
        from beadpath import __version__

        return _jsonable(
            {
                "format": PRINT_FORMAT,
                "beadpath_version": __version__,
                "status": self.status,
                "planner": self.planner,
                "params": self.params,
                "seed": self.seed,
                "resolution": self.resolution,
                "options": self.options,
                "scene": self.scene.to_dict(),
                "metrics": self.metrics,
                "structure_metrics": self.structure_metrics,
                "summary": self.summary,
                "setup_s": self.setup_s,
                "runtime_s": self.runtime_s,
                "strokes": [s.to_dict() for s in self.strokes],
                "plans": [p.to_dict() for p in self.plans],
                "layers": [layer.to_dict() for layer in self.layers],
                "shifts": [s.to_dict() for s in self.shifts],
                "meta": self.meta,
            }
        )

    @classmethod
    def from_dict(cls, data: Any, source: str = "toolpath") -> PrintResult:
        """A print from toolpath.json's content (``source`` names it in errors). Every key
        is checked (type, range, and that plans, strokes and passes refer to each other
        correctly); :class:`~beadpath.errors.InvalidInputError` naming the field."""
        from beadpath.scene import Scene

        if not isinstance(data, dict) or data.get("format") != PRINT_FORMAT:
            got = data.get("format") if isinstance(data, dict) else type(data).__name__
            raise InvalidInputError(
                f"invalid format = {got!r}: expected {PRINT_FORMAT!r}",
                field="format",
                value=repr(got),
                reason=f"expected {PRINT_FORMAT!r}",
            )
        r = _Reader(data, "")
        strokes = [Stroke.from_dict(s, f"strokes[{i}]") for i, s in enumerate(r.items("strokes"))]
        plans = [StrokePlan.from_dict(p, f"plans[{i}]") for i, p in enumerate(r.items("plans"))]
        layers = [Layer.from_dict(x, f"layers[{i}]") for i, x in enumerate(r.items("layers"))]
        shifts = [LayerShift.from_dict(x, f"shifts[{i}]") for i, x in enumerate(r.items("shifts", []))]
        for i, s in enumerate(strokes):
            if s.index != i:
                raise _bad(f"strokes[{i}].index", s.index, f"must be {i}")
        for i, p in enumerate(plans):
            if p.index != i:
                raise _bad(f"plans[{i}].index", p.index, f"must be {i}")
            if not 0 <= p.stroke < len(strokes):
                raise _bad(f"plans[{i}].stroke", p.stroke, f"must index strokes (0 to {len(strokes) - 1})")
            n = strokes[p.stroke].legs
            if len(p.legs) != n:
                raise _bad(f"plans[{i}].legs", f"{len(p.legs)} legs", f"stroke {p.stroke} has {n}")
        for i, layer in enumerate(layers):
            for j, ps in enumerate(layer.passes):
                if ps.kind != "stroke":
                    continue
                where = f"layers[{i}].passes[{j}]"
                if not 0 <= ps.plan < len(plans):
                    raise _bad(f"{where}.plan", ps.plan, f"must index plans (0 to {len(plans) - 1})")
                stroke = strokes[plans[ps.plan].stroke]
                if not 0 <= ps.start_vertex < max(len(stroke.vertices), 1):
                    raise _bad(
                        f"{where}.start_vertex",
                        ps.start_vertex,
                        f"stroke {stroke.index} has {len(stroke.vertices)} vertices",
                    )
        metrics = r.metrics("metrics")
        metrics.pop("runtime_s", None)
        scene = r.get("scene")
        if not isinstance(scene, dict):
            raise _bad("scene", scene, "must be an object")
        return cls(
            status=r.text("status"),
            planner=r.text("planner"),
            params=r.mapping("params"),
            seed=r.integer("seed"),
            resolution=r.number("resolution"),
            scene=Scene.from_dict(scene, source=source),
            strokes=strokes,
            plans=plans,
            layers=layers,
            shifts=shifts,
            metrics=metrics,
            structure_metrics=[
                r.metrics_of(m, f"structure_metrics[{i}]")
                for i, m in enumerate(r.items("structure_metrics", []))
            ],
            summary=r.mapping("summary", {}),
            options=r.mapping("options", {}),
            setup_s=r.number("setup_s", 0.0),
            runtime_s=r.number("runtime_s", 0.0),
            meta=r.mapping("meta", {}),
        )

    def csv_rows(self) -> list[list[Any]]:
        """toolpath.csv's rows after its header (:data:`CSV_COLUMNS`): per layer and pass in
        print order, the points of each stroke leg in the direction it is printed
        (``stroke`` the stroke, ``structure`` and ``leg`` the structure's leg it comes from,
        ``index`` the point's index in it), and of each travel (``stroke``, ``structure``,
        ``leg`` -1)."""
        rows: list[list[Any]] = []
        for layer in self.layers:
            for j, ps in enumerate(layer.passes):
                if ps.kind == "travel":
                    t = ps.travel
                    pts = [] if t is None else np.asarray(t.points, dtype=np.float64).reshape(-1, 2).tolist()
                    rows += [[layer.index, j, "travel", -1, -1, -1, k, x, y] for k, (x, y) in enumerate(pts)]
                    continue
                stroke = self.stroke_of(ps)
                for k, leg, rev in self.pass_legs(ps):
                    part = stroke.parts[k]
                    pts = np.asarray(leg.points, dtype=np.float64).reshape(-1, 2).tolist()
                    if rev:
                        pts.reverse()
                    rows += [
                        [layer.index, j, "stroke", stroke.index, part.structure, part.leg, i, x, y]
                        for i, (x, y) in enumerate(pts)
                    ]
        return rows

    def metrics_dict(self) -> dict[str, Any]:
        """The content of metrics.json: the whole print's metrics, per structure, per
        layer, per stroke plan (with its legs), the layer shifts and the summary."""
        return _jsonable(
            {
                "format": PRINT_FORMAT,
                "status": self.status,
                "planner": self.planner,
                "params": self.params,
                "seed": self.seed,
                "metrics_form": f"paper metrics on points discretised at {self.resolution:g} mm; "
                "lengths summed over layers",
                "aggregate": {**self.metrics, "runtime_s": self.runtime_s, "setup_s": self.setup_s},
                "structures": [{"index": i, "metrics": m} for i, m in enumerate(self.structure_metrics)],
                "layers": [
                    {"index": x.index, "z": x.z, "status": x.status, "metrics": x.metrics}
                    for x in self.layers
                ],
                "plans": [
                    {
                        "index": p.index,
                        "stroke": p.stroke,
                        "layers": p.layers,
                        "status": p.status,
                        "metrics": p.metrics,
                        "legs": [
                            {
                                "index": leg.index,
                                "status": leg.status,
                                "reason": leg.reason,
                                "cause": leg.cause,
                                "metrics": leg.metrics,
                                "runtime_s": leg.runtime_s,
                            }
                            for leg in p.legs
                        ],
                    }
                    for p in self.plans
                ],
                "shifts": [s.to_dict() for s in self.shifts],
                "summary": self.summary,
            }
        )

    def save(self, out_dir: str | Path) -> dict[str, Path]:
        """Write ``toolpath.json``, ``toolpath.csv`` (:data:`CSV_COLUMNS`) and
        ``metrics.json`` into ``out_dir`` (created); return the paths by name."""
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
            w.writerow(CSV_COLUMNS)
            for row in self.csv_rows():
                w.writerow([repr(v) if isinstance(v, float) else v for v in row])
        return paths

    @classmethod
    def load(cls, path: str | Path) -> PrintResult:
        """Read a print's toolpath.json back (see :meth:`from_dict`)."""
        data, p = _read_json(path)
        return _named(p, lambda: cls.from_dict(data, source=str(p)))


#: The columns of a print's toolpath.csv.
CSV_COLUMNS: tuple[str, ...] = ("layer", "pass", "kind", "stroke", "structure", "leg", "index", "x", "y")


def load_result(path: str | Path) -> PlanResult | PrintResult:
    """Read a toolpath.json of either version: ``beadpath.toolpath/1`` as a
    :class:`~beadpath.toolpath.PlanResult`, :data:`PRINT_FORMAT` as a :class:`PrintResult`;
    :class:`~beadpath.errors.InvalidInputError` naming the file and the field otherwise."""
    data, p = _read_json(path)
    fmt = data.get("format") if isinstance(data, dict) else None
    if fmt == TOOLPATH_FORMAT:
        return _named(p, lambda: PlanResult.from_dict(data, source=str(p)))
    if fmt == PRINT_FORMAT:
        return _named(p, lambda: PrintResult.from_dict(data, source=str(p)))
    got = fmt if isinstance(data, dict) else type(data).__name__
    reason = f"expected {TOOLPATH_FORMAT!r} or {PRINT_FORMAT!r}"
    raise InvalidInputError(
        f"{p}: invalid format = {got!r}: {reason}", field="format", value=repr(got), reason=reason
    )


# --------------------------------------------------------------------------- reading helpers


def _read_json(path: str | Path) -> tuple[Any, Path]:
    from beadpath.io.text import load_json

    p = Path(path)
    return load_json(p, "toolpath", InvalidInputError), p


def _named(p: Path, read: Any) -> Any:
    """``read()``, its errors prefixed with the file (a malformed value never a traceback)."""
    from beadpath.errors import BeadpathError

    try:
        return read()
    except BeadpathError as exc:
        if str(exc).startswith(f"{p}:"):
            raise
        raise InvalidInputError(
            f"{p}: {exc}", field=getattr(exc, "field", None), value=getattr(exc, "value", None)
        ) from None
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as exc:
        raise InvalidInputError(f"{p}: invalid toolpath: {type(exc).__name__}: {exc}") from None


def _bad(field: str, value: Any, reason: str) -> InvalidInputError:
    text = repr(value)
    if len(text) > 80:
        text = text[:77] + "..."
    return InvalidInputError(f"invalid {field} = {text}: {reason}", field=field, value=text, reason=reason)


_MISSING = object()


def _num(v: Any, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise _bad(where, v, "must be a finite number")
    return float(v)


def _int(v: Any, where: str) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise _bad(where, v, "must be an integer")
    return v


def _point(v: Any, where: str) -> tuple[float, float]:
    if not isinstance(v, list) or len(v) != 2:
        raise _bad(where, v, "must be [x, y] (numbers)")
    return (_num(v[0], where), _num(v[1], where))


def _points(v: list[Any], where: str) -> np.ndarray:
    return np.asarray([_point(p, f"{where}[{k}]") for k, p in enumerate(v)], dtype=np.float64).reshape(-1, 2)


def _elements(elements: list[Any], where: str) -> None:
    """Every element an object the one codec reads (named ``where[k]`` when not)."""
    for k, el in enumerate(elements):
        if not isinstance(el, dict):
            raise _bad(f"{where}[{k}]", el, "must be an object")
        element_from_dict(el, f"{where}[{k}]")


def _leg(d: Any, where: str) -> LegResult:
    r = _Reader(d, where)
    for key in ("index", "start", "goal", "status", "reason", "points", "elements", "stats", "runtime_s"):
        r.get(key)
    _int(d["index"], f"{where}.index")
    _point(d["start"], f"{where}.start")
    _point(d["goal"], f"{where}.goal")
    r.text("status")
    r.text("reason")
    _points(r.items("points"), f"{where}.points")
    _elements(r.items("elements"), f"{where}.elements")
    if d.get("metrics") is not None:
        r.metrics("metrics")
    r.mapping("stats")
    r.number("runtime_s")
    if "smooth_s" in d:  # optional keys
        r.number("smooth_s")
    if "cause" in d:
        r.text("cause")
    return LegResult.from_dict(d)


class _Reader:
    """Typed access to one object of toolpath.json, naming ``where.key`` when wrong."""

    def __init__(self, d: Any, where: str) -> None:
        if not isinstance(d, dict):
            raise _bad(
                where or "toolpath",
                type(d).__name__ if not isinstance(d, (list, str)) else d,
                "must be an object",
            )
        self.d = d
        self.where = where

    def field(self, key: str) -> str:
        return f"{self.where}.{key}" if self.where else key

    def get(self, key: str, default: Any = _MISSING) -> Any:
        if key in self.d:
            return self.d[key]
        if default is _MISSING:
            raise InvalidInputError(
                f"invalid {self.field(key)}: missing", field=self.field(key), reason="missing"
            )
        return default

    def integer(self, key: str, default: Any = _MISSING) -> int:
        return _int(self.get(key, default), self.field(key))

    def number(self, key: str, default: Any = _MISSING) -> float:
        return _num(self.get(key, default), self.field(key))

    def flag(self, key: str, default: Any = _MISSING) -> bool:
        v = self.get(key, default)
        if not isinstance(v, bool):
            raise _bad(self.field(key), v, "must be true or false")
        return v

    def text(self, key: str, default: Any = _MISSING) -> str:
        v = self.get(key, default)
        if not isinstance(v, str):
            raise _bad(self.field(key), v, "must be a string")
        return v

    def items(self, key: str, default: Any = _MISSING) -> list[Any]:
        v = self.get(key, default)
        if not isinstance(v, list):
            raise _bad(self.field(key), v, "must be a list")
        return v

    def mapping(self, key: str, default: Any = _MISSING) -> dict[str, Any]:
        v = self.get(key, default)
        if not isinstance(v, dict):
            raise _bad(self.field(key), v, "must be an object")
        return v

    def metrics(self, key: str) -> dict[str, float]:
        return self.metrics_of(self.get(key, {}), self.field(key))

    @staticmethod
    def metrics_of(v: Any, where: str) -> dict[str, float]:
        if not isinstance(v, dict):
            raise _bad(where, v, "must be an object")
        for k, x in v.items():
            if x is not None and (isinstance(x, bool) or not isinstance(x, (int, float))):
                raise _bad(f"{where}.{k}", x, "must be a number or null")
        return _unnull(v)
