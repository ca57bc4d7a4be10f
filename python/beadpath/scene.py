"""The scene: workspace, bead, clearance, structure and obstacles (pydantic v2 models).

Canonical YAML shape (see ``docs/formats.md``)::

    workspace: {width: 800, height: 800}
    bead_width: 20
    clearance: 20            # optional, default bead_width / 2
    structure: {kind: closed, vertices: [[700, 480], [480, 700], [180, 619]]}
    obstacles:
      circles: [[412.3, 77.0, 0.0], [120.5, 640.2, 15.0]]   # [x, y, radius]
      polygons: [[[300, 300], [340, 300], [340, 360], [300, 360]]]

Site obstacles (what ``beadpath scene import`` writes) take three more keys under
``obstacles``, and ``sources`` says where each obstacle came from and its heights::

    obstacles:
      regions: [{outer: [[0, 0], [900, 0], [900, 600], [0, 600]],
                 holes: [[[100, 100], [800, 100], [800, 500], [100, 500]]]}]
      polylines: [{points: [[0, 700], [400, 700], [600, 900]], width: 60, bulges: [0, 0.4]}]
      rasters: [{origin: [0, 0], resolution: 50, rows: 120, cols: 160, cells: "eJz..."}]
      sources: [{kind: polygons, first: 0, count: 2, file: plan.dxf, format: dxf,
                 item: LWPOLYLINE, id: 1F, layer: COLUMNS, z: [0, 3000]}]

A region is a polygon with holes; a polyline a centre line of segments and arcs (DXF
bulges) swept by a disc of diameter ``width``; a raster an occupancy grid of exact square
cells (``cells``: base64 of the zlib-compressed, row-major packed bits, row 0 at the
origin, rotated by ``yaw`` radians about it). ``structure.z`` is the band of heights the
print occupies: an obstacle whose source gives a height range meets the print only when
the ranges overlap (:mod:`beadpath.primitives` says how the planners see each kind).

Optional keys: ``name``, ``planner`` (defaults for ``beadpath plan``) and ``meta`` (free
form, e.g. the generator that made the scene). Unknown keys are errors. Units are mm.
Numbers are numbers: ``true`` is not 1. A scene holds at most :data:`MAX_CIRCLES` circles,
:data:`MAX_POLYGONS` polygons of at most :data:`MAX_POLYGON_VERTICES` vertices in all, and
:data:`MAX_STRUCTURE_VERTICES` structure vertices; a YAML file is read under the limits
of :mod:`beadpath.io.text` (a large obstacle set belongs in a ``.json`` scene).
"""

from __future__ import annotations

import base64
import binascii
import itertools
import json
import zlib
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    ValidationError,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from beadpath import _core
from beadpath.errors import InvalidInputError, SceneError, scene_error_from_validation
from beadpath.primitives import Primitives, check_regions

__all__ = [
    "MAX_CIRCLES",
    "MAX_POLYGONS",
    "MAX_POLYGON_VERTICES",
    "MAX_RASTER_CELLS",
    "MAX_SEED",
    "MAX_STRUCTURE_VERTICES",
    "OBSTACLE_LISTS",
    "PAPER_CLOSED_VERTICES",
    "PAPER_OPEN_VERTICES",
    "Obstacles",
    "PlannerDefaults",
    "Polyline",
    "Raster",
    "Region",
    "Scene",
    "Source",
    "Structure",
    "Workspace",
    "check_seed",
]

#: The paper's open structure (a wall): two vertices.
PAPER_OPEN_VERTICES: tuple[tuple[float, float], ...] = ((100.0, 100.0), (700.0, 700.0))
#: The paper's closed structure: a hexagon of six vertices, in print order.
PAPER_CLOSED_VERTICES: tuple[tuple[float, float], ...] = (
    (700.0, 480.0),
    (480.0, 700.0),
    (180.0, 619.0),
    (100.0, 319.0),
    (319.0, 100.0),
    (619.0, 180.0),
)

#: Most circles of a scene.
MAX_CIRCLES = 1_000_000
#: Most polygons of a scene.
MAX_POLYGONS = 100_000
#: Most polygon vertices of a scene, all polygons together.
MAX_POLYGON_VERTICES = 1_000_000
#: Most cells of all the rasters of a scene together.
MAX_RASTER_CELLS = 100_000_000
#: Most regions, polylines, rasters and source entries of a scene (each).
MAX_SITE_ITEMS = 100_000
#: The obstacle lists of a scene, in the order obstacles are numbered.
OBSTACLE_LISTS: tuple[str, ...] = ("circles", "polygons", "regions", "polylines", "rasters")
#: Most structure vertices of a scene.
MAX_STRUCTURE_VERTICES = 10_000
#: Largest seed: seeds are unsigned 64-bit integers.
MAX_SEED = 2**64 - 1

# strict: a bool is not a number (pydantic's lax mode reads ``true`` as 1.0)
Finite = Annotated[float, Field(allow_inf_nan=False, strict=True)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False, strict=True)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False, strict=True)]
Point = tuple[Finite, Finite]
Circle = tuple[Finite, Finite, NonNegative]
Polygon = Annotated[list[Point], Field(min_length=3)]
#: A seed: an unsigned 64-bit integer (not a bool, not a float).
Seed = Annotated[int, Field(ge=0, le=MAX_SEED, strict=True)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True)


def _scene_error(field: str, value: Any, reason: str) -> PydanticCustomError:
    return PydanticCustomError(
        "scene", "{field} = {value}: {reason}", {"field": field, "value": value, "reason": reason}
    )


class Workspace(_Strict):
    """The axis-aligned workspace rectangle ``[0, width] x [0, height]`` (mm)."""

    width: Positive = Field(description="Width along x (mm), > 0.")
    height: Positive = Field(description="Height along y (mm), > 0.")


class Structure(_Strict):
    """The structure to print: fixed vertices in print order.

    ``open`` is a polyline (n - 1 legs), ``closed`` a polygon (n legs, the last back to the
    first vertex).
    """

    kind: Literal["open", "closed"] = Field(description="`open` (polyline) or `closed` (polygon).")
    vertices: list[Point] = Field(
        max_length=MAX_STRUCTURE_VERTICES, description="Design vertices [[x, y], ...] (mm), in print order."
    )
    z: tuple[Finite, Finite] | None = Field(
        default=None,
        description="The band of heights [z0, z1] (mm) the print occupies; obstacles whose "
        "height range misses it are left out. Default: every obstacle.",
    )

    @model_validator(mode="after")
    def _band(self) -> Structure:
        if self.z is not None and not self.z[0] <= self.z[1]:
            raise _scene_error("structure.z", list(self.z), "must be [z0, z1] with z0 <= z1")
        return self

    @property
    def closed(self) -> bool:
        """True for a closed structure."""
        return self.kind == "closed"

    @property
    def legs(self) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """The legs as ``(start, goal)`` pairs."""
        v = self.vertices
        n = len(v) if self.closed else len(v) - 1
        return [(v[i], v[(i + 1) % len(v)]) for i in range(max(n, 0))]


class Region(_Strict):
    """A polygon with holes: the ``outer`` ring and the ``holes`` inside it (mm); rings
    without a repeated closing point, none crossing another."""

    outer: Polygon = Field(description="The outer ring [[x, y], ...] (>= 3 points).")
    holes: list[Polygon] = Field(default_factory=list, description="The inner rings, each >= 3 points.")

    @field_validator("outer")
    @classmethod
    def _outer(cls, ring: list[Any]) -> list[Any]:
        return _clean_ring(ring)

    @field_validator("holes")
    @classmethod
    def _holes(cls, rings: list[list[Any]]) -> list[list[Any]]:
        return [_clean_ring(h) for h in rings]


def _clean_ring(ring: list[Any]) -> list[Any]:
    """A ring written closed (its first point again at the end, as GeoJSON and shapely
    write them) or with a point repeated in a row is the same ring without the repeats."""
    out = [p for k, p in enumerate(ring) if k == 0 or p != ring[k - 1]]
    if len(out) > 1 and out[0] == out[-1]:
        out.pop()
    if len(out) < 3:
        raise PydanticCustomError(
            "ring", "a ring needs >= 3 distinct points; this one has {n}", {"n": len(out)}
        )
    return out


class Polyline(_Strict):
    """A thick polyline: a centre line swept by a disc of diameter ``width`` (a pipe, an
    existing wall drawn as a line). ``bulges`` is empty (straight segments) or holds one
    value per segment: DXF's ``tan(angle / 4)`` of the arc to the next point, positive
    counter-clockwise."""

    points: Annotated[list[Point], Field(min_length=2)] = Field(description="Centre-line points (mm).")
    width: NonNegative = Field(description="Width of the swept band (mm), >= 0.")
    bulges: list[Finite] = Field(default_factory=list, description="One bulge per segment, or none.")
    closed: bool = Field(default=False, description="True: the last point joins the first.")

    @model_validator(mode="after")
    def _segments(self) -> Polyline:
        n = len(self.points) if self.closed else len(self.points) - 1
        if self.bulges and len(self.bulges) != n:
            raise _scene_error(
                "bulges", f"{len(self.bulges)} values", f"must be empty or one per segment ({n})"
            )
        if self.closed and len(self.points) < 3:
            raise _scene_error("points", f"{len(self.points)} points", "a closed polyline needs >= 3")
        return self


class Raster(_Strict):
    """An occupancy raster of ``rows`` x ``cols`` square cells of side ``resolution``;
    ``cells`` is base64 text of the zlib-compressed bits (numpy ``packbits``, row-major,
    row 0 at the origin); ``yaw`` rotates the raster about ``origin`` (radians, ccw)."""

    origin: Point = Field(default=(0.0, 0.0), description="Corner of cell (0, 0) (mm).")
    resolution: Positive = Field(description="Side of a cell (mm).")
    yaw: Finite = Field(default=0.0, description="Rotation about the origin (rad, ccw).")
    rows: Annotated[int, Field(ge=1, le=MAX_RASTER_CELLS, strict=True)]
    cols: Annotated[int, Field(ge=1, le=MAX_RASTER_CELLS, strict=True)]
    cells: str = Field(description="base64(zlib(packbits(occupied))), row-major.")
    _bits: np.ndarray | None = PrivateAttr(default=None)
    _packed: bytes | None = PrivateAttr(default=None)

    @model_validator(mode="after")
    def _decode(self) -> Raster:
        self._bits = None
        self._packed = None
        if self.rows * self.cols > MAX_RASTER_CELLS:
            raise _scene_error("cells", f"{self.rows} x {self.cols}", f"at most {MAX_RASTER_CELLS:,} cells")
        self.packed()
        return self

    def packed(self) -> bytes:
        """The cells' packed bits (numpy ``packbits`` of the row-major cells)."""
        if self._packed is None:
            need = (self.rows * self.cols + 7) // 8
            try:
                raw = base64.b64decode(self.cells, validate=True)
                z = zlib.decompressobj()
                packed = z.decompress(raw, need + 1)  # no more than the bits need: no zip bombs
            except (binascii.Error, ValueError, zlib.error) as exc:
                raise _scene_error(
                    "cells", f"{len(self.cells)} characters", f"not base64 zlib data: {exc}"
                ) from None
            if len(packed) != need or z.unconsumed_tail or not z.eof:
                raise _scene_error(
                    "cells",
                    f"{len(packed)} bytes",
                    f"rows x cols = {self.rows} x {self.cols} needs {need} bytes",
                )
            self._packed = packed
        return self._packed

    def occupied(self) -> np.ndarray:
        """The cells as a read-only boolean array of shape ``(rows, cols)``."""
        if self._bits is None:
            packed = self.packed()
            bits = np.unpackbits(np.frombuffer(packed, np.uint8), count=self.rows * self.cols).astype(bool)
            bits = bits.reshape(self.rows, self.cols)
            bits.flags.writeable = False
            self._bits = bits
        return self._bits

    @classmethod
    def of(
        cls, cells: np.ndarray, resolution: float, origin: tuple[float, float] = (0.0, 0.0), yaw: float = 0.0
    ) -> Raster:
        """The raster of a boolean array ``cells`` (rows, cols), row 0 at the origin."""
        a = np.asarray(cells, dtype=bool)
        if a.ndim != 2 or a.size == 0:
            raise SceneError.of("cells", f"shape {a.shape}", "must be a non-empty 2-D array")
        text = base64.b64encode(zlib.compress(np.packbits(a, axis=None).tobytes(), 6)).decode("ascii")
        return cls(
            origin=(float(origin[0]), float(origin[1])),
            resolution=float(resolution),
            yaw=float(yaw),
            rows=int(a.shape[0]),
            cols=int(a.shape[1]),
            cells=text,
        )


class Source(_Strict):
    """Where ``count`` obstacles of one list came from, from index ``first`` on, and their
    height range ``z`` (mm) when the source gives one."""

    kind: Literal["circles", "polygons", "regions", "polylines", "rasters"]
    first: Annotated[int, Field(ge=0, strict=True)]
    count: Annotated[int, Field(ge=1, strict=True)] = 1
    file: str = Field(default="", description="The file the obstacles were read from.")
    format: str = Field(default="", description="Its format (dxf, ros, geojson, ifc, las, ply).")
    item: str = Field(default="", description="The entity in the file (LWPOLYLINE, features[3], ...).")
    id: str | None = Field(default=None, description="Its own id: DXF handle, IFC GlobalId, feature id.")
    layer: str | None = Field(default=None, description="Its layer (DXF layer, IFC class).")
    note: str = Field(default="", description="What the import changed.")
    z: tuple[Finite, Finite] | None = Field(default=None, description="Height range [z_min, z_max] (mm).")

    def label(self) -> str:
        """``plan.dxf LWPOLYLINE #1F on layer WALLS``."""
        out = " ".join(x for x in (self.file, self.item) if x)
        if self.id is not None:
            out += f" #{self.id}"
        if self.layer is not None:
            out += f" on layer {self.layer}"
        return out


class Obstacles(_Strict):
    """Obstacles: circles ``[x, y, radius]`` (radius 0 = point obstacle), simple polygons,
    and the site kinds: regions (polygons with holes), thick polylines and rasters, with
    their ``sources``."""

    circles: list[Circle] = Field(
        default_factory=list, max_length=MAX_CIRCLES, description="Circles [[x, y, radius], ...] (mm)."
    )
    polygons: list[Polygon] = Field(
        default_factory=list,
        max_length=MAX_POLYGONS,
        description="Simple polygons, each [[x, y], ...] with >= 3 vertices (mm).",
    )
    regions: list[Region] = Field(
        default_factory=list, max_length=MAX_SITE_ITEMS, description="Polygons with holes."
    )
    polylines: list[Polyline] = Field(
        default_factory=list, max_length=MAX_SITE_ITEMS, description="Thick polylines."
    )
    rasters: list[Raster] = Field(
        default_factory=list, max_length=MAX_SITE_ITEMS, description="Occupancy rasters."
    )
    sources: list[Source] = Field(
        default_factory=list, max_length=MAX_SITE_ITEMS, description="Provenance and heights of obstacles."
    )

    @model_validator(mode="after")
    def _vertex_count(self) -> Obstacles:
        total = sum(len(p) for p in self.polygons)
        total += sum(len(r.outer) + sum(len(h) for h in r.holes) for r in self.regions)
        total += sum(len(p.points) for p in self.polylines)
        if total > MAX_POLYGON_VERTICES:
            raise _scene_error(
                "obstacles.polygons", f"{total} vertices", f"at most {MAX_POLYGON_VERTICES:,} in all"
            )
        cells = sum(r.rows * r.cols for r in self.rasters)
        if cells > MAX_RASTER_CELLS:
            raise _scene_error(
                "obstacles.rasters", f"{cells:,} cells", f"at most {MAX_RASTER_CELLS:,} in all"
            )
        for i, src in enumerate(self.sources):
            n = len(getattr(self, src.kind))
            if src.first + src.count > n:
                raise _scene_error(
                    f"obstacles.sources[{i}]",
                    f"{src.kind}[{src.first}:{src.first + src.count}]",
                    f"the scene has {n} {src.kind}",
                )
            if src.z is not None and not src.z[0] <= src.z[1]:
                raise _scene_error(
                    f"obstacles.sources[{i}].z", list(src.z), "must be [z_min, z_max] with z_min <= z_max"
                )
        bad = check_regions(self.regions)
        if bad is not None:
            raise _scene_error(*bad)
        return self

    def source_of(self, kind: str, index: int) -> Source | None:
        """The source entry of obstacle ``index`` of the list ``kind`` (None when none says)."""
        for src in self.sources:
            if src.kind == kind and src.first <= index < src.first + src.count:
                return src
        return None

    def count(self) -> int:
        """How many obstacles the scene lists, every kind together."""
        return sum(len(getattr(self, k)) for k in OBSTACLE_LISTS)


class PlannerDefaults(_Strict):
    """Planner defaults for ``beadpath plan`` when the command line gives none."""

    name: str = Field(default="astar", description="Registry name of the planner.")
    params: dict[str, Finite] = Field(default_factory=dict, description="Planner parameters by name.")
    seed: Seed = Field(default=0, description="Seed for randomised planners (unsigned 64-bit).")


class Scene(_Strict):
    """A planning scene. Load with :meth:`Scene.load`, build presets with :meth:`Scene.paper`."""

    name: str | None = Field(default=None, description="A label for reports.")
    workspace: Workspace
    bead_width: Positive = Field(default=20.0, description="Width of the printed bead (mm).")
    clearance: NonNegative | None = Field(
        default=None,
        description="Least distance from the toolpath centre line to any obstacle (mm); "
        "default bead_width / 2.",
    )
    structure: Structure
    obstacles: Obstacles = Field(default_factory=Obstacles)
    planner: PlannerDefaults | None = Field(default=None, description="Planner defaults.")
    meta: dict[str, Any] = Field(default_factory=dict, description="Free-form metadata (generator spec).")

    @model_validator(mode="after")
    def _check(self) -> Scene:
        # The cross-field rules (enough vertices, each in the workspace, none repeated)
        # are the core's; its error becomes this model's, with the same field and value.
        try:
            _core.check_scene(
                self.workspace.width, self.workspace.height, self.structure.vertices, self.structure.closed
            )
        except InvalidInputError as exc:
            raise _scene_error(str(exc.field), exc.value, str(exc.reason)) from None
        return self

    # ----------------------------------------------------------------- derived values

    @property
    def effective_clearance(self) -> float:
        """The clearance used for planning: ``clearance`` or, when unset, ``bead_width / 2``."""
        return self.bead_width / 2 if self.clearance is None else self.clearance

    def is_plain(self) -> bool:
        """True when the planners see the scene's circles and polygons as they are: no
        regions, polylines or rasters, and no obstacle left out by its height."""
        o = self.obstacles
        if o.regions or o.polylines or o.rasters:
            return False
        return self.structure.z is None or all(src.z is None for src in o.sources)

    def primitives(self) -> Primitives:
        """The site's circles and polygons as Python lowers them
        (:func:`beadpath.primitives.lower`; the core lowers its own), made afresh on each
        call so that they follow any change to the scene."""
        from beadpath.primitives import lower

        return lower(self)

    def circles_array(self) -> np.ndarray:
        """The planners' circles as a float64 array of shape (n, 3): x, y, radius (the
        scene's circles, then the discs of its polylines; see :meth:`primitives`)."""
        if not self.is_plain():
            return self.primitives().circles
        c = self.obstacles.circles
        # the validated triples flattened in one pass: about twice as fast as asarray
        return np.fromiter(itertools.chain.from_iterable(c), np.float64, count=3 * len(c)).reshape(-1, 3)

    def polygons_arrays(self) -> list[np.ndarray]:
        """The planners' simple polygons as float64 arrays of shape (k, 2) (the scene's
        polygons, then the pieces of its regions, polylines and rasters)."""
        if not self.is_plain():
            return self.primitives().polygons
        return [np.asarray(p, dtype=np.float64).reshape(-1, 2) for p in self.obstacles.polygons]

    def vertices_array(self) -> np.ndarray:
        """Structure vertices as a float64 array of shape (m, 2)."""
        v = self.structure.vertices
        return np.fromiter(itertools.chain.from_iterable(v), np.float64, count=2 * len(v)).reshape(-1, 2)

    def environment(self) -> Any:
        """The core's exact clearance environment (:class:`beadpath._core.Environment`)."""
        from beadpath._core import Environment

        if self.is_plain():
            return Environment(
                self.workspace.width,
                self.workspace.height,
                self.effective_clearance,
                self.circles_array(),
                self.polygons_arrays(),
            )
        from beadpath.primitives import core_inputs

        circles, polygons, site = core_inputs(self)
        return Environment(
            self.workspace.width,
            self.workspace.height,
            self.effective_clearance,
            np.asarray(circles, np.float64).reshape(-1, 3),
            [np.asarray(p, np.float64).reshape(-1, 2) for p in polygons],
            site,
        )

    def blocked_vertices(self) -> list[int]:
        """Indices of the structure vertices that lie within the clearance of an obstacle.

        No clear toolpath can pass through such a vertex, whatever the planner.
        """
        env = self.environment()
        return [i for i, (x, y) in enumerate(self.structure.vertices) if not env.point_clear(x, y)]

    # ----------------------------------------------------------------- construction

    @classmethod
    def from_dict(cls, data: Any, source: str | None = None) -> Scene:
        """Validate a plain dict (as read from YAML/JSON); raise :class:`SceneError` naming the field."""
        if not isinstance(data, dict):
            head = f"{source}: " if source else ""
            reason = "a scene must be a mapping"
            value = type(data).__name__
            raise SceneError(
                f"{head}invalid scene = {value}: {reason}", field="scene", value=value, reason=reason
            )
        _check_counts(data, source)
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise scene_error_from_validation(exc, source) from None

    @classmethod
    def load(cls, path: str | Path) -> Scene:
        """Read a scene from a ``.yaml``/``.yml`` or ``.json`` file (the limits of
        :mod:`beadpath.io.text`: size, aliases, nesting, repeated keys, UTF-8)."""
        from beadpath.io.text import load_json, load_yaml

        p = Path(path)
        suffix = p.suffix.lower()
        if suffix not in (".yaml", ".yml", ".json"):
            raise SceneError.of("scene path", repr(str(p)), "extension must be .yaml, .yml or .json")
        data = load_json(p, "scene", SceneError) if suffix == ".json" else load_yaml(p, "scene", SceneError)
        return cls.from_dict(data, source=str(p))

    @classmethod
    def from_file(
        cls,
        path: str | Path | list[str | Path],
        *,
        format: str | None = None,
        bead_width: float = 20.0,
        clearance: float | None = None,
        structure: int = 0,
        margin: float | None = None,
        name: str | None = None,
        **options: Any,
    ) -> Scene:
        """A scene imported from a site file, or several merged (a list of paths): DXF,
        ROS map, GeoJSON, IFC, LAS/LAZ, PLY (:data:`beadpath.io.IMPORTERS`). ``format``
        forces the format (else by suffix, then content); ``options`` are the format's
        (``units``, ``layers``, ``height``, ``line_width``, ``tolerance``, ``cell``...;
        ``height`` is also the structure's band). See :mod:`beadpath.io.assemble`.

        >>> # Scene.from_file("plan.dxf", units="mm", layers=["obstacle=COL*"])
        """
        from beadpath.io import import_files
        from beadpath.io.assemble import merge_parts

        paths = path if isinstance(path, list) else [path]
        parts = merge_parts(import_files(paths, format, **options))
        return parts.to_scene(
            bead_width=bead_width,
            clearance=clearance,
            name=name,
            structure=structure,
            margin=margin,
            height=options.get("height"),
        )

    def to_dict(self) -> dict[str, Any]:
        """The scene as plain JSON types, unset optional keys left out."""
        return self.model_dump(mode="json", exclude_none=True)

    def to_yaml(self) -> str:
        """The scene as YAML text in the canonical shape (coordinates in flow style)."""
        return yaml.dump(self.to_dict(), Dumper=_FlowDumper, sort_keys=False, allow_unicode=True)

    def save(self, path: str | Path) -> Path:
        """Write the scene to ``.yaml``/``.yml`` or ``.json`` (chosen by the extension)."""
        p = Path(path)
        suffix = p.suffix.lower()
        if suffix == ".json":
            p.write_text(json.dumps(self.to_dict(), indent=2) + "\n", encoding="utf-8")
        elif suffix in (".yaml", ".yml"):
            p.write_text(self.to_yaml(), encoding="utf-8")
        else:
            raise SceneError(f"invalid scene path = {str(p)!r}: extension must be .yaml, .yml or .json")
        return p

    @classmethod
    def json_schema(cls) -> dict[str, Any]:
        """The JSON Schema of the scene format (shipped as ``beadpath/scene.schema.json``)."""
        schema = cls.model_json_schema()
        schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
        schema["title"] = "beadpath scene"
        return schema

    @classmethod
    def paper(
        cls,
        structure: Literal["open", "closed"] = "closed",
        arrangement: Literal["random", "periodic"] = "random",
        count: int = 64,
        seed: int = 0,
    ) -> Scene:
        """A scene of the paper: 800 x 800 mm, bead 20 mm, clearance 20 mm, point obstacles.

        ``random``: ``count`` centres from :func:`beadpath.generate.random_circles` with
        ``seed``; ``periodic``: :func:`beadpath.generate.periodic_circles` with ``count``
        (the seed is recorded but unused). Vertices: open (100, 100) -> (700, 700); closed
        the hexagon :data:`PAPER_CLOSED_VERTICES`.
        """
        from beadpath import generate

        if structure not in ("open", "closed"):
            raise SceneError.of("structure", repr(structure), "must be 'open' or 'closed'")
        if arrangement not in ("random", "periodic"):
            raise SceneError.of("arrangement", repr(arrangement), "must be 'random' or 'periodic'")
        check_seed("seed", seed)
        if (
            isinstance(count, bool)
            or not isinstance(count, (int, np.integer))
            or not 0 <= count <= MAX_CIRCLES
        ):
            raise SceneError.of("count", repr(count), f"must be a whole number in [0, {MAX_CIRCLES:,}]")
        width = height = 800.0
        vertices = PAPER_OPEN_VERTICES if structure == "open" else PAPER_CLOSED_VERTICES
        if arrangement == "random":
            circles = generate.random_circles(count, width, height, seed)
        else:
            circles = generate.periodic_circles(width, height, count=count)
        return cls(
            name=f"paper-{arrangement}-{structure}-{count}-seed{seed}",
            workspace=Workspace(width=width, height=height),
            bead_width=20.0,
            clearance=20.0,
            structure=Structure(kind=structure, vertices=[list(v) for v in vertices]),
            obstacles=Obstacles(circles=circles.tolist()),
            meta={
                "generator": {
                    "preset": "paper",
                    "structure": structure,
                    "arrangement": arrangement,
                    "count": count,
                    "seed": seed,
                }
            },
        )


def _check_counts(data: dict[str, Any], source: str | None) -> None:
    """Refuse too many circles, polygons or structure vertices before validating any (a
    list of 10^6 items is counted, not validated and then reported item by item)."""
    obstacles = data.get("obstacles")
    structure = data.get("structure")
    for field, items, limit in (
        ("obstacles.circles", obstacles.get("circles") if isinstance(obstacles, dict) else None, MAX_CIRCLES),
        (
            "obstacles.polygons",
            obstacles.get("polygons") if isinstance(obstacles, dict) else None,
            MAX_POLYGONS,
        ),
        (
            "structure.vertices",
            structure.get("vertices") if isinstance(structure, dict) else None,
            MAX_STRUCTURE_VERTICES,
        ),
    ):
        if isinstance(items, list) and len(items) > limit:
            head = f"{source}: " if source else ""
            value, reason = f"{len(items):,} items", f"at most {limit:,}"
            raise SceneError(
                f"{head}invalid {field} = {value}: {reason}", field=field, value=value, reason=reason
            )


def check_seed(field: str, value: Any) -> int:
    """``value`` as a seed: an unsigned 64-bit integer (a bool or a float is refused);
    :class:`InvalidInputError` naming ``field`` otherwise."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= value <= MAX_SEED:
        raise InvalidInputError.of(field, repr(value), "must be a whole number in [0, 2^64 - 1]")
    return int(value)


class _FlowDumper(yaml.SafeDumper):
    """YAML dumper writing lists of scalars (coordinates) in flow style: ``[x, y]``."""


def _represent_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    flow = all(not isinstance(x, (list, dict)) for x in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_FlowDumper.add_representer(list, _represent_list)
