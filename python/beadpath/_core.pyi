"""Type stubs of the Rust extension ``beadpath._core`` (thin binding of beadpath-core).

Errors are the classes of :mod:`beadpath.errors`, built by the binding from the core's.
"""

from typing import Any, final

import numpy as np
import numpy.typing as npt
from typing_extensions import Self

__all__ = [
    "Environment",
    "GridMap",
    "Site",
    "__version__",
    "_panic_for_test",
    "build_print_moves",
    "check_scene",
    "first_within",
    "gcode_lines",
    "grid_path",
    "krl_motions",
    "metric_names",
    "motion_profile",
    "option_specs",
    "plan",
    "plan_print",
    "planners",
    "program_timing",
    "pump_split",
    "rapid_targets",
    "resolve_params",
    "tangent_headings",
]

__version__: str

def planners() -> list[dict[str, Any]]: ...
def option_specs() -> list[dict[str, Any]]: ...
def metric_names() -> list[str]: ...
def resolve_params(planner: str, params: dict[str, float]) -> dict[str, float]: ...

# (status, planner, params, setup_s, smooth, resolution, fillet_radius, metrics, legs,
# toolpath_points, toolpath_elements), each leg (start, goal, status, reason, points,
# packed elements, metrics, stats, runtime_s, smooth_s, cause). Points and packed
# elements are memoryviews of f64 rows (format "d", shape (k, 2) and (n, 6); without rows
# one-dimensional and empty), so that a plan imports no numpy: numpy.asarray makes the
# arrays (beadpath.toolpath.PointRows).
def plan(
    width: float,
    height: float,
    clearance: float,
    bead_width: float,
    circles: npt.NDArray[np.float64] | list[tuple[float, float, float]],
    polygons: list[npt.NDArray[np.float64] | list[tuple[float, float]]],
    vertices: npt.NDArray[np.float64] | list[tuple[float, float]],
    closed: bool,
    planner: str,
    params: dict[str, float],
    seed: int = 0,
    resolution: float | None = None,
    turn_tolerance: float | None = None,
    time_limit: float | None = None,
    smooth: str = "none",
    fillet_radius: float | None = None,
    check_overlap: bool = True,
    avoid_beads: bool = False,
    site: tuple[list[Any], list[Any], list[Any]] | None = None,
) -> tuple[
    str,
    str,
    dict[str, float],
    float,
    str,
    float,
    float | None,
    dict[str, float],
    list[tuple[Any, ...]],
    memoryview,
    memoryview,
]: ...
def plan_print(
    width: float,
    height: float,
    envs: list[tuple[Any, Any, tuple[list[Any], list[Any], list[Any]] | None]],
    travel_groups: list[int],
    structures: list[tuple[Any, bool, float, float, int, int, list[int]]],
    planner: str,
    params: dict[str, float],
    bead_width: float,
    seed: int = 0,
    resolution: float | None = None,
    turn_tolerance: float | None = None,
    time_limit: float | None = None,
    smooth: str = "none",
    fillet_radius: float | None = None,
    given_order: bool = False,
    join: bool = False,
    seam: str | int | None = None,
    lift: str = "when_needed",
    travel_clearance: float = 0.0,
    max_layer_shift: float | None = None,
) -> dict[str, Any]: ...
def check_scene(
    width: float,
    height: float,
    vertices: npt.NDArray[np.float64] | list[tuple[float, float]],
    closed: bool,
) -> None: ...
def grid_path(
    occupancy: npt.NDArray[np.bool_],
    start: tuple[int, int],
    goal: tuple[int, int],
    planner: str,
) -> dict[str, Any]: ...
def first_within(
    elements: npt.NDArray[np.float64],
    circles: npt.NDArray[np.float64] | list[tuple[float, float, float]],
    polygons: list[npt.NDArray[np.float64] | list[tuple[float, float]]],
    range: float,
) -> list[float | None]: ...
def motion_profile(
    points: npt.NDArray[np.float64] | list[tuple[float, float]],
    v_max: float,
    a_max: float,
    junction_deviation: float,
    radius: list[float] | None = None,
    v_axis: tuple[float, float] = ...,
    a_axis: tuple[float, float] = ...,
) -> tuple[npt.NDArray[np.float64], float]: ...
def program_timing(
    moves: npt.NDArray[np.float64],
    print_speed: float,
    travel_speed: float,
    a_max: float,
    junction_deviation: float,
    tolerance: float,
    v_axis: tuple[float, float] = ...,
    a_axis: tuple[float, float] = ...,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], list[tuple[int, float]]]: ...
def gcode_lines(
    moves: npt.NDArray[np.float64],
    xy_decimals: int,
    e_decimals: int,
    relative: bool,
    print_feed: float,
    travel_feed: float,
    axis: str,
    bead_area: float,
    feed_area: float,
    areas: dict[int, float],
    layer_z: dict[int, float],
    events: list[tuple[int, int, float, str]],
    headings: list[float] = ...,
    speeds: list[float] = ...,
) -> str: ...
def _panic_for_test() -> None: ...

@final
class Environment:
    def __new__(
        cls,
        width: float,
        height: float,
        clearance: float,
        circles: npt.NDArray[np.float64] | list[tuple[float, float, float]],
        polygons: list[npt.NDArray[np.float64]] | None = None,
        site: tuple[list[Any], list[Any], list[Any]] | None = None,
    ) -> Self: ...
    def point_clear(self, x: float, y: float) -> bool: ...
    def segment_clear(self, x0: float, y0: float, x1: float, y1: float) -> bool: ...
    def arc_clear(self, cx: float, cy: float, r: float, start_angle: float, sweep: float) -> bool: ...
    def point_distance(self, x: float, y: float) -> float: ...
    def segment_distance(self, x0: float, y0: float, x1: float, y1: float) -> float: ...
    def arc_distance(self, cx: float, cy: float, r: float, start_angle: float, sweep: float) -> float: ...
    def __len__(self) -> int: ...
    def counts(self) -> tuple[int, int, int]: ...

@final
class GridMap:
    def __new__(cls, occupancy: npt.NDArray[np.bool_], landmarks: int = 0) -> Self: ...
    @property
    def shape(self) -> tuple[int, int]: ...
    def path(self, start: tuple[int, int], goal: tuple[int, int], planner: str) -> dict[str, Any]: ...

@final
class Site:
    def __new__(
        cls,
        width: float,
        height: float,
        clearance: float,
        circles: npt.NDArray[np.float64] | list[tuple[float, float, float]],
        polygons: list[npt.NDArray[np.float64] | list[tuple[float, float]]],
        repair: bool = False,
    ) -> Self: ...
    def add_circle(self, x: float, y: float, radius: float) -> int: ...
    def add_polygon(self, points: npt.NDArray[np.float64] | list[tuple[float, float]]) -> int: ...
    def remove(self, id: int) -> None: ...
    def ids(self) -> list[int]: ...
    @property
    def revision(self) -> int: ...
    def __len__(self) -> int: ...
    def plan(
        self,
        vertices: npt.NDArray[np.float64] | list[tuple[float, float]],
        closed: bool,
        planner: str,
        params: dict[str, float],
        bead_width: float,
        seed: int = 0,
        resolution: float | None = None,
        turn_tolerance: float | None = None,
        time_limit: float | None = None,
        smooth: str = "none",
        fillet_radius: float | None = None,
        check_overlap: bool = True,
        avoid_beads: bool = False,
        printed: list[tuple[npt.NDArray[np.float64], tuple[float, float], tuple[float, float]]] | None = None,
        continues: bool = False,
    ) -> tuple[Any, ...]: ...
    def first_unclear(self, elements: npt.NDArray[np.float64]) -> int | None: ...
    def prepare(self, planner: str, params: dict[str, float] = ..., seed: int = 0) -> float: ...
    def prepare_graph(
        self, planner: str, params: dict[str, float] = ..., seed: int = 0, max_bytes: float | None = None
    ) -> dict[str, float]: ...
    def query(
        self,
        start: tuple[float, float],
        goal: tuple[float, float],
        planner: str,
        params: dict[str, float] = ...,
        seed: int = 0,
    ) -> tuple[str, str, npt.NDArray[np.float64], float]: ...
    def report(
        self,
        legs: list[tuple[npt.NDArray[np.float64], tuple[float, float], tuple[float, float]]],
        resolution: float,
        turn_tolerance: float = 1e-6,
    ) -> tuple[list[tuple[npt.NDArray[np.float64], dict[str, float]]], dict[str, float]]: ...

# A program's moves from building steps ((n, 10): code, then its numbers) and the legs'
# elements ((m, 10): is_arc, ax, ay, bx, by, cx, cy, r, start, sweep); returns the (k, 19)
# move table, the printed length and None or the first gap (check, x, y, nozzle x, y, z).
def build_print_moves(
    steps: npt.NDArray[np.float64],
    elements: npt.NDArray[np.float64],
    tolerance: float,
    keep_arcs: bool,
) -> tuple[npt.NDArray[np.float64], float, tuple[int, float, float, float, float, float] | None]: ...

# The move table split for the pump's lead and lag (mm): (table, [(before move, on, mm
# ahead)], beads with less travel before them than the lead).
def pump_split(
    moves: npt.NDArray[np.float64], lead: float, lag: float
) -> tuple[npt.NDArray[np.float64], list[tuple[int, bool, float]], int]: ...

# The nozzle's heading (deg, unwound) at each move's end and the turns in place
# (before move, heading), with offset deg added and a turn where a bead's start turns
# it more than max_step deg.
def tangent_headings(
    moves: npt.NDArray[np.float64], offset: float, max_step: float
) -> tuple[list[float], list[tuple[int, float]]]: ...

# Each move's RAPID robtargets, one a line of the text, and how many each move has: its
# end, or with movec an arc's pieces of at most 90 deg as via, end, ...; none for a lift
# from an unknown position.
def krl_motions(
    moves: npt.NDArray[np.float64],
    decimals: int,
    a: float,
    a_text: str,
    bc_text: str,
    headings: list[float],
    circ: bool,
) -> tuple[str, list[int]]: ...
def rapid_targets(
    moves: npt.NDArray[np.float64],
    decimals: int,
    quaternion: tuple[float, float, float, float],
    headings: list[float],
    movec: bool,
) -> tuple[str, list[int]]: ...
