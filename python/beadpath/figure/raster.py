"""A :class:`~beadpath.figure.marks.Drawing` written as PNG with Pillow.

Pillow's polygons, lines and ellipses are not antialiased, so the marks are drawn on a
canvas :data:`SUPERSAMPLE` times the page's size and reduced by the mean of each block
(:meth:`PIL.Image.Image.reduce`: each pixel the share of it the marks cover; a Lanczos
filter would ring at the edges and cost more); the texts are drawn afterwards at the
final size (FreeType antialiases them itself), in Pillow's built-in font (Aileron,
:func:`PIL.ImageFont.load_default`).

An opaque layer is drawn straight onto the canvas. A translucent one (or one with holes)
is drawn into a greyscale mask of its own extent with its opacity as the mask's value,
then its colour is painted through the mask, tile by tile where the mask holds something:
overlapping marks of one layer do not add up, as in the SVG's groups. Round caps and
joins are discs at a stroke's points.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from beadpath.figure.marks import Area, Discs, Drawing, Layer, Picture, Stroke, Text

__all__ = ["SUPERSAMPLE", "dashes", "render", "write_png"]

#: How many times larger than the page the marks are drawn before the reduction (3 looked
#: the same at twice the cost: the canvas is most of the figure's time).
SUPERSAMPLE = 2
#: Side (canvas pixels) of the tiles a translucent layer is painted by (empty ones skipped).
TILE = 192


def dashes(points: np.ndarray, pattern: Sequence[float], closed: bool = False) -> list[np.ndarray]:
    """The drawn pieces of the line through ``points`` ((n, 2)) under a dash ``pattern``
    (on, off, on, off, ... lengths, repeated from the line's start)."""
    pts = np.asarray(points, np.float64).reshape(-1, 2)
    if closed and len(pts) > 1:
        pts = np.vstack((pts, pts[:1]))
    period = float(sum(pattern))
    if len(pts) < 2 or len(pattern) < 2 or len(pattern) % 2 or period <= 0:
        return [pts]
    seg = np.hypot(*np.diff(pts, axis=0).T)
    at = np.concatenate(([0.0], np.cumsum(seg)))
    total = float(at[-1])
    out: list[np.ndarray] = []
    s, k = 0.0, 0
    while s < total:
        on, off = pattern[k], pattern[k + 1]
        e = min(s + on, total)
        if on > 0:
            inner = pts[1:-1][(at[1:-1] > s) & (at[1:-1] < e)]
            out.append(np.asarray([_along(pts, at, s), *inner, _along(pts, at, e)], np.float64))
        s += on + off
        k = (k + 2) % len(pattern)
    return out


def _along(pts: np.ndarray, at: np.ndarray, s: float) -> np.ndarray:
    return np.array([np.interp(s, at, pts[:, 0]), np.interp(s, at, pts[:, 1])])


@cache
def _font(size: int) -> Any:
    """Pillow's built-in font at ``size`` pixels, laid out by its basic engine (the
    labels are short and left to right: no shaping needed, a fifth of the time)."""

    return _base_font().font_variant(size=size)


@cache
def _base_font() -> Any:
    from PIL import ImageFont

    return ImageFont.load_default(size=10).font_variant(layout_engine=ImageFont.Layout.BASIC)


def _bounds(lay: Layer) -> tuple[float, float, float, float] | None:
    """The extent of a layer's marks (pixels), strokes and discs included."""
    lo, hi = np.full(2, np.inf), np.full(2, -np.inf)
    for m in lay.marks:
        if isinstance(m, Area):
            pts, grow = (np.vstack(m.rings) if m.rings else np.zeros((0, 2))), 0.0
        elif isinstance(m, Stroke):
            pts, grow = m.points, m.width / 2
        elif isinstance(m, Discs):
            pts, grow = m.xy, float(np.max(m.r)) if len(m.r) else 0.0
        else:
            rows, cols = m.rgba.shape[:2]
            a, b, c, d, e, f = m.matrix
            uv = np.array([[0, 0], [cols, 0], [0, rows], [cols, rows]], np.float64)
            pts = np.column_stack((a * uv[:, 0] + b * uv[:, 1] + c, d * uv[:, 0] + e * uv[:, 1] + f))
            grow = 0.0
        pts = np.asarray(pts, np.float64).reshape(-1, 2)
        if len(pts):
            lo = np.minimum(lo, pts.min(axis=0) - grow - 1)
            hi = np.maximum(hi, pts.max(axis=0) + grow + 1)
    if not np.all(np.isfinite(lo)):
        return None
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


def _draw_layer(img: Any, lay: Layer, k: int, origin: tuple[int, int]) -> None:
    """Draw ``lay`` onto ``img``, a canvas whose pixel (0, 0) is canvas pixel ``origin``
    of the page at ``k`` times its size (the canvas cuts what lies outside it)."""
    from PIL import Image, ImageChops, ImageDraw

    holes = any(isinstance(m, Area) and len(m.rings) > 1 for m in lay.marks)
    pictures = [m for m in lay.marks if isinstance(m, Picture)]
    colour = tuple(round(c * 255) for c in lay.colour[:3])
    width, height = img.size
    if lay.colour[3] >= 1 and not holes:  # opaque: drawn straight onto the canvas
        ox, oy, ex, ey = 0, 0, width, height
        target, value = img, colour
    else:  # through a mask of the layer's extent, its opacity as the mask's value
        box = _bounds(lay)
        if box is None:
            return
        ox, oy = max(0, math.floor(box[0] * k) - origin[0]), max(0, math.floor(box[1] * k) - origin[1])
        ex, ey = min(width, math.ceil(box[2] * k) - origin[0]), min(height, math.ceil(box[3] * k) - origin[1])
        if ex <= ox or ey <= oy:
            return
        target, value = Image.new("L", (ex - ox, ey - oy), 0), max(1, round(255 * lay.colour[3]))
    size = target.size
    draw = ImageDraw.Draw(target)
    off = np.array([ox + origin[0], oy + origin[1]], np.float64)

    def px(xy: np.ndarray) -> list[tuple[float, float]]:
        return [tuple(p) for p in (np.asarray(xy, np.float64).reshape(-1, 2) * k - off).tolist()]

    def disc(cx: float, cy: float, r: float) -> None:
        draw.ellipse((cx - r, cy - r, cx + r, cy + r), fill=value)

    for m in lay.marks:
        if isinstance(m, Area):
            rings = [px(r) for r in m.rings if len(r) >= 3]
            if len(rings) == 1:
                draw.polygon(rings[0], fill=value)
            elif rings:
                own = Image.new("1", size, 0)  # even-odd: each ring flips what it covers
                for ring in rings:
                    one = Image.new("1", size, 0)
                    ImageDraw.Draw(one).polygon(ring, fill=1)
                    own = ImageChops.logical_xor(own, one)
                target = ImageChops.lighter(target, own.convert("L").point(lambda v: value if v else 0))
                draw = ImageDraw.Draw(target)
        elif isinstance(m, Stroke):
            pieces = [m.points] if m.dash is None else dashes(m.points, m.dash, closed=m.closed)
            w = max(1.0, m.width * k)
            for piece in pieces:
                pts = px(piece)
                if m.closed and m.dash is None and len(pts) > 2:
                    pts = [*pts, pts[0]]
                if len(pts) > 1:
                    draw.line(pts, fill=value, width=max(1, round(w)))
                if w > 2:
                    for x, y in pts:
                        disc(x, y, w / 2)
        elif isinstance(m, Discs):
            for (x, y), r in zip(px(m.xy), np.asarray(m.r, np.float64).reshape(-1) * k, strict=True):
                disc(x, y, max(r, 0.5))
    if target is not img:  # painted tile by tile, only where the mask holds something
        for ty in range(0, ey - oy, TILE):
            for tx in range(0, ex - ox, TILE):
                box = (tx, ty, min(tx + TILE, ex - ox), min(ty + TILE, ey - oy))
                tile = target.crop(box)
                if tile.getbbox() is not None:
                    img.paste(colour, (ox + box[0], oy + box[1], ox + box[2], oy + box[3]), tile)
    for pic in pictures:
        _paste_picture(img, pic, k, origin)


def _paste_picture(img: Any, pic: Picture, k: int, origin: tuple[int, int]) -> None:
    """Paste ``pic`` (nearest pixels) onto ``img`` (canvas pixel (0, 0) at ``origin``)."""
    from PIL import Image

    a, b, c, d, e, f = pic.matrix
    # Pillow maps each output pixel's centre through the coefficients (continuous
    # coordinates both sides): canvas (X, Y) -> page ((X + ox) / k, ...) -> image (u, v)
    inv = np.linalg.inv(np.array([[a, b, c], [d, e, f], [0.0, 0.0, 1.0]]))
    to_page = np.array([[1 / k, 0, origin[0] / k], [0, 1 / k, origin[1] / k], [0, 0, 1]])
    coeffs = tuple(float(v) for v in (inv @ to_page)[:2].reshape(-1))
    src = Image.fromarray(np.ascontiguousarray(pic.rgba, np.uint8), "RGBA")
    placed = src.transform(img.size, Image.Transform.AFFINE, coeffs, resample=Image.Resampling.NEAREST)
    img.paste(placed.convert("RGB"), (0, 0), placed.getchannel("A"))


def _draw_text(img: Any, draw: Any, t: Text) -> None:
    from PIL import Image, ImageDraw

    font = _font(max(1, round(t.size)))
    anchor = {"start": "l", "middle": "m", "end": "r"}[t.align] + {
        "baseline": "s", "top": "t", "middle": "m", "bottom": "d"
    }[t.valign]  # fmt: skip
    fill = (*(round(c * 255) for c in t.colour[:3]), round(255 * t.colour[3]))
    if t.rotate:
        left, tp, r, bt = draw.textbbox((0, 0), t.text, font=font, anchor=anchor)
        tile = Image.new("L", (math.ceil(r - left) + 2, math.ceil(bt - tp) + 2), 0)
        ImageDraw.Draw(tile).text((1 - left, 1 - tp), t.text, font=font, anchor=anchor, fill=255)
        turned = tile.rotate(t.rotate, expand=True)
        # the anchor's place in the turned tile (rotation by 90 degrees counter-clockwise)
        ax, ay = 1 - left, 1 - tp
        if t.rotate == 90:
            ax, ay = ay, tile.size[0] - ax
        img.paste(fill[:3], (round(t.x - ax), round(t.y - ay)), turned)
        return
    if t.box:
        left, tp, r, bt = draw.textbbox((t.x, t.y), t.text, font=font, anchor=anchor)
        box = (left - 1.5, tp - 1.5, r + 1.5, bt + 1.5)
        draw.rounded_rectangle(box, radius=1.5, fill=(255, 255, 255, 178))
    draw.text((t.x, t.y), t.text, font=font, anchor=anchor, fill=fill)


def render(d: Drawing) -> Any:
    """``d`` as a Pillow RGB image of ``d.width`` x ``d.height`` pixels: the clipped
    layers, the page outside the clip box made white again (what they drew past it is
    cut), the other layers above them, all reduced by :data:`SUPERSAMPLE` (each pixel
    the mean of its k x k block: the share of it a mark covers), then the texts."""
    from PIL import Image, ImageDraw

    k = SUPERSAMPLE
    page = Image.new("RGB", (d.width * k, d.height * k), "white")
    for lay in d.layers:
        if lay.clip:
            _draw_layer(page, lay, k, (0, 0))
    x0, y0 = max(0, math.floor(d.clip[0] * k)), max(0, math.floor(d.clip[1] * k))
    x1, y1 = min(page.width, math.ceil(d.clip[2] * k)), min(page.height, math.ceil(d.clip[3] * k))
    white = ImageDraw.Draw(page)
    w, h = page.size
    for box in ((0, 0, w, y0), (0, y1, w, h), (0, y0, x0, y1), (x1, y0, w, y1)):
        if box[2] > box[0] and box[3] > box[1]:
            white.rectangle((box[0], box[1], box[2] - 1, box[3] - 1), fill=(255, 255, 255))
    for lay in d.layers:
        if not lay.clip:
            _draw_layer(page, lay, k, (0, 0))
    img = page.reduce(k)
    draw = ImageDraw.Draw(img, "RGBA")
    for t in d.texts:
        _draw_text(img, draw, t)
    return img


def write_png(d: Drawing, path: str | Path) -> None:
    """Write ``d`` as a PNG file at ``path`` (its dpi in the file)."""
    render(d).save(path, "PNG", dpi=(d.dpi, d.dpi), compress_level=3)
