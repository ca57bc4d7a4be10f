"""What a scene holds: counts per obstacle kind, bounds, sources, and the obstacle ids.

:func:`summarize` gives a :class:`SceneSummary` (what ``beadpath scene info`` prints, and
``--json`` writes through :meth:`SceneSummary.to_dict`); :func:`obstacle_rows` lists every
obstacle (``scene info --all``).

**Obstacle ids.** Every obstacle of a scene has one number, its place in the scene's
lists taken in the order of :data:`~beadpath.scene.OBSTACLE_LISTS`: the circles first
(ids ``0 .. nc - 1``), then the polygons (``nc .. nc + np - 1``), then the regions, the
polylines and the rasters. For a scene of circles and polygons only, an id is also the
index the planners' messages use (``lies 4.2 mm from obstacle 17``). :func:`obstacle_id`
and :func:`obstacle_at` convert between ids and ``(list, index)`` pairs; the online
events of issue 17 (``remove: [3]``) name obstacles by these ids.

**Height band.** An obstacle whose source gives a height range ``z`` that misses the
structure's band ``structure.z`` (for a print: the band of all its layers,
:meth:`~beadpath.scene.Scene.height_band`) is left out of planning
(:mod:`beadpath.primitives`); :func:`kept_masks` says which obstacles are kept, list by list.

**Prints.** For a print (:meth:`~beadpath.scene.Scene.is_print`) the summary also lists the
structures (:class:`PrintStructureInfo`), the layer count, the band of all layers and the
resolved print options (:meth:`~beadpath.scene.Scene.print_options`); for any other scene
these keys are ``None`` and left out of :meth:`SceneSummary.to_dict`.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from beadpath.errors import InvalidInputError
from beadpath.scene import OBSTACLE_LISTS

if TYPE_CHECKING:
    from beadpath.scene import Obstacles, Polyline, Raster, Scene

__all__ = [
    "Bounds",
    "KindCounts",
    "ObstacleRow",
    "PrintStructureInfo",
    "RasterInfo",
    "SceneSummary",
    "SourceRow",
    "StructureInfo",
    "kept_masks",
    "meets_band",
    "obstacle_at",
    "obstacle_id",
    "obstacle_rows",
    "summarize",
]

#: ``(xmin, ymin, xmax, ymax)`` in mm.
Bounds = tuple[float, float, float, float]


# --------------------------------------------------------------------------- obstacle ids


def _offsets(obstacles: Obstacles) -> dict[str, int]:
    """The id of the first obstacle of each list."""
    out, n = {}, 0
    for kind in OBSTACLE_LISTS:
        out[kind] = n
        n += len(getattr(obstacles, kind))
    return out


def obstacle_id(obstacles: Obstacles, kind: str, index: int) -> int:
    """The id of obstacle ``index`` of the list ``kind`` (see the module doc);
    :class:`InvalidInputError` when the scene has no such obstacle."""
    if kind not in OBSTACLE_LISTS:
        raise InvalidInputError.of("kind", repr(kind), f"must be one of {', '.join(OBSTACLE_LISTS)}")
    n = len(getattr(obstacles, kind))
    if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not 0 <= index < n:
        raise InvalidInputError.of(f"obstacles.{kind} index", repr(index), f"the scene has {n} {kind}")
    return _offsets(obstacles)[kind] + int(index)


def obstacle_at(obstacles: Obstacles, oid: int) -> tuple[str, int]:
    """The ``(list, index)`` of the obstacle numbered ``oid`` (see the module doc);
    :class:`InvalidInputError` when no obstacle has that id."""
    total = obstacles.count()
    if isinstance(oid, bool) or not isinstance(oid, (int, np.integer)) or not 0 <= oid < total:
        raise InvalidInputError.of("obstacle id", repr(oid), f"the scene's ids are 0 .. {total - 1}")
    for kind, first in reversed(_offsets(obstacles).items()):
        if oid >= first:
            return kind, int(oid) - first
    raise AssertionError("unreachable")  # pragma: no cover


# --------------------------------------------------------------------------- height band


def meets_band(z: tuple[float, float] | None, band: tuple[float, float] | None) -> bool:
    """True when a height range ``z`` meets the band (either ``None``: every height)."""
    return z is None or band is None or (z[0] <= band[1] and band[0] <= z[1])


def kept_masks(scene: Scene) -> dict[str, np.ndarray]:
    """Per obstacle list, a boolean array: True for the obstacles the planners see (those
    not left out by their source's height range): :func:`beadpath.primitives.kept`."""
    from beadpath.primitives import kept

    return kept(scene)


# --------------------------------------------------------------------------- geometry


def arc_box(p: tuple[float, float], q: tuple[float, float], bulge: float) -> Bounds:
    """The exact bounding box of the arc of DXF ``bulge`` from ``p`` to ``q`` (a straight
    segment when the bulge is 0)."""
    from beadpath.primitives import arc_of

    xs, ys = [p[0], q[0]], [p[1], q[1]]
    if bulge != 0.0 and p != q:
        cx, cy, r, start, sweep = arc_of(p, q, bulge)
        lo, hi = (start, start + sweep) if sweep > 0 else (start + sweep, start)
        # the axis extremes (angles k * pi/2) the arc passes through
        for k in range(math.ceil(lo / (math.pi / 2)), math.floor(hi / (math.pi / 2)) + 1):
            a = k * math.pi / 2
            xs.append(cx + r * math.cos(a))
            ys.append(cy + r * math.sin(a))
    return min(xs), min(ys), max(xs), max(ys)


def polyline_segments(pl: Polyline) -> list[tuple[tuple[float, float], tuple[float, float], float]]:
    """The polyline's segments as ``(p, q, bulge)`` (bulge 0: straight), the closing one last."""
    pts = [(float(x), float(y)) for x, y in pl.points]
    ends = pts[1:] + pts[:1] if pl.closed else pts[1:]
    bulges = pl.bulges or [0.0] * len(ends)
    return list(zip(pts[: len(ends)], ends, bulges, strict=True))


def raster_corners(r: Raster, cells: tuple[int, int, int, int] | None = None) -> np.ndarray:
    """The 4 corners (4, 2) in scene mm of the cell range ``(c0, r0, c1, r1)`` (half
    open; default: the whole raster), rotated by the raster's ``yaw`` about its origin."""
    c0, r0, c1, r1 = cells if cells is not None else (0, 0, r.cols, r.rows)
    u = np.array([c0, c1, c1, c0], np.float64) * r.resolution
    v = np.array([r0, r0, r1, r1], np.float64) * r.resolution
    c, s = math.cos(r.yaw), math.sin(r.yaw)
    return np.column_stack((r.origin[0] + u * c - v * s, r.origin[1] + u * s + v * c))


def _occupied_box(r: Raster) -> tuple[int, int, int, int] | None:
    cells = r.occupied()
    rows, cols = np.flatnonzero(cells.any(axis=1)), np.flatnonzero(cells.any(axis=0))
    if rows.size == 0:
        return None
    return int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1


def _union(boxes: list[Bounds]) -> Bounds | None:
    if not boxes:
        return None
    a = np.asarray(boxes, np.float64)
    return float(a[:, 0].min()), float(a[:, 1].min()), float(a[:, 2].max()), float(a[:, 3].max())


def _points_box(points: np.ndarray, grow: np.ndarray | float = 0.0) -> Bounds | None:
    if points.size == 0:
        return None
    return (
        float((points[:, 0] - grow).min()),
        float((points[:, 1] - grow).min()),
        float((points[:, 0] + grow).max()),
        float((points[:, 1] + grow).max()),
    )


def _flat(rings: list[Any]) -> np.ndarray:
    """The points of ``rings`` (lists of ``[x, y]``) as one (n, 2) array, in one pass."""
    n = sum(map(len, rings))
    flat = itertools.chain.from_iterable(itertools.chain.from_iterable(rings))
    return np.fromiter(flat, np.float64, count=2 * n).reshape(-1, 2)


def obstacle_bounds(scene: Scene) -> Bounds | None:
    """The bounding box of every obstacle the scene lists (kept or not; a raster: its
    occupied cells; a polyline: its band, arcs exactly); ``None`` without obstacles."""
    o = scene.obstacles
    boxes: list[Bounds | None] = []
    if o.circles:
        c = np.asarray(o.circles, np.float64)
        boxes.append(_points_box(c[:, :2], c[:, 2]))
    if o.polygons:
        boxes.append(_points_box(_flat(o.polygons)))
    if o.regions:
        boxes.append(_points_box(_flat([r.outer for r in o.regions])))
    if o.polylines:
        # straight segments by their points, arcs by their exact boxes
        pts = _flat([pl.points for pl in o.polylines])
        half = np.repeat([pl.width / 2 for pl in o.polylines], [len(pl.points) for pl in o.polylines])
        boxes.append(_points_box(pts, half))
        for pl in o.polylines:
            if any(pl.bulges):
                h = pl.width / 2
                for p, q, bu in polyline_segments(pl):
                    if bu != 0.0:
                        x0, y0, x1, y1 = arc_box(p, q, bu)
                        boxes.append((x0 - h, y0 - h, x1 + h, y1 + h))
    for r in o.rasters:
        cells = _occupied_box(r)
        if cells is not None:
            boxes.append(_points_box(raster_corners(r, cells)))
    return _union([b for b in boxes if b is not None])


# --------------------------------------------------------------------------- the summary


@dataclass(frozen=True)
class KindCounts:
    """How many obstacles of each list: ``circles`` (of which ``points`` have radius 0),
    ``polygons``, ``regions`` (with ``holes`` in all), ``polylines`` (with ``arcs`` in
    all and their ``widths`` range, mm) and ``rasters``."""

    circles: int
    points: int
    polygons: int
    regions: int
    holes: int
    polylines: int
    arcs: int
    widths: tuple[float, float] | None
    rasters: int

    @property
    def total(self) -> int:
        """Every obstacle the scene lists."""
        return self.circles + self.polygons + self.regions + self.polylines + self.rasters


@dataclass(frozen=True)
class RasterInfo:
    """A raster: its id, ``rows`` x ``cols`` cells of side ``resolution`` (mm), how many
    are ``occupied``, its ``origin`` and ``yaw`` (rad)."""

    id: int
    rows: int
    cols: int
    occupied: int
    resolution: float
    origin: tuple[float, float]
    yaw: float

    @property
    def cells(self) -> int:
        """``rows * cols``."""
        return self.rows * self.cols


@dataclass(frozen=True)
class StructureInfo:
    """The structure: ``kind`` (open or closed), its ``vertices`` and ``legs`` counts and
    its height band ``z`` (mm; ``None``: every obstacle meets it)."""

    kind: str
    vertices: int
    legs: int
    z: tuple[float, float] | None


@dataclass(frozen=True)
class PrintStructureInfo:
    """A structure of a print: its ``id``, ``kind``, ``vertices`` and ``legs`` counts, its
    ``bead_width`` and ``clearance`` (mm) and its layers ``start_layer`` to ``start_layer +
    layers - 1``."""

    id: str
    kind: str
    vertices: int
    legs: int
    bead_width: float
    clearance: float
    layers: int
    start_layer: int


@dataclass(frozen=True)
class SourceRow:
    """One run of obstacles of one list with one provenance: the source entry's
    ``entry`` number in ``obstacles.sources`` (``None``: obstacles no entry covers), the
    list ``kind``, its ``first`` index and ``count``, their ``ids`` (first, last), the
    provenance fields, the height range ``z`` and whether it meets the structure's band
    (``kept``: False when the planners leave these obstacles out)."""

    entry: int | None
    kind: str
    first: int
    count: int
    ids: tuple[int, int]
    file: str = ""
    format: str = ""
    item: str = ""
    id: str | None = None
    layer: str | None = None
    note: str = ""
    z: tuple[float, float] | None = None
    kept: bool = True


@dataclass(frozen=True)
class SceneSummary:
    """What a scene holds (:func:`summarize`). Lengths in ``units`` (mm).

    ``counts`` per obstacle list; ``primitives`` the circles and simple polygons the
    obstacles become (``{"circles", "polygons", "polygon_vertices"}``, those left out by
    height not among them), as the core lowers them (``Environment.counts``);
    ``left_out`` per list, the obstacles whose height
    range misses the structure's band; ``workspace`` and ``obstacle_bounds`` as
    ``(xmin, ymin, xmax, ymax)``; ``sources`` the runs of obstacles by provenance, in id
    order (obstacles without a source as rows whose ``entry`` is ``None``).

    A print also has ``structures`` (every structure, resolved), ``layers`` (the layer
    count), ``band`` (the heights of all its layers, mm) and ``print`` (the resolved
    options, :meth:`~beadpath.scene.Scene.print_options`); ``structure`` is ``None`` when
    the scene gives ``structures:``. ``left_out`` then counts the obstacles that meet no
    layer."""

    name: str | None
    units: str
    workspace: Bounds
    bead_width: float
    clearance: float
    clearance_default: bool
    structure: StructureInfo | None
    counts: KindCounts
    rasters: list[RasterInfo]
    primitives: dict[str, int]
    obstacle_bounds: Bounds | None
    left_out: dict[str, int]
    sources: list[SourceRow] = field(default_factory=list)
    structures: list[PrintStructureInfo] | None = None
    layers: int | None = None
    band: tuple[float, float] | None = None
    print: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON types (tuples as lists); ``counts`` gains ``total``, each raster its
        ``cells``; the print keys are left out for a scene that is not a print."""
        d = asdict(self)
        d["counts"]["total"] = self.counts.total
        for r, info in zip(d["rasters"], self.rasters, strict=True):
            r["cells"] = info.cells
        if self.print is None:
            for key in ("structures", "layers", "band", "print"):
                del d[key]
        return _lists(d)


def _lists(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _lists(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_lists(v) for v in x]
    return x


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """``(first, count)`` of each run of True in ``mask``."""
    d = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1)
    return [(int(s), int(e - s)) for s, e in zip(starts, ends, strict=True)]


def _source_rows(scene: Scene) -> list[SourceRow]:
    o, band = scene.obstacles, scene.height_band()
    offsets = _offsets(o)
    covered = {kind: np.zeros(len(getattr(o, kind)), bool) for kind in OBSTACLE_LISTS}
    rows = []
    for i, s in enumerate(o.sources):
        covered[s.kind][s.first : s.first + s.count] = True
        first_id = offsets[s.kind] + s.first
        rows.append(
            SourceRow(
                entry=i,
                kind=s.kind,
                first=s.first,
                count=s.count,
                ids=(first_id, first_id + s.count - 1),
                file=s.file,
                format=s.format,
                item=s.item,
                id=s.id,
                layer=s.layer,
                note=s.note,
                z=s.z,
                kept=meets_band(s.z, band),
            )
        )
    for kind in OBSTACLE_LISTS:
        for first, count in _runs(~covered[kind]):
            first_id = offsets[kind] + first
            rows.append(SourceRow(None, kind, first, count, (first_id, first_id + count - 1)))
    rows.sort(key=lambda r: (r.ids[0], r.entry is None))
    return rows


def summarize(scene: Scene) -> SceneSummary:
    """The :class:`SceneSummary` of ``scene``; its ``primitives`` are the core's own
    counts (its environment of the scene)."""
    o = scene.obstacles
    circles = np.asarray(o.circles, np.float64).reshape(-1, 3)
    widths = [pl.width for pl in o.polylines]
    counts = KindCounts(
        circles=len(o.circles),
        points=int((circles[:, 2] == 0).sum()),
        polygons=len(o.polygons),
        regions=len(o.regions),
        holes=sum(len(r.holes) for r in o.regions),
        polylines=len(o.polylines),
        arcs=sum(sum(1 for b in pl.bulges if b != 0) for pl in o.polylines),
        widths=(min(widths), max(widths)) if widths else None,
        rasters=len(o.rasters),
    )
    first_raster = _offsets(o)["rasters"]
    rasters = [
        RasterInfo(
            id=first_raster + i,
            rows=r.rows,
            cols=r.cols,
            occupied=int(np.count_nonzero(r.occupied())),
            resolution=r.resolution,
            origin=(r.origin[0], r.origin[1]),
            yaw=r.yaw,
        )
        for i, r in enumerate(o.rasters)
    ]
    # what the core plans among: its own lowering of the site kinds
    n_circles, n_polygons, n_vertices = scene.environment().counts()
    s = scene.structure
    printing: dict[str, Any] = {}
    if scene.is_print():
        printing = {
            "structures": [
                PrintStructureInfo(
                    str(p.id),
                    p.kind,
                    len(p.vertices),
                    len(p.legs),
                    float(p.bead_width or scene.bead_width),
                    scene.clearance_for(float(p.bead_width or scene.bead_width)),
                    int(p.layers or 1),
                    int(p.start_layer or 0),
                )
                for p in scene.print_structures()
            ],
            "layers": scene.layer_count(),
            "band": scene.height_band(),
            "print": scene.print_options(),
        }
    return SceneSummary(
        name=scene.name,
        units="mm",
        workspace=(0.0, 0.0, scene.workspace.width, scene.workspace.height),
        bead_width=scene.bead_width,
        clearance=scene.effective_clearance,
        clearance_default=scene.clearance is None,
        structure=StructureInfo(s.kind, len(s.vertices), len(s.legs), s.z) if s is not None else None,
        counts=counts,
        rasters=rasters,
        primitives={"circles": n_circles, "polygons": n_polygons, "polygon_vertices": n_vertices},
        obstacle_bounds=obstacle_bounds(scene),
        left_out={k: int((~m).sum()) for k, m in kept_masks(scene).items()},
        sources=_source_rows(scene),
        **printing,
    )


# --------------------------------------------------------------------------- every obstacle


@dataclass(frozen=True)
class ObstacleRow:
    """One obstacle (``scene info --all``): its ``id``, list ``kind`` and ``index``, its
    ``shape`` in words, its source's ``label`` and height range ``z``, and ``kept``."""

    id: int
    kind: str
    index: int
    shape: str
    source: str
    z: tuple[float, float] | None
    kept: bool


def _shape(kind: str, item: Any) -> str:
    if kind == "circles":
        x, y, r = item
        return f"point ({x:g}, {y:g})" if r == 0 else f"circle ({x:g}, {y:g}) r {r:g}"
    if kind == "polygons":
        return f"polygon, {len(item)} vertices"
    if kind == "regions":
        nh = len(item.holes)
        return f"region, {len(item.outer)} + {sum(len(h) for h in item.holes)} vertices, {nh} hole(s)"
    if kind == "polylines":
        arcs = sum(1 for b in item.bulges if b != 0)
        closed = ", closed" if item.closed else ""
        return f"polyline, {len(item.points)} points, width {item.width:g}, {arcs} arc(s){closed}"
    return f"raster {item.rows} x {item.cols} @ {item.resolution:g}"


def obstacle_rows(scene: Scene) -> list[ObstacleRow]:
    """Every obstacle of ``scene`` in id order, with its shape and source."""
    o = scene.obstacles
    masks = kept_masks(scene)
    src: dict[str, list[Any]] = {kind: [None] * len(getattr(o, kind)) for kind in OBSTACLE_LISTS}
    for s in reversed(o.sources):  # the first entry that covers an obstacle wins (Obstacles.source_of)
        src[s.kind][s.first : s.first + s.count] = [s] * s.count
    rows, oid = [], 0
    for kind in OBSTACLE_LISTS:
        for i, item in enumerate(getattr(o, kind)):
            s = src[kind][i]
            rows.append(
                ObstacleRow(
                    id=oid,
                    kind=kind,
                    index=i,
                    shape=_shape(kind, item),
                    source=s.label() if s is not None else "",
                    z=s.z if s is not None else None,
                    kept=bool(masks[kind][i]),
                )
            )
            oid += 1
    return rows
