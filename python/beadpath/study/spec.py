"""Trial specs: what one trial is, its stable id, and how a study config expands into trials.

A trial is a pure function of its :class:`TrialSpec` (scene spec, planner, effective
parameters, planner seed, oracle, time limit). Its id is a hash of the canonical JSON of
the spec, so the same trial in two sweeps, two runs or two executors is the same row.

The seed enters only what it affects: periodic scenes ignore the scene seed, and
deterministic planners (``randomized`` false in the registry) ignore the planner seed, so
their duplicates collapse into one trial (a periodic scene with a deterministic planner is
one instance, whatever the number of seeds).
"""

from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field
from functools import cache
from typing import Any

from beadpath.study.config import DerivedCount, StudyConfig, Sweep, resolve_planners

__all__ = [
    "OracleSpec",
    "Point",
    "SceneSpec",
    "TrialSpec",
    "expand_sweep",
    "registry",
    "resolve_oracle",
    "spec_hash",
]


def spec_hash(obj: Any) -> str:
    """A stable 16-hex-digit id of a JSON-able object (sha256 of its canonical JSON)."""
    text = json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def registry() -> dict[str, Any]:
    """The planner registry by name (:class:`beadpath.api.PlannerInfo`), in order."""
    from beadpath.api import planners

    return {p.name: p for p in planners()}


@dataclass(frozen=True)
class SceneSpec:
    """A scene of the paper's family: structure, arrangement, count, seed (None: periodic)."""

    structure: str
    arrangement: str
    count: int
    seed: int | None

    def to_dict(self) -> dict[str, Any]:
        """The spec as a plain dict (the ``scene`` column)."""
        return {
            "preset": "paper",
            "structure": self.structure,
            "arrangement": self.arrangement,
            "count": self.count,
            "seed": self.seed,
        }

    @property
    def hash(self) -> str:
        """Stable id of the scene."""
        return spec_hash(self.to_dict())

    def build(self) -> Any:
        """The :class:`beadpath.Scene`."""
        from beadpath.scene import Scene

        return Scene.paper(
            structure=self.structure,  # type: ignore[arg-type]
            arrangement=self.arrangement,  # type: ignore[arg-type]
            count=self.count,
            seed=0 if self.seed is None else self.seed,
        )

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> SceneSpec:
        """Inverse of :meth:`to_dict`."""
        return cls(d["structure"], d["arrangement"], int(d["count"]), d["seed"])


@dataclass(frozen=True)
class OracleSpec:
    """The feasibility oracle: a planner and its parameters, or ``none``."""

    planner: str | None
    params: tuple[tuple[str, float], ...] = ()

    @property
    def label(self) -> str:
        """``tangent``, ``astar(grid_size=2)`` or ``none``."""
        if self.planner is None:
            return "none"
        if not self.params:
            return self.planner
        return f"{self.planner}({', '.join(f'{k}={v:g}' for k, v in self.params)})"


def resolve_oracle(choice: str, reg: dict[str, Any]) -> OracleSpec:
    """The oracle for a config's ``oracle`` value.

    ``auto``: the first registered planner that is complete, optimal and any-angle (an
    exact planner); else the first complete one, at ``grid_size`` 2 when it has that
    parameter (a fine grid). ``none``: no oracle. A name: that planner at its defaults.
    """
    if choice == "none":
        return OracleSpec(None)
    if choice != "auto":
        return OracleSpec(choice)
    for p in reg.values():
        if p.complete and p.optimal and p.any_angle:
            return OracleSpec(p.name)
    for p in reg.values():
        if p.complete:
            has_grid = any(q.name == "grid_size" for q in p.params)
            return OracleSpec(p.name, (("grid_size", 2.0),) if has_grid else ())
    return OracleSpec(None)


@dataclass(frozen=True)
class TrialSpec:
    """One trial. ``params`` are the effective parameters (registry defaults filled in),
    sorted; ``seed`` is the planner seed (None for a deterministic planner)."""

    scene: SceneSpec
    planner: str
    params: tuple[tuple[str, float], ...]
    seed: int | None
    oracle: OracleSpec
    time_limit: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """Plain dict: what the id hashes and what a worker receives."""
        return {
            "scene": self.scene.to_dict(),
            "planner": self.planner,
            "params": dict(self.params),
            "seed": self.seed,
            "oracle": {"planner": self.oracle.planner, "params": dict(self.oracle.params)},
            "time_limit": self.time_limit,
        }

    @property
    def trial_id(self) -> str:
        """Stable id: hash of :meth:`to_dict` (computed once per distinct spec)."""
        return _trial_id(self)


@cache
def _trial_id(spec: TrialSpec) -> str:
    # A study expands its specs more than once (derived sweeps); equal specs share an id.
    return spec_hash(spec.to_dict())


@dataclass
class Point:
    """One point of a sweep: a planner with fixed parameter values on one scene family,
    over the seeds. ``x`` is the value of the sweep's swept variable."""

    sweep: str
    planner: str
    params: dict[str, float]
    structure: str
    arrangement: str
    count: int
    x: float
    trials: list[TrialSpec] = field(default_factory=list)

    @property
    def case(self) -> str:
        """``structure-arrangement-count``, e.g. ``open-random-256``."""
        return f"{self.structure}-{self.arrangement}-{self.count}"

    @property
    def trial_ids(self) -> list[str]:
        """Distinct trial ids, in order."""
        return list(dict.fromkeys(t.trial_id for t in self.trials))


def _families(sweep: Sweep, counts: list[int]) -> list[tuple[str, str, int]]:
    if sweep.cases is not None:
        return [(c.structure, c.arrangement, c.count) for c in sweep.cases]
    return [(s, a, n) for s in sweep.structures for a in sweep.arrangements for n in counts]


def expand_sweep(
    cfg: StudyConfig,
    sweep: Sweep,
    reg: dict[str, Any],
    derived: dict[tuple[str, str, str], int] | None = None,
) -> list[Point]:
    """The sweep's points with their trials, in a deterministic order.

    ``derived`` maps (planner, structure, arrangement) to the count for a sweep whose
    ``counts`` is a :class:`DerivedCount` (see :func:`beadpath.study.analysis.derive_counts`);
    families missing from it are skipped.
    """
    oracle = resolve_oracle(cfg.oracle, reg)
    n_seeds = sweep.seeds or cfg.seeds
    seeds = range(cfg.seed_start, cfg.seed_start + n_seeds)
    points: list[Point] = []
    for entry in resolve_planners(sweep, reg):
        info = reg[entry.name]
        defaults = {p.name: float(p.default) for p in info.params}
        axes = sorted(entry.grid)
        combos = list(itertools.product(*(entry.grid[a] for a in axes))) or [()]
        if isinstance(sweep.counts, DerivedCount):
            fams = []
            for s in sweep.structures:
                for a in sweep.arrangements:
                    n = (derived or {}).get((entry.name, s, a))
                    if n is not None:
                        fams.append((s, a, n))
        else:
            fams = _families(sweep, list(sweep.counts or []))
        for structure, arrangement, count in fams:
            for combo in combos:
                given = dict(entry.params) | {a: float(v) for a, v in zip(axes, combo, strict=True)}
                eff = defaults | given
                params = tuple(sorted(eff.items()))
                x = float(count) if sweep.x == "count" else float(eff[sweep.x])
                pt = Point(sweep.name, entry.name, given, structure, arrangement, count, x)
                for s in seeds:
                    scene = SceneSpec(structure, arrangement, count, s if arrangement == "random" else None)
                    for r in range(sweep.repetitions):
                        pseed = s * sweep.repetitions + r if info.randomized else None
                        pt.trials.append(TrialSpec(scene, entry.name, params, pseed, oracle, cfg.time_limit))
                points.append(pt)
    return points
