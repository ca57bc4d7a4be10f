"""The neutral print program: a toolpath turned into layers of print and travel moves.

Every exporter renders the same :class:`PrintProgram`, so G-code, RAPID, KRL and the
print-points describe the same motion. Arcs stay arcs (for G2/G3, MoveC, CIRC) or become
*circumscribed* polylines: the first and last vertex lie on the arc, the others
outside it by at most ``arc_tolerance``, so every polyline segment is tangent to the arc
and never comes closer to the arc's centre than the arc itself (a tangent toolpath
keeps its clearance exactly).

A one-structure plan (:class:`~beadpath.toolpath.PlanResult`) is laid out in the
settings' layers (:func:`build_program`). A print (:class:`~beadpath.print_result.PrintResult`,
``beadpath.toolpath/2``) brings its own layers: every layer at its ``z``, its passes in
order (each stroke rotated or reversed as its :class:`~beadpath.print_result.Pass` says,
each travel at the layer's z, or lifted by the plan's ``lift_height``: rise, move,
descend), the pump stopping at every stroke's end and starting at every stroke's start
(:func:`build_print_program`). The plan's layers and heights win over the settings';
a setting given explicitly that contradicts them is an error naming it.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from beadpath.errors import InvalidInputError
from beadpath.export.settings import PrintSettings
from beadpath.print_result import PRINT_FORMAT, Pass, PrintResult
from beadpath.toolpath import Arc, LegResult, Line, PlanResult

__all__ = [
    "Arc",
    "Move",
    "PrintProgram",
    "arc_polyline",
    "build_print_program",
    "build_program",
    "plan_settings_conflicts",
    "toolpath_elements",
]

_GAP = 1e-6  # mm: element ends farther apart than this are a discontinuity


@dataclass(frozen=True)
class Move:
    """One motion. ``start`` is ``None`` for the first move (position unknown before it).

    ``kind`` ``print`` extrudes, ``travel`` does not. ``arc`` is set for a planar arc at
    ``end[2]``; otherwise the move is straight. ``layer`` is 0-based; ``leg`` is the
    structure's leg index, or -1 for a travel that belongs to no leg. In a print,
    ``stroke`` and ``structure`` say which stroke and structure a printing move belongs
    to (-1 otherwise). A travel with ``start == end`` is a pump stop between two strokes
    that meet (no motion).
    """

    kind: Literal["print", "travel"]
    start: tuple[float, float, float] | None
    end: tuple[float, float, float]
    layer: int
    leg: int
    arc: Arc | None = None
    stroke: int = -1
    structure: int = -1

    @property
    def xy_length(self) -> float:
        """Length of the move's projection on the XY plane (mm)."""
        if self.arc is not None:
            return self.arc.length
        if self.start is None:
            return 0.0
        return math.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1])


@dataclass
class PrintProgram:
    """A toolpath laid out in layers, with the resolved print values.

    For a print, ``layer_zs`` holds each layer's z and ``areas`` each stroke's bead area
    (its own bead width x the layer height), ``note`` says where the layers come from."""

    settings: PrintSettings
    result: PlanResult | PrintResult
    #: The moves: a :class:`~beadpath.export.table.MoveRows` over the packed table when
    #: built by the core, or a list.
    moves: Sequence[Move]
    layers: int
    layer_height: float
    bead_width: float
    bead_area: float
    feed_area: float
    toolpath_length: float
    safe_z: float
    top_z: float
    meta: dict[str, Any] = field(default_factory=dict)
    layer_zs: dict[int, float] = field(default_factory=dict)
    areas: dict[int, float] = field(default_factory=dict)
    note: str = ""
    #: What the process adds between moves (:func:`beadpath.export.events.apply_process`):
    #: ``events[i]`` happen before move ``i`` (``len(moves)``: after the last).
    events: dict[int, list[Any]] = field(default_factory=dict)
    #: The nozzle's heading about z at each move's end (deg, unwound), when it follows the
    #: path's tangent; None otherwise.
    headings: list[float] | None = None
    #: Each move's speed (mm/s) when the flow is matched to the motion profile; None otherwise.
    speeds: list[float] | None = None
    #: Notes for the operator (a bead that does not fit the nozzle, layer times), written
    #: into the program's header and printed by ``beadpath export``.
    notes: list[str] = field(default_factory=list)
    #: The program's timing (:class:`~beadpath.export.timing.ProgramTiming`) once the
    #: process is applied.
    timing: Any = None
    #: The moves packed for the core (:func:`beadpath.export.table.program_table`):
    #: ``(moves list, its length, table)``, rebuilt when ``moves`` changes.
    packed: Any = field(default=None, repr=False, compare=False)

    @property
    def is_print(self) -> bool:
        """True for a print (``beadpath.toolpath/2``)."""
        return isinstance(self.result, PrintResult)

    def layer_z(self, k: int) -> float:
        """Z of layer ``k``: the plan's for a print, else the settings'."""
        if k in self.layer_zs:
            return self.layer_zs[k]
        return self.settings.layer_z(k, self.result.scene.bead_width)

    def e_for(self, length: float) -> float:
        """E for a printing move of ``length`` mm: bead area x length / feedstock area."""
        return self.bead_area * length / self.feed_area

    def e_of(self, move: Move) -> float:
        """E for ``move``: its stroke's bead area (a print), else the program's, x length
        / feedstock area."""
        area = self.areas.get(move.stroke, self.bead_area)
        return area * move.xy_length / self.feed_area

    def describe(self) -> str:
        """One line on what is printed: the legs and toolpath length of a plan, or the
        structures, strokes, starts and travel length of a print."""
        res = self.result
        if isinstance(res, PrintResult):
            p = self.table[:, 0] == 1.0
            starts = int(np.count_nonzero(p[1:] & ~p[:-1])) + int(p[0]) if len(p) else 0
            lifts = int(self.meta.get("lifts", 0))
            structures = len({p.structure for s in res.strokes for p in s.parts})
            return (
                f"{structures} structures, {len(res.strokes)} strokes, "
                f"{starts} pump starts, {lifts} lifts, printed {self.print_length:.3f} mm"
            )
        return f"{len(res.legs)} legs, toolpath {self.toolpath_length:.3f} mm"

    @property
    def print_length(self) -> float:
        """Total printed length (mm) over all layers."""
        t = self.table
        return sum(t[t[:, 0] == 1.0, 18].tolist())

    @property
    def table(self) -> np.ndarray:
        """The moves' packed table (:func:`~beadpath.export.table.program_table`)."""
        from beadpath.export.table import program_table

        return program_table(self)

    def template_context(self) -> dict[str, Any]:
        """Values for the start/end templates (see :data:`settings.TEMPLATE_FIELDS`)."""
        s = self.settings
        return {
            "name": s.name,
            "layers": self.layers,
            "layer_height": self.layer_height,
            "bead_width": self.bead_width,
            "print_speed": s.print_speed,
            "travel_speed": s.travel_speed,
            "print_feed": s.print_speed * 60,
            "travel_feed": s.travel_speed * 60,
            "safe_z": self.safe_z,
            "top_z": self.top_z,
        }


def arc_polyline(arc: Arc, tolerance: float) -> list[tuple[float, float]]:
    """Circumscribed polyline of ``arc``: start and end on the arc, the vertices between
    at radius ``r / cos(d / 2)`` (``d`` the step), at most ``tolerance`` off the arc."""
    r = arc.r
    dmax = 2 * math.acos(r / (r + tolerance)) if r > 0 else math.pi / 2
    dmax = min(dmax, math.pi / 4)
    n = max(1, math.ceil(abs(arc.sweep) / dmax - 1e-12))
    d = arc.sweep / n
    rv = r / math.cos(d / 2)
    pts = [arc.point(0.0)]
    for k in range(n):
        a = arc.start + (k + 0.5) * d
        pts.append((arc.cx + rv * math.cos(a), arc.cy + rv * math.sin(a)))
    pts.append(arc.point(1.0))
    return pts


Element = tuple[int, tuple[float, float], tuple[float, float], "Arc | None"]


def toolpath_elements(result: PlanResult) -> list[Element]:
    """The exact legs' geometry in print order: ``(leg, start, end, arc or None)``.

    Elements are read by the one codec (:mod:`beadpath.toolpath`; zero-length ones
    dropped); a leg without elements falls back to its points as straight segments.
    """
    out: list[Element] = []
    for leg in result.legs:
        if leg.status != "exact":
            continue
        if not leg.elements:
            pts = [tuple(map(float, p)) for p in leg.points.tolist()]
            out.extend((leg.index, a, b, None) for a, b in itertools.pairwise(pts) if a != b)
            continue
        for el in leg.geometry():
            if isinstance(el, Line):
                if el.start != el.end:
                    out.append((leg.index, el.start, el.end, None))
            elif el.length > 0:
                out.append((leg.index, el.point(0.0), el.point(1.0), el))
    return out


def build_program(
    result: PlanResult, settings: PrintSettings, arcs: Literal["keep", "polyline"] = "polyline"
) -> PrintProgram:
    """Lay ``result``'s toolpath out in the settings' layers (a print: in its own layers,
    :func:`build_print_program`).

    Every leg must be ``exact`` (a leg without a clear path cannot be printed safely).
    Layer ``k`` prints at ``settings.layer_z(k)``. A closed structure (or an open one
    with ``open_wall: alternate``) climbs straight to the next layer; an open wall with
    ``open_wall: travel`` lifts by ``travel_lift`` and travels back along the toolpath.
    Print arcs become circumscribed polylines unless ``arcs="keep"``; travel arcs
    always do.
    """
    if isinstance(result, PrintResult):
        return build_print_program(result, settings, arcs)
    bad = [leg for leg in result.legs if leg.status != "exact"]
    if bad:
        leg = bad[0]
        raise InvalidInputError(
            f"invalid toolpath legs[{leg.index}].status = {leg.status!r}: every leg must be exact to "
            f"print ({leg.reason or 'no path'})"
        )
    from beadpath import _core
    from beadpath.export.table import MoveRows

    scene_w = result.scene.bead_width
    s = settings
    h = s.resolved_layer_height(scene_w)
    n = s.resolved_layers(scene_w)
    blocks = [(leg.index, _leg_rows(leg)) for leg in result.legs if leg.status == "exact"]
    blocks = [(i, rows) for i, rows in blocks if len(rows)]
    if not blocks:
        raise InvalidInputError("invalid toolpath legs = []: nothing to print")
    elements = np.concatenate([rows for _, rows in blocks])
    spans: list[tuple[int, int, int]] = []  # (leg, first row, end row)
    count = 0
    for leg, rows in blocks:
        spans.append((leg, count, count + len(rows)))
        count += len(rows)
    length = sum(
        r[7] * abs(r[9]) if r[0] == 1.0 else math.dist((r[1], r[2]), (r[3], r[4])) for r in elements.tolist()
    )
    top = s.layer_z(n - 1, scene_w)
    safe = top + s.travel_lift
    first_a = (float(elements[0, 1]), float(elements[0, 2]))
    last_b = (float(elements[-1, 3]), float(elements[-1, 4]))
    closed = math.dist(first_a, last_b) <= _GAP
    steps: list[tuple[float, ...]] = []

    def go(xy: tuple[float, float], z: float, layer: int) -> None:  # a travel
        steps.append((1, 0, xy[0], xy[1], z, layer, -1, -1, -1, 0))

    def run(backward: bool, z: float, layer: int, travel: bool, lift: float) -> None:
        # every leg's elements, at z; where they do not join: up by lift, over, down
        flags = 4 | (2 if travel else 0) | (1 if backward else 0)
        for leg, first, end in reversed(spans) if backward else spans:
            steps.append((6, first, end, flags, z, layer, leg, -1, -1, lift))

    z0 = s.layer_z(0, scene_w)
    # Lift to the safe height first (XY unknown: the end's x, y are NaN), then approach.
    steps.append((0, safe, 0, 0, 0, 0, 0, 0, 0, 0))
    go(first_a, safe, 0)
    go(first_a, z0, 0)
    prev_backward = False
    for k in range(n):
        z = s.layer_z(k, scene_w)
        backward = not closed and s.open_wall == "alternate" and k % 2 == 1
        if k > 0:
            start = last_b if backward else first_a
            prev_z = s.layer_z(k - 1, scene_w)  # where the last layer's moves are
            steps.append((8, start[0], start[1], 2, 0, 0, 0, 0, 0, 0))  # unless there already:
            go(start, z, k)  # there: straight up
            skip = len(steps)
            steps.append((9, 0, 0, 0, 0, 0, 0, 0, 0, 0))  # else: lift, travel back, descend
            steps.append((7, prev_z + s.travel_lift, k - 1, 0, 0, 0, 0, 0, 0, 0))
            run(not prev_backward, prev_z + s.travel_lift, k - 1, True, 0.0)
            go(start, z, k)
            steps[skip] = (9, len(steps) - skip - 1, 0, 0, 0, 0, 0, 0, 0, 0)
        run(backward, z, k, False, s.travel_lift)
        prev_backward = backward
    steps.append((7, safe, n - 1, 0, 0, 0, 0, 0, 0, 0))
    table, _, gap = _core.build_print_moves(
        np.array(steps, dtype=np.float64).reshape(-1, 10), elements, s.arc_tolerance, arcs == "keep"
    )
    assert gap is None  # the steps of a plan check no places
    moves = MoveRows(table)
    return PrintProgram(
        settings=s,
        result=result,
        moves=moves,
        layers=n,
        layer_height=h,
        bead_width=s.resolved_bead_width(scene_w),
        bead_area=s.bead_area(scene_w),
        feed_area=s.feedstock.area,
        toolpath_length=length,
        safe_z=safe,
        top_z=top,
        meta={"closed": closed},
    )


# --------------------------------------------------------------------------- a print


def _fmt(x: float) -> str:
    return f"{x:g}"


def plan_layer_height(result: PrintResult) -> float:
    """The print's layer height (mm): its first layer's band height."""
    return result.layers[0].height if result.layers else 0.0


def lift_height(result: PrintResult) -> float:
    """The lift (mm) of a lifted travel: the plan's ``travel.lift_height`` option, else the
    scene's (:meth:`~beadpath.scene.Scene.lift_height`), else twice the layer height."""
    opts = result.options or {}
    travel = opts.get("travel") if isinstance(opts.get("travel"), dict) else {}
    for v in (travel.get("lift_height"), opts.get("lift_height")):
        if isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) and v >= 0:
            return float(v)
    if hasattr(result.scene, "lift_height") and result.scene.is_print():
        return float(result.scene.lift_height())
    return 2 * plan_layer_height(result)


def plan_settings_conflicts(result: PrintResult, settings: PrintSettings) -> None:
    """Refuse (:class:`InvalidInputError` naming the setting) an export setting given
    explicitly (in the settings file itself, not from its ``base`` profile) that
    contradicts the print's layers and heights: ``layers`` (the plan's layer count),
    ``layer_height``, ``wall_height`` (the top of the last layer above ``z0``),
    ``z_offset`` (the plan's ``z0``) and ``bead.width`` (every stroke's bead width)."""
    if not result.layers:
        return
    given = settings.explicit()
    n = len(result.layers)
    h = plan_layer_height(result)
    z0 = result.layers[0].band[0]
    top = max(x.band[1] for x in result.layers)
    widths = sorted({s.bead_width for s in result.strokes})

    def close(a: float, b: float) -> bool:
        return abs(a - b) <= 1e-9 * max(1.0, abs(a), abs(b))

    checks: list[tuple[str, Any, bool, str]] = [
        ("layers", settings.layers, settings.layers is not None and settings.layers != n, f"{n} layers"),
        (
            "layer_height",
            settings.layer_height,
            settings.layer_height is not None and not close(settings.layer_height, h),
            f"layer height {_fmt(h)} mm",
        ),
        (
            "wall_height",
            settings.wall_height,
            settings.wall_height is not None and not close(settings.wall_height, top - z0),
            f"height {_fmt(top - z0)} mm",
        ),
        ("z_offset", settings.z_offset, not close(settings.z_offset, z0), f"z0 {_fmt(z0)} mm"),
        (
            "bead.width",
            settings.bead.width,
            settings.bead.width is not None and any(not close(settings.bead.width, w) for w in widths),
            "bead width " + ", ".join(_fmt(w) for w in widths) + " mm",
        ),
    ]
    for name, value, contradicts, plan in checks:
        if name in given and contradicts:
            reason = f"the print's plan has {plan}; the plan's layers and heights win (leave the setting out)"
            raise InvalidInputError(
                f"invalid {name} = {value!r}: {reason}", field=name, value=repr(value), reason=reason
            )


def _leg_rows(leg: LegResult) -> np.ndarray:
    """A leg's geometry in the direction it was planned, as the core's element rows
    ``[is_arc, ax, ay, bx, by, cx, cy, r, start, sweep]``: its elements (zero-length ones
    dropped; an arc's ends are its points at 0 and 1), or its points as straight segments
    (a point equal to the one before dropped)."""
    if not leg.elements:
        pts = np.asarray(leg.points, dtype=np.float64).reshape(-1, 2)
        keep = np.any(pts[1:] != pts[:-1], axis=1)
        out = np.zeros((int(keep.sum()), 10), dtype=np.float64)
        out[:, 1:3] = pts[:-1][keep]
        out[:, 3:5] = pts[1:][keep]
        return out
    rows: list[tuple[float, ...]] = []
    for el in leg.geometry():
        if isinstance(el, Line):
            if el.start != el.end:
                rows.append((0.0, *el.start, *el.end, 0.0, 0.0, 0.0, 0.0, 0.0))
        elif el.length > 0:
            rows.append((1.0, *el.point(0.0), *el.point(1.0), el.cx, el.cy, el.r, el.start, el.sweep))
    return np.array(rows, dtype=np.float64).reshape(-1, 10)


def _travel_points(t: Any, tolerance: float) -> list[tuple[float, float]]:
    """A travel's path as points from its start (arcs as circumscribed polylines)."""
    pts: list[tuple[float, float]] = [t.start]
    els = t.geometry() if t.elements else []
    if not els:
        pts += [tuple(map(float, p)) for p in t.points.tolist()]  # type: ignore[misc]
    for el in els:
        if isinstance(el, Line):
            pts += [el.start, el.end]
        else:
            pts += arc_polyline(el, tolerance)
    pts.append(t.goal)
    return pts


def _where_pass(i: int, j: int) -> str:
    return f"layers[{i}].passes[{j}]"


def build_print_program(
    result: PrintResult, settings: PrintSettings, arcs: Literal["keep", "polyline"] = "polyline"
) -> PrintProgram:
    """Lay a print out: every layer at its ``z`` in order, its passes in order.

    Approach at safe height (the top layer's z + ``travel_lift``) above the first point,
    descend; a stroke pass prints its plan's legs rotated / reversed as the pass says
    (:meth:`~beadpath.print_result.PrintResult.pass_legs`); a travel pass moves at the
    layer's z, or rises by the plan's lift height (:func:`lift_height`), follows the
    travel and descends; before the first pass of a higher layer the nozzle climbs
    straight up. Two strokes that meet without a travel get a pump stop between them
    (a travel of no length). Every stroke plan printed and every travel taken must be
    ``exact``, every pass must start where the nozzle is, and no layer shift may be over
    its limit; :class:`InvalidInputError` naming the pass, plan or shift otherwise.
    Settings that contradict the plan's layers are refused (:func:`plan_settings_conflicts`).

    The passes become building steps and the legs element rows here; the core makes the
    moves (:func:`beadpath._core.build_print_moves`), so ``moves`` is a
    :class:`~beadpath.export.table.MoveRows` over the packed table.
    """
    from beadpath import _core
    from beadpath.export.table import MoveRows

    s = settings
    if not result.layers or not any(p.kind == "stroke" for x in result.layers for p in x.passes):
        raise InvalidInputError("invalid toolpath layers = []: nothing to print")
    plan_settings_conflicts(result, s)
    if result.shifts:
        sh = result.shifts[0]
        raise InvalidInputError(
            f"invalid toolpath shifts[0] = {sh.shift:.6g} mm: leg {sh.leg} of stroke {sh.stroke} "
            f"(structure {sh.structure} leg {sh.structure_leg}) in layer {sh.layer} lies farther than "
            f"max_layer_shift = {sh.limit:g} mm from the layer below (an overhang)",
            field="shifts[0]",
        )
    h = plan_layer_height(result)
    lift = lift_height(result)
    zs = {x.index: float(x.z) for x in result.layers}
    top = max(zs.values())
    safe = top + s.travel_lift
    widths = [st.bead_width for st in result.strokes] or [result.scene.bead_width]
    areas = {st.index: s.area_of(st.bead_width, h) for st in result.strokes}
    steps: list[tuple[float, ...]] = []
    #: what each check names: (where, what it is)
    checks: list[tuple[str, str]] = []
    lifts = 0

    def go(kind: str, xy, z: float, layer: int) -> None:  # a travel (print moves are legs)
        steps.append((1, kind == "print", float(xy[0]), float(xy[1]), float(z), layer, -1, -1, -1, 0))

    def here(where: str, xy: tuple[float, float], what: str) -> None:
        checks.append((where, what))
        steps.append((2, float(xy[0]), float(xy[1]), len(checks) - 1, 0, 0, 0, 0, 0, 0))

    def first_point(p: Pass) -> tuple[float, float]:
        if p.kind == "travel":
            assert p.travel is not None
            return p.travel.start
        _, leg, rev = result.pass_legs(p)[0]
        return leg.goal if rev else leg.start

    started = False
    spans: dict[tuple[int, int], tuple[int, int]] = {}  # (plan, leg) -> its element rows
    blocks: list[np.ndarray] = []
    count = 0
    pending: InvalidInputError | None = None
    try:
        for i, layer in enumerate(result.layers):
            z = zs[layer.index]
            for j, p in enumerate(layer.passes):
                where = _where_pass(i, j)
                if p.kind == "travel":
                    t = p.travel
                    if t is None:
                        raise InvalidInputError(
                            f"invalid toolpath {where}.travel = None: a travel pass needs its travel"
                        )
                    if t.status != "exact":
                        raise InvalidInputError(
                            f"invalid toolpath {where}.travel.status = {t.status!r}: every travel must be "
                            f"exact to print ({t.reason or t.cause or 'no path'})",
                            field=f"{where}.travel.status",
                        )
                    if not started:
                        continue  # before the first stroke: the approach goes to the first stroke
                    if math.dist(t.start, t.goal) <= _GAP and len(t.elements) == 0:
                        continue
                    here(f"{where}.travel.start", t.start, "a travel")
                    zt = z + lift if t.lift else z
                    steps.append((3, zt, layer.index, 0, 0, 0, 0, 0, 0, 0))  # rise straight up
                    if t.lift:
                        lifts += 1
                    go("travel", t.start, zt, layer.index)
                    for xy in _travel_points(t, s.arc_tolerance)[1:]:
                        go("travel", xy, zt, layer.index)
                    go("travel", t.goal, z, layer.index)
                    continue
                plan = result.plans[p.plan]
                bad = [leg for leg in plan.legs if leg.status != "exact"]
                if bad:
                    raise InvalidInputError(
                        f"invalid toolpath plans[{plan.index}].legs[{bad[0].index}].status = "
                        f"{bad[0].status!r}: every leg printed must be exact ({bad[0].reason or 'no path'}); "
                        f"used by {where}",
                        field=f"plans[{plan.index}].legs[{bad[0].index}].status",
                    )
                stroke = result.strokes[plan.stroke]
                legs = result.pass_legs(p)
                start = first_point(p)
                if not started:
                    steps.append((0, safe, layer.index, 0, 0, 0, 0, 0, 0, 0))
                    go("travel", start, safe, layer.index)
                    go("travel", start, z, layer.index)
                    started = True
                else:
                    steps.append((4, 0, 0, 0, 0, 0, 0, 0, 0, 0))  # mark: the strokes may meet
                    steps.append((3, z, layer.index, 0, 0, 0, 0, 0, 0, 0))
                    here(where, start, f"stroke {stroke.index}")
                    steps.append((5, z, layer.index, 0, 0, 0, 0, 0, 0, 0))
                for k, leg, rev in legs:
                    part = stroke.parts[k]
                    key = (p.plan, k)
                    if key not in spans:  # a plan prints in many layers: read its legs once
                        rows = _leg_rows(leg)
                        spans[key] = (count, count + len(rows))
                        blocks.append(rows)
                        count += len(rows)
                    first, end = spans[key]
                    checks.append((f"{where} (stroke {stroke.index} leg {k})", "an element"))
                    steps.append(
                        (
                            6,
                            first,
                            end,
                            rev,
                            z,
                            layer.index,
                            part.leg,
                            stroke.index,
                            part.structure,
                            len(checks) - 1,
                        )
                    )
    except InvalidInputError as exc:
        pending = exc  # raised unless a gap before it comes first
    if pending is None:
        steps.append((7, safe, result.layers[-1].index, 0, 0, 0, 0, 0, 0, 0))
    elements = np.concatenate(blocks) if blocks else np.zeros((0, 10))
    table, printed, gap = _core.build_print_moves(
        np.array(steps, dtype=np.float64).reshape(-1, 10), elements, s.arc_tolerance, arcs == "keep"
    )
    if gap is not None:
        check, x, y, cx, cy, _ = gap
        where, what = checks[check]
        dist = math.dist((cx, cy), (x, y))
        raise InvalidInputError(
            f"invalid toolpath {where} = {what} from ({x:.6g}, {y:.6g}): the nozzle is at "
            f"({cx:.6g}, {cy:.6g}), {dist:.6g} mm away, and no travel joins them",
            field=where,
        )
    if pending is not None:
        raise pending
    moves = MoveRows(table)
    n = len(result.layers)
    w = min(widths)
    note = (
        f"layers from the plan ({PRINT_FORMAT}): {n} layers, z0 {_fmt(result.layers[0].band[0])} mm, "
        f"layer height {_fmt(h)} mm, lift {_fmt(lift)} mm; the settings' layers, layer_height, wall_height, "
        "z_offset and open_wall are not used"
    )
    return PrintProgram(
        settings=s,
        result=result,
        moves=moves,
        layers=n,
        layer_height=h,
        bead_width=w,
        bead_area=s.area_of(w, h),
        feed_area=s.feedstock.area,
        toolpath_length=printed,
        safe_z=safe,
        top_z=top,
        meta={"lifts": lifts, "lift_height": lift},
        layer_zs=zs,
        areas=areas,
        note=note,
    )
