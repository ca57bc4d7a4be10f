"""The Python API: plan a scene, list the planners and options, search a raw occupancy grid.

Thin over :mod:`beadpath._core`: values are converted and wrapped in typed dataclasses;
planning, geometry, metrics, defaults and value rules all live in the core. The result
model is :mod:`beadpath.toolpath` (its names are re-exported here).
"""

from __future__ import annotations

import re
import time
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from beadpath import _core
from beadpath._lazy import lazy_getattr
from beadpath.errors import InvalidInputError, ResourceLimitError
from beadpath.primitives import core_ids, core_inputs
from beadpath.scalars import is_flag, is_real
from beadpath.scene import Scene, check_seed
from beadpath.toolpath import TOOLPATH_FORMAT, Elements, LegResult, PlanResult, Toolpath

if TYPE_CHECKING:  # imported where used: a plan's start-up skips numpy and the print's result
    import numpy as np

    from beadpath.grids import MAX_GRID_CELLS, GridMap, GridPathResult, grid_path
    from beadpath.print_result import PrintResult
    from beadpath.registry import OptionInfo, ParamInfo, PlannerInfo, metric_names, option_specs, planners

#: The names this module gives from the modules that define them, imported on first use
#: (PEP 562): a plan's start-up builds neither the registry's classes nor the grids'.
_ELSEWHERE = {
    "ParamInfo": "beadpath.registry",
    "PlannerInfo": "beadpath.registry",
    "OptionInfo": "beadpath.registry",
    "planners": "beadpath.registry",
    "option_specs": "beadpath.registry",
    "metric_names": "beadpath.registry",
    "GridPathResult": "beadpath.grids",
    "GridMap": "beadpath.grids",
    "grid_path": "beadpath.grids",
    "MAX_GRID_CELLS": "beadpath.grids",
}

__all__ = [
    "MAX_GRID_CELLS",
    "MAX_PASSES",
    "MAX_POINTS",
    "TOOLPATH_FORMAT",
    "Elements",
    "GridMap",
    "GridPathResult",
    "LegResult",
    "OptionInfo",
    "ParamInfo",
    "PlanResult",
    "PlannerInfo",
    "Toolpath",
    "grid_path",
    "metric_names",
    "option_specs",
    "plan",
    "plan_print",
    "planners",
]


__getattr__ = lazy_getattr("beadpath.api", _ELSEWHERE, globals())


# --------------------------------------------------------------------------- planning


def _float_params(params: dict[str, Any]) -> dict[str, float]:
    out = {}
    for name, value in params.items():
        number = None if isinstance(value, bool) else _float_or_none(value)
        if number is None:
            raise InvalidInputError.of(name, repr(value), "must be a number")
        out[name] = number
    return out


def _float_or_none(value: Any) -> float | None:
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def _number(name: str, value: Any, *, lenient: bool = True) -> float | None:
    """``value`` as a float (``None`` stays ``None``); a non-number names the option.
    ``lenient`` also takes what ``float()`` reads (``"5"``), as these options always have."""
    if value is None:
        return None
    if is_real(value):
        return float(value)
    number = _float_or_none(value) if lenient else None
    if number is None:
        raise InvalidInputError.of(name, repr(value), "must be a number")
    return number


#: Most stroke passes of a print (every structure once per layer it is printed in; the
#: core's ``print::MAX_PASSES``): the result holds a pass, and a travel, for each.
MAX_PASSES = 1_000_000

#: Most points of one leg's ``points`` polyline (arcs discretised at the resolution).
MAX_POINTS = 1_000_000


def _resolution(scene: Scene, resolution: float | None) -> float | None:
    """Refuse a resolution so fine that a leg's points could exceed :data:`MAX_POINTS`:
    a leg is taken to run up to twice the workspace's half-perimeter along arcs."""
    if resolution is None or not resolution > 0 or resolution != resolution:
        return resolution  # the core names a value that is not > 0 (or not finite)
    reach = 2.0 * (scene.workspace.width + scene.workspace.height)
    finest = reach / MAX_POINTS
    if resolution < finest:
        raise ResourceLimitError.of(
            "resolution",
            f"{resolution:g}",
            f"a leg could have {reach / resolution:,.0f} points, over the limit of {MAX_POINTS:,} "
            f"for a {scene.workspace.width:g} x {scene.workspace.height:g} workspace; "
            f"use resolution >= {finest:.3g} mm",
        )
    return resolution


def _leg_options(
    scene: Scene, planner: Any, seed: Any, resolution: Any, smooth: Any
) -> tuple[int, float | None, str]:
    """The options every plan checks first: the planner's name, the seed, the resolution
    (against the workspace) and the smoothing mode (``None`` is ``none``)."""
    _name("planner", planner)
    seed = check_seed("seed", seed)
    res_in = _resolution(scene, _number("resolution", resolution))
    mode = "none" if smooth is None else smooth
    if not isinstance(mode, str):
        raise InvalidInputError.of("smooth", repr(mode), "must be one of none, shortcut, fillet, both")
    return seed, res_in, mode


_OBSTACLE_NUMBER = re.compile(r"\bobstacle (\d+)\b")


def _renumber(reason: str, ids: Sequence[int] | None) -> str:
    """``reason`` with the core's obstacle numbers as the scene's ids (see
    :func:`beadpath.primitives.core_ids`); as it is when they agree."""
    if ids is None or not reason:
        return reason
    return _OBSTACLE_NUMBER.sub(lambda m: f"obstacle {int(ids[int(m.group(1))])}", reason)


def plan(
    scene: Scene,
    planner: str = "astar",
    *,
    seed: int = 0,
    resolution: float | None = None,
    turn_tolerance: float | None = None,
    time_limit: float | None = None,
    smooth: str | None = None,
    fillet_radius: float | None = None,
    check_overlap: bool = True,
    avoid_beads: bool = False,
    **params: Any,
) -> PlanResult | PrintResult:
    """Plan every leg of ``scene``'s structure with a registered planner; for a print
    (a scene with ``structures:`` or ``print:``) this is :func:`plan_print` (the bead
    checks always on) and the result a :class:`PrintResult`.

    ``params`` are the planner's parameters (see :func:`planners`; unset ones take their
    defaults). ``seed`` seeds randomised planners (each leg gets a seed mixed from it).
    ``resolution`` (mm, default the bead width) discretises arcs for the paper's metrics;
    ``turn_tolerance`` (deg, default 1e-6) is the heading change that counts as a turn; ``time_limit``
    (s) bounds each leg. ``smooth`` (``none`` / ``shortcut`` / ``fillet`` / ``both``;
    default none) smooths each exact leg after planning, re-checked exactly so it stays
    clear: greedy shortcuts, then fillet arcs of radius >= ``fillet_radius`` (mm, default
    half the bead width) where they fit (``min_radius`` is the ``tangent`` planner's own
    parameter, not the fillet radius). The defaults are the core's (:func:`option_specs`).
    With ``check_overlap`` (default), a leg whose bead (the path swept by the bead width)
    crosses or overlaps bead printed elsewhere in the structure is ``failed`` with cause
    ``self_crossing`` (``False``: each leg alone, as the paper's framework plans them).
    With ``avoid_beads`` (default ``False``), each leg is planned around the beads of the
    legs printed before it, so their centre lines keep the bead width apart outside the
    joint zones (docs/beads.md); a leg that cannot is ``infeasible`` (or ``failed``) with
    cause ``self_crossing``. It implies the overlap check.
    A leg without a path is a status, not an exception; bad input raises
    :class:`beadpath.errors.InvalidInputError` (or a subclass) naming the field. Ctrl-C
    stops the plan (``KeyboardInterrupt``).

    >>> import beadpath as bp
    >>> r = bp.plan(bp.Scene.paper("open", "periodic", 9), "astar", grid_size=10)
    >>> r.status
    'exact'
    """
    if not isinstance(scene, Scene):
        raise InvalidInputError.of("scene", type(scene).__name__, "expected a beadpath.Scene")
    if scene.is_print():
        return plan_print(
            scene,
            planner,
            seed=seed,
            resolution=resolution,
            turn_tolerance=turn_tolerance,
            time_limit=time_limit,
            smooth=smooth,
            fillet_radius=fillet_radius,
            **params,
        )
    seed, res_in, mode = _leg_options(scene, planner, seed, resolution, smooth)
    plain = scene.is_plain()
    circles, polygons, site = (
        (scene.obstacles.circles, scene.obstacles.polygons, None) if plain else core_inputs(scene)
    )
    raw = _core.plan(
        scene.workspace.width,
        scene.workspace.height,
        scene.effective_clearance,
        scene.bead_width,
        # the validated lists, read by the core as they are (no arrays to build first);
        # a site's regions, polylines and rasters are lowered by the core (`site`)
        circles,
        polygons,
        scene.structure.vertices,
        scene.structure.closed,
        planner,
        _float_params(params),
        seed,
        res_in,
        _number("turn_tolerance", turn_tolerance),
        _number("time_limit", time_limit),
        mode,
        _number("fillet_radius", fillet_radius, lenient=False),
        bool(check_overlap),
        _flag("avoid_beads", avoid_beads),
        site,
    )
    return _plan_result(scene, raw, seed, None if plain else core_ids(scene))


def _plan_result(scene: Scene, raw: tuple[Any, ...], seed: int, ids: Sequence[int] | None) -> PlanResult:
    """The :class:`PlanResult` of the binding's answer to a structure plan (``_core.plan``,
    ``_core.Site.plan``): obstacle numbers in reasons made the scene's ids by ``ids``."""
    (
        status,
        planner_name,
        params_out,
        setup_s,
        smooth_out,
        res,
        radius,
        metrics,
        raw_legs,
        tp_points,
        tp_packed,
    ) = raw
    # The binding made these objects (floats, (x, y) tuples, str, (k, 2) float64 rows,
    # fresh dicts) for this call alone: used as they are, no conversions. Each leg is
    # LegResult's fields after ``index``, in order; the elements are packed rows,
    # decoded when first read. ``_core.plan``'s rows are buffers, made numpy arrays
    # when first read (``toolpath.PointRows``), a ``Site``'s are arrays.
    legs = [
        LegResult(
            i, start, goal, st, _renumber(why, ids), points, Elements(packed), m, stats, t, t_smooth, cause
        )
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
        radius,
        _toolpath=(tp_points, tp_packed),
    )


def _flag(field: str, value: Any) -> bool:
    if not is_flag(value):
        raise InvalidInputError.of(field, repr(value), "must be True or False")
    return bool(value)


def _name(field: str, value: Any) -> str:
    if not isinstance(value, str):
        raise InvalidInputError.of(field, repr(value), "must be a name (a string)")
    return value


# --------------------------------------------------------------------------- prints


def plan_print(
    scene: Scene,
    planner: str = "tangent",
    *,
    seed: int = 0,
    resolution: float | None = None,
    turn_tolerance: float | None = None,
    time_limit: float | None = None,
    smooth: str | None = None,
    fillet_radius: float | None = None,
    **params: Any,
) -> PrintResult:
    """Plan a print: every structure of ``scene`` in every one of its layers, in an order
    and with the travels between strokes (``docs/print.md``).

    The scene's ``print:`` section says how (layers, layer mode, order, joining, seams,
    travels); the options are :func:`plan`'s. Every leg is planned around the obstacles
    that meet its layers and around the beads printed before it in its layer (the rule
    of ``docs/beads.md``, between strokes too); travels are planned exactly (``tangent``)
    around the obstacles and the wet beads, or lifted over the beads. A part without a
    clear path is a status, not an exception.

    >>> import beadpath as bp
    >>> scene = bp.Scene.from_dict({"workspace": {"width": 400, "height": 300},
    ...     "structures": [{"kind": "open", "vertices": [[50, 50], [350, 50]]},
    ...                    {"kind": "open", "vertices": [[350, 250], [50, 250]]}],
    ...     "print": {"layers": 3}})
    >>> r = bp.plan_print(scene)
    >>> r.status, len(r.layers), r.summary["after_join"]["starts"]
    ('exact', 3, 6)
    """
    import numpy as np

    from beadpath.primitives import layer_groups

    if not isinstance(scene, Scene):
        raise InvalidInputError.of("scene", type(scene).__name__, "expected a beadpath.Scene")
    seed, res_in, mode = _leg_options(scene, planner, seed, resolution, smooth)
    options = scene.print_options()
    structures = scene.print_structures()
    layers = scene.layer_count()
    passes = sum(len(s.layer_range) for s in structures)
    if passes > MAX_PASSES:
        raise ResourceLimitError.of(
            "structures[*].layers",
            f"{len(structures):,} structures",
            f"{passes:,} stroke passes (structures times their layers), over the limit of {MAX_PASSES:,}",
        )
    lift = scene.lift_height()
    groups = layer_groups(scene, layers, lift)
    # the obstacle sets the core plans among: each distinct mask once
    sets: list[dict[str, np.ndarray]] = []
    keys: dict[bytes, int] = {}

    def index_of(mask: dict[str, np.ndarray]) -> int:
        key = b"".join(np.packbits(m).tobytes() + len(m).to_bytes(8, "little") for m in mask.values())
        if key not in keys:
            keys[key] = len(sets)
            sets.append(mask)
        return keys[key]

    print_group = [0] * layers
    travel_groups = [0] * layers
    layer_masks: list[dict[str, np.ndarray]] = [{}] * layers
    for g in groups:
        t = index_of(g.travel_kept)
        for k in g.layers:
            layer_masks[k] = g.kept
            travel_groups[k] = t
    each = options["layer_mode"] == "each"
    core_structures = []
    for s in structures:
        span = list(s.layer_range)
        if each:
            sgroups = [index_of(layer_masks[k]) for k in span]
        else:  # one set for all its layers: every obstacle that meets any of them
            first = layer_masks[span[0]]
            union = {kind: np.logical_or.reduce([layer_masks[k][kind] for k in span]) for kind in first}
            sgroups = [index_of(union)] * len(span)
        for k, g in zip(span, sgroups, strict=True):
            print_group[k] = g
        width = float(s.bead_width)
        clearance = scene.clearance if scene.clearance is not None else width / 2
        core_structures.append((s.vertices, s.closed, width, float(clearance), span[0], len(span), sgroups))
    envs = [core_inputs(scene, mask) for mask in sets]
    seam: Any = options["seam"]
    if seam == "vertex":
        seam = int(options["seam_vertex"])
    t0 = time.perf_counter()
    raw = _core.plan_print(
        scene.workspace.width,
        scene.workspace.height,
        envs,
        travel_groups,
        core_structures,
        planner,
        _float_params(params),
        float(scene.bead_width),
        seed,
        res_in,
        _number("turn_tolerance", turn_tolerance),
        _number("time_limit", time_limit),
        mode,
        _number("fillet_radius", fillet_radius, lenient=False),
        options["order"] == "given",
        bool(options["join"]),
        seam,
        options["travel"]["lift"],
        float(scene.travel_clearance()),
        options["max_layer_shift"],
    )
    runtime = time.perf_counter() - t0
    return _print_result(scene, raw, sets, travel_groups, seed, runtime)


def _print_result(
    scene: Scene,
    raw: dict[str, Any],
    sets: list[dict[str, np.ndarray]],
    travel_groups: list[int],
    seed: int,
    runtime: float,
) -> PrintResult:
    """The :class:`PrintResult` of the binding's answer (obstacle numbers in reasons made
    the scene's ids, per obstacle set)."""
    from beadpath.print_result import (
        Layer,
        LayerShift,
        Pass,
        PrintResult,
        Stroke,
        StrokePart,
        StrokePlan,
        Travel,
    )

    ids = [core_ids(scene, mask) for mask in sets]
    strokes = [
        Stroke(
            index=i,
            vertices=[(float(x), float(y)) for x, y in s["vertices"].tolist()],
            closed=bool(s["closed"]),
            parts=[StrokePart(int(a), int(b), bool(c)) for a, b, c in s["parts"]],
            bead_width=float(s["bead_width"]),
            clearance=float(s["clearance"]),
            first_layer=int(s["first_layer"]),
            layers=int(s["layers"]),
        )
        for i, s in enumerate(raw["strokes"])
    ]
    plans = []
    for i, p in enumerate(raw["plans"]):
        g = ids[p["group"]]
        legs = [
            LegResult(j, start, goal, st, _renumber(why, g), pts, Elements(packed), m, stats, t, ts, cause)
            for j, (start, goal, st, why, pts, packed, m, stats, t, ts, cause) in enumerate(p["legs"])
        ]
        plans.append(StrokePlan(i, int(p["stroke"]), list(p["layers"]), p["status"], legs, p["metrics"]))
    layers = []
    for k, lay in enumerate(raw["layers"]):
        passes = []
        for item in lay["passes"]:
            if item[0] == "stroke":
                _, plan_index, start_vertex, back = item
                passes.append(
                    Pass("stroke", plan=int(plan_index), start_vertex=int(start_vertex), reversed=bool(back))
                )
            else:
                _, start, goal, st, why, cause, lift, pts, packed, length = item
                travel = Travel(
                    start,
                    goal,
                    st,
                    _renumber(why, ids[travel_groups[k]]),
                    cause,
                    bool(lift),
                    list(Elements(packed)),
                    pts,
                    float(length),
                )
                passes.append(Pass("travel", travel=travel))
        metrics = {
            **lay["metrics"],
            "travel_length": float(lay["travel_length"]),
            "travels": int(lay["travels"]),
            "lifts": int(lay["lifts"]),
            "starts": sum(1 for p in passes if p.kind == "stroke"),
        }
        layers.append(Layer(k, scene.layer_z(k), scene.layer_band(k), lay["status"], passes, metrics))
    shifts = []
    for stroke, leg, layer, shift, limit in raw["shifts"]:
        part = strokes[stroke].parts[leg]
        shifts.append(LayerShift(stroke, leg, part.structure, part.leg, layer, float(shift), float(limit)))
    travel_length = sum(lay.metrics["travel_length"] for lay in layers)
    metrics = {
        **raw["metrics"],
        "travel_length": travel_length,
        "travels": sum(lay.metrics["travels"] for lay in layers),
        "lifts": sum(lay.metrics["lifts"] for lay in layers),
        "starts": sum(lay.metrics["starts"] for lay in layers),
        "strokes": len(strokes),
    }
    after = {**raw["after_join"], "travel_length": travel_length}
    summary = {"before_join": raw["before_join"], "after_join": after, "order": list(raw["order"])}
    setup_s = float(raw["setup_s"])
    return PrintResult(
        status=raw["status"],
        planner=raw["planner"],
        params=raw["params"],
        seed=int(seed),
        resolution=float(raw["resolution"]),
        scene=scene,
        strokes=strokes,
        plans=plans,
        layers=layers,
        shifts=shifts,
        metrics=metrics,
        structure_metrics=list(raw["structure_metrics"]),
        summary=summary,
        options=scene.print_options(),
        setup_s=setup_s,
        runtime_s=runtime,
        meta={"smooth": raw["smooth"], "fillet_radius": raw["fillet_radius"]},
    )
