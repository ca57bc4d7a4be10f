"""The marks of a figure, in page pixels (x right, y down), as both writers read them.

A :class:`Drawing` is a page of ``width`` x ``height`` pixels holding :class:`Layer`\\ s,
drawn in order, then :class:`Text`\\ s, drawn above every layer. A layer has one colour
and one opacity for all its marks, composited once: marks of a layer that overlap do not
darken each other (a bead footprint of many segments stays one even tint). Its marks are
:class:`Area` (rings filled even-odd: an outer ring and its holes), :class:`Stroke` (a
line of a width, round caps and joins, optionally dashed), :class:`Discs` and
:class:`Picture` (an image placed by an affine map, its own colours). A layer with
``clip`` is cut to the drawing's ``clip`` box (the axes).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

__all__ = ["RGBA", "Area", "Discs", "Drawing", "Layer", "Mark", "Picture", "Stroke", "Text", "hex_colour"]

#: A colour: red, green, blue and alpha in 0 .. 1.
RGBA = tuple[float, float, float, float]


def hex_colour(rgba: RGBA) -> str:
    """``#rrggbb`` of ``rgba`` (its alpha left out)."""
    r, g, b = (min(255, max(0, round(c * 255))) for c in rgba[:3])
    return f"#{r:02x}{g:02x}{b:02x}"


@dataclass(frozen=True)
class Area:
    """A filled shape: ``rings`` (each an (n, 2) array of pixels), filled by the even-odd
    rule (the first ring outer, the others its holes)."""

    rings: tuple[np.ndarray, ...]


@dataclass(frozen=True)
class Stroke:
    """A line through ``points`` ((n, 2) pixels), ``width`` pixels wide, with round caps
    and joins; ``closed`` joins the last point to the first; ``dash`` is a dash pattern
    (on, off, on, off, ... pixels, an even count), or None for a solid line."""

    points: np.ndarray
    width: float
    closed: bool = False
    dash: tuple[float, ...] | None = None


@dataclass(frozen=True)
class Discs:
    """Filled discs: centres ``xy`` ((n, 2) pixels) and radii ``r`` ((n,) pixels)."""

    xy: np.ndarray
    r: np.ndarray


@dataclass(frozen=True)
class Picture:
    """An image ``rgba`` ((rows, cols, 4) uint8, row 0 at the top) placed by ``matrix``
    ``(a, b, c, d, e, f)``: image coordinates (column u, row v; the image spans 0 .. cols
    and 0 .. rows) go to page pixel ``(a u + b v + c, d u + e v + f)``. Drawn with its
    own colours, its pixels kept sharp."""

    rgba: np.ndarray
    matrix: tuple[float, float, float, float, float, float]


Mark = Area | Stroke | Discs | Picture


@dataclass
class Layer:
    """Marks of one ``colour`` (its alpha the layer's opacity, applied once to the whole
    layer), cut to the drawing's clip box when ``clip``."""

    colour: RGBA
    marks: list[Mark] = field(default_factory=list)
    clip: bool = True


@dataclass(frozen=True)
class Text:
    """``text`` at pixel (``x``, ``y``), ``size`` pixels high (the font's em), aligned by
    ``align`` (horizontally: ``start``, ``middle``, ``end``) and ``valign`` (``baseline``,
    ``top``, ``middle``, ``bottom``); ``rotate`` 90 writes it upwards (about its anchor);
    ``box`` puts a white, slightly transparent box behind it."""

    x: float
    y: float
    text: str
    size: float
    colour: RGBA = (0.0, 0.0, 0.0, 1.0)
    align: Literal["start", "middle", "end"] = "start"
    valign: Literal["baseline", "top", "middle", "bottom"] = "baseline"
    rotate: int = 0
    box: bool = False


@dataclass
class Drawing:
    """A page of ``width`` x ``height`` pixels at ``dpi`` (what the PNG says its pixels
    are), its ``clip`` box (x0, y0, x1, y1 pixels), ``layers`` drawn in order, then
    ``texts``; ``title`` names the figure (the SVG's ``<title>``)."""

    width: int
    height: int
    clip: tuple[float, float, float, float]
    dpi: float = 110.0
    title: str = ""
    layers: list[Layer] = field(default_factory=list)
    texts: list[Text] = field(default_factory=list)

    def layer(self, colour: RGBA, *marks: Mark, clip: bool = True) -> Layer:
        """Add a :class:`Layer` of ``colour`` holding ``marks`` and return it."""
        lay = Layer(colour, list(marks), clip)
        self.layers.append(lay)
        return lay

    def text(self, *args: object, **kw: object) -> None:
        """Add a :class:`Text` (the arguments of :class:`Text`)."""
        self.texts.append(Text(*args, **kw))  # type: ignore[arg-type]
