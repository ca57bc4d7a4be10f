"""What the viewer page draws, built from a plan, a print or a parsed program.

:func:`view_data` turns a :class:`~beadpath.toolpath.PlanResult` (toolpath.json v1), a
:class:`~beadpath.print_result.PrintResult` (v2) or a
:class:`~beadpath.verify.model.ParsedProgram` into a :class:`ViewData`: the *moves*
(every element of every leg and travel, or every move of a program, arcs as polylines),
the *groups* they belong to (a leg of a layer, a travel, or for a program a run of
printing moves or of travels) with their metrics, the *layers*, and the scene's
obstacles with their ids (:mod:`beadpath.sceneinfo`) and clearance. The arrays are
packed compactly for the page (:meth:`ViewData.payload`): coordinates as base64
float32, indices as base64 int32, the rest JSON with floats rounded to 1 µm.
"""

from __future__ import annotations

import base64
import gzip
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from beadpath.scene import OBSTACLE_LISTS

if TYPE_CHECKING:
    from beadpath.print_result import PrintResult
    from beadpath.scene import Scene
    from beadpath.toolpath import Element, LegResult, PlanResult
    from beadpath.verify.model import ParsedProgram

__all__ = ["KIND_LIFT", "KIND_NO_PATH", "KIND_PRINT", "KIND_TRAVEL", "ViewData", "view_data"]

#: Move kinds: a printing move, a travel, a lifted travel, a leg or travel without a path
#: (drawn as the straight line from its start to its goal).
KIND_PRINT, KIND_TRAVEL, KIND_LIFT, KIND_NO_PATH = 0, 1, 2, 3

#: Bit of a move's kind: the move starts where the one before it ends (that point is
#: stored once).
CONTINUES = 16

#: Largest angle (radians) of one chord of an arc drawn as a polyline, and the most a
#: chord may be off the arc (mm).
ARC_STEP = math.radians(10.0)
ARC_TOLERANCE = 0.1


def _arc_points(cx: float, cy: float, r: float, start: float, sweep: float) -> list[tuple[float, float]]:
    step = ARC_STEP
    if r > ARC_TOLERANCE:
        step = min(step, 2 * math.acos(1 - ARC_TOLERANCE / r))
    n = max(2, math.ceil(abs(sweep) / step))
    return [
        (cx + r * math.cos(start + sweep * i / n), cy + r * math.sin(start + sweep * i / n))
        for i in range(n + 1)
    ]


def _element_points(e: Element) -> list[tuple[float, float]]:
    from beadpath.toolpath import Line

    if isinstance(e, Line):
        return [e.start, e.end]
    return _arc_points(e.cx, e.cy, e.r, e.start, e.sweep)


def _r(x: float) -> float | None:
    """A float rounded to 1 µm for the page (``None`` for infinities and NaN)."""
    return round(float(x), 3) if math.isfinite(x) else None


def _metrics(m: dict[str, float] | None) -> dict[str, float | None]:
    return {} if not m else {k: _r(v) for k, v in m.items()}


@dataclass
class ViewData:
    """The page's data (see the module doc).

    Move ``k`` is the polyline ``points[offsets[k] : offsets[k + 1]]`` (with the point
    before it first when its kind has the bit :data:`CONTINUES`), of kind ``kinds[k] & 15``
    (:data:`KIND_PRINT` ...), in group ``groups[k]`` and layer ``layers_of[k]``;
    ``refs[k]`` is its element index in its leg (toolpaths) or its program line (programs,
    with ``texts[k]`` the statement). ``group_info`` lists the groups (``kind``,
    ``label``, ``bead_width``, ``clearance``, ``metrics``...); ``layers`` the layers
    (``index``, ``z``, ``band``).
    """

    source: str
    title: str
    bead_width: float
    clearance: float
    workspace: tuple[float, float] | None
    points: list[tuple[float, float]] = field(default_factory=list)
    offsets: list[int] = field(default_factory=lambda: [0])
    kinds: list[int] = field(default_factory=list)
    groups: list[int] = field(default_factory=list)
    layers_of: list[int] = field(default_factory=list)
    refs: list[int] = field(default_factory=list)
    texts: list[str] | None = None
    group_info: list[dict[str, Any]] = field(default_factory=list)
    layers: list[dict[str, Any]] = field(default_factory=list)
    obstacles: dict[str, Any] = field(default_factory=dict)

    @property
    def moves(self) -> int:
        """How many moves."""
        return len(self.kinds)

    def add_move(
        self, pts: Sequence[tuple[float, float]], kind: int, group: int, layer: int, ref: int
    ) -> None:
        """Append one move (a polyline of >= 2 points); a group's moves are appended
        together, after the group."""
        if self.points and self.kinds and self.points[-1] == tuple(pts[0]):
            pts = pts[1:]
            kind |= CONTINUES
        self.points.extend(pts)
        self.offsets.append(len(self.points))
        self.kinds.append(kind)
        self.groups.append(group)
        self.layers_of.append(layer)
        self.refs.append(ref)

    def add_group(self, **info: Any) -> int:
        """Append a group; its index."""
        self.group_info.append(info)
        return len(self.group_info) - 1

    def payload(self) -> dict[str, Any]:
        """The JSON-ready form the page reads (arrays as base64, little-endian)."""
        pts = np.asarray(self.points, dtype=np.float64).reshape(-1, 2)
        groups = np.asarray(self.groups, dtype=np.int64)
        # the groups' moves are consecutive: each group's first move (and the count at the end)
        starts = np.searchsorted(groups, np.arange(len(self.group_info) + 1))
        texts = None
        if self.texts is not None:
            raw = "\n".join(t.replace("\n", " ") for t in self.texts).encode("utf-8")
            texts = base64.b64encode(gzip.compress(raw, compresslevel=6, mtime=0)).decode("ascii")
        return {
            "format": "beadpath.view/1",
            "source": self.source,
            "title": self.title,
            "bead_width": _r(self.bead_width),
            "clearance": _r(self.clearance),
            "workspace": None if self.workspace is None else [_r(v) for v in self.workspace],
            "moves": self.moves,
            "points": _b64(pts.astype("<f4")),
            "offsets": _b64(np.asarray(self.offsets, dtype="<u4")),
            "kinds": _b64(np.asarray(self.kinds, dtype="u1")),
            "group_starts": _b64(starts.astype("<u4")),
            "refs": _b64(np.asarray(self.refs, dtype="<i4")),
            "texts_gzip": texts,
            "group_info": self.group_info,
            "layers": self.layers,
            "obstacles": self.obstacles,
        }


def _b64(a: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(a).tobytes()).decode("ascii")


# --------------------------------------------------------------------------- obstacles


def obstacle_data(scene: Scene | None) -> dict[str, Any]:
    """The scene's obstacles for the page: per list its shapes (rounded, polylines'
    bulges as arcs, rasters' cells as base64 bits), the id of its first obstacle, which
    are kept by the planners (clearance zones around those only) and their height
    ranges ``[lo, hi]`` (``null``: every height)."""
    if scene is None:
        return {"count": 0, "lists": {}}
    from beadpath.primitives import arc_of
    from beadpath.sceneinfo import kept_masks

    o = scene.obstacles
    kept = kept_masks(scene)
    lists: dict[str, Any] = {}
    first = 0
    for kind in OBSTACLE_LISTS:
        items = getattr(o, kind)
        n = len(items)
        if n == 0:
            continue
        z: list[Any] = [None] * n
        for src in o.sources:
            if src.kind == kind and src.z is not None:
                for i in range(src.first, min(n, src.first + src.count)):
                    z[i] = [_r(src.z[0]), _r(src.z[1])]
        if kind == "circles":
            shapes: list[Any] = [[_r(x), _r(y), _r(r)] for x, y, r in items]
        elif kind == "polygons":
            shapes = [_ring(p, ccw=True) for p in items]
        elif kind == "regions":
            shapes = [[_ring(g.outer, ccw=True), *(_ring(h, ccw=False) for h in g.holes)] for g in items]
        elif kind == "polylines":
            shapes = []
            for pl in items:
                pts = [tuple(p) for p in pl.points]
                segs = list(zip(pts, pts[1:] + pts[:1] if pl.closed else pts[1:], strict=False))
                line: list[tuple[float, float]] = [pts[0]]
                for k, (p, q) in enumerate(segs):
                    b = pl.bulges[k] if k < len(pl.bulges) else 0.0
                    line.extend(_arc_points(*arc_of(p, q, b))[1:] if b and p != q else [q])
                shapes.append({"line": _ring(line), "width": _r(pl.width)})
        else:  # rasters
            shapes = [
                {
                    "origin": [_r(r.origin[0]), _r(r.origin[1])],
                    "resolution": _r(r.resolution),
                    "yaw": float(r.yaw),
                    "rows": r.rows,
                    "cols": r.cols,
                    "bits": base64.b64encode(np.packbits(r.occupied().ravel())).decode("ascii"),
                }
                for r in items
            ]
        lists[kind] = {
            "first": first,
            "shapes": shapes,
            "kept": [bool(v) for v in kept[kind]],
            "z": z if any(v is not None for v in z) else None,
        }
        first += n
    return {"count": first, "lists": lists}


def _ring(points: Iterable[Any], ccw: bool | None = None) -> list[list[float | None]]:
    """Rounded points; a ring turned counter-clockwise (``ccw``) or clockwise, so that the
    page fills shapes with the non-zero rule (holes the other way round)."""
    pts = [(float(x), float(y)) for x, y in points]
    if ccw is not None and len(pts) >= 3:
        area = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1], strict=True))
        if (area > 0) != ccw:
            pts.reverse()
    return [[_r(x), _r(y)] for x, y in pts]


# --------------------------------------------------------------------------- results


def _leg_moves(
    data: ViewData, leg: LegResult, reversed_: bool, group: int, layer: int, kind: int = KIND_PRINT
) -> None:
    if leg.status != "exact" or len(leg.elements) == 0:
        start, goal = (leg.goal, leg.start) if reversed_ else (leg.start, leg.goal)
        data.add_move([start, goal], KIND_NO_PATH, group, layer, -1)
        return
    elements = list(enumerate(leg.geometry()))
    if reversed_:
        elements = [(i, e.reversed()) for i, e in reversed(elements)]
    for i, e in elements:
        data.add_move(_element_points(e), kind, group, layer, i)


def _leg_info(leg: LegResult, **extra: Any) -> dict[str, Any]:
    info: dict[str, Any] = {
        "kind": "leg",
        "leg": leg.index,
        "status": leg.status,
        "metrics": _metrics(leg.metrics),
        "elements": len(leg.elements),
    }
    if leg.status != "exact":
        info["reason"] = leg.reason
    info.update(extra)
    return info


def _plan_data(result: PlanResult, source: str) -> ViewData:
    scene = result.scene
    c = scene.effective_clearance
    data = ViewData(
        source,
        scene.name or source,
        scene.bead_width,
        c,
        (scene.workspace.width, scene.workspace.height),
    )
    data.layers.append({"index": 0, "z": None, "band": None, "label": "the structure"})
    for leg in result.legs:
        g = data.add_group(
            **_leg_info(leg, label=f"leg {leg.index}", bead_width=scene.bead_width, clearance=c, layer=0)
        )
        _leg_moves(data, leg, False, g, 0)
    return data


def _print_data(result: PrintResult, source: str) -> ViewData:
    scene = result.scene
    ids = [s.id for s in scene.print_structures()]
    data = ViewData(
        source,
        scene.name or source,
        scene.bead_width,
        scene.effective_clearance,
        (scene.workspace.width, scene.workspace.height),
    )
    travel_c = result.options.get("travel", {}).get("clearance") if isinstance(result.options, dict) else None
    for layer in result.layers:
        k = layer.index
        data.layers.append(
            {
                "index": k,
                "z": _r(layer.z),
                "band": [_r(layer.band[0]), _r(layer.band[1])],
                "label": f"layer {k}",
            }
        )
        for p in layer.passes:
            if p.kind == "travel":
                t = p.travel
                if t is None:
                    continue
                g = data.add_group(
                    kind="travel",
                    label=f"travel (layer {k})",
                    status=t.status,
                    lift=t.lift,
                    layer=k,
                    bead_width=0.0,
                    clearance=None if travel_c is None else _r(float(travel_c)),
                    metrics={"length": _r(t.length)},
                    **({"reason": t.reason} if t.status != "exact" else {}),
                )
                if t.status != "exact" or not t.elements:
                    data.add_move([t.start, t.goal], KIND_NO_PATH, g, k, -1)
                    continue
                kind = KIND_LIFT if t.lift else KIND_TRAVEL
                for i, e in enumerate(t.geometry()):
                    data.add_move(_element_points(e), kind, g, k, i)
                continue
            plan = result.plans[p.plan]
            stroke = result.strokes[plan.stroke]
            for sk, leg, rev in result.pass_legs(p):
                part = stroke.parts[sk] if sk < len(stroke.parts) else None
                sid = ids[part.structure] if part is not None and part.structure < len(ids) else "?"
                label = f"stroke {stroke.index} leg {sk} ({sid} leg {part.leg if part else '?'}), layer {k}"
                g = data.add_group(
                    **_leg_info(
                        leg,
                        label=label,
                        stroke=stroke.index,
                        structure=sid,
                        plan=p.plan,
                        layer=k,
                        reversed=rev,
                        bead_width=stroke.bead_width,
                        clearance=stroke.clearance,
                    )
                )
                _leg_moves(data, leg, rev, g, k)
    return data


# --------------------------------------------------------------------------- programs


def _program_data(prog: ParsedProgram, source: str, scene: Scene | None) -> ViewData:
    bead = scene.bead_width if scene is not None else 0.0
    c = scene.effective_clearance if scene is not None else 0.0
    ws = (scene.workspace.width, scene.workspace.height) if scene is not None else None
    data = ViewData(source, scene.name if scene is not None and scene.name else source, bead, c, ws)
    moves = prog.moves
    zs = sorted({round(m.end[2], 3) for m in moves if m.printing})
    if not zs:
        zs = [0.0]
    z_index = {z: i for i, z in enumerate(zs)}
    for i, z in enumerate(zs):
        data.layers.append({"index": i, "z": z, "band": None, "label": f"z = {z:g} mm"})
    # runs of consecutive printing moves (at one height) or of travels
    runs: list[tuple[bool, int, int]] = []
    for k, m in enumerate(moves):
        z = round(m.end[2], 3)
        if (
            runs
            and runs[-1][0] == m.printing
            and (not m.printing or round(moves[runs[-1][1]].end[2], 3) == z)
        ):
            runs[-1] = (runs[-1][0], runs[-1][1], k + 1)
        else:
            runs.append((m.printing, k, k + 1))
    texts: list[str] = []
    layer_of_run = [z_index[round(moves[a].end[2], 3)] if printing else -1 for printing, a, _ in runs]
    # a travel run belongs to the layer of the printing run after it (at the end: the one before)
    last_layer = next((v for v in reversed(layer_of_run) if v >= 0), 0)
    for i in range(len(runs) - 1, -1, -1):
        if layer_of_run[i] >= 0:
            last_layer = layer_of_run[i]
        else:
            layer_of_run[i] = last_layer
    for (printing, a, b), layer in zip(runs, layer_of_run, strict=True):
        length = sum(moves[k].xy_length for k in range(a, b))
        lift = not printing and any(moves[k].end[2] > zs[layer] + 1e-6 for k in range(a, b))
        g = data.add_group(
            kind="run" if printing else "travel",
            label=f"{'printing run' if printing else 'travel'}, lines {moves[a].line}-{moves[b - 1].line}",
            layer=layer,
            lift=lift,
            bead_width=bead if printing else 0.0,
            clearance=_r(c) if scene is not None else None,
            metrics={"length": _r(length), "moves": b - a, "z": _r(moves[a].end[2])},
        )
        for k in range(a, b):
            m = moves[k]
            if m.arc is not None:
                pts = _arc_points(m.arc.cx, m.arc.cy, m.arc.r, m.arc.start, m.arc.sweep)
            else:
                pts = [(m.start[0], m.start[1]), (m.end[0], m.end[1])]
            kind = KIND_PRINT if printing else (KIND_LIFT if m.end[2] > zs[layer] + 1e-6 else KIND_TRAVEL)
            data.add_move(pts, kind, g, layer, m.line)
            texts.append(m.text.strip()[:200])
    data.texts = texts
    return data


def view_data(
    item: PlanResult | PrintResult | ParsedProgram, source: str = "", scene: Scene | None = None
) -> ViewData:
    """The page's data for ``item`` (``source`` names it; ``scene`` overrides a result's
    scene, and gives a program its obstacles, bead width and clearance)."""
    from beadpath.print_result import PrintResult
    from beadpath.toolpath import PlanResult

    if isinstance(item, PlanResult):
        data = _plan_data(item, source)
        data.obstacles = obstacle_data(scene or item.scene)
    elif isinstance(item, PrintResult):
        data = _print_data(item, source)
        data.obstacles = obstacle_data(scene or item.scene)
    else:
        data = _program_data(item, source, scene)
        data.obstacles = obstacle_data(scene)
    return data
