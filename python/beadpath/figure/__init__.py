"""beadpath's own figure renderer: the command line's ``plot.png`` and ``plot.svg`` drawn
without matplotlib (issue 18: ``beadpath plan`` with its plots under 1 s; importing
matplotlib alone took half a second).

A figure is first a :class:`~beadpath.figure.marks.Drawing`: layers of marks (filled
areas with holes, round-capped strokes, discs, images, texts) in page pixels. Two writers
read the same drawing:

- :mod:`beadpath.figure.svg`: SVG text with a ``viewBox`` (every user string escaped);
- :mod:`beadpath.figure.raster`: PNG with Pillow, the marks drawn on a canvas
  :data:`~beadpath.figure.raster.SUPERSAMPLE` times larger and reduced by the mean of
  each block (each pixel the share of it the marks cover: antialiasing), the texts drawn
  at the final size.

:mod:`beadpath.figure.layout` places the axes, ticks, legend and scale bar;
:mod:`beadpath.figure.obstacles` turns a scene's obstacles into marks;
:mod:`beadpath.figure.plan` is a planned structure's figure (:func:`plan_figure`).
matplotlib stays the library's renderer for figures returned as objects
(:mod:`beadpath.plot`) and for the study's figures.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from beadpath.figure.plan import plan_figure

__all__ = ["plan_figure"]


def __getattr__(name: str) -> Any:
    if name == "plan_figure":
        from beadpath.figure.plan import plan_figure

        return plan_figure
    raise AttributeError(name)
