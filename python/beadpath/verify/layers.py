"""Layer by layer: a program of a print (many structures, many layers) against its scene.

:func:`print_spec` finds the layers — layer ``k`` occupies the band ``[z0 + k h, z0 + (k +
1) h]`` and is printed with the nozzle at its top — from the scene's ``print:`` section,
from options (``layer_height``, ``z0``), or from the Z of the printing moves (``h`` their
least step, the first layer one step above ``z0``). :func:`check_layers` then checks:

- ``layer``: every printing move prints at a layer's height (within ``max(tolerance,
  h / 100)``), at one Z, and in a layer the print has;
- ``clearance``: a printing move of layer ``k`` keeps its structure's clearance from the
  obstacles meeting the band of layer ``k`` (an obstacle meets a band when every source of
  it that gives a height range ``obstacles.sources[*].z`` overlaps it, touching counts); a
  travel move of layer ``k`` (the layer of the next printing move, or of the last one
  after the print) keeps the *travel clearance* from the obstacles meeting the band
  extended up by the lift height (and down and up to the move's own heights);
- ``crossing``: the beads of one layer keep the rule of ``docs/beads.md`` (the core's
  ``crossing::first_overlap_among``). The printing moves are cut into *legs* where they pass
  a design vertex of a structure of the scene (and where the bead stops); two legs keep
  their centre lines the mean of their bead widths apart outside the *joint zone* of every
  point that is an end of both (radius ``w / (2 sin(t / 2))`` for legs leaving it at an
  angle ``t``, at least ``w``, at most ``10 w``), and inside it must not cross or touch
  (distance ``<= 1e-9 w``) but within ``10^-3 w`` of the point itself; two pieces of one leg
  closer than ``w`` overlap when more than ``pi w / 2`` of path lies between them (their
  near ends trimmed by half the missing length each, as the core does: what is found is an
  overlap, a fold just inside that length may pass). A bead's width (and clearance) is
  that of the structure whose design leg lies nearest to its middle;
- ``wet-bead``: a travel move keeps the travel clearance from the *edge* of every bead
  printed before it that it is not lifted over (the centre line ``w / 2 + travel
  clearance`` away), except where the bead lies inside the zone around the travel's start
  or end, as the core plans travels (``print::travel::end_zone``): a disc of radius ``r =
  w / 2 + c`` (``w`` the widest bead of the layer printed before the travel) where at most
  one leg printed before ends at the point, ``r / sin(t / 2)`` where several do (``t`` the
  narrowest angle between them; at most ``10 max(w, r)``). A travel move passes over a bead
  when its lowest point is above the bead's top (the top of its layer's band) by more than
  the Z tolerance ``max(tolerance, h / 100)``: a travel at the nozzle height of layer ``k``
  is checked against the beads of layer ``k`` printed before it (not those of the layers
  below), a lifted one against none.

Every finding names the layer, the program line and the distance. Distances are exact
(:mod:`beadpath.verify.distance`, :mod:`beadpath.verify.pieces`) and compared with the
slack ``tolerance``; a point matches a design vertex within ``10 tolerance``.
"""

from __future__ import annotations

import bisect
import itertools
import math
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any

import numpy as np

from beadpath.errors import InvalidInputError
from beadpath.scene import MAX_LAYERS
from beadpath.verify import pieces as pc
from beadpath.verify.check import MAX_MEETINGS, Violation
from beadpath.verify.model import VMove
from beadpath.verify.obstacles import MAX_CLOSE_PAIRS, ObstacleSet, box_pairs, within_budget
from beadpath.verify.shapes import Shapes

if TYPE_CHECKING:
    from beadpath.scene import Scene

__all__ = ["PrintSpec", "StructureSpec", "check_layers", "check_length", "print_spec"]

#: Radius (in bead widths) around a shared point where two centre lines may meet.
VERTEX_ZONE = 1e-3

Pt = tuple[float, float]


@dataclass(frozen=True)
class StructureSpec:
    """One structure as the checks see it: design ``vertices`` (k, 2), ``closed``, its
    ``bead_width`` and ``clearance`` (mm)."""

    vertices: np.ndarray
    closed: bool
    bead_width: float
    clearance: float

    def legs(self) -> np.ndarray:
        """The design legs as ``ax, ay, bx, by`` rows."""
        v = self.vertices
        if len(v) < 2:
            return np.zeros((0, 4))
        ends = np.roll(v, -1, axis=0) if self.closed else v[1:]
        starts = v if self.closed else v[:-1]
        return np.column_stack([starts, ends])


@dataclass(frozen=True)
class PrintSpec:
    """The layers of a print: layer ``k``'s band ``[z0 + k h, z0 + (k + 1) h]`` (``h`` =
    ``layer_height``), printed at its top; ``layers`` the count when known; travels rise by
    ``lift_height`` and keep ``travel_clearance``; ``structures`` the scene's; ``source``
    says where the heights came from (``scene``, ``options`` or ``moves``)."""

    z0: float
    layer_height: float
    layers: int | None
    lift_height: float
    travel_clearance: float
    structures: list[StructureSpec]
    source: str
    notes: list[str] = field(default_factory=list)

    def band(self, k: int) -> tuple[float, float]:
        """The band of heights (bottom, top) of layer ``k`` (mm)."""
        return self.z0 + k * self.layer_height, self.z0 + (k + 1) * self.layer_height

    def nozzle(self, k: int) -> float:
        """The nozzle's height printing layer ``k`` (mm): the top of its band."""
        return self.z0 + (k + 1) * self.layer_height

    def layer_of(self, z: float) -> int:
        """The layer printed at (or nearest to) nozzle height ``z``, within
        ±:data:`~beadpath.scene.MAX_LAYERS` (a Z of 1e300 or inf is a layer above every print,
        not an integer of 300 digits)."""
        k = (z - self.z0) / self.layer_height
        if not math.isfinite(k):
            return MAX_LAYERS if k > 0 else -MAX_LAYERS
        return min(max(round(k) - 1, -MAX_LAYERS), MAX_LAYERS)

    @property
    def z_tolerance(self) -> float:
        """How far (mm) a printing move's Z may be off its layer's height: 1 % of ``h``."""
        return 0.01 * self.layer_height


def check_length(name: str, value: Any, positive: bool = False, minimum: float | None = None) -> float | None:
    """``value`` (mm) as a float when it is ``None`` or a finite number (``> 0`` when
    ``positive``, ``>= minimum`` when given); else :class:`InvalidInputError` naming
    ``name`` and the value."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InvalidInputError(f"invalid {name} = {value!r}: must be a finite number (mm)")
    if positive and value <= 0:
        raise InvalidInputError(f"invalid {name} = {value:g}: must be > 0 (mm)")
    if minimum is not None and value < minimum:
        raise InvalidInputError(f"invalid {name} = {value:g}: must be >= {minimum:g} (mm)")
    return float(value)


def _structures(scene: Scene) -> list[StructureSpec]:
    """The scene's structures (a print's list, or the one ``structure``)."""
    out = []
    if hasattr(scene, "print_structures"):
        for s in scene.print_structures():
            w = float(s.bead_width if s.bead_width is not None else scene.bead_width)
            c = scene.clearance_for(w) if hasattr(scene, "clearance_for") else scene.effective_clearance
            out.append(
                StructureSpec(np.asarray(s.vertices, np.float64).reshape(-1, 2), s.kind == "closed", w, c)
            )
        return out
    s = scene.structure
    return [
        StructureSpec(
            np.asarray(s.vertices, np.float64).reshape(-1, 2),
            s.closed,
            float(scene.bead_width),
            float(scene.effective_clearance),
        )
    ]


def _print_zs(moves: list[VMove], tol: float) -> list[float]:
    """The distinct Z (clustered within ``tol``) of the printing moves, ascending."""
    zs = sorted({m.end[2] for m in moves if m.printing and not math.isnan(m.end[2])})
    out: list[float] = []
    for z in zs:
        if not out or z - out[-1] > tol:
            out.append(z)
    return out


def print_spec(
    scene: Scene,
    moves: list[VMove] | None = None,
    *,
    layer_height: float | None = None,
    z0: float | None = None,
    travel_clearance: float | None = None,
    lift_height: float | None = None,
) -> PrintSpec:
    """The layers of ``scene``'s print: its ``print:`` section (:meth:`Scene.layer_band`,
    :meth:`Scene.lift_height`, :meth:`Scene.travel_clearance`) unless the options say
    otherwise; for a scene that is not a print without ``layer_height``, from the Z of the
    printing ``moves``. Raises :class:`~beadpath.errors.InvalidInputError` naming a bad
    option."""
    layer_height = check_length("layer_height", layer_height, positive=True)
    z0 = check_length("z0", z0)
    travel_clearance = check_length("travel_clearance", travel_clearance, minimum=0.0)
    lift_height = check_length("lift_height", lift_height, minimum=0.0)
    notes: list[str] = []
    is_print = bool(getattr(scene, "is_print", lambda: False)())
    count: int | None = None
    if is_print:
        h0, base = float(scene.layer_height()), float(scene.layer_band(0)[0])
        count = int(scene.layer_count())
        for name, given, own in (("layer_height", layer_height, h0), ("z0", z0, base)):
            if given is not None and given != own:
                notes.append(f"{name} = {given:g} given; the scene's print says {own:g}")
        h = h0 if layer_height is None else layer_height
        base = base if z0 is None else z0
        source = "scene" if layer_height is None and z0 is None else "options"
    elif layer_height is not None:
        h, base, source = layer_height, 0.0 if z0 is None else z0, "options"
    else:
        zs = _print_zs(moves or [], 1e-6 * max(1.0, scene.bead_width))
        gaps = np.diff(zs)
        if len(gaps):
            h = float(gaps.min())
        elif zs and z0 is not None and zs[0] > z0:
            h = zs[0] - z0
        else:
            h = scene.bead_width / 2
        base = z0 if z0 is not None else (zs[0] - h if zs else 0.0)
        source = "moves"
    if lift_height is None:
        lift_height = float(scene.lift_height()) if is_print and layer_height is None else 2 * h
    if travel_clearance is None:
        tc = getattr(scene, "travel_clearance", None)
        travel_clearance = float(tc()) if callable(tc) else float(scene.effective_clearance)
    return PrintSpec(base, h, count, lift_height, travel_clearance, _structures(scene), source, notes)


# ------------------------------------------------------------------ obstacles by height


class _Layered:
    """The scene's obstacles (all heights) with, per obstacle, what decides the bands it
    meets; :meth:`meeting` gives the obstacles of a band as an :class:`ObstacleSet` whose
    names are the full set's."""

    def __init__(self, scene: Scene) -> None:
        obs = scene.obstacles
        sources = [s for s in obs.sources if s.z is not None]
        if not (obs.regions or obs.polylines or obs.rasters):
            # the scene's own lists (circles_array() leaves out what misses the print's heights)
            circles = np.asarray(obs.circles, np.float64).reshape(-1, 3)
            self.full = ObstacleSet(circles, [np.asarray(p, np.float64).reshape(-1, 2) for p in obs.polygons])
            owner = np.array(
                [("circles", i) for i in range(len(obs.circles))]
                + [("polygons", j) for j in range(len(obs.polygons))],
                dtype=object,
            ).reshape(-1, 2)
        else:
            prims = _lower_all(scene)
            self.full = ObstacleSet(prims.circles, prims.polygons)

            def name(kind: str, index: int) -> str:
                lst, i = prims.owner(kind, index)
                src = obs.source_of(lst, i)
                return f"obstacles.{lst}[{i}]" + (f" ({src.label()})" if src is not None else "")

            self.full.owners = name
            rows = [prims.owner("circles", i) for i in range(len(prims.circles))]
            rows += [prims.owner("polygons", j) for j in range(len(prims.polygons))]
            owner = np.array(rows, dtype=object).reshape(-1, 2)
        kinds = np.array(owner[:, 0].tolist() if len(owner) else [], dtype=object)
        index = np.array(owner[:, 1].tolist() if len(owner) else [], np.int64)
        self.sources = sources
        #: per source with heights: the obstacles (of :attr:`full`) it covers
        self.covers = [
            np.flatnonzero((kinds == src.kind) & (index >= src.first) & (index < src.first + src.count))
            for src in sources
        ]
        self._cache: dict[bytes, ObstacleSet] = {}

    def mask(self, band: tuple[float, float]) -> np.ndarray:
        """Which obstacles (of :attr:`full`) meet ``band``: those no source of which
        gives a height range that misses it."""
        keep = np.ones(len(self.full), bool)
        lo, hi = band
        for src, covers in zip(self.sources, self.covers, strict=True):
            if not (src.z[0] <= hi and lo <= src.z[1]):
                keep[covers] = False
        return keep

    def meeting(self, band: tuple[float, float]) -> tuple[ObstacleSet, np.ndarray]:
        """The obstacles meeting ``band`` and their indices in the full set."""
        keep = self.mask(band) if self.sources else np.ones(len(self.full), bool)
        which = np.flatnonzero(keep)
        key = np.packbits(keep).tobytes() + len(keep).to_bytes(8, "little")
        if key not in self._cache:
            if keep.all():
                self._cache[key] = self.full
            else:
                nc = len(self.full.circles)
                circles = self.full.circles[which[which < nc]]
                polys = [self.full.polygons[j - nc] for j in which[which >= nc].tolist()]
                self._cache[key] = ObstacleSet(circles, polys)
        return self._cache[key], which


def _lower_all(scene: Scene):
    """The circles and polygons of every obstacle of ``scene``, whatever its height."""
    from beadpath.primitives import KIND_CODES, lower

    keep = {kind: np.ones(len(getattr(scene.obstacles, kind)), bool) for kind in KIND_CODES}
    try:
        return lower(scene, keep)  # type: ignore[call-arg]
    except TypeError:  # a lower() without masks: the heights come from structure.z
        from types import SimpleNamespace

        return lower(SimpleNamespace(obstacles=scene.obstacles, structure=SimpleNamespace(z=None)))  # type: ignore[arg-type]


# ------------------------------------------------------------------ the pieces of the beads


@dataclass
class _Leg:
    """A leg of a layer's bead: its ends (points), the headings away from them into the
    leg, its length so far, bead width and clearance, and its chain (continuous bead)."""

    start: Pt
    end: Pt
    away_start: float | None
    away_end: float | None
    length: float
    width: float
    clearance: float
    chain: int
    layer: int
    last_move: int


@dataclass
class _Beads:
    """Every printing move cut into pieces: per piece its shape, its move (index into
    the program's moves), leg (index into :attr:`legs`), the path length from its leg's
    start (``at``) and its layer; :attr:`chains` lists the pieces of each continuous bead."""

    shapes: list[pc.Shape] = field(default_factory=list)
    move: list[int] = field(default_factory=list)
    leg: list[int] = field(default_factory=list)
    at: list[float] = field(default_factory=list)
    layer: list[int] = field(default_factory=list)
    legs: list[_Leg] = field(default_factory=list)
    chains: list[list[int]] = field(default_factory=list)


def _joints(spec: PrintSpec) -> np.ndarray:
    """Every design vertex of the print's structures (n, 2), without repeats."""
    pts = [s.vertices for s in spec.structures if len(s.vertices)]
    if not pts:
        return np.zeros((0, 2))
    return np.unique(np.concatenate(pts), axis=0)


class _Owner:
    """Which structure a bead belongs to: the one with the design leg nearest to a point
    of it (only asked when the structures' bead widths or clearances differ)."""

    def __init__(self, spec: PrintSpec) -> None:
        legs = [s.legs() for s in spec.structures]
        self.legs = np.concatenate(legs) if legs else np.zeros((0, 4))
        self.of = np.repeat(np.arange(len(legs)), [len(g) for g in legs])
        self.uniform = len({(s.bead_width, s.clearance) for s in spec.structures}) <= 1

    def __call__(self, points: np.ndarray) -> np.ndarray:
        if self.uniform or len(self.legs) == 0 or len(points) == 0:
            return np.zeros(len(points), np.int64)
        from beadpath.verify.distance import point_segment

        out = np.empty(len(points), np.int64)
        ax, ay, bx, by = self.legs.T
        for lo in range(0, len(points), 2048):
            p = points[lo : lo + 2048]
            d = point_segment(p[:, :1], p[:, 1:], ax, ay, bx, by)
            out[lo : lo + 2048] = self.of[np.argmin(d, axis=1)]
        return out


def _shape(m: VMove) -> pc.Shape:
    return (m.start[:2], m.end[:2], m.arc)


def _build_beads(
    moves: list[VMove], layer_of: dict[int, int], spec: PrintSpec, who: dict[int, int], tol_j: float
) -> _Beads:
    """Cut each layer's printing moves into chains (continuous beads: each move starting
    where the one before it in the program ended, in the same layer) and legs (split at
    every design vertex a move passes within ``tol_j``, and at the chain's ends)."""
    beads = _Beads()
    joints = _joints(spec)
    printing = sorted(layer_of)
    splits: dict[int, list[tuple[float, Pt]]] = {}
    if printing and len(joints):
        shapes = Shapes.of([_shape(moves[k]) for k in printing])
        mi, ji = box_pairs(shapes.boxes(), np.column_stack([joints, joints]), tol_j)
        if len(mi):
            near = shapes.point_distance(mi, joints[ji, 0], joints[ji, 1]) <= tol_j
            for a, b in zip(mi[near].tolist(), ji[near].tolist(), strict=True):
                k, p = printing[a], (float(joints[b, 0]), float(joints[b, 1]))
                splits.setdefault(k, []).append((pc.nearest_t(_shape(moves[k]), p), p))

    def new_leg(start: Pt, k: int) -> None:
        s = spec.structures[who[k]]
        beads.legs.append(
            _Leg(
                start,
                start,
                None,
                None,
                0.0,
                s.bead_width,
                s.clearance,
                len(beads.chains) - 1,
                layer_of[k],
                k,
            )
        )

    def add_piece(shape: pc.Shape, k: int) -> None:
        leg, n = beads.legs[-1], pc.length(shape)
        if leg.away_start is None:
            leg.away_start = pc.heading_at(shape, 0.0)
        h = pc.heading_at(shape, 1.0)
        leg.away_end = None if h is None else h + math.pi
        beads.shapes.append(shape)
        beads.move.append(k)
        beads.leg.append(len(beads.legs) - 1)
        beads.at.append(leg.length)
        beads.layer.append(layer_of[k])
        beads.chains[-1].append(len(beads.shapes) - 1)
        leg.length += n
        leg.end = shape[1]
        leg.last_move = k

    prev: int | None = None
    for k in printing:
        m = moves[k]
        shape = _shape(m)
        connected = (
            prev is not None
            and layer_of[prev] == layer_of[k]
            and math.dist(moves[prev].end[:2], m.start[:2]) <= tol_j
            and sum(moves[i].xy_length for i in range(prev + 1, k)) <= tol_j
        )
        if not connected:
            beads.chains.append([])
            new_leg(shape[0], k)
        n, at = pc.length(shape), 0.0
        for t, p in sorted(splits.get(k, [])):
            if (t - at) * n > tol_j:
                add_piece(pc.sub(shape, at, t), k)
            leg = beads.legs[-1]
            if leg.length > tol_j:  # the leg ends at the design vertex, the next starts there
                leg.end = p
                new_leg(p, k)
            else:  # nothing printed yet: the leg starts at the design vertex
                leg.start = leg.end = p
            at = max(at, t)
        if (1.0 - at) * n > tol_j:
            add_piece(pc.sub(shape, at, 1.0) if at > 0 else shape, k)
        prev = k
    return beads


def _shared_zones(a: _Leg, b: _Leg, w: float, tol_j: float) -> list[tuple[Pt, float]]:
    """The points that are an end of both legs, each with its joint zone's radius."""
    out: list[tuple[Pt, float]] = []
    for pa, ha in ((a.start, a.away_start), (a.end, a.away_end)):
        for pb, hb in ((b.start, b.away_start), (b.end, b.away_end)):
            if math.dist(pa, pb) <= tol_j and not any(math.dist(v, pa) <= tol_j for v, _ in out):
                z = w if ha is None or hb is None else pc.zone_of_angle(pc.angle_between(ha, hb), w)
                out.append((pa, z))
    return out


def _take(shapes: Shapes, idx: np.ndarray) -> Shapes:
    """The shapes ``idx`` of ``shapes``."""
    return Shapes(*(getattr(shapes, f.name)[idx] for f in fields(Shapes)))


# ------------------------------------------------------------------ the checks


def _fmt(x: float) -> str:
    return f"{x:.4g}"


class _Found:
    """Findings per (move, other move): the least distance kept."""

    def __init__(self) -> None:
        self.best: dict[tuple[int, int], tuple[float, str, float]] = {}
        self.others: dict[int, int] = {}

    def add(self, k: int, other: int, d: float, what: str, limit: float) -> None:
        key = (k, other)
        if key not in self.best:
            self.others[k] = self.others.get(k, 0) + 1
        if key not in self.best or d < self.best[key][0]:
            self.best[key] = (d, what, limit)

    def full(self, k: int, other: int) -> bool:
        """Whether move ``k`` has :data:`~beadpath.verify.check.MAX_MEETINGS` other moves
        already and ``other`` is not one of them (a block of lines repeated a thousand times
        would make every move meet every copy: the square of the program's size)."""
        return self.others.get(k, 0) >= MAX_MEETINGS and (k, other) not in self.best

    def sorted(self) -> list[tuple[int, int, tuple[float, str, float], str]]:
        """``(k, other, (distance, what, limit), note)`` by move; ``note`` says, on a move's
        :data:`~beadpath.verify.check.MAX_MEETINGS`-th finding, that more are not named."""
        out, named = [], dict.fromkeys(self.others, 0)
        for (k, other), best in sorted(self.best.items()):
            named[k] += 1
            note = (
                f" (and maybe more: at most {MAX_MEETINGS} are named per move)"
                if named[k] == MAX_MEETINGS
                else ""
            )
            out.append((k, other, best, note))
        return out


def check_layers(
    moves: list[VMove],
    shapes: Shapes,
    scene: Scene,
    spec: PrintSpec,
    tolerance: float,
) -> tuple[list[list[tuple[int, Violation]]], dict[str, float], dict[int, int]]:
    """The layer checks of the module doc: the findings per check (``layer``,
    ``clearance``, ``crossing``, ``wet-bead``) as ``(move index, violation)`` lists, the
    stats, and each printing move's layer."""
    ztol = max(tolerance, spec.z_tolerance)
    tol_j = max(10 * tolerance, 1e-9 * max(1.0, scene.bead_width))
    layer_of: dict[int, int] = {}
    found_layer: list[tuple[int, Violation]] = []

    def bad_layer(k: int, layer: int | None, detail: str) -> None:
        m = moves[k]
        found_layer.append((k, Violation(m.file, m.line, m.text, "layer", detail, 0.0, layer)))

    h = spec.layer_height
    for k, m in enumerate(moves):
        if not m.printing:
            continue
        za, zb = m.start[2], m.end[2]
        if math.isnan(zb):
            bad_layer(k, None, "prints at an unknown Z: its layer cannot be told")
            continue
        layer = spec.layer_of(zb)
        layer_of[k] = layer
        if not math.isnan(za) and abs(za - zb) > ztol:
            bad_layer(k, layer, f"layer {layer}: prints while Z changes from {za:g} to {zb:g}")
        off = abs(zb - spec.nozzle(layer))
        if off > ztol:
            bad_layer(
                k,
                layer,
                f"prints at Z {zb:g}, {_fmt(off)} mm off the height of layer {layer} "
                f"({spec.nozzle(layer):g}; layer height {h:g}, z0 {spec.z0:g})",
            )
        elif layer < 0 or (spec.layers is not None and layer >= spec.layers):
            n = spec.layers
            has = f"the print's layers are 0 to {n - 1}" if n is not None else "below the first layer"
            bad_layer(k, layer, f"prints layer {layer} at Z {zb:g}: {has}")

    # each travel move's layer: that of the next printing move (the last one's at the end)
    travel_of: dict[int, int] = {}
    groups: list[list[int]] = []
    current: list[int] = []
    for k, m in enumerate(moves):
        if m.printing:
            if current:
                groups.append(current)
                current = []
        else:
            current.append(k)
    if current:
        groups.append(current)
    after = sorted(layer_of)
    group_of: dict[int, int] = {}
    for g, ks in enumerate(groups):
        nxt = bisect.bisect_left(after, ks[-1])
        if nxt < len(after):
            layer = layer_of[after[nxt]]
        elif after:
            layer = layer_of[after[-1]]
        else:
            z = moves[ks[0]].end[2]
            layer = spec.layer_of(z) if not math.isnan(z) else 0
        for k in ks:
            travel_of[k] = layer
            group_of[k] = g

    owner = _Owner(spec)
    printing = sorted(layer_of)
    mids = np.array([pc.point_at(_shape(moves[k]), 0.5) for k in printing]).reshape(-1, 2)
    who = dict(zip(printing, owner(mids).tolist(), strict=True))
    found_clear = _obstacles(moves, shapes, scene, spec, layer_of, travel_of, who, tolerance)
    beads = _build_beads(moves, layer_of, spec, who, tol_j)
    found_cross = _crossings(moves, beads, layer_of, tolerance, tol_j)
    found_wet = _wet_beads(moves, shapes, beads, spec, groups, group_of, travel_of, tolerance, tol_j, ztol)
    stats = {
        "layers": len(set(layer_of.values())),
        "layer height mm": h,
        "legs": sum(1 for g in beads.legs if g.length > 0),
    }
    return [found_layer, found_clear, found_cross, found_wet], stats, layer_of


def _obstacles(
    moves: list[VMove],
    shapes: Shapes,
    scene: Scene,
    spec: PrintSpec,
    layer_of: dict[int, int],
    travel_of: dict[int, int],
    who: dict[int, int],
    tolerance: float,
) -> list[tuple[int, Violation]]:
    """Moves closer than their clearance to an obstacle of their band (module doc)."""
    lay = _Layered(scene)
    if len(lay.full) == 0:
        return []
    h = spec.layer_height
    bands: dict[tuple[tuple[float, float], float, bool], list[int]] = {}
    for k, m in enumerate(moves):
        if m.printing:
            if k in layer_of:
                band, c = spec.band(layer_of[k]), spec.structures[who[k]].clearance
            else:
                band, c = (-math.inf, math.inf), max(s.clearance for s in spec.structures)
            bands.setdefault((band, c, False), []).append(k)
        else:
            lo, hi = spec.band(travel_of[k])
            hi += spec.lift_height
            zs = [z for z in (m.start[2], m.end[2]) if not math.isnan(z)]
            if zs:
                lo, hi = min(lo, min(zs) - h), max(hi, max(zs))
            bands.setdefault(((lo, hi), spec.travel_clearance, True), []).append(k)
    found = []
    for (band, c, travel), ks in bands.items():
        oset, which = lay.meeting(band)
        if len(oset) == 0:
            continue
        idx = np.asarray(ks, np.int64)
        near = oset.nearest(_take(shapes, idx), reach=c + max(tolerance, 0.0))
        bad = np.nonzero((near.distance < c - tolerance) | (near.distance <= 0))[0].tolist()
        for b in bad:
            k, d = ks[b], float(near.distance[b])
            m = moves[k]
            layer = travel_of[k] if travel else layer_of.get(k)
            name = lay.full.name(int(which[near.index[b]]))
            head = "" if layer is None else f"layer {layer}: "
            kind = "travel clearance" if travel else "clearance"
            detail = f"{head}{'travel ' if travel else ''}{_fmt(d)} mm from {name}; {kind} is {c:g} mm"
            found.append((k, Violation(m.file, m.line, m.text, "clearance", detail, c - d, layer)))
    found.sort(key=lambda t: t[0])
    return found


def _crossings(
    moves: list[VMove], beads: _Beads, layer_of: dict[int, int], tolerance: float, tol_j: float
) -> list[tuple[int, Violation]]:
    """Beads of one layer closer than the rule allows (module doc), one finding per pair
    of moves (on the later one, with the least distance)."""
    if not beads.shapes:
        return []
    ps = Shapes.of(beads.shapes)
    boxes = ps.boxes()
    layer = np.asarray(beads.layer)
    leg = np.asarray(beads.leg)
    width = np.array([g.width for g in beads.legs])[leg]
    reach = float(width.max())
    found = _Found()
    examined = 0
    # inside a joint zone only a true crossing or touch counts (exactly 0 for crossing shapes),
    # as in the core: two legs leaving a point at a shallow angle are close just past it
    eps = 1e-9 * reach
    for lay in np.unique(layer).tolist():
        idx = np.flatnonzero(layer == lay)
        i, j = box_pairs(boxes[idx], boxes[idx], reach)
        keep = i < j
        gi, gj = idx[i[keep]], idx[j[keep]]
        if not len(gi):
            continue
        w = np.where(leg[gi] == leg[gj], width[gi], 0.5 * (width[gi] + width[gj]))
        d = ps.shape_distance(gi, ps, gj)
        close = d < w - tolerance
        examined += int(close.sum())
        within_budget(examined, MAX_CLOSE_PAIRS, "pairs of beads closer than their width")
        for p, q, wp in zip(*(a[close].tolist() for a in (gi, gj, w)), strict=True):
            a, b = beads.shapes[p], beads.shapes[q]
            mp, mq = beads.move[p], beads.move[q]
            if found.full(mq, mp):
                continue
            if beads.leg[p] == beads.leg[q]:
                between = beads.at[q] - (beads.at[p] + pc.length(a))
                missing = 0.5 * math.pi * wp - between
                ta = pc.trim(a, 0.0, 0.5 * missing) if missing > 0 else a
                tb = pc.trim(b, 0.5 * missing, 0.0) if missing > 0 else b
                if ta is None or tb is None:
                    continue
                dd = pc.distance([ta], [tb])
                if dd < wp - tolerance:
                    found.add(mq, mp, dd, "leg", wp)
                continue
            zones = _shared_zones(beads.legs[beads.leg[p]], beads.legs[beads.leg[q]], wp, tol_j)
            dd = pc.distance(pc.outside(a, zones), pc.outside(b, zones))
            if dd < wp - tolerance:
                found.add(mq, mp, dd, "near", wp)
            elif zones:
                tiny = [(v, VERTEX_ZONE * wp) for v, _ in zones]
                dd = pc.distance(pc.outside(a, tiny), pc.outside(b, tiny))
                if dd <= eps:
                    found.add(mq, mp, dd, "zone", wp)
    out = []
    for k, other, (d, what, w), more in found.sorted():
        m, o = moves[k], moves[other]
        lay = layer_of[k]
        if what == "zone":
            detail = f"layer {lay}: crosses the bead of line {o.line} inside their joint zone ({_fmt(d)} mm)"
        else:
            same = " (the same leg, more than pi w / 2 of path between)" if what == "leg" else ""
            detail = (
                f"layer {lay}: {_fmt(d)} mm from the bead of line {o.line}{same}; centre lines must "
                f"be {w:g} mm apart outside the joint zones"
            )
        out.append((k, Violation(m.file, m.line, m.text, "crossing", detail + more, w - d, lay)))
    return out


def _wet_beads(
    moves: list[VMove],
    shapes: Shapes,
    beads: _Beads,
    spec: PrintSpec,
    groups: list[list[int]],
    group_of: dict[int, int],
    travel_of: dict[int, int],
    tolerance: float,
    tol_j: float,
    ztol: float,
) -> list[tuple[int, Violation]]:
    """Travel moves closer than the travel clearance to the edge of a wet bead they are
    not lifted over (module doc), one finding per (travel move, bead move)."""
    travels = np.asarray(sorted(travel_of), np.int64)
    if not beads.shapes or not len(travels):
        return []
    ps = Shapes.of(beads.shapes)
    pboxes = ps.boxes()
    width = np.array([g.width for g in beads.legs])[np.asarray(beads.leg)]
    need = width / 2 + spec.travel_clearance
    piece_move = np.asarray(beads.move)
    piece_layer = np.asarray(beads.layer)
    tops = spec.z0 + (piece_layer + 1) * spec.layer_height
    zmin = np.array([min(moves[k].start[2], moves[k].end[2]) for k in travels.tolist()], np.float64)
    zmin = np.where(np.isnan(zmin), -math.inf, zmin)
    # the lowest layer whose beads' tops a travel move is not above: it meets those beads
    # and the ones of the layers over it (printed before it)
    low = np.where(
        np.isfinite(zmin), np.ceil((zmin - ztol - spec.z0) / spec.layer_height - 1 - 1e-9), piece_layer.min()
    ).astype(np.int64)
    reach = float(need.max())
    tks, pjs = [], []
    tboxes = _take(shapes, travels).boxes()
    for j0 in np.unique(low).tolist():
        ts = np.flatnonzero(low == j0)
        ps_idx = np.flatnonzero((piece_layer >= j0) & (piece_move < travels[ts].max()))
        if not len(ps_idx):
            continue
        a, b = box_pairs(tboxes[ts], pboxes[ps_idx], reach)
        tk, pj = travels[ts[a]], ps_idx[b]
        keep = (piece_move[pj] < tk) & (zmin[ts[a]] <= tops[pj] + ztol)
        tks.append(tk[keep])
        pjs.append(pj[keep])
    if not tks:
        return []
    tk, pj = np.concatenate(tks), np.concatenate(pjs)
    if not len(tk):
        return []
    d = shapes.shape_distance(tk, ps, pj)
    close = d < need[pj] - tolerance
    within_budget(int(close.sum()), MAX_CLOSE_PAIRS, "pairs of travels and wet beads within reach")
    found = _Found()
    legs = beads.legs
    ends = np.array([(*g.start, *g.end) for g in legs], np.float64).reshape(-1, 4)
    leg_layer = np.array([g.layer for g in legs], np.int64)
    leg_last = np.array([g.last_move for g in legs], np.int64)
    leg_width = np.array([g.width for g in legs])
    zones_of: dict[tuple[int, int], list[tuple[Pt, float]]] = {}
    for k, p in zip(tk[close].tolist(), pj[close].tolist(), strict=True):
        g, lay = group_of[k], beads.layer[p]
        if (g, lay) not in zones_of:
            first = groups[g][0]
            wet = np.flatnonzero((leg_layer == lay) & (leg_last < first))
            s, e = moves[groups[g][0]].start[:2], moves[groups[g][-1]].end[:2]
            zones_of[(g, lay)] = [
                (x, _end_zone(legs, wet, ends, leg_width, x, spec.travel_clearance, tol_j)) for x in (s, e)
            ]
        if found.full(k, beads.move[p]):
            continue
        zones = zones_of[(g, lay)]
        dd = pc.distance([_shape(moves[k])], pc.outside(beads.shapes[p], zones))
        if dd < need[p] - tolerance:
            found.add(k, beads.move[p], dd, "near", float(need[p]))
    out = []
    for k, other, (dist, _, need_k), more in found.sorted():
        m, o = moves[k], moves[other]
        lay = travel_of[k]
        half = need_k - spec.travel_clearance
        detail = (
            f"layer {lay}: travel {_fmt(dist)} mm from the centre line of the wet bead of line "
            f"{o.line}; needs {need_k:g} mm (half the bead {half:g} + travel clearance "
            f"{spec.travel_clearance:g}){more}"
        )
        out.append((k, Violation(m.file, m.line, m.text, "wet-bead", detail, need_k - dist, lay)))
    return out


def _end_zone(
    legs: list[_Leg],
    wet: np.ndarray,
    ends: np.ndarray,
    width: np.ndarray,
    x: Pt,
    c: float,
    tol_j: float,
) -> float:
    """The radius of the zone around a travel's end ``x`` within which the wet beads
    (legs ``wet``) are not obstacles, as the core's ``print::travel::end_zone``: ``r = w /
    2 + c`` (``w`` the widest wet bead) where at most one wet leg ends at ``x``; where
    several do, ``r / sin(t / 2)`` for the narrowest angle ``t`` between them (at most
    :data:`~beadpath.verify.pieces.MAX_ZONE` times ``max(w, r)``)."""
    if not len(wet):
        return 0.0
    widest = float(width[wet].max())
    r = 0.5 * widest + c
    e = ends[wet]
    at_start = np.hypot(e[:, 0] - x[0], e[:, 1] - x[1]) <= tol_j
    at_end = np.hypot(e[:, 2] - x[0], e[:, 3] - x[1]) <= tol_j
    heads = [legs[i].away_start for i in wet[at_start].tolist()]
    heads += [legs[i].away_end for i in wet[at_end & ~at_start].tolist()]
    heads = sorted(h % pc.TWO_PI for h in heads if h is not None)
    if len(heads) < 2:
        return r * (1 + 1e-9) + 1e-9
    gaps = [b - a for a, b in itertools.pairwise(heads)] + [heads[0] + pc.TWO_PI - heads[-1]]
    narrowest = min(math.pi, *gaps)
    sine = math.sin(0.5 * narrowest)
    cap = pc.MAX_ZONE * max(widest, r)
    z = cap if sine * cap <= r else r / sine
    return z * (1 + 1e-9) + 1e-9
