"""Export trusts nothing: a toolpath is re-checked exactly against its own scene first.

:func:`load_toolpath` reads a toolpath.json and names the field of anything malformed
(not JSON, wrong types, missing keys, wrong ``format``). :func:`check_toolpath` then
refuses, before any program is written, a toolpath whose exact legs

- have an element that is not a finite line or an arc of finite radius > 0 and finite angles;
- do not join: consecutive elements farther apart than :data:`JOIN_TOLERANCE`;
- do not start and end on their structure vertices (within :data:`JOIN_TOLERANCE`);
- leave the workspace or come closer than the clearance to an obstacle (less
  :data:`CLEARANCE_EPS`), measured by verify's own closed-form geometry
  (:mod:`beadpath.verify.obstacles`), never the planner's.

Every refusal is an :class:`~beadpath.errors.InvalidInputError` naming the leg, the
element index and the value.

A print (``beadpath.toolpath/2``, :func:`check_print`) is checked the same way per stroke
plan (its legs on its stroke's vertices, with the stroke's clearance, against the
obstacles that meet the bands of the plan's layers) and per travel taken (its elements
join its start to its goal, in the workspace, with the travel clearance from the
obstacles that meet its layer's band, extended up by the lift for a lifted travel). The
wet beads are verify's to check (``beadpath verify``).
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import Any

import numpy as np

from beadpath.api import TOOLPATH_FORMAT, PlanResult
from beadpath.errors import BeadpathError, InvalidInputError
from beadpath.io.text import load_json
from beadpath.print_result import PRINT_FORMAT, PrintResult
from beadpath.toolpath import element_from_dict
from beadpath.verify.elements import element_shape
from beadpath.verify.model import VArc
from beadpath.verify.obstacles import ObstacleSet
from beadpath.verify.shapes import Shapes

__all__ = ["CLEARANCE_EPS", "JOIN_TOLERANCE", "check_print", "check_toolpath", "load_toolpath"]

#: Most distance (mm) between consecutive elements of a leg, and between a leg's ends and
#: its structure vertices.
JOIN_TOLERANCE = 1e-9
#: Slack (mm) of the clearance and workspace checks: the core's ``CLEARANCE_EPS``.
CLEARANCE_EPS = 1e-9

_Shape = tuple[tuple[float, float], tuple[float, float], VArc | None]

# The keys a toolpath.json must have, with the JSON types each may take.
_NUMBER = (int, float)
_TOP: dict[str, tuple[type, ...]] = {
    "status": (str,),
    "planner": (str,),
    "params": (dict,),
    "seed": (int,),
    "resolution": _NUMBER,
    "scene": (dict,),
    "metrics": (dict,),
    "setup_s": _NUMBER,
    "legs": (list,),
}
_LEG: dict[str, tuple[type, ...]] = {
    "index": (int,),
    "start": (list,),
    "goal": (list,),
    "status": (str,),
    "reason": (str,),
    "points": (list,),
    "elements": (list,),
    "metrics": (dict, type(None)),
    "stats": (dict,),
    "runtime_s": _NUMBER,
}


def _bad(field: str, value: Any, reason: str) -> InvalidInputError:
    text = repr(value)
    if len(text) > 80:
        text = text[:77] + "..."
    return InvalidInputError(f"invalid {field} = {text}: {reason}", field=field, value=text, reason=reason)


def _require(data: dict[str, Any], spec: dict[str, tuple[type, ...]], where: str) -> None:
    for key, types in spec.items():
        field = f"{where}{key}"
        if key not in data:
            raise InvalidInputError(f"invalid {field}: missing", field=field, reason="missing")
        value = data[key]
        if isinstance(value, bool) or not isinstance(value, types):
            names = " or ".join("null" if t is type(None) else t.__name__ for t in types)
            raise _bad(field, value, f"must be {names}")


def _require_metrics(value: dict[str, Any] | None, field: str) -> None:
    for key, v in (value or {}).items():
        if v is not None and (isinstance(v, bool) or not isinstance(v, _NUMBER)):
            raise _bad(f"{field}.{key}", v, "must be a number or null")


def _require_optional(data: dict[str, Any], spec: dict[str, tuple[type, ...]], where: str) -> None:
    """The keys of ``spec`` that ``data`` has are of their types (a missing one is fine)."""
    present = {k: t for k, t in spec.items() if k in data}
    _require(data, present, where)


def _require_smooth(value: Any) -> None:
    """The optional ``smooth``: null or ``{mode: str, fillet_radius: number or null}``."""
    if value is None:
        return
    if not isinstance(value, dict):
        raise _bad("smooth", value, "must be an object {mode, fillet_radius} or null")
    mode, radius = value.get("mode", "none"), value.get("fillet_radius")
    if not isinstance(mode, str):
        raise _bad("smooth.mode", mode, "must be str")
    if radius is not None and (isinstance(radius, bool) or not isinstance(radius, _NUMBER)):
        raise _bad("smooth.fillet_radius", radius, "must be a number or null")


def _require_point(value: Any, field: str) -> None:
    ok = isinstance(value, list) and len(value) == 2
    if not ok or any(isinstance(v, bool) or not isinstance(v, _NUMBER) for v in value):
        raise _bad(field, value, "must be [x, y] (numbers)")


def load_toolpath(path: str | Path) -> PlanResult | PrintResult:
    """Read a toolpath.json: ``beadpath.toolpath/1`` as a :class:`PlanResult`,
    ``beadpath.toolpath/2`` (a print) as a :class:`PrintResult`; :class:`InvalidInputError`
    naming the file and the field when it is not JSON, has the wrong ``format``, or a key
    is missing or of the wrong type."""
    p = Path(path)
    # unreadable, too big, not UTF-8, not JSON, nested too deeply: named, never a traceback
    data = load_json(p, "toolpath", InvalidInputError)
    try:
        if not isinstance(data, dict):
            raise _bad("toolpath", type(data).__name__, "must be a JSON object")
        if data.get("format") == PRINT_FORMAT:
            return PrintResult.from_dict(data, source=str(p))
        if data.get("format") != TOOLPATH_FORMAT:
            raise _bad("format", data.get("format"), f"expected {TOOLPATH_FORMAT!r} or {PRINT_FORMAT!r}")
        _require(data, _TOP, "")
        _require_smooth(data.get("smooth"))
        _require_metrics(data["metrics"], "metrics")
        for i, leg in enumerate(data["legs"]):
            if not isinstance(leg, dict):
                raise _bad(f"legs[{i}]", leg, "must be an object")
            _require(leg, _LEG, f"legs[{i}].")
            _require_metrics(leg["metrics"], f"legs[{i}].metrics")
            _require_optional(leg, {"smooth_s": _NUMBER, "cause": (str,)}, f"legs[{i}].")
            for key in ("start", "goal"):
                _require_point(leg[key], f"legs[{i}].{key}")
            for k, pt in enumerate(leg["points"]):
                _require_point(pt, f"legs[{i}].points[{k}]")
            for k, el in enumerate(leg["elements"]):  # read by the one codec, as export will
                if not isinstance(el, dict):
                    raise _bad(f"legs[{i}].elements[{k}]", el, "must be an object")
                element_from_dict(el, f"legs[{i}].elements[{k}]")
        return PlanResult.load(p)
    except BeadpathError as exc:
        field = getattr(exc, "field", None)
        raise InvalidInputError(f"{p}: {exc}", field=field, value=getattr(exc, "value", None)) from None
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as exc:
        raise InvalidInputError(f"{p}: invalid toolpath: {type(exc).__name__}: {exc}") from None


def _leg_shapes(leg: Any, where: str | None = None) -> list[tuple[str, _Shape]]:
    """``(field, shape)`` per element of an exact leg (its points as segments without elements)."""
    where = where or f"legs[{leg.index}]"
    if not leg.elements:
        pts = [tuple(map(float, p)) for p in np.asarray(leg.points).tolist()]
        for k, p in enumerate(pts):
            if not all(math.isfinite(v) for v in p):
                raise _bad(f"{where}.points[{k}]", list(p), "must be finite")
        if len(pts) < 2:
            raise _bad(f"{where}.points", len(pts), "an exact leg needs elements or >= 2 points")
        return [(f"{where}.points[{k}]", (a, b, None)) for k, (a, b) in enumerate(itertools.pairwise(pts))]
    out = []
    for j, el in enumerate(leg.elements):
        field = f"{where}.elements[{j}]"
        shape = element_shape(el, field)
        if shape[2] is not None and not shape[2].r > 0:
            raise _bad(f"{field}.radius", el.get("radius"), "an arc needs a finite radius > 0")
        out.append((field, shape))
    return out


def _check_joins(
    leg: Any, goal: tuple[float, float], start: tuple[float, float], shapes, where: str | None = None
) -> None:
    """Consecutive elements join; the leg runs from its structure vertex ``start`` to ``goal``."""
    where = where or f"legs[{leg.index}]"
    first_field, first = shapes[0]
    gap = math.dist(first[0], start)
    if gap > JOIN_TOLERANCE:
        raise _bad(f"{first_field}.start", list(first[0]), f"is {gap:.6g} mm off the leg's vertex {start}")
    for (_, a), (field, b) in itertools.pairwise(shapes):
        gap = math.dist(a[1], b[0])
        if gap > JOIN_TOLERANCE:
            raise _bad(
                f"{field}.start",
                list(b[0]),
                f"leaves a gap of {gap:.6g} mm after the previous element (most {JOIN_TOLERANCE:g} mm)",
            )
    last_field, last = shapes[-1]
    gap = math.dist(last[1], goal)
    if gap > JOIN_TOLERANCE:
        raise _bad(f"{last_field}.end", list(last[1]), f"is {gap:.6g} mm off the leg's vertex {goal}")
    for key, want, got in (("start", start, leg.start), ("goal", goal, getattr(leg, "goal", goal))):
        if math.dist(want, got) > JOIN_TOLERANCE:
            raise _bad(f"{where}.{key}", list(got), f"is not the structure's vertex {list(want)}")


def check_toolpath(result: PlanResult) -> None:
    """Refuse (:class:`InvalidInputError`) a toolpath whose exact legs are malformed, do
    not join, are off their vertices, leave the workspace or cut the clearance (see the
    module doc); return quietly when every exact leg is printable."""
    scene = result.scene
    vertices = scene.structure.legs
    if len(result.legs) != len(vertices):
        raise _bad("legs", f"{len(result.legs)} legs", f"the scene's structure has {len(vertices)}")
    fields: list[str] = []
    shapes: list[_Shape] = []
    for i, leg in enumerate(result.legs):
        if leg.index != i:
            raise _bad(f"legs[{i}].index", leg.index, f"must be {i}")
        if leg.status != "exact":
            continue
        mine = _leg_shapes(leg)
        a, b = vertices[i]
        _check_joins(leg, (float(b[0]), float(b[1])), (float(a[0]), float(a[1])), mine)
        fields += [f for f, _ in mine]
        shapes += [s for _, s in mine]
    if not shapes:
        return
    found = Shapes.of(shapes)
    w, h = scene.workspace.width, scene.workspace.height
    out = np.max(found.boxes() * [-1, -1, 1, 1] - [0, 0, w, h], axis=1)
    k = int(np.argmax(out))
    if out[k] > CLEARANCE_EPS:
        reason = f"leaves the workspace [0, {w:g}] x [0, {h:g}] by {out[k]:.6g} mm"
        raise _bad(fields[k], _describe(shapes[k]), reason)
    c = scene.effective_clearance
    obstacles = ObstacleSet.from_scene(scene)
    near = obstacles.nearest(found, reach=c + CLEARANCE_EPS)
    bad = np.flatnonzero((near.distance < c - CLEARANCE_EPS) | (near.distance <= 0))
    if len(bad):
        k = int(bad[0])
        d = float(near.distance[k])
        raise _bad(
            fields[k],
            _describe(shapes[k]),
            f"comes {d:.6g} mm from {obstacles.name(int(near.index[k]))}; the clearance is {c:g} mm",
        )


def _describe(shape: _Shape) -> str:
    """A shape in a message: ``line (x0, y0) -> (x1, y1)`` or ``arc ...``."""
    (x0, y0), (x1, y1), arc = shape
    if arc is None:
        return f"line ({x0:.6g}, {y0:.6g}) -> ({x1:.6g}, {y1:.6g})"
    ends = f"from ({x0:.6g}, {y0:.6g}) to ({x1:.6g}, {y1:.6g})"
    return f"arc centre ({arc.cx:.6g}, {arc.cy:.6g}) r {arc.r:.6g} {ends}"


def _band_key(scene: Any, band: tuple[float, float]) -> tuple[bool, ...]:
    """Which of the scene's sources meet the heights ``band`` (ranges closed; a source
    without a range meets every band): the obstacle set's key."""
    return tuple(
        src.z is None or not (src.z[1] < band[0] or src.z[0] > band[1]) for src in scene.obstacles.sources
    )


def _band_obstacles(scene: Any, key: tuple[bool, ...], band: tuple[float, float]) -> tuple[ObstacleSet, str]:
    """The obstacles of ``scene`` whose sources ``key`` keeps, and a note for messages."""
    obs = scene.obstacles
    if all(key):
        return ObstacleSet.from_scene(scene), ""
    lists = ("circles", "polygons", "regions", "polylines", "rasters")
    masks = {k: np.ones(len(getattr(obs, k)), bool) for k in lists}
    for src, keep in zip(obs.sources, key, strict=True):
        if not keep:
            masks[src.kind][src.first : src.first + src.count] = False
    kept = {k: [x for x, m in zip(getattr(obs, k), masks[k], strict=True) if m] for k in lists}
    copy = scene.model_copy(update={"obstacles": obs.model_copy(update={**kept, "sources": []})})
    note = f" (numbered among the obstacles meeting z [{band[0]:g}, {band[1]:g}])"
    return ObstacleSet.from_scene(copy), note


class _Clear:
    """Shapes to check for the workspace and their clearance, grouped by the obstacles
    that meet their bands, checked all at once (:meth:`check`)."""

    def __init__(self, scene: Any) -> None:
        self.scene = scene
        self.groups: dict[
            tuple[bool, ...], tuple[tuple[float, float], list[_Shape], list[str], list[float]]
        ] = {}

    def add(
        self, shapes: list[_Shape], fields: list[str], clearance: float, band: tuple[float, float]
    ) -> None:
        key = _band_key(self.scene, band)
        group = self.groups.setdefault(key, (band, [], [], []))
        group[1].extend(shapes)
        group[2].extend(fields)
        group[3].extend([clearance] * len(shapes))

    def check(self) -> None:
        scene = self.scene
        w, h = scene.workspace.width, scene.workspace.height
        for _band, shapes, fields, _c in self.groups.values():
            if not shapes:
                continue
            found = Shapes.of(shapes)
            out = np.max(found.boxes() * [-1, -1, 1, 1] - [0, 0, w, h], axis=1)
            k = int(np.argmax(out))
            if out[k] > CLEARANCE_EPS:
                reason = f"leaves the workspace [0, {w:g}] x [0, {h:g}] by {out[k]:.6g} mm"
                raise _bad(fields[k], _describe(shapes[k]), reason)
        for key, (band, shapes, fields, clearances) in self.groups.items():
            if not shapes:
                continue
            obstacles, note = _band_obstacles(scene, key, band)
            if not len(obstacles):
                continue
            c = np.asarray(clearances)
            near = obstacles.nearest(Shapes.of(shapes), reach=float(c.max()) + CLEARANCE_EPS)
            bad = np.flatnonzero((near.distance < c - CLEARANCE_EPS) | (near.distance <= 0))
            if len(bad):
                k = int(bad[0])
                d = float(near.distance[k])
                raise _bad(
                    fields[k],
                    _describe(shapes[k]),
                    f"comes {d:.6g} mm from {obstacles.name(int(near.index[k]))}{note}; "
                    f"the clearance is {c[k]:g} mm",
                )


def _travel_shapes(t: Any, where: str) -> list[tuple[str, _Shape]]:
    """``(field, shape)`` per element of a travel, checked to run from its start to its goal."""

    class _Leg:
        elements = t.elements
        points = t.points
        start = t.start
        goal = t.goal

    if not t.elements and len(t.points) < 2:
        shapes = [(f"{where}.points", (t.start, t.goal, None))] if t.start != t.goal else []
    else:
        shapes = _leg_shapes(_Leg, where)
    if shapes:
        _check_joins(_Leg, t.goal, t.start, shapes, where)
    return shapes


def _travel_clearance(result: PrintResult) -> float | None:
    travel = (result.options or {}).get("travel")
    v = travel.get("clearance") if isinstance(travel, dict) else None
    if isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) and v >= 0:
        return float(v)
    if hasattr(result.scene, "travel_clearance") and result.scene.is_print():
        return float(result.scene.travel_clearance())
    return None


def check_print(result: PrintResult) -> None:
    """Refuse (:class:`InvalidInputError` naming ``plans[p].legs[k]...`` or
    ``layers[i].passes[j].travel...``) a print whose printed stroke plans or travels are
    malformed, do not join, are off their vertices, leave the workspace or cut their
    clearance from the obstacles of their layers (see the module doc)."""
    from beadpath.export.program import lift_height

    scene = result.scene
    bands = {x.index: x.band for x in result.layers}
    for i, layer in enumerate(result.layers):
        for j, p in enumerate(layer.passes):
            if p.kind != "stroke":
                continue
            where = f"layers[{i}].passes[{j}].plan"
            if not 0 <= p.plan < len(result.plans):
                raise _bad(where, p.plan, f"must index plans (0 to {len(result.plans) - 1})")
            plan = result.plans[p.plan]
            if layer.index not in plan.layers:
                raise _bad(
                    where,
                    p.plan,
                    f"plan {p.plan} was planned for layers {plan.layers}, not layer {layer.index}",
                )
    structures = scene.print_structures() if hasattr(scene, "print_structures") else []
    for si, stroke in enumerate(result.strokes):
        for k, part in enumerate(stroke.parts):
            where = f"strokes[{si}].parts[{k}]"
            if not structures:
                break
            if not 0 <= part.structure < len(structures):
                raise _bad(
                    f"{where}.structure", part.structure, f"the scene has {len(structures)} structures"
                )
            legs = len(structures[part.structure].legs)
            if not 0 <= part.leg < legs:
                raise _bad(f"{where}.leg", part.leg, f"structure {part.structure} has {legs} legs")
    used = {p.plan for x in result.layers for p in x.passes if p.kind == "stroke"}
    clear = _Clear(scene)
    for pi in sorted(used):
        plan = result.plans[pi]
        stroke = result.strokes[plan.stroke]
        v = stroke.vertices
        fields: list[str] = []
        shapes: list[_Shape] = []
        for k, leg in enumerate(plan.legs):
            if leg.status != "exact":
                continue
            where = f"plans[{pi}].legs[{k}]"
            mine = _leg_shapes(leg, where)
            a, b = v[k], v[(k + 1) % len(v)]
            _check_joins(leg, (float(b[0]), float(b[1])), (float(a[0]), float(a[1])), mine, where)
            fields += [f for f, _ in mine]
            shapes += [sh for _, sh in mine]
        mine_bands = [bands[i] for i in plan.layers if i in bands] or list(bands.values())
        band = (min(b[0] for b in mine_bands), max(b[1] for b in mine_bands))
        clear.add(shapes, fields, stroke.clearance, band)
    lift = lift_height(result)
    c = _travel_clearance(result)
    if c is None:
        c = scene.effective_clearance
    for i, layer in enumerate(result.layers):
        for j, p in enumerate(layer.passes):
            if p.kind != "travel" or p.travel is None or p.travel.status != "exact":
                continue
            where = f"layers[{i}].passes[{j}].travel"
            mine = _travel_shapes(p.travel, where)
            band = (layer.band[0], layer.band[1] + (lift if p.travel.lift else 0.0))
            clear.add([sh for _, sh in mine], [f for f, _ in mine], c, band)
    clear.check()
