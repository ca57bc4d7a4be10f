"""Study configs: pydantic models of a study YAML, validated against the planner registry.

A study is a list of *sweeps*. Each sweep is scenes (structures x arrangements x obstacle
counts, or explicit ``cases``) x seeds x planners x a parameter grid x repetitions::

    name: my-study
    seeds: 50                      # scene seeds 0..49 for every sweep (override per sweep)
    oracle: auto                   # feasibility oracle: auto | a planner name | none
    sweeps:
      - name: grid
        x: grid_size               # the swept variable the figures plot against
        structures: [open]
        arrangements: [random]
        counts: [128]
        planners: [dijkstra, astar]
        grid: {grid_size: [4, 8, 12]}

``counts`` may also be derived from an earlier sweep: ``{near_success: 0.5, of: obstacles}``
picks, per planner, structure and arrangement, the count whose success rate in sweep
``obstacles`` is nearest 50 % (``combine: min`` takes the least over that sweep's planners).
Errors name the field: ``invalid sweeps[1].planners[0] = 'rrtx': unknown planner ...``.

**Prints.** A sweep may plan print scenes (many structures, many layers) instead of the
paper's: ``scenes`` (scene files, relative to the study file) or ``floor_plans``
(:func:`beadpath.generate.floor_plan` with each scene seed), and sweep the print options
(:data:`~beadpath.study.print_options.PRINT_OPTIONS`) as axes under ``print``; ``x`` may
name one of them. Its trials record the print's metrics (travel length, starts, lifts,
layer shifts; :data:`~beadpath.study.worker.PRINT_COLUMNS`)::

      - name: print-options
        floor_plans: {walls: [8], obstacles: [40], layers: 6}
        planners: [tangent]
        x: join
        print: {join: [false, true], lift: [never, when_needed]}

**Online.** A sweep with an ``online`` section prints each scene's structure online under
scenarios drawn from it (:mod:`beadpath.study.online`): its axes (hidden share, late
obstacles, sensor range, fov, noise, margin, look-ahead, speed, strategy) are swept with
the planners, ``x`` may name one of them, and ``scene_seeds`` (any sweep) lists the scene
seeds explicitly (feasible ones, say)::

      - name: range
        cases: [{structure: closed, arrangement: random, count: 64}]
        scene_seeds: [5, 6, 9]
        planners: [tangent, astar]
        x: range
        online: {hidden: [0.5], range: [75, 150, 300], strategy: [unclear, always]}

**Your own scenes.** ``scenes`` at the top gives scene files (relative to the study file)
to every sweep that names no scenes of its own; a sweep may also say ``scene: FILE`` for
one file. The report then leaves out what compares with the paper::

    name: my-site
    seeds: 1
    scenes: [site-a.yaml, site-b.yaml]
    sweeps:
      - {name: planners, planners: [tangent, astar, rrt_connect]}
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from beadpath.errors import (
    InvalidInputError,
    ResourceLimitError,
    StudyConfigError,
    format_field,
    join_problems,
)
from beadpath.io.text import load_yaml

__all__ = [
    "MAX_REPETITIONS",
    "MAX_SEED",
    "MAX_SEEDS",
    "MAX_TRIALS",
    "Case",
    "DerivedCount",
    "FloorPlans",
    "PaperClaim",
    "PlannerEntry",
    "StudyConfig",
    "StudyConfigError",
    "Sweep",
    "Table1Row",
    "estimate_trials",
    "load_config",
    "online_config_path",
    "paper_config_path",
    "print_config_path",
]

#: Most scene seeds per point (``seeds``, per study and per sweep).
MAX_SEEDS = 100_000
#: Most planner seeds per scene (``repetitions``).
MAX_REPETITIONS = 1_000
#: Most trials a study may expand to (estimated before anything is expanded).
MAX_TRIALS = 10_000_000
#: Largest seed: seeds are unsigned 64-bit integers.
MAX_SEED = 2**64 - 1

# strict: a bool is not a number (pydantic's lax mode reads ``true`` as 1.0)
Number = Annotated[float, Field(allow_inf_nan=False, strict=True)]
Count = Annotated[int, Field(ge=0, le=100_000, strict=True)]

Structure = Literal["open", "closed"]
Arrangement = Literal["random", "periodic"]
Name = Annotated[str, Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$", max_length=64)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class PlannerEntry(_Strict):
    """A planner of a sweep with its own fixed ``params`` and parameter ``grid``."""

    name: str = Field(description="Registry name (see `beadpath planners`).")
    params: dict[str, Number] = Field(default_factory=dict, description="Fixed parameters.")
    grid: dict[str, list[Number]] = Field(
        default_factory=dict, description="Parameter values to sweep (cartesian product)."
    )
    optional: bool = Field(default=False, description="Skip silently when the planner is not registered.")


class Case(_Strict):
    """One scene family: structure, arrangement and obstacle count."""

    structure: Structure
    arrangement: Arrangement
    count: Count


class DerivedCount(_Strict):
    """Obstacle counts taken from an earlier sweep's results: the count whose success rate
    is nearest ``near_success`` (ties: the larger count)."""

    near_success: float = Field(gt=0, lt=1, strict=True, description="Target success rate, e.g. 0.5.")
    of: str = Field(description="Name of an earlier sweep whose x is `count`.")
    combine: Literal["per_planner", "min", "max"] = Field(
        default="per_planner",
        description="per_planner: each planner its own count (the source must hold it); "
        "min/max: one count per structure and arrangement over the source's planners.",
    )


class FloorPlans(_Strict):
    """Generated floor plans (:func:`beadpath.generate.floor_plan`), one per scene seed and
    per ``walls`` x ``obstacles`` value."""

    walls: list[Annotated[int, Field(ge=0, le=10_000, strict=True)]] = Field(min_length=1)
    obstacles: list[Count] = Field(min_length=1)
    partial: float = Field(
        default=0.5, ge=0, le=1, strict=True, description="Share of partial-height obstacles."
    )
    rooms: int = Field(default=1, ge=0, le=10_000, strict=True, description="Free-standing closed rooms.")
    layers: int = Field(default=10, ge=1, le=100_000, strict=True, description="Layers of every structure.")


class Sweep(_Strict):
    """One sweep: a cartesian product of scenes, seeds, planners and parameter values."""

    name: Name
    title: str = Field(default="", description="Heading in the report.")
    figure: str = Field(default="", description="The paper's figure it reproduces, e.g. 'Fig. 3a'.")
    kind: Literal["sensitivity", "performance", "density"] = Field(
        default="sensitivity",
        description="sensitivity: success/run time vs x; performance: metric bars per case; "
        "density: the highest count where some planner still succeeds.",
    )
    x: str = Field(default="count", description="Swept variable plotted on the x axis: count or a param.")
    structures: list[Structure] = Field(default_factory=lambda: ["open", "closed"], min_length=1)
    arrangements: list[Arrangement] = Field(default_factory=lambda: ["random"], min_length=1)
    counts: list[Count] | DerivedCount | None = None
    cases: list[Case] | None = Field(
        default=None, description="Explicit scene families (instead of the product)."
    )
    scenes: list[str] | None = Field(
        default=None,
        description="Scene files (print scenes or any), relative to the study file (instead of counts).",
    )
    floor_plans: FloorPlans | None = Field(
        default=None, description="Generated floor plans (instead of counts)."
    )
    print_axes: dict[str, list[Any]] = Field(
        default_factory=dict,
        alias="print",
        description="Print options to sweep (cartesian product): layer_mode, join, order, seam, "
        "seam_vertex, max_layer_shift, lift, lift_height, layers.",
    )
    online: dict[str, list[Any]] = Field(
        default_factory=dict,
        description="Online scenario axes to sweep (cartesian product; see beadpath.study.online): "
        "hidden, late, range, fov, noise, margin, lookahead, speed, strategy.",
    )
    scene_seeds: list[Annotated[int, Field(ge=0, le=MAX_SEED, strict=True)]] | None = Field(
        default=None,
        min_length=1,
        max_length=MAX_SEEDS,
        description="Explicit scene seeds (e.g. feasible ones) instead of seed_start .. + seeds.",
    )
    planners: Literal["all"] | list[str | PlannerEntry] = Field(
        description="`all` (every registered planner) or a list of names / entries."
    )
    params: dict[str, Number] = Field(
        default_factory=dict, description="Fixed parameters, applied to each planner that has them."
    )
    grid: dict[str, list[Number]] = Field(
        default_factory=dict, description="Swept parameters, applied to each planner that has them."
    )
    seeds: int | None = Field(
        default=None,
        ge=1,
        le=MAX_SEEDS,
        strict=True,
        description="Scene seeds for this sweep (default: study's).",
    )
    repetitions: int = Field(
        default=1,
        ge=1,
        le=MAX_REPETITIONS,
        strict=True,
        description="Planner seeds per scene for randomised planners.",
    )
    limit_success: float = Field(
        default=0.5,
        gt=0,
        le=1,
        strict=True,
        description="density: success rate a planner must reach at a count.",
    )
    paper: dict[str, Number] = Field(
        default_factory=dict,
        description="The paper's values for the report, e.g. density limits by structure-arrangement.",
    )

    @model_validator(mode="before")
    @classmethod
    def _one_scene(cls, data: Any) -> Any:
        # ``scene: FILE`` is ``scenes: [FILE]``
        if isinstance(data, dict) and "scene" in data:
            data = dict(data)
            one = data.pop("scene")
            if "scenes" in data:
                raise ValueError("give scene or scenes, not both")
            data["scenes"] = [one]
        return data

    @model_validator(mode="after")
    def _scenes(self) -> Sweep:
        given = [
            self.counts is not None,
            self.cases is not None,
            self.scenes is not None,
            self.floor_plans is not None,
        ]
        if sum(given) != 1:
            raise ValueError("give exactly one of counts, cases, scenes or floor_plans")
        if self.cases is not None and not self.cases:
            raise ValueError("cases is empty")
        if self.scenes is not None and not self.scenes:
            raise ValueError("scenes is empty")
        if isinstance(self.counts, list) and not self.counts:
            raise ValueError("counts is empty")
        return self

    @field_validator("print_axes")
    @classmethod
    def _print_axes(cls, v: dict[str, list[Any]]) -> dict[str, list[Any]]:
        # values as the scene holds them (2 -> 2.0 mm); bad ones are named by _check_registry
        from beadpath.study.print_options import check_print_option

        out = {}
        for name, values in v.items():
            try:
                out[name] = [check_print_option(name, x) for x in values]
            except InvalidInputError:
                out[name] = values
        return out

    @property
    def is_print(self) -> bool:
        """True when the sweep plans print scenes (files, floor plans) or sweeps print options."""
        return not self.online and (
            self.scenes is not None or self.floor_plans is not None or bool(self.print_axes)
        )

    @property
    def is_online(self) -> bool:
        """True when the sweep prints online under drawn scenarios (an ``online:`` section)."""
        return bool(self.online)

    @field_validator("grid")
    @classmethod
    def _grid_non_empty(cls, v: dict[str, list[float]]) -> dict[str, list[float]]:
        for k, vals in v.items():
            if not vals:
                raise ValueError(f"grid.{k} is empty")
        return v


class Table1Row(_Strict):
    """A row of the paper's Table 1 and the rule that regenerates it from a sweep.

    Rule ``max_success``: among the swept values, those with the highest success rate
    (pooled over the sweep's structures, arrangements and the listed planners); ties broken
    by ``tie``: ``largest`` / ``smallest`` value or ``fastest`` (least mean run time).
    Without ``sweep`` the row is a fixed setting, reported as such.
    """

    label: str
    paper: Number
    param: str | None = None
    sweep: str | None = None
    planners: list[str] = Field(
        default_factory=list, description="Planners pooled (default: all of the sweep's)."
    )
    tie: Literal["largest", "smallest", "fastest"] = "largest"
    value: Number | None = Field(default=None, description="The value used when not swept.")


class PaperClaim(_Strict):
    """A number the paper reports, set beside beadpath's in the report.

    ``metric`` is a metric column (``runtime_s``, ``rmse``...). With ``planner`` the claim
    is that planner's mean; with ``versus`` it is ``mean(versus) - mean(planner...)``
    (the paper's "~0.4 s shorter than PRM"), ``planner`` may list several, pooled.
    """

    case: str = Field(description="Case key structure-arrangement-count, e.g. open-random-256.")
    metric: str
    value: Number
    planner: list[str]
    versus: str | None = None
    text: str = ""


class StudyConfig(_Strict):
    """A whole study (see the module docs)."""

    name: Name
    description: str = ""
    seeds: int = Field(
        default=100,
        ge=1,
        le=MAX_SEEDS,
        strict=True,
        description="Scene seeds per point (0 .. seeds-1 + seed_start).",
    )
    seed_start: int = Field(
        default=0, ge=0, le=MAX_SEED, strict=True, description="First scene seed (unsigned 64-bit)."
    )
    oracle: str = Field(
        default="auto",
        description="Feasibility oracle: auto (a complete, optimal, any-angle planner when "
        "registered, else astar with grid_size 2), a planner name, or none.",
    )
    time_limit: float | None = Field(
        default=None, gt=0, allow_inf_nan=False, strict=True, description="Wall-time budget per leg (s)."
    )
    scenes: list[str] | None = Field(
        default=None,
        description="Scene files (relative to the study file) for every sweep that gives no "
        "counts, cases, scenes or floor_plans.",
    )
    sweeps: list[Sweep] = Field(min_length=1)
    table1: list[Table1Row] = Field(default_factory=list)
    paper_claims: list[PaperClaim] = Field(default_factory=list)
    examples: bool = Field(default=True, description="Draw example scenes of the performance cases.")

    @model_validator(mode="before")
    @classmethod
    def _own_scenes(cls, data: Any) -> Any:
        # the study's ``scenes`` go to each sweep that names no scenes of its own
        return _with_own_scenes(data)

    @property
    def on_paper_scenes(self) -> bool:
        """True when some sweep plans the paper's scenes (counts or cases), so the report
        compares with the paper; False for a study of scene files and floor plans only."""
        return any(s.scenes is None and s.floor_plans is None for s in self.sweeps)

    @model_validator(mode="after")
    def _names(self) -> StudyConfig:
        most = max([self.seeds] + [s.seeds or 0 for s in self.sweeps])
        if self.seed_start + most - 1 > MAX_SEED:
            raise ValueError(
                f"seed_start = {self.seed_start}: seed_start + seeds - 1 must be at most 2^64 - 1"
            )
        seen: set[str] = set()
        for i, s in enumerate(self.sweeps):
            if s.name in seen:
                raise ValueError(f"sweeps[{i}].name = {s.name!r} repeats an earlier sweep")
            if isinstance(s.counts, DerivedCount):
                earlier = {t.name: t for t in self.sweeps[:i]}
                src = earlier.get(s.counts.of)
                if src is None:
                    raise ValueError(
                        f"sweeps[{i}].counts.of = {s.counts.of!r}: not an earlier sweep "
                        f"(earlier: {sorted(earlier)})"
                    )
                if src.x != "count":
                    raise ValueError(f"sweeps[{i}].counts.of = {s.counts.of!r}: that sweep's x is not count")
            seen.add(s.name)
        for i, row in enumerate(self.table1):
            if row.sweep is not None and row.sweep not in seen:
                raise ValueError(f"table1[{i}].sweep = {row.sweep!r}: no such sweep")
        return self

    # ------------------------------------------------------------------ helpers

    def sweep(self, name: str) -> Sweep:
        """The sweep called ``name``."""
        for s in self.sweeps:
            if s.name == name:
                return s
        raise KeyError(name)

    def with_seeds(self, seeds: int) -> StudyConfig:
        """A copy with ``seeds`` scene seeds everywhere (per-sweep overrides capped at it)."""
        data = self.model_dump()
        data["seeds"] = seeds
        for s in data["sweeps"]:
            if s["seeds"] is not None:
                s["seeds"] = min(s["seeds"], seeds)
            if s["scene_seeds"] is not None:
                s["scene_seeds"] = s["scene_seeds"][:seeds]
        try:
            cfg = StudyConfig.model_validate(data)
        except ValidationError as exc:
            raise _errors(exc, None) from None
        _check_size(cfg, "")
        return cfg

    def to_yaml(self) -> str:
        """The config as YAML (unset defaults included)."""
        return yaml.safe_dump(self.model_dump(mode="json", by_alias=True), sort_keys=False)


#: A sweep's keys that choose its scenes (one of them).
_SCENE_KEYS = ("counts", "cases", "scenes", "scene", "floor_plans")


def _with_own_scenes(data: Any) -> Any:
    """``data`` with the study's ``scenes`` given to every sweep (a mapping) that has none
    of :data:`_SCENE_KEYS`; anything else unchanged (the models name what is wrong)."""
    if not isinstance(data, dict) or data.get("scenes") is None or not isinstance(data.get("sweeps"), list):
        return data
    files = data["scenes"]
    return {
        **data,
        "sweeps": [
            {**s, "scenes": files} if isinstance(s, dict) and not any(k in s for k in _SCENE_KEYS) else s
            for s in data["sweeps"]
        ],
    }


def _is_union_tag(part: Any) -> bool:
    """pydantic puts union member tags (``list[int]``, ``DerivedCount``) in error locations."""
    return isinstance(part, str) and ("[" in part or part[:1].isupper() or part in ("str", "int", "float"))


def _errors(exc: ValidationError, source: str | None) -> StudyConfigError:
    lines: list[str] = []
    fields: list[str] = []
    for err in exc.errors(include_url=False):
        loc = tuple(p for p in err.get("loc", ()) if not _is_union_tag(p))
        field = format_field(loc)
        reason = str(err.get("msg", "invalid")).removeprefix("Value error, ")
        if err.get("type") == "extra_forbidden":
            reason = "unknown key"
        if reason.startswith(("sweeps[", "table1[", "seed_start")):
            lines.append(f"invalid {reason}")
            fields.append(reason.split(" = ", 1)[0])
            continue
        value = repr(err.get("input"))
        if len(value) > 80:
            value = value[:77] + "..."
        lines.append(f"invalid {field or 'study'} = {value}: {reason}")
        fields.append(field or "study")
    head = f"{source}: " if source else ""
    return StudyConfigError(
        head + join_problems(list(dict.fromkeys(lines))), field=fields[0] if fields else None
    )


def _check_registry(cfg: StudyConfig) -> list[str]:
    from beadpath._core import resolve_params
    from beadpath.api import planners

    reg = {p.name: p for p in planners()}
    problems: list[str] = []

    def check_params(field: str, planner: str, values: dict[str, Any], strict: bool) -> None:
        # the core's rules (Params::resolve), one value at a time so each is named
        info = {p.name for p in reg[planner].params}
        for k, v in values.items():
            if k not in info and not strict:
                continue  # a sweep-level parameter of another planner of the sweep
            vals = v if isinstance(v, list) else [v]
            for x in vals if k in info else vals[:1]:  # an unknown name: one message
                try:
                    resolve_params(planner, {k: x})
                except InvalidInputError as exc:
                    problems.append(f"invalid {field}.{k} = {x!r}: {exc.reason}")

    if cfg.oracle not in ("auto", "none") and cfg.oracle not in reg:
        problems.append(f"invalid oracle = {cfg.oracle!r}: unknown planner; registered: {sorted(reg)}")
    for i, s in enumerate(cfg.sweeps):
        base = f"sweeps[{i}]"
        entries = resolve_planners(s, reg)
        if s.planners != "all":
            for j, e in enumerate(s.planners):
                name = e if isinstance(e, str) else e.name
                if name not in reg and not (isinstance(e, PlannerEntry) and e.optional):
                    problems.append(
                        f"invalid {base}.planners[{j}] = {name!r}: unknown planner; registered: {sorted(reg)}"
                    )
                elif isinstance(e, PlannerEntry):
                    check_params(f"{base}.planners[{j}].params", name, e.params, True)
                    check_params(f"{base}.planners[{j}].grid", name, e.grid, True)
        known = {p.name for e in entries if e.name in reg for p in reg[e.name].params}
        for key in ("params", "grid"):
            for k, v in getattr(s, key).items():
                if k not in known:
                    problems.append(
                        f"invalid {base}.{key}.{k} = {v!r}: no planner of the sweep has parameter {k!r}"
                    )
            for e in entries:
                if e.name in reg:
                    check_params(f"{base}.{key}", e.name, getattr(s, key), False)
        problems += _print_problems(base, s)
        problems += _online_problems(base, s)
        axes = {k for e in entries for k in e.grid} | set(s.grid) | set(s.print_axes) | set(s.online)
        if s.x != "count" and s.x not in axes:
            problems.append(
                f"invalid {base}.x = {s.x!r}: must be 'count', a parameter of the grid, a print or an "
                "online axis"
            )
        if s.x == "count" and s.counts is not None and not isinstance(s.counts, list):
            problems.append(f"invalid {base}.x = 'count': counts are derived; sweep a parameter instead")
    return problems


def _print_problems(base: str, sweep: Sweep) -> list[str]:
    """What is wrong with a sweep's print axes, each naming its field."""
    from beadpath.study.print_options import PRINT_OPTIONS, check_print_option

    problems = []
    for name, values in sweep.print_axes.items():
        field = f"{base}.print.{name}"
        if name not in PRINT_OPTIONS:
            problems.append(
                f"invalid {field} = {values!r}: not a print option; options: {', '.join(PRINT_OPTIONS)}"
            )
            continue
        if not values:
            problems.append(f"invalid {field} = []: give at least one value")
        for i, x in enumerate(values):
            try:
                check_print_option(name, x, f"{field}[{i}]")
            except InvalidInputError as exc:
                problems.append(str(exc))
        if len({repr(x) for x in values}) != len(values):
            problems.append(f"invalid {field} = {values!r}: a value repeats")
    if sweep.print_axes and isinstance(sweep.counts, DerivedCount):
        problems.append(f"invalid {base}.print = {sweep.print_axes!r}: not with derived counts")
    return problems


def _online_problems(base: str, sweep: Sweep) -> list[str]:
    """What is wrong with a sweep's online axes, each naming its field."""
    from beadpath.study.online import ONLINE_OPTIONS, check_online_option

    problems = []
    for name, values in sweep.online.items():
        field = f"{base}.online.{name}"
        if name not in ONLINE_OPTIONS:
            problems.append(
                f"invalid {field} = {values!r}: not an online option; options: {', '.join(ONLINE_OPTIONS)}"
            )
            continue
        if not values:
            problems.append(f"invalid {field} = []: give at least one value")
        for i, x in enumerate(values):
            try:
                check_online_option(name, x, f"{field}[{i}]")
            except InvalidInputError as exc:
                problems.append(str(exc))
        if len({repr(x) for x in values}) != len(values):
            problems.append(f"invalid {field} = {values!r}: a value repeats")
    if sweep.online:
        if sweep.print_axes or sweep.floor_plans is not None:
            problems.append(
                f"invalid {base}.online = {sweep.online!r}: not with print options or floor plans"
            )
        if isinstance(sweep.counts, DerivedCount):
            problems.append(f"invalid {base}.online = {sweep.online!r}: not with derived counts")
    return problems


def resolve_planners(sweep: Sweep, registry: dict[str, Any]) -> list[PlannerEntry]:
    """The sweep's planners as entries, with the sweep-level ``params``/``grid`` merged into
    each planner that has them (the entry's own values win). ``all`` = the registry order."""
    if sweep.planners == "all":
        raw: list[PlannerEntry] = [PlannerEntry(name=n) for n in registry]
    else:
        raw = [PlannerEntry(name=e) if isinstance(e, str) else e for e in sweep.planners]
        raw = [e for e in raw if not (e.optional and e.name not in registry)]
    out = []
    for e in raw:
        names = {p.name for p in registry[e.name].params} if e.name in registry else set()
        params = {k: v for k, v in sweep.params.items() if k in names} | e.params
        grid = {k: v for k, v in sweep.grid.items() if k in names} | e.grid
        out.append(PlannerEntry(name=e.name, params=params, grid=grid))
    return out


def parse_config(data: Any, source: str | None = None) -> StudyConfig:
    """Validate a plain mapping (as read from YAML) into a :class:`StudyConfig`; also checks
    planner names and parameters against the registry. Raises :class:`StudyConfigError`."""
    head = f"{source}: " if source else ""
    if not isinstance(data, dict):
        name = type(data).__name__
        raise StudyConfigError(
            f"{head}invalid study = {name}: a study must be a mapping", field="study", value=name
        )
    try:
        cfg = StudyConfig.model_validate(data)
    except ValidationError as exc:
        raise _errors(exc, source) from None
    problems = _check_registry(cfg)
    if problems:
        raise StudyConfigError(head + "; ".join(problems), field=_field_of(problems[0]))
    _check_size(cfg, head)
    return cfg


def _check_size(cfg: StudyConfig, head: str) -> None:
    """Refuse a study of more than :data:`MAX_TRIALS` trials before it is expanded."""
    trials = estimate_trials(cfg)
    if trials > MAX_TRIALS:
        reason = f"the study would expand to about {trials:,} trials, over the limit of {MAX_TRIALS:,}"
        reason += "; lower seeds"
        raise ResourceLimitError(
            f"{head}invalid seeds = {cfg.seeds}: {reason}", field="seeds", value=str(cfg.seeds), reason=reason
        )


def _field_of(problem: str) -> str | None:
    """The field of a message ``invalid FIELD = VALUE: REASON``."""
    return problem.removeprefix("invalid ").split(" = ", 1)[0] if problem.startswith("invalid ") else None


def estimate_trials(cfg: StudyConfig) -> int:
    """An upper bound of the trials ``cfg`` expands to, without expanding it: per sweep,
    scene families x seeds x repetitions x (per planner, the product of its grid)."""
    from beadpath.api import planners

    reg = {p.name: p for p in planners()}
    total = 0
    for s in cfg.sweeps:
        if s.cases is not None:
            families = len(s.cases)
        elif s.scenes is not None:
            families = len(s.scenes)
        elif s.floor_plans is not None:
            families = len(s.floor_plans.walls) * len(s.floor_plans.obstacles)
        else:
            counts = len(s.counts) if isinstance(s.counts, list) else 1
            families = len(s.structures) * len(s.arrangements) * counts
        per_planner = 0
        for e in resolve_planners(s, reg):
            combos = 1
            for values in e.grid.values():
                combos *= len(values)
            per_planner += combos
        for values in [*s.print_axes.values(), *s.online.values()]:
            per_planner *= len(values)
        n_seeds = len(s.scene_seeds) if s.scene_seeds is not None else (s.seeds or cfg.seeds)
        total += families * n_seeds * s.repetitions * per_planner
    return total


def load_config(path: str | Path) -> StudyConfig:
    """Read and validate a study YAML file (read under the limits of :mod:`beadpath.io.text`)."""
    p = Path(path)
    data = load_yaml(p, "study", StudyConfigError)

    def here(f: Any) -> Any:
        return str((p.parent / f).resolve()) if isinstance(f, str) else f

    if isinstance(data, dict):
        if isinstance(data.get("scenes"), list):
            data["scenes"] = [here(f) for f in data["scenes"]]
        for sweep in data.get("sweeps") if isinstance(data.get("sweeps"), list) else []:
            if not isinstance(sweep, dict):
                continue
            if isinstance(sweep.get("scenes"), list):
                sweep["scenes"] = [here(f) for f in sweep["scenes"]]
            if "scene" in sweep:
                sweep["scene"] = here(sweep["scene"])
    return parse_config(data, source=str(p))


def paper_config_path() -> Path:
    """The shipped config of the paper's study (``beadpath/study/paper.yaml``)."""
    return Path(__file__).with_name("paper.yaml")


def online_config_path() -> Path:
    """The shipped study of online printing (``beadpath/study/online.yaml``)."""
    return Path(__file__).with_name("online.yaml")


def print_config_path() -> Path:
    """The shipped study of the print options on floor plans (``beadpath/study/print.yaml``)."""
    return Path(__file__).with_name("print.yaml")
