"""A prepared site: a scene's obstacles kept with stable ids, changed one at a time, and
the planners prepared on it kept across plans (issue 17, part 1; ``docs/online.md``).

:class:`Site` wraps the core's ``Site`` (``crates/beadpath-core/src/site.rs``): a plan on
an unchanged site reuses each planner's grid, roadmap or tangent lists (``setup_s`` 0);
adding, removing or moving an obstacle makes a new revision, on which a kept planner is
prepared again when next asked. Every plan is the plan :func:`beadpath.plan` makes of
:meth:`Site.scene` (the same status and path). A site takes circles and polygons (a
scene's regions, polylines and rasters: not yet) and one structure.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from beadpath import _core
from beadpath.api import _flag, _float_params, _leg_options, _number, _plan_result
from beadpath.errors import InvalidInputError
from beadpath.scene import Scene, check_seed
from beadpath.toolpath import LegResult, PlanResult

__all__ = ["Site"]


class Site:
    """A prepared site made from ``scene`` (its workspace, clearance, bead width,
    structure and circles and polygons).

    Obstacles have ids, never reused: the scene's circles are ``0 .. c - 1`` and its
    polygons ``c ..``, then each added obstacle takes the next.

    >>> import beadpath as bp
    >>> site = bp.Site(bp.Scene.paper("open", "periodic", 9))
    >>> first = site.plan("tangent")
    >>> pipe = site.add_circle(400.0, 400.0, 30.0)
    >>> site.plan("tangent").status, site.revision
    ('exact', 1)
    """

    def __init__(self, scene: Scene) -> None:
        if not isinstance(scene, Scene):
            raise InvalidInputError.of("scene", type(scene).__name__, "expected a beadpath.Scene")
        if scene.is_print():
            raise InvalidInputError.of(
                "scene", "a print", "a Site plans one structure (a scene with structure:)"
            )
        o = scene.obstacles
        if o.regions or o.polylines or o.rasters:
            raise InvalidInputError.of(
                "scene.obstacles",
                "regions, polylines or rasters",
                "a Site takes circles and polygons only (yet)",
            )
        if not scene.is_plain():
            raise InvalidInputError.of(
                "scene.obstacles.sources", "heights", "a Site takes every obstacle (no height filtering yet)"
            )
        self._base = scene
        circles = [tuple(c) for c in o.circles]
        polygons = [[tuple(p) for p in poly] for poly in o.polygons]
        self._core = _core.Site(
            scene.workspace.width, scene.workspace.height, scene.effective_clearance, circles, polygons
        )
        self._shapes: dict[int, tuple[str, Any]] = {}
        for i, c in enumerate(circles):
            self._shapes[i] = ("circle", c)
        for j, poly in enumerate(polygons):
            self._shapes[len(circles) + j] = ("polygon", poly)

    # ----------------------------------------------------------------- obstacles

    def add_circle(self, x: float, y: float, radius: float) -> int:
        """Add a circle; its id. A bad value raises :class:`InvalidInputError` naming it
        (the site unchanged)."""
        vals = [_number(n, v, lenient=False) for n, v in (("x", x), ("y", y), ("radius", radius))]
        i = self._core.add_circle(*vals)
        self._shapes[i] = ("circle", tuple(vals))
        return int(i)

    def add_polygon(self, points: Any) -> int:
        """Add a simple polygon (``[(x, y), ...]``, at least 3 points); its id."""
        try:
            pts = np.asarray(points, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidInputError.of(
                "polygon", repr(points)[:80], "must be [(x, y), ...] numbers"
            ) from None
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise InvalidInputError.of("polygon", f"an array of shape {pts.shape}", "must be [(x, y), ...]")
        i = self._core.add_polygon(pts)
        self._shapes[i] = ("polygon", [tuple(p) for p in pts.tolist()])
        return int(i)

    def remove(self, id: int) -> None:
        """Take obstacle ``id`` off the site; :class:`InvalidInputError` naming ``id`` when
        the site has no such obstacle."""
        i = self._id(id)
        self._core.remove(i)
        del self._shapes[i]

    def move(self, id: int, dx: float, dy: float) -> int:
        """Move obstacle ``id`` by ``(dx, dy)`` mm; its new id (the old one is gone)."""
        i = self._id(id)
        dx, dy = (_number(n, v, lenient=False) for n, v in (("dx", dx), ("dy", dy)))
        kind, shape = self._shapes[i]
        if kind == "circle":
            x, y, r = shape
            new = self._core.add_circle(x + dx, y + dy, r)
            self._shapes[new] = ("circle", (x + dx, y + dy, r))
        else:
            moved = [(px + dx, py + dy) for px, py in shape]
            new = self._core.add_polygon(moved)
            self._shapes[new] = ("polygon", moved)
        self._core.remove(i)
        del self._shapes[i]
        return int(new)

    def _id(self, id: Any) -> int:
        if isinstance(id, bool) or not isinstance(id, (int, np.integer)) or int(id) not in self._shapes:
            raise InvalidInputError.of("id", repr(id), "no obstacle of the site has this id")
        return int(id)

    def ids(self) -> list[int]:
        """The ids of the obstacles, in the order the planners see them."""
        return [int(i) for i in self._core.ids()]

    @property
    def revision(self) -> int:
        """How many times the obstacles changed."""
        return int(self._core.revision)

    def __len__(self) -> int:
        return len(self._core)

    def scene(self) -> Scene:
        """The site as a scene: its obstacles now (circles, then polygons, each in id
        order), the rest as the scene it was made from."""
        d = self._base.to_dict()
        order = sorted(self._shapes)
        obstacles = dict(d.get("obstacles", {}))
        obstacles["circles"] = [list(self._shapes[i][1]) for i in order if self._shapes[i][0] == "circle"]
        obstacles["polygons"] = [
            [list(p) for p in self._shapes[i][1]] for i in order if self._shapes[i][0] == "polygon"
        ]
        d["obstacles"] = {k: v for k, v in obstacles.items() if v}
        return Scene.from_dict(d)

    # ----------------------------------------------------------------- planning

    def plan(
        self,
        planner: str = "astar",
        *,
        seed: int = 0,
        resolution: float | None = None,
        turn_tolerance: float | None = None,
        time_limit: float | None = None,
        smooth: str | None = None,
        fillet_radius: float | None = None,
        check_overlap: bool = True,
        avoid_beads: bool = False,
        **params: Any,
    ) -> PlanResult:
        """Plan the structure on the site as :func:`beadpath.plan` plans it on
        :meth:`scene` (the options are the same), with the planner kept across calls:
        ``setup_s`` is 0 when the site did not change since this planner's last plan."""
        scene = self.scene()
        seed, res_in, mode = _leg_options(scene, planner, seed, resolution, smooth)
        raw = self._core.plan(
            scene.structure.vertices,
            scene.structure.closed,
            planner,
            _float_params(params),
            scene.bead_width,
            seed,
            res_in,
            _number("turn_tolerance", turn_tolerance),
            _number("time_limit", time_limit),
            mode,
            _number("fillet_radius", fillet_radius, lenient=False),
            _flag("check_overlap", check_overlap),
            _flag("avoid_beads", avoid_beads),
        )
        return _plan_result(scene, raw, seed, self._renumbering())

    def prepare(
        self,
        planner: str = "tangent",
        *,
        graph: bool = False,
        max_graph_bytes: float | None = None,
        seed: int = 0,
        **params: Any,
    ) -> dict[str, float]:
        """Prepare ``planner`` (with ``params`` and ``seed``) on the site now, as its next
        :meth:`plan` or :meth:`plan_leg` would: ``{"setup_s": seconds}`` (0 when it was
        ready). With ``graph``, ``tangent``'s whole graph is built too (every wrap disc's
        tangent lists, complete; the queries then build none and answer the same), at most
        ``max_graph_bytes`` (default 1 GiB, past it a :class:`ResourceLimitError`), and the
        dict adds ``graph_s``, ``lists``, ``tangents`` and ``bytes``.

        >>> import beadpath as bp
        >>> site = bp.Site(bp.Scene.paper("open", "periodic", 9))
        >>> site.prepare("tangent", graph=True)["lists"]
        18
        """
        p = _float_params(params)
        seed = check_seed("seed", seed)
        if not _flag("graph", graph):
            return {"setup_s": self._core.prepare(planner, p, seed)}
        limit = _number("max_graph_bytes", max_graph_bytes)
        if limit is not None and not (0.0 <= limit < float("inf")):
            why = "must be a number of bytes >= 0"
            raise InvalidInputError.of("max_graph_bytes", repr(max_graph_bytes), why)
        return dict(self._core.prepare_graph(planner, p, seed, limit))

    def plan_leg(
        self,
        start: Any,
        goal: Any,
        planner: str = "tangent",
        *,
        seed: int = 0,
        resolution: float | None = None,
        **params: Any,
    ) -> LegResult:
        """One leg between any two points of the site (the nozzle's position mid-leg, a
        vertex), with the planner kept across queries: the leg :meth:`plan` would plan
        between them as a structure's only leg. Bad points are named (``start``,
        ``goal``).

        >>> import beadpath as bp
        >>> site = bp.Site(bp.Scene.paper("open", "periodic", 9))
        >>> site.plan_leg((100.5, 400.0), (700.0, 400.0), "tangent").status
        'exact'
        """
        scene = self.scene()
        pts = []
        for name, p in (("start", start), ("goal", goal)):
            try:
                x, y = (float(v) for v in p)
            except (TypeError, ValueError):
                raise InvalidInputError.of(name, repr(p)[:80], "must be (x, y) numbers") from None
            ws = scene.workspace
            if not (0.0 <= x <= ws.width and 0.0 <= y <= ws.height):
                raise InvalidInputError.of(
                    name, f"({x:g}, {y:g})", f"outside the workspace [0, {ws.width:g}] x [0, {ws.height:g}]"
                )
            pts.append((x, y))
        seed, res_in, _ = _leg_options(scene, planner, seed, resolution, None)
        raw = self._core.plan(pts, False, planner, _float_params(params), scene.bead_width, seed, res_in)
        return _plan_result(scene, raw, seed, self._renumbering()).legs[0]

    def _renumbering(self) -> np.ndarray | None:
        """The scene's id of each obstacle in the core's order (``None``: the same)."""
        # the core numbers obstacles in the site's order; the scene lists circles first
        order = self.ids()
        scene_order = [i for i in sorted(self._shapes) if self._shapes[i][0] == "circle"] + [
            i for i in sorted(self._shapes) if self._shapes[i][0] == "polygon"
        ]
        where = {sid: k for k, sid in enumerate(scene_order)}
        ids = np.array([where[i] for i in order], dtype=np.int64)
        same = bool(np.array_equal(ids, np.arange(len(ids))))
        return None if same else ids
