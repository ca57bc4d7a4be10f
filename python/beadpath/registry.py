"""The core's registry as the Python API gives it: the planners with their capabilities
and parameters, the structure-level options of a plan and the metric names.

Imported on first use (``beadpath.planners``, ``beadpath.api.PlannerInfo``, ...), so that
a plan's start-up does not build these classes.
"""

from __future__ import annotations

from dataclasses import dataclass

from beadpath import _core

__all__ = ["OptionInfo", "ParamInfo", "PlannerInfo", "metric_names", "option_specs", "planners"]


@dataclass(frozen=True)
class ParamInfo:
    """One planner parameter: name, default, inclusive range, whole-number flag, doc (unit)."""

    name: str
    default: float
    min: float
    max: float
    integer: bool
    doc: str


@dataclass(frozen=True)
class PlannerInfo:
    """A registered planner with its capabilities and parameters."""

    name: str
    summary: str
    complete: bool
    optimal: bool
    any_angle: bool
    randomized: bool
    params: list[ParamInfo]
    asymptotically_optimal: bool = False


def planners() -> list[PlannerInfo]:
    """Every registered planner, in the registry's order."""
    return [
        PlannerInfo(
            name=d["name"],
            summary=d["summary"],
            complete=bool(d["complete"]),
            optimal=bool(d["optimal"]),
            any_angle=bool(d["any_angle"]),
            randomized=bool(d["randomized"]),
            params=[ParamInfo(**p) for p in d["params"]],
            asymptotically_optimal=bool(d.get("asymptotically_optimal", False)),
        )
        for d in _core.planners()
    ]


@dataclass(frozen=True)
class OptionInfo:
    """A structure-level option of :func:`plan` (``resolution``, ``turn_tolerance``,
    ``fillet_radius``, ``time_limit``): its default rule in words (``the bead width``),
    the smallest value (excluded when ``min_exclusive``) and its doc (unit)."""

    name: str
    default: str
    min: float
    min_exclusive: bool
    doc: str


def option_specs() -> list[OptionInfo]:
    """The structure-level options of :func:`plan`, as the core states and applies them."""
    return [OptionInfo(**d) for d in _core.option_specs()]


def metric_names() -> tuple[str, ...]:
    """The metric names (DESIGN section 3) in the order of every metrics dict."""
    return tuple(_core.metric_names())
