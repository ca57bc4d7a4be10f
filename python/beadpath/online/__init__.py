"""Online printing: re-plan while printing as the site reveals itself (issue 17;
``docs/online.md``). :func:`simulate` prints a structure under an events file (a sensor,
hidden obstacles, obstacles that appear, move and go) and returns a
:class:`SimulationResult`; :class:`Simulator` is the same loop a step at a time (the
streaming ``beadpath online`` drives it).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from beadpath.online.events import Event, Events, Sensor, load_events, parse_event
from beadpath.online.result import SimulationResult
from beadpath.online.simulate import STRATEGIES, Change, Simulator
from beadpath.scene import Scene

__all__ = [
    "STRATEGIES",
    "Change",
    "Event",
    "Events",
    "Sensor",
    "SimulationResult",
    "Simulator",
    "load_events",
    "parse_event",
    "simulate",
]


def simulate(
    scene: Scene,
    events: Events | dict[str, Any] | str | Path | None = None,
    planner: str = "tangent",
    *,
    offline: bool = True,
    **options: Any,
) -> SimulationResult:
    """Print ``scene``'s structure online under ``events`` (an :class:`Events`, its
    dict, or an events file) with ``planner``; ``options`` are :class:`Simulator`'s
    (``strategy``, ``seed`` and the plan options). ``offline`` also plans with full
    knowledge for the competitive ratio.

    >>> import beadpath as bp
    >>> ev = {"sensor": {"range": 150}, "hidden": {"circles": [[400, 120, 25]]}}
    >>> r = bp.simulate(bp.Scene.paper("closed", "periodic", 9), ev, "tangent")
    >>> r.outcome, r.executed.status
    ('completed', 'exact')
    """
    if isinstance(events, (str, Path)):
        events = load_events(events)
    elif isinstance(events, dict):
        events = Events.from_dict(events)
    sim = Simulator(scene, events, planner, **options)
    sim.run()
    return sim.result(offline)
