"""Figures of scenes and planned structures (matplotlib, imported only when a figure is drawn).

:func:`plot_scene` draws a scene (``beadpath scene plot``), :func:`plot_result` a planned
structure (``beadpath plan``). Both draw every obstacle as the scene lists it, not the
primitives the planners see (:mod:`beadpath.primitives`), through :func:`draw_obstacles`:

- circles as discs (:class:`~matplotlib.collections.EllipseCollection` in data units),
  points (radius 0) as dots; polygons filled;
- regions as filled paths with holes (outer ring counter-clockwise, holes clockwise);
- thick polylines as their swept band: the centre line (arcs as true arcs, Bézier
  curves) stroked with round caps and joins at the polyline's width in data units, which
  is the band exactly;
- rasters as images (``imshow``) with their extent, rotated about their origin by an
  :class:`~matplotlib.transforms.Affine2D`; a raster larger than the figure is first
  reduced by blocks (a block is occupied when any of its cells is), so that no obstacle
  cell disappears and a 4000 x 4000 raster draws as fast as a small one;
- clearance zones (the obstacles grown by the clearance) beneath them in an opaque light
  colour: discs of radius ``r + c``, polygons and regions filled and stroked at ``2c``
  (round joins: the exact Minkowski sum), polylines stroked at ``width + 2c``, rasters
  dilated by ``c`` on the reduced grid.

Obstacles left out by their height range (``structure.z``) are drawn grey. Obstacles of
one colour are drawn as one compound path (10^5 obstacles draw in about a second), and
beyond :data:`RASTERIZE_ABOVE` obstacles SVG and PDF figures hold them as an image.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from beadpath.errors import InvalidInputError
from beadpath.scene import OBSTACLE_LISTS

if TYPE_CHECKING:
    from beadpath.api import PlanResult
    from beadpath.print_result import PrintResult
    from beadpath.scene import Polyline, Raster, Region, Scene

__all__ = [
    "PLOT_SUFFIXES",
    "ScenePlot",
    "draw_obstacles",
    "layer_masks",
    "obstacle_colours",
    "plot_print",
    "plot_result",
    "plot_scene",
    "to_rgba",
]

#: The figure formats :func:`plot_scene` writes, by file suffix.
PLOT_SUFFIXES: tuple[str, ...] = (".png", ".svg", ".pdf")
#: Largest side (cells) of a raster as drawn; larger ones are reduced by blocks.
MAX_RASTER_SIDE = 1024
#: Obstacle count above which SVG and PDF figures hold the obstacles as an image at the
#: figure's dpi (matplotlib's ``rasterized``), not as 10^5 vector paths: seconds and
#: megabytes less; the PNG is the same.
RASTERIZE_ABOVE = 20_000
#: Most structure vertices numbered in a figure (beyond it, every k-th).
MAX_VERTEX_LABELS = 200

_STATUS_COLOURS = {"exact": "tab:blue", "failed": "tab:orange", "infeasible": "tab:red", "invalid": "tab:red"}
#: Colours of the source layers (tab10 without the structure's green and the zones' red).
_PALETTE = (
    "tab:blue",
    "tab:orange",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:olive",
    "tab:cyan",
    "tab:gray",
    "navy",
    "darkgoldenrod",
    "teal",
    "indigo",
)
_OBSTACLE = "dimgray"
#: The named colours above as hex (matplotlib's values), so that the colours of a scene's
#: obstacles are known without importing matplotlib (:mod:`beadpath.figure` draws
#: without it).
NAMED_COLOURS: dict[str, str] = {
    "tab:blue": "#1f77b4", "tab:orange": "#ff7f0e", "tab:green": "#2ca02c", "tab:red": "#d62728",
    "tab:purple": "#9467bd", "tab:brown": "#8c564b", "tab:pink": "#e377c2", "tab:gray": "#7f7f7f",
    "tab:olive": "#bcbd22", "tab:cyan": "#17becf", "navy": "#000080", "darkgoldenrod": "#b8860b",
    "teal": "#008080", "indigo": "#4b0082", "dimgray": "#696969",
}  # fmt: skip


def to_rgba(name: str) -> tuple[float, float, float, float]:
    """The RGBA (0 .. 1) of a colour of :data:`NAMED_COLOURS` (or ``#rrggbb``)."""
    h = NAMED_COLOURS.get(name, name).lstrip("#")
    return (int(h[0:2], 16) / 255, int(h[2:4], 16) / 255, int(h[4:6], 16) / 255, 1.0)


_LEFT_OUT = (0.82, 0.82, 0.82, 1.0)
_ZONE = (1.0, 0.86, 0.86, 1.0)
_HAIRLINE = 0.6  # points: the narrowest a polyline is drawn (a width-0 polyline)


def _figure(figsize: tuple[float, float], dpi: float | None = None) -> tuple[Any, Any]:
    """A figure and its axes without :mod:`matplotlib.pyplot` (:func:`beadpath.plotlib.figure`)."""
    from beadpath.plotlib import figure

    return figure(figsize, dpi)


def _title(ax: Any, text: str) -> None:
    """``text`` as the title of ``ax``, at a fixed height (the axes have no ticks on top):
    matplotlib otherwise measures every artist of the axes at each draw to place it."""
    ax.set_title(text, y=1.0)


# --------------------------------------------------------------------------- colours


def obstacle_colours(
    scene: Scene,
    by_source: bool = True,
    kept: dict[str, np.ndarray] | None = None,
    band: tuple[float, float] | None = None,
) -> tuple[dict[str, np.ndarray], list[tuple[str, tuple[float, ...]]]]:
    """RGBA colours (n, 4) per obstacle list and the legend entries ``(label, rgba)``.

    With ``by_source``, one colour per source layer (the file when the source names no
    layer; obstacles without a source dim grey); otherwise dim grey. Obstacles left out
    by their height range are light grey either way: those outside ``kept`` (per list,
    as :func:`layer_masks` gives them, with ``band`` the heights they were kept for;
    default the structure's band, :func:`~beadpath.sceneinfo.kept_masks`)."""
    from beadpath.sceneinfo import kept_masks, meets_band

    o = scene.obstacles
    if kept is None:
        band = scene.height_band()
    base = np.array(to_rgba(_OBSTACLE))
    colours = {kind: np.tile(base, (len(getattr(o, kind)), 1)) for kind in OBSTACLE_LISTS}
    legend: list[tuple[str, tuple[float, ...]]] = []
    if by_source and o.sources:
        keys = [_layer_key(s) for s in o.sources]
        palette = {k: to_rgba(_PALETTE[i % len(_PALETTE)]) for i, k in enumerate(dict.fromkeys(keys))}
        if not _all_covered(scene):
            legend.append(("no source", tuple(base)))
        if kept is None:
            shown = {k for s, k in zip(o.sources, keys, strict=True) if meets_band(s.z, band)}
        else:
            shown = {
                k
                for s, k in zip(o.sources, keys, strict=True)
                if kept[s.kind][s.first : s.first + s.count].any()
            }
        legend.extend((k, tuple(rgba)) for k, rgba in palette.items() if k in shown)
        for s, key in zip(reversed(o.sources), reversed(keys), strict=True):  # the first entry wins
            colours[s.kind][s.first : s.first + s.count] = palette[key]
    masks = kept_masks(scene) if kept is None else kept
    left = sum(int((~m).sum()) for m in masks.values())
    for kind, m in masks.items():
        colours[kind][~m] = _LEFT_OUT
    if left:
        where = f"outside z [{band[0]:g}, {band[1]:g}]" if band is not None else "outside the heights"
        legend.append((f"left out: {where} ({left})", _LEFT_OUT))
    return colours, legend


def layer_masks(scene: Scene, bands: Sequence[tuple[float, float]]) -> dict[str, np.ndarray]:
    """Per obstacle list, True for the obstacles that meet at least one of ``bands``
    (the height bands of print layers, mm): an obstacle meets a band when its source's
    height range overlaps it (no range: every band)."""
    from beadpath.sceneinfo import meets_band

    o = scene.obstacles
    keep = {kind: np.ones(len(getattr(o, kind)), bool) for kind in OBSTACLE_LISTS}
    for src in o.sources:
        if src.z is not None and not any(meets_band(src.z, b) for b in bands):
            keep[src.kind][src.first : src.first + src.count] = False
    return keep


def _short(text: str, n: int) -> str:
    """``text`` cut to ``n`` characters (an ellipsis at the end when cut)."""
    return text if len(text) <= n else text[: n - 1] + "…"


def _layer_key(src: Any) -> str:
    """The legend entry of a source: its layer, else its file (or format)."""
    if src.layer is not None:
        return str(src.layer)
    return str(src.file or src.format or "source")


def _all_covered(scene: Scene) -> bool:
    """True when a source entry covers every obstacle."""
    o = scene.obstacles
    for kind in OBSTACLE_LISTS:
        covered = np.zeros(len(getattr(o, kind)), bool)
        for s in o.sources:
            if s.kind == kind:
                covered[s.first : s.first + s.count] = True
        if not covered.all():
            return False
    return True


# --------------------------------------------------------------------------- paths
#
# Obstacles of one colour are one compound path: the rings oriented (outer rings
# counter-clockwise, holes clockwise), so that the nonzero fill rule draws the union of
# the obstacles with their holes; circles are four Bézier quarters each, polylines a
# centre line of lines and Bézier arcs. One path per colour keeps 10^5 obstacles fast
# in every backend (SVG and PDF write a path per artist item).


@dataclass(frozen=True)
class _Rings:
    """Rings of several shapes: vertices ``xy`` (N, 2), each ring's ``length``, whether
    it is an ``outer`` ring, and its ``owner`` (the shape's index)."""

    xy: np.ndarray
    length: np.ndarray
    outer: np.ndarray
    owner: np.ndarray

    @classmethod
    def of(cls, polygons: Sequence[Any], regions: Sequence[Region]) -> _Rings:
        """The rings of ``polygons`` (owners 0 ..) then ``regions`` (owners after them)."""
        rings: list[Any] = list(polygons)
        outer = [True] * len(polygons)
        owner = list(range(len(polygons)))
        for i, r in enumerate(regions):
            rings.append(r.outer)
            rings.extend(r.holes)
            outer.extend([True] + [False] * len(r.holes))
            owner.extend([len(polygons) + i] * (1 + len(r.holes)))
        length = np.fromiter(map(len, rings), np.int64, count=len(rings))
        flat = itertools.chain.from_iterable(itertools.chain.from_iterable(rings))
        xy = np.fromiter(flat, np.float64, count=2 * int(length.sum())).reshape(-1, 2)
        return cls(xy, length, np.array(outer, bool), np.array(owner, np.int64))

    def path(self, shapes: np.ndarray | None = None) -> Any:
        """One compound path of the rings of ``shapes`` (owner indices; default all)."""
        from matplotlib.path import Path as MPath

        keep = np.ones(len(self.length), bool) if shapes is None else np.isin(self.owner, shapes)
        length, outer = self.length[keep], self.outer[keep]
        xy = self.xy[np.repeat(keep, self.length)]
        n, r = len(xy), len(length)
        start = np.cumsum(length) - length
        ring = np.repeat(np.arange(r), length)
        nxt = np.arange(1, n + 1)
        nxt[start + length - 1] = start
        area = np.add.reduceat(xy[:, 0] * xy[nxt, 1] - xy[nxt, 0] * xy[:, 1], start) if r else np.zeros(0)
        flip = (area > 0) != outer
        pos = np.arange(n) - start[ring]
        src = np.where(flip[ring], start[ring] + length[ring] - 1 - pos, np.arange(n))
        verts = np.empty((n + r, 2))
        verts[np.arange(n) + ring] = xy[src]
        close = start + length + np.arange(r)
        verts[close] = xy[src[start]] if r else verts[close]
        codes = np.full(n + r, MPath.LINETO, MPath.code_type)
        codes[start + np.arange(r)] = MPath.MOVETO
        codes[close] = MPath.CLOSEPOLY
        return MPath(verts, codes)


def _circles_path(circles: np.ndarray, grow: float = 0.0) -> Any:
    """One compound path of discs ``(x, y, r)`` grown by ``grow`` (all counter-clockwise)."""
    from matplotlib.path import Path as MPath

    unit = MPath.unit_circle()
    template = np.asarray(unit.vertices, np.float64)
    v = template[None] * (circles[:, 2:3, None] + grow) + circles[:, None, :2]
    return MPath(v.reshape(-1, 2), np.tile(np.asarray(unit.codes), len(circles)))


def _arc_bezier(cx: float, cy: float, radius: float, start: float, sweep: float) -> list[tuple[float, float]]:
    """The cubic Bézier control points (3 per piece, the start left out) of an arc cut
    into pieces of at most 90 degrees (plain floats: an arc has a few pieces)."""
    n = max(1, math.ceil(abs(sweep) / (math.pi / 2) - 1e-9))
    step = sweep / n
    k = 4.0 / 3.0 * math.tan(step / 4.0) * radius
    out = []
    a0 = start
    c0, s0 = math.cos(a0), math.sin(a0)
    for i in range(1, n + 1):
        a1 = start + step * i
        c1, s1 = math.cos(a1), math.sin(a1)
        out.append((cx + radius * c0 - k * s0, cy + radius * s0 + k * c0))
        out.append((cx + radius * c1 + k * s1, cy + radius * s1 - k * c1))
        out.append((cx + radius * c1, cy + radius * s1))
        c0, s0 = c1, s1
    return out


def _polylines_path(lines: Sequence[Polyline]) -> Any:
    """One compound path of the polylines' centre lines: straight segments as lines,
    arcs (bulges) as Bézier arcs, closed ones closed."""
    from matplotlib.path import Path as MPath

    from beadpath.primitives import arc_of
    from beadpath.sceneinfo import polyline_segments

    verts: list[Any] = []
    codes: list[Any] = []
    for pl in lines:
        verts.append(tuple(pl.points[0]))
        codes.append(MPath.MOVETO)
        for p, q, b in polyline_segments(pl):
            if b == 0.0 or p == q:
                verts.append(q)
                codes.append(MPath.LINETO)
                continue
            v = _arc_bezier(*arc_of(p, q, b))
            v[-1] = q  # the end exactly
            verts.extend(v)
            codes.extend([MPath.CURVE4] * len(v))
        if pl.closed:
            verts.append(tuple(pl.points[0]))
            codes.append(MPath.CLOSEPOLY)
    xy = np.fromiter(itertools.chain.from_iterable(verts), np.float64, count=2 * len(verts)).reshape(-1, 2)
    return MPath(xy, np.asarray(codes, MPath.code_type))


def _groups(colours: np.ndarray) -> list[tuple[tuple[float, ...], np.ndarray]]:
    """``(rgba, indices)`` of the obstacles of each colour."""
    if not len(colours):
        return []
    q = np.round(np.asarray(colours) * 255).astype(np.uint64)  # one integer per colour: sorts fast
    key = (q[:, 0] << 24) | (q[:, 1] << 16) | (q[:, 2] << 8) | q[:, 3]
    uniq, first, inv = np.unique(key, return_index=True, return_inverse=True)
    inv = inv.reshape(-1)
    return [(tuple(float(x) for x in colours[first[g]]), np.flatnonzero(inv == g)) for g in range(len(uniq))]


#: Two antialiasing flags (one per path, cycled): a collection of one path and one colour
#: would otherwise measure the path's extent in Python, Bézier by Bézier, at every draw
#: (matplotlib's single-path optimisation), seconds for 10^4 circles.
_AA = (True, True)


def _collection(paths: list[Any], **kw: Any) -> Any:
    """A :class:`~matplotlib.collections.PathCollection` of ``paths`` (see :data:`_AA`)."""
    from matplotlib.collections import PathCollection

    return PathCollection(paths, antialiaseds=_AA, **kw)


def _edge(rgba: Sequence[float]) -> tuple[float, ...]:
    """A darker shade of ``rgba`` for outlines."""
    return (rgba[0] * 0.55, rgba[1] * 0.55, rgba[2] * 0.55, 1.0)


_DATA_WIDTH_CLASS: list[Any] = []


def _data_width_collection(paths: list[Any], widths: np.ndarray, min_width: float = 0.0, **kw: Any) -> Any:
    """A :class:`~matplotlib.collections.PathCollection` of ``paths`` stroked with round
    caps and joins at ``widths`` in data units (mm, at least ``min_width`` points),
    recomputed at every draw (any dpi, any backend)."""
    if not _DATA_WIDTH_CLASS:
        from matplotlib.artist import allow_rasterization
        from matplotlib.collections import PathCollection

        class DataWidthPaths(PathCollection):  # type: ignore[misc]
            """Line widths in data units (``_data_widths``, mm)."""

            _data_widths: np.ndarray
            _min_width: float

            @allow_rasterization
            def draw(self, renderer: Any) -> None:
                assert self.axes is not None
                (x0, _), (x1, _) = self.axes.transData.transform([(0.0, 0.0), (1.0, 0.0)])
                points_per_mm = abs(x1 - x0) * 72.0 / self.figure.dpi
                self.set_linewidth(np.maximum(self._data_widths * points_per_mm, self._min_width))
                super().draw(renderer)

        _DATA_WIDTH_CLASS.append(DataWidthPaths)
    coll = _DATA_WIDTH_CLASS[0](paths, capstyle="round", joinstyle="round", antialiaseds=_AA, **kw)
    coll._data_widths = np.asarray(widths, np.float64)
    coll._min_width = min_width
    return coll


# --------------------------------------------------------------------------- rasters


def _reduce(cells: np.ndarray, block: int) -> np.ndarray:
    """``cells`` reduced by ``block`` x ``block`` blocks (any cell occupied: the block is)."""
    if block == 1:
        return cells
    rows, cols = cells.shape
    r, c = -(-rows // block), -(-cols // block)
    pad = np.zeros((r * block, c * block), np.uint8)
    pad[:rows, :cols] = cells
    # OR of the block's rows, then of its columns: strided slices (a 4-d .any() is 30x slower)
    across = np.bitwise_or.reduce(pad.reshape(r, block, c * block), axis=1)
    out = across[:, 0::block].copy()
    for k in range(1, block):
        out |= across[:, k::block]
    return out.astype(bool)


def _dilate(a: np.ndarray, radius: float) -> tuple[np.ndarray, int]:
    """``a`` grown by ``radius`` cells (a cell is in when its centre lies within
    ``radius`` of an occupied cell's square), padded by the returned margin on every side."""
    k_max = math.floor(radius + 0.5)
    h, w = a.shape
    pad = np.zeros((h + 2 * k_max, w + 2 * k_max), bool)
    pad[k_max : k_max + h, k_max : k_max + w] = a
    rows, cols = pad.shape
    csum = np.zeros((rows, cols + 1), np.int32)
    np.cumsum(pad, axis=1, out=csum[:, 1:])
    across: dict[int, np.ndarray] = {}
    out = np.zeros_like(pad)
    j = np.arange(cols)
    for dy in range(-k_max, k_max + 1):
        ey = max(abs(dy) - 0.5, 0.0)
        k = math.floor(0.5 + math.sqrt(max(radius * radius - ey * ey, 0.0)))
        if k not in across:
            lo, hi = np.clip(j - k, 0, cols), np.clip(j + k + 1, 0, cols)
            across[k] = (csum[:, hi] - csum[:, lo]) > 0
        hk = across[k]
        if dy >= 0:
            out[dy:] |= hk[: rows - dy]
        else:
            out[:dy] |= hk[-dy:]
    return out, k_max


def _draw_raster(ax: Any, r: Raster, rgba: Any, zone: float | None, zorder: float) -> None:
    from matplotlib.transforms import Affine2D

    cells = r.occupied()
    block = max(1, -(-max(r.rows, r.cols) // MAX_RASTER_SIDE))
    img = _reduce(cells, block)
    side = r.resolution * block
    x0, y0 = r.origin
    trans = (Affine2D().rotate_around(x0, y0, r.yaw) if r.yaw else Affine2D()) + ax.transData
    layers = [(img, 0, side, rgba, zorder)]
    if zone:
        # the zone on a grid fine enough for the clearance (a quarter of it), within bounds
        fine = max(1, min(math.ceil(4 * side / zone), MAX_RASTER_SIDE // max(img.shape)))
        sub = np.repeat(np.repeat(img, fine, axis=0), fine, axis=1) if fine > 1 else img
        grown, margin = _dilate(sub, zone / (side / fine))
        layers.insert(0, (grown, margin, side / fine, _ZONE, 0.5))
    for a, margin, side, colour, z in layers:
        rgba_img = np.zeros((*a.shape, 4), np.uint8)
        rgba_img[a] = np.round(np.asarray(colour) * 255).astype(np.uint8)
        extent = (
            x0 - margin * side,
            x0 + (a.shape[1] - margin) * side,
            y0 - margin * side,
            y0 + (a.shape[0] - margin) * side,
        )
        ax.imshow(rgba_img, origin="lower", extent=extent, transform=trans, zorder=z, resample=False)


# --------------------------------------------------------------------------- obstacles


def draw_obstacles(
    ax: Any,
    scene: Scene,
    colours: dict[str, np.ndarray] | None = None,
    clearance: bool = True,
    kept: dict[str, np.ndarray] | None = None,
) -> None:
    """Draw every obstacle of ``scene`` as itself on ``ax`` (see the module doc), filled
    with ``colours`` (per list, (n, 4) RGBA; default :func:`obstacle_colours` without
    sources), with the clearance zones beneath when ``clearance`` around the obstacles
    the planners see (``kept``, per list; default those not left out by the structure's
    band of heights)."""
    from beadpath.sceneinfo import kept_masks

    if kept is None:
        kept = kept_masks(scene)  # zones only around the obstacles the planners see
    if colours is None:
        colours, _ = obstacle_colours(scene, by_source=False, kept=kept)
    o = scene.obstacles
    c = scene.effective_clearance if clearance else 0.0

    large = o.count() > RASTERIZE_ABOVE

    def add(coll: Any) -> None:
        coll.set_rasterized(large)
        ax.add_collection(coll, autolim=False)  # the view is set by the caller

    zone: dict[str, Any] = {"facecolors": [_ZONE], "edgecolors": [_ZONE], "zorder": 0.5}
    circles = np.asarray(o.circles, np.float64).reshape(-1, 3)
    if len(circles):
        if c > 0:
            add(_collection([_circles_path(circles[kept["circles"]], c)], **{**zone, "edgecolors": "none"}))
        solid = circles[:, 2] > 0
        for rgba, idx in _groups(colours["circles"]):
            disc = idx[solid[idx]]
            if len(disc):
                add(
                    _collection(
                        [_circles_path(circles[disc])], facecolors=[rgba], edgecolors=[_edge(rgba)],
                        linewidths=0.4, zorder=2,
                    )
                )  # fmt: skip
            dots = idx[~solid[idx]]
            if len(dots):
                (line,) = ax.plot(
                    circles[dots, 0], circles[dots, 1], "o", color=rgba, markersize=2, mew=0, zorder=2.1
                )
                line.set_rasterized(large)
    if o.polygons or o.regions:
        rings = _Rings.of(o.polygons, o.regions)
        if c > 0:
            shapes = np.flatnonzero(np.concatenate((kept["polygons"], kept["regions"])))
            add(_data_width_collection([rings.path(shapes)], np.array([2 * c]), **zone))
        fill = np.concatenate((colours["polygons"], colours["regions"]))
        for rgba, idx in _groups(fill):
            add(
                _collection(
                    [rings.path(idx)], facecolors=[rgba], edgecolors=[_edge(rgba)], linewidths=0.5, zorder=2
                )
            )
    if o.polylines:
        widths = np.array([pl.width for pl in o.polylines])
        for w in np.unique(widths):
            same = np.flatnonzero(widths == w)
            if c > 0 and kept["polylines"][same].any():
                path = _polylines_path([o.polylines[i] for i in same if kept["polylines"][i]])
                add(_data_width_collection([path], np.array([w + 2 * c]), **{**zone, "facecolors": "none"}))
            for rgba, idx in _groups(colours["polylines"][same]):
                path = _polylines_path([o.polylines[i] for i in same[idx]])
                add(
                    _data_width_collection(
                        [path], np.array([w]), facecolors="none", edgecolors=[rgba], zorder=2,
                        min_width=_HAIRLINE,
                    )
                )  # fmt: skip
    for r, rgba, keep in zip(o.rasters, colours["rasters"], kept["rasters"], strict=True):
        _draw_raster(ax, r, rgba, c if c > 0 and keep else None, zorder=1.8)


def _draw_vertices(ax: Any, scene: Scene, chords: bool) -> None:
    """The structures: their vertices numbered (every k-th beyond a few hundred; a print
    of several structures: each named by its id at its first vertex), and with ``chords``
    the design polylines dashed."""
    structures = scene.print_structures()
    total = sum(len(s.vertices) for s in structures)
    step = max(1, math.ceil(total / MAX_VERTEX_LABELS))
    for n, st in enumerate(structures):
        verts = np.asarray(st.vertices, np.float64).reshape(-1, 2)
        if chords:
            loop = np.vstack((verts, verts[:1])) if st.kind == "closed" else verts
            label = "structure" if n == 0 else None
            ax.plot(loop[:, 0], loop[:, 1], "--", color="tab:green", linewidth=1.0, zorder=4, label=label)
        size = 6 if total < 500 else 2
        ax.plot(verts[:, 0], verts[:, 1], "o", color="tab:green", markersize=size, zorder=5)
        if len(structures) > 1:
            x, y = verts[0]
            ax.annotate(
                _short(str(st.id), 24), (x, y), textcoords="offset points", xytext=(6, -12), fontsize=8,
                color="darkgreen", zorder=6, annotation_clip=False,
            )  # fmt: skip
            continue
        for i in range(0, len(verts), step):
            x, y = verts[i]
            ax.annotate(
                str(i), (x, y), textcoords="offset points", xytext=(6, 6), fontsize=9, zorder=6,
                annotation_clip=False,  # vertices lie in the workspace, which the view holds
            )  # fmt: skip


def _frame(ax: Any, scene: Scene, extra: Any = None) -> None:
    """The workspace outline and the view: the workspace and ``extra`` bounds, 2% around."""
    from matplotlib.patches import Rectangle

    w, h = scene.workspace.width, scene.workspace.height
    ax.add_patch(Rectangle((0, 0), w, h, fill=False, edgecolor="black", linewidth=1.2, zorder=3))
    x0, y0, x1, y1 = 0.0, 0.0, w, h
    if extra is not None:
        x0, y0, x1, y1 = min(x0, extra[0]), min(y0, extra[1]), max(x1, extra[2]), max(y1, extra[3])
    pad = 0.02 * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")


# --------------------------------------------------------------------------- figures


def _save(
    fig: Any, ax: Any, targets: Sequence[Path], dpi: int, handles: list[Any] | None = None
) -> ScenePlot:
    """Add the legend ``handles`` (right of the axes), save ``fig`` into each of
    ``targets`` and say where scene points are in the PNG (the view as last drawn: the
    axes' place is fixed by the draw, at the PNG's dpi)."""
    if handles:
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    for p in targets:
        fig.savefig(p, dpi=dpi)
    width, height = fig.canvas.get_width_height()
    flip = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, height], [0.0, 0.0, 1.0]])
    return ScenePlot(tuple(targets), (int(width), int(height)), flip @ ax.transData.get_matrix())


@dataclass(frozen=True)
class ScenePlot:
    """What :func:`plot_scene` wrote: the ``paths``, and for its PNG output the image
    ``size`` (width, height pixels) and ``to_pixel``: a 3 x 3 affine matrix from scene mm
    to pixel (column, row from the top)."""

    paths: tuple[Path, ...]
    size: tuple[int, int]
    to_pixel: np.ndarray

    def pixel(self, x: float, y: float) -> tuple[int, int]:
        """The (column, row) of the PNG pixel showing scene point ``(x, y)``."""
        u, v, _ = self.to_pixel @ np.array([x, y, 1.0])
        return math.floor(u), math.floor(v)


def check_plot_paths(paths: Sequence[str | Path], option: str = "--output") -> list[Path]:
    """``paths`` as :class:`Path`; :class:`InvalidInputError` for a suffix not in
    :data:`PLOT_SUFFIXES` or no path at all."""
    out = [Path(p) for p in paths]
    if not out:
        raise InvalidInputError.of(option, "none", "give a figure file, e.g. -o scene.png")
    for p in out:
        if p.suffix.lower() not in PLOT_SUFFIXES:
            raise InvalidInputError.of(
                option, repr(str(p)), f"the figure's extension must be {', '.join(PLOT_SUFFIXES)}"
            )
    return out


def plot_scene(
    scene: Scene,
    paths: str | Path | Sequence[str | Path],
    *,
    clearance: bool = False,
    title: str | None = None,
    legend: bool = True,
    dpi: int = 110,
) -> ScenePlot:
    """Draw ``scene`` into each of ``paths`` (``.png``, ``.svg`` or ``.pdf``): the
    workspace, every obstacle as itself coloured by its source layer (grey when left out
    by height) with its scene id beside it (:func:`~beadpath.plotmarks.obstacle_ids`), the
    clearance zones when ``clearance``, the structure with its vertices numbered, a scale
    bar right of the axes at their foot (:func:`~beadpath.plotmarks.scale_bar`) and, with
    ``legend``, a legend by layer above it. Equal aspect, mm; PNG at ``dpi``."""
    from beadpath.plotmarks import obstacle_ids, scale_bar
    from beadpath.sceneinfo import obstacle_bounds

    targets = check_plot_paths([paths] if isinstance(paths, (str, Path)) else list(paths), "paths")
    fig, ax = _figure((9.5, 7), dpi)
    # fixed margins (a layout engine would measure every artist again, for each output);
    # without a legend, room on the right for the scale bar still
    fig.subplots_adjust(left=0.09, right=0.7 if legend else 0.82, bottom=0.08, top=0.9)
    colours, entries = obstacle_colours(scene, by_source=True)
    draw_obstacles(ax, scene, colours, clearance=clearance)
    _draw_vertices(ax, scene, chords=True)
    _frame(ax, scene, obstacle_bounds(scene))
    ids = obstacle_ids(ax, scene)
    scale_bar(ax)
    o = scene.obstacles
    head = title or scene.name or "scene"
    counts = ", ".join(f"{k} {len(getattr(o, k)):,}" for k in OBSTACLE_LISTS if len(getattr(o, k)))
    extra = f"clearance {scene.effective_clearance:g} mm" if clearance else ""
    _title(ax, f"{head}\n{counts or 'no obstacles'}" + (f"; {extra}" if extra else ""))
    handles: list[Any] = []
    if legend:
        from matplotlib.lines import Line2D
        from matplotlib.patches import Patch

        shown = entries[:16]
        handles = [
            Patch(facecolor=cast(Any, rgba), edgecolor="black", linewidth=0.4, label=_short(k, 40))
            for k, rgba in shown
        ]
        if len(entries) > len(shown):
            handles.append(Patch(facecolor="white", label=f"... {len(entries) - len(shown)} more layers"))
        handles.append(
            Line2D([], [], color="tab:green", ls="--", lw=1.0, marker="o", ms=5, label="structure (vertices)")
        )
        if clearance:
            handles.append(Patch(facecolor=_ZONE, label=f"clearance {scene.effective_clearance:g} mm"))
        if ids:
            handles.append(Line2D([], [], lw=0, label="grey numbers: obstacle ids"))
    return _save(fig, ax, targets, dpi, handles)


def plot_result(
    result: PlanResult,
    path_png: str | Path,
    path_svg: str | Path | None = None,
    title: str | None = None,
) -> None:
    """Draw ``result`` and save it as PNG (and SVG when ``path_svg`` is given).

    Shows the workspace, the obstacles as the scene lists them (:func:`draw_obstacles`:
    points as dots, circles, polygons, regions with holes, polyline bands and rasters
    filled; those left out by height grey) with their clearance zones, each leg's path
    (legs without a path as a dashed chord), the vertices numbered, and the status in
    the title. Equal aspect, mm.
    """
    from beadpath.plotlib import import_matplotlib

    import_matplotlib()  # first: leanly in the command line (beadpath.plotlib)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from beadpath.plotmarks import bead_footprint, legend_outside, obstacle_ids, scale_bar
    from beadpath.sceneinfo import kept_masks

    scene = result.scene
    # the figure follows the workspace's shape; fixed margins (no second layout pass per file)
    w, h = scene.workspace.width, scene.workspace.height
    height = min(9.0, max(4.0, 6.3 * h / w + 1.2))
    fig, ax = _figure((9.5, height))
    fig.subplots_adjust(left=0.08, right=0.74, bottom=0.55 / height, top=1 - 0.7 / height)
    draw_obstacles(ax, scene, clearance=True)
    statuses: list[str] = []
    for leg in result.legs:
        colour = _STATUS_COLOURS.get(leg.status, "black")
        statuses.append(leg.status)
        if leg.status == "exact" and len(leg.points):
            bead_footprint(ax, leg.points, scene.bead_width, colour)
            ax.plot(leg.points[:, 0], leg.points[:, 1], "-", color=colour, linewidth=1.6, zorder=4)
        else:
            ax.plot(
                [leg.start[0], leg.goal[0]],
                [leg.start[1], leg.goal[1]],
                "--",
                color=colour,
                linewidth=1.0,
                alpha=0.8,
                zorder=4,
            )
    _draw_vertices(ax, scene, chords=False)
    _frame(ax, scene)
    masks = kept_masks(scene)
    obstacle_ids(ax, scene, np.concatenate([masks[k] for k in OBSTACLE_LISTS]))
    scale_bar(ax)
    exact = sum(leg.status == "exact" for leg in result.legs)
    head = title or (scene.name or "scene")
    _title(ax, f"{head}\n{result.planner}: {result.status} ({exact}/{len(result.legs)} legs exact)")
    blue = _STATUS_COLOURS["exact"]
    handles: list[Any] = [
        Line2D([], [], color=blue, lw=1.6, label="path (exact leg)"),
        Line2D([], [], color=blue, lw=7, alpha=0.25, label=f"bead ({scene.bead_width:g} mm)"),
    ]
    for st in dict.fromkeys(s for s in statuses if s != "exact"):
        colour = _STATUS_COLOURS.get(st, "black")
        handles.append(Line2D([], [], color=colour, ls="--", label=f"{st} leg (chord)"))
    handles += [
        Line2D([], [], color="tab:green", lw=0, marker="o", label="structure vertex"),
        Patch(facecolor=_OBSTACLE, edgecolor="black", linewidth=0.4, label="obstacle (grey: its id)"),
        Patch(facecolor=_ZONE, label=f"clearance {scene.effective_clearance:g} mm"),
    ]
    legend_outside(ax, handles)
    fig.savefig(path_png, dpi=110)
    if path_svg is not None:
        fig.savefig(path_svg)


# --------------------------------------------------------------------------- prints

#: Colour of a travel (dashed), of a lifted travel (dash-dot, a ``^`` where the nozzle
#: rises and a ``v`` where it comes down) and of a travel without a clear path (a dotted chord).
TRAVEL_COLOUR = "#e6007e"
LIFT_COLOUR = "#7f00ff"
NO_TRAVEL_COLOUR = "tab:red"
#: The colour map of the print order (first stroke dark, last light).
ORDER_CMAP = "viridis"


def _order_colours(n: int) -> list[tuple[float, float, float, float]]:
    """``n`` colours of :data:`ORDER_CMAP`, first to last (its top end left out: too pale)."""
    from matplotlib import colormaps

    cmap = colormaps[ORDER_CMAP]
    return [cast(Any, tuple(cmap(0.85 * i / max(n - 1, 1)))) for i in range(n)]


def _pass_start(stroke: Any, p: Any) -> tuple[float, float]:
    """Where pass ``p`` of ``stroke`` starts: vertex ``start_vertex`` (closed), the last
    vertex (open, reversed) or the first."""
    v = stroke.vertices
    if stroke.closed:
        return tuple(v[p.start_vertex % len(v)])  # type: ignore[return-value]
    return tuple(v[-1] if p.reversed else v[0])  # type: ignore[return-value]


def _pass_end(stroke: Any, p: Any) -> tuple[float, float]:
    """Where pass ``p`` of ``stroke`` ends (a closed stroke: where it started)."""
    if stroke.closed:
        return _pass_start(stroke, p)
    v = stroke.vertices
    return tuple(v[0] if p.reversed else v[-1])  # type: ignore[return-value]


def _travel_xy(t: Any) -> tuple[np.ndarray, bool]:
    """A travel's drawn points and whether it has a path (else its chord)."""
    if t.status == "exact" and len(t.points):
        return np.asarray(t.points, np.float64).reshape(-1, 2), True
    return np.array([t.start, t.goal], np.float64), False


def _draw_plan(ax: Any, plan: Any, stroke: Any, colour: Any, band: bool) -> None:
    """A stroke plan's legs (exact: the path; else the chord dashed in the status colour),
    with its bead (``band``: the path swept by the bead width) beneath, light."""
    chunks = []
    for k, leg in enumerate(plan.legs):
        if leg.status == "exact" and len(leg.points):
            pts = np.asarray(leg.points, np.float64).reshape(-1, 2)
            chunks.append(pts)
            ax.plot(
                pts[:, 0], pts[:, 1], "-", color=colour, linewidth=1.8, zorder=4.2, solid_capstyle="round"
            )
        else:
            a = stroke.vertices[k]
            b = stroke.vertices[(k + 1) % len(stroke.vertices)]
            ax.plot(
                [a[0], b[0]], [a[1], b[1]], "--", color=_STATUS_COLOURS.get(leg.status, "black"),
                linewidth=1.2, zorder=4.2,
            )  # fmt: skip
    if band and chunks:
        from matplotlib.path import Path as MPath

        verts = np.concatenate(chunks)
        codes = np.full(len(verts), MPath.LINETO, MPath.code_type)
        codes[np.cumsum([0] + [len(c) for c in chunks[:-1]])] = MPath.MOVETO
        rgba = (*colour[:3], 0.22)
        coll = _data_width_collection(
            [MPath(verts, codes)],
            np.array([stroke.bead_width]),
            facecolors="none",
            edgecolors=[rgba],
            zorder=3.5,
        )
        ax.add_collection(coll, autolim=False)


def _draw_travel(ax: Any, t: Any) -> None:
    xy, ok = _travel_xy(t)
    if not ok:
        ax.plot(xy[:, 0], xy[:, 1], ":", color=NO_TRAVEL_COLOUR, linewidth=1.4, zorder=4.6)
        ax.plot(*xy.mean(axis=0), "x", color=NO_TRAVEL_COLOUR, markersize=8, mew=2, zorder=4.7)
        return
    if t.lift:
        ax.plot(xy[:, 0], xy[:, 1], "-.", color=LIFT_COLOUR, linewidth=1.6, zorder=4.6)
        ax.plot(xy[0, 0], xy[0, 1], "^", color=LIFT_COLOUR, markersize=7, zorder=4.7)
        ax.plot(xy[-1, 0], xy[-1, 1], "v", color=LIFT_COLOUR, markersize=7, zorder=4.7)
    else:
        ax.plot(xy[:, 0], xy[:, 1], "--", color=TRAVEL_COLOUR, linewidth=1.6, zorder=4.6, dashes=(4, 2))


def _find_layer(result: PrintResult, layer: int) -> Any:
    for lay in result.layers:
        if lay.index == layer:
            return lay
    have = f"{result.layers[0].index} .. {result.layers[-1].index}" if result.layers else "none"
    raise InvalidInputError.of("layer", repr(layer), f"the print's layers are {have}")


def _print_order(result: PrintResult, layers: Sequence[Any]) -> list[int]:
    """The strokes in print order: the summary's ``order``, else their first passes'."""
    order = [int(i) for i in (result.summary.get("order") or [])]
    seen = dict.fromkeys(order)
    for lay in layers:
        for p in lay.passes:
            if p.kind == "stroke":
                seen.setdefault(result.plans[p.plan].stroke)
    return list(seen)


@dataclass
class PrintMarks:
    """What a print figure draws, from one walk over its layers' passes
    (:func:`print_marks`)."""

    #: Stroke index -> its place in the order drawn (0 first).
    rank: dict[int, int]
    #: ``(plan, stroke)``, each stroke plan once, in pass order.
    plans: list[tuple[Any, Any]]
    #: The distinct travels (by ends, lift, status and length), in pass order.
    travels: list[Any]
    #: Stroke index -> the first and last point of its first pass.
    starts: dict[int, tuple[tuple[float, float], tuple[float, float]]]


def print_marks(result: PrintResult, layers: Sequence[Any], layer: int | None) -> PrintMarks:
    """The strokes, plans, travels and pass ends a print figure of ``layers`` draws: the
    strokes ranked in the print's order (:func:`_print_order`), or in the layer's own
    order when ``layer`` is given (``layers`` is then that layer alone)."""
    order = _print_order(result, layers)
    if layer is not None:  # this layer's own order
        order = [result.plans[p.plan].stroke for p in layers[0].passes if p.kind == "stroke"]
    rank = {s: i for i, s in enumerate(dict.fromkeys(order))}
    plans: dict[int, tuple[Any, Any]] = {}
    travels: dict[Any, Any] = {}
    starts: dict[int, tuple[tuple[float, float], tuple[float, float]]] = {}
    for lay in layers:
        for p in lay.passes:
            if p.kind == "travel" and p.travel is not None:
                t = p.travel
                travels.setdefault((t.start, t.goal, t.lift, t.status, round(float(t.length), 6)), t)
                continue
            plan = result.plans[p.plan]
            stroke = result.strokes[plan.stroke]
            plans.setdefault(plan.index, (plan, stroke))
            starts.setdefault(plan.stroke, (_pass_start(stroke, p), _pass_end(stroke, p)))
    return PrintMarks(rank, list(plans.values()), list(travels.values()), starts)


def plot_print(
    result: PrintResult,
    layer: int | None = None,
    paths: str | Path | Sequence[str | Path] = (),
    *,
    title: str | None = None,
    clearance: bool = True,
    legend: bool = True,
    dpi: int = 110,
) -> ScenePlot:
    """Draw a planned print into each of ``paths`` (``.png``, ``.svg`` or ``.pdf``).

    ``layer`` (a layer index) draws that layer: its strokes in its print order, each
    coloured by its place in the order (:data:`ORDER_CMAP`, first dark) and numbered
    1, 2, ... at its start (a dot; a square where it stops), its bead beneath, light; its
    travels dashed (:data:`TRAVEL_COLOUR`), lifted ones dash-dot with ``^``/``v`` where the
    nozzle rises and comes down (:data:`LIFT_COLOUR`), travels without a clear path as a
    dotted red chord; the obstacles that meet the layer's band of heights as
    :func:`draw_obstacles` draws them (with their clearance zones when ``clearance``),
    the others light grey. ``layer=None`` draws the whole print: every stroke plan, the
    strokes numbered in the print's order (``summary["order"]``), every distinct travel
    of every layer, the obstacles that meet any layer. Equal aspect, mm; PNG at ``dpi``.
    Returns the :class:`ScenePlot` (pixel of a scene point in the PNG)."""
    from beadpath.sceneinfo import obstacle_bounds

    targets = check_plot_paths([paths] if isinstance(paths, (str, Path)) else list(paths), "paths")
    scene = result.scene
    layers = list(result.layers) if layer is None else [_find_layer(result, layer)]
    kept = layer_masks(scene, [lay.band for lay in layers])
    # the figure's height follows the workspace's shape (the axes keep equal aspect)
    w, h = scene.workspace.width, scene.workspace.height
    right = 0.72 if legend else 0.97
    height = min(9.0, max(4.5, 9.5 * (right - 0.09) * h / w / 0.8 + 0.3))
    fig, ax = _figure((9.5, height), dpi)
    fig.subplots_adjust(left=0.09, right=right, bottom=0.5 / height, top=1 - 0.85 / height)
    band = (min(lay.band[0] for lay in layers), max(lay.band[1] for lay in layers)) if layers else None
    colours, entries = obstacle_colours(scene, by_source=True, kept=kept, band=band)
    draw_obstacles(ax, scene, colours, clearance=clearance, kept=kept)
    marks = print_marks(result, layers, layer)
    rank, starts, travels = marks.rank, marks.starts, marks.travels
    palette = _order_colours(len(rank))
    for plan, stroke in marks.plans:
        _draw_plan(ax, plan, stroke, palette[rank[plan.stroke]], band=layer is not None)
    for t in travels:
        _draw_travel(ax, t)
    step = max(1, math.ceil(len(starts) / MAX_VERTEX_LABELS))
    at: dict[tuple[float, float], list[int]] = {}  # strokes starting at one point: one label
    for s, (a, b) in starts.items():
        colour = palette[rank[s]]
        ax.plot(*a, "o", color=colour, markeredgecolor="black", markersize=6, zorder=5)
        ax.plot(*b, "s", color=colour, markeredgecolor="black", markersize=4, zorder=5)
        if rank[s] % step == 0:
            at.setdefault((round(a[0], 6), round(a[1], 6)), []).append(rank[s])
    for a, ranks in at.items():
        ranks.sort()
        ax.annotate(
            ",".join(str(r + 1) for r in ranks), a, textcoords="offset points", xytext=(6, 6), fontsize=9,
            zorder=6, color="black",
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": palette[ranks[0]], "lw": 1},
            annotation_clip=False,  # stroke starts lie in the workspace
        )  # fmt: skip
    _frame(ax, scene, obstacle_bounds(scene))
    from beadpath.plotmarks import obstacle_ids, scale_bar

    obstacle_ids(ax, scene, np.concatenate([kept[k] for k in OBSTACLE_LISTS]))
    scale_bar(ax)
    head = title or scene.name or "print"
    m = layers[0].metrics if layer is not None else result.metrics
    where = (
        f"layer {layers[0].index} (z {layers[0].z:g} mm)"
        if layer is not None
        else f"{len(result.layers)} layers"
    )
    _title(
        ax,
        f"{head}\n{result.planner}: {result.status}; {where}: {len(rank)} strokes, "
        f"{int(m.get('travels', len(travels)))} travels ({float(m.get('travel_length', 0.0)):.0f} mm), "
        f"{int(m.get('lifts', 0))} lifts",
    )
    if legend:
        from matplotlib.lines import Line2D
        from matplotlib.patches import Patch

        handles: list[Any] = []
        if palette:
            handles.append(Line2D([], [], color=palette[0], lw=1.8, marker="o", label="stroke 1 (first)"))
            if len(palette) > 1:
                handles.append(
                    Line2D(
                        [],
                        [],
                        color=palette[-1],
                        lw=1.8,
                        marker="o",
                        label=f"stroke {len(palette)} (last)",
                    )
                )
            handles.append(Line2D([], [], color="black", lw=0, marker="s", ms=4, label="stroke end"))
        handles.append(Line2D([], [], color=TRAVEL_COLOUR, ls="--", lw=1.6, label="travel"))
        if any(t.lift for t in travels):
            handles.append(
                Line2D([], [], color=LIFT_COLOUR, ls="-.", lw=1.6, marker="^", label="lifted travel")
            )
        if any(t.status != "exact" for t in travels):
            handles.append(Line2D([], [], color=NO_TRAVEL_COLOUR, ls=":", lw=1.4, label="no clear travel"))
        if layer is not None and palette:
            widths = sorted({result.strokes[s].bead_width for s in rank})
            label = "bead (" + ", ".join(f"{w:g}" for w in widths) + " mm)"
            handles.append(Line2D([], [], color=palette[0], lw=7, alpha=0.22, label=label))
        if clearance:
            handles.append(Patch(facecolor=_ZONE, label=f"clearance {scene.effective_clearance:g} mm"))
        handles += [
            Patch(facecolor=cast(Any, rgba), edgecolor="black", linewidth=0.4, label=_short(k, 40))
            for k, rgba in entries[:12]
        ]
        handles.append(Line2D([], [], lw=0, label="grey numbers: obstacle ids"))
    return _save(fig, ax, targets, dpi, handles if legend else None)
