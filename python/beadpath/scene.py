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

A *print* (issue 16) has ``structures:`` instead of ``structure:`` (a list; give exactly
one of the two), each with its own ``id``, ``bead_width``, ``layers`` and ``start_layer``, and
an optional ``print:`` section (:class:`PrintOptions`: layers, heights, layer mode, order,
joining, seams, travels)::

    structures:
      - {id: north, kind: open, vertices: [[500, 500], [5500, 500]], layers: 30}
      - {id: room, kind: closed, vertices: [[1000, 1000], [2000, 1000], [2000, 2000]]}
    print: {layers: 10, layer_height: 20, travel: {lift: when_needed}}

A scene with ``structures:`` or ``print:`` is a print (:meth:`Scene.is_print`); its layer
``k`` occupies the band :meth:`Scene.layer_band` and an obstacle meets the layers whose
bands its source's ``z`` overlaps (:func:`beadpath.primitives.layer_groups`).

Optional keys: ``name``, ``planner`` (defaults for ``beadpath plan``) and ``meta`` (free
form, e.g. the generator that made the scene). Unknown keys are errors. Units are mm.
Numbers are numbers: ``true`` is not 1. A scene holds at most :data:`MAX_CIRCLES` circles,
:data:`MAX_POLYGONS` polygons of at most :data:`MAX_POLYGON_VERTICES` vertices in all, and
:data:`MAX_STRUCTURE_VERTICES` structure vertices; a YAML file is read under the limits
of :mod:`beadpath.io.text` (a large obstacle set belongs in a ``.json`` scene). A print holds
at most :data:`MAX_STRUCTURES` structures of :data:`MAX_PRINT_VERTICES` vertices in all, and
:data:`MAX_LAYERS` layers.
"""

from __future__ import annotations

import base64
import binascii
import itertools
import json
import math
import zlib
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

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
from beadpath.scalars import is_whole

if TYPE_CHECKING:  # numpy is imported where an array is made: a plan's command line skips it
    import numpy as np

__all__ = [
    "MAX_CIRCLES",
    "MAX_LAYERS",
    "MAX_POLYGONS",
    "MAX_POLYGON_VERTICES",
    "MAX_PRINT_VERTICES",
    "MAX_RASTER_CELLS",
    "MAX_SEED",
    "MAX_STRUCTURES",
    "MAX_STRUCTURE_VERTICES",
    "OBSTACLE_LISTS",
    "PAPER_CLOSED_VERTICES",
    "PAPER_OPEN_VERTICES",
    "Obstacles",
    "PlannerDefaults",
    "Polyline",
    "PrintOptions",
    "PrintStructure",
    "Raster",
    "Region",
    "Scene",
    "Source",
    "Structure",
    "TravelOptions",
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
#: Most structures of a scene's ``structures:`` list.
MAX_STRUCTURES = 10_000
#: Most structure vertices of a print, every structure together.
MAX_PRINT_VERTICES = 100_000
#: Most layers of a print: ``start_layer + layers`` of every structure is at most this.
MAX_LAYERS = 100_000

# strict: a bool is not a number (pydantic's lax mode reads ``true`` as 1.0)
Finite = Annotated[float, Field(allow_inf_nan=False, strict=True)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False, strict=True)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False, strict=True)]
Point = tuple[Finite, Finite]
Circle = tuple[Finite, Finite, NonNegative]
Polygon = Annotated[list[Point], Field(min_length=3)]
#: A seed: an unsigned 64-bit integer (not a bool, not a float).
Seed = Annotated[int, Field(ge=0, le=MAX_SEED, strict=True)]
#: A count of layers: a whole number in [1, MAX_LAYERS].
LayerCount = Annotated[int, Field(ge=1, le=MAX_LAYERS, strict=True)]
#: A layer index: a whole number in [0, MAX_LAYERS - 1].
LayerIndex = Annotated[int, Field(ge=0, le=MAX_LAYERS - 1, strict=True)]
#: A structure id: 1 to 64 characters, no control characters, no space at either end.
StructureId = Annotated[
    str,
    Field(
        min_length=1,
        max_length=64,
        pattern=r"^[^\s\x00-\x1f\x7f](?:[^\x00-\x1f\x7f]*[^\s\x00-\x1f\x7f])?$",
        strict=True,
    ),
]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True, defer_build=True)


# Default factories are plain Python functions: pydantic inspects a factory's signature,
# and a builtin's (``list``, ``dict``) or a model's costs a parse of its text signature
# (``inspect`` tokenizes it) or the model's whole signature, at every start-up.
def _new_list() -> list[Any]:
    return []


def _new_dict() -> dict[str, Any]:
    return {}


def _scene_error(field: str, value: Any, reason: str) -> PydanticCustomError:
    return PydanticCustomError(
        "scene", "{field} = {value}: {reason}", {"field": field, "value": value, "reason": reason}
    )


class Workspace(_Strict):
    """The axis-aligned workspace rectangle ``[0, width] x [0, height]`` (mm)."""

    width: Positive = Field(description="Width along x (mm), > 0.")
    height: Positive = Field(description="Height along y (mm), > 0.")


class _Path:
    """What a structure's ``kind`` and ``vertices`` give: :attr:`closed` and :attr:`legs`."""

    if TYPE_CHECKING:  # the models' fields (not fields of this mixin: pydantic would collect them)
        kind: Literal["open", "closed"]
        vertices: list[tuple[float, float]]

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


class Structure(_Strict, _Path):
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
        "height range misses it are left out. Default: every obstacle. Not with `print:` "
        "(a print's heights are its layers' bands).",
    )

    @model_validator(mode="after")
    def _band(self) -> Structure:
        if self.z is not None and not self.z[0] <= self.z[1]:
            raise _scene_error("structure.z", list(self.z), "must be [z0, z1] with z0 <= z1")
        return self


class PrintStructure(_Strict, _Path):
    """One structure of a print (an entry of ``structures:``): fixed vertices in print
    order, printed in the layers ``start_layer`` to ``start_layer + layers - 1``.

    Unset keys take the scene's values (:meth:`Scene.print_structures` resolves them):
    ``id`` ``"s<index>"``, ``bead_width`` the scene's, ``layers`` ``print.layers``,
    ``start_layer`` 0.
    """

    id: StructureId | None = Field(
        default=None,
        description="Unique name of the structure (1-64 characters, no control characters, "
        "no space at either end); default `s<index>` (`s0`, `s1`, ...).",
    )
    kind: Literal["open", "closed"] = Field(description="`open` (polyline) or `closed` (polygon).")
    vertices: list[Point] = Field(
        max_length=MAX_STRUCTURE_VERTICES,
        description="Design vertices [[x, y], ...] (mm), in print order; inside the workspace; "
        "open >= 2, closed >= 3; none equal to the previous one.",
    )
    bead_width: Positive | None = Field(
        default=None, description="Width of this structure's bead (mm); default the scene's bead_width."
    )
    layers: LayerCount | None = Field(
        default=None,
        description=f"How many layers the structure has (1 to {MAX_LAYERS:,}); default print.layers.",
    )
    start_layer: LayerIndex | None = Field(
        default=None,
        description="The layer the structure starts in (0 = the first); default 0. "
        f"start_layer + layers is at most {MAX_LAYERS:,}.",
    )

    @property
    def layer_range(self) -> range:
        """The layers the structure is printed in (of a resolved structure, see
        :meth:`Scene.print_structures`; unset keys read as their defaults 0 and 1)."""
        first = self.start_layer or 0
        return range(first, first + (self.layers or 1))


class Region(_Strict):
    """A polygon with holes: the ``outer`` ring and the ``holes`` inside it (mm); rings
    without a repeated closing point, none crossing another."""

    outer: Polygon = Field(description="The outer ring [[x, y], ...] (>= 3 points).")
    holes: list[Polygon] = Field(default_factory=_new_list, description="The inner rings, each >= 3 points.")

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
    bulges: list[Finite] = Field(default_factory=_new_list, description="One bulge per segment, or none.")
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
    _bits: Any = PrivateAttr(default=None)  # the cells' boolean array, made on first use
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
        import numpy as np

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
        import numpy as np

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
        default_factory=_new_list, max_length=MAX_CIRCLES, description="Circles [[x, y, radius], ...] (mm)."
    )
    polygons: list[Polygon] = Field(
        default_factory=_new_list,
        max_length=MAX_POLYGONS,
        description="Simple polygons, each [[x, y], ...] with >= 3 vertices (mm).",
    )
    regions: list[Region] = Field(
        default_factory=_new_list, max_length=MAX_SITE_ITEMS, description="Polygons with holes."
    )
    polylines: list[Polyline] = Field(
        default_factory=_new_list, max_length=MAX_SITE_ITEMS, description="Thick polylines."
    )
    rasters: list[Raster] = Field(
        default_factory=_new_list, max_length=MAX_SITE_ITEMS, description="Occupancy rasters."
    )
    sources: list[Source] = Field(
        default_factory=_new_list,
        max_length=MAX_SITE_ITEMS,
        description="Provenance and heights of obstacles.",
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
    params: dict[str, Finite] = Field(default_factory=_new_dict, description="Planner parameters by name.")
    seed: Seed = Field(default=0, description="Seed for randomised planners (unsigned 64-bit).")


class TravelOptions(_Strict):
    """How the nozzle moves between strokes without printing (``print.travel``)."""

    clearance: NonNegative | None = Field(
        default=None,
        description="Least distance (mm) of the nozzle's centre from obstacles and from the "
        "edge of wet beads during a travel; default the scene's effective clearance "
        "(`clearance`, or bead_width / 2).",
    )
    lift: Literal["never", "when_needed", "always"] = Field(
        default="when_needed",
        description="`never`: every travel stays on the layer; `when_needed`: a travel that "
        "cannot stay on the layer rises by lift_height over the wet beads (obstacles still "
        "avoided); `always`: every travel rises.",
    )
    lift_height: Positive | None = Field(
        default=None, description="How far a lifted travel rises (mm); default 2 * layer_height."
    )


def _new_travel() -> TravelOptions:
    return TravelOptions()


class PrintOptions(_Strict):
    """How a print is laid out in layers, ordered, joined and travelled (``print:``).
    Every key is optional; :meth:`Scene.print_options` gives them resolved."""

    layers: LayerCount = Field(
        default=1, description=f"Layer count of a structure that does not give its own (1 to {MAX_LAYERS:,})."
    )
    layer_height: Positive | None = Field(
        default=None, description="Height of one layer (mm); default half the scene's bead_width."
    )
    z0: Finite = Field(
        default=0.0,
        description="Bottom of layer 0 (mm). Layer k's band is [z0 + k h, z0 + (k + 1) h] "
        "(h = layer_height); the nozzle prints it at z0 + (k + 1) h.",
    )
    layer_mode: Literal["all", "each"] = Field(
        default="all",
        description="`all`: one path per stroke for all its layers, planned against every "
        "obstacle that meets any of them; `each`: one path per group of layers that meet the "
        "same obstacles, consecutive layers within max_layer_shift.",
    )
    max_layer_shift: NonNegative | None = Field(
        default=None,
        description="Largest distance (mm) between a leg's paths in consecutive layers "
        "(layer_mode each); default a quarter of the stroke's bead width.",
    )
    order: Literal["auto", "given"] = Field(
        default="auto",
        description="`auto`: beadpath picks a short tour of the strokes; `given`: the list "
        "order, each structure from its first vertex, open ones forwards.",
    )
    join: bool = Field(
        default=False,
        strict=True,
        description="Join structures that meet (shared vertices, T junctions) into as few "
        "strokes as possible.",
    )
    seam: Literal["aligned", "staggered", "vertex"] = Field(
        default="aligned",
        description="Where a closed stroke starts in each layer: `aligned` (the same vertex "
        "every layer), `staggered` (moved on every layer) or `vertex` (seam_vertex). Open "
        "strokes: aligned = the same direction every layer, staggered = alternate "
        "directions; vertex = as aligned.",
    )
    seam_vertex: Annotated[int, Field(ge=0, lt=MAX_STRUCTURE_VERTICES, strict=True)] = Field(
        default=0,
        description="With seam `vertex`: the vertex every closed stroke starts at (less than "
        "the vertex count of every closed structure). Not 0 only with seam `vertex`.",
    )
    travel: TravelOptions = Field(
        default_factory=_new_travel, description="Travels between strokes: clearance and lifts."
    )


def _new_obstacles() -> Obstacles:
    return Obstacles()


class Scene(_Strict):
    """A planning scene. Load with :meth:`Scene.load`, build presets with :meth:`Scene.paper`.

    It has exactly one of ``structure`` (one structure) and ``structures`` (a print's
    list); a scene with ``structures`` or ``print`` is a print (:meth:`is_print`), and
    then :meth:`print_structures`, :meth:`print_options`, :meth:`layer_band` and
    :func:`beadpath.primitives.layer_groups` describe it. ``structure`` is ``None`` for a
    scene with ``structures``: code written for one structure (``vertices_array``,
    ``blocked_vertices``) raises :class:`InvalidInputError` on it.
    """

    name: str | None = Field(default=None, description="A label for reports.")
    workspace: Workspace
    bead_width: Positive = Field(default=20.0, description="Width of the printed bead (mm).")
    clearance: NonNegative | None = Field(
        default=None,
        description="Least distance from the toolpath centre line to any obstacle (mm); "
        "default bead_width / 2.",
    )
    structure: Structure | None = Field(
        default=None, description="The one structure to print (give this or `structures`)."
    )
    structures: list[PrintStructure] | None = Field(
        default=None,
        min_length=1,
        max_length=MAX_STRUCTURES,
        description="The structures of a print, in the given order (give this or `structure`).",
    )
    print: PrintOptions | None = Field(
        default=None, description="Layers, order, joins, seams and travels of a print; every key optional."
    )
    obstacles: Obstacles = Field(default_factory=_new_obstacles)
    planner: PlannerDefaults | None = Field(default=None, description="Planner defaults.")
    meta: dict[str, Any] = Field(
        default_factory=_new_dict, description="Free-form metadata (generator spec)."
    )

    @model_validator(mode="after")
    def _check(self) -> Scene:
        # The cross-field rules (enough vertices, each in the workspace, none repeated)
        # are the core's; its error becomes this model's, with the same field and value.
        if self.structure is not None and self.structures is not None:
            raise _scene_error(
                "structures",
                "given with structure",
                "give exactly one of structure (one) and structures (a list)",
            )
        if self.structure is None and self.structures is None:
            raise _scene_error(
                "structure", "missing", "give exactly one of structure (one) and structures (a list)"
            )
        w, h = self.workspace.width, self.workspace.height
        if self.structure is not None:
            _check_vertices(w, h, self.structure, "structure")
            if self.print is not None and self.structure.z is not None:
                raise _scene_error(
                    "structure.z",
                    list(self.structure.z),
                    "a print's heights are its layers' bands (print.z0, print.layer_height): leave z out",
                )
        else:
            self._check_structures()
        if self.print is not None:
            self._check_print()
        return self

    def _check_structures(self) -> None:
        assert self.structures is not None
        w, h = self.workspace.width, self.workspace.height
        total = sum(len(s.vertices) for s in self.structures)
        if total > MAX_PRINT_VERTICES:
            raise _scene_error("structures", f"{total:,} vertices", f"at most {MAX_PRINT_VERTICES:,} in all")
        default_layers = self.print.layers if self.print is not None else 1
        seen: dict[str, int] = {}
        for i, s in enumerate(self.structures):
            _check_vertices(w, h, s, f"structures[{i}]")
            sid = s.id if s.id is not None else f"s{i}"
            if sid in seen:
                given = "" if s.id is not None else " (its default id)"
                raise _scene_error(
                    f"structures[{i}].id", repr(sid), f"repeats the id of structures[{seen[sid]}]{given}"
                )
            seen[sid] = i
            first = s.start_layer or 0
            n = s.layers if s.layers is not None else default_layers
            if first + n > MAX_LAYERS:
                field = f"structures[{i}].layers" if s.layers is not None else f"structures[{i}].start_layer"
                raise _scene_error(
                    field,
                    f"start_layer {first} + layers {n}",
                    f"a print has at most {MAX_LAYERS:,} layers (start_layer + layers <= {MAX_LAYERS:,})",
                )

    def _check_print(self) -> None:
        opts = self.print
        assert opts is not None
        h = self.layer_height()
        top = opts.z0 + self.layer_count() * h
        lift = self.lift_height()
        if not math.isfinite(top + lift):
            lifted = math.isfinite(top) and opts.travel.lift_height is not None
            raise _scene_error(
                "print.travel.lift_height" if lifted else "print.layer_height",
                f"{lift if lifted else h}",
                f"the top of the last layer, z0 + {self.layer_count():,} x layer_height (+ lift_height), "
                f"reaches {top + lift}: it must be finite",
            )
        if opts.seam != "vertex":
            if opts.seam_vertex != 0:
                raise _scene_error(
                    "print.seam_vertex", opts.seam_vertex, f"only with seam: vertex (seam is {opts.seam})"
                )
            return
        for i, s in enumerate(self.print_structures()):
            if s.closed and opts.seam_vertex >= len(s.vertices):
                where = "structure" if self.structures is None else f"structures[{i}]"
                raise _scene_error(
                    "print.seam_vertex",
                    opts.seam_vertex,
                    f"{where} is closed with {len(s.vertices)} vertices (0 .. {len(s.vertices) - 1})",
                )

    # ----------------------------------------------------------------- derived values

    @property
    def effective_clearance(self) -> float:
        """The clearance used for planning: ``clearance`` or, when unset, ``bead_width / 2``."""
        return self.bead_width / 2 if self.clearance is None else self.clearance

    def clearance_for(self, bead_width: float) -> float:
        """The clearance of a structure of bead width ``bead_width`` (mm): the scene's
        ``clearance`` or, when unset, ``bead_width / 2``."""
        return bead_width / 2 if self.clearance is None else self.clearance

    def is_print(self) -> bool:
        """True for a print: the scene has ``structures:`` or a ``print:`` section."""
        return self.structures is not None or self.print is not None

    def print_structures(self) -> list[PrintStructure]:
        """The structures, every key resolved (``id``, ``bead_width``, ``layers``,
        ``start_layer``; see :class:`PrintStructure`): the ``structures:`` list, or the one
        ``structure:`` as a one-element list (id ``s0``). New objects on each call."""
        layers = self.print.layers if self.print is not None else 1
        if self.structures is None:
            assert self.structure is not None
            s = self.structure
            return [
                PrintStructure.model_construct(
                    id="s0",
                    kind=s.kind,
                    vertices=list(s.vertices),
                    bead_width=self.bead_width,
                    layers=layers,
                    start_layer=0,
                )
            ]
        return [
            PrintStructure.model_construct(
                id=s.id if s.id is not None else f"s{i}",
                kind=s.kind,
                vertices=list(s.vertices),
                bead_width=s.bead_width if s.bead_width is not None else self.bead_width,
                layers=s.layers if s.layers is not None else layers,
                start_layer=s.start_layer if s.start_layer is not None else 0,
            )
            for i, s in enumerate(self.structures)
        ]

    def layer_count(self) -> int:
        """How many layers the print has: the largest ``start_layer + layers`` of its
        structures (1 for a scene that is not a print)."""
        default = self.print.layers if self.print is not None else 1
        if self.structures is None:
            return default
        return max(
            (s.start_layer or 0) + (s.layers if s.layers is not None else default) for s in self.structures
        )

    def layer_height(self) -> float:
        """The height of one layer (mm): ``print.layer_height`` or half the scene's bead width."""
        h = self.print.layer_height if self.print is not None else None
        return self.bead_width / 2 if h is None else h

    def lift_height(self) -> float:
        """How far a lifted travel rises (mm): ``print.travel.lift_height`` or twice the
        layer height."""
        lh = self.print.travel.lift_height if self.print is not None else None
        return 2 * self.layer_height() if lh is None else lh

    def travel_clearance(self) -> float:
        """The nozzle's clearance during travels (mm): ``print.travel.clearance`` or the
        scene's :attr:`effective_clearance`."""
        c = self.print.travel.clearance if self.print is not None else None
        return self.effective_clearance if c is None else c

    def max_layer_shift(self, bead_width: float) -> float:
        """The largest shift between consecutive layers (mm) of a stroke of bead width
        ``bead_width``: ``print.max_layer_shift`` or ``bead_width / 4``."""
        m = self.print.max_layer_shift if self.print is not None else None
        return bead_width / 4 if m is None else m

    def layer_band(self, k: int) -> tuple[float, float]:
        """The band of heights (bottom, top) in mm of layer ``k``: ``(z0 + k h, z0 + (k + 1)
        h)``, ``h`` the :meth:`layer_height`. Any ``k`` in ``[0, MAX_LAYERS)`` (the print's
        layers are ``0 .. layer_count() - 1``); :class:`InvalidInputError` naming ``layer``
        otherwise."""
        if not is_whole(k) or not 0 <= k < MAX_LAYERS:
            raise InvalidInputError.of("layer", repr(k), f"must be a whole number in [0, {MAX_LAYERS - 1:,}]")
        z0 = self.print.z0 if self.print is not None else 0.0
        h = self.layer_height()
        return z0 + int(k) * h, z0 + (int(k) + 1) * h

    def layer_z(self, k: int) -> float:
        """The nozzle's height (mm) printing layer ``k``: the top of its band."""
        return self.layer_band(k)[1]

    def height_band(self) -> tuple[float, float] | None:
        """The band of heights that decides which obstacles the scene's planning sees
        (:func:`beadpath.primitives.kept`): ``structure.z`` for a scene that is not a print
        (``None``: every height), for a print the band of all its layers, ``(z0, z0 + n h)``
        (an obstacle meets it when it meets some layer)."""
        if not self.is_print():
            return self.structure.z if self.structure is not None else None
        return self.layer_band(0)[0], self.layer_band(self.layer_count() - 1)[1]

    def print_options(self) -> dict[str, Any]:
        """Every print option resolved to its value (plain JSON types, the shape of the
        ``print:`` section, so it is a valid ``print:`` itself): ``layers``,
        ``layer_height``, ``z0``, ``layer_mode``, ``max_layer_shift``, ``order``, ``join``,
        ``seam``, ``seam_vertex`` and ``travel`` (``clearance``, ``lift``,
        ``lift_height``). ``max_layer_shift`` stays ``None`` when unset: its default is
        per stroke, a quarter of the stroke's bead width (:meth:`max_layer_shift`)."""
        o = self.print if self.print is not None else PrintOptions()
        return {
            "layers": o.layers,
            "layer_height": self.layer_height(),
            "z0": o.z0,
            "layer_mode": o.layer_mode,
            "max_layer_shift": o.max_layer_shift,
            "order": o.order,
            "join": o.join,
            "seam": o.seam,
            "seam_vertex": o.seam_vertex,
            "travel": {
                "clearance": self.travel_clearance(),
                "lift": o.travel.lift,
                "lift_height": self.lift_height(),
            },
        }

    def _single(self) -> Structure:
        """The one ``structure:``; :class:`InvalidInputError` for a scene with ``structures:``."""
        if self.structure is None:
            raise InvalidInputError.of(
                "structure",
                "none",
                f"the scene has structures: ({len(self.structures or [])}); use Scene.print_structures()",
            )
        return self.structure

    def is_plain(self) -> bool:
        """True when the planners see the scene's circles and polygons as they are: no
        regions, polylines or rasters, and no obstacle left out by its height (a print:
        no source gives a height range, since each layer meets its own obstacles)."""
        o = self.obstacles
        if o.regions or o.polylines or o.rasters:
            return False
        return self.height_band() is None or all(src.z is None for src in o.sources)

    def primitives(self) -> Primitives:
        """The site's circles and polygons as Python lowers them
        (:func:`beadpath.primitives.lower`; the core lowers its own), made afresh on each
        call so that they follow any change to the scene."""
        from beadpath.primitives import lower

        return lower(self)

    def circles_array(self) -> np.ndarray:
        """The planners' circles as a float64 array of shape (n, 3): x, y, radius (the
        scene's circles, then the discs of its polylines; see :meth:`primitives`)."""
        import numpy as np

        if not self.is_plain():
            return self.primitives().circles
        c = self.obstacles.circles
        # the validated triples flattened in one pass: about twice as fast as asarray
        return np.fromiter(itertools.chain.from_iterable(c), np.float64, count=3 * len(c)).reshape(-1, 3)

    def polygons_arrays(self) -> list[np.ndarray]:
        """The planners' simple polygons as float64 arrays of shape (k, 2) (the scene's
        polygons, then the pieces of its regions, polylines and rasters)."""
        import numpy as np

        if not self.is_plain():
            return self.primitives().polygons
        return [np.asarray(p, dtype=np.float64).reshape(-1, 2) for p in self.obstacles.polygons]

    def vertices_array(self) -> np.ndarray:
        """Structure vertices as a float64 array of shape (m, 2) (the one ``structure:``;
        :class:`InvalidInputError` for a scene with ``structures:``)."""
        import numpy as np

        v = self._single().vertices
        return np.fromiter(itertools.chain.from_iterable(v), np.float64, count=2 * len(v)).reshape(-1, 2)

    def environment(self, keep: dict[str, np.ndarray] | None = None, clearance: float | None = None) -> Any:
        """The core's exact clearance environment (:class:`beadpath._core.Environment`) at
        ``clearance`` (mm, default :attr:`effective_clearance`) among the obstacles ``keep``
        says (per list a boolean mask, as :func:`beadpath.primitives.kept` and
        :func:`~beadpath.primitives.layer_groups` give; default: those meeting
        :meth:`height_band`)."""
        import numpy as np

        from beadpath._core import Environment

        c = self.effective_clearance if clearance is None else clearance
        if keep is None and self.is_plain():
            return Environment(
                self.workspace.width,
                self.workspace.height,
                c,
                self.circles_array(),
                self.polygons_arrays(),
            )
        from beadpath.primitives import core_inputs

        circles, polygons, site = core_inputs(self, keep)
        return Environment(
            self.workspace.width,
            self.workspace.height,
            c,
            np.asarray(circles, np.float64).reshape(-1, 3),
            [np.asarray(p, np.float64).reshape(-1, 2) for p in polygons],
            site,
        )

    def blocked_vertices(self) -> list[int]:
        """Indices of the structure vertices that lie within the clearance of an obstacle.

        No clear toolpath can pass through such a vertex, whatever the planner (the one
        ``structure:``; :class:`InvalidInputError` for a scene with ``structures:``).
        """
        vertices = self._single().vertices
        env = self.environment()
        return [i for i, (x, y) in enumerate(vertices) if not env.point_clear(x, y)]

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
        # exactly one of structure (one) and structures (a list)
        schema["oneOf"] = [
            {"required": ["structure"], "not": {"required": ["structures"]}},
            {"required": ["structures"], "not": {"required": ["structure"]}},
        ]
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
        if isinstance(count, bool) or not is_whole(count) or not 0 <= count <= MAX_CIRCLES:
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


def _check_vertices(width: float, height: float, s: Structure | PrintStructure, field: str) -> None:
    """The core's rules for the vertices of ``s`` (enough, inside the workspace, none
    repeated), its error naming ``field`` (``structure`` or ``structures[i]``)."""
    try:
        _core.check_scene(width, height, s.vertices, s.closed)
    except InvalidInputError as exc:
        name = str(exc.field)
        if name.startswith("structure"):
            name = field + name[len("structure") :]
        raise _scene_error(name, exc.value, str(exc.reason)) from None


def _check_counts(data: dict[str, Any], source: str | None) -> None:
    """Refuse too many circles, polygons, structures or structure vertices before
    validating any (a list of 10^6 items is counted, not validated and then reported item
    by item)."""
    obstacles = data.get("obstacles")
    structure = data.get("structure")
    structures = data.get("structures")
    counted: list[tuple[str, Any, int]] = []
    if isinstance(structures, list):
        counted.append(("structures", structures, MAX_STRUCTURES))
        if len(structures) <= MAX_STRUCTURES:
            for i, st in enumerate(structures):
                if isinstance(st, dict):
                    counted.append((f"structures[{i}].vertices", st.get("vertices"), MAX_STRUCTURE_VERTICES))
    for field, items, limit in (
        *counted,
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
    if isinstance(structures, list):
        total = sum(
            len(st["vertices"])
            for st in structures
            if isinstance(st, dict) and isinstance(st.get("vertices"), list)
        )
        if total > MAX_PRINT_VERTICES:
            head = f"{source}: " if source else ""
            value, reason = f"{total:,} vertices", f"at most {MAX_PRINT_VERTICES:,} in all"
            raise SceneError(
                f"{head}invalid structures = {value}: {reason}",
                field="structures",
                value=value,
                reason=reason,
            )


def check_seed(field: str, value: Any) -> int:
    """``value`` as a seed: an unsigned 64-bit integer (a bool or a float is refused);
    :class:`InvalidInputError` naming ``field`` otherwise."""
    if not is_whole(value) or not 0 <= value <= MAX_SEED:
        raise InvalidInputError.of(field, repr(value), "must be a whole number in [0, 2^64 - 1]")
    return int(value)


class _FlowDumper(yaml.SafeDumper):
    """YAML dumper writing lists of scalars (coordinates) in flow style: ``[x, y]``."""


def _represent_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    flow = all(not isinstance(x, (list, dict)) for x in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_FlowDumper.add_representer(list, _represent_list)
