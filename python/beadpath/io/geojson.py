"""GeoJSON (RFC 7946) scenes: a FeatureCollection (or one Feature, or a bare geometry),
read with ``shapely``.

Each feature's role is its ``role`` property (``obstacle``, ``structure``, ``workspace``,
``ignore``) or, without one, its ``layer`` property's role through the ``layers`` patterns
(:class:`~beadpath.io.roles.RoleMap`: ``ROLE=PATTERN`` first, then the defaults, e.g. a
layer ``site-boundary`` is the workspace); a feature with neither is an obstacle.

- ``obstacle``: a ``Polygon`` / ``MultiPolygon`` (one obstacle per polygon: a ``polygon``,
  or a ``region`` when it has holes, e.g. a courtyard); a ``LineString`` /
  ``MultiLineString`` (a thick polyline of width ``properties.width``, default the
  ``line_width`` option, 0 = the line itself; a ring, first point = last, is a closed
  one); a ``Point`` / ``MultiPoint`` (a circle of radius ``properties.radius``, default
  ``default_radius``, 0 = a point);
- ``structure``: a ``LineString`` (open) or a ``Polygon`` without holes (closed: its ring
  without the repeated closing point), vertices in print order;
- ``workspace``: a ``Polygon`` whose bounding box is the workspace (one per file).

Heights: ``properties.z_min`` / ``z_max`` (``height`` = ``z_max``; ``z_min`` 0 when absent) give
the obstacle's ``z``; with the ``height`` option ``(z0, z1)`` (mm) an obstacle whose range
does not meet the band is skipped (a warning). A third coordinate is ignored.

Coordinates, in this order of precedence:

- the ``crs`` option (``"EPSG:4326"``, ``"OGC:CRS84"``, any EPSG code, or ``"local"`` for
  plane coordinates) or else the file's legacy ``crs`` member (``{"type": "name",
  "properties": {"name": "urn:ogc:def:crs:EPSG::25832"}}``) says what they are;
- a geographic CRS (longitude, latitude) is projected with ``pyproj`` (the extra ``geo``)
  to ``to_crs`` (an EPSG code of a projected CRS; default the UTM zone of the data's
  centre) and read in its unit;
- a projected CRS is read in its own unit (metres, US feet, ...);
- with no CRS at all the coordinates are plane ``x, y`` in ``units`` (default ``mm``; RFC
  7946 would say longitude, latitude, but a site drawn in mm near the origin looks the
  same: when every coordinate fits longitude/latitude and the data spans less than one
  unit, a warning says to give ``crs="EPSG:4326"``).

``units`` overrides the unit of plane or projected coordinates and is the unit of the
``radius``, ``width`` and height properties (default: the coordinates' unit; metres for
geographic data). ``origin`` ``(x, y)`` in the file's coordinates (longitude, latitude
for geographic data) is subtracted first. Bad input raises
:class:`~beadpath.errors.SiteFileError` naming the feature (``features[3]``), the field
and what to change.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from beadpath.errors import InvalidInputError, SiteFileError
from beadpath.io.model import ImportedObstacle, ImportedStructure, Provenance, SceneParts, ThickPolyline
from beadpath.io.roles import ROLES as LAYER_ROLES
from beadpath.io.roles import RoleMap
from beadpath.io.units import mm_per

__all__ = ["ROLES", "load_geojson", "parse_geojson", "sniff_geojson"]

#: The values of the ``role`` property.
ROLES: tuple[str, ...] = LAYER_ROLES

_TYPES = (
    "FeatureCollection", "Feature", "Point", "MultiPoint", "LineString", "MultiLineString", "Polygon",
    "MultiPolygon",
)  # fmt: skip
_OBSTACLE_TYPES = ("Point", "MultiPoint", "LineString", "MultiLineString", "Polygon", "MultiPolygon")
_STRUCTURE_TYPES = ("LineString", "Polygon")
_GEOGRAPHIC_NAMES = ("crs84", "wgs84", "epsg:4326", "ogc:crs84")


def sniff_geojson(head: bytes) -> bool:
    """True when the first bytes of a file look like GeoJSON (a JSON object with a GeoJSON ``type``)."""
    text = head.decode("utf-8", errors="ignore").lstrip()
    return text.startswith("{") and '"type"' in text and any(f'"{t}"' in text for t in _TYPES)


def load_geojson(path: str | Path, **options: Any) -> SceneParts:
    """Read the GeoJSON file ``path`` (see the module doc for the options)."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise SiteFileError(str(p), "", "path", str(p), f"cannot read: {exc}") from None
    except json.JSONDecodeError as exc:
        raise SiteFileError(
            str(p),
            f"line {exc.lineno}",
            "JSON",
            "unreadable",
            f"{exc.msg} (column {exc.colno}): fix the file",
        ) from None
    return parse_geojson(data, str(p), **options)


def parse_geojson(
    data: Any,
    source: str = "<geojson>",
    *,
    default_radius: float = 0.0,
    line_width: float = 0.0,
    layers: Any = None,
    units: str | None = None,
    origin: tuple[float, float] | list[float] | None = None,
    crs: str | int | None = None,
    to_crs: str | int | None = None,
    height: tuple[float, float] | list[float] | None = None,
) -> SceneParts:
    """Convert a parsed GeoJSON object (see the module doc) into :class:`SceneParts`."""
    import shapely

    _option(default_radius, "default_radius", minimum=0.0)
    _option(line_width, "line_width", minimum=0.0)
    band = None if height is None else _pair(height, "height")
    if band is not None and not band[0] < band[1]:
        raise InvalidInputError.of("height", repr(height), "must be (z0, z1) in mm, z0 < z1")
    org = None if origin is None else _pair(origin, "origin")
    ctx = _Context(source, RoleMap.of(layers), float(default_radius), float(line_width), band)
    records = [r for item, feature in _features(ctx, data) if (r := _read(ctx, item, feature)) is not None]
    raws = np.array([r.raw for r in records], dtype=object)
    ctx.frame = _frame(ctx, data, raws, units, org, crs, to_crs)
    try:  # every geometry at once: projected, moved and scaled to mm
        shapes = ctx.frame.apply(raws) if len(raws) else raws
    except Exception as exc:
        raise ctx.bad("", "coordinates", "<unprojectable>", f"{exc}: check crs") from None
    valid = shapely.is_valid(shapes) & (shapely.area(shapes) > 0) if len(shapes) else []
    for rec, shape, ok in zip(records, shapes, valid, strict=True):
        _emit(ctx, rec, shape, bool(ok))
    return ctx.parts


class _Context:
    """What a parse carries: the source, roles, defaults, the band and the coordinate frame."""

    def __init__(self, source: str, roles: RoleMap, radius: float, width: float, band: Any) -> None:
        self.source, self.roles, self.radius, self.width, self.band = source, roles, radius, width, band
        self.parts = SceneParts(source=source, format="geojson")
        self.frame: _Frame | None = None
        self._roles: dict[str | None, str] = {}

    def role(self, layer: str | None) -> str:
        """The role of ``layer`` (memoized: a file has few layers and many features)."""
        if layer not in self._roles:
            self._roles[layer] = self.roles.role(layer)
        return self._roles[layer]

    def bad(self, item: str, field: str, value: Any, reason: str) -> SiteFileError:
        text = value if isinstance(value, str) and value.startswith("<") else repr(value)
        return SiteFileError(self.source, item, field, text if len(text) <= 60 else text[:57] + "...", reason)


class _Frame:
    """Plane coordinates -> mm: ``(x - ox) * k`` (after a projection when ``transformer``)."""

    def __init__(self, k: float, size_k: float, origin: tuple[float, float], transformer: Any, note: str):
        self.k, self.size_k, self.origin, self.transformer, self.note = k, size_k, origin, transformer, note

    def apply(self, geoms: np.ndarray) -> np.ndarray:
        """The geometries ``geoms`` (an array) in mm."""
        import shapely

        def fn(xy: np.ndarray) -> np.ndarray:
            if self.transformer is not None:
                x, y = self.transformer.transform(xy[:, 0], xy[:, 1])
                xy = np.column_stack([x, y])
            return (xy - np.asarray(self.origin)) * self.k

        out = shapely.transform(shapely.force_2d(geoms), fn)
        if not np.all(np.isfinite(shapely.get_coordinates(out))):
            raise ValueError("a coordinate does not project (outside the CRS's area?)")
        return out


def _features(ctx: _Context, data: Any) -> list[tuple[str, dict[str, Any]]]:
    """``(item path, feature)`` pairs of a FeatureCollection, a Feature or a bare geometry."""
    if not isinstance(data, dict):
        raise ctx.bad("", "GeoJSON", f"<{type(data).__name__}>", "must be an object (a FeatureCollection)")
    kind = data.get("type")
    if kind == "FeatureCollection":
        feats = data.get("features")
        if not isinstance(feats, list):
            raise ctx.bad("", "features", feats, "must be a list of Features")
        return [(f"features[{i}]", f) for i, f in enumerate(feats)]
    if kind == "Feature":
        return [("feature", data)]
    if kind in _TYPES:
        return [("geometry", {"type": "Feature", "geometry": data, "properties": {}})]
    raise ctx.bad("", "type", kind, f"must be one of {', '.join(_TYPES)}")


def _crs_name(ctx: _Context, data: dict[str, Any]) -> str | None:
    """The name in the file's legacy ``crs`` member (GeoJSON 2008), if any."""
    member = data.get("crs")
    if member is None:
        return None
    props = member.get("properties") if isinstance(member, dict) else None
    if isinstance(props, dict) and isinstance(props.get("name"), str):
        return props["name"]
    if isinstance(props, dict) and isinstance(props.get("code"), int):
        return f"EPSG:{props['code']}"
    raise ctx.bad("crs", "properties.name", member, "must name a CRS, e.g. urn:ogc:def:crs:EPSG::25832")


def _frame(
    ctx: _Context,
    data: dict[str, Any],
    raws: np.ndarray,
    units: str | None,
    origin: tuple[float, float] | None,
    crs: str | int | None,
    to_crs: str | int | None,
) -> _Frame:
    given = mm_per(units) if units is not None else None
    name: str | None
    if crs is not None:
        name, where = str(crs), None
    else:
        name, where = _crs_name(ctx, data), "crs"
    if name is None or name.strip().lower() in ("local", "none", "plane"):
        k = given if given is not None else 1.0
        frame = _Frame(k, k, origin or (0.0, 0.0), None, "")
        if name is None and crs is None and _looks_geographic(raws):
            ctx.parts.warnings.append(
                "every coordinate fits longitude/latitude and the data spans less than 1 unit: read as plane "
                f"coordinates in {units or 'mm'}; give crs='EPSG:4326' if they are longitude, latitude"
            )
        return frame
    try:
        import pyproj
    except ImportError:
        raise InvalidInputError.of(
            "crs", repr(name), "needs the optional extra: pip install 'beadpath[geo]'"
        ) from None
    try:
        src = pyproj.CRS.from_user_input(_epsg(name))
    except pyproj.exceptions.CRSError as exc:
        if where is None:
            raise InvalidInputError.of("crs", repr(name), f"not a CRS pyproj knows ({exc})") from None
        raise ctx.bad("crs", "properties.name", name, "not a CRS pyproj knows: give the crs option") from None
    if src.is_geographic or name.strip().lower() in _GEOGRAPHIC_NAMES:
        lon, lat = _centre(raws, origin)
        if to_crs is None:
            zone = math.floor((lon + 180.0) / 6.0) % 60 + 1
            dst = pyproj.CRS.from_epsg((32600 if lat >= 0 else 32700) + zone)
        else:
            try:
                dst = pyproj.CRS.from_user_input(_epsg(str(to_crs)))
            except pyproj.exceptions.CRSError as exc:
                raise InvalidInputError.of(
                    "to_crs", repr(to_crs), f"not a CRS pyproj knows ({exc})"
                ) from None
            if not dst.is_projected:
                raise InvalidInputError.of("to_crs", repr(to_crs), "must be a projected (metric) CRS")
        transformer = pyproj.Transformer.from_crs(src, dst, always_xy=True)
        k = _unit_mm(dst)
        ox, oy = (0.0, 0.0) if origin is None else transformer.transform(*origin)
        note = f"projected from {src.name} to {dst.name}"
        return _Frame(k, given if given is not None else 1000.0, (ox, oy), transformer, note)
    if not src.is_projected:
        raise InvalidInputError.of("crs", repr(name), "must be a geographic or a projected CRS")
    k = given if given is not None else _unit_mm(src)
    return _Frame(k, k, origin or (0.0, 0.0), None, f"coordinates of {src.name}")


def _epsg(name: str) -> str:
    """``4326`` or ``"4326"`` -> ``EPSG:4326``; other names as they are."""
    return f"EPSG:{name}" if name.strip().isdigit() else name


def _unit_mm(crs: Any) -> float:
    """Millimetres per unit of a projected CRS's first axis."""
    return float(crs.axis_info[0].unit_conversion_factor) * 1000.0


def _looks_geographic(raws: np.ndarray) -> bool:
    import shapely

    if not len(raws):
        return False
    xmin, ymin, xmax, ymax = shapely.total_bounds(raws)
    fits = max(abs(xmin), abs(xmax)) <= 180 and max(abs(ymin), abs(ymax)) <= 90
    return bool(fits and xmax - xmin < 1 and ymax - ymin < 1)


def _centre(raws: np.ndarray, origin: Any) -> tuple[float, float]:
    import shapely

    if not len(raws):
        return origin or (0.0, 0.0)
    xmin, ymin, xmax, ymax = shapely.total_bounds(raws)
    return float(xmin + xmax) / 2, float(ymin + ymax) / 2


@dataclass
class _Record:
    """A feature read (checked, as a shapely geometry in the file's coordinates)."""

    item: str
    role: str
    kind: str
    raw: Any
    props: dict[str, Any]
    fid: str | None
    layer: str | None


def _read(ctx: _Context, item: str, feature: Any) -> _Record | None:
    """The feature checked and its geometry read (``None``: skipped)."""
    if not isinstance(feature, dict) or feature.get("type") != "Feature":
        got = feature.get("type") if isinstance(feature, dict) else feature
        raise ctx.bad(item, "type", got, "must be 'Feature'")
    props = feature.get("properties") or {}
    if not isinstance(props, dict):
        raise ctx.bad(item, "properties", props, "must be an object or null")
    layer = props.get("layer")
    if layer is not None and not isinstance(layer, str):
        raise ctx.bad(item, "properties.layer", layer, "must be a string")
    if "role" in props:
        role = props["role"]
        if role not in ROLES:
            raise ctx.bad(item, "properties.role", role, f"must be one of {', '.join(ROLES)}")
    else:
        role = ctx.role(layer)
    if role == "ignore":
        return None
    geom = feature.get("geometry")
    if geom is None:
        ctx.parts.warnings.append(f"{item}: no geometry, skipped")
        return None
    g = "geometry"
    if not isinstance(geom, dict):
        raise ctx.bad(item, g, geom, "must be a geometry object or null")
    kind = geom.get("type")
    allowed = {"obstacle": _OBSTACLE_TYPES, "structure": _STRUCTURE_TYPES, "workspace": ("Polygon",)}[role]
    if kind not in allowed:
        raise ctx.bad(item, f"{g}.type", kind, f"a {role} must be {', '.join(allowed)}")
    _check_coords(ctx, item, kind, geom.get("coordinates"), f"{g}.coordinates")
    if role == "structure" and kind == "Polygon" and len(geom["coordinates"]) > 1:
        rings = f"<{len(geom['coordinates'])} rings>"
        raise ctx.bad(item, f"{g}.coordinates", rings, "a structure polygon has one ring (no holes)")
    if role == "workspace" and ctx.parts.workspace is not None:
        raise ctx.bad(item, "properties.role", role, "a file has one workspace; an earlier feature is one")
    if role == "workspace":
        ctx.parts.workspace = (0.0, 0.0, 0.0, 0.0)  # set in _emit
    fid = feature.get("id")
    return _Record(item, role, kind, _shape(ctx, item, geom), props, None if fid is None else str(fid), layer)


def _emit(ctx: _Context, rec: _Record, shape: Any, valid: bool) -> None:
    """The parts of one feature, its geometry in mm (``valid``: shapely finds it valid, with an area)."""
    parts, item, where = ctx.parts, rec.item, "geometry.coordinates"
    assert ctx.frame is not None
    prov = Provenance(ctx.source, "geojson", item, rec.fid, ctx.frame.note, rec.layer)
    if rec.role == "obstacle":
        _obstacle(ctx, item, prov, rec.kind, shape, rec.props, valid)
    elif rec.role == "structure":
        if rec.kind == "Polygon":
            _valid(ctx, item, where, shape, valid)
            ring = _ring(shape.exterior)
        else:
            _valid(ctx, item, where, shape, False)
            ring = tuple((float(x), float(y)) for x, y in shape.coords)
        parts.structures.append(ImportedStructure("closed" if rec.kind == "Polygon" else "open", ring, prov))
    else:
        _valid(ctx, item, where, shape, valid)
        xmin, ymin, xmax, ymax = shape.bounds
        parts.workspace = (float(xmin), float(ymin), float(xmax), float(ymax))
        if shape.area < (xmax - xmin) * (ymax - ymin) * (1 - 1e-9):
            parts.warnings.append(f"{item}: the workspace is the polygon's bounding box (not a rectangle)")


def _shape(ctx: _Context, item: str, geom: dict[str, Any]) -> Any:
    """The geometry as shapely reads it (the file's coordinates)."""
    from shapely.geometry import shape

    try:
        return shape(geom)
    except Exception as exc:  # coordinates shapely cannot build (checked before: rare)
        raise ctx.bad(item, "geometry.coordinates", "<invalid>", f"shapely cannot read it ({exc})") from None


def _valid(ctx: _Context, item: str, where: str, g: Any, known: bool = False) -> None:
    """A :class:`SiteFileError` naming ``where`` unless ``g`` is valid (``known``: it is)."""
    from shapely.validation import explain_validity

    if known:
        return
    if g.geom_type == "LineString":
        if g.length <= 0:
            raise ctx.bad(item, where, "<a point>", "a line needs >= 2 distinct points")
        return
    if g.is_valid and g.area > 0:
        return
    why = explain_validity(g) if not g.is_valid else "zero area"
    raise ctx.bad(
        item, where, f"<{why}>",
        "each ring must be simple (not crossing or touching itself), with an area, and each hole inside the "
        "outer ring without touching another: move the vertices named",
    )  # fmt: skip


def _z(ctx: _Context, item: str, props: dict[str, Any]) -> tuple[float, float] | None:
    assert ctx.frame is not None
    k = ctx.frame.size_k
    lo, hi = props.get("z_min"), props.get("z_max")
    if hi is None and props.get("height") is not None:
        hi = _number(ctx, item, "properties.height", props["height"])
    if lo is None and hi is None:
        return None
    if hi is None:
        raise ctx.bad(item, "properties.z_max", None, "give z_max (or height) with z_min")
    lo = 0.0 if lo is None else lo
    z0 = _number(ctx, item, "properties.z_min", lo) * k
    z1 = _number(ctx, item, "properties.z_max", hi) * k
    if not z0 <= z1:
        raise ctx.bad(item, "properties.z_max", hi, "must be >= z_min")
    return (z0, z1)


def _obstacle(
    ctx: _Context, item: str, prov: Provenance, kind: str, shape: Any, props: dict[str, Any], valid: bool
) -> None:
    import shapely

    parts = ctx.parts
    z = _z(ctx, item, props)
    if z is not None and ctx.band is not None and not (z[1] > ctx.band[0] and z[0] < ctx.band[1]):
        parts.warnings.append(
            f"{item}: z {z[0]:g}..{z[1]:g} mm outside the band {ctx.band[0]:g}..{ctx.band[1]:g}, skipped"
        )
        return
    geoms = list(getattr(shape, "geoms", [shape]))
    multi = kind.startswith("Multi")
    if kind in ("Point", "MultiPoint"):
        r = _size(ctx, item, props, "radius", ctx.radius)
        for g in geoms:
            parts.obstacles.append(ImportedObstacle("circle", (float(g.x), float(g.y), r), None, prov, z=z))
        return
    if kind in ("LineString", "MultiLineString"):
        w = _size(ctx, item, props, "width", ctx.width)
        if "width" not in props and ctx.width == 0:
            parts.warnings.append(
                f"{item}: a line without width (properties.width or line_width): the line itself"
            )
        for i, g in enumerate(geoms):
            where = f"geometry.coordinates[{i}]" if multi else "geometry.coordinates"
            _valid(ctx, item, where, g)
            pts = [(x, y) for x, y in shapely.get_coordinates(g).tolist()]
            closed = len(pts) >= 4 and pts[0] == pts[-1]
            if closed:
                pts.pop()
            line = ThickPolyline(tuple(pts), w, (), closed)
            parts.obstacles.append(ImportedObstacle("polyline", None, None, prov, polyline=line, z=z))
        return
    for i, g in enumerate(geoms):
        where = f"geometry.coordinates[{i}]" if multi else "geometry.coordinates"
        _valid(ctx, item, where, g, valid)
        holes = tuple(_ring(r) for r in g.interiors)
        parts.obstacles.append(
            ImportedObstacle(
                "region" if holes else "polygon", None, _ring(g.exterior), prov, holes=holes, z=z
            )
        )


def _size(ctx: _Context, item: str, props: dict[str, Any], key: str, default_mm: float) -> float:
    """The ``radius`` / ``width`` property in mm (the ``default_mm`` option without one)."""
    assert ctx.frame is not None
    if props.get(key) is None:
        return default_mm
    return _number(ctx, item, f"properties.{key}", props[key], minimum=0.0) * ctx.frame.size_k


def _ring(ring: Any) -> tuple[tuple[float, float], ...]:
    import shapely

    pts = [(x, y) for x, y in shapely.get_coordinates(ring).tolist()]
    return tuple(pts[:-1] if len(pts) > 1 and pts[0] == pts[-1] else pts)


def _check_coords(ctx: _Context, item: str, kind: str, coords: Any, where: str) -> None:
    """The nesting and the numbers of ``coordinates`` (before shapely sees them)."""
    if kind == "Point":
        _position(ctx, item, coords, where)
    elif kind in ("MultiPoint", "LineString"):
        for i, c in enumerate(_list(ctx, item, coords, where, 1 if kind == "MultiPoint" else 2)):
            _position(ctx, item, c, f"{where}[{i}]")
    elif kind == "MultiLineString":
        for i, line in enumerate(_list(ctx, item, coords, where, 1)):
            _check_coords(ctx, item, "LineString", line, f"{where}[{i}]")
    elif kind == "Polygon":
        for i, ring in enumerate(_list(ctx, item, coords, where, 1)):
            field = f"{where}[{i}]"
            pts = [
                _position(ctx, item, c, f"{field}[{j}]")
                for j, c in enumerate(_list(ctx, item, ring, field, 3))
            ]
            if len(set(pts)) < 3:  # a ring not closed is closed (shapely does)
                raise ctx.bad(item, f"{where}[{i}]", ring, "a ring needs >= 3 distinct points")
    else:  # MultiPolygon
        for i, poly in enumerate(_list(ctx, item, coords, where, 1)):
            _check_coords(ctx, item, "Polygon", poly, f"{where}[{i}]")


def _list(ctx: _Context, item: str, value: Any, field: str, least: int) -> list[Any]:
    if not isinstance(value, list) or len(value) < least:
        raise ctx.bad(item, field, value, f"must be a list of >= {least} items")
    return value


_NUMBER = (int, float)


def _finite(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _number(
    ctx: _Context,
    item: str,
    field: str,
    value: Any,
    minimum: float | None = None,
    default: float | None = None,
) -> float:
    if value is None and default is not None:
        return default
    if not _finite(value) or (minimum is not None and value < minimum):
        raise ctx.bad(
            item,
            field,
            value,
            "must be a finite number" + (f" >= {minimum:g}" if minimum is not None else ""),
        )
    return float(value)


def _position(ctx: _Context, item: str, value: Any, field: str) -> tuple[float, float]:
    if type(value) is list and len(value) >= 2:  # the common case, quickly (a bool is no number)
        x, y = value[0], value[1]
        if type(x) in _NUMBER and type(y) in _NUMBER and math.isfinite(x) and math.isfinite(y):
            return (float(x), float(y))
    if not isinstance(value, list) or len(value) < 2:
        raise ctx.bad(item, field, value, "must be a position [x, y]")
    return (_number(ctx, item, f"{field}[0]", value[0]), _number(ctx, item, f"{field}[1]", value[1]))


def _option(value: Any, field: str, minimum: float) -> None:
    if not _finite(value) or value < minimum:
        raise InvalidInputError.of(field, repr(value), f"must be a finite number >= {minimum:g}")


def _pair(value: Any, field: str) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2 or not all(_finite(v) for v in value):
        raise InvalidInputError.of(field, repr(value), "must be two finite numbers (x, y)")
    return float(value[0]), float(value[1])
