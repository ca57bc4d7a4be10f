"""IFC building models (``ifcopenshell``, the optional extra ``ifc``): the footprints of a
horizontal cut through the model.

The cut is the band of heights ``height = (z0, z1)`` (mm, in the model's world z): the
heights the print occupies. By default the band is ``(b, b + 3000)`` above ``b``, the
elevation of the lowest storey (its placement's z, else its ``Elevation``; 0 when the
model has no storey). Every element (an ``IfcElement``: columns, walls, beams, slabs,
members, plates, footings, railings, stairs, furnishings, proxies, doors, windows, pipes,
...; not the openings and other feature elements, nor virtual elements; spaces, sites,
buildings, storeys, annotations and grids are not elements) is meshed by
``ifcopenshell.geom`` in world coordinates (openings already cut), its triangles are
clipped to the band, and the footprint is the union of their projections on the plane
with the cross-sections of the mesh at the band's ends (where the element passes through
them): exactly the projection of the element's solid inside the band. A footprint
without holes is a ``polygon`` obstacle, one with holes (a slab's openings) a ``region``;
a footprint in several pieces gives one obstacle per piece. The band is open at its ends:
an element that only touches it (the floor slab the print stands on, its top at ``z0``)
is not in it. Each obstacle's ``z`` is the element's height range inside the band.

Curved surfaces (circular, elliptic and spline profiles or curves, revolutions, spheres,
cylinders) are tessellated with chords that lie inside them: those footprints are
meshed with a deflection of a quarter of the ``tolerance`` (mm, default 0.5) and grown by
half the tolerance (mitred), so that they lie outside the true shape, within the
tolerance of it (the note says so).

Roles come from the element's IFC class (``IfcColumn``, ``IfcWall``, ...) through
``layers`` patterns (``ROLE=PATTERN``, e.g. ``ignore=IfcFurnishing*``,
``structure=IfcBuildingElementProxy``), matched against the class, then its supertypes
(``IfcWall`` also matches ``IfcWallStandardCase``, ``IfcBuiltElement`` every built
element); without a pattern every element is an obstacle (the default patterns of DXF
layers are not applied). A ``structure`` element's footprint
outline (each piece's outer ring) is a closed structure; a ``workspace`` element's
footprint bounding box is the workspace. The file gives no workspace otherwise (the scene
takes the bounding box of everything plus a margin).

Units: the geometry comes in metres (the model's length unit, ``IfcUnitAssignment``,
already applied); ``units`` overrides the model's length unit when it is wrong. The
provenance of an element: ``id`` = GlobalId, ``layer`` = IFC class, ``item`` =
``IfcColumn 'C1'`` (its Name; ``IfcColumn #42`` without one).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from fnmatch import fnmatchcase
from pathlib import Path
from typing import Any

import numpy as np

from beadpath.errors import InvalidInputError, SiteFileError, shorten
from beadpath.io.model import ImportedObstacle, ImportedStructure, Provenance, SceneParts
from beadpath.io.roles import RoleMap, parse_role_patterns
from beadpath.io.units import mm_per

__all__ = ["DEFAULT_BAND", "footprint", "load_ifc", "sniff_ifc"]

#: The default band's height above the lowest storey (mm).
DEFAULT_BAND = 3000.0

#: The most triangles one element's mesh may have (an element with more is skipped).
MAX_TRIANGLES = 5_000_000

#: Footprint vertices this close (mm) to the line through their neighbours are dropped.
SNAP = 1e-7

#: The meshing kernel: CGAL's simple one (several times faster on extrusions), Open
#: CASCADE where it cannot (ifcopenshell's names; its default kernel when it lacks this).
GEOMETRY_LIBRARY = "hybrid-cgal-simple-opencascade"

#: Representation items and profiles whose mesh cuts chords through a curve.
_CURVED = (
    "IfcCircle",
    "IfcEllipse",
    "IfcBSplineCurve",
    "IfcBSplineSurface",
    "IfcCircleProfileDef",
    "IfcEllipseProfileDef",
    "IfcRoundedRectangleProfileDef",
    "IfcRevolvedAreaSolid",
    "IfcSphere",
    "IfcRightCircularCylinder",
    "IfcRightCircularCone",
    "IfcCylindricalSurface",
    "IfcSphericalSurface",
    "IfcToroidalSurface",
    "IfcSurfaceOfRevolution",
    "IfcSweptDiskSolid",
)
#: Profiles curved when their optional radius attributes are set.
_FILLETS = ("FilletRadius", "EdgeRadius", "InnerFilletRadius", "OuterFilletRadius", "InnerFilletRadius")

_SCHEMA = re.compile(rb"FILE_SCHEMA\s*\(\s*\(\s*'IFC", re.IGNORECASE)


def sniff_ifc(head: bytes) -> bool:
    """True when the first bytes are a STEP file (``ISO-10303-21;``) whose schema is an IFC one."""
    return head.lstrip().startswith(b"ISO-10303-21;") and _SCHEMA.search(head) is not None


def load_ifc(
    path: Path,
    *,
    height: tuple[float, float] | list[float] | None = None,
    layers: Any = None,
    units: str | None = None,
    tolerance: float = 0.5,
) -> SceneParts:
    """Read the IFC model at ``path``: the footprints of its elements in the band
    ``height`` (see the module doc)."""
    try:
        import ifcopenshell
        import ifcopenshell.geom
        import ifcopenshell.util.placement
        import ifcopenshell.util.unit
    except ImportError:
        raise InvalidInputError.of(
            "format", "'ifc'", "needs the optional extra: pip install 'beadpath[ifc]'"
        ) from None
    import shapely

    p = Path(path)
    source = str(p)
    roles = RoleMap(tuple(parse_role_patterns(layers)), defaults={})
    tol = _number(tolerance, "tolerance")
    if tol <= 0:
        raise InvalidInputError.of("tolerance", repr(tolerance), "must be a number > 0 (mm)")
    factor_override = None if units is None else mm_per(units)
    model = _open(p, source, ifcopenshell)
    try:
        file_scale = float(ifcopenshell.util.unit.calculate_unit_scale(model))  # metres per file unit
    except Exception as exc:  # a broken unit assignment
        raise SiteFileError(
            source, "IfcUnitAssignment", "units", "?", f"cannot read the length unit ({exc}); give units"
        ) from None
    # the mesh comes in metres (the file's unit applied); the file's numbers * mm_per(units) with units
    k = 1000.0 if factor_override is None else factor_override / file_scale
    elev_k = file_scale * 1000.0 if factor_override is None else factor_override
    if height is None:
        base = _lowest_storey(model, ifcopenshell.util.placement) * elev_k
        z0, z1 = base, base + DEFAULT_BAND
    else:
        z0, z1 = _band(height)
    elements = [
        e
        for e in model.by_type("IfcElement")
        if not e.is_a("IfcFeatureElement") and not e.is_a("IfcVirtualElement") and e.Representation
    ]
    parts = SceneParts(source=source, format="ifc")
    if not elements:
        raise SiteFileError(
            source,
            "",
            "elements",
            "0",
            "the model has no element with a representation (walls, columns, ...)",
        )
    role_of = _RoleOf(roles, model.schema)
    zlo, zhi = math.inf, -math.inf
    cuts: dict[int, tuple[Any, tuple[float, float]]] = {}
    # each mesh is cut as it comes (the meshes are not kept), the parts added in the file's order
    for e, verts, faces in _meshes(model, elements, tol, ifcopenshell, parts):
        verts = verts * k
        if len(verts):
            zlo, zhi = min(zlo, float(verts[:, 2].min())), max(zhi, float(verts[:, 2].max()))
        if role_of(e) == "ignore":
            continue
        shape, zr = footprint(verts, faces, z0, z1)
        if shape is not None and not shape.is_empty:
            cuts[e.id()] = (shape, zr)
    hits = 0
    curved: dict[str, bool] = {}
    for e in elements:
        if e.id() not in cuts:
            continue
        shape, zr = cuts[e.id()]
        hits += 1
        note = f"cut z {z0:g}..{z1:g} mm"
        if _curved(model, e, curved):
            shape = shape.buffer(tol / 2, join_style="mitre")
            note += f"; curved faces tessellated (chords), footprint grown by {tol / 2:g} mm (outside)"
        prov = Provenance(source, "ifc", _item(e), e.GlobalId, note, e.is_a())
        _add(parts, role_of(e), list(getattr(shape, "geoms", [shape])), prov, zr, shapely)
    if hits == 0:
        span = "has no meshed element" if zlo > zhi else f"spans z {zlo:g}..{zhi:g} mm"
        raise SiteFileError(
            source,
            "",
            "height",
            f"({z0:g}, {z1:g})",
            f"no element meets this band; the model {span}: give a height band inside it",
        )
    return parts


def _open(p: Path, source: str, ifcopenshell: Any) -> Any:
    """The parsed model; :class:`SiteFileError` for a file that is not IFC, truncated or corrupt."""
    try:
        with p.open("rb") as fh:
            head = fh.read(4096)
            fh.seek(0, 2)
            size = fh.tell()
            fh.seek(max(0, size - 256))
            tail = fh.read()
    except OSError as exc:
        raise SiteFileError(source, "", "path", source, f"cannot read: {exc}") from None
    if not sniff_ifc(head):
        raise SiteFileError(
            source, "header", "format", repr(head.lstrip()[:40].split(b"\n")[0].decode("latin-1").strip()),
            "not an IFC file (it must begin with ISO-10303-21; and name an IFC FILE_SCHEMA)",
        )  # fmt: skip
    if b"END-ISO-10303-21;" not in tail:
        raise SiteFileError(
            source, "end of file", "END-ISO-10303-21", "missing",
            "the file is truncated (a STEP file ends with END-ISO-10303-21;): export it again",
        )  # fmt: skip
    wrapper = ifcopenshell.ifcopenshell_wrapper
    wrapper.get_log()  # drop earlier messages
    try:
        model = ifcopenshell.open(str(p))
    except Exception as exc:  # ifcopenshell.Error, a schema it does not know
        raise SiteFileError(
            source, "header", "IFC", "unreadable", f"{shorten(str(exc))}: export it again"
        ) from None
    errors = [ln for ln in wrapper.get_log().splitlines() if ln.startswith("[error]")]
    if errors:
        first = re.sub(r"^\[error\]\s*(\[\w+\]\s*)?\[[^\]]*\]\s*", "", errors[0])
        first = shorten(first)  # it may quote the file's text (a 5,000-character name)
        raise SiteFileError(
            source, "DATA", "entity", "corrupt",
            f"{len(errors)} parse error(s), the first: {first}; export the file again",
        )  # fmt: skip
    return model


def _lowest_storey(model: Any, placement: Any) -> float:
    """The lowest storey's elevation in the file's units (0 without a storey)."""
    zs = []
    for st in model.by_type("IfcBuildingStorey"):
        if st.ObjectPlacement is not None:
            try:
                zs.append(float(placement.get_local_placement(st.ObjectPlacement)[2, 3]))
                continue
            except Exception:  # an unusual placement: its Elevation
                pass
        if st.Elevation is not None:
            zs.append(float(st.Elevation))
    return min(zs) if zs else 0.0


def _number(value: Any, field: str) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok:
        raise InvalidInputError.of(field, repr(value), "must be a finite number")
    return float(value)


def _band(height: Any) -> tuple[float, float]:
    if not isinstance(height, (tuple, list)) or len(height) != 2:
        raise InvalidInputError.of("height", repr(height), "must be (z0, z1) in mm, z0 < z1")
    z0, z1 = _number(height[0], "height[0]"), _number(height[1], "height[1]")
    if not z0 < z1:
        raise InvalidInputError.of("height", repr(height), "must be (z0, z1) in mm, z0 < z1")
    return z0, z1


def _meshes(
    model: Any, elements: list[Any], tol: float, ifcopenshell: Any, parts: SceneParts
) -> Iterator[tuple[Any, np.ndarray, np.ndarray]]:
    """Each element with its world mesh: ``verts`` (n, 3) metres, ``faces`` (m, 3); an
    element whose geometry fails is a warning naming its GlobalId."""
    settings = ifcopenshell.geom.settings()
    settings.set("use-world-coords", True)
    # chords within tol / 4 of a curve (the deflection bounds them), footprints grown by tol / 2
    settings.set("mesher-linear-deflection", tol / 4000.0)
    done: set[int] = set()
    try:
        try:
            it = ifcopenshell.geom.iterator(
                settings, model, 1, include=elements, geometry_library=GEOMETRY_LIBRARY
            )
        except Exception:  # an ifcopenshell without that library: its default one
            it = ifcopenshell.geom.iterator(settings, model, 1, include=elements)
        if it.initialize():
            while True:
                shape = it.get()
                done.add(shape.id)
                mesh = _mesh(model.by_id(shape.id), shape.geometry, parts)
                if mesh is not None:
                    yield mesh
                if not it.next():
                    break
    except Exception:  # the iterator gave up: element by element below
        pass
    for e in elements:
        if e.id() in done:
            continue
        try:
            shape = ifcopenshell.geom.create_shape(settings, e)
        except Exception as exc:
            reason = str(exc).strip().split(". Product:")[0] or type(exc).__name__
            parts.warnings.append(f"{_item(e)} #{e.GlobalId}: no geometry ({reason}), skipped")
            continue
        mesh = _mesh(e, shape.geometry, parts)
        if mesh is not None:
            yield mesh


def _mesh(e: Any, geom: Any, parts: SceneParts) -> tuple[Any, np.ndarray, np.ndarray] | None:
    faces = np.asarray(geom.faces, dtype=np.int64).reshape(-1, 3)
    if len(faces) > MAX_TRIANGLES:
        parts.warnings.append(
            f"{_item(e)} #{e.GlobalId}: {len(faces)} triangles (> {MAX_TRIANGLES}), skipped: simplify it"
        )
        return None
    return e, np.asarray(geom.verts, dtype=np.float64).reshape(-1, 3), faces


class _RoleOf:
    """An element's role: the first ``layers`` pattern that matches its class or, failing
    that, a supertype's (``IfcWall`` matches an ``IfcWallStandardCase``); else obstacle."""

    def __init__(self, roles: RoleMap, schema: str) -> None:
        self.patterns, self.schema, self.memo = roles.patterns, schema, {}

    def __call__(self, e: Any) -> str:
        cls = e.is_a()
        if cls not in self.memo:
            self.memo[cls] = self._role(cls)
        return self.memo[cls]

    def _role(self, cls: str) -> str:
        import ifcopenshell.ifcopenshell_wrapper as wrapper

        names = [cls]
        try:
            decl = wrapper.schema_by_name(self.schema).declaration_by_name(cls).supertype()
            while decl is not None:
                names.append(decl.name())
                decl = decl.supertype()
        except Exception:  # a schema without declarations: the class alone
            pass
        for name in names:
            for role, pat in self.patterns:
                if fnmatchcase(name.lower(), pat.lower()):
                    return role
        return "obstacle"


def _item(e: Any) -> str:
    """``IfcColumn 'C1'`` (``IfcColumn #42``, its step id, without a Name)."""
    return f"{e.is_a()} {e.Name!r}" if e.Name else f"{e.is_a()} #{e.id()}"


def _curved(model: Any, element: Any, memo: dict[str, bool]) -> bool:
    """Whether the element's representation holds a curve its mesh approximates by chords
    (``memo``: the answer by entity class, most items' classes needing no more look)."""
    for item in model.traverse(element.Representation):
        cls = item.is_a()
        if cls not in memo:
            memo[cls] = any(item.is_a(t) for t in _CURVED)
        if memo[cls]:
            return True
        if cls.endswith("ProfileDef"):
            info = item.get_info(recursive=False)
            if any(info.get(f) for f in _FILLETS):
                return True
        if cls == "IfcIndexedPolyCurve" and any(s.is_a("IfcArcIndex") for s in item.Segments or ()):
            return True
    return False


def _add(
    parts: SceneParts, role: str, pieces: list[Any], prov: Provenance, zr: tuple[float, float], shapely: Any
) -> None:
    if role == "workspace":
        xs = [b for g in pieces for b in g.bounds]
        box = (min(xs[0::4]), min(xs[1::4]), max(xs[2::4]), max(xs[3::4]))
        if parts.workspace is not None:
            parts.warnings.append(f"{prov.item} #{prov.id}: a second workspace element, ignored")
        else:
            parts.workspace = box
        return
    for i, g in enumerate(pieces):
        pv = prov
        if len(pieces) > 1:
            pv = Provenance(
                prov.source, prov.format, prov.item, prov.id, f"{prov.note}; piece {i + 1} of {len(pieces)}",
                prov.layer,
            )  # fmt: skip
        outer = _ring(g.exterior)
        if role == "structure":
            parts.structures.append(ImportedStructure("closed", outer, pv))
            continue
        holes = tuple(_ring(r) for r in g.interiors)
        kind = "region" if holes else "polygon"
        parts.obstacles.append(ImportedObstacle(kind, None, outer, pv, holes=holes, z=zr))


def _ring(ring: Any) -> tuple[tuple[float, float], ...]:
    pts = [(float(x), float(y)) for x, y in ring.coords]
    return tuple(pts[:-1] if pts[0] == pts[-1] else pts)


def footprint(
    verts: np.ndarray, faces: np.ndarray, z0: float, z1: float
) -> tuple[Any | None, tuple[float, float]]:
    """The projection on the plane of the closed mesh ``verts`` (n, 3), ``faces`` (m, 3)
    inside the open band ``z0 < z < z1``: a shapely (Multi)Polygon (``None`` when the mesh
    misses the band) and the mesh's z range inside the band."""
    import shapely

    if len(faces) == 0:
        return None, (z0, z1)
    tri = verts[faces]  # (m, 3, 3)
    tz = tri[:, :, 2]
    lo, hi = tz.min(axis=1), tz.max(axis=1)
    meets = (hi > z0) & (lo < z1)
    if not meets.any():
        return None, (z0, z1)
    zr = (max(z0, float(lo[meets].min())), min(z1, float(hi[meets].max())))
    # a vertical triangle projects to a segment: nothing (the sections below give the area)
    e1, e2 = tri[:, 1, :2] - tri[:, 0, :2], tri[:, 2, :2] - tri[:, 0, :2]
    flat = np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) > 1e-9  # twice the projected area
    inside = meets & flat & (lo >= z0) & (hi <= z1)
    polys: list[Any] = list(shapely.polygons(tri[inside][:, :, :2]))
    for idx in np.nonzero(meets & flat & ~((lo >= z0) & (hi <= z1)))[0]:
        poly = _clip(faces[idx], verts, z0, z1)
        if len(poly) >= 3 and abs(_area2(poly)) > 1e-9:
            polys.append(shapely.Polygon(poly))
    vlo, vhi = float(verts[:, 2].min()), float(verts[:, 2].max())
    # the sections just inside the band's ends (a vertex at z0 or z1 is outside the band)
    if vlo <= z0 < vhi:
        polys += _section(verts, faces, z0, above_if_equal=False)
    if vlo < z1 <= vhi:
        polys += _section(verts, faces, z1, above_if_equal=True)
    if not polys:
        return None, zr
    if len(polys) == 2 and polys[0].equals_exact(polys[1], 0.0):  # a prism's two sections
        polys = polys[:1]
    shape = polys[0] if len(polys) == 1 else shapely.union_all(polys)
    # the triangles' union keeps vertices on straight edges (where a diagonal met the edge):
    # drop those within SNAP of the line through their neighbours
    shape = shapely.simplify(shape, SNAP)
    if not shape.is_valid:
        shape = shapely.make_valid(shape)
    polys_only = [g for g in getattr(shape, "geoms", [shape]) if g.geom_type == "Polygon" and g.area > 0]
    if not polys_only:
        return None, zr
    return (polys_only[0] if len(polys_only) == 1 else shapely.MultiPolygon(polys_only)), zr


def _area2(q: np.ndarray) -> float:
    x, y = q[:, 0], q[:, 1]
    return float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _cut(verts: np.ndarray, a: int, b: int, z: float) -> np.ndarray:
    """The point at height ``z`` on the edge ``a``-``b``, the same for both triangles of the edge."""
    i, j = (a, b) if a < b else (b, a)
    p, q = verts[i], verts[j]
    t = (z - p[2]) / (q[2] - p[2])
    return p + t * (q - p)


def _clip(face: np.ndarray, verts: np.ndarray, z0: float, z1: float) -> np.ndarray:
    """The triangle ``face`` clipped to ``z0 <= z <= z1``, projected: (k, 2) points."""
    # vertices carry (index or -1, point); new points remember their edge for exact sharing
    poly = [(int(v), verts[v]) for v in face]
    for z, keep in ((z0, lambda w: w >= z0), (z1, lambda w: w <= z1)):
        out = []
        n = len(poly)
        for k in range(n):
            (ia, pa), (ib, pb) = poly[k], poly[(k + 1) % n]
            ka, kb = keep(pa[2]), keep(pb[2])
            if ka:
                out.append((ia, pa))
            if ka != kb:
                if ia >= 0 and ib >= 0:
                    out.append((-1, _cut(verts, ia, ib, z)))
                else:  # an edge made by the first clip: interpolate it directly
                    t = (z - pa[2]) / (pb[2] - pa[2])
                    out.append((-1, pa + t * (pb - pa)))
        poly = out
        if len(poly) < 3:
            return np.empty((0, 2))
    return np.array([pt[:2] for _, pt in poly])


def _section(verts: np.ndarray, faces: np.ndarray, z: float, *, above_if_equal: bool) -> list[Any]:
    """The mesh's cross-section at ``z`` (moved infinitely little into the band: a vertex
    at ``z`` is outside it) as polygons, by the non-zero winding rule of the directed
    segments (a closed, consistently oriented mesh)."""
    import shapely

    above = verts[:, 2] >= z if above_if_equal else verts[:, 2] > z
    fa = above[faces]
    n_above = fa.sum(axis=1)
    crossing = (n_above == 1) | (n_above == 2)
    f, fa = faces[crossing], fa[crossing]
    if not len(f):
        return []
    pts = np.empty((len(f), 3, 2))
    cuts = np.zeros((len(f), 3), dtype=bool)
    for k in range(3):  # each edge's point at z, from its lower-numbered vertex (shared exactly)
        a, b = f[:, k], f[:, (k + 1) % 3]
        i, j = np.minimum(a, b), np.maximum(a, b)
        p, q = verts[i], verts[j]
        cuts[:, k] = fa[:, k] != fa[:, (k + 1) % 3]
        dz = np.where(cuts[:, k], q[:, 2] - p[:, 2], 1.0)
        t = (z - p[:, 2]) / dz
        pts[:, k] = p[:, :2] + t[:, None] * (q[:, :2] - p[:, :2])
    order = np.argsort(~cuts, axis=1, kind="stable")[:, :2]  # the two cut edges, in order
    rows = np.arange(len(f))
    p, q = pts[rows, order[:, 0]], pts[rows, order[:, 1]]
    t = verts[f]
    e1, e2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    nx = e1[:, 1] * e2[:, 2] - e1[:, 2] * e2[:, 1]  # the normal's horizontal part
    ny = e1[:, 2] * e2[:, 0] - e1[:, 0] * e2[:, 2]
    d = q - p
    flip = d[:, 1] * nx - d[:, 0] * ny < 0  # the solid on each segment's left
    p, q = np.where(flip[:, None], q, p), np.where(flip[:, None], p, q)
    keep = (p != q).any(axis=1)
    if not keep.any():
        return []
    s = np.stack([p[keep], q[keep]], axis=1)  # (k, 2, 2) directed segments
    loop = _one_loop(s)
    if loop is not None:  # the usual case (a prism cut across): one simple ring
        ring = shapely.Polygon(np.asarray(loop))
        if ring.is_valid and ring.area > 0:
            return [ring]
    lines = shapely.unary_union(shapely.linestrings(s))
    faces_2d = list(shapely.get_parts(shapely.polygonize(shapely.get_parts(lines))))
    out = []
    for g in faces_2d:
        if g.area <= 0:
            continue
        px, py = g.representative_point().coords[0]
        if _winding(s, px, py) != 0:
            out.append(g)
    return out


def _one_loop(s: np.ndarray) -> list[tuple[float, float]] | None:
    """The ring the directed segments ``s`` chain into, when they make exactly one (each
    end the start of exactly one other segment); ``None`` otherwise."""
    starts = {}
    for k, (x0, y0, x1, y1) in enumerate(s.reshape(-1, 4).tolist()):
        if (x0, y0) in starts:
            return None
        starts[(x0, y0)] = (k, (x1, y1))
    first = next(iter(starts))
    ring, at = [first], starts[first][1]
    while at != first:
        if at not in starts or len(ring) > len(s):
            return None
        ring.append(at)
        at = starts[at][1]
    return ring if len(ring) == len(s) else None


def _winding(s: np.ndarray, px: float, py: float) -> int:
    """Winding number of the directed segments ``s`` (k, 2, 2) about ``(px, py)``."""
    x0, y0, x1, y1 = s[:, 0, 0], s[:, 0, 1], s[:, 1, 0], s[:, 1, 1]
    up = (y0 <= py) & (y1 > py)
    down = (y0 > py) & (y1 <= py)
    cross = (x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)
    return int(np.count_nonzero(up & (cross > 0)) - np.count_nonzero(down & (cross < 0)))
