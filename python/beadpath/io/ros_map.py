"""ROS map_server occupancy maps: a ``map.yaml`` and its PGM or PNG image, as one raster obstacle.

The YAML (read with the safe reader of :mod:`beadpath.io.text`) names the ``image``
(a path relative to the YAML file, or absolute), its ``resolution`` (metres per cell)
and ``origin`` ``[x, y, yaw]`` (metres, radians: the pose of the image's lower-left
pixel, the grid rotated counter-clockwise by ``yaw`` about it), and how pixel values
are read: ``negate``, ``occupied_thresh``, ``free_thresh`` and ``mode`` (``trinary``,
the default, ``scale`` or ``raw``). Pixels are read as map_server reads them:

- the pixel value ``v`` is the mean of its channels (an RGB image is averaged; in
  ``trinary`` mode an alpha channel is averaged in too, in ``scale`` and ``raw`` it is
  not); ``negate`` replaces ``v`` by ``255 - v``;
- ``trinary`` and ``scale``: ``p = (255 - v) / 255``; occupied if ``p >
  occupied_thresh``, free if ``p < free_thresh``; in between, ``trinary`` says unknown
  and ``scale`` a graded occupancy (unknown where the pixel is fully transparent), which
  beadpath counts as occupied (some chance of an obstacle above the free threshold);
- ``raw``: ``v`` (truncated to an integer) is the occupancy value itself: 0..100 a
  percentage (free if ``v / 100 < free_thresh``, else occupied), above 100 unknown (255
  is ROS's -1).

Unknown cells are obstacles unless ``unknown="free"``. The result is ONE raster
obstacle (the image's top row is the raster's last row) and the workspace is the map's
rectangle (its bounding box when the map is rotated). ``units`` overrides the YAML's
metres, ``origin`` ``(x, y)`` (in those units) is subtracted from every position, and
``crop=True`` keeps only the rows and columns between the outermost known (free or
occupied) cells.
"""

from __future__ import annotations

import math
import re
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from beadpath.errors import InvalidInputError, SiteFileError
from beadpath.io.model import ImportedObstacle, Provenance, Raster, SceneParts
from beadpath.io.text import load_yaml
from beadpath.io.units import mm_per

__all__ = ["MAX_CELLS", "MODES", "classify", "load_ros_map", "sniff_ros_map"]

#: The most cells (pixels) of a map image read.
MAX_CELLS = 10**8
#: The pixel modes of map_server.
MODES: tuple[str, ...] = ("trinary", "scale", "raw")
#: Cell classes of :func:`classify`.
FREE, OCCUPIED, UNKNOWN = 0, 1, 2

_KEY = re.compile(rb"^[\"']?(image|resolution|origin)[\"']?\s*:", re.MULTILINE)
_DEFAULT_OCCUPIED, _DEFAULT_FREE = 0.65, 0.196
# Pillow modes read as they are, and those converted first
_DIRECT = {"L": (1, False), "LA": (2, True), "RGB": (3, False), "RGBA": (4, True)}
_CONVERT = {"1": "L", "P": None, "PA": "RGBA", "La": "LA", "RGBa": "RGBA", "RGBX": "RGB"}


def sniff_ros_map(head: bytes) -> bool:
    """True when the first bytes read like a map_server ``map.yaml``: top-level keys
    ``image``, ``resolution`` and ``origin``."""
    return {m.group(1) for m in _KEY.finditer(head)} == {b"image", b"resolution", b"origin"}


def load_ros_map(
    path: str | Path,
    *,
    unknown: str = "obstacle",
    units: str | None = None,
    origin: tuple[float, float] | None = None,
    crop: bool = False,
) -> SceneParts:
    """Read the map_server map ``path`` (its YAML; see the module doc) into one raster obstacle."""
    if unknown not in ("obstacle", "free"):
        raise InvalidInputError.of("unknown", repr(unknown), "must be 'obstacle' or 'free'")
    if not isinstance(crop, bool):
        raise InvalidInputError.of("crop", repr(crop), "must be true or false")
    mm = 1000.0 if units is None else mm_per(units)
    shift = _shift(origin)
    path = Path(path)
    src = str(path)
    meta = load_yaml(path, "map", SiteFileError_for(src))
    if not isinstance(meta, dict):
        raise SiteFileError(
            src, "", "map", type(meta).__name__, "must be a mapping with image, resolution, origin"
        )
    parts = SceneParts(source=src, format="ros")
    spec = _spec(meta, src, parts)
    image = _image_path(path, meta.get("image"), src)
    (sums, n), alpha = _pixels(image, src, meta["image"], spec["mode"])
    cls = classify(
        sums, n, alpha, **{k: spec[k] for k in ("mode", "negate", "occupied_thresh", "free_thresh")}
    )
    rows, cols = cls.shape
    res = spec["resolution"] * mm
    if not res * max(rows, cols) < 1e12:
        raise SiteFileError(
            src,
            "resolution",
            "resolution",
            repr(meta["resolution"]),
            f"a {cols} x {rows} map would span {res * max(rows, cols) / 1000:.3g} m; give metres per cell",
        )
    ox, oy, yaw = spec["origin"]
    x0, y0 = ox * mm - shift[0], oy * mm - shift[1]
    known = cls != UNKNOWN
    n_unknown = int(cls.size - np.count_nonzero(known))
    if crop:
        rs, cs = np.flatnonzero(known.any(axis=1)), np.flatnonzero(known.any(axis=0))
        if rs.size == 0:
            raise SiteFileError(src, "image", "crop", "True", "every cell is unknown: nothing to crop to")
        cls = cls[rs[0] : rs[-1] + 1, cs[0] : cs[-1] + 1]
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = cs[0] * res, rs[0] * res
        x0, y0 = x0 + dx * c - dy * s, y0 + dx * s + dy * c
        parts.warnings.append(
            f"cropped to the known cells: raster rows {rs[0]}..{rs[-1]}, "
            f"columns {cs[0]}..{cs[-1]} of {rows} x {cols}"
        )
        rows, cols = cls.shape
    occupied = cls == OCCUPIED if unknown == "free" else cls != FREE
    n_unknown_kept = int(np.count_nonzero(cls == UNKNOWN))
    raster = Raster(np.ascontiguousarray(occupied), res, (x0, y0), yaw)
    xa, ya, xb, yb = raster.bounds()
    parts.workspace = (float(xa), float(ya), float(xb), float(yb))
    if yaw != 0.0:
        parts.warnings.append(f"the map is rotated by {yaw:g} rad: the workspace is its bounding box")
    notes = [f"{spec['mode']} map of {cols} x {rows} cells at {res:g} mm"]
    if n_unknown_kept:
        notes.append(f"{n_unknown_kept} unknown cells {'free' if unknown == 'free' else 'obstacles'}")
    elif n_unknown and crop:
        notes.append(f"{n_unknown} unknown cells cropped off")
    prov = Provenance(src, "ros", f"cells {rows} x {cols} of {meta['image']}", note="; ".join(notes))
    if not occupied.any():
        parts.warnings.append("no occupied cells: the map is all free")
    else:
        parts.obstacles.append(ImportedObstacle("raster", None, None, prov, raster=raster))
    return parts


def classify(
    sums: np.ndarray,
    n: int,
    alpha: np.ndarray | None = None,
    *,
    mode: str = "trinary",
    negate: bool = False,
    occupied_thresh: float = _DEFAULT_OCCUPIED,
    free_thresh: float = _DEFAULT_FREE,
) -> np.ndarray:
    """The class (``FREE``, ``OCCUPIED``, ``UNKNOWN``, ``uint8``) of each pixel, rows
    flipped (row 0 = the image's bottom row): ``sums`` holds the sum of the ``n`` channels
    map_server averages per pixel (image rows top first), ``alpha`` the alpha channel
    (used in ``scale`` mode)."""
    # one class per possible channel sum: map_server's double arithmetic, exactly, and fast
    avg = np.arange(255 * n + 1, dtype=np.float64) / float(n)
    if negate:
        avg = 255.0 - avg
    graded_lut = None
    if mode == "raw":
        v = np.floor(avg)
        lut = np.where(v > 100, UNKNOWN, np.where(v / 100.0 < free_thresh, FREE, OCCUPIED))
    else:
        occ = (255.0 - avg) / 255.0
        lut = np.where(occ > occupied_thresh, OCCUPIED, np.where(occ < free_thresh, FREE, UNKNOWN))
        if mode == "scale":
            graded_lut = lut == UNKNOWN
    cls = lut.astype(np.uint8)[sums]
    if graded_lut is not None:
        # scale: between the thresholds is a graded occupancy, unknown only where transparent
        graded = graded_lut[sums]
        if alpha is not None:
            graded &= alpha != 0
        cls[graded] = OCCUPIED
    return cls[::-1]


def SiteFileError_for(source: str) -> type[InvalidInputError]:  # noqa: N802 (a class factory)
    """A subclass of :class:`SiteFileError` that :func:`load_yaml` can raise with ``.of``."""

    class _MapFileError(SiteFileError):
        def __init__(self, message: str, *, field: Any = None, value: Any = None, reason: Any = None) -> None:
            if message:  # the reader's own message (it names the file and the line)
                InvalidInputError.__init__(self, message, field=field, value=value, reason=reason)
                self.source, self.item = source, ""
            else:
                SiteFileError.__init__(self, source, "", field or "map", value, reason or "")

        @classmethod
        def of(cls, field: str, value: str, reason: str) -> InvalidInputError:
            return cls("", field=field, value=value, reason=reason)

    return _MapFileError


def _shift(origin: Any) -> tuple[float, float]:
    if origin is None:
        return (0.0, 0.0)
    ok = isinstance(origin, (list, tuple)) and len(origin) == 2
    if ok:
        try:
            xy = (float(origin[0]), float(origin[1]))
        except (TypeError, ValueError):
            ok = False
    if not ok or not all(math.isfinite(v) for v in xy):
        raise InvalidInputError.of("origin", repr(origin), "must be (x, y): two finite numbers")
    return xy


def _number(meta: dict[str, Any], key: str, src: str, default: float | None, lo: float, hi: float) -> float:
    value = meta.get(key, default)
    if key not in meta and default is None:
        raise SiteFileError(src, key, key, "missing", f"a map.yaml must give {key}")
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or not lo <= value <= hi:
        raise SiteFileError(src, key, key, repr(value), f"must be a number in [{lo:g}, {hi:g}]")
    return float(value)


def _spec(meta: dict[str, Any], src: str, parts: SceneParts) -> dict[str, Any]:
    """The YAML's fields, checked: the keyword arguments of :func:`classify`."""
    if "image" not in meta:
        raise SiteFileError(src, "image", "image", "missing", "a map.yaml must name its image file")
    res = _number(meta, "resolution", src, None, 0.0, 1000.0)
    if not res >= 1e-6:
        raise SiteFileError(
            src,
            "resolution",
            "resolution",
            repr(meta["resolution"]),
            "must be >= 1e-6 (metres per cell; give units for other units)",
        )
    org = meta.get("origin")
    if org is None:
        raise SiteFileError(src, "origin", "origin", "missing", "a map.yaml must give origin [x, y, yaw]")
    good = isinstance(org, list) and len(org) in (2, 3)
    good = good and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in org)
    if not good or not all(math.isfinite(v) for v in org) or max(abs(v) for v in org[:2]) > 1e9:
        raise SiteFileError(
            src, "origin", "origin", repr(org), "must be [x, y, yaw]: finite numbers (m, rad)"
        )
    if len(org) == 2:
        parts.warnings.append("origin has no yaw: 0 used")
    neg = meta.get("negate", 0)
    if neg not in (0, 1) or (not isinstance(neg, (bool, int))):
        raise SiteFileError(src, "negate", "negate", repr(neg), "must be 0 or 1 (or true / false)")
    mode = meta.get("mode", "trinary")
    if mode not in MODES:
        raise SiteFileError(src, "mode", "mode", repr(mode), f"must be one of {', '.join(MODES)}")
    for key, default in (("occupied_thresh", _DEFAULT_OCCUPIED), ("free_thresh", _DEFAULT_FREE)):
        if key not in meta:
            parts.warnings.append(f"no {key}: map_server's usual {default} used")
    occ = _number(meta, "occupied_thresh", src, _DEFAULT_OCCUPIED, 0.0, 1.0)
    free = _number(meta, "free_thresh", src, _DEFAULT_FREE, 0.0, 1.0)
    if free > occ:
        raise SiteFileError(
            src,
            "free_thresh",
            "free_thresh",
            repr(meta.get("free_thresh", free)),
            f"must not exceed occupied_thresh ({occ:g})",
        )
    return {
        "resolution": res,
        "origin": (float(org[0]), float(org[1]), float(org[2]) if len(org) == 3 else 0.0),
        "mode": mode,
        "negate": bool(neg),
        "occupied_thresh": occ,
        "free_thresh": free,
    }


def _image_path(yaml_path: Path, name: Any, src: str) -> Path:
    if not isinstance(name, str) or not name.strip():
        raise SiteFileError(src, "image", "image", repr(name), "must be the image file's path (PGM or PNG)")
    p = Path(name)
    if not p.is_absolute():
        p = yaml_path.parent / p
    if not p.is_file():
        raise SiteFileError(
            src,
            "image",
            "image",
            repr(name),
            f"no such file ({p}); put the image beside the YAML or give its path relative to the YAML",
        )
    return p


def _pixels(image: Path, src: str, name: str, mode: str) -> tuple[tuple[np.ndarray, int], np.ndarray | None]:
    """``((sums, n), alpha)``: per pixel the sum of the ``n`` channels map_server averages
    (``uint16``, image rows top first) and the alpha channel (``None`` when there is none)."""
    from PIL import Image

    def bad(reason: str) -> SiteFileError:
        return SiteFileError(src, f"image {name!r}", "image", repr(name), reason)

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            img = Image.open(image)
            w, h = img.size
            if w * h > MAX_CELLS or w == 0 or h == 0:
                raise bad(
                    f"{w} x {h} pixels: must have 1 to {MAX_CELLS:,} pixels; crop or downsample the map"
                )
            pil_mode = img.mode
            if pil_mode not in _DIRECT:
                if pil_mode not in _CONVERT:
                    raise bad(f"pixel mode {pil_mode} is not read (save the map as 8-bit grey, RGB or RGBA)")
                target = _CONVERT[pil_mode]
                if target is None:  # palette: with or without transparency
                    target = "RGBA" if "transparency" in img.info else "RGB"
                img = img.convert(target)
            arr = np.asarray(img)
    except SiteFileError:
        raise
    except (OSError, ValueError, SyntaxError, Image.DecompressionBombError) as exc:
        raise bad(f"cannot read the image ({exc}); write it again (truncated or not an image?)") from None
    n, has_alpha = _DIRECT[img.mode]
    if arr.ndim == 2:
        return (arr, 1), None
    alpha = arr[..., -1] if has_alpha else None
    if mode == "trinary" or not has_alpha:
        # map_server: trinary averages the alpha channel in with the colours
        return (arr.sum(axis=2, dtype=np.uint16), n), alpha
    return (arr[..., :-1].sum(axis=2, dtype=np.uint16), n - 1), alpha
