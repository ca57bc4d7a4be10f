"""Online sweeps of a study (issue 17, part 6; ``docs/online.md``): each trial prints a
scene's structure online (:func:`beadpath.online.simulate`) under a scenario drawn from
the scene (:func:`beadpath.online.scenarios.online_events`) and records how it went.

A sweep's ``online:`` section names the scenario's axes (:data:`ONLINE_OPTIONS`), each a
list of values; the study sweeps their product with the planners. An axis left out takes
its default (that of :func:`~beadpath.online.scenarios.online_events`; ``margin`` the
trial's ``noise``; ``strategy`` ``unclear``), so every trial's spec holds every value and
the same scenario in two sweeps is one trial::

      - name: range
        cases: [{structure: closed, arrangement: random, count: 64}]
        scene_seeds: [5, 6, 9]
        planners: [tangent, astar]
        x: range
        online: {hidden: [0.5], range: [75, 150, 300], strategy: [unclear, always]}

The scenario and the simulation draw from the trial's seed (the scene seed times the
repetitions plus the repetition). The oracle (the config's) judges the world with every
obstacle, late ones included: ``feasible`` says whether a planner with full knowledge
could print it. Each row's :data:`ONLINE_COLUMNS` hold the outcome, re-plans, latencies,
the printed length beside the offline plan's (same planner, full knowledge) and their
ratio, the competitive ratio.
"""

from __future__ import annotations

import json
import math
import statistics
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

from beadpath.errors import InvalidInputError

__all__ = [
    "ONLINE_COLUMNS",
    "ONLINE_METRICS",
    "ONLINE_OPTIONS",
    "OnlineOption",
    "check_online_option",
    "online_defaults",
    "online_label",
    "online_x",
    "run_online_trial",
    "stop_cause",
]


@dataclass(frozen=True)
class OnlineOption:
    """An axis of an online sweep: its ``kind`` (``share`` in [0, 1], ``count`` >= 0,
    ``positive`` > 0, ``mm`` >= 0, ``angle`` in (0, 360] or ``choice``), its default and
    the ``choices`` of a choice."""

    name: str
    kind: str
    default: Any
    choices: tuple[str, ...] = ()
    doc: str = ""


#: The axes, by name (the scenario's arguments, then the re-planning strategy).
ONLINE_OPTIONS: dict[str, OnlineOption] = {
    o.name: o
    for o in (
        OnlineOption("hidden", "share", 0.5, doc="share of the scene's circles hidden until seen"),
        OnlineOption("late", "count", 0, doc="obstacles put down on the path while printing"),
        OnlineOption("range", "positive", 150.0, doc="sensor range (mm)"),
        OnlineOption("fov", "angle", 360.0, doc="sensor field of view (degrees)"),
        OnlineOption("noise", "mm", 0.0, doc="largest position error of a seen obstacle (mm)"),
        OnlineOption("margin", "mm", None, doc="growth of a seen obstacle (mm; default: noise)"),
        OnlineOption("lookahead", "mm", 20.0, doc="committed look-ahead (mm)"),
        OnlineOption("speed", "positive", 50.0, doc="nozzle speed (mm/s)"),
        OnlineOption("strategy", "choice", "unclear", ("unclear", "always"), "re-planning strategy"),
    )
}

#: The online columns of a trial row (NULL for other trials).
ONLINE_COLUMNS: tuple[tuple[str, str], ...] = (
    ("online_options", "TEXT"),
    ("online_outcome", "TEXT"),
    ("online_stopped", "INTEGER"),
    ("online_stop_cause", "TEXT"),
    ("online_hidden", "INTEGER"),
    ("online_late", "INTEGER"),
    ("online_seen", "INTEGER"),
    ("online_changes", "INTEGER"),
    ("online_replans", "INTEGER"),
    ("online_late_replans", "INTEGER"),
    ("online_latency_max", "REAL"),
    ("online_latency_median", "REAL"),
    ("online_printed_length", "REAL"),
    ("online_offline_status", "TEXT"),
    ("online_offline_length", "REAL"),
    ("online_ratio", "REAL"),
    ("online_run_s", "REAL"),
)
#: The numeric online columns (the report's figures).
ONLINE_METRICS: tuple[str, ...] = tuple(c for c, t in ONLINE_COLUMNS if t != "TEXT")


def check_online_option(name: str, value: Any, field: str | None = None) -> Any:
    """``value`` checked for axis ``name`` (``field`` names it in the error; default the
    name) and returned as the trial holds it (numbers as floats, ``late`` whole)."""
    where = field or name
    opt = ONLINE_OPTIONS.get(name)
    if opt is None:
        raise InvalidInputError.of(
            where, repr(name), f"not an online option; options: {', '.join(ONLINE_OPTIONS)}"
        )
    if opt.kind == "choice":
        if not isinstance(value, str) or value not in opt.choices:
            raise InvalidInputError.of(where, repr(value), f"must be {' | '.join(opt.choices)}")
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InvalidInputError.of(where, repr(value), "must be a finite number")
    if opt.kind == "count":
        if value != int(value) or not 0 <= value <= 10_000:
            raise InvalidInputError.of(where, repr(value), "must be a whole number in [0, 10,000]")
        return int(value)
    v = float(value)
    bad = {
        "share": not 0.0 <= v <= 1.0,
        "positive": v <= 0.0,
        "mm": v < 0.0,
        "angle": not 0.0 < v <= 360.0,
    }[opt.kind]
    if bad:
        rule = {"share": "in [0, 1]", "positive": "> 0", "mm": ">= 0 (mm)", "angle": "in (0, 360]"}[opt.kind]
        raise InvalidInputError.of(where, repr(value), f"must be {rule}")
    return v


def online_defaults(given: dict[str, Any]) -> dict[str, Any]:
    """Every axis's value: ``given`` over the defaults (``margin``: the ``noise``)."""
    out = {k: o.default for k, o in ONLINE_OPTIONS.items()} | given
    if out["margin"] is None:
        out["margin"] = out["noise"]
    return out


def online_x(name: str, value: Any) -> float:
    """The x of an axis's value: a number as itself, a choice its place among the choices."""
    opt = ONLINE_OPTIONS[name]
    return float(opt.choices.index(value)) if opt.kind == "choice" else float(value)


def online_label(options: dict[str, Any], axes: list[str] | None = None) -> str:
    """``hidden=0.5, range=150`` (the ``axes`` given, default every one; in axis order)."""
    names = [k for k in ONLINE_OPTIONS if k in options and (axes is None or k in axes)]
    return ", ".join(
        f"{k}={options[k]}" if isinstance(options[k], str) else f"{k}={options[k]:g}" for k in names
    )


def stop_cause(outcome: str, reason: str) -> str:
    """Why an online print stopped, from its reason (``""`` when it completed):

    * ``lookahead``: a change left the committed look-ahead unclear;
    * ``bead_at_vertex``: a vertex of a re-plan (its start, or the closing vertex) lies
      within a bead printed or planned: a re-plan from less than a bead width past a
      vertex (``docs/online.md``);
    * ``bead_overlap``: every way on from the end of the look-ahead would bring a bead
      within the bead width of another (or of itself), the printed bead included;
    * ``vertex_blocked``: a structure vertex lies within the clearance of an obstacle
      as planned (a seen obstacle grown by the sensor's margin, placed with its noise);
    * ``internal``: the core's internal check refused a re-plan;
    * ``no_way``: no clear way on from the end of the look-ahead otherwise;
    * ``other``: anything else (no first plan, say)."""
    if outcome == "completed":
        return ""
    for cause, words in (
        ("lookahead", "committed look-ahead"),
        ("bead_at_vertex", "from the bead of"),
        ("internal", "internal check"),
        ("bead_overlap", "beads need the bead width"),
        ("vertex_blocked", "; clearance is"),
        ("no_way", "no clear way on"),
    ):
        if words in reason:
            return cause
    return "other"


# ---------------------------------------------------------------------------- the trial

_SCENARIOS: OrderedDict[str, tuple[Any, Any, Any, dict[str, Any]]] = OrderedDict()
_SCENARIOS_SIZE = 256


def _scenario(spec: dict[str, Any]) -> tuple[Any, Any, Any, dict[str, Any]]:
    """The trial's known scene, events, world (every obstacle) and the oracle's verdict
    on the world, cached by what they depend on (not the planner nor the strategy)."""
    from beadpath.online.scenarios import online_events
    from beadpath.online.world import World
    from beadpath.study.spec import scene_spec_from_dict, spec_hash
    from beadpath.study.worker import _oracle

    o = {k: v for k, v in spec["online"].items() if k != "strategy"}
    key = spec_hash([spec["scene"], o, spec["seed"], spec["oracle"], spec["time_limit"]])
    hit = _SCENARIOS.get(key)
    if hit is not None:
        _SCENARIOS.move_to_end(key)
        return hit
    scene = scene_spec_from_dict(spec["scene"]).build()
    known, events = online_events(scene, seed=int(spec["seed"] or 0), **o)
    w = World(known, events)
    world = w.scene_with(known, list(range(len(w.obstacles))))
    verdict = _oracle(world, spec["oracle"], spec["time_limit"])
    _SCENARIOS[key] = (known, events, world, verdict)
    if len(_SCENARIOS) > _SCENARIOS_SIZE:
        _SCENARIOS.popitem(last=False)
    return known, events, world, verdict


def run_online_trial(spec: dict[str, Any], row: dict[str, Any]) -> dict[str, Any]:
    """Run an online trial (a :meth:`TrialSpec.to_dict` with ``online``) into ``row``
    (its scene, planner and seed columns filled): the status columns (``exact`` when the
    print completed), the executed path's metrics and the :data:`ONLINE_COLUMNS`. Bad
    input raises :class:`~beadpath.errors.BeadpathError` (the worker makes it a row)."""
    from beadpath.online import simulate

    known, events, _, verdict = _scenario(spec)
    row.update(verdict)
    online = spec["online"]
    r = simulate(
        known,
        events,
        spec["planner"],
        strategy=online["strategy"],
        seed=int(spec["seed"] or 0),
        time_limit=spec["time_limit"],
        **spec["params"],
    )
    legs = r.executed.legs
    exact = sum(leg.status == "exact" for leg in legs) if r.outcome == "completed" else 0
    lat = r.latencies
    offline = r.offline
    ratio = r.competitive_ratio
    row.update(
        status="exact" if r.outcome == "completed" else "failed",
        reason=r.reason,
        legs=len(legs),
        legs_exact=exact,
        runtime_s=r.run_s,
        setup_s=None,
        stats=json.dumps({"plan_s": r.plan_s}, sort_keys=True),
        online_options=json.dumps(online, sort_keys=True),
        online_outcome=r.outcome,
        online_stopped=int(r.outcome == "stopped"),
        online_stop_cause=stop_cause(r.outcome, r.reason),
        online_hidden=sum(t.origin == "hidden" for t in r.obstacles),
        online_late=sum(t.origin == "added" for t in r.obstacles),
        online_seen=sum(t.origin == "hidden" and t.known_at is not None for t in r.obstacles),
        online_changes=len(r.changes),
        online_replans=r.replans,
        online_late_replans=sum(c.late for c in r.changes),
        online_latency_max=max(lat) if lat else None,
        online_latency_median=statistics.median(lat) if lat else None,
        online_printed_length=r.printed_length,
        online_offline_status=None if offline is None else offline.status,
        online_offline_length=None
        if offline is None or offline.status != "exact"
        else float(offline.metrics.get("length", math.nan)),
        online_ratio=None if ratio is None else float(ratio),
        online_run_s=r.run_s,
    )
    return r.executed.metrics if r.outcome == "completed" else {}
