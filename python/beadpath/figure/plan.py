"""A planned structure's figure (``beadpath plan``'s ``plot.png`` and ``plot.svg``),
drawn without matplotlib: what :func:`beadpath.plot.plot_result` shows, in the same
places and colours.

The workspace and its obstacles as the scene lists them (:mod:`beadpath.figure.obstacles`,
those left out by height grey) over their clearance zones; each leg's path over its bead
footprint (as wide as the bead, light; a leg without a path as a dashed chord in its
status colour); the vertices numbered from 0; the obstacles' ids; the title with the
status; the legend and the scale bar right of the axes.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from beadpath.figure import layout
from beadpath.figure.layout import BLACK, LegendEntry
from beadpath.figure.marks import RGBA, Discs, Drawing, Stroke
from beadpath.figure.obstacles import DIM_GREY, LEFT_OUT, ZONE, draw_obstacles, obstacle_ids

if TYPE_CHECKING:
    from beadpath.api import PlanResult
    from beadpath.figure.layout import Frame
    from beadpath.scene import Scene

__all__ = ["DPI", "STATUS_COLOURS", "page", "plan_drawing", "plan_figure"]

#: Pixels per inch of the figures (matplotlib's figures were saved at 110).
DPI = 110.0
#: matplotlib's tab10 colours the figures use.
BLUE: RGBA = (0x1F / 255, 0x77 / 255, 0xB4 / 255, 1.0)
ORANGE: RGBA = (1.0, 0x7F / 255, 0x0E / 255, 1.0)
RED: RGBA = (0xD6 / 255, 0x27 / 255, 0x28 / 255, 1.0)
GREEN: RGBA = (0x2C / 255, 0xA0 / 255, 0x2C / 255, 1.0)
#: A leg's colour by its status.
STATUS_COLOURS: dict[str, RGBA] = {"exact": BLUE, "failed": ORANGE, "infeasible": RED, "invalid": RED}
#: Most vertices numbered (beyond, every k-th), as :data:`beadpath.plot.MAX_VERTEX_LABELS`.
MAX_VERTEX_LABELS = 200


def _alpha(rgba: RGBA, a: float) -> RGBA:
    return (rgba[0], rgba[1], rgba[2], a)


def _colours(scene: Scene, kept: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    out = {}
    for kind, m in kept.items():
        c = np.tile(np.asarray(DIM_GREY), (len(m), 1))
        c[~m] = LEFT_OUT
        out[kind] = c
    return out


def _vertices(d: Drawing, f: Frame, scene: Scene) -> None:
    structures = scene.print_structures()
    total = sum(len(s.vertices) for s in structures)
    step = max(1, -(-total // MAX_VERTEX_LABELS))
    pt = f.pt
    for st in structures:
        verts = np.asarray(st.vertices, np.float64).reshape(-1, 2)
        px = f.px(verts)
        d.layer(GREEN, Discs(px, np.full(len(px), (3.0 if total < 500 else 1.0) * pt)))
        for i in range(0, len(px), step):
            d.text(px[i, 0] + 6 * pt, px[i, 1] - 6 * pt, str(i), 9 * pt)


def page(scene: Scene) -> tuple[int, int, Frame]:
    """The page's width and height (pixels) of ``scene``'s figure and its axes' frame:
    9.5 inches wide, as high as the workspace's shape asks (4 to 9 inches), the view the
    workspace and 2 % around it."""
    w, h = scene.workspace.width, scene.workspace.height
    height_in = min(9.0, max(4.0, 6.3 * h / w + 1.2))
    width, height = round(9.5 * DPI), round(height_in * DPI)
    pad = 0.02 * max(w, h)
    view = (-pad, -pad, w + pad, h + pad)
    # the axes' area as matplotlib's subplots_adjust(left=0.08, right=0.74, ...) gave it
    area = (0.08 * width, 0.7 * DPI, 0.74 * width, height - 0.55 * DPI)
    return width, height, layout.frame(view, area, DPI)


def plan_drawing(result: PlanResult, title: str | None = None) -> Drawing:
    """The :class:`~beadpath.figure.marks.Drawing` of ``result`` (see the module doc)."""
    from beadpath.scene import OBSTACLE_LISTS
    from beadpath.sceneinfo import kept_masks

    scene = result.scene
    w, h = scene.workspace.width, scene.workspace.height
    width, height, f = page(scene)
    head = title or (scene.name or "scene")
    exact = sum(leg.status == "exact" for leg in result.legs)
    status = f"{result.planner}: {result.status} ({exact}/{len(result.legs)} legs exact)"
    d = Drawing(width, height, f.box, DPI, title=f"{head}: {status}")
    kept = kept_masks(scene)
    c = float(scene.effective_clearance)
    draw_obstacles(d, f, scene, _colours(scene, kept), kept, c)
    pt = f.pt
    workspace = f.px(np.array([[0, 0], [w, 0], [w, h], [0, h]], np.float64))
    d.layer(BLACK, Stroke(workspace, 1.2 * pt, closed=True))
    statuses = [leg.status for leg in result.legs]
    paths = [
        f.px(np.asarray(leg.points, np.float64).reshape(-1, 2))
        for leg in result.legs
        if leg.status == "exact" and len(leg.points)
    ]
    # the bead is one layer: where two legs' beads meet it is not darker
    d.layer(_alpha(BLUE, 0.25), *(Stroke(px, scene.bead_width * f.scale) for px in paths))
    d.layer(BLUE, *(Stroke(px, 1.6 * pt) for px in paths))
    for leg in result.legs:
        if not (leg.status == "exact" and len(leg.points)):
            chord = f.px(np.array([leg.start, leg.goal], np.float64))
            colour = STATUS_COLOURS.get(leg.status, BLACK)
            d.layer(_alpha(colour, 0.8), Stroke(chord, 1.0 * pt, dash=(3.7 * pt, 1.6 * pt)))
    _vertices(d, f, scene)
    layout.axes(d, f)
    obstacle_ids(d, f, scene, np.concatenate([kept[k] for k in OBSTACLE_LISTS]))
    layout.scale_bar(d, f)
    layout.title(d, f, [head, status])
    entries = [
        LegendEntry("path (exact leg)", "line", BLUE, 1.6),
        LegendEntry(f"bead ({scene.bead_width:g} mm)", "line", _alpha(BLUE, 0.25), 7),
    ]
    for st in dict.fromkeys(s for s in statuses if s != "exact"):
        colour = STATUS_COLOURS.get(st, BLACK)
        entries.append(LegendEntry(f"{st} leg (chord)", "line", colour, 1.0, dash=True))
    entries += [
        LegendEntry("structure vertex", "marker", GREEN),
        LegendEntry("obstacle (grey: its id)", "patch", DIM_GREY, edge=BLACK),
        LegendEntry(f"clearance {c:g} mm", "patch", ZONE),
    ]
    layout.legend(d, f, entries)
    return d


def plan_figure(
    result: PlanResult, path_png: str | Path, path_svg: str | Path | None = None, title: str | None = None
) -> Drawing:
    """Draw ``result`` and write it as PNG (and SVG when ``path_svg`` is given); return
    the drawing."""
    from beadpath.figure.raster import write_png

    d = plan_drawing(result, title)
    write_png(d, path_png)
    if path_svg is not None:
        from beadpath.figure.svg import write_svg

        write_svg(d, path_svg)
    return d
