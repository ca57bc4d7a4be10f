"""The checker: every move of a parsed program against the scene (and optionally the toolpath).

Checks, for every move whose start is known:

- ``workspace``: the move (an arc by its exact bounding box) stays in the workspace;
- ``clearance``: its exact distance from every obstacle region is at least the scene's
  clearance. The distances are verify's own (:mod:`beadpath.verify.obstacles` over
  :mod:`beadpath.verify.distance`: closed-form point / segment / arc distances in numpy),
  never the core's, so that a bug in the planner's geometry cannot hide itself; the
  nearest obstacle is named from the same computation;

and for printing moves:

- ``crossing``: it does not meet a bead printed earlier in the same layer (same Z), except
  at a vertex both share; the move right before it (when connected) is exempt;
- ``off-path`` (only with a toolpath): it stays within ``path_tolerance`` of the toolpath
  (sampled every ``path_tolerance / 2``, so exact to 1.25 x the tolerance; every
  :data:`MIN_STEP` / 2 when the tolerance is smaller; for a print's toolpath, of the stroke
  plans of the move's layer).

**A print** (a scene with ``structures:`` or ``print:``, or when layers are asked for:
``layers=`` a :class:`~beadpath.verify.layers.PrintSpec`) is checked layer by layer
instead (:mod:`beadpath.verify.layers`): the obstacles of each layer's band only, the
travel clearance for travel moves, the beads of a layer against the rule of
``docs/beads.md`` (``crossing``, with joint zones at the design vertices), travels against
the wet beads (``wet-bead``) and every printing move at a layer's height (``layer``).

Distances are compared with a slack ``tolerance`` (default 1 µm) for the rounding of
coordinates in the program text; both tolerances must be finite and in [0, bead width]
(:func:`check_tolerance`).

What cannot be checked fails too: every move from an unknown position after the approach
(homing, a joint move, a relative move from nowhere), every printing move from an unknown
position and every statement the reader does not understand is a violation ``unchecked``
or ``unsupported``, unless ``allow_unchecked`` (then a note counts them). The approach — the
moves before the first known position that do not print — is expected and counted apart.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from beadpath.errors import InvalidInputError
from beadpath.verify.elements import element_shape
from beadpath.verify.geometry import Shape, intersections, path_distance
from beadpath.verify.model import ParsedProgram, ParseError, VMove
from beadpath.verify.obstacles import ObstacleSet, box_pairs
from beadpath.verify.shapes import Shapes

if TYPE_CHECKING:
    from beadpath.api import PlanResult
    from beadpath.print_result import PrintResult
    from beadpath.scene import Scene
    from beadpath.verify.layers import PrintSpec

__all__ = ["MIN_STEP", "Report", "Violation", "check_program", "check_tolerance", "toolpath_shapes"]


#: Smallest sampling step of the off-path check (mm), used when ``path_tolerance`` is below it.
MIN_STEP = 0.01
#: Most |X| or |Y| of a move (mm, a million km): past it a distance squared overflows.
MAX_COORDINATE = 1e12
#: Most beads one move is said to meet (``crossing``): a block of lines repeated a thousand
#: times would make every move meet every copy, a report the square of the program's size.
MAX_MEETINGS = 16


@dataclass(frozen=True)
class Violation:
    """One problem: where (file, line, the statement), ``what`` (``workspace``,
    ``clearance``, ``crossing``, ``off-path``, ``unchecked``, ``unsupported``; for a print
    also ``layer`` and ``wet-bead``), ``detail``, ``amount`` (mm) and, when the program is
    checked layer by layer, the ``layer`` (0-based; ``None`` otherwise)."""

    file: str
    line: int
    move: str
    what: str
    detail: str
    amount: float
    layer: int | None = None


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


def toolpath_shapes(result: PlanResult | PrintResult, layer: int | None = None) -> list[Shape]:
    """The exact legs of a toolpath as segments and arcs (read from the legs' elements by
    :func:`~beadpath.verify.elements.element_shape`; a leg without elements by its points).
    For a print, the legs of every stroke plan (of layer ``layer`` only, when given)."""
    plans = getattr(result, "plans", None)
    if plans is not None:
        legs = [leg for p in plans if layer is None or layer in p.layers for leg in p.legs]
    else:
        legs = result.legs
    shapes: list[Shape] = []
    for leg in legs:
        if leg.status != "exact":
            continue
        if not leg.elements:
            pts = [tuple(p) for p in leg.points.tolist()]
            shapes += [(a, b, None) for a, b in itertools.pairwise(pts)]
        for j, el in enumerate(leg.elements):
            shapes.append(element_shape(el, f"legs[{leg.index}].elements[{j}]"))
    return shapes


#: Most points of a move sampled at once (the off-path check runs a longer move in pieces).
SAMPLE_CHUNK = 100_000


def _samples(m: VMove, step: float, lo: int = 0, hi: int | None = None) -> np.ndarray:
    """The points ``lo..hi`` (default all) of ``m`` sampled every ``step`` at most, ends included."""
    n = max(1, math.ceil(m.xy_length / step))
    end = n + 1 if hi is None else min(hi, n + 1)
    t = np.arange(lo, end, dtype=float) * (1.0 / n)  # as np.linspace(0, 1, n + 1) computes them
    if end == n + 1:
        t[-1] = 1.0
    if m.arc is not None:
        a = m.arc.start + t * m.arc.sweep
        return np.column_stack([m.arc.cx + m.arc.r * np.cos(a), m.arc.cy + m.arc.r * np.sin(a)])
    s, e = np.array(m.start[:2]), np.array(m.end[:2])
    return s + t[:, None] * (e - s)


def _workspace(
    moves: list[VMove], boxes: np.ndarray, scene: Scene, tolerance: float
) -> list[tuple[int, Violation]]:
    """Moves whose exact bounding box leaves the workspace by more than ``tolerance``."""
    w, h = scene.workspace.width, scene.workspace.height
    out = np.max(boxes * [-1, -1, 1, 1] - [0, 0, w, h], axis=1, initial=-math.inf).tolist()
    detail = "leaves the workspace [0, {w:g}] x [0, {h:g}] by {o:.4g} mm"
    return [
        (k, Violation(m.file, m.line, m.text, "workspace", detail.format(w=w, h=h, o=o), o))
        for k, (m, o) in enumerate(zip(moves, out, strict=True))
        if o > tolerance
    ]


def _clearance(
    moves: list[VMove], shapes: Shapes, scene: Scene, tolerance: float
) -> list[tuple[int, Violation]]:
    """Moves closer than the clearance (less ``tolerance``) to an obstacle, or touching one."""
    c = scene.effective_clearance
    obstacles = ObstacleSet.from_scene(scene)
    # every obstacle within c + tolerance of a move is measured; the others cannot violate
    near = obstacles.nearest(shapes, reach=c + max(tolerance, 0.0))
    bad = np.nonzero((near.distance < c - tolerance) | (near.distance <= 0))[0].tolist()
    found = []
    for k in bad:
        m, d = moves[k], float(near.distance[k])
        detail = f"{d:.4g} mm from {obstacles.name(int(near.index[k]))}; clearance is {c:g} mm"
        found.append((k, Violation(m.file, m.line, m.text, "clearance", detail, c - d)))
    return found


def _layer_key(m: VMove) -> object:
    z = m.end[2]
    return "unknown Z" if math.isnan(z) else round(z, 3)


def _meetings(m: VMove, earlier: list[VMove], skip: VMove | None, tolerance: float):
    """Per earlier bead (other than ``skip``) that ``m`` meets away from a vertex both
    share: the first such point and the bead."""
    me: Shape = (m.start[:2], m.end[:2], m.arc)
    ends = (m.start[:2], m.end[:2])
    for o in earlier:
        if o is skip:
            continue
        theirs = (o.start[:2], o.end[:2])
        for p in intersections(me, (o.start[:2], o.end[:2], o.arc), tolerance):
            near_mine = min(math.dist(p, q) for q in ends) <= 10 * tolerance
            if not (near_mine and min(math.dist(p, q) for q in theirs) <= 10 * tolerance):
                yield p, o
                break


def _crossings(moves: list[VMove], boxes: np.ndarray, tolerance: float) -> list[tuple[int, Violation]]:
    """Printing moves that meet a bead printed earlier in their layer (see the module doc),
    one violation per bead met (at most :data:`MAX_MEETINGS` per move).

    Per layer, the candidates are the earlier moves whose bounding boxes come within
    ``tolerance`` (:func:`~beadpath.verify.obstacles.box_pairs`)."""
    layers: dict[object, list[int]] = {}
    for k, m in enumerate(moves):
        if m.printing:
            layers.setdefault(_layer_key(m), []).append(k)
    found = []
    for key, ks in layers.items():
        later, first = box_pairs(boxes[ks], boxes[ks], tolerance)
        keep = first < later
        bounds, first = _groups(later[keep], len(ks)), first[keep].tolist()
        for n, k in enumerate(ks):
            m, prev = moves[k], moves[ks[n - 1]] if n else None
            connected = prev is not None and math.dist(prev.end[:2], m.start[:2]) <= tolerance
            earlier = [moves[ks[j]] for j in first[bounds[n] : bounds[n + 1]]]
            met = _meetings(m, earlier, prev if connected else None, tolerance)
            for n_met, ((x, y), o) in enumerate(itertools.islice(met, MAX_MEETINGS), 1):
                detail = f"meets the bead of line {o.line} (layer z={key}) at ({x:.3f}, {y:.3f})"
                if n_met == MAX_MEETINGS:
                    detail += f" (and maybe more: at most {MAX_MEETINGS} are named per move)"
                found.append((k, Violation(m.file, m.line, m.text, "crossing", detail, 0.0)))
    return found


def _off_path(
    moves: list[VMove], boxes: np.ndarray, path: list[Shape], path_tolerance: float
) -> list[tuple[int, Violation]]:
    """Printing moves that extrude more than ``path_tolerance`` off the toolpath ``path``
    (measured against the path's pieces whose boxes come within twice the tolerance)."""
    printing = [k for k, m in enumerate(moves) if m.printing]
    path_boxes = Shapes.of(path).boxes()
    move, piece = box_pairs(boxes[printing], path_boxes, path_tolerance * 2)
    bounds, piece = _groups(move, len(printing)), piece.tolist()
    # a move longer than the path's box (its diagonal) and twice the tolerance leaves it for sure
    lo = path_boxes[:, :2].min(axis=0, initial=math.inf) if len(path_boxes) else np.zeros(2)
    hi = path_boxes[:, 2:].max(axis=0, initial=-math.inf) if len(path_boxes) else np.zeros(2)
    longest = math.hypot(*(hi - lo)) + 2 * path_tolerance
    step = max(path_tolerance, MIN_STEP) / 2
    found = []
    cache: dict[tuple, tuple[float, bool]] = {}
    for n, k in enumerate(printing):
        m = moves[k]
        key = (round(m.start[0], 4), round(m.start[1], 4), round(m.end[0], 4), round(m.end[1], 4), m.arc)
        if key not in cache:
            near = [path[j] for j in piece[bounds[n] : bounds[n + 1]]]
            cache[key] = _deviation(m, near, step, longest) if near else (math.inf, False)
        dev, bound = cache[key]
        if dev > path_tolerance:
            up_to = "at least" if bound else "up to"
            detail = f"extrudes {up_to} {dev:.4g} mm off the toolpath (tolerance {path_tolerance:g})"
            found.append((k, Violation(m.file, m.line, m.text, "off-path", detail, dev)))
    return found


def _deviation(m: VMove, near: list[Shape], step: float, longest: float) -> tuple[float, bool]:
    """How far ``m`` goes from ``near`` (sampled every ``step``, in pieces of
    :data:`SAMPLE_CHUNK` points) and whether that is only a lower bound: a move longer than
    ``longest`` (it surely leaves the path) is sampled at :data:`SAMPLE_CHUNK` points only,
    so that a program's huge move costs no more than a short one."""
    if m.xy_length > longest and m.xy_length / step > SAMPLE_CHUNK:
        return float(path_distance(_samples(m, m.xy_length / SAMPLE_CHUNK), near).max()), True
    n = max(1, math.ceil(m.xy_length / step))
    dev = max(
        float(path_distance(_samples(m, step, a, a + SAMPLE_CHUNK), near).max())
        for a in range(0, n + 1, SAMPLE_CHUNK)
    )
    return dev, False


def _off_path_layers(
    moves: list[VMove],
    boxes: np.ndarray,
    result: PrintResult,
    layer_of: dict[int, int],
    path_tolerance: float,
    extra_path: Sequence[Shape] = (),
) -> list[tuple[int, Violation]]:
    """:func:`_off_path` layer by layer, against the stroke plans of each layer (and, in
    the first, ``extra_path``)."""
    by_layer: dict[int, list[int]] = {}
    for k, layer in layer_of.items():
        by_layer.setdefault(layer, []).append(k)
    found = []
    first = min(by_layer, default=0)
    for layer, ks in sorted(by_layer.items()):
        path = toolpath_shapes(result, layer) + (list(extra_path) if layer == first else [])
        sub = [moves[k] for k in ks]
        for n, v in _off_path(sub, boxes[ks], path, path_tolerance):
            found.append(
                (
                    ks[n],
                    Violation(v.file, v.line, v.move, v.what, f"layer {layer}: {v.detail}", v.amount, layer),
                )
            )
    found.sort(key=lambda t: t[0])
    return found


def _groups(sorted_index: np.ndarray, n: int) -> list[int]:
    """For pairs sorted by ``sorted_index`` (values in ``0..n-1``): the bounds, so that the
    pairs of value ``v`` are ``bounds[v]:bounds[v + 1]``."""
    return np.searchsorted(sorted_index, np.arange(n + 1)).tolist()


def _require_finite(moves: list[VMove], boxes: np.ndarray) -> None:
    """Raise :class:`ParseError` at the first move with a coordinate that is not finite
    (``X1e400``) or past ±:data:`MAX_COORDINATE` (``X1e308``: its distances overflow)."""
    with np.errstate(invalid="ignore"):
        bad = np.flatnonzero(~(np.abs(boxes) <= MAX_COORDINATE).all(axis=1))
    if len(bad):
        m = moves[int(bad[0])]
        raise ParseError(
            f"invalid move = {m.text[:80]!r}: its X and Y must be finite numbers within "
            f"±{MAX_COORDINATE:g} mm",
            m.file,
            m.line,
        )


def check_tolerance(name: str, value: float, bead_width: float) -> float:
    """``value`` when it is a finite number in [0, ``bead_width``]; else
    :class:`~beadpath.errors.InvalidInputError` naming ``name`` and the value."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InvalidInputError(f"invalid {name} = {value!r}: must be a number (mm)")
    if not math.isfinite(value) or not 0 <= value <= bead_width:
        raise InvalidInputError(
            f"invalid {name} = {value:g}: must be a finite number in [0, {bead_width:g}] "
            "(mm; at most the bead width)"
        )
    return float(value)


def check_program(
    prog: ParsedProgram,
    scene: Scene,
    toolpath: PlanResult | PrintResult | None = None,
    tolerance: float = 1e-3,
    path_tolerance: float = 0.1,
    allow_unchecked: bool = False,
    layers: PrintSpec | None = None,
    extra_path: Sequence[Shape] = (),
) -> Report:
    """Check every move of ``prog`` against ``scene`` (see the module doc); the violations
    come move by move, in the order workspace, clearance, crossing, off-path, then what
    could not be checked (unless ``allow_unchecked``); for a print (or with ``layers``)
    layer by layer, in the order workspace, layer, clearance, crossing, wet-bead,
    off-path. ``extra_path``: segments the program prints besides the toolpath (the
    settings' purge line, in the first layer). Raises :class:`ParseError` for a move with a
    non-finite coordinate, :class:`~beadpath.errors.InvalidInputError` for a bad tolerance."""
    from beadpath.verify.layers import check_layers, print_spec

    tolerance = check_tolerance("tolerance", tolerance, scene.bead_width)
    path_tolerance = check_tolerance("path_tolerance", path_tolerance, scene.bead_width)
    rep = Report(notes=list(prog.notes))
    moves = prog.moves
    shapes = Shapes.of([(m.start, m.end, m.arc) for m in moves])
    boxes = shapes.boxes()
    _require_finite(moves, boxes)
    if layers is None and getattr(scene, "is_print", lambda: False)():
        layers = print_spec(scene, moves)
    layer_stats: dict[str, float] = {}
    if layers is None:
        found = [
            _workspace(moves, boxes, scene, tolerance),
            _clearance(moves, shapes, scene, tolerance),
            _crossings(moves, boxes, tolerance),
        ]
        layer_of = None
    else:
        rep.notes += layers.notes
        by_layer, layer_stats, layer_of = check_layers(moves, shapes, scene, layers, tolerance)
        found = [_workspace(moves, boxes, scene, tolerance), *by_layer]
    path = toolpath_shapes(toolpath) + list(extra_path) if toolpath is not None else None
    if path is not None:
        if layer_of is not None and hasattr(toolpath, "plans"):
            found.append(_off_path_layers(moves, boxes, toolpath, layer_of, path_tolerance, extra_path))
        else:
            found.append(_off_path(moves, boxes, path, path_tolerance))
    ranked = [(k, rank, v) for rank, vs in enumerate(found) for k, v in vs]
    rep.violations = [v for _, _, v in sorted(ranked, key=lambda t: t[:2])]
    if allow_unchecked:
        if prog.skipped:
            rep.notes.append(f"{len(prog.skipped)} moves or statements could not be checked (allowed)")
    else:
        rep.violations += [Violation(s.file, s.line, s.text, s.what, s.detail, 0.0) for s in prog.skipped]
    print_len = sum(m.xy_length for m in moves if m.printing)
    rep.stats = {
        "moves": len(moves),
        "printing moves": sum(1 for m in moves if m.printing),
        "approach moves": prog.approach,
        "unchecked": prog.unchecked,
        "layers": len({_layer_key(m) for m in moves if m.printing}),
        "print length mm": print_len,
        "travel length mm": sum(m.xy_length for m in moves if not m.printing),
    }
    rep.stats.update(layer_stats)
    if prog.extruded is not None:
        rep.stats["extruded E"] = prog.extruded
    if toolpath is not None and path:
        total = sum(s[2].length if s[2] is not None else math.dist(s[0], s[1]) for s in path)
        rep.stats["toolpath length mm"] = total
    return rep
