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
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

from beadpath.study.config import DerivedCount, StudyConfig, Sweep, resolve_planners

__all__ = [
    "AnySceneSpec",
    "FileSceneSpec",
    "FloorPlanSpec",
    "OracleSpec",
    "Point",
    "SceneSpec",
    "TrialSpec",
    "expand_sweep",
    "print_x",
    "registry",
    "resolve_oracle",
    "scene_spec_from_dict",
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


class _Hashed:
    """A scene spec's ``hash``: the stable id of its :meth:`to_dict`."""

    def to_dict(self) -> dict[str, Any]:
        raise NotImplementedError

    @property
    def hash(self) -> str:
        """Stable id of the scene."""
        return spec_hash(self.to_dict())


@dataclass(frozen=True)
class FileSceneSpec(_Hashed):
    """A scene file (a print scene or any): its resolved ``path``, the ``sha256`` of its
    bytes (a changed file is another scene), and what the rows show of it: ``arrangement``
    (the file's stem; ``name`` in the ``scene`` column), ``structure`` (``print`` or the
    structure's kind; ``kind``) and ``count`` (its obstacles). The scene seed does not enter."""

    path: str
    sha256: str
    arrangement: str
    structure: str
    count: int
    seed: None = None

    def to_dict(self) -> dict[str, Any]:
        """The spec as a plain dict (the ``scene`` column)."""
        return {
            "preset": "file", "path": self.path, "sha256": self.sha256, "name": self.arrangement,
            "kind": self.structure, "count": self.count, "seed": None,
        }  # fmt: skip

    def build(self) -> Any:
        """The :class:`beadpath.Scene` read from the file; :class:`InvalidInputError` when
        the file changed since the study was expanded."""
        from beadpath.errors import InvalidInputError
        from beadpath.scene import Scene

        now = _sha256(Path(self.path))
        if now != self.sha256:
            raise InvalidInputError.of(
                "scenes", repr(self.path), "the file changed since the study was expanded; run it again"
            )
        return Scene.load(self.path)

    @classmethod
    def of(cls, path: str | Path) -> FileSceneSpec:
        """The spec of the file ``path`` (read once per process while it is unchanged)."""
        p = Path(path).resolve()
        st = p.stat() if p.exists() else None
        key = (str(p), st.st_mtime_ns if st else 0, st.st_size if st else 0)
        hit = _FILE_SPECS.get(key)
        if hit is None:
            from beadpath.scene import Scene

            scene = Scene.load(p)
            kind = "print" if scene.is_print() or scene.structure is None else scene.structure.kind
            hit = cls(str(p), _sha256(p), p.stem, kind, scene.obstacles.count())
            _FILE_SPECS[key] = hit
        return hit


_FILE_SPECS: dict[tuple[str, int, int], FileSceneSpec] = {}


def _sha256(p: Path) -> str:
    from beadpath.errors import InvalidInputError

    try:
        return hashlib.sha256(p.read_bytes()).hexdigest()
    except OSError as exc:
        raise InvalidInputError.of("scenes", repr(str(p)), f"cannot read it: {exc.strerror or exc}") from None


@dataclass(frozen=True)
class FloorPlanSpec(_Hashed):
    """A generated floor plan (:func:`beadpath.generate.floor_plan`): ``walls`` open walls,
    ``obstacles`` obstacles (a share ``partial`` of partial height), ``rooms`` closed rooms,
    ``layers`` layers, scene ``seed``. Rows: ``structure`` ``floor_plan``, ``arrangement``
    ``walls<N>``, ``count`` the obstacles."""

    walls: int
    obstacles: int
    partial: float
    rooms: int
    layers: int
    seed: int

    structure = "floor_plan"

    @property
    def arrangement(self) -> str:
        """The ``arrangement`` column: ``walls<N>``."""
        return f"walls{self.walls}"

    @property
    def count(self) -> int:
        """The ``count`` column: the obstacles."""
        return self.obstacles

    def to_dict(self) -> dict[str, Any]:
        """The spec as a plain dict (the ``scene`` column)."""
        return {
            "preset": "floor_plan", "walls": self.walls, "obstacles": self.obstacles, "partial": self.partial,
            "rooms": self.rooms, "layers": self.layers, "seed": self.seed,
        }  # fmt: skip

    def build(self) -> Any:
        """The :class:`beadpath.Scene`."""
        from beadpath.generate import floor_plan
        from beadpath.scene import Scene

        data = floor_plan(
            self.seed, self.walls, self.obstacles, self.partial, rooms=self.rooms, layers=self.layers
        )
        return Scene.from_dict(data, source=f"floor_plan(seed {self.seed})")


#: Any scene spec of a trial.
AnySceneSpec = SceneSpec | FileSceneSpec | FloorPlanSpec


def scene_spec_from_dict(d: dict[str, Any]) -> AnySceneSpec:
    """The scene spec of a ``scene`` column / a trial's ``scene`` (by its ``preset``)."""
    preset = d.get("preset", "paper")
    if preset == "file":
        return FileSceneSpec(d["path"], d["sha256"], d["name"], d["kind"], int(d["count"]))
    if preset == "floor_plan":
        return FloorPlanSpec(
            int(d["walls"]), int(d["obstacles"]), float(d["partial"]), int(d["rooms"]), int(d["layers"]),
            int(d["seed"]),
        )  # fmt: skip
    return SceneSpec.from_dict(d)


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

    scene: AnySceneSpec
    planner: str
    params: tuple[tuple[str, float], ...]
    seed: int | None
    oracle: OracleSpec
    time_limit: float | None = None
    #: Print options set over the scene's ``print:`` section (sorted by name).
    print_options: tuple[tuple[str, Any], ...] = ()
    #: The online scenario's every axis (sorted by name; :mod:`beadpath.study.online`).
    online: tuple[tuple[str, Any], ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """Plain dict: what the id hashes and what a worker receives (``print`` only when
        print options are set, ``online`` only for an online trial: the ids of the
        paper's trials are unchanged)."""
        d = {
            "scene": self.scene.to_dict(),
            "planner": self.planner,
            "params": dict(self.params),
            "seed": self.seed,
            "oracle": {"planner": self.oracle.planner, "params": dict(self.oracle.params)},
            "time_limit": self.time_limit,
        }
        if self.print_options:
            d["print"] = dict(self.print_options)
        if self.online:
            d["online"] = dict(self.online)
        return d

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
    #: The print options of the point (a print sweep's axes), else empty.
    print_options: dict[str, Any] = field(default_factory=dict)
    #: The online scenario of the point (every axis), else empty.
    online: dict[str, Any] = field(default_factory=dict)

    @property
    def case(self) -> str:
        """``structure-arrangement-count``, e.g. ``open-random-256``."""
        return f"{self.structure}-{self.arrangement}-{self.count}"

    @property
    def label(self) -> str:
        """The planner with its print options: ``tangent (join=true, lift=never)``; an
        online point's with its strategy: ``tangent (unclear)``."""
        from beadpath.study.print_options import print_label

        if self.online:
            return f"{self.planner} ({self.online['strategy']})"
        return f"{self.planner} ({print_label(self.print_options)})" if self.print_options else self.planner

    @property
    def trial_ids(self) -> list[str]:
        """Distinct trial ids, in order."""
        return list(dict.fromkeys(t.trial_id for t in self.trials))


def _families(sweep: Sweep, counts: list[int]) -> list[tuple[str, str, int]]:
    if sweep.cases is not None:
        return [(c.structure, c.arrangement, c.count) for c in sweep.cases]
    return [(s, a, n) for s in sweep.structures for a in sweep.arrangements for n in counts]


def _grid_of(
    entry: Any, reg: dict[str, Any]
) -> tuple[Any, dict[str, float], list[str], list[tuple[Any, ...]]]:
    """A planner entry's registry info, parameter defaults, swept axes and their product."""
    info = reg[entry.name]
    defaults = {p.name: float(p.default) for p in info.params}
    axes = sorted(entry.grid)
    return info, defaults, axes, list(itertools.product(*(entry.grid[a] for a in axes))) or [()]


def print_x(name: str, value: Any) -> float:
    """The x of a print option's value: a number as itself, ``false``/``true`` as 0/1, a
    choice as its place among the option's choices."""
    from beadpath.study.print_options import PRINT_OPTIONS

    opt = PRINT_OPTIONS[name]
    if opt.kind == "choice":
        return float(opt.choices.index(value))
    return float(value)


def _print_combos(sweep: Sweep) -> list[dict[str, Any]]:
    from beadpath.study.print_options import PRINT_OPTIONS

    axes = [k for k in PRINT_OPTIONS if k in sweep.print_axes]
    return [dict(zip(axes, c, strict=True)) for c in itertools.product(*(sweep.print_axes[a] for a in axes))]


def _print_points(
    cfg: StudyConfig, sweep: Sweep, reg: dict[str, Any], oracle: OracleSpec, seeds: Sequence[int]
) -> list[Point]:
    """The points of a print sweep: scene files or floor plans x planners x their grids x
    the print options' product."""
    if sweep.scenes is not None:
        files = [FileSceneSpec.of(f) for f in sweep.scenes]
        families: list[tuple[tuple[str, str, int], list[AnySceneSpec]]] = [
            ((f.structure, f.arrangement, f.count), [f]) for f in files
        ]
    elif sweep.floor_plans is not None:
        fp = sweep.floor_plans
        families = []
        for w in fp.walls:
            for n in fp.obstacles:
                specs: list[AnySceneSpec] = [
                    FloorPlanSpec(w, n, fp.partial, fp.rooms, fp.layers, s) for s in seeds
                ]
                families.append((("floor_plan", f"walls{w}", n), specs))
    else:  # the paper's scenes with print options set: each a one-structure print
        fams = (
            _families(sweep, list(sweep.counts or [])) if not isinstance(sweep.counts, DerivedCount) else []
        )
        families = [
            ((st, ar, n), [SceneSpec(st, ar, n, s if ar == "random" else None) for s in seeds])
            for st, ar, n in fams
        ]
    points: list[Point] = []
    for entry in resolve_planners(sweep, reg):
        info, defaults, axes, combos = _grid_of(entry, reg)
        for (structure, arrangement, count), scenes in families:
            for combo in combos:
                given = dict(entry.params) | {a: float(v) for a, v in zip(axes, combo, strict=True)}
                eff = defaults | given
                params = tuple(sorted(eff.items()))
                for options in _print_combos(sweep):
                    if sweep.x == "count":
                        x = float(count)
                    elif sweep.x in options:
                        x = print_x(sweep.x, options[sweep.x])
                    else:
                        x = float(eff[sweep.x])
                    pt = Point(
                        sweep.name, entry.name, given, structure, arrangement, count, x, print_options=options
                    )
                    popts = tuple(sorted(options.items()))
                    for scene in dict.fromkeys(scenes):
                        n_reps = sweep.repetitions
                        base = scene.seed if scene.seed is not None else 0
                        for r in range(n_reps):
                            pseed = base * n_reps + r if info.randomized else None
                            pt.trials.append(
                                TrialSpec(scene, entry.name, params, pseed, oracle, cfg.time_limit, popts)
                            )
                    points.append(pt)
    return points


def _online_combos(sweep: Sweep) -> list[dict[str, Any]]:
    """Every value of every axis (the defaults filled in) for each combination of the
    sweep's online axes, in axis order."""
    from beadpath.study.online import ONLINE_OPTIONS, check_online_option, online_defaults

    axes = [k for k in ONLINE_OPTIONS if k in sweep.online]
    combos = itertools.product(*([check_online_option(a, v) for v in sweep.online[a]] for a in axes))
    return [online_defaults(dict(zip(axes, c, strict=True))) for c in combos]


def _online_points(
    cfg: StudyConfig, sweep: Sweep, reg: dict[str, Any], oracle: OracleSpec, seeds: Sequence[int]
) -> list[Point]:
    """The points of an online sweep: scene families x planners x their grids x the
    online axes' product; each trial's seed (the scenario's and the simulation's) is the
    scene seed times the repetitions plus the repetition, whatever the planner."""
    from beadpath.study.online import online_x

    if sweep.scenes is not None:
        files = [FileSceneSpec.of(f) for f in sweep.scenes]
        families: list[tuple[tuple[str, str, int], list[AnySceneSpec]]] = [
            ((f.structure, f.arrangement, f.count), [f]) for f in files
        ]
    else:
        families = [
            ((st, ar, n), [SceneSpec(st, ar, n, s if ar == "random" else None) for s in seeds])
            for st, ar, n in _families(sweep, list(sweep.counts or []))  # type: ignore[arg-type]
        ]
    combos_online = _online_combos(sweep)
    points: list[Point] = []
    for entry in resolve_planners(sweep, reg):
        _, defaults, axes, combos = _grid_of(entry, reg)
        for (structure, arrangement, count), scenes in families:
            for combo in combos:
                given = dict(entry.params) | {a: float(v) for a, v in zip(axes, combo, strict=True)}
                eff = defaults | given
                params = tuple(sorted(eff.items()))
                for online in combos_online:
                    if sweep.x == "count":
                        x = float(count)
                    elif sweep.x in online:
                        x = online_x(sweep.x, online[sweep.x])
                    else:
                        x = float(eff[sweep.x])
                    pt = Point(sweep.name, entry.name, given, structure, arrangement, count, x, online=online)
                    key = tuple(sorted(online.items()))
                    for scene in dict.fromkeys(scenes):
                        base = scene.seed if scene.seed is not None else 0
                        for r in range(sweep.repetitions):
                            seed = base * sweep.repetitions + r
                            pt.trials.append(
                                TrialSpec(scene, entry.name, params, seed, oracle, cfg.time_limit, online=key)
                            )
                    points.append(pt)
    return points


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
    seeds: Sequence[int] = (
        sweep.scene_seeds
        if sweep.scene_seeds is not None
        else range(cfg.seed_start, cfg.seed_start + n_seeds)
    )
    if sweep.is_online:
        return _online_points(cfg, sweep, reg, oracle, seeds)
    if sweep.is_print:
        return _print_points(cfg, sweep, reg, oracle, seeds)
    points: list[Point] = []
    for entry in resolve_planners(sweep, reg):
        info, defaults, axes, combos = _grid_of(entry, reg)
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
