"""A :class:`~beadpath.figure.marks.Drawing` written as SVG text.

The root has a ``viewBox`` of the page (a browser scales the whole figure to its window)
and a ``<title>``; every string from the user (a scene's name, a title, a label) is
escaped by :func:`clean`, so no name can add markup (:mod:`xml.sax.saxutils` would
import :mod:`urllib.request`, a tenth of a second of start-up). A layer is one ``<g>``
with its colour and its ``opacity`` (a group's opacity applies to the group once, as the
PNG's layers do); layers with ``clip`` are cut to the axes by a ``clipPath``. Images are
PNGs inside ``data:`` URIs.
"""

from __future__ import annotations

import base64
import io
import re
from pathlib import Path

import numpy as np

from beadpath.figure.marks import Area, Discs, Drawing, Layer, Mark, Picture, Stroke, Text, hex_colour

__all__ = ["FONT_FAMILY", "clean", "svg_text", "write_svg"]

#: The fonts the SVG asks for (the PNG's font, Pillow's built-in Aileron, is a sans-serif too).
FONT_FAMILY = "DejaVu Sans, Helvetica, Arial, sans-serif"
#: Where a text's baseline lies below its anchor, in ems, by vertical alignment.
_BASELINE = {"baseline": 0.0, "top": 0.76, "middle": 0.36, "bottom": -0.22}
_ANCHOR = {"start": "start", "middle": "middle", "end": "end"}


#: Characters XML 1.0 does not allow (control characters other than tab and line ends).
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")


def clean(text: str) -> str:
    """``text`` escaped for XML character data and attribute values (``&``, ``<``,
    ``>``, both quotes), with characters XML cannot hold replaced by U+FFFD."""
    text = _NOT_XML.sub("\ufffd", text)
    return (
        text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
        .replace('"', "&quot;").replace("'", "&apos;")
    )  # fmt: skip


def _num(v: float) -> str:
    s = f"{v:.2f}".rstrip("0").rstrip(".")
    return "0" if s == "-0" else s


def _points(xy: np.ndarray) -> str:
    return " ".join(f"{_num(x)},{_num(y)}" for x, y in np.asarray(xy, np.float64).reshape(-1, 2))


def _ring_d(xy: np.ndarray, closed: bool) -> str:
    pts = _points(xy).split(" ")
    return "M" + pts[0] + ("L" + " ".join(pts[1:]) if len(pts) > 1 else "") + ("Z" if closed else "")


def _png_uri(rgba: np.ndarray) -> str:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgba, np.uint8), "RGBA").save(buf, "PNG")
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def _mark(m: Mark, colour: str) -> str:
    if isinstance(m, Area):
        d = "".join(_ring_d(r, True) for r in m.rings if len(r) >= 3)
        return f'<path d="{d}" fill-rule="evenodd"/>' if d else ""
    if isinstance(m, Stroke):
        if len(m.points) == 0:
            return ""
        dash = f' stroke-dasharray="{" ".join(_num(v) for v in m.dash)}"' if m.dash else ""
        return (
            f'<path d="{_ring_d(m.points, m.closed)}" fill="none" stroke="{colour}" '
            f'stroke-width="{_num(m.width)}" stroke-linecap="round" stroke-linejoin="round"{dash}/>'
        )
    if isinstance(m, Discs):
        return "".join(
            f'<circle cx="{_num(x)}" cy="{_num(y)}" r="{_num(r)}"/>'
            for (x, y), r in zip(np.asarray(m.xy).reshape(-1, 2), np.asarray(m.r).reshape(-1), strict=True)
        )
    if isinstance(m, Picture):
        rows, cols = m.rgba.shape[:2]
        a, b, c, d, e, f = m.matrix
        # SVG's matrix(a b c d e f) maps (u, v) to (a u + c v + e, b u + d v + f)
        return (
            f'<image x="0" y="0" width="{cols}" height="{rows}" preserveAspectRatio="none" '
            f'style="image-rendering:pixelated" transform="matrix({_num(a)} {_num(d)} {_num(b)} '
            f'{_num(e)} {_num(c)} {_num(f)})" href="{_png_uri(m.rgba)}"/>'
        )
    raise TypeError(f"not a mark: {m!r}")


def _layer(lay: Layer) -> str:
    colour = hex_colour(lay.colour)
    body = "".join(_mark(m, colour) for m in lay.marks)
    if not body:
        return ""
    opacity = f' opacity="{lay.colour[3]:.3g}"' if lay.colour[3] < 1 else ""
    return f'<g fill="{colour}"{opacity}>{body}</g>\n'


def _text(t: Text) -> str:
    y = t.y + _BASELINE[t.valign] * t.size
    attrs = (
        f'x="{_num(t.x)}" y="{_num(y)}" font-size="{_num(t.size)}" text-anchor="{_ANCHOR[t.align]}" '
        f'fill="{hex_colour(t.colour)}"'
    )
    if t.rotate:
        attrs += f' transform="rotate({-t.rotate} {_num(t.x)} {_num(t.y)})"'
    out = ""
    if t.box:  # the box from the text's estimated width (digits and short labels)
        w = 0.62 * t.size * len(t.text) + 2
        x0 = {"start": t.x, "middle": t.x - w / 2, "end": t.x - w}[t.align] - 1
        out = (
            f'<rect x="{_num(x0)}" y="{_num(y - 0.85 * t.size)}" width="{_num(w)}" '
            f'height="{_num(1.1 * t.size)}" rx="1.5" fill="white" fill-opacity="0.7"/>'
        )
    return out + f"<text {attrs}>{clean(t.text)}</text>\n"


def svg_text(d: Drawing) -> str:
    """The SVG document of ``d``."""
    x0, y0, x1, y1 = d.clip
    head = (
        '<?xml version="1.0" encoding="utf-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{d.width}" height="{d.height}" '
        f'viewBox="0 0 {d.width} {d.height}" font-family="{clean(FONT_FAMILY)}">\n'
        f"<title>{clean(d.title)}</title>\n"
        f'<defs><clipPath id="axes"><rect x="{_num(x0)}" y="{_num(y0)}" width="{_num(x1 - x0)}" '
        f'height="{_num(y1 - y0)}"/></clipPath></defs>\n'
        f'<rect width="{d.width}" height="{d.height}" fill="white"/>\n'
    )
    parts = [head]
    run: list[str] = []  # consecutive clipped layers share one clipped group

    def flush() -> None:
        if run:
            parts.append('<g clip-path="url(#axes)">\n' + "".join(run) + "</g>\n")
            run.clear()

    for lay in d.layers:
        if lay.clip:
            run.append(_layer(lay))
        else:
            flush()
            parts.append(_layer(lay))
    flush()
    parts.extend(_text(t) for t in d.texts)
    parts.append("</svg>\n")
    return "".join(parts)


def write_svg(d: Drawing, path: str | Path) -> None:
    """Write ``d`` as an SVG file at ``path``."""
    Path(path).write_text(svg_text(d), encoding="utf-8")
