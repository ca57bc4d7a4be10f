"""beadpath: obstacle-avoiding toolpaths for robotic additive manufacturing.

>>> import beadpath as bp
>>> scene = bp.Scene.paper(structure="closed", arrangement="periodic", count=9)
>>> result = bp.plan(scene, planner="astar", grid_size=12)
>>> result.status
'exact'

The planners, geometry and metrics live in the Rust core (:mod:`beadpath._core`); this
package holds the scene model, the API, plotting and the CLI.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from beadpath import online
    from beadpath._core import Environment, __version__
    from beadpath.api import (
        GridMap,
        GridPathResult,
        LegResult,
        ParamInfo,
        PlannerInfo,
        PlanResult,
        Toolpath,
        grid_path,
        plan,
        plan_print,
        planners,
    )
    from beadpath.errors import (
        BeadpathError,
        InternalError,
        InvalidInputError,
        ResourceLimitError,
        SceneError,
        UnknownPlannerError,
    )
    from beadpath.online import simulate
    from beadpath.print_result import PrintResult
    from beadpath.scene import Obstacles, Scene, Structure, Workspace
    from beadpath.site import Site

#: Where each public name lives: imported on first use (PEP 562), so ``import beadpath``
#: and the command line start without numpy, pydantic or matplotlib.
_LAZY: dict[str, str] = {
    **dict.fromkeys(("Environment", "__version__"), "beadpath._core"),
    **dict.fromkeys(
        (
            "GridMap",
            "GridPathResult",
            "LegResult",
            "ParamInfo",
            "PlannerInfo",
            "PlanResult",
            "Toolpath",
            "grid_path",
            "plan",
            "plan_print",
            "planners",
        ),
        "beadpath.api",
    ),
    **dict.fromkeys(
        (
            "BeadpathError",
            "InternalError",
            "InvalidInputError",
            "ResourceLimitError",
            "SceneError",
            "UnknownPlannerError",
        ),
        "beadpath.errors",
    ),
    "PrintResult": "beadpath.print_result",
    **dict.fromkeys(("Obstacles", "Scene", "Structure", "Workspace"), "beadpath.scene"),
    "Site": "beadpath.site",
    "simulate": "beadpath.online",  # bp.online (a submodule, imported on use) holds the rest
}


def __getattr__(name: str) -> object:
    """A public name, imported from its module on first use (then cached here); a
    submodule (``bp.scene``, ``bp.export``) is imported as ``import beadpath.NAME`` would."""
    import importlib

    module = _LAZY.get(name)
    if module is None:
        if name.startswith("__"):
            raise AttributeError(f"module 'beadpath' has no attribute {name!r}")
        try:
            return importlib.import_module(f"beadpath.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"beadpath.{name}":
                raise
            raise AttributeError(f"module 'beadpath' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The module's names with the lazy public ones (``online``, a submodule, included)."""
    return sorted(set(globals()) | set(_LAZY) | set(__all__))


__all__ = [
    "BeadpathError",
    "Environment",
    "GridMap",
    "GridPathResult",
    "InternalError",
    "InvalidInputError",
    "LegResult",
    "Obstacles",
    "ParamInfo",
    "PlanResult",
    "PlannerInfo",
    "PrintResult",
    "ResourceLimitError",
    "Scene",
    "SceneError",
    "Site",
    "Structure",
    "Toolpath",
    "UnknownPlannerError",
    "Workspace",
    "__version__",
    "grid_path",
    "online",
    "plan",
    "plan_print",
    "planners",
    "simulate",
]
