"""The obstacles of an online print: every obstacle the site ever holds, with its id,
when it is on the site, when the planner learns of it and the shape it plans around.

The ids are those of :mod:`beadpath.online.events` (the scene's, then the hidden ones,
then each event's additions, then each move's new place). A seen obstacle is planned
around at its perceived place (off by at most the sensor's noise, drawn from the seed)
grown by the sensor's margin; an obstacle known from the start or announced by an event
is planned around as it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely

from beadpath.errors import InvalidInputError
from beadpath.online.events import Event, Events, Shapes
from beadpath.scene import Scene

__all__ = ["Tracked", "World"]


@dataclass
class Tracked:
    """One obstacle of the world.

    ``kind`` is ``circle`` (``shape`` ``(x, y, r)``) or ``polygon`` (``shape`` a list of
    ``(x, y)``); ``origin`` ``scene``, ``hidden``, ``added`` or ``moved``; ``hidden`` is
    true when only the sensor reveals it. ``appears_at``, ``known_at`` and ``gone_at``
    are printed lengths (mm; ``None``: never). ``planned`` is the shape the planner sees
    (``None`` while unknown) and ``core`` its id on the core's site while it is there.
    """

    id: int
    kind: str
    shape: Any
    origin: str
    hidden: bool
    where: str
    appears_at: float | None = 0.0
    known_at: float | None = None
    gone_at: float | None = None
    planned: Any = None
    core: int | None = None
    _geom: Any = field(default=None, repr=False)

    def geometry(self) -> tuple[str, Any]:
        """``(kind, shape)`` with a polygon as a shapely polygon (the sensor's form)."""
        if self.kind == "circle":
            return ("circle", tuple(self.shape))
        if self._geom is None:
            self._geom = shapely.Polygon(self.shape)
        return ("polygon", self._geom)

    def to_dict(self) -> dict[str, Any]:
        """The obstacle as JSON types."""
        return {
            "id": self.id,
            "kind": self.kind,
            "shape": _plain(self.shape),
            "origin": self.origin,
            "hidden": self.hidden,
            "where": self.where,
            "appears_at": self.appears_at,
            "known_at": self.known_at,
            "gone_at": self.gone_at,
            "planned": None if self.planned is None else _plain(self.planned),
        }


def _plain(shape: Any) -> Any:
    if isinstance(shape, tuple) and len(shape) == 3 and not isinstance(shape[0], (tuple, list)):
        return [float(v) for v in shape]
    return [[float(x), float(y)] for x, y in shape]


class World:
    """Every obstacle of ``scene`` and ``events`` with its id (see the module docs)."""

    def __init__(self, scene: Scene, events: Events, seed: int = 0) -> None:
        self.events = events
        self.obstacles: list[Tracked] = []
        self._rng = np.random.default_rng(seed)
        o = scene.obstacles
        for i, c in enumerate(o.circles):
            self._new("circle", tuple(c), "scene", False, f"obstacles.circles[{i}]")
        for i, p in enumerate(o.polygons):
            self._new("polygon", [tuple(q) for q in p], "scene", False, f"obstacles.polygons[{i}]")
        self.scene_count = len(self.obstacles)
        self._shapes(events.hidden, "hidden", True, "hidden", 0.0)
        # each event's additions, then each move's new place, in the file's order
        self.added: list[list[int]] = []
        for i, e in enumerate(events.events):
            at = events.trigger_length(e)
            self.added.append(
                [] if e.add is None else self._shapes(e.add, "added", e.hidden, f"events[{i}].add", at)
            )
        self.moved: list[int | None] = []
        for i, e in enumerate(events.events):
            self.moved.append(None if e.move is None else self._moved(e.move.id, e, f"events[{i}].move"))
        self._check_timeline()

    # ----------------------------------------------------------------- ids

    def _new(
        self, kind: str, shape: Any, origin: str, hidden: bool, where: str, at: float | None = 0.0
    ) -> int:
        t = Tracked(len(self.obstacles), kind, shape, origin, hidden, where, appears_at=at)
        self.obstacles.append(t)
        return t.id

    def _shapes(self, shapes: Shapes, origin: str, hidden: bool, where: str, at: float | None) -> list[int]:
        ids = [
            self._new("circle", tuple(c), origin, hidden, f"{where}.circles[{i}]", at)
            for i, c in enumerate(shapes.circles)
        ]
        ids += [
            self._new("polygon", [tuple(q) for q in p], origin, hidden, f"{where}.polygons[{i}]", at)
            for i, p in enumerate(shapes.polygons)
        ]
        return ids

    def _moved(self, id: int, e: Event, where: str) -> int:
        if id >= len(self.obstacles):
            raise InvalidInputError.of(f"{where}.id", str(id), "no obstacle has this id")
        old = self.obstacles[id]
        dx, dy = e.move.by if e.move is not None else (0.0, 0.0)
        if old.kind == "circle":
            x, y, r = old.shape
            shape: Any = (x + dx, y + dy, r)
        else:
            shape = [(x + dx, y + dy) for x, y in old.shape]
        return self._new(old.kind, shape, "moved", old.hidden, where, self.events.trigger_length(e))

    def timeline(self) -> list[tuple[float, int]]:
        """The events as ``(printed length, index)`` in the order they happen (an event
        without a trigger happens at the start)."""
        return sorted(
            ((self.events.trigger_length(e) or 0.0, i) for i, e in enumerate(self.events.events)),
            key=lambda t: t,
        )

    def _check_timeline(self) -> None:
        """Every id an event removes or moves is on the site when the event happens."""
        alive = {t.id for t in self.obstacles if t.origin in ("scene", "hidden")}
        for at, i in self.timeline():
            e = self.events.events[i]
            alive.update(self.added[i])
            for j, k in enumerate(e.remove):
                if k not in alive:
                    raise InvalidInputError.of(
                        f"events[{i}].remove[{j}]",
                        str(k),
                        f"no obstacle has this id at {at:g} mm printed (ids: beadpath scene info, then "
                        "hidden, then added)",
                    )
                alive.discard(k)
            if e.move is not None:
                if e.move.id not in alive:
                    raise InvalidInputError.of(
                        f"events[{i}].move.id",
                        str(e.move.id),
                        f"no obstacle has this id at {at:g} mm printed",
                    )
                alive.discard(e.move.id)
                new = self.moved[i]
                if new is not None:
                    alive.add(new)

    def stream_event(self, e: Event, at: float, where: str) -> tuple[list[int], list[int], int | None]:
        """Give the ids of a stream's event happening now (at printed length ``at``):
        ``(added, removed, moved)``; :class:`InvalidInputError` naming ``where`` for an id
        that is not on the site."""
        alive = {t.id for t in self.obstacles if t.gone_at is None and (t.appears_at or 0.0) <= at}
        for j, k in enumerate(e.remove):
            if k not in alive:
                raise InvalidInputError.of(f"{where}.remove[{j}]", str(k), "no obstacle has this id now")
        if e.move is not None and e.move.id not in alive:
            raise InvalidInputError.of(f"{where}.move.id", str(e.move.id), "no obstacle has this id now")
        added = [] if e.add is None else self._shapes(e.add, "added", e.hidden, f"{where}.add", at)
        moved = None if e.move is None else self._moved(e.move.id, e, f"{where}.move")
        if moved is not None:
            self.obstacles[moved].appears_at = at
        for k in added:
            self.obstacles[k].appears_at = at
        return added, list(e.remove), moved

    # ----------------------------------------------------------------- perception

    def perceive(self, t: Tracked, sensor_noise: float, margin: float) -> Any:
        """The shape the planner plans around once ``t`` is known: off by at most
        ``sensor_noise`` (uniform in a disc) and grown by ``margin`` when it was seen,
        as it is when it was announced."""
        if not t.hidden or (sensor_noise == 0.0 and margin == 0.0):
            return t.shape
        rho = sensor_noise * math.sqrt(float(self._rng.random()))
        phi = 2 * math.pi * float(self._rng.random())
        dx, dy = rho * math.cos(phi), rho * math.sin(phi)
        if t.kind == "circle":
            x, y, r = t.shape
            return (x + dx, y + dy, r + margin)
        poly = shapely.affinity.translate(shapely.Polygon(t.shape), dx, dy)
        if margin > 0:
            poly = poly.buffer(margin, join_style="mitre", mitre_limit=4.0)
        ring = list(poly.exterior.coords)[:-1]
        return [(float(x), float(y)) for x, y in ring]

    def scene_with(self, scene: Scene, ids: list[int]) -> Scene:
        """``scene`` with the obstacles ``ids`` (their true shapes) in place of its own."""
        d = scene.to_dict()
        obstacles = dict(d.get("obstacles", {}))
        obstacles["circles"] = [
            list(self.obstacles[i].shape) for i in ids if self.obstacles[i].kind == "circle"
        ]
        obstacles["polygons"] = [
            [list(p) for p in self.obstacles[i].shape] for i in ids if self.obstacles[i].kind == "polygon"
        ]
        d["obstacles"] = {k: v for k, v in obstacles.items() if v}
        return Scene.from_dict(d)
