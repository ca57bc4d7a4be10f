"""A planned print's figure (``beadpath plan``'s ``plot.png`` and ``plot.svg`` of a print
scene, and ``plot-layer-K.png``), drawn without matplotlib: what
:func:`beadpath.plot.plot_print` shows, in the same places and colours.

The whole print (``layer=None``) or one layer: the strokes coloured by their place in the
print order (viridis, first dark; :data:`VIRIDIS` holds 17 of its colours and the figure
interpolates between them), each numbered at its start (a dot; a square where it stops),
one layer's beads beneath, light; travels dashed, lifted ones dash-dot with a triangle up
where the nozzle rises and down where it comes down, travels without a clear path as a
dotted red chord with a cross; the obstacles by source layer (grey those left out by the
layers' heights) over their clearance zones; ids, scale bar, title and legend.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from beadpath.figure import layout
from beadpath.figure.layout import BLACK, LegendEntry
from beadpath.figure.marks import RGBA, Area, Discs, Drawing, Stroke
from beadpath.figure.obstacles import ZONE, draw_obstacles, obstacle_ids

if TYPE_CHECKING:
    from beadpath.figure.layout import Frame
    from beadpath.print_result import PrintResult
    from beadpath.scene import Scene

__all__ = ["DASH_DOT", "VIRIDIS", "order_colours", "page", "print_drawing", "print_figure"]

DPI = 110.0
#: matplotlib's dash-dot pattern, in line widths.
DASH_DOT = (6.4, 1.6, 1.0, 1.6)
#: viridis at 0, 1/16, ..., 1 (matplotlib's colour map, CC0).
VIRIDIS = (
    "#440154", "#48186a", "#472d7b", "#424086", "#3b528b", "#33638d", "#2c728e", "#26828e", "#21918c",
    "#1fa088", "#28ae80", "#3fbc73", "#5ec962", "#84d44b", "#addc30", "#d8e219", "#fde725",
)  # fmt: skip


def _hex(h: str) -> RGBA:
    return (int(h[1:3], 16) / 255, int(h[3:5], 16) / 255, int(h[5:7], 16) / 255, 1.0)


def order_colours(n: int) -> list[RGBA]:
    """``n`` colours of viridis, first to last (its top end left out: too pale), as
    :func:`beadpath.plot.plot_print` takes them."""
    table = np.array([_hex(h) for h in VIRIDIS])
    out: list[RGBA] = []
    for i in range(n):
        t = 0.85 * i / max(n - 1, 1) * (len(VIRIDIS) - 1)
        k = min(int(t), len(VIRIDIS) - 2)
        c = table[k] + (table[k + 1] - table[k]) * (t - k)
        out.append((float(c[0]), float(c[1]), float(c[2]), 1.0))
    return out


def _marker(d: Drawing, f: Frame, xy: Sequence[float], shape: str, colour: RGBA, size_pt: float) -> None:
    """A marker ``size_pt`` points across at scene point ``xy``: a disc (``o``), a square
    (``s``), a triangle up or down (``^``, ``v``), each with a black outline, or a cross (``x``)."""
    pt = f.pt
    x, y = f.px(xy)
    r = size_pt * pt / 2
    if shape == "x":
        d.layer(colour, Stroke(np.array([[x - r, y - r], [x + r, y + r]]), 2 * pt),
                Stroke(np.array([[x - r, y + r], [x + r, y - r]]), 2 * pt))  # fmt: skip
        return
    if shape == "o":
        d.layer(BLACK, Discs(np.array([[x, y]]), np.array([r + 0.5 * pt])))
        d.layer(colour, Discs(np.array([[x, y]]), np.array([r])))
        return
    if shape == "s":
        ring = np.array([[x - r, y - r], [x + r, y - r], [x + r, y + r], [x - r, y + r]])
    else:
        s = -1.0 if shape == "^" else 1.0
        ring = np.array([[x, y + s * r], [x + r, y - s * r], [x - r, y - s * r]])
    d.layer(colour, Area((ring,)))
    d.layer(BLACK, Stroke(ring, 0.5 * pt, closed=True))


def page(scene: Scene) -> tuple[int, int, Frame]:
    """The page's width and height (pixels) of a print's figure of ``scene`` and its axes'
    frame: 9.5 inches wide, as high as the workspace's shape asks (4.5 to 9 inches), the
    view the workspace and every obstacle, 2 % around."""
    from beadpath.sceneinfo import obstacle_bounds

    w, h = scene.workspace.width, scene.workspace.height
    right = 0.72
    height_in = min(9.0, max(4.5, 9.5 * (right - 0.09) * h / w / 0.8 + 0.3))
    width, height = round(9.5 * DPI), round(height_in * DPI)
    x0, y0, x1, y1 = 0.0, 0.0, w, h
    extra = obstacle_bounds(scene)
    if extra is not None:
        x0, y0, x1, y1 = min(x0, extra[0]), min(y0, extra[1]), max(x1, extra[2]), max(y1, extra[3])
    pad = 0.02 * max(x1 - x0, y1 - y0)
    view = (x0 - pad, y0 - pad, x1 + pad, y1 + pad)
    return (
        width,
        height,
        layout.frame(view, (0.09 * width, 0.85 * DPI, right * width, height - 0.5 * DPI), DPI),
    )


def print_drawing(result: PrintResult, layer: int | None = None, title: str | None = None) -> Drawing:
    """The :class:`~beadpath.figure.marks.Drawing` of ``result``: the whole print, or the
    layer of index ``layer`` (see the module doc)."""
    from beadpath.plot import (
        _STATUS_COLOURS,
        LIFT_COLOUR,
        MAX_VERTEX_LABELS,
        NO_TRAVEL_COLOUR,
        TRAVEL_COLOUR,
        _find_layer,
        _short,
        _travel_xy,
        layer_masks,
        obstacle_colours,
        print_marks,
        to_rgba,
    )  # fmt: skip
    from beadpath.scene import OBSTACLE_LISTS

    scene = result.scene
    layers = list(result.layers) if layer is None else [_find_layer(result, layer)]
    kept = layer_masks(scene, [lay.band for lay in layers])
    w, h = scene.workspace.width, scene.workspace.height
    width, height, f = page(scene)
    pt = f.pt
    band = (min(lay.band[0] for lay in layers), max(lay.band[1] for lay in layers)) if layers else None
    colours, entries = obstacle_colours(scene, by_source=True, kept=kept, band=band)
    head = title or scene.name or "print"
    d = Drawing(width, height, f.box, DPI, title=head)
    draw_obstacles(d, f, scene, colours, kept, float(scene.effective_clearance))
    workspace = f.px(np.array([[0, 0], [w, 0], [w, h], [0, h]], np.float64))
    d.layer(BLACK, Stroke(workspace, 1.2 * pt, closed=True))
    marks = print_marks(result, layers, layer)
    rank, starts = marks.rank, marks.starts
    palette = order_colours(len(rank))
    for plan, stroke in marks.plans:
        colour = palette[rank[plan.stroke]]
        paths = []
        for k, leg in enumerate(plan.legs):
            if leg.status == "exact" and len(leg.points):
                paths.append(f.px(np.asarray(leg.points, np.float64).reshape(-1, 2)))
            else:
                a = stroke.vertices[k]
                b = stroke.vertices[(k + 1) % len(stroke.vertices)]
                dash = (3.7 * 1.2 * pt, 1.6 * 1.2 * pt)
                chord = Stroke(f.px(np.array([a, b], np.float64)), 1.2 * pt, dash=dash)
                d.layer(to_rgba(_STATUS_COLOURS.get(leg.status, "#000000")), chord)
        if layer is not None and paths:
            beads = (Stroke(px, stroke.bead_width * f.scale) for px in paths)
            d.layer((colour[0], colour[1], colour[2], 0.22), *beads)
        d.layer(colour, *(Stroke(px, 1.8 * pt) for px in paths))
    travel_rgb, lift_rgb, none_rgb = to_rgba(TRAVEL_COLOUR), to_rgba(LIFT_COLOUR), to_rgba(NO_TRAVEL_COLOUR)
    for t in marks.travels:
        xy, ok = _travel_xy(t)
        px = f.px(xy)
        if not ok:
            d.layer(none_rgb, Stroke(px, 1.4 * pt, dash=(1.4 * pt, 2.3 * pt)))  # dotted
            _marker(d, f, xy.mean(axis=0), "x", none_rgb, 8)
        elif t.lift:
            d.layer(lift_rgb, Stroke(px, 1.6 * pt, dash=tuple(v * 1.6 * pt for v in DASH_DOT)))
            _marker(d, f, xy[0], "^", lift_rgb, 7)
            _marker(d, f, xy[-1], "v", lift_rgb, 7)
        else:
            d.layer(travel_rgb, Stroke(px, 1.6 * pt, dash=(4 * 1.6 * pt, 2 * 1.6 * pt)))
    step = max(1, math.ceil(len(starts) / MAX_VERTEX_LABELS))
    at: dict[tuple[float, float], list[int]] = {}
    for s, (a, b) in starts.items():
        _marker(d, f, a, "o", palette[rank[s]], 6)
        _marker(d, f, b, "s", palette[rank[s]], 4)
        if rank[s] % step == 0:
            at.setdefault((round(a[0], 6), round(a[1], 6)), []).append(rank[s])
    for a, ranks in at.items():
        ranks.sort()
        x, y = f.px(a)
        d.text(x + 6 * pt, y - 6 * pt, ",".join(str(r + 1) for r in ranks), 9 * pt, box=True)
    layout.axes(d, f)
    obstacle_ids(d, f, scene, np.concatenate([kept[k] for k in OBSTACLE_LISTS]))
    layout.scale_bar(d, f)
    m = layers[0].metrics if layer is not None else result.metrics
    where = f"{len(result.layers)} layers"
    if layer is not None:
        where = f"layer {layers[0].index} (z {layers[0].z:g} mm)"
    line = (
        f"{result.planner}: {result.status}; {where}: {len(rank)} strokes, "
        f"{int(m.get('travels', len(marks.travels)))} travels ({float(m.get('travel_length', 0.0)):.0f} mm), "
        f"{int(m.get('lifts', 0))} lifts"
    )
    layout.title(d, f, [head, line])
    d.title = f"{head}: {line}"
    legend: list[LegendEntry] = []
    if palette:
        legend.append(LegendEntry("stroke 1 (first)", "line", palette[0], 1.8))
        if len(palette) > 1:
            legend.append(LegendEntry(f"stroke {len(palette)} (last)", "line", palette[-1], 1.8))
        legend.append(LegendEntry("stroke end", "square", BLACK))
    legend.append(LegendEntry("travel", "line", travel_rgb, 1.6, dash_pattern=(4, 2)))
    if any(t.lift for t in marks.travels):
        legend.append(LegendEntry("lifted travel", "line", lift_rgb, 1.6, dash_pattern=DASH_DOT))
    if any(t.status != "exact" for t in marks.travels):
        legend.append(LegendEntry("no clear travel", "line", none_rgb, 1.4, dash=True))
    if layer is not None and palette:
        widths = sorted({result.strokes[s].bead_width for s in rank})
        label = "bead (" + ", ".join(f"{v:g}" for v in widths) + " mm)"
        legend.append(LegendEntry(label, "line", (*palette[0][:3], 0.22), 7))
    legend.append(LegendEntry(f"clearance {scene.effective_clearance:g} mm", "patch", ZONE))
    legend += [LegendEntry(_short(k, 40), "patch", tuple(rgba), edge=BLACK) for k, rgba in entries[:12]]  # type: ignore[misc]
    legend.append(LegendEntry("grey numbers: obstacle ids", "none"))
    layout.legend(d, f, legend)
    return d


def print_figure(
    result: PrintResult, layer: int | None, paths: Sequence[str | Path], title: str | None = None
) -> Drawing:
    """Draw ``result`` (``layer``: one layer, or None for the whole print) into each of
    ``paths`` (``.png`` or ``.svg``); return the drawing."""
    from beadpath.figure.raster import write_png
    from beadpath.figure.svg import write_svg

    d = print_drawing(result, layer, title)
    for p in paths:
        (write_svg if Path(p).suffix.lower() == ".svg" else write_png)(d, p)
    return d
