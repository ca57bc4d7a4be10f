"""``bp.plan`` reads the binding's tuple form (``_core.plan_structure_rows``) fed with the
scene's own lists: the result must equal, field for field and bit for bit, the one built
the straightforward way from the dict form fed with arrays."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import beadpath as bp
import numpy as np
import pytest
from beadpath import _core
from beadpath.api import Elements, LegResult, PlanResult

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _args(scene: bp.Scene, lists: bool) -> tuple[Any, ...]:
    return (
        scene.workspace.width,
        scene.workspace.height,
        scene.effective_clearance,
        scene.obstacles.circles if lists else scene.circles_array(),
        scene.obstacles.polygons if lists else scene.polygons_arrays(),
        scene.structure.vertices if lists else scene.vertices_array(),
        scene.structure.closed,
    )


def _reference(scene: bp.Scene, planner: str, params: dict[str, float], smooth: str) -> PlanResult:
    """``bp.plan`` as first written: arrays in, the dict form out, each field converted."""
    radius = scene.bead_width / 2
    raw = _core.plan_structure(
        *_args(scene, lists=False), planner, params, 3, scene.bead_width, 1e-6, None, smooth, radius
    )
    legs = [
        LegResult(
            index=i,
            start=leg["start"],
            goal=leg["goal"],
            status=leg["status"],
            reason=leg["reason"],
            points=leg["points"],
            elements=Elements(leg["elements"]),
            metrics=leg["metrics"],
            stats=leg["stats"],
            runtime_s=leg["runtime_s"],
            smooth_s=leg["smooth_s"],
            cause=leg["cause"],
        )
        for i, leg in enumerate(raw["legs"])
    ]
    return PlanResult(
        status=raw["status"],
        planner=raw["planner"],
        params=dict(raw["params"]),
        seed=3,
        resolution=scene.bead_width,
        legs=legs,
        metrics=dict(raw["metrics"] or {}),
        setup_s=float(raw["setup_s"]),
        scene=scene,
        smooth=str(raw["smooth"]),
        fillet_radius=radius if raw["smooth"] in ("fillet", "both") else None,
    )


def _bits(x: Any) -> Any:
    """Floats as their hex form (so -0.0, NaN and the last ulp all count), recursively."""
    if isinstance(x, float):
        return x.hex()
    if isinstance(x, dict):
        return [(k, _bits(v)) for k, v in x.items()]  # key order counts too
    if isinstance(x, (list, tuple)):
        return (type(x).__name__, [_bits(v) for v in x])
    if isinstance(x, np.ndarray):
        return (x.dtype.str, x.shape, x.flags["C_CONTIGUOUS"], x.tobytes())
    return x


def _fields(r: PlanResult) -> Any:
    top = [r.status, r.planner, r.params, r.seed, r.resolution, r.metrics, r.smooth, r.fillet_radius]
    legs = [
        [
            leg.index,
            leg.start,
            leg.goal,
            leg.status,
            leg.reason,
            leg.cause,
            leg.points,
            list(leg.elements),
            leg.metrics,
            leg.stats,
            type(leg.runtime_s),
            type(leg.smooth_s),
        ]
        for leg in r.legs
    ]
    return _bits([top, legs, type(r.runtime_s), type(r.setup_s)])


CASES = [
    (bp.Scene.paper("closed", "random", 64, 3), "astar", {"grid_size": 12.0}, "none"),
    (bp.Scene.paper("open", "periodic", 128), "astar", {"grid_size": 12.0}, "both"),
    (bp.Scene.paper("closed", "random", 100, 1), "astar", {"grid_size": 12.0}, "none"),  # blocked legs
    (bp.Scene.paper("open", "random", 64, 2), "tangent", {}, "none"),  # arcs
    (bp.Scene.load(EXAMPLES / "site-columns-and-walls.yaml"), "astar", {"grid_size": 10.0}, "fillet"),
    (bp.Scene.load(EXAMPLES / "site-columns-and-walls.yaml"), "rrt", {}, "none"),
]


@pytest.mark.parametrize("case", range(len(CASES)))
def test_plan_equals_the_straightforward_construction(case: int) -> None:
    scene, planner, params, smooth = CASES[case]
    got = bp.plan(scene, planner, seed=3, smooth=smooth, **params)
    want = _reference(scene, planner, params, smooth)
    assert _fields(got) == _fields(want)
    assert got.to_dict()["legs"][0]["elements"] == want.to_dict()["legs"][0]["elements"]


def test_rows_and_dict_forms_agree_with_lists_or_arrays() -> None:
    scene = bp.Scene.load(EXAMPLES / "site-columns-and-walls.yaml")
    rest = ("astar", {"grid_size": 10.0}, 0, 20.0, 1e-6, None, "none", 10.0)
    rows_lists = _core.plan_structure_rows(*_args(scene, lists=True), *rest)
    rows_arrays = _core.plan_structure_rows(*_args(scene, lists=False), *rest)
    d = _core.plan_structure(*_args(scene, lists=True), *rest)
    for rows in (rows_lists, rows_arrays):
        status, planner, params, _, smooth, metrics, legs = rows
        assert (status, planner, params, smooth, metrics) == (
            d["status"],
            d["planner"],
            d["params"],
            "none",
            d["metrics"],
        )
        assert len(legs) == len(d["legs"])
        for leg, dl in zip(legs, d["legs"], strict=True):
            start, goal, st, reason, points, packed, m, stats, _, _, cause = leg
            assert (start, goal, st, reason, m, stats, cause) == (
                dl["start"], dl["goal"], dl["status"], dl["reason"], dl["metrics"], dl["stats"], dl["cause"],
            )  # fmt: skip
            assert points.tobytes() == dl["points"].tobytes() and points.shape == dl["points"].shape
            assert packed.tobytes() == dl["elements"].tobytes() and packed.shape == dl["elements"].shape


def test_vertices_and_polygons_as_lists_are_checked() -> None:
    scene = bp.Scene.paper("open", "random", 16, 0)
    w, h, c, circles, polygons, vertices, closed = _args(scene, lists=True)
    rest = ("astar", {"grid_size": 12.0})
    # a vertex mutated into a list still reads; a malformed one names its index
    good = [list(vertices[0]), *vertices[1:]]
    a = _core.plan_structure_rows(w, h, c, circles, polygons, good, closed, *rest)
    b = _core.plan_structure_rows(w, h, c, circles, polygons, vertices, closed, *rest)
    assert a[5] == b[5]
    with pytest.raises(bp.errors.InvalidInputError, match=r"structure\.vertices\[1\]"):
        _core.plan_structure_rows(w, h, c, circles, polygons, [vertices[0], (1.0, "y")], closed, *rest)
    with pytest.raises(bp.errors.InvalidInputError, match=r"structure\.vertices"):
        _core.plan_structure_rows(w, h, c, circles, polygons, "nope", closed, *rest)
    with pytest.raises(bp.errors.InvalidInputError, match=r"obstacles\.polygons\[0\]\[2\]"):
        _core.plan_structure_rows(w, h, c, circles, [[(1.0, 1.0), (2.0, 1.0), None]], vertices, closed, *rest)
    with pytest.raises(bp.errors.InvalidInputError, match=r"obstacles\.polygons"):
        _core.plan_structure_rows(w, h, c, circles, 5, vertices, closed, *rest)
    # the environment takes polygons as lists or arrays, or none
    square = [(100.0, 100.0), (200.0, 100.0), (200.0, 200.0), (100.0, 200.0)]
    for polys in ([square], [np.asarray(square)], (square,)):
        env = _core.Environment(800.0, 800.0, 5.0, [], polys)
        assert len(env) == 1 and not env.point_clear(150.0, 150.0) and env.point_clear(50.0, 50.0)
    assert len(_core.Environment(800.0, 800.0, 5.0, [])) == 0
