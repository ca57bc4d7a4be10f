"""Point-cloud scans (LAS/LAZ with ``laspy``, PLY with beadpath's own reader) as one raster obstacle.

The points whose height lies in a band above the ground, ``ground + height[0] <= z <=
ground + height[1]`` (mm, limits included), are binned into square cells of side
``cell`` (mm): a cell holding any such point is occupied (conservative: every point of
the band lies in an occupied cell). Cells are aligned to multiples of ``cell`` in the
file's plane coordinates; a point on a cell edge falls in the cell above / to the right
of it (cell ``floor(x / cell)``), whose closed square holds it.

- ``ground`` (z, mm): by default the height of the point with 1 % of the cloud below it
  (a global estimate, robust to a few stray points under the floor, for the flat floor
  or slab a print stands on; a per-tile estimate would take the top of a large object
  filling a tile as its ground and lose the object). Give it for a sloping site.
- ``min_cluster`` (cells, default 1: keep all): 8-connected clusters of fewer occupied
  cells are removed as noise (``scipy``, the ``scan`` extra), each removal a warning.
- ``units``: LAS coordinates are the header's scaled integers in the units of the file's
  CRS (its WKT or GeoTIFF keys); without a CRS metres are assumed, with a warning. PLY
  has no units: metres are assumed, with a warning, unless ``units`` is given.
  ``origin`` ``(x, y)`` (in the file's units) is subtracted from every point first.

The result is one ``raster`` obstacle with ``z`` the band as heights above the ground,
``height`` itself (mm: the frame of the structure's ``height``, which the same
``--height`` gives; the ground's own z is in the note), and the workspace the points' xy
bounds. A raster over :data:`MAX_CELLS` cells or a cloud
over :data:`MAX_POINTS` points is refused, naming the bounds and the cell.

The PLY reader takes ``ascii``, ``binary_little_endian`` and ``binary_big_endian``
files with a ``vertex`` element holding ``x``, ``y``, ``z`` of any numeric type; other
properties and elements are skipped (faces too: only vertices are binned).
"""

from __future__ import annotations

import math
import os
import struct
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from beadpath.errors import InvalidInputError, SiteFileError
from beadpath.io.model import ImportedObstacle, Provenance, Raster, SceneParts
from beadpath.io.units import mm_per

__all__ = [
    "DEFAULT_CELL",
    "DEFAULT_HEIGHT",
    "GROUND_PERCENTILE",
    "MAX_CELLS",
    "MAX_POINTS",
    "OPTIONS",
    "load_las",
    "load_ply",
    "rasterize",
    "read_ply",
    "sniff_las",
    "sniff_ply",
]

#: The options both cloud importers take.
OPTIONS: tuple[str, ...] = ("cell", "height", "ground", "min_cluster", "units", "origin")
#: Default raster cell side (mm).
DEFAULT_CELL = 20.0
#: Default height band above the ground (mm).
DEFAULT_HEIGHT = (50.0, 3000.0)
#: The percentile of the points' z taken as the ground when none is given.
GROUND_PERCENTILE = 1.0
#: The most raster cells of an imported cloud.
MAX_CELLS = 10**8
#: The most points read from one file.
MAX_POINTS = 2 * 10**8
#: The largest coordinate magnitude read (mm): 10^6 km.
MAX_COORDINATE = 1e12
#: Points converted per chunk.
_CHUNK = 2_000_000

_PLY_TYPES = {
    "char": "i1",
    "int8": "i1",
    "uchar": "u1",
    "uint8": "u1",
    "short": "i2",
    "int16": "i2",
    "ushort": "u2",
    "uint16": "u2",
    "int": "i4",
    "int32": "i4",
    "uint": "u4",
    "uint32": "u4",
    "float": "f4",
    "float32": "f4",
    "double": "f8",
    "float64": "f8",
}
_PLY_FORMATS = {"ascii": None, "binary_little_endian": "<", "binary_big_endian": ">"}
_MAX_PLY_HEADER = 1 << 20
# GeoTIFF keys: the model type, the projected CRS, its linear unit, the vertical unit; metres per unit
_GEOKEY_MODEL, _GEOKEY_PROJECTED, _GEOKEY_LINEAR, _GEOKEY_VERTICAL = 1024, 3072, 3076, 4099
# the bytes of a point record of each point format (before extra bytes)
_LAS_RECORD = (20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67)
_EPSG_UNITS = {9001: 1.0, 9002: 0.3048, 9003: 1200 / 3937, 9036: 1000.0, 9096: 0.9144}


def sniff_las(head: bytes) -> bool:
    """True for a LAS or LAZ file (its signature ``LASF``)."""
    return head[:4] == b"LASF"


def sniff_ply(head: bytes) -> bool:
    """True for a PLY file (its first line ``ply``)."""
    return head[:4] in (b"ply\n", b"ply\r")


# -- options ------------------------------------------------------------------------------


def _options(
    cell: Any, height: Any, ground: Any, min_cluster: Any, origin: Any
) -> tuple[float, tuple[float, float], float | None, int, tuple[float, float]]:
    def num(v: Any, field: str) -> float:
        ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)
        if not ok or not math.isfinite(float(v)):
            raise InvalidInputError.of(field, repr(v), "must be a finite number")
        return float(v)

    c = num(cell, "cell")
    if c <= 0:
        raise InvalidInputError.of("cell", repr(cell), "must be > 0 (mm)")
    if not isinstance(height, (list, tuple)) or len(height) != 2:
        raise InvalidInputError.of("height", repr(height), "must be (z0, z1): the band above the ground, mm")
    h = (num(height[0], "height[0]"), num(height[1], "height[1]"))
    if not h[0] < h[1]:
        raise InvalidInputError.of("height", repr(height), "must be (z0, z1) with z0 < z1 (mm)")
    g = None if ground is None else num(ground, "ground")
    if isinstance(min_cluster, bool) or not isinstance(min_cluster, (int, np.integer)) or min_cluster < 1:
        raise InvalidInputError.of("min_cluster", repr(min_cluster), "must be an integer >= 1 (cells)")
    if origin is None:
        o = (0.0, 0.0)
    elif isinstance(origin, (list, tuple)) and len(origin) == 2:
        o = (num(origin[0], "origin[0]"), num(origin[1], "origin[1]"))
    else:
        raise InvalidInputError.of("origin", repr(origin), "must be (x, y) in the file's units")
    return c, h, g, int(min_cluster), o


# -- the raster ---------------------------------------------------------------------------


def rasterize(
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
    *,
    source: str,
    fmt: str,
    cell: float = DEFAULT_CELL,
    height: tuple[float, float] = DEFAULT_HEIGHT,
    ground: float | None = None,
    min_cluster: int = 1,
    warnings: list[str] | None = None,
) -> SceneParts:
    """The raster obstacle of points ``x, y, z`` (mm, finite; see the module doc)."""
    parts = SceneParts(source=source, format=fmt, warnings=list(warnings or []))
    n = int(x.size)
    if n == 0:
        raise SiteFileError(source, "points", "points", "0", "the file holds no points")
    lo = (float(x.min()), float(y.min()), float(z.min()))
    hi = (float(x.max()), float(y.max()), float(z.max()))
    for axis, a, b in zip("xyz", lo, hi, strict=True):
        if not (math.isfinite(a) and math.isfinite(b) and max(-a, b) <= MAX_COORDINATE):
            raise SiteFileError(
                source,
                "points",
                axis,
                f"{a:g}..{b:g} mm",
                f"coordinates must be finite and within {MAX_COORDINATE:g} mm: check the file's scales "
                "and offsets (or units), or subtract an origin",
            )
    estimated = ground is None
    if ground is None:
        k = int(GROUND_PERCENTILE / 100.0 * (n - 1))
        ground = float(np.partition(z, k)[k])
        parts.warnings.append(
            f"ground estimated at z = {ground:.1f} mm ({GROUND_PERCENTILE:g} % of the points lie "
            "below it); give ground for a sloping site"
        )
    z0, z1 = ground + height[0], ground + height[1]
    if not (math.isfinite(z0) and math.isfinite(z1)):
        raise InvalidInputError.of("ground", f"{ground:g}", "ground + height must be finite")
    band = (z >= z0) & (z <= z1)
    m = int(np.count_nonzero(band))
    if m == 0:
        raise SiteFileError(
            source,
            "points",
            "height",
            f"({height[0]:g}, {height[1]:g})",
            f"no point of the {n:,} lies in the band z = {z0:g}..{z1:g} mm (ground {ground:g} mm"
            f"{', estimated' if estimated else ''}; the points' z spans {lo[2]:g}..{hi[2]:g} mm): "
            "change height or ground",
        )
    parts.workspace = (lo[0], lo[1], hi[0], hi[1])
    bx, by = x[band], y[band]
    gx0, gy0 = math.floor(float(bx.min()) / cell), math.floor(float(by.min()) / cell)
    gx1, gy1 = math.floor(float(bx.max()) / cell), math.floor(float(by.max()) / cell)
    cols, rows = gx1 - gx0 + 1, gy1 - gy0 + 1
    if cols * rows > MAX_CELLS:
        raise SiteFileError(
            source,
            "points",
            "cell",
            f"{cell:g}",
            f"the points in the band span x {float(bx.min()):.6g}..{float(bx.max()):.6g}, "
            f"y {float(by.min()):.6g}..{float(by.max()):.6g} mm: {cols:,} x {rows:,} cells of {cell:g} mm, "
            f"over the limit of {MAX_CELLS:,}; give a larger cell or crop the cloud",
        )
    ix = np.floor(bx / cell).astype(np.int64) - gx0
    iy = np.floor(by / cell).astype(np.int64) - gy0
    # a point whose x / cell rounds onto the next integer still lies in that cell's closed square
    np.clip(ix, 0, cols - 1, out=ix)
    np.clip(iy, 0, rows - 1, out=iy)
    flat = np.zeros(rows * cols, dtype=bool)
    flat[iy * cols + ix] = True
    cells = flat.reshape(rows, cols)
    notes = [
        f"{m:,} of {n:,} points in the band z = {z0:g}..{z1:g} mm "
        f"(ground {ground:g} mm{', estimated' if estimated else ''}), binned at {cell:g} mm"
    ]
    if min_cluster > 1:
        removed, removed_cells = _drop_small_clusters(cells, min_cluster)
        if removed:
            text = f"{removed} clusters ({removed_cells} cells) of fewer than {min_cluster} cells removed"
            notes.append(text)
            parts.warnings.append(f"{text}")
    if not cells.any():
        parts.warnings.append("no occupied cell is left (every cluster was smaller than min_cluster)")
        return parts
    raster = Raster(cells, cell, (gx0 * cell, gy0 * cell), 0.0)
    prov = Provenance(source, fmt, f"cells {rows} x {cols}", note="; ".join(notes))
    # z above the ground, the frame of the structure's height band (the same --height)
    parts.obstacles.append(ImportedObstacle("raster", None, None, prov, raster=raster, z=height))
    return parts


def _drop_small_clusters(cells: np.ndarray, least: int) -> tuple[int, int]:
    """Clear (in place) the 8-connected clusters of fewer than ``least`` cells: ``(clusters, cells)``."""
    try:
        from scipy import ndimage
    except ImportError:
        raise InvalidInputError.of(
            "min_cluster", str(least), "needs the optional extra: pip install 'beadpath[scan]'"
        ) from None
    labels, _ = ndimage.label(cells, structure=np.ones((3, 3), dtype=bool))
    sizes = np.bincount(labels.ravel())
    small = sizes < least
    small[0] = False
    if not small.any():
        return 0, 0
    cells[small[labels]] = False
    return int(np.count_nonzero(small)), int(sizes[small].sum())


# -- LAS / LAZ ----------------------------------------------------------------------------


def load_las(
    path: str | Path,
    *,
    cell: float = DEFAULT_CELL,
    height: tuple[float, float] = DEFAULT_HEIGHT,
    ground: float | None = None,
    min_cluster: int = 1,
    units: str | None = None,
    origin: tuple[float, float] | None = None,
) -> SceneParts:
    """Read the LAS or LAZ scan ``path`` into one raster obstacle (see the module doc)."""
    c, h, g, mc, o = _options(cell, height, ground, min_cluster, origin)
    try:
        import laspy
    except ImportError:
        raise InvalidInputError.of(
            "format", "'las'", "needs the optional extra: pip install 'beadpath[scan]'"
        ) from None
    src = str(path)
    warns: list[str] = []
    _check_las_header(path, src)
    try:
        reader = laspy.open(path)
    except BaseException as exc:  # laspy's errors, ValueError, OSError, struct errors, lazrs panics
        _reraise_interrupts(exc)
        raise SiteFileError(
            src, "header", "file", repr(src), f"not a readable LAS/LAZ file ({exc})"
        ) from None
    with reader:
        header = reader.header
        n = int(header.point_count)
        if n > MAX_POINTS:
            raise SiteFileError(
                src,
                "header",
                "point_count",
                f"{n:,}",
                f"over the limit of {MAX_POINTS:,}; thin or split the scan",
            )
        scales, offsets = np.asarray(header.scales, float), np.asarray(header.offsets, float)
        if not (np.isfinite(scales).all() and np.isfinite(offsets).all() and (scales != 0).all()):
            raise SiteFileError(
                src,
                "header",
                "scales",
                f"{scales.tolist()} offsets {offsets.tolist()}",
                "must be finite, scales non-zero",
            )
        if not header.are_points_compressed:
            need = header.offset_to_point_data + n * header.point_format.size
            if os.path.getsize(path) < need:
                got = max(0, os.path.getsize(path) - header.offset_to_point_data) // header.point_format.size
                raise SiteFileError(
                    src,
                    "points",
                    "point_count",
                    f"{n:,}",
                    f"the file ends after {got:,} points (truncated?); write it again",
                )
        fxy, fz = _las_units(header, units, src, warns)
        kx, ky, kz = scales[0] * fxy, scales[1] * fxy, scales[2] * fz
        bx, by, bz = (offsets[0] - o[0]) * fxy, (offsets[1] - o[1]) * fxy, offsets[2] * fz
        xs: list[np.ndarray] = []
        ys: list[np.ndarray] = []
        zs: list[np.ndarray] = []
        read = 0
        try:
            for chunk in reader.chunk_iterator(max(1, min(_CHUNK, n))):
                xs.append(np.asarray(chunk.X) * kx + bx)
                ys.append(np.asarray(chunk.Y) * ky + by)
                zs.append(np.asarray(chunk.Z) * kz + bz)
                read += len(xs[-1])
        except BaseException as exc:  # lazrs panics are BaseExceptions
            _reraise_interrupts(exc)
            raise SiteFileError(
                src,
                f"points after {read:,}",
                "points",
                f"{n:,}",
                f"cannot read the points ({exc}); write the file again",
            ) from None
    if read < n:
        raise SiteFileError(
            src, "points", "point_count", f"{n:,}", f"the file ends after {read:,} points (truncated?)"
        )
    x, y, z = (np.concatenate(a) if len(a) > 1 else a[0] if a else np.zeros(0) for a in (xs, ys, zs))
    return rasterize(
        x, y, z, source=src, fmt="las", cell=c, height=h, ground=g, min_cluster=mc, warnings=warns
    )


def _reraise_interrupts(exc: BaseException) -> None:
    """Raise ``exc`` again when it is an interrupt, not a library's failure on a bad file."""
    if isinstance(exc, (KeyboardInterrupt, SystemExit, GeneratorExit)):
        raise exc


def _check_las_header(path: Path, src: str) -> None:
    """Refuse a LAS header whose counts cannot fit in the file (laspy would loop over them)."""
    size = os.path.getsize(path)
    with open(path, "rb") as fh:
        head = fh.read(375)

    def bad(field: str, value: Any, reason: str) -> SiteFileError:
        return SiteFileError(src, "header", field, value, reason + "; not a valid LAS/LAZ file (truncated?)")

    if len(head) < 227 or head[:4] != b"LASF":
        raise bad("file", f"{size} bytes", "too short for a LAS header or no LASF signature")
    major, minor = head[24], head[25]
    if major != 1 or minor > 4:
        raise bad("version", f"{major}.{minor}", "must be 1.0 to 1.4")
    header_size, to_points, n_vlrs = struct.unpack_from("<HII", head, 94)
    if header_size < 227 or header_size > size:
        raise bad("header_size", str(header_size), f"must be 227..{size} (the file's size)")
    if to_points < header_size or to_points > size:
        raise bad("offset_to_point_data", str(to_points), f"must be {header_size}..{size}")
    fmt_id, record = head[104] & 0x3F, struct.unpack_from("<H", head, 105)[0]
    if fmt_id >= len(_LAS_RECORD):
        raise bad("point_format", str(head[104]), "must be 0 to 10 (+128 compressed)")
    if not _LAS_RECORD[fmt_id] <= record <= _LAS_RECORD[fmt_id] + 1024:
        raise bad(
            "point_record_length", str(record), f"must be {_LAS_RECORD[fmt_id]}.. for point format {fmt_id}"
        )
    if n_vlrs * 54 > to_points - header_size:
        raise bad("number_of_vlrs", f"{n_vlrs:,}", f"more than fit before the points (at byte {to_points})")
    if minor >= 4:
        if len(head) < 375:
            raise bad("file", f"{size} bytes", "too short for a LAS 1.4 header")
        first_evlr, n_evlrs = struct.unpack_from("<QI", head, 235)
        if n_evlrs and (first_evlr > size or n_evlrs * 60 > size - first_evlr):
            raise bad("number_of_evlrs", f"{n_evlrs:,}", "more than fit in the file")
    if head[104] & 0x80:
        _check_laz_chunk_table(path, to_points, size, bad)


def _check_laz_chunk_table(path: Path, to_points: int, size: int, bad: Callable[..., SiteFileError]) -> None:
    """Refuse a LAZ chunk table that is not in the file or counts more chunks than it can hold
    (each chunk is at least a byte): lazrs would allocate its count first (tens of GB)."""
    with open(path, "rb") as fh:
        fh.seek(to_points)
        start = fh.read(8)
        if len(start) < 8:
            raise bad(
                "chunk_table_offset",
                "(missing)",
                f"the file ends at byte {size}, before the compressed points",
            )
        (table,) = struct.unpack("<q", start)
        if table == -1:  # written at the end (a streamed file): its offset is in the last 8 bytes
            return
        if not to_points + 8 <= table <= size - 8:
            raise bad(
                "chunk_table_offset", str(table), f"must be {to_points + 8}..{size - 8} (inside the file)"
            )
        fh.seek(table)
        version, chunks = struct.unpack("<II", fh.read(8))
    if version != 0:
        raise bad("chunk_table_version", str(version), "must be 0")
    if chunks > table - to_points - 8:
        raise bad(
            "number_of_chunks",
            f"{chunks:,}",
            f"more than fit in the {table - to_points - 8:,} bytes of points",
        )


def _las_units(header: Any, units: str | None, src: str, warns: list[str]) -> tuple[float, float]:
    """Millimetres per unit of the file's x, y and of its z: ``units`` when given, else the CRS's."""
    if units is not None:
        f = mm_per(units)
        return f, f
    found = _crs_units(header, src)
    if found is None:
        warns.append("no CRS with units in the file: coordinates taken as metres (give units otherwise)")
        return 1000.0, 1000.0
    return found


def _crs_units(header: Any, src: str) -> tuple[float, float] | None:
    try:
        import pyproj  # noqa: F401
    except ImportError:
        return _geokey_units(header, src)
    try:
        crs = header.parse_crs()
    except Exception:
        crs = None
    if crs is None:
        return _geokey_units(header, src, pyproj=True)
    if crs.is_geographic and not crs.is_projected:
        raise SiteFileError(
            src,
            "CRS",
            "crs",
            repr(crs.name),
            "a geographic CRS (degrees): reproject the scan to a metric CRS",
        )
    axes = crs.axis_info
    if not axes or not axes[0].unit_conversion_factor:
        return None
    fxy = 1000.0 * axes[0].unit_conversion_factor
    fz = 1000.0 * axes[2].unit_conversion_factor if len(axes) > 2 and axes[2].unit_conversion_factor else fxy
    return fxy, fz


def _geokey_units(header: Any, src: str, pyproj: bool = False) -> tuple[float, float] | None:
    """The units of the GeoTIFF keys' ``ProjLinearUnitsGeoKey``; ``None`` when the file has
    no CRS; an error when it has one whose units this cannot read (without pyproj, a CRS
    named by its EPSG code alone, or a WKT one)."""
    keys: dict[int, int] = {}
    wkt = False
    for vlr in header.vlrs:
        wkt = wkt or type(vlr).__name__ == "WktCoordinateSystemVlr"
        for key in getattr(vlr, "geo_keys", ()) or ():
            keys[int(key.id)] = int(key.value_offset)
    if keys.get(_GEOKEY_MODEL) == 2:
        raise SiteFileError(src, "CRS", "crs", "geographic", "a geographic CRS (degrees): reproject the scan")
    lin = keys.get(_GEOKEY_LINEAR)
    if lin not in _EPSG_UNITS:
        code = keys.get(_GEOKEY_PROJECTED)
        if wkt or (code and code != 32767):
            crs = f"EPSG:{code}" if code else "a WKT CRS"
            how = (
                "pyproj cannot read it" if pyproj else "reading it needs pyproj (pip install 'beadpath[geo]')"
            )
            raise InvalidInputError.of("units", "None", f"the file's CRS is {crs} and {how}: give units")
        return None
    fxy = 1000.0 * _EPSG_UNITS[lin]
    vert = keys.get(_GEOKEY_VERTICAL)
    return fxy, 1000.0 * _EPSG_UNITS[vert] if vert in _EPSG_UNITS else fxy


# -- PLY ----------------------------------------------------------------------------------


def load_ply(
    path: str | Path,
    *,
    cell: float = DEFAULT_CELL,
    height: tuple[float, float] = DEFAULT_HEIGHT,
    ground: float | None = None,
    min_cluster: int = 1,
    units: str | None = None,
    origin: tuple[float, float] | None = None,
) -> SceneParts:
    """Read the PLY file ``path`` (its vertices) into one raster obstacle (see the module doc)."""
    c, h, g, mc, o = _options(cell, height, ground, min_cluster, origin)
    src = str(path)
    warns: list[str] = []
    if units is None:
        f = 1000.0
        warns.append("PLY has no units: coordinates taken as metres (give units otherwise)")
    else:
        f = mm_per(units)
    pts, others = read_ply(path)
    if others:
        warns.append(f"skipped {', '.join(others)}: only the vertices are binned")
    x = (pts[:, 0] - o[0]) * f
    y = (pts[:, 1] - o[1]) * f
    z = pts[:, 2] * f
    return rasterize(
        x, y, z, source=src, fmt="ply", cell=c, height=h, ground=g, min_cluster=mc, warnings=warns
    )


def read_ply(path: str | Path) -> tuple[np.ndarray, list[str]]:
    """The ``(n, 3)`` float64 ``x, y, z`` of the PLY file's ``vertex`` element and the
    other elements skipped (``"12 face"``); :class:`SiteFileError` for a bad file."""
    src = str(path)
    with open(path, "rb") as fh:
        fmt, elements, data_at = _ply_header(fh, src)
        vi = next((i for i, e in enumerate(elements) if e[0] == "vertex"), None)
        if vi is None:
            raise SiteFileError(
                src, "header", "element", "vertex", "missing: a point cloud needs a vertex element"
            )
        _, count, props, line = elements[vi]
        names = [p[0] for p in props]
        for axis in "xyz":
            if axis not in names:
                raise SiteFileError(
                    src, f"header line {line}", "vertex property", axis, "missing (x, y, z needed)"
                )
        if count > MAX_POINTS:
            raise SiteFileError(
                src,
                f"header line {line}",
                "element vertex",
                f"{count:,}",
                f"over the limit of {MAX_POINTS:,} points",
            )
        others = [f"{e[1]} {e[0]}" for e in elements if e[0] != "vertex" and e[1]]
        fh.seek(data_at)
        if fmt is None:
            for e in elements[:vi]:
                _skip_ascii(fh, e, src)
            pts = _ascii_vertices(fh, count, props, line, src)
        else:
            for e in elements[:vi]:
                _skip_binary(fh, e, fmt, src)
            pts = _binary_vertices(fh, count, props, fmt, line, src)
    bad = ~np.isfinite(pts).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        j = int(np.flatnonzero(~np.isfinite(pts[i]))[0])
        raise SiteFileError(
            src,
            f"vertex {i}",
            "xyz"[j],
            repr(float(pts[i, j])),
            f"every coordinate must be finite ({int(bad.sum())} vertices are not); remove them",
        )
    return pts, others


_Element = tuple[
    str, int, list[tuple[str, str, str | None]], int
]  # name, count, (name, type, list count type), line


def _ply_header(fh: Any, src: str) -> tuple[str | None, list[_Element], int]:
    """The format's byte order (``None`` for ascii), the elements and where the data starts."""
    head = fh.read(_MAX_PLY_HEADER)
    end = head.find(b"end_header")
    if not head.startswith((b"ply\n", b"ply\r")):
        raise SiteFileError(
            src, "line 1", "signature", repr(head[:8]), "not a PLY file (must start with 'ply')"
        )
    if end < 0:
        raise SiteFileError(src, "header", "end_header", "missing", "the header never ends (truncated?)")
    nl = head.find(b"\n", end)
    if nl < 0:
        raise SiteFileError(
            src, "header", "end_header", "no newline", "the file ends in its header (truncated?)"
        )
    try:
        lines = head[:end].decode("ascii").splitlines()
    except UnicodeDecodeError:
        raise SiteFileError(src, "header", "header", "non-ASCII", "a PLY header is ASCII text") from None
    fmt: str | None = "?"
    elements: list[_Element] = []
    for no, raw in enumerate(lines[1:], start=2):
        words = raw.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        where = f"header line {no}"
        if words[0] == "format":
            if len(words) < 2 or words[1] not in _PLY_FORMATS:
                raise SiteFileError(
                    src, where, "format", repr(raw), f"must be one of {', '.join(_PLY_FORMATS)}"
                )
            fmt = _PLY_FORMATS[words[1]]
        elif words[0] == "element":
            if len(words) != 3 or not words[2].isdigit():
                raise SiteFileError(src, where, "element", repr(raw), "must read 'element NAME COUNT'")
            elements.append((words[1], int(words[2]), [], no))
        elif words[0] == "property":
            if not elements:
                raise SiteFileError(src, where, "property", repr(raw), "comes before any element")
            if len(words) == 5 and words[1] == "list" and words[2] in _PLY_TYPES and words[3] in _PLY_TYPES:
                elements[-1][2].append((words[4], _PLY_TYPES[words[3]], _PLY_TYPES[words[2]]))
            elif len(words) == 3 and words[1] in _PLY_TYPES:
                elements[-1][2].append((words[2], _PLY_TYPES[words[1]], None))
            else:
                raise SiteFileError(
                    src, where, "property", repr(raw), "must read 'property TYPE NAME' (or a list)"
                )
        else:
            raise SiteFileError(src, where, "keyword", repr(words[0]), "not a PLY header keyword")
    if fmt == "?":
        raise SiteFileError(src, "header", "format", "missing", "a PLY header must give its format")
    return fmt, elements, nl + 1


def _skip_ascii(fh: Any, element: _Element, src: str) -> None:
    for i in range(element[1]):
        if not fh.readline():
            raise SiteFileError(
                src, f"{element[0]} {i}", element[0], "missing", "the file ends early (truncated?)"
            )


def _skip_binary(fh: Any, element: _Element, order: str, src: str) -> None:
    name, count, props, _ = element
    if all(p[2] is None for p in props):
        size = count * sum(np.dtype(p[1]).itemsize for p in props)
        fh.seek(size, os.SEEK_CUR)
        return
    for i in range(count):  # an element with lists before the vertices (rare): item by item
        for _, vtype, ctype in props:
            if ctype is None:
                k, t = 1, vtype
            else:
                raw = fh.read(np.dtype(ctype).itemsize)
                if len(raw) < np.dtype(ctype).itemsize:
                    raise SiteFileError(
                        src, f"{name} {i}", name, "missing", "the file ends early (truncated?)"
                    )
                k, t = int(np.frombuffer(raw, order + ctype)[0]), vtype
            fh.seek(k * np.dtype(t).itemsize, os.SEEK_CUR)


def _binary_vertices(fh: Any, count: int, props: list[Any], order: str, line: int, src: str) -> np.ndarray:
    if any(p[2] is not None for p in props):
        lists = ", ".join(p[0] for p in props if p[2] is not None)
        raise SiteFileError(
            src,
            f"header line {line}",
            "vertex property",
            lists,
            "list properties of vertices are not read; drop them",
        )
    dtype = np.dtype([(f"p{i}_{p[0]}", order + p[1]) for i, p in enumerate(props)])
    start = fh.tell()
    have = os.fstat(fh.fileno()).st_size - start
    if have < count * dtype.itemsize:
        raise SiteFileError(
            src,
            f"vertex {have // dtype.itemsize}",
            "element vertex",
            f"{count:,}",
            f"the file ends after {have // dtype.itemsize:,} vertices (truncated?); write it again",
        )
    rec = np.fromfile(fh, dtype=dtype, count=count)
    names = [p[0] for p in props]
    return np.column_stack([rec[f"p{names.index(a)}_{a}"].astype(np.float64) for a in "xyz"])


def _ascii_vertices(fh: Any, count: int, props: list[Any], line: int, src: str) -> np.ndarray:
    if any(p[2] is not None for p in props):
        lists = ", ".join(p[0] for p in props if p[2] is not None)
        raise SiteFileError(
            src,
            f"header line {line}",
            "vertex property",
            lists,
            "list properties of vertices are not read; drop them",
        )
    k = len(props)
    names = [p[0] for p in props]
    cols = [names.index(a) for a in "xyz"]
    lines = []
    for i in range(count):
        text = fh.readline()
        if not text:
            raise SiteFileError(
                src,
                f"vertex {i}",
                "element vertex",
                f"{count:,}",
                f"the file ends after {i:,} vertices (truncated?)",
            )
        lines.append(text)
    tokens = b" ".join(lines).split()
    if len(tokens) != count * k:
        bad = next((i for i, t in enumerate(lines) if len(t.split()) != k), 0)
        raise SiteFileError(
            src,
            f"vertex {bad}",
            "values",
            repr(lines[bad][:60].decode("ascii", "replace")),
            f"must be {k} numbers ({', '.join(names)})",
        )
    try:
        values = np.array(tokens).astype(np.float64).reshape(count, k)
    except ValueError:
        bad = next(i for i, t in enumerate(lines) if not _all_numbers(t))
        raise SiteFileError(
            src,
            f"vertex {bad}",
            "values",
            repr(lines[bad][:60].decode("ascii", "replace")),
            "must be numbers",
        ) from None
    return np.ascontiguousarray(values[:, cols])


def _all_numbers(line: bytes) -> bool:
    try:
        [float(t) for t in line.split()]
    except ValueError:
        return False
    return True
