"""What an importer returns: site parts with their provenance, and the importer protocol.

Every length an importer returns is in millimetres, in the file's own plane coordinates
(the workspace is moved to the origin later, by :meth:`SceneParts.to_scene`). An obstacle
is one of five shapes (:data:`OBSTACLE_KINDS`):

- ``circle``: a disc ``(x, y, radius)``, radius 0 = a point;
- ``polygon``: a simple polygon (its outline, >= 3 points, either orientation);
- ``region``: a polygon with holes (``polygon`` the outer ring, ``holes`` the inner ones);
- ``polyline``: a thick polyline (:class:`ThickPolyline`: a centre line of segments and
  arcs swept by a disc of diameter ``width``: a pipe, an existing wall drawn as a line);
- ``raster``: an occupancy raster (:class:`Raster`: cells as exact squares).

Each carries its :class:`Provenance` and, when the source gives one, a height range
``z = (z_min, z_max)`` in mm (``None``: every height).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, Protocol

import numpy as np

if TYPE_CHECKING:
    from pathlib import Path

    from beadpath.scene import Scene

__all__ = [
    "OBSTACLE_KINDS",
    "ImportedObstacle",
    "ImportedStructure",
    "Importer",
    "Provenance",
    "Raster",
    "SceneParts",
    "ThickPolyline",
]

Point = tuple[float, float]

#: The obstacle shapes an importer may return.
OBSTACLE_KINDS: tuple[str, ...] = ("circle", "polygon", "region", "polyline", "raster")


@dataclass(frozen=True)
class Provenance:
    """Where a part came from: the ``source`` file, its ``format``, the ``item`` in the
    file (``features[3]``, ``LWPOLYLINE``, ``cells rows 0-40``), the item's own ``id``
    when it has one (a DXF handle, an IFC GlobalId, a GeoJSON feature id), its ``layer``
    (DXF layer, IFC class, GeoJSON ``layer`` property) and a ``note`` on what the import
    changed (e.g. ``spline flattened outside, tolerance 0.5 mm``)."""

    source: str
    format: str
    item: str
    id: str | None = None
    note: str = ""
    layer: str | None = None

    def label(self) -> str:
        """A short human label: ``plan.dxf LWPOLYLINE #1F on layer WALLS``."""
        out = f"{self.source} {self.item}"
        if self.id is not None:
            out += f" #{self.id}"
        if self.layer is not None:
            out += f" on layer {self.layer}"
        return out


@dataclass(frozen=True)
class ThickPolyline:
    """A centre line swept by a disc of diameter ``width`` (mm, > 0).

    ``points`` are the vertices (>= 2; >= 3 when ``closed``); ``bulges`` is empty (every
    segment straight) or holds one value per segment (``len(points) - 1``, or
    ``len(points)`` when ``closed``): DXF's bulge, ``tan(angle / 4)`` of the arc from
    that vertex to the next, positive counter-clockwise, 0 a straight segment.
    """

    points: tuple[Point, ...]
    width: float
    bulges: tuple[float, ...] = ()
    closed: bool = False


@dataclass(frozen=True)
class Raster:
    """An occupancy raster: ``cells`` a boolean array of shape ``(rows, cols)`` (True =
    occupied), each cell an exact square of side ``resolution`` (mm).

    Row 0 is the row at the ``origin`` (its lowest y before rotation), column 0 the
    column at the origin's x: cell ``(j, i)`` covers ``[x0 + i r, x0 + (i + 1) r] x
    [y0 + j r, y0 + (j + 1) r]`` rotated by ``yaw`` (radians, counter-clockwise) about
    the origin ``(x0, y0)``, the corner of cell (0, 0). (An image's top row is the
    raster's last row: flip it.)
    """

    cells: np.ndarray
    resolution: float
    origin: Point = (0.0, 0.0)
    yaw: float = 0.0

    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the raster's full rectangle (every cell)."""
        rows, cols = self.cells.shape
        w, h = cols * self.resolution, rows * self.resolution
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        xs = [self.origin[0] + x * c - y * s for x, y in ((0, 0), (w, 0), (w, h), (0, h))]
        ys = [self.origin[1] + x * s + y * c for x, y in ((0, 0), (w, 0), (w, h), (0, h))]
        return min(xs), min(ys), max(xs), max(ys)


@dataclass(frozen=True)
class ImportedObstacle:
    """An obstacle of one of the :data:`OBSTACLE_KINDS`; the field of its kind is set:
    ``circle`` ``(x, y, radius)``; ``polygon`` the outline of a ``polygon`` or the outer
    ring of a ``region`` (whose inner rings are ``holes``); ``polyline``; ``raster``.
    ``z`` is its height range (mm) when the source gives one."""

    kind: Literal["circle", "polygon", "region", "polyline", "raster"]
    circle: tuple[float, float, float] | None
    polygon: tuple[Point, ...] | None
    provenance: Provenance
    holes: tuple[tuple[Point, ...], ...] = ()
    polyline: ThickPolyline | None = None
    raster: Raster | None = None
    z: tuple[float, float] | None = None

    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the obstacle (a raster: its full rectangle)."""
        if self.circle is not None:
            x, y, r = self.circle
            return x - r, y - r, x + r, y + r
        if self.raster is not None:
            return tuple(float(v) for v in self.raster.bounds())  # type: ignore[return-value]
        if self.polyline is not None:
            pts, grow = self.polyline.points, self.polyline.width / 2
            if self.polyline.bulges and any(self.polyline.bulges):
                # an arc of bulge b bulges at most |b| * chord / 2 from its chord
                grow += max(
                    abs(b) * np.hypot(q[0] - p[0], q[1] - p[1]) / 2
                    for p, q, b in zip(pts, pts[1:] + pts[:1], self.polyline.bulges, strict=False)
                )
        else:
            pts, grow = self.polygon or (), 0.0
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        return float(min(xs) - grow), float(min(ys) - grow), float(max(xs) + grow), float(max(ys) + grow)


@dataclass(frozen=True)
class ImportedStructure:
    """A structure to print: ``open`` (polyline) or ``closed`` (polygon) vertices in print order."""

    kind: Literal["open", "closed"]
    vertices: tuple[Point, ...]
    provenance: Provenance


@dataclass
class SceneParts:
    """What an importer read: obstacles, structures, the workspace bounds ``(xmin, ymin,
    xmax, ymax)`` when the file gives them, and warnings on what the import changed."""

    source: str
    format: str
    obstacles: list[ImportedObstacle] = field(default_factory=list)
    structures: list[ImportedStructure] = field(default_factory=list)
    workspace: tuple[float, float, float, float] | None = None
    warnings: list[str] = field(default_factory=list)

    def to_scene(
        self,
        bead_width: float = 20.0,
        clearance: float | None = None,
        name: str | None = None,
        structure: int = 0,
        margin: float | None = None,
        height: tuple[float, float] | None = None,
    ) -> Scene:
        """A :class:`~beadpath.scene.Scene` of these parts (see :mod:`beadpath.io.assemble`)."""
        from beadpath.io.assemble import parts_to_scene

        return parts_to_scene(
            self,
            bead_width=bead_width,
            clearance=clearance,
            name=name,
            structure=structure,
            margin=margin,
            height=height,
        )


class Importer(Protocol):
    """An importer: read the file at ``path`` (format options as keywords) into :class:`SceneParts`."""

    def __call__(self, path: Path, **options: Any) -> SceneParts:
        """Read ``path``; :class:`~beadpath.errors.SiteFileError` naming the entity for bad input."""
        ...
