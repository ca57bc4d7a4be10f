"""beadpath: obstacle-avoiding toolpaths for robotic additive manufacturing.

>>> import beadpath as bp
>>> scene = bp.Scene.paper(structure="closed", arrangement="periodic", count=9)
>>> result = bp.plan(scene, planner="astar", grid_size=12)
>>> result.status
'exact'

The planners, geometry and metrics live in the Rust core (:mod:`beadpath._core`); this
package holds the scene model, the API, plotting and the CLI.
"""

from beadpath import online  # bp.online: online printing (issue 17); bp.simulate its one call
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
