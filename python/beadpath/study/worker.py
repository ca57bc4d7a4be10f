"""The trial function: spec -> row. Runs in any executor's worker (importable, picklable).

:func:`run_trial` is a pure function of the spec, apart from the run-time, host and clock
columns (:data:`VOLATILE_COLUMNS`). Workers keep a small cache of built scenes and their
oracle verdicts (keyed by the scene and oracle), which saves time but changes no value.
"""

from __future__ import annotations

import json
import math
import signal
import socket
import time
from collections import OrderedDict
from datetime import datetime, timezone
from typing import Any

from beadpath._core import metric_names
from beadpath.print_result import PrintResult

__all__ = [
    "METRICS",
    "PRINT_COLUMNS",
    "PRINT_METRICS",
    "VOLATILE_COLUMNS",
    "classify_infeasible",
    "ignore_sigint",
    "print_causes",
    "print_row",
    "run_batch",
    "run_trial",
]

#: Metric columns of a trial row (the core's structure aggregates; NULL unless status exact).
METRICS: tuple[str, ...] = tuple(metric_names())

#: The print columns of a trial row (NULL for a one-structure plan), from its
#: :class:`~beadpath.print_result.PrintResult`: the print options set (JSON), the layer,
#: stroke, pump start, travel and lift counts, the travel length (mm), the layer shifts
#: over their limit, the layers exact, the starts before joining, and the tour's travel
#: estimate (mm) before and after joining (the summary's ``travel_estimate``; its
#: ``travel_length`` where it gives no estimate).
PRINT_COLUMNS: tuple[tuple[str, str], ...] = (
    ("print_options", "TEXT"),
    ("print_layers", "INTEGER"),
    ("print_layers_exact", "INTEGER"),
    ("print_strokes", "INTEGER"),
    ("print_starts", "INTEGER"),
    ("print_travels", "INTEGER"),
    ("print_lifts", "INTEGER"),
    ("print_travel_length", "REAL"),
    ("print_shifts", "INTEGER"),
    ("print_starts_before_join", "INTEGER"),
    ("print_travel_estimate_before_join", "REAL"),
    ("print_travel_estimate", "REAL"),
)
#: The numeric print columns (the report's means).
PRINT_METRICS: tuple[str, ...] = tuple(c for c, _ in PRINT_COLUMNS if c != "print_options")

#: Columns that differ between runs of the same trial (time, place); all others are equal.
VOLATILE_COLUMNS: tuple[str, ...] = ("runtime_s", "setup_s", "wall_s", "host", "started_at", "finished_at")

_CACHE: OrderedDict[tuple[str, str], tuple[Any, dict[str, Any]]] = OrderedDict()
_CACHE_SIZE = 256


def ignore_sigint() -> None:
    """Process-pool initializer: workers ignore Ctrl-C; the parent decides when to stop."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def classify_infeasible(causes: list[str]) -> str:
    """Why no clear path exists, from the oracle's leg causes (the core's ``cause`` words):
    ``vertex_in_clearance`` (a vertex is within an obstacle's clearance or outside the
    workspace) wins over ``enclosed`` (a vertex's free region does not reach the next);
    ``other`` for anything else."""
    for cause in ("vertex_in_clearance", "enclosed", "self_crossing", "layer_shift", "travel"):
        if cause in causes:
            return cause
    return "other"


def print_causes(r: Any) -> list[str]:
    """The causes of a print's infeasible parts: its stroke plans' legs, its travels, and
    ``layer_shift`` for a layer shift over its limit."""
    causes = [leg.cause for plan in r.plans for leg in plan.legs if leg.status == "infeasible"]
    causes += [
        p.travel.cause or "travel"
        for layer in r.layers
        for p in layer.passes
        if p.kind == "travel" and p.travel is not None and p.travel.status == "infeasible"
    ]
    if any(s.shift > s.limit for s in r.shifts):
        causes.append("layer_shift")
    return causes


def _plan_any(scene: Any, planner: str, seed: int, time_limit: float | None, params: dict[str, Any]) -> Any:
    """``plan_print`` for a print scene, ``plan`` otherwise."""
    if scene.is_print():
        from beadpath.api import plan_print

        return plan_print(scene, planner, seed=seed, time_limit=time_limit, **params)
    from beadpath.api import plan

    return plan(scene, planner, seed=seed, time_limit=time_limit, **params)


def _oracle(scene: Any, oracle: dict[str, Any], time_limit: float | None) -> dict[str, Any]:
    name = oracle.get("planner")
    if name is None:
        return {"feasible": None, "feasible_reason": "", "oracle_length": None}
    r = _plan_any(scene, name, 0, time_limit, oracle.get("params", {}))
    if r.status == "exact":
        return {
            "feasible": 1,
            "feasible_reason": "",
            "oracle_length": float(r.metrics.get("length", math.nan)),
        }
    if r.status == "infeasible":
        if isinstance(r, PrintResult):
            causes = print_causes(r)
        else:
            causes = [leg.cause for leg in r.legs if leg.status == "infeasible"]
        return {"feasible": 0, "feasible_reason": classify_infeasible(causes), "oracle_length": None}
    return {"feasible": None, "feasible_reason": f"oracle {r.status}", "oracle_length": None}


def _scene_and_oracle(spec: dict[str, Any]) -> tuple[Any, dict[str, Any]]:
    from beadpath.study.print_options import with_print_options
    from beadpath.study.spec import scene_spec_from_dict, spec_hash

    options = spec.get("print") or {}
    key = (spec_hash([spec["scene"], options]), spec_hash([spec["oracle"], spec["time_limit"]]))
    hit = _CACHE.get(key)
    if hit is not None:
        _CACHE.move_to_end(key)
        return hit
    scene = with_print_options(scene_spec_from_dict(spec["scene"]).build(), options)
    verdict = _oracle(scene, spec["oracle"], spec["time_limit"])
    _CACHE[key] = (scene, verdict)
    if len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return scene, verdict


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="milliseconds")


def _plan_trial(spec: dict[str, Any], row: dict[str, Any]) -> dict[str, Any]:
    """Plan a (non-online) trial into ``row``; its metrics (empty unless exact)."""
    metrics: dict[str, Any] = {}
    scene, verdict = _scene_and_oracle(spec)
    row.update(verdict)
    r = _plan_any(scene, spec["planner"], spec["seed"] or 0, spec["time_limit"], spec["params"])
    legs = [leg for plan in r.plans for leg in plan.legs] if isinstance(r, PrintResult) else r.legs
    bad = [leg for leg in legs if leg.status != "exact"]
    reason = bad[0].reason if bad else ""
    if isinstance(r, PrintResult):
        row.update(print_row(r, spec.get("print") or {}))
        reason = reason or next(iter(_print_reasons(r)), "")
    row.update(
        status=r.status,
        reason=reason,
        legs=len(legs),
        legs_exact=len(legs) - len(bad),
        runtime_s=r.runtime_s,
        setup_s=r.setup_s,
    )
    if r.status == "exact":
        metrics = r.metrics
    stats: dict[str, float] = {}
    for leg in legs:
        for k, v in leg.stats.items():
            if isinstance(v, (int, float)):
                stats[k] = stats.get(k, 0) + v
    row["stats"] = json.dumps(stats, sort_keys=True)
    return metrics


def run_trial(spec: dict[str, Any], trial_id: str | None = None) -> dict[str, Any]:
    """Run one trial (a :meth:`TrialSpec.to_dict`) and return its row (see the store's
    columns). Bad input is a row with status ``invalid``, never an exception."""
    from beadpath import __version__
    from beadpath.errors import BeadpathError
    from beadpath.study.spec import scene_spec_from_dict, spec_hash

    started = _now()
    t0 = time.perf_counter()
    sc = spec["scene"]
    family = scene_spec_from_dict(sc)
    row: dict[str, Any] = {
        "trial_id": trial_id or spec_hash(spec),
        "scene": json.dumps(sc, sort_keys=True),
        "scene_hash": spec_hash(sc),
        "structure": family.structure,
        "arrangement": family.arrangement,
        "count": int(family.count),
        "scene_seed": family.seed,
        "planner": spec["planner"],
        "params": json.dumps(spec["params"], sort_keys=True),
        "seed": spec["seed"],
        "oracle": _oracle_label(spec["oracle"]),
    }
    metrics: dict[str, Any] = {}
    try:
        if spec.get("online"):
            from beadpath.study.online import run_online_trial

            metrics = run_online_trial(spec, row)
        else:
            metrics = _plan_trial(spec, row)
    except BeadpathError as exc:
        row.update(status="invalid", reason=str(exc), legs=0, legs_exact=0, runtime_s=None, setup_s=None)
        row.setdefault("feasible", None)
        row.setdefault("feasible_reason", "")
        row.setdefault("oracle_length", None)
        row["stats"] = "{}"
    for m in METRICS:
        v = metrics.get(m)
        row[m] = None if v is None else float(v)
    row["wall_s"] = time.perf_counter() - t0
    row["version"] = __version__
    row["host"] = socket.gethostname()
    row["started_at"] = started
    row["finished_at"] = _now()
    return row


def _print_reasons(r: PrintResult) -> list[str]:
    """Why a print is not exact, beyond its legs: its travels, then its layer shifts."""
    out = [
        f"layer {layer.index} travel: {p.travel.reason}"
        for layer in r.layers
        for p in layer.passes
        if p.kind == "travel" and p.travel is not None and p.travel.status != "exact"
    ]
    out += [
        f"layer {s.layer} stroke {s.stroke} leg {s.leg}: shift {s.shift:.3g} mm over {s.limit:g} mm"
        for s in r.shifts
        if s.shift > s.limit
    ]
    return out


def _finite(v: Any) -> float | None:
    return None if v is None or not math.isfinite(float(v)) else float(v)


def _int(v: Any) -> int | None:
    return None if v is None or not math.isfinite(float(v)) else int(v)


def print_row(r: PrintResult, options: dict[str, Any]) -> dict[str, Any]:
    """The :data:`PRINT_COLUMNS` of a print's row (the print options set: ``options``)."""
    m = r.metrics
    before = r.summary.get("before_join") or {}
    after = r.summary.get("after_join") or {}

    def estimate(d: dict[str, Any]) -> float | None:
        return _finite(d.get("travel_estimate", d.get("travel_length")))

    return {
        "print_options": json.dumps(options, sort_keys=True),
        "print_layers": len(r.layers),
        "print_layers_exact": sum(layer.status == "exact" for layer in r.layers),
        "print_strokes": _int(m.get("strokes", len(r.strokes))),
        "print_starts": _int(m.get("starts")),
        "print_travels": _int(m.get("travels")),
        "print_lifts": _int(m.get("lifts")),
        "print_travel_length": _finite(m.get("travel_length")),
        "print_shifts": sum(s.shift > s.limit for s in r.shifts),
        "print_starts_before_join": _int(before.get("starts")),
        "print_travel_estimate_before_join": estimate(before),
        "print_travel_estimate": estimate(after),
    }


def _oracle_label(o: dict[str, Any]) -> str:
    if o.get("planner") is None:
        return "none"
    p = o.get("params") or {}
    return (
        o["planner"] if not p else f"{o['planner']}({', '.join(f'{k}={v:g}' for k, v in sorted(p.items()))})"
    )


def run_batch(batch: list[tuple[str, dict[str, Any]]]) -> list[dict[str, Any]]:
    """Run ``(trial_id, spec)`` pairs in order; return their rows."""
    return [run_trial(spec, tid) for tid, spec in batch]
