"""Online scenarios drawn from a scene (issue 17, part 6; ``docs/online.md``): which of
its circles the printer does not know at the start, which obstacles are put down while
it prints, and what its sensor sees.

:func:`online_events` takes a scene with circle obstacles and returns the scene the
printer knows and the :class:`~beadpath.online.events.Events` of the rest:

* a share ``hidden`` of the scene's circles (``round(hidden * n)``, drawn without
  replacement) moves into the events' ``hidden`` list: there from the start, seen once
  within the sensor's ``range`` (and ``fov``) of the nozzle;
* ``late`` obstacles (circles of ``late_radius``) are announced at random printed
  lengths (``at_length`` events, not hidden: the machine knows of them when they are
  put down), each on or near the path of the first plan (``tangent``'s, on what is
  known at the start), ahead of the nozzle beyond the committed look-ahead: at the
  moment it appears, the obstacle's centre is within ``late_near`` mm of the first
  plan's point between ``lookahead + late_radius + clearance`` and 100 mm further along;
  no late obstacle comes within its radius plus the clearance of a structure vertex
  (a vertex inside an obstacle would make the structure infeasible whatever the planner);
* the sensor is ``{range, fov, noise, margin}``; ``lookahead`` and ``speed`` as given.

Ids (:mod:`beadpath.online.events`): the known circles keep their order (ids ``0 ..``),
the scene's polygons follow (known), then the hidden circles in their scene order, then
the late obstacles in the order they appear.

Everything is drawn from ``numpy.random.default_rng(seed)`` in a fixed order (the hidden
choice, then per late obstacle its length ahead, the moment it appears and its offset),
so a seed gives the same scenario on every machine.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from beadpath.errors import InvalidInputError
from beadpath.online.events import Events
from beadpath.online.pieces import Piece, length_of
from beadpath.scene import Scene

__all__ = ["LATE_SPREAD", "MAX_LATE", "MAX_TRIES", "online_events"]

#: Most late obstacles one scenario may add.
MAX_LATE = 10_000

#: How far (mm) past the nearest point a late obstacle may stand along the first path.
LATE_SPREAD = 100.0

#: Draws per late obstacle before it is left out (every place near a vertex).
MAX_TRIES = 200


def _number(name: str, value: Any, low: float, high: float = math.inf, low_open: bool = False) -> float:
    ok = not isinstance(value, (bool, np.bool_)) and isinstance(value, (int, float, np.integer, np.floating))
    v = float(value) if ok else math.nan
    if not ok or not math.isfinite(v) or v < low or v > high or (low_open and v == low):
        bound = f"({low:g}" if low_open else f"[{low:g}"
        top = "inf)" if math.isinf(high) else f"{high:g}]"
        raise InvalidInputError.of(name, repr(value), f"must be a finite number in {bound}, {top}")
    return v


def _whole(name: str, value: Any, high: int) -> int:
    whole = not isinstance(value, (bool, np.bool_)) and isinstance(value, (int, np.integer))
    if not whole or not 0 <= value <= high:
        raise InvalidInputError.of(name, repr(value), f"must be a whole number in [0, {high:,}]")
    return int(value)


def online_events(
    scene: Scene,
    *,
    hidden: float = 0.5,
    late: int = 0,
    range: float = 150.0,
    fov: float = 360.0,
    noise: float = 0.0,
    margin: float | None = None,
    seed: int = 0,
    lookahead: float = 20.0,
    speed: float = 50.0,
    late_radius: float = 25.0,
    late_near: float = 20.0,
) -> tuple[Scene, Events]:
    """The scene the printer knows and the events of the rest (see the module docs).

    ``margin`` defaults to ``noise`` (the sensor's rule). Bad values are
    :class:`InvalidInputError` naming the argument.

    >>> import beadpath as bp
    >>> from beadpath.online.scenarios import online_events
    >>> known, ev = online_events(bp.Scene.paper("closed", "random", 64, 5), hidden=0.25, late=2)
    >>> len(known.obstacles.circles), len(ev.hidden.circles), len(ev.events)
    (48, 16, 2)
    """
    if not isinstance(scene, Scene):
        raise InvalidInputError.of("scene", type(scene).__name__, "expected a beadpath.Scene")
    if scene.is_print() or scene.structure is None:
        raise InvalidInputError.of("scene", "a print", "a scenario takes one structure")
    o = scene.obstacles
    if o.regions or o.polylines or o.rasters or not scene.is_plain():
        raise InvalidInputError.of(
            "scene.obstacles", "regions, polylines, rasters or heights", "circles and polygons only"
        )
    share = _number("hidden", hidden, 0.0, 1.0)
    n_late = _whole("late", late, MAX_LATE)
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidInputError.of("seed", repr(seed), "must be a whole number >= 0")
    sensor: dict[str, Any] = {
        "range": _number("range", range, 0.0, low_open=True),
        "fov": _number("fov", fov, 0.0, 360.0, low_open=True),
        "noise": _number("noise", noise, 0.0),
    }
    if margin is not None:
        sensor["margin"] = _number("margin", margin, 0.0)
    ahead = _number("lookahead", lookahead, 0.0)
    v = _number("speed", speed, 0.0, low_open=True)
    radius = _number("late_radius", late_radius, 0.0)
    near = _number("late_near", late_near, 0.0)

    rng = np.random.default_rng(int(seed))
    circles = [tuple(float(x) for x in c) for c in o.circles]
    k = math.floor(share * len(circles) + 0.5)
    chosen = set(rng.permutation(len(circles))[:k].tolist()) if k else set()
    kept = [list(c) for i, c in enumerate(circles) if i not in chosen]
    gone = [list(c) for i, c in enumerate(circles) if i in chosen]

    d = scene.to_dict()
    obstacles = dict(d.get("obstacles", {}))
    obstacles["circles"] = kept
    d["obstacles"] = {key: val for key, val in obstacles.items() if val}
    known = Scene.from_dict(d, source=scene.name or "scene")
    events = Events.from_dict(
        {"sensor": sensor, "lookahead": ahead, "speed": v, "hidden": {"circles": gone}},
        source="online_events",
    )
    if n_late == 0:
        return known, events
    placed = _late(known, events, rng, n_late, radius, near)
    data = events.model_dump(exclude_none=True)
    data["events"] = [{"at_length": s, "add": {"circles": [[x, y, radius]]}} for s, x, y in placed]
    return known, Events.from_dict(data, source="online_events")


def _late(
    known: Scene, events: Events, rng: np.random.Generator, n: int, radius: float, near: float
) -> list[tuple[float, float, float]]:
    """``n`` late obstacles ``(at_length, x, y)`` along the first plan, in order of
    appearance (see the module docs)."""
    from beadpath.online.simulate import Simulator

    sim = Simulator(known, events, "tangent")
    sim.start()
    path = list(sim.rest)
    if not path:
        raise InvalidInputError.of(
            "late", str(n), f"late obstacles go on the first plan, and there is none: {sim.reason}"
        )
    total = length_of(path)
    clearance = known.effective_clearance
    lo = events.lookahead + radius + clearance
    verts = np.asarray(known.structure.vertices, dtype=np.float64)
    ws = known.workspace
    out = []
    for _ in range(n):
        for _try in range(MAX_TRIES):
            a = float(rng.uniform(lo, lo + LATE_SPREAD))
            s = float(rng.uniform(0.0, max(total - a, 0.0)))
            off = float(rng.uniform(-near, near))
            (px, py), h = _point_at(path, min(s + a, total))
            x, y = px - off * math.sin(h), py + off * math.cos(h)
            inside = 0.0 <= x <= ws.width and 0.0 <= y <= ws.height
            if inside and np.min(np.hypot(verts[:, 0] - x, verts[:, 1] - y)) > radius + clearance + 1e-6:
                out.append((s, x, y))
                break
    out.sort(key=lambda t: t[0])
    return out


def _point_at(path: list[Piece], s: float) -> tuple[tuple[float, float], float]:
    """The point ``s`` mm along ``path`` and the heading there (radians)."""
    from beadpath.online.pieces import heading_at

    for e, _ in path:
        n = e.length
        if s <= n or e is path[-1][0]:
            t = 0.0 if n <= 0 else min(max(s / n, 0.0), 1.0)
            return e.point(t), heading_at(e, t)
        s -= n
    raise AssertionError("unreachable")  # pragma: no cover
