"""The animation of an online print (``beadpath simulate``; ``docs/online.md``,
"Simulate"): the nozzle printing the structure while the site reveals itself.

Each frame shows the workspace and the structure's vertices; the obstacles (grey: the
scene's, known from the start; purple: hidden, drawn faint until the sensor sees them,
then solid; orange: added by an event; brown: moved), their clearance zones, the shape
the planner plans around dashed when it differs (a seen obstacle grown by the sensor's
margin, or off by its noise), a removed obstacle fading out, the ids of the obstacles
that change (and of the scene's, up to :data:`MAX_LABELS`); the bead printed so far
(the bead width in mm) and its centre line; the committed look-ahead (solid) and the
path ahead (dashed); the nozzle with the sensor's range (and its field of view when
under 360 degrees); each re-plan for a few frames: the path before in red dashed, after
in green, where it starts marked; and the clock, the length printed and the re-plans.

The frames are spaced evenly in printed length, with one more at each re-plan (and
stop), at most ``frames`` in all; a re-plan's frame is held longer. They are drawn by
blitting: everything that does not change (axes, workspace, vertices, the scene's
obstacles that stay) is drawn once, and each frame only restores that and draws the
artists that change, reused from frame to frame. :class:`Animation` draws them;
:meth:`Animation.save_gif` writes the GIF (Pillow, one palette for every frame),
:meth:`Animation.save_html` the HTML player (:mod:`beadpath.online.player`) and
:meth:`Animation.save_png` one frame. :func:`animate` writes the files ``beadpath
simulate`` writes.

Why not ``FuncAnimation.save(writer=PillowWriter)``: matplotlib's writers draw every
frame from scratch (``save`` does not blit) and PillowWriter gives Pillow full-colour
frames to reduce one by one; the frames here are drawn once and reduced to one palette,
and the GIF and the HTML player share them (on the example, 120 frames: 41 s of CPU and a
2.2 MB GIF through PillowWriter, 5 s and 0.6 MB here). The GIF is what PillowWriter writes
(Pillow's ``save_all``), with per-frame durations.
"""

from __future__ import annotations

import io
import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from beadpath.errors import InvalidInputError
from beadpath.online.pieces import sample
from beadpath.online.result import SimulationResult
from beadpath.online.timeline import SAME, Timeline
from beadpath.outputs import writing
from beadpath.toolpath import Arc, Element

__all__ = [
    "ACTED",
    "ANIMATION_FORMATS",
    "DEFAULT_FRAMES",
    "MAX_FRAMES",
    "MAX_LABELS",
    "ORIGIN_COLOURS",
    "Animation",
    "animate",
]

#: The formats :func:`animate` writes, by name: the file each writes.
ANIMATION_FORMATS = {"gif": "animation.gif", "html": "animation.html"}
#: The actions a frame is held for and highlighted (a ``kept`` change, or ``planned``:
#: what was known at the start, changes no path).
ACTED = ("replanned", "stopped")
#: Frames of an animation unless told.
DEFAULT_FRAMES = 120
#: The most frames an animation may have.
MAX_FRAMES = 1000
#: The most obstacle ids written on a frame (those that change first, then the scene's).
MAX_LABELS = 150
#: Obstacle colours by origin (:class:`~beadpath.online.world.Tracked`).
ORIGIN_COLOURS = {"scene": "#595959", "hidden": "tab:purple", "added": "tab:orange", "moved": "tab:brown"}

_ORIGIN_LABELS = {
    "scene": "scene obstacle",
    "hidden": "hidden (faint: unseen)",
    "added": "added by an event",
    "moved": "moved",
}
_ZONE = (1.0, 0.80, 0.80)
_BEAD = "tab:blue"
_LOOKAHEAD = "#111111"
_AHEAD = "#1f4e9c"
_BEFORE = "tab:red"
_AFTER = "#1a9e1a"
_SENSOR = "#d4a000"
#: Alpha of a body, a zone and an id by state (absent, lurking, known), and of a gone one
#: as it fades.
_BODY_ALPHA = (0.0, 0.22, 0.9)
_ZONE_ALPHA = (0.0, 0.25, 0.75)
_LABEL_ALPHA = (0.0, 0.45, 1.0)


def _check_int(name: str, value: Any, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not lo <= value <= hi:
        raise InvalidInputError.of(name, repr(value), f"must be a whole number in {lo} .. {hi}")
    return int(value)


def _check_number(name: str, value: Any, lo: float, hi: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not lo <= float(value) <= hi:
        raise InvalidInputError.of(name, repr(value), f"must be a number in {lo:g} .. {hi:g}")
    return float(value)


class _Polyline:
    """A path sampled once: its points and their lengths from its start, cut at any
    length by interpolation."""

    def __init__(self, elements: Sequence[Element], step: float) -> None:
        pts, _, ss = sample([(e, 0) for e in elements], step)
        self.pts, self.ss = pts, ss
        self.total = float(ss[-1]) if len(ss) else 0.0

    def at(self, s: float) -> np.ndarray:
        """The point ``s`` mm along."""
        if not len(self.ss):
            return np.array([np.nan, np.nan])
        return np.array([np.interp(s, self.ss, self.pts[:, 0]), np.interp(s, self.ss, self.pts[:, 1])])

    def between(self, s0: float, s1: float) -> np.ndarray:
        """The points from ``s0`` to ``s1`` mm along (both ends included; empty when
        ``s1 <= s0`` or the path is empty)."""
        s0, s1 = max(s0, 0.0), min(s1, self.total)
        if not len(self.ss) or s1 <= s0 + SAME:
            return np.zeros((0, 2))
        i0 = int(np.searchsorted(self.ss, s0, side="right"))
        i1 = int(np.searchsorted(self.ss, s1, side="left"))
        return np.vstack((self.at(s0), self.pts[i0:i1], self.at(s1)))


def _rgba(colour: Any) -> np.ndarray:
    from matplotlib.colors import to_rgba

    return np.array(to_rgba(colour), dtype=np.float64)


def _body_and_zone(t: Any, clearance: float, dot: float) -> tuple[Any, Any, Any]:
    """The paths of obstacle ``t``: its body (a point as a dot of radius ``dot``), its
    clearance zone and the shape planned around when it differs (else ``None``)."""
    import shapely
    from matplotlib.path import Path as MPath

    if t.kind == "circle":
        x, y, r = map(float, t.shape)
        body = MPath.circle((x, y), max(r, dot))
        zone = MPath.circle((x, y), r + clearance) if r + clearance > 0 else None
    else:
        ring = np.asarray(t.shape, dtype=np.float64)
        body = MPath(np.vstack((ring, ring[:1])), closed=True)
        zone = _shapely_path(shapely.Polygon(ring).buffer(clearance)) if clearance > 0 else None
    planned = None
    if t.planned is not None and _differs(t.planned, t.shape):
        if t.kind == "circle":
            px, py, pr = map(float, t.planned)
            planned = MPath.circle((px, py), max(pr, dot))
        else:
            ring = np.asarray(t.planned, dtype=np.float64)
            planned = MPath(np.vstack((ring, ring[:1])), closed=True)
    return body, zone, planned


def _differs(a: Any, b: Any) -> bool:
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape != b.shape or not np.allclose(a, b, rtol=0.0, atol=1e-9)


def _shapely_path(geom: Any) -> Any:
    """A shapely polygon (holes included) as one matplotlib path."""
    from matplotlib.path import Path as MPath
    from shapely.geometry.polygon import orient

    g = orient(geom, 1.0)
    rings = [np.asarray(g.exterior.coords)] + [np.asarray(r.coords) for r in g.interiors]
    verts = np.concatenate(rings)
    codes = np.full(len(verts), MPath.LINETO, dtype=MPath.code_type)
    k = 0
    for r in rings:
        codes[k] = MPath.MOVETO
        codes[k + len(r) - 1] = MPath.CLOSEPOLY
        k += len(r)
    return MPath(verts, codes)


def _numbers(e: Element) -> tuple[float, ...]:
    if isinstance(e, Arc):
        return (1.0, e.cx, e.cy, e.r, e.start, e.sweep)
    return (0.0, *e.start, *e.end)


def _same(a: Element, b: Element) -> bool:
    """``a`` and ``b`` are the same element (to 1e-6)."""
    va, vb = _numbers(a), _numbers(b)
    return len(va) == len(vb) and all(abs(x - y) <= 1e-6 for x, y in zip(va, vb, strict=True))


def _differing(before: Sequence[Element], after: Sequence[Element]) -> tuple[list[Element], list[Element]]:
    """``before`` and ``after`` without the elements they share at their start and end
    (a re-plan changes a part of the path; the rest is drawn once, as the path ahead)."""
    i = 0
    while i < min(len(before), len(after)) and _same(before[i], after[i]):
        i += 1
    j = 0
    while j < min(len(before), len(after)) - i and _same(before[-1 - j], after[-1 - j]):
        j += 1
    return list(before[i : len(before) - j]), list(after[i : len(after) - j])


def _wrap(text: str, width: int = 72, lines: int = 3) -> str:
    """``text`` in at most ``lines`` lines of ``width`` characters (the last shortened)."""
    import textwrap

    return "\n".join(textwrap.wrap(text, width, max_lines=lines, placeholder=" \u2026"))


def _short(text: str, n: int) -> str:
    return text if len(text) <= n else text[: n - 1] + "\u2026"


class Animation:
    """The frames of ``result`` (see the module docs): at most ``frames`` (2 ..
    :data:`MAX_FRAMES`), ``dpi`` dots per inch of a 6.4 x 7.2 inch figure (40 .. 300),
    ``fps`` frames a second (a re-plan's frame held ``hold`` s, the last twice that),
    each re-plan shown on ``highlight`` frames.

    >>> import beadpath as bp
    >>> ev = {"sensor": {"range": 150}, "hidden": {"circles": [[400, 120, 25]]}}
    >>> r = bp.simulate(bp.Scene.paper("closed", "periodic", 9), ev, "tangent", offline=False)
    >>> a = Animation(r, frames=12, dpi=40)
    >>> len(a.render()), a.size
    (12, (256, 288))
    """

    def __init__(
        self,
        result: SimulationResult,
        frames: int = DEFAULT_FRAMES,
        *,
        dpi: int = 80,
        fps: float = 10.0,
        hold: float = 1.0,
        highlight: int = 6,
    ) -> None:
        if not isinstance(result, SimulationResult):
            raise InvalidInputError.of("result", type(result).__name__, "expected a SimulationResult")
        self.frames = _check_int("frames", frames, 2, MAX_FRAMES)
        self.dpi = _check_int("dpi", dpi, 40, 300)
        self.fps = _check_number("fps", fps, 0.1, 100.0)
        self.hold = _check_number("hold", hold, 0.0, 60.0)
        self.highlight = _check_int("highlight", highlight, 1, MAX_FRAMES)
        self.result = result
        self.timeline = Timeline(result)
        self.lengths, self.moments = self._schedule()
        self.shown = self._shown()
        self.durations = self._durations()
        #: Render time of the last :meth:`render` (s).
        self.render_s = 0.0
        self._images: list[np.ndarray] | None = None
        self._paletted_frames: list[Any] | None = None

    # ----------------------------------------------------------------- schedule

    def _schedule(self) -> tuple[np.ndarray, dict[int, int]]:
        """The printed length of each frame, and the frame of each re-plan or stop
        (change index -> frame)."""
        tl = self.timeline
        events = [c for c in self.result.changes if c.action in ACTED]
        keep = events[: self.frames // 3]
        base = np.linspace(0.0, tl.total, self.frames - len(keep))
        lengths = np.sort(np.concatenate((base, [c.at_length for c in keep])))
        moments: dict[int, int] = {}
        for c in events:
            moments[c.index] = min(int(np.searchsorted(lengths, c.at_length - SAME)), len(lengths) - 1)
        return lengths, moments

    def _shown(self) -> list[int | None]:
        """The change highlighted on each frame (``None``: none): a re-plan or stop from
        its frame on, for ``highlight`` frames or until the next."""
        shown: list[int | None] = [None] * len(self.lengths)
        for index, k in sorted(self.moments.items(), key=lambda kv: (kv[1], kv[0])):
            for j in range(k, min(k + self.highlight, len(shown))):
                shown[j] = index
        return shown

    def _durations(self) -> list[int]:
        step = round(1000.0 / self.fps)
        out = [step] * len(self.lengths)
        for k in set(self.moments.values()):
            out[k] = max(step, round(1000.0 * self.hold))
        out[-1] = max(step, round(2000.0 * self.hold))
        return out

    # ----------------------------------------------------------------- figure

    def _build(self) -> None:
        """The figure, its static artists and the artists each frame changes."""
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.collections import PathCollection
        from matplotlib.figure import Figure
        from matplotlib.patches import Circle, Rectangle, Wedge
        from matplotlib.path import Path as MPath

        from beadpath.plot import _data_width_collection

        r, tl = self.result, self.timeline
        scene = r.world
        w, h = scene.workspace.width, scene.workspace.height
        fig = Figure(figsize=(6.4, 7.2), dpi=self.dpi)
        self.canvas = FigureCanvasAgg(fig)
        self.fig = fig
        ax = fig.add_axes((0.09, 0.16, 0.88, 0.74))
        self.ax = ax
        pad = 0.02 * max(w, h)
        ax.set_xlim(-pad, w + pad)
        ax.set_ylim(-pad, h + pad)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        ax.set_xlabel("x (mm)", fontsize=8)
        ax.set_ylabel("y (mm)", fontsize=8)
        ax.add_patch(Rectangle((0, 0), w, h, fill=False, edgecolor="black", linewidth=1.0, zorder=3))
        sensor = r.sensor
        s_text = "perfect map" if sensor is None else f"sensor {sensor['range']:g} mm"
        if sensor is not None and sensor.get("fov", 360.0) < 360.0:
            s_text += f", {sensor['fov']:g}\u00b0"
        fig.suptitle(
            f"{_short(r.scene.name or 'scene', 40)}: {r.planner} ({r.strategy}), {r.outcome}\n"
            f"{s_text}, look-ahead {r.lookahead:g} mm, {r.speed:g} mm/s",
            fontsize=9,
            y=0.985,
        )
        verts = np.asarray(tl.vertices, dtype=np.float64)
        ax.plot(verts[:, 0], verts[:, 1], "o", color="darkgreen", markersize=4, zorder=6)
        for i, (x, y) in enumerate(verts):
            ax.annotate(str(i), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7, zorder=6)

        # obstacles: static (the scene's that stay, planned as they are) and changing
        clearance = scene.effective_clearance
        dot = 0.004 * max(w, h)
        obstacles = r.obstacles
        paths = [_body_and_zone(t, clearance, dot) for t in obstacles]
        static = [
            t.origin == "scene" and math.isinf(tl.gone_at[t.id]) and paths[t.id][2] is None for t in obstacles
        ]
        self.dyn = np.array([t.id for t in obstacles if not static[t.id]], dtype=np.int64)
        colours = np.array([_rgba(ORIGIN_COLOURS.get(t.origin, "black")) for t in obstacles]).reshape(-1, 4)
        self._colours = colours
        still = [t.id for t in obstacles if static[t.id]]
        zones = [paths[i][1] for i in still if paths[i][1] is not None]
        if zones:
            ax.add_collection(
                PathCollection(zones, facecolors=[(*_ZONE, _ZONE_ALPHA[2])], edgecolors="none", zorder=1),
                autolim=False,
            )
        if still:
            face = colours[still].copy()
            face[:, 3] = _BODY_ALPHA[2]
            ax.add_collection(
                PathCollection([paths[i][0] for i in still], facecolors=face, edgecolors="none", zorder=2),
                autolim=False,
            )
        # the ids: those that change first, then the scene's; as text paths in mm (one
        # collection: a frame draws them in one call, not one text at a time)
        from matplotlib.text import TextPath

        ax.apply_aspect()
        (x0, _), (x1, _) = ax.transData.transform([(0.0, 0.0), (1.0, 0.0)])
        mm_per_pt = self.dpi / 72.0 / abs(x1 - x0)
        size, off = 6.0 * mm_per_pt, 3.0 * mm_per_pt
        labelled = (list(self.dyn) + still)[:MAX_LABELS]
        text_paths = {}
        for i in labelled:
            t = obstacles[i]
            x, y = (t.shape[0], t.shape[1]) if t.kind == "circle" else np.mean(np.asarray(t.shape), axis=0)
            text_paths[i] = TextPath((float(x) + off, float(y) + off), str(i), size=size)
        label_colours = colours.copy()
        label_colours[:, :3] *= 0.7
        fixed = [i for i in labelled if static[i]]
        if fixed:
            ax.add_collection(
                PathCollection(
                    [text_paths[i] for i in fixed],
                    facecolors=label_colours[fixed],
                    edgecolors="none",
                    zorder=7,
                ),
                autolim=False,
            )
        self._label_idx = [k for k, i in enumerate(self.dyn) if i in text_paths]
        self._label_colours = (
            label_colours[self.dyn[self._label_idx]] if self._label_idx else np.zeros((0, 4))
        )

        animated: list[Any] = []

        def add(artist: Any) -> Any:
            artist.set_animated(True)
            animated.append(artist)
            return artist

        self._zone_idx = [k for k, i in enumerate(self.dyn) if paths[i][1] is not None]
        self.zones = add(
            PathCollection([paths[self.dyn[k]][1] for k in self._zone_idx], edgecolors="none", zorder=1)
        )
        self.bodies = add(PathCollection([paths[i][0] for i in self.dyn], linewidths=0.6, zorder=2))
        self._planned_idx = [k for k, i in enumerate(self.dyn) if paths[i][2] is not None]
        self.planned = add(
            PathCollection(
                [paths[self.dyn[k]][2] for k in self._planned_idx],
                facecolors="none",
                linestyles="--",
                linewidths=0.8,
                zorder=2.1,
            )
        )
        self.labels = add(
            PathCollection(
                [text_paths[int(self.dyn[k])] for k in self._label_idx], edgecolors="none", zorder=7
            )
        )
        for a in (self.zones, self.bodies, self.planned, self.labels):
            ax.add_collection(a, autolim=False)

        # the bead, the path ahead, the nozzle, the sensor
        self._step = step = max(w, h) / 500.0
        self._cache: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._printed = _Polyline([e for e, _ in tl.printed], step)
        self._plans = [_Polyline(p.elements, step) for p in tl.plans]
        self.bead = add(
            _data_width_collection(
                [MPath(np.zeros((1, 2)))],
                np.array([scene.bead_width]),
                facecolors="none",
                edgecolors=[(*_rgba(_BEAD)[:3], 0.35)],
                zorder=3.5,
            )
        )
        ax.add_collection(self.bead, autolim=False)
        kw: dict[str, Any] = {"solid_capstyle": "round", "animated": True}
        (self.centre,) = ax.plot([], [], "-", color=_BEAD, linewidth=1.2, zorder=4, **kw)
        (self.after_line,) = ax.plot([], [], "-", color=_AFTER, linewidth=2.2, alpha=0.9, zorder=4.4, **kw)
        (self.before_line,) = ax.plot([], [], "--", color=_BEFORE, linewidth=1.8, zorder=4.5, **kw)
        (self.ahead_line,) = ax.plot([], [], "--", color=_AHEAD, linewidth=1.0, zorder=4.2, **kw)
        (self.buffer_line,) = ax.plot([], [], "-", color=_LOOKAHEAD, linewidth=2.6, zorder=4.3, **kw)
        (self.from_mark,) = ax.plot([], [], "D", color=_BEFORE, markersize=5, zorder=4.6, animated=True)
        (self.nozzle_mark,) = ax.plot(
            [],
            [],
            "o",
            color="black",
            markerfacecolor="white",
            markersize=7,
            mew=1.6,
            zorder=5,
            animated=True,
        )
        (self.stop_mark,) = ax.plot([], [], "X", color="tab:red", markersize=11, zorder=5.1, animated=True)
        for a in (
            self.centre, self.after_line, self.before_line, self.ahead_line, self.buffer_line,
            self.from_mark, self.nozzle_mark, self.stop_mark,
        ):  # fmt: skip
            animated.append(a)
        self.range_patch = self.fov_patch = None
        if sensor is not None:
            rng = float(sensor["range"])
            self.range_patch = add(
                Circle(
                    (0, 0), rng, facecolor="none", edgecolor=_SENSOR, linestyle=":", linewidth=1.2, zorder=3.8
                )
            )
            ax.add_patch(self.range_patch)
            if sensor.get("fov", 360.0) < 360.0:
                self.fov_patch = add(
                    Wedge(
                        (0, 0), rng, 0, 1, facecolor=(*_rgba(_SENSOR)[:3], 0.15), edgecolor="none", zorder=3.7
                    )
                )
                ax.add_patch(self.fov_patch)
            else:
                self.range_patch.set_facecolor((*_rgba(_SENSOR)[:3], 0.08))
        # the clock and the note: drawn by Pillow on each frame (matplotlib lays a new
        # text out again at every frame, ten times the rest of a frame)
        from matplotlib import font_manager
        from PIL import ImageFont

        font = font_manager.findfont(font_manager.FontProperties(family="DejaVu Sans"))
        self._font = ImageFont.truetype(font, max(8, round(8.0 * self.dpi / 72.0)))
        self._small = ImageFont.truetype(font, max(7, round(7.0 * self.dpi / 72.0)))
        (bx0, by0), (bx1, by1) = ax.transAxes.transform([(0.0, 0.0), (1.0, 1.0)])
        height = fig.bbox.height
        self._text_box = (float(bx0), float(height - by1), float(bx1), float(height - by0))
        self._legend(fig)
        self._animated = sorted(animated, key=lambda a: a.get_zorder())
        self.canvas.draw()
        self._background = self.canvas.copy_from_bbox(fig.bbox)

    def _legend(self, fig: Any) -> None:
        from matplotlib.lines import Line2D
        from matplotlib.patches import Patch

        origins = {t.origin for t in self.result.obstacles}
        h: list[Any] = [
            Patch(color=ORIGIN_COLOURS[o], label=_ORIGIN_LABELS[o])
            for o in ("scene", "hidden", "added", "moved")
            if o in origins
        ]
        h += [
            Patch(color=(*_ZONE, _ZONE_ALPHA[2]), label="clearance zone"),
            Line2D([], [], color=_BEAD, linewidth=4, alpha=0.5, label="printed bead"),
            Line2D([], [], color=_LOOKAHEAD, linewidth=2.6, label="committed look-ahead"),
            Line2D([], [], color=_AHEAD, linestyle="--", label="path ahead"),
            Line2D([], [], color=_BEFORE, linestyle="--", linewidth=1.8, label="re-plan: before"),
            Line2D([], [], color=_AFTER, linewidth=2.2, label="re-plan: after"),
        ]
        if self.result.sensor is not None:
            h.append(Line2D([], [], color=_SENSOR, linestyle=":", label="sensor range"))
        fig.legend(
            handles=h, loc="lower center", ncol=3, fontsize=7, frameon=False, bbox_to_anchor=(0.5, 0.0)
        )

    # ----------------------------------------------------------------- frames

    def _update(self, k: int) -> tuple[str, str]:
        """Set the changing artists to frame ``k``; its clock and note."""
        r, tl = self.result, self.timeline
        s = float(self.lengths[k])
        # the obstacles
        states = tl.states(s)[self.dyn]
        gone = tl.gone_at[self.dyn]
        known = tl.known_at[self.dyn]
        body = np.array(_BODY_ALPHA)[np.minimum(states, 2)]
        zone = np.array(_ZONE_ALPHA)[np.minimum(states, 2)]
        label = np.array(_LABEL_ALPHA)[np.minimum(states, 2)]
        fading = states == 3
        if fading.any():
            fade = 3.0 * tl.total / max(self.frames - 1, 1)
            left = np.clip(1.0 - (s - gone[fading]) / max(fade, SAME), 0.0, 1.0)
            was = np.where(known[fading] <= gone[fading] + SAME, 2, 1)
            body[fading] = np.array(_BODY_ALPHA)[was] * left
            zone[fading] = np.array(_ZONE_ALPHA)[was] * left
            label[fading] = np.array(_LABEL_ALPHA)[was] * left
        face = self._colours[self.dyn].copy()
        face[:, 3] = body
        edge = face.copy()
        edge[:, :3] *= 0.6
        edge[:, 3] = np.where(states == 1, 0.6, body)  # an unseen obstacle: a faint fill, its outline
        self.bodies.set_facecolors(face)
        self.bodies.set_edgecolors(edge)
        zf = np.tile((*_ZONE, 0.0), (len(self._zone_idx), 1))
        zf[:, 3] = zone[self._zone_idx]
        self.zones.set_facecolors(zf)
        pe = face[self._planned_idx].copy()
        pe[:, 3] = np.where(states[self._planned_idx] == 2, 1.0, body[self._planned_idx])
        pe[states[self._planned_idx] == 1, 3] = 0.0  # the planner has not seen it yet
        self.planned.set_edgecolors(pe)
        lf = self._label_colours.copy()
        lf[:, 3] = label[self._label_idx]
        self.labels.set_facecolors(lf)
        # the bead and the path ahead
        from matplotlib.path import Path as MPath

        done = self._printed.between(0.0, s)
        self.bead.set_paths([MPath(done if len(done) else np.zeros((1, 2)))])
        self.centre.set_data(done[:, 0], done[:, 1])
        plan = self._plans[tl.plan_index(s)]
        buf = plan.between(s, s + tl.lookahead)
        rest = plan.between(s + tl.lookahead, plan.total)
        self.buffer_line.set_data(buf[:, 0], buf[:, 1])
        self.ahead_line.set_data(rest[:, 0], rest[:, 1])
        # the nozzle and the sensor
        nz = self._printed.at(s) if len(done) else np.asarray(tl.nozzle(s))
        self.nozzle_mark.set_data([nz[0]], [nz[1]])
        last = k == len(self.lengths) - 1
        stopped = last and r.outcome == "stopped"
        self.stop_mark.set_data(([nz[0]], [nz[1]]) if stopped else ([], []))
        if self.range_patch is not None:
            self.range_patch.set_center((nz[0], nz[1]))
        if self.fov_patch is not None and r.sensor is not None:
            hd = math.degrees(tl.heading(s))
            half = float(r.sensor["fov"]) / 2.0
            self.fov_patch.set_center((nz[0], nz[1]))
            self.fov_patch.set_theta1(hd - half)
            self.fov_patch.set_theta2(hd + half)
        # the re-plan shown
        shown = self.shown[k]
        replans = sum(1 for c in r.changes if c.from_point is not None and c.at_length <= s + SAME)
        clock = f"{tl.time(s):6.1f} s   {s:7.1f} / {tl.total:.1f} mm printed   re-plans {replans}/{r.replans}"
        note = ""
        if shown is not None:
            c = r.changes[shown]
            b, a = self._before_after(shown)
            self.before_line.set_data(b[:, 0], b[:, 1])
            self.after_line.set_data(a[:, 0], a[:, 1])
            fp = c.from_point
            self.from_mark.set_data(([fp[0]], [fp[1]]) if fp is not None else ([], []))
            lat = f", {c.latency_s * 1e3:.2f} ms" if c.from_point is not None else ""
            note = f"{c.at_length:.0f} mm: {_short(c.what(), 40)}: {c.action}{lat}"
            if c.action == "stopped":
                note += "\n" + _wrap(c.reason)
        else:
            for line in (self.before_line, self.after_line, self.from_mark):
                line.set_data([], [])
        if last:
            note = r.outcome if r.outcome == "completed" else _wrap("stopped: " + r.reason)
        return clock, note

    def _texts(self, image: Any, clock: str, note: str) -> None:
        """Write the clock (top left of the axes) and the note (bottom left) on ``image``."""
        from PIL import ImageDraw

        draw = ImageDraw.Draw(image)
        x0, y0, _, y1 = self._text_box
        pad = 3
        for text, font, top in ((clock, self._font, True), (note, self._small, False)):
            if not text:
                continue
            left, t, right, b = draw.multiline_textbbox((0, 0), text, font=font, spacing=2)
            w, h = right - left, b - t
            x = x0 + 6
            y = y0 + 6 if top else y1 - 6 - h - 2 * pad
            draw.rectangle(
                (x, y, x + w + 2 * pad, y + h + 2 * pad), fill=(255, 255, 255), outline=(200, 200, 200)
            )
            draw.multiline_text((x + pad - left, y + pad - t), text, font=font, fill=(20, 20, 20), spacing=2)

    def _before_after(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        """The points of change ``index``'s path before and after (sampled once)."""
        if index not in self._cache:
            c = self.result.changes[index]
            before, after = _differing(c.before, c.after)
            self._cache[index] = (
                _Polyline(before, self._step).pts if before else np.zeros((0, 2)),
                _Polyline(after, self._step).pts if after else np.zeros((0, 2)),
            )
        return self._cache[index]

    def render(self) -> list[np.ndarray]:
        """Draw every frame (blitting); each an ``(height, width, 3)`` array, kept."""
        if self._images is not None:
            return self._images
        t0 = time.perf_counter()
        self._build()
        from PIL import Image

        images = []
        renderer = self.canvas.get_renderer()
        size = self.canvas.get_width_height()
        for k in range(len(self.lengths)):
            self.canvas.restore_region(self._background)
            clock, note = self._update(k)
            for a in self._animated:
                if a.get_visible():
                    a.draw(renderer)
            image = Image.frombuffer("RGBA", size, self.canvas.buffer_rgba(), "raw", "RGBA", 0, 1).convert(
                "RGB"
            )
            self._texts(image, clock, note)
            images.append(np.asarray(image))
        self._images = images
        self.render_s = time.perf_counter() - t0
        return images

    @property
    def size(self) -> tuple[int, int]:
        """The frames' (width, height) in pixels."""
        return (round(6.4 * self.dpi), round(7.2 * self.dpi))

    def captions(self) -> list[str]:
        """A line per frame: the time, the length printed and the re-plan shown."""
        out = []
        for k, s in enumerate(self.lengths):
            text = f"{self.timeline.time(s):.1f} s, {s:.1f} mm printed"
            shown = self.shown[k]
            if shown is not None and self.moments.get(shown) == k:
                c = self.result.changes[shown]
                text += f"; {c.what()}: {c.action}"
            out.append(text)
        return out

    # ----------------------------------------------------------------- files

    def _paletted(self) -> list[Any]:
        """The frames in one palette (taken from the last frame and the re-plans'),
        as Pillow images."""
        from PIL import Image

        if self._paletted_frames is None:
            images = self.render()
            picks = sorted({len(images) - 1, 0, *list(self.moments.values())[:6]})
            sample_img = Image.fromarray(np.concatenate([images[k] for k in picks], axis=0))
            palette = sample_img.quantize(colors=256, method=Image.Quantize.MEDIANCUT)
            self._paletted_frames = [
                Image.fromarray(a).quantize(palette=palette, dither=Image.Dither.NONE) for a in images
            ]
        return self._paletted_frames

    def save_gif(self, path: str | Path) -> Path:
        """Write the animation as a GIF (looping); the path."""
        frames = self._paletted()
        p = Path(path)
        with writing(p):
            frames[0].save(p, save_all=True, append_images=frames[1:], duration=self.durations, loop=0)
        return p

    def save_html(self, path: str | Path) -> Path:
        """Write the HTML player (:mod:`beadpath.online.player`); the path."""
        from beadpath.online.player import write_player

        pngs = []
        for im in self._paletted():
            buf = io.BytesIO()
            im.save(buf, format="PNG", optimize=False)
            pngs.append(buf.getvalue())
        r = self.result
        marks = [
            (k, f"{r.changes[i].at_length:.0f} mm: {r.changes[i].action}")
            for i, k in sorted(self.moments.items())
        ]
        title = f"{r.scene.name or 'scene'}: {r.planner} ({r.strategy}), {r.outcome}"
        p = Path(path)
        with writing(p):
            write_player(p, pngs, self.durations, self.captions(), title, marks, self.size)
        return p

    def still(self) -> int:
        """The frame of the first re-plan (else of the first stop, else the middle one)."""
        for c in self.result.changes:
            if c.action == "replanned" and c.index in self.moments:
                return self.moments[c.index]
        if self.moments:
            return min(self.moments.values())
        return len(self.lengths) // 2

    def save_png(self, path: str | Path, frame: int | None = None) -> Path:
        """Write frame ``frame`` (default :meth:`still`) as a PNG; the path."""
        k = self.still() if frame is None else _check_int("frame", frame, 0, len(self.lengths) - 1)
        p = Path(path)
        with writing(p):
            self._paletted()[k].save(p, format="PNG", optimize=True)
        return p


def animate(
    result: SimulationResult,
    out_dir: str | Path,
    formats: Sequence[str] = ("gif",),
    frames: int = DEFAULT_FRAMES,
    still: bool = True,
    **options: Any,
) -> tuple[dict[str, Path], Animation]:
    """Write the animation of ``result`` into ``out_dir`` in ``formats`` (names of
    :data:`ANIMATION_FORMATS`), and with ``still`` the frame of the first re-plan as
    ``frame.png``; ``options`` are :class:`Animation`'s. The paths by name and the
    animation (its ``render_s``, ``lengths``, ``size``)."""
    for i, f in enumerate(formats):
        if f not in ANIMATION_FORMATS:
            raise InvalidInputError.of(
                f"formats[{i}]", repr(f), f"must be one of {', '.join(ANIMATION_FORMATS)}"
            )
    anim = Animation(result, frames, **options)
    out = Path(out_dir)
    paths: dict[str, Path] = {}
    with writing(out):
        out.mkdir(parents=True, exist_ok=True)
    if "gif" in formats:
        paths["animation.gif"] = anim.save_gif(out / "animation.gif")
    if "html" in formats:
        paths["animation.html"] = anim.save_html(out / "animation.html")
    if still:
        paths["frame.png"] = anim.save_png(out / "frame.png")
    return paths, anim
