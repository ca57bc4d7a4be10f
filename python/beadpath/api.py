"""The Python API: plan a scene, list the planners and options, search a raw occupancy grid.

Thin over :mod:`beadpath._core`: values are converted and wrapped in typed dataclasses;
planning, geometry, metrics, defaults and value rules all live in the core. The result
model is :mod:`beadpath.toolpath` (its names are re-exported here).
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from beadpath import _core
from beadpath.errors import InvalidInputError, ResourceLimitError
from beadpath.primitives import core_ids, core_inputs
from beadpath.scene import Scene, check_seed
from beadpath.toolpath import TOOLPATH_FORMAT, Elements, LegResult, PlanResult, Toolpath

if TYPE_CHECKING:  # imported where a print is planned: a plan's start-up skips it
    from beadpath.print_result import PrintResult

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


@dataclass(frozen=True)
class OptionInfo:
    """A structure-level option of :func:`plan` (``resolution``, ``turn_tolerance``,
    ``fillet_radius``, ``time_limit``): its default rule in words (``the bead width``),
    the smallest value (excluded when ``min_exclusive``) and its doc (unit)."""

    name: str
    default: str
    min: float
    min_exclusive: bool
    doc: str


def option_specs() -> list[OptionInfo]:
    """The structure-level options of :func:`plan`, as the core states and applies them."""
    return [OptionInfo(**d) for d in _core.option_specs()]


def metric_names() -> tuple[str, ...]:
    """The metric names (DESIGN section 3) in the order of every metrics dict."""
    return tuple(_core.metric_names())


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
    if not isinstance(value, bool) and isinstance(value, (int, float, np.integer, np.floating)):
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


def _renumber(reason: str, ids: np.ndarray | None) -> str:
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


def _plan_result(scene: Scene, raw: tuple[Any, ...], seed: int, ids: np.ndarray | None) -> PlanResult:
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
    # The binding made these objects (floats, (x, y) tuples, str, (k, 2) float64 arrays,
    # fresh dicts) for this call alone: used as they are, no conversions. Each leg is
    # LegResult's fields after ``index``, in order; the elements are packed rows,
    # decoded when first read.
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
        if k is None or k != int(k) or not 0 <= k <= 16:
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


def _flag(field: str, value: Any) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise InvalidInputError.of(field, repr(value), "must be True or False")
    return bool(value)


def _name(field: str, value: Any) -> str:
    if not isinstance(value, str):
        raise InvalidInputError.of(field, repr(value), "must be a name (a string)")
    return value


def _occupancy(occupancy: Any) -> np.ndarray:
    """``occupancy`` as a C-contiguous bool array, its shape, size and dtype checked
    before anything is copied: bool, or integers / floats that are all 0 or 1."""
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
    return not isinstance(v, (bool, np.bool_)) and isinstance(v, (int, np.integer)) and -(2**63) <= v < 2**63


def _grid_result(raw: dict[str, Any]) -> GridPathResult:
    cells = raw["cells"]
    return GridPathResult(
        status=raw["status"],
        cells=None if cells is None else np.asarray(cells, dtype=np.int64).reshape(-1, 2),
        cost=float(raw["cost"]),
        expansions=int(raw["expansions"]),
        reason=raw["reason"],
    )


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
