"""Run every registered planner on the soundness scenes, check, compare, report.

One *task* is one scene planned by one planner (``beadpath.plan`` with a per-leg
``time_limit``), run in a worker process of a small pool of our own. A worker that does not
answer within ``--timeout`` seconds is killed (by its own process, never by name) and
replaced: the task counts as a hang and the run goes on. A worker that dies counts as a
crash, as does any exception other than a :class:`beadpath.errors.BeadpathError` for bad
input (an :class:`~beadpath.errors.InternalError` is a crash too).

The worker checks every exact leg with :func:`benchmarks.soundness.check.check_leg` and
sends back a small record; the parent then compares planners leg by leg (the oracle
checks in :func:`contradictions`), counts (:func:`summarize`) and writes
``soundness.json``, ``soundness.md`` and one replayable YAML per failing case.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import multiprocessing as mp
import os
import platform
import sys
import time
import traceback
from collections import Counter, defaultdict
from collections.abc import Iterable, Sequence
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any

import beadpath as bp
from beadpath.errors import BeadpathError, InternalError, InvalidInputError, ResourceLimitError

from benchmarks.soundness.check import EPS, SceneGeometry, check_leg
from benchmarks.soundness.scenes import DEGENERATE, FAMILIES, make_scene, scenes
from benchmarks.soundness.sites import KIND_DEGENERATE, KIND_FAMILIES, SiteGeometry, shapes_of_leg

__all__ = [
    "GRID_REL",
    "ORACLE_REL",
    "TARGETS",
    "contradictions",
    "exit_code",
    "leg_record",
    "main",
    "plan_task",
    "probe_task",
    "resummarize",
    "roles",
    "run",
    "run_tasks",
    "summarize",
    "write_markdown",
]

#: A clear path shorter than the oracle's by more than this (relative) contradicts it.
ORACLE_REL = 1e-6
#: Two exactly optimal planners on the same grid agree on lengths within this (relative).
GRID_REL = 1e-9
#: At most this many violations are kept per leg in the records (all are counted).
KEEP_PER_LEG = 5


# --------------------------------------------------------------------------- one task


def leg_record(geo: SceneGeometry, leg: Any, site: SiteGeometry | None = None) -> dict[str, Any]:
    """A leg of a plan result (a :class:`beadpath.LegResult` or anything with its fields) as
    the run keeps it: status, cause, reason, the core's length and, when exact, the
    checker's verdict (violation counts by kind, a few examples, the exact length). With
    ``site`` (a scene with regions, polylines or rasters), its elements and points are also
    measured against the obstacles as written (:mod:`benchmarks.soundness.sites`): a shape
    closer than ``c - EPS`` (or touching one: ``env::keeps_clearance`` also asks ``d > 0``) is
    a ``site_clearance`` violation."""
    rec: dict[str, Any] = {
        "status": leg.status,
        "cause": leg.cause,
        "reason": leg.reason[:300],
        "core_length": None if leg.metrics is None else leg.metrics.get("length"),
    }
    if leg.status == "exact":
        chk = check_leg(geo, leg.start, leg.goal, list(leg.elements), leg.points)
        if site is not None:
            elements, points = shapes_of_leg(leg)
            for found, shapes, label in (
                (chk.violations, elements, "element"),
                (chk.point_violations, points, "point segment"),
            ):
                for k, shape in enumerate(shapes):
                    d, name = site.distance(shape)
                    if d < site.clearance - EPS or d <= 0.0:  # env::keeps_clearance
                        found.append(
                            {
                                "what": "site_clearance",
                                "index": k,
                                "detail": f"{label} {k} is {d:.12g} mm from {name} as written; "
                                f"clearance is {site.clearance:g} mm",
                                "amount": site.clearance - d,
                            }
                        )
        rec.update(
            length=chk.length,
            min_clearance=None if math.isinf(chk.min_clearance) else chk.min_clearance,
            violations=len(chk.violations),
            point_violations=len(chk.point_violations),
            violation_kinds=dict(Counter(v["what"] for v in chk.violations)),
            point_violation_kinds=dict(Counter(v["what"] for v in chk.point_violations)),
            examples=chk.violations[:KEEP_PER_LEG],
            point_examples=chk.point_violations[:KEEP_PER_LEG],
        )
    return rec


def plan_task(
    scene_dict: dict[str, Any], planner: str, seed: int, time_limit: float | None
) -> dict[str, Any]:
    """Plan one scene with one planner and check it; never raises. ``outcome`` is ``ok``,
    ``rejected`` (bad input: a :class:`BeadpathError` other than an internal error),
    ``refused`` (a resource limit) or ``crash`` (anything else)."""
    t0 = time.perf_counter()
    out: dict[str, Any] = {"planner": planner, "outcome": "ok", "error": ""}
    try:
        scene = bp.Scene.from_dict(scene_dict)
        # each leg alone: the checks below are per leg, and a structure-level bead
        # overlap (`self_crossing`) would hide a leg's path from them
        result = bp.plan(scene, planner, seed=seed, time_limit=time_limit, check_overlap=False)
        geo = SceneGeometry.of(scene)
        site = None if scene.is_plain() else SiteGeometry.of(scene)
        out["status"] = result.status
        out["legs"] = [leg_record(geo, leg, site) for leg in result.legs]
    except InternalError as exc:
        out.update(outcome="crash", error=f"{type(exc).__name__}: {exc}")
    except ResourceLimitError as exc:
        out.update(outcome="refused", error=f"{type(exc).__name__}: {exc}")
    except (InvalidInputError, BeadpathError) as exc:
        out.update(outcome="rejected", error=f"{type(exc).__name__}: {exc}")
    except Exception as exc:
        tb = traceback.format_exc(limit=4)
        out.update(outcome="crash", error=f"{type(exc).__name__}: {exc}\n{tb}"[:2000])
    out["wall_s"] = time.perf_counter() - t0
    return out


def probe_task(planner: str, action: str) -> dict[str, Any]:
    """A task that tests the pool itself: ``hang`` never answers, ``die`` ends its worker
    process at once (exit code 7), anything else answers ``ok`` with no legs."""
    if action == "hang":
        while True:
            time.sleep(3600)
    if action == "die":
        os._exit(7)
    return {"planner": planner, "outcome": "ok", "error": "", "status": "exact", "legs": [], "wall_s": 0.0}


#: What a worker can run, by name.
TARGETS = {"plan": plan_task, "probe": probe_task}


def _worker(conn: Connection, target: str) -> None:
    """A worker's loop: say ``ready`` (its imports are done), then receive ``(key, args)``
    and send ``(key, TARGETS[target](*args))``, until ``None`` or a closed pipe."""
    fn = TARGETS[target]
    conn.send(("ready", None))
    while True:
        try:
            msg = conn.recv()
        except EOFError:
            return
        if msg is None:
            return
        key, args = msg
        conn.send((key, fn(*args)))


# --------------------------------------------------------------------------- the pool

#: Seconds a new worker may take to import beadpath and say it is ready.
STARTUP_S = 300.0


class _Slot:
    """One worker process, its pipe, whether it said ``ready``, and the task it runs
    (with its deadline, counted from when the task was sent to a ready worker)."""

    def __init__(self, ctx: Any, target: str) -> None:
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_worker, args=(child, target), daemon=True)
        self.proc.start()
        child.close()
        self.ready = False
        self.task: tuple[Any, tuple[Any, ...]] | None = None
        self.deadline = time.monotonic() + STARTUP_S

    def give(self, key: Any, args: tuple[Any, ...], timeout: float) -> None:
        """Send a task to this (ready, idle) worker."""
        self.task = (key, args)
        self.deadline = time.monotonic() + timeout
        self.conn.send((key, args))

    def kill(self) -> None:
        """End this worker's process (it is ours) and close the pipe."""
        if self.proc.is_alive():
            self.proc.kill()
        self.proc.join(5)
        self.conn.close()


def _failed(key: Any, outcome: str, error: str, wall_s: float | None) -> dict[str, Any]:
    """The record of a task whose worker hung or died."""
    planner = key[-1] if isinstance(key, tuple) else str(key)
    return {"planner": planner, "outcome": outcome, "error": error, "wall_s": wall_s}


def run_tasks(
    tasks: Sequence[tuple[Any, tuple[Any, ...]]],
    jobs: int,
    timeout: float,
    progress: Any = None,
    target: str = "plan",
) -> dict[Any, dict[str, Any]]:
    """Run ``TARGETS[target](*args)`` (default :func:`plan_task`) for every ``(key, args)``
    in ``jobs`` worker processes (spawned, so no state leaks from the parent). A task not
    answered within ``timeout`` seconds is a ``hang``: its worker is killed and replaced.
    A worker that dies during a task makes it a ``crash``. Returns the records by key;
    ``progress(done, total)`` is called after each task."""
    ctx = mp.get_context("spawn")
    pending = list(reversed(tasks))
    results: dict[Any, dict[str, Any]] = {}
    slots = [_Slot(ctx, target) for _ in range(max(1, min(jobs, len(tasks))))]
    try:
        while len(results) < len(tasks):
            for s in slots:
                if s.ready and s.task is None and pending:
                    s.give(*pending.pop(), timeout)
            live = [s for s in slots if s.task is not None or not s.ready]
            wait_for = max(0.0, min(s.deadline for s in live) - time.monotonic())
            answered = wait([s.conn for s in live], timeout=min(wait_for, 5.0))
            for i, s in enumerate(slots):
                record, replace = None, False
                if s.conn in answered:
                    try:
                        key, value = s.conn.recv()
                    except (EOFError, OSError):
                        s.proc.join(5)
                        if s.task is None:
                            raise RuntimeError(
                                f"a worker died while starting (exit code {s.proc.exitcode})"
                            ) from None
                        error = f"worker died (exit code {s.proc.exitcode})"
                        record, replace = _failed(s.task[0], "crash", error, None), True
                    else:
                        if key == "ready" and s.task is None:
                            s.ready, s.deadline = True, math.inf
                        else:
                            record = value
                elif s.task is not None and time.monotonic() >= s.deadline:
                    error = f"no answer within {timeout:g} s; worker killed"
                    record, replace = _failed(s.task[0], "hang", error, timeout), True
                elif not s.ready and time.monotonic() >= s.deadline:
                    raise RuntimeError(f"a worker did not start within {STARTUP_S:g} s")
                if record is not None:
                    results[s.task[0]] = record
                    s.task = None
                    if progress is not None:
                        progress(len(results), len(tasks))
                if replace:
                    s.kill()
                    slots[i] = _Slot(ctx, target)
    finally:
        for s in slots:
            if s.task is None and s.proc.is_alive():
                with contextlib.suppress(OSError):
                    s.conn.send(None)
            s.proc.join(2)
            s.kill()
    return results


# --------------------------------------------------------------------------- comparisons


def roles(infos: Iterable[bp.PlannerInfo]) -> dict[str, list[str]]:
    """Planner roles read from the registry's capabilities: ``oracle`` (complete, optimal,
    any-angle: the shortest clear path in the plane) and ``grid_optimal`` (optimal, not
    any-angle: exactly optimal on the same grid, so they must agree with each other)."""
    infos = list(infos)
    return {
        "oracle": [p.name for p in infos if p.complete and p.optimal and p.any_angle],
        "grid_optimal": [p.name for p in infos if p.optimal and not p.any_angle],
    }


def _degenerate(family: str) -> bool:
    """True for a family built to be degenerate (the default ones and the ``--kinds`` ones)."""
    return family in DEGENERATE or family in KIND_DEGENERATE


def _clear(leg: dict[str, Any]) -> bool:
    return leg.get("status") == "exact" and leg.get("violations", 1) == 0 and leg.get("length") is not None


def contradictions(by_planner: dict[str, dict[str, Any]], role: dict[str, list[str]]) -> list[dict[str, Any]]:
    """The oracle contradictions of one scene, one dict per leg and pair of planners:

    - ``oracle_infeasible``: the oracle says ``infeasible`` where another planner found a
      clear path (elements passed the checker);
    - ``oracle_longer``: another planner's clear path is shorter than the oracle's by more
      than :data:`ORACLE_REL` (relative);
    - ``grid_length``: two ``grid_optimal`` planners' lengths differ by more than
      :data:`GRID_REL` (relative);
    - ``grid_status``: one ``grid_optimal`` planner has a path where another says
      ``infeasible``.
    """
    out: list[dict[str, Any]] = []
    ok = {name: rec for name, rec in by_planner.items() if rec.get("outcome") == "ok"}
    for oracle in role["oracle"]:
        if oracle not in ok:
            continue
        for i, oleg in enumerate(ok[oracle]["legs"]):
            for name, rec in ok.items():
                if name == oracle or i >= len(rec["legs"]) or not _clear(rec["legs"][i]):
                    continue
                other = rec["legs"][i]["length"]
                if oleg["status"] == "infeasible":
                    out.append(
                        {
                            "kind": "oracle_infeasible",
                            "leg": i,
                            "oracle": oracle,
                            "planner": name,
                            "detail": f"{oracle} infeasible ({oleg['reason'][:160]}); {name} found a "
                            f"clear path of {other:.9g} mm",
                        }
                    )
                elif oleg["status"] == "exact" and oleg.get("length") is not None:
                    mine = oleg["length"]
                    if other < mine * (1 - ORACLE_REL):
                        out.append(
                            {
                                "kind": "oracle_longer",
                                "leg": i,
                                "oracle": oracle,
                                "planner": name,
                                "detail": f"{name} {other:.12g} mm < {oracle} {mine:.12g} mm "
                                f"({(mine - other) / mine:.3g} relative)",
                            }
                        )
    grid = [name for name in role["grid_optimal"] if name in ok]
    for x, first in enumerate(grid):
        for second in grid[x + 1 :]:
            for i, (la, lb) in enumerate(zip(ok[first]["legs"], ok[second]["legs"], strict=False)):
                if la["status"] == "exact" and lb["status"] == "exact":
                    a, b = la.get("length"), lb.get("length")
                    if a is None or b is None:
                        continue
                    if abs(a - b) > GRID_REL * max(a, b):
                        out.append(
                            {
                                "kind": "grid_length",
                                "leg": i,
                                "oracle": first,
                                "planner": second,
                                "detail": f"{first} {a:.12g} mm, {second} {b:.12g} mm",
                            }
                        )
                elif {la["status"], lb["status"]} == {"exact", "infeasible"}:
                    out.append(
                        {
                            "kind": "grid_status",
                            "leg": i,
                            "oracle": first,
                            "planner": second,
                            "detail": f"{first} {la['status']}, {second} {lb['status']}",
                        }
                    )
    return out


def _notes(by_planner: dict[str, dict[str, Any]], role: dict[str, list[str]]) -> Counter[str]:
    """Things worth a look that are not failures: the oracle gave up (``failed``) on a leg
    another planner solved (``oracle_gave_up``), and an exact leg whose length in the
    core's metrics differs from the checker's by more than 1e-9 relative
    (``length_mismatch``)."""
    out: Counter[str] = Counter()
    ok = {name: rec for name, rec in by_planner.items() if rec.get("outcome") == "ok"}
    for rec in ok.values():
        for leg in rec["legs"]:
            a, b = leg.get("length"), leg.get("core_length")
            if leg["status"] == "exact" and a is not None and b is not None and abs(a - b) > 1e-9 * max(a, b):
                out["length_mismatch"] += 1
    for oracle in role["oracle"]:
        for i, oleg in enumerate(ok.get(oracle, {}).get("legs", [])):
            if oleg["status"] == "failed" and any(
                i < len(r["legs"]) and _clear(r["legs"][i]) for n, r in ok.items() if n != oracle
            ):
                out["oracle_gave_up"] += 1
    return out


# --------------------------------------------------------------------------- counting


def _blank() -> dict[str, Any]:
    return {
        "tasks": 0,
        "legs": 0,
        "exact": 0,
        "infeasible": 0,
        "failed": 0,
        "invalid": 0,
        "internal_check": 0,
        "violations": 0,
        "legs_with_violations": 0,
        "point_violations": 0,
        "legs_with_point_violations": 0,
        "crashes": 0,
        "hangs": 0,
        "rejected": 0,
        "refused": 0,
        "contradictions": 0,
        "wall_s": 0.0,
    }


def summarize(
    scene_rows: Sequence[dict[str, Any]],
    records: dict[tuple[int, str], dict[str, Any]],
    role: dict[str, list[str]],
    strict_points: bool = False,
) -> dict[str, Any]:
    """Count everything: per planner, per family and per kind; the failing cases (one per
    scene and planner with a violation, crash, hang or contradiction). ``scene_rows`` are
    ``{"index", "family", "scene_seed", "legs"}`` dicts; ``records`` the task records by
    ``(scene index, planner)``."""
    per_planner: dict[str, dict[str, Any]] = defaultdict(_blank)
    per_family: dict[str, dict[str, Any]] = defaultdict(_blank)
    kinds: Counter[str] = Counter()
    point_kinds: Counter[str] = Counter()
    contra_kinds: Counter[str] = Counter()
    contra_by_family: dict[str, Counter[str]] = defaultdict(Counter)
    cases: list[dict[str, Any]] = []
    contra_legs: dict[str, set[tuple[int, int]]] = defaultdict(set)
    family_scenes: Counter[str] = Counter()
    family_legs: dict[str, set[tuple[int, int]]] = defaultdict(set)
    family_scenes_bad: dict[str, set[int]] = defaultdict(set)
    notes: Counter[str] = Counter()
    grouped: dict[int, dict[str, dict[str, Any]]] = defaultdict(dict)
    for (i, p), rec in records.items():
        grouped[i][p] = rec
    legs_total = 0
    for row in scene_rows:
        idx, family = row["index"], row["family"]
        legs_total += row["legs"]
        family_scenes[family] += 1
        by_planner = grouped[idx]
        found = contradictions(by_planner, role)
        for c in found:
            contra_kinds[c["kind"]] += 1
            contra_legs[c["kind"]].add((idx, c["leg"]))
            contra_by_family[family][c["kind"]] += 1
            family_legs[family].add((idx, c["leg"]))
            family_scenes_bad[family].add(idx)
            per_planner[c["planner"]]["contradictions"] += 1
            per_family[family]["contradictions"] += 1
        notes.update(_notes(by_planner, role))
        for planner, rec in by_planner.items():
            pp, pf = per_planner[planner], per_family[family]
            why: list[str] = []
            for acc in (pp, pf):
                acc["tasks"] += 1
                acc["wall_s"] += rec.get("wall_s") or 0.0
            outcome = rec["outcome"]
            if outcome in ("crash", "hang"):
                for acc in (pp, pf):
                    acc["crashes" if outcome == "crash" else "hangs"] += 1
                why.append(f"{outcome}: {rec['error'][:300]}")
            elif outcome in ("rejected", "refused"):
                for acc in (pp, pf):
                    acc[outcome] += 1
            for leg in rec.get("legs", []):
                for acc in (pp, pf):
                    acc["legs"] += 1
                    acc[leg["status"]] = acc.get(leg["status"], 0) + 1
                    if leg.get("cause") == "internal_check":
                        acc["internal_check"] += 1
                if leg["status"] != "exact":
                    continue
                kinds.update(leg["violation_kinds"])
                point_kinds.update(leg["point_violation_kinds"])
                for acc in (pp, pf):
                    acc["violations"] += leg["violations"]
                    acc["legs_with_violations"] += leg["violations"] > 0
                    acc["point_violations"] += leg["point_violations"]
                    acc["legs_with_point_violations"] += leg["point_violations"] > 0
                if leg["violations"]:
                    why.append(f"violations: {leg['examples'][0]['detail']}")
                if strict_points and leg["point_violations"]:
                    why.append(f"point violations: {leg['point_examples'][0]['detail']}")
            mine = [c for c in found if c["planner"] == planner]
            why += [f"{c['kind']} (leg {c['leg']}): {c['detail']}" for c in mine]
            if why:
                cases.append(
                    {
                        "scene": idx,
                        "family": family,
                        "scene_seed": row["scene_seed"],
                        "planner": planner,
                        "why": why[:6],
                        "file": None,
                    }
                )
    totals = _blank()
    for acc in per_planner.values():
        for k, v in acc.items():
            totals[k] += v
    totals["contradictions"] = sum(contra_kinds.values())
    totals["legs"] = legs_total
    totals["scenes"] = len(scene_rows)
    totals["degenerate_scenes"] = sum(1 for r in scene_rows if _degenerate(r["family"]))
    totals["contradictions_degenerate"] = sum(
        sum(c.values()) for f, c in contra_by_family.items() if _degenerate(f)
    )
    totals["contradictions_regular"] = totals["contradictions"] - totals["contradictions_degenerate"]
    return {
        "totals": totals,
        "per_planner": dict(per_planner),
        "per_family": dict(per_family),
        "violation_kinds": dict(kinds),
        "point_violation_kinds": dict(point_kinds),
        "contradiction_kinds": dict(contra_kinds),
        "contradiction_legs": {k: len(v) for k, v in contra_legs.items()},
        "contradictions_by_family": {f: dict(c) for f, c in contra_by_family.items()},
        "family_scenes": dict(family_scenes),
        "family_contradiction_legs": {f: len(v) for f, v in family_legs.items()},
        "family_contradiction_scenes": {f: len(v) for f, v in family_scenes_bad.items()},
        "notes": dict(notes),
        "cases": cases,
    }


def exit_code(summary: dict[str, Any], strict_points: bool = False) -> int:
    """0 when violations, crashes, hangs and contradictions are all zero (and, with
    ``strict_points``, point violations), else 1."""
    t = summary["totals"]
    bad = t["violations"] + t["crashes"] + t["hangs"] + t["contradictions"]
    if strict_points:
        bad += t["point_violations"]
    return 0 if bad == 0 else 1


# --------------------------------------------------------------------------- output


def write_markdown(data: dict[str, Any], path: Path) -> None:
    """The short table of a run: per planner, then the kinds and a few failing cases."""
    s = data["summary"]
    t = s["totals"]
    cols = [
        "legs",
        "exact",
        "infeasible",
        "failed",
        "violations",
        "point_violations",
        "crashes",
        "hangs",
        "rejected",
        "contradictions",
    ]
    lines = [
        "# Soundness run",
        "",
        f"`{data['command']}`",
        "",
        f"{t['scenes']} scenes ({t['degenerate_scenes']} degenerate), {t['legs']} legs, each planned by "
        f"{len(data['planners'])} planners; wall {data['wall_s']:.0f} s, exit code {data['exit_code']}. "
        f"Contradictions: {t['contradictions_degenerate']} in degenerate families, "
        f"{t['contradictions_regular']} in regular ones.",
        "",
        "| planner | " + " | ".join(c.replace("_", " ") for c in cols) + " |",
        "|---|" + "---:|" * len(cols),
    ]
    for name in data["planners"]:
        acc = s["per_planner"].get(name, _blank())
        lines.append(f"| `{name}` | " + " | ".join(str(acc.get(c, 0)) for c in cols) + " |")
    lines.append("| **all** | " + " | ".join(str(t.get(c, 0)) for c in cols) + " |")
    lines += ["", "| kind | count |", "|---|---:|"]
    for title, counts in (
        ("violation", s["violation_kinds"]),
        ("point violation", s["point_violation_kinds"]),
        ("contradiction", s["contradiction_kinds"]),
    ):
        for k, v in sorted(counts.items()):
            lines.append(f"| {title}: {k} | {v} |")
    for k, v in sorted(s["contradiction_legs"].items()):
        lines.append(f"| legs with a contradiction: {k} | {v} |")
    for k, v in sorted(s["notes"].items()):
        lines.append(f"| note (not a failure): {k} | {v} |")
    lines += [
        "",
        "| family | degenerate | scenes | scenes / legs with a contradiction | planner-leg pairs |",
        "|---|---|---:|---:|---|",
    ]
    for fam in data["families"]:
        counts = s["contradictions_by_family"].get(fam, {})
        text = ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) or "0"
        degenerate = "yes" if _degenerate(fam) else ""
        bad = f"{s['family_contradiction_scenes'].get(fam, 0)} / {s['family_contradiction_legs'].get(fam, 0)}"
        lines.append(f"| `{fam}` | {degenerate} | {s['family_scenes'].get(fam, 0)} | {bad} | {text} |")
    if s["cases"]:
        lines += ["", "A failing case per family and reason (all in soundness.json, scenes in cases/):", ""]
        shown: set[tuple[str, str]] = set()
        for c in s["cases"]:
            what = (c["family"], c["why"][0].split(" ")[0])
            if what in shown or len(shown) >= 20:
                continue
            shown.add(what)
            lines.append(
                f"- scene {c['scene']} `{c['family']}` seed {c['scene_seed']}, `{c['planner']}` "
                f"(`{c['file']}`): " + c["why"][0].replace("|", "/")
            )
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _save_cases(summary: dict[str, Any], scene_objs: dict[int, bp.Scene], cases_dir: Path, seed_of) -> None:
    """One YAML per failing case, its planner as the scene's default: ``beadpath plan
    FILE`` replays it."""
    from beadpath.scene import PlannerDefaults

    if summary["cases"]:
        cases_dir.mkdir(parents=True, exist_ok=True)
    for c in summary["cases"]:
        scene = scene_objs[c["scene"]]
        case = scene.model_copy(
            update={
                "planner": PlannerDefaults(name=c["planner"], params={}, seed=seed_of(c["scene"])),
                "meta": {**scene.meta, "soundness_case": {"planner": c["planner"], "why": c["why"]}},
            }
        )
        path = cases_dir / f"scene{c['scene']:05d}-{c['family']}-{c['planner']}.yaml"
        case.save(path)
        c["file"] = str(path.relative_to(cases_dir.parent))


def run(
    count: int,
    seed: int,
    out: Path,
    planners: Sequence[str] | None = None,
    timeout: float = 120.0,
    time_limit: float | None = 10.0,
    jobs: int = 1,
    families: Sequence[str] | None = None,
    strict_points: bool = False,
    command: str = "",
    quiet: bool = False,
    only: Sequence[tuple[str, int]] | None = None,
) -> dict[str, Any]:
    """Generate, plan, check, compare, write ``out/soundness.json``, ``out/soundness.md``
    and ``out/cases/*.yaml``; return the JSON's content (``exit_code`` included). With
    ``only`` (``(family, scene seed)`` pairs), those scenes instead of ``count`` generated
    ones (each also saved as ``out/scenes/FAMILY-SEED.yaml``)."""
    t0 = time.time()
    infos = bp.planners()
    names = [p.name for p in infos]
    chosen = list(planners) if planners else names
    unknown = [p for p in chosen if p not in names]
    if unknown:
        raise SystemExit(f"invalid --planners = {','.join(unknown)}: registered are {', '.join(names)}")
    fams = tuple(families) if families else FAMILIES
    known = FAMILIES + tuple(KIND_FAMILIES)
    unknown = [f for f in fams if f not in known]
    if unknown:
        raise SystemExit(f"invalid --families = {','.join(unknown)}: known are {', '.join(known)}")
    if only:
        made = [(fam, int(sseed), make_scene(fam, int(sseed))) for fam, sseed in only]
        (out / "scenes").mkdir(parents=True, exist_ok=True)
        for fam, sseed, scene in made:
            scene.save(out / "scenes" / f"{fam}-{sseed}.yaml")
    else:
        made = scenes(count, seed, fams)
    scene_objs = {i: s for i, (_, _, s) in enumerate(made)}
    rows = [
        {"index": i, "family": fam, "scene_seed": sseed, "legs": len(s.structure.legs)}
        for i, (fam, sseed, s) in enumerate(made)
    ]
    plan_seed = {i: sseed % 2**31 for i, (_, sseed, _) in enumerate(made)}
    tasks = [
        ((i, name), (s.to_dict(), name, plan_seed[i], time_limit))
        for i, (_, _, s) in enumerate(made)
        for name in chosen
    ]
    last = [0.0]

    def progress(done: int, total: int) -> None:
        if not quiet and (time.time() - last[0] > 10 or done == total):
            last[0] = time.time()
            print(f"  {done}/{total} tasks, {time.time() - t0:.0f} s", file=sys.stderr, flush=True)

    records = run_tasks(tasks, jobs, timeout, progress)
    role = roles(p for p in infos if p.name in chosen)
    summary = summarize(rows, records, role, strict_points)
    out.mkdir(parents=True, exist_ok=True)
    _save_cases(summary, scene_objs, out / "cases", lambda i: plan_seed[i])
    code = exit_code(summary, strict_points)
    data = {
        "format": "beadpath.soundness/1",
        "command": command,
        "beadpath_version": bp.__version__,
        "host": platform.node(),
        "python": platform.python_version(),
        "started": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(t0)),
        "wall_s": time.time() - t0,
        "seed": seed,
        "scenes": count,
        "families": list(fams),
        "planners": chosen,
        "roles": role,
        "time_limit": time_limit,
        "timeout": timeout,
        "jobs": jobs,
        "strict_points": strict_points,
        "eps": EPS,
        "oracle_rel": ORACLE_REL,
        "grid_rel": GRID_REL,
        "summary": summary,
        "scene_list": rows,
        "records": [
            {"scene": i, **{k: v for k, v in rec.items() if k != "legs"}, "legs": rec.get("legs", [])}
            for (i, _), rec in sorted(records.items())
        ],
        "exit_code": code,
    }
    (out / "soundness.json").write_text(json.dumps(data, indent=1, allow_nan=False, default=str) + "\n")
    write_markdown(data, out / "soundness.md")
    return data


def resummarize(path: Path, out: Path) -> dict[str, Any]:
    """Count a saved ``soundness.json`` again (with this version's counting) and write
    ``out/soundness.json``, ``soundness.md`` and the cases (scenes rebuilt from their family
    and seed); no planning."""
    data = json.loads(Path(path).read_text())
    records = {
        (r["scene"], r["planner"]): {k: v for k, v in r.items() if k != "scene"} for r in data["records"]
    }
    rows = data["scene_list"]
    summary = summarize(rows, records, data["roles"], data["strict_points"])
    out.mkdir(parents=True, exist_ok=True)
    scene_objs = {r["index"]: make_scene(r["family"], r["scene_seed"]) for r in rows}
    seeds = {r["index"]: r["scene_seed"] % 2**31 for r in rows}
    _save_cases(summary, scene_objs, out / "cases", lambda i: seeds[i])
    data["summary"] = summary
    data["exit_code"] = exit_code(summary, data["strict_points"])
    (out / "soundness.json").write_text(json.dumps(data, indent=1, allow_nan=False, default=str) + "\n")
    write_markdown(data, out / "soundness.md")
    return data


def main(argv: Sequence[str] | None = None) -> int:
    """The command line: ``python -m benchmarks.soundness --scenes N --seed S --out DIR``."""
    ap = argparse.ArgumentParser(prog="python -m benchmarks.soundness", description=__doc__.split("\n")[0])
    ap.add_argument("--scenes", type=int, default=100, help="number of scenes (default 100)")
    ap.add_argument("--seed", type=int, default=0, help="run seed (scene i gets seed S*1000003+i)")
    ap.add_argument("--out", type=Path, required=True, help="output directory")
    ap.add_argument("--planners", default="", help="comma-separated registry names (default: every one)")
    ap.add_argument("--families", default="", help="comma-separated scene families (default: every one)")
    ap.add_argument("--timeout", type=float, default=120.0, help="hard timeout per plan, s (default 120)")
    ap.add_argument("--time-limit", type=float, default=10.0, help="beadpath.plan time_limit per leg, s")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="worker processes (default 1)")
    ap.add_argument("--strict-points", action="store_true", help="point violations fail the run too")
    ap.add_argument(
        "--kinds",
        action="store_true",
        help="site scenes (regions with holes, polylines with arcs, rasters; families "
        f"{', '.join(KIND_FAMILIES)}) instead of the default families, also checked against "
        "the obstacles as written",
    )
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    ap.add_argument("--from-json", type=Path, default=None, help="re-count a saved soundness.json into --out")
    ap.add_argument(
        "--only",
        default="",
        help="comma-separated FAMILY:SCENE_SEED pairs: run just those scenes (e.g. corridor:2026006089)",
    )
    a = ap.parse_args(argv)
    if a.from_json is not None:
        return int(resummarize(a.from_json, a.out)["exit_code"])
    split = [p for p in a.planners.split(",") if p]
    fams = [f for f in a.families.split(",") if f]
    if a.kinds and not fams:
        fams = list(KIND_FAMILIES)
    try:
        only = [(f, int(x)) for f, x in (pair.split(":") for pair in a.only.split(",") if pair)]
    except ValueError:
        ap.error(f"invalid --only = {a.only!r}: must be FAMILY:SCENE_SEED pairs")
    command = "python -m benchmarks.soundness " + " ".join(sys.argv[1:] if argv is None else argv)
    data = run(
        a.scenes,
        a.seed,
        a.out,
        split or None,
        a.timeout,
        a.time_limit,
        a.jobs,
        fams or None,
        a.strict_points,
        command,
        a.quiet,
        only or None,
    )
    t = data["summary"]["totals"]
    print(
        f"{t['scenes']} scenes, {t['legs']} legs x {len(data['planners'])} planners: "
        f"violations {t['violations']} (points {t['point_violations']}), crashes {t['crashes']}, "
        f"hangs {t['hangs']}, contradictions {t['contradictions']} -> {a.out}/soundness.md"
    )
    return int(data["exit_code"])
