"""The example trials a study's report draws, planned once by the runner into the store.

For each case of a performance sweep (not a print sweep) the example scene is the first scene seed the oracle
found feasible (else the first); each planner's trial on that scene is planned without
and with smoothing (:data:`SMOOTH_MODES`) and its ``toolpath.json`` saved in the store's
``paths`` table (:meth:`~beadpath.study.store.Store.add_paths`). The report reads those
and plans nothing.
"""

from __future__ import annotations

import json
from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from beadpath.study.config import StudyConfig, Sweep
from beadpath.study.spec import Point, SceneSpec, TrialSpec
from beadpath.study.store import Store

__all__ = [
    "SMOOTH_MODES",
    "ExampleCase",
    "example_cases",
    "performance_trial_ids",
    "plan_example",
    "store_examples",
    "wanted_keys",
]

#: The smoothing modes each example trial is planned with (the report's smoothing table).
SMOOTH_MODES: tuple[str, ...] = ("none", "both")


@dataclass(frozen=True)
class ExampleCase:
    """A performance sweep's case, its example scene and each planner's trial on it."""

    sweep: Sweep
    case: str
    scene: SceneSpec
    trials: dict[str, TrialSpec]


def performance_trial_ids(cfg: StudyConfig, points: dict[str, list[Point]]) -> list[str]:
    """Ids of the trials of the performance sweeps (the rows :func:`example_cases` reads)."""
    perf = [s for s in cfg.sweeps if s.kind == "performance" and not s.is_print]
    return [t for s in perf for p in points[s.name] for t in p.trial_ids]


def example_cases(
    cfg: StudyConfig, points: dict[str, list[Point]], rows: dict[str, dict[str, Any]]
) -> list[ExampleCase]:
    """Per performance sweep and case: the first scene whose row the oracle found feasible
    (the first scene when none is), and the trial of each planner on that scene."""
    out = []
    for s in [s for s in cfg.sweeps if s.kind == "performance" and not s.is_print]:
        cases: dict[str, list[Point]] = defaultdict(list)
        for pt in points[s.name]:
            cases[pt.case].append(pt)
        for case, pts in cases.items():
            feasible = (
                t for t in pts[0].trials if rows.get(t.trial_id, {"feasible": 0}).get("feasible") != 0
            )
            trial = next(feasible, pts[0].trials[0])
            by_planner = {
                pt.planner: next((u for u in pt.trials if u.scene == trial.scene), pt.trials[0]) for pt in pts
            }
            assert isinstance(trial.scene, SceneSpec)  # print sweeps have no examples
            out.append(ExampleCase(s, case, trial.scene, by_planner))
    return out


def plan_example(scene: Any, trial: TrialSpec, smooth: str) -> Any:
    """``trial``'s planner on ``scene`` (its parameters and seed, no time limit), smoothed by ``smooth``."""
    from beadpath.api import plan

    return plan(scene, trial.planner, seed=trial.seed or 0, smooth=smooth, **dict(trial.params))


def store_examples(cfg: StudyConfig, points: dict[str, list[Point]], store: Store) -> int:
    """Plan the example trials whose toolpaths ``store`` lacks and save them; return how many."""
    rows = {r["trial_id"]: r for r in store.rows(performance_trial_ids(cfg, points))}
    cases = example_cases(cfg, points, rows)
    have = store.path_keys()
    new: list[tuple[str, str, str]] = []
    for ex in cases:
        todo = [(t, m) for t in ex.trials.values() for m in SMOOTH_MODES if (t.trial_id, m) not in have]
        if not todo:
            continue
        scene = SceneSpec.from_dict(ex.scene.to_dict()).build()
        for t, mode in todo:
            new.append((t.trial_id, mode, json.dumps(plan_example(scene, t, mode).to_dict())))
            have.add((t.trial_id, mode))
    store.add_paths(new)
    return len(new)


def wanted_keys(cases: Iterable[ExampleCase]) -> set[tuple[str, str]]:
    """The ``(trial id, smooth mode)`` keys of the toolpaths ``cases`` need."""
    return {(t.trial_id, m) for ex in cases for t in ex.trials.values() for m in SMOOTH_MODES}
