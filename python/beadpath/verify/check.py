"""The checker: every move of a parsed program against the scene (and optionally the toolpath).

Checks, for every move whose start is known:

- ``workspace``: the move (an arc by its exact bounding box) stays in the workspace;
- ``clearance``: its exact distance from every obstacle (the core's ``segment_distance`` /
  ``arc_distance``) is at least the scene's clearance;

and for printing moves:

- ``crossing``: it does not meet a bead printed earlier in the same layer (same Z), except
  at a vertex both share; the move right before it (when connected) is exempt;
- ``off-path`` (only with a toolpath): it stays within ``path_tolerance`` of the toolpath
  (sampled every ``path_tolerance / 2``, so exact to 1.25 x the tolerance).

Distances are compared with a slack ``tolerance`` (default 1 µm) for the rounding of
coordinates in the program text.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from beadpath.api import PlanResult
from beadpath.scene import Scene
from beadpath.verify.geometry import Shape, arc_bbox, intersections, path_distance
from beadpath.verify.model import ParsedProgram, VArc, VMove

__all__ = ["Report", "Violation", "check_program", "toolpath_shapes"]


@dataclass(frozen=True)
class Violation:
    """One problem: where (file, line, the statement), ``what`` (``workspace``,
    ``clearance``, ``crossing``, ``off-path``), ``detail`` and ``amount`` (mm)."""

    file: str
    line: int
    move: str
    what: str
    detail: str
    amount: float


@dataclass
class Report:
    """The result of a check: the violations and summary figures."""

    violations: list[Violation] = field(default_factory=list)
    stats: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """True when nothing was violated."""
        return not self.violations


def toolpath_shapes(result: PlanResult) -> list[Shape]:
    """The exact legs of a toolpath as segments and arcs (read from the legs' elements)."""
    shapes: list[Shape] = []
    for leg in result.legs:
        if leg.status != "exact":
            continue
        if not leg.elements:
            pts = [tuple(p) for p in leg.points.tolist()]
            shapes += [(a, b, None) for a, b in itertools.pairwise(pts)]
        for el in leg.elements:
            if el["type"] == "line":
                shapes.append((tuple(el["start"]), tuple(el["end"]), None))
            else:
                s = math.radians(el["start_angle"])
                sw = math.radians(el["end_angle"] - el["start_angle"])
                if el["ccw"] and sw < 0:
                    sw += 2 * math.pi
                if not el["ccw"] and sw > 0:
                    sw -= 2 * math.pi
                arc = VArc(el["center"][0], el["center"][1], el["radius"], s, sw)
                shapes.append((arc.point(0), arc.point(1), arc))
    return shapes


def _bbox(m: VMove) -> tuple[float, float, float, float]:
    if m.arc is not None:
        return arc_bbox(m.arc)
    (x0, y0, _), (x1, y1, _) = m.start, m.end
    return (min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1))


def _samples(m: VMove, step: float) -> np.ndarray:
    n = max(1, math.ceil(m.xy_length / step))
    t = np.linspace(0.0, 1.0, n + 1)
    if m.arc is not None:
        a = m.arc.start + t * m.arc.sweep
        return np.column_stack([m.arc.cx + m.arc.r * np.cos(a), m.arc.cy + m.arc.r * np.sin(a)])
    s, e = np.array(m.start[:2]), np.array(m.end[:2])
    return s + t[:, None] * (e - s)


class _Nearest:
    """Which obstacle is nearest (only asked for violations)."""

    def __init__(self, scene: Scene) -> None:
        from beadpath._core import Environment

        w, h, c = scene.workspace.width, scene.workspace.height, scene.effective_clearance
        circ = scene.circles_array()
        self.names = [f"circle {i} ({x:g}, {y:g}, r {r:g})" for i, (x, y, r) in enumerate(circ.tolist())]
        self.envs = [Environment(w, h, c, circ[i : i + 1]) for i in range(len(circ))]
        for j, poly in enumerate(scene.polygons_arrays()):
            self.names.append(f"polygon {j}")
            self.envs.append(Environment(w, h, c, np.zeros((0, 3)), [poly]))

    def name(self, m: VMove) -> str:
        best, arg = math.inf, ""
        for name, env in zip(self.names, self.envs, strict=False):
            d = _distance(env, m)
            if d < best:
                best, arg = d, name
        return arg


def _distance(env, m: VMove) -> float:
    if m.arc is not None:
        a = m.arc
        return env.arc_distance(a.cx, a.cy, a.r, a.start, a.sweep)
    (x0, y0, _), (x1, y1, _) = m.start, m.end
    if x0 == x1 and y0 == y1:
        return env.point_distance(x0, y0)
    return env.segment_distance(x0, y0, x1, y1)


def check_program(
    prog: ParsedProgram,
    scene: Scene,
    toolpath: PlanResult | None = None,
    tolerance: float = 1e-3,
    path_tolerance: float = 0.1,
) -> Report:
    """Check every move of ``prog`` against ``scene`` (see the module doc)."""
    rep = Report(notes=list(prog.notes))
    env = scene.environment()
    w, h = scene.workspace.width, scene.workspace.height
    c = scene.effective_clearance
    nearest: _Nearest | None = None
    layers: dict[object, list[VMove]] = {}
    boxes: dict[object, list[tuple[float, float, float, float]]] = {}
    shapes = toolpath_shapes(toolpath) if toolpath is not None else None
    shape_boxes = None
    if shapes is not None:
        shape_boxes = np.array(
            [
                arc_bbox(s[2]) if s[2] is not None else (*np.minimum(s[0], s[1]), *np.maximum(s[0], s[1]))
                for s in shapes
            ]
        ).reshape(-1, 4)
    path_cache: dict[tuple, float] = {}
    print_len = travel_len = 0.0
    for m in prog.moves:
        bx = _bbox(m)
        out = max(-bx[0], -bx[1], bx[2] - w, bx[3] - h)
        if out > tolerance:
            rep.violations.append(
                Violation(
                    m.file,
                    m.line,
                    m.text,
                    "workspace",
                    f"leaves the workspace [0, {w:g}] x [0, {h:g}] by {out:.4g} mm",
                    out,
                )
            )
        d = _distance(env, m)
        if d < c - tolerance or d <= 0:
            nearest = nearest or _Nearest(scene)
            rep.violations.append(
                Violation(
                    m.file,
                    m.line,
                    m.text,
                    "clearance",
                    f"{d:.4g} mm from {nearest.name(m)}; clearance is {c:g} mm",
                    c - d,
                )
            )
        if not m.printing:
            travel_len += m.xy_length
            continue
        print_len += m.xy_length
        z = m.end[2]
        key: object = "unknown Z" if math.isnan(z) else round(z, 3)
        done = layers.setdefault(key, [])
        bb = boxes.setdefault(key, [])
        if done:
            arr = np.asarray(bb)
            e = tolerance
            cand = np.nonzero(
                (arr[:, 0] <= bx[2] + e)
                & (arr[:, 2] >= bx[0] - e)
                & (arr[:, 1] <= bx[3] + e)
                & (arr[:, 3] >= bx[1] - e)
            )[0]
            prev = done[-1]
            connected = math.dist(prev.end[:2], m.start[:2]) <= tolerance
            me: Shape = (m.start[:2], m.end[:2], m.arc)
            ends = (m.start[:2], m.end[:2])
            for j in cand:
                if connected and j == len(done) - 1:
                    continue
                o = done[j]
                theirs = (o.start[:2], o.end[:2])
                for p in intersections(me, (o.start[:2], o.end[:2], o.arc), tolerance):
                    shared = (
                        min(math.dist(p, q) for q in ends) <= 10 * tolerance
                        and min(math.dist(p, q) for q in theirs) <= 10 * tolerance
                    )
                    if not shared:
                        rep.violations.append(
                            Violation(
                                m.file,
                                m.line,
                                m.text,
                                "crossing",
                                f"meets the bead of line {o.line} (layer z={key}) at "
                                f"({p[0]:.3f}, {p[1]:.3f})",
                                0.0,
                            )
                        )
                        break
        done.append(m)
        bb.append(bx)
        if shapes is not None and shape_boxes is not None:
            k = (round(m.start[0], 4), round(m.start[1], 4), round(m.end[0], 4), round(m.end[1], 4), m.arc)
            if k not in path_cache:
                e = path_tolerance * 2
                sel = np.nonzero(
                    (shape_boxes[:, 0] <= bx[2] + e)
                    & (shape_boxes[:, 2] >= bx[0] - e)
                    & (shape_boxes[:, 1] <= bx[3] + e)
                    & (shape_boxes[:, 3] >= bx[1] - e)
                )[0]
                pts = _samples(m, path_tolerance / 2)
                path_cache[k] = (
                    float(path_distance(pts, [shapes[i] for i in sel]).max()) if len(sel) else math.inf
                )
            dev = path_cache[k]
            if dev > path_tolerance:
                rep.violations.append(
                    Violation(
                        m.file,
                        m.line,
                        m.text,
                        "off-path",
                        f"extrudes up to {dev:.4g} mm off the toolpath (tolerance {path_tolerance:g})",
                        dev,
                    )
                )
    rep.stats = {
        "moves": len(prog.moves),
        "printing moves": sum(1 for m in prog.moves if m.printing),
        "unchecked moves": prog.unchecked,
        "layers": len(layers),
        "print length mm": print_len,
        "travel length mm": travel_len,
    }
    if prog.extruded is not None:
        rep.stats["extruded E"] = prog.extruded
    if toolpath is not None and shapes:
        total = sum(s[2].length if s[2] is not None else math.dist(s[0], s[1]) for s in shapes)
        rep.stats["toolpath length mm"] = total
    return rep
