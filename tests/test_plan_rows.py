"""``bp.plan`` reads the binding's one entry point (``_core.plan``) fed with the scene's own
lists: the result must equal, field for field and bit for bit, the one built the
straightforward way from the same call fed with arrays; the core's concatenated toolpath
equals the legs joined as a result read back from a file joins them."""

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
        scene.bead_width,
        scene.obstacles.circles if lists else scene.circles_array(),
        scene.obstacles.polygons if lists else scene.polygons_arrays(),
        scene.structure.vertices if lists else scene.vertices_array(),
        scene.structure.closed,
    )


def _reference(scene: bp.Scene, planner: str, params: dict[str, float], smooth: str) -> PlanResult:
    """``bp.plan`` written out: arrays in, every field of the answer converted by name."""
    raw = _core.plan(*_args(scene, lists=False), planner, params, 3, None, 1e-6, None, smooth, None)
    status, name, params_out, setup_s, smooth_out, resolution, radius, metrics, raw_legs, _, _ = raw
    legs = [
        LegResult(
            index=i,
            start=leg[0],
            goal=leg[1],
            status=leg[2],
            reason=leg[3],
            points=leg[4],
            elements=Elements(leg[5]),
            metrics=leg[6],
            stats=leg[7],
            runtime_s=leg[8],
            smooth_s=leg[9],
            cause=leg[10],
        )
        for i, leg in enumerate(raw_legs)
    ]
    return PlanResult(
        status=status,
        planner=name,
        params=dict(params_out),
        seed=3,
        resolution=float(resolution),
        legs=legs,
        metrics=dict(metrics),
        setup_s=float(setup_s),
        scene=scene,
        smooth=str(smooth_out),
        fillet_radius=radius,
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
    if isinstance(x, memoryview):  # the binding's rows: compared as the array they make
        return _bits(np.asarray(x).reshape(-1, *x.shape[1:]))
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
    # the core's toolpath is the legs joined (as a result read from a file is: `want`)
    assert _bits(got.toolpath.points) == _bits(want.toolpath.points)
    assert got.toolpath.elements == want.toolpath.elements
    assert type(got.toolpath.elements) is list


def test_the_core_options_are_the_python_defaults() -> None:
    scene = bp.Scene.paper("open", "random", 16, 0).model_copy(update={"bead_width": 30.0})
    r = bp.plan(scene, "astar", smooth="fillet", grid_size=12.0)
    assert (r.resolution, r.fillet_radius) == (30.0, 15.0)
    assert bp.plan(scene, "astar", grid_size=12.0).fillet_radius is None
    specs = {o.name: o for o in bp.api.option_specs()}
    assert list(specs) == ["resolution", "turn_tolerance", "fillet_radius", "time_limit"]
    assert specs["resolution"].default == "the bead width"
    assert specs["fillet_radius"].default == "half the bead width"
    assert specs["time_limit"].default == "none" and specs["time_limit"].min_exclusive
    assert bp.api.metric_names() == tuple(r.metrics)


def test_lists_and_arrays_agree() -> None:
    scene = bp.Scene.load(EXAMPLES / "site-columns-and-walls.yaml")
    rest = ("astar", {"grid_size": 10.0}, 0, 20.0, 1e-6, None, "none", 10.0)
    a = _core.plan(*_args(scene, lists=True), *rest)
    b = _core.plan(*_args(scene, lists=False), *rest)
    drop_times = [0, 1, 2, 4, 5, 6, 7, 9, 10]
    assert _bits([a[i] for i in drop_times]) == _bits([b[i] for i in drop_times])
    for la, lb in zip(a[8], b[8], strict=True):
        assert _bits(la[:8] + la[10:]) == _bits(lb[:8] + lb[10:])


def test_vertices_and_polygons_as_lists_are_checked() -> None:
    scene = bp.Scene.paper("open", "random", 16, 0)
    w, h, c, bw, circles, polygons, vertices, closed = _args(scene, lists=True)
    rest = ("astar", {"grid_size": 12.0})
    # a vertex mutated into a list still reads; a malformed one names its index
    good = [list(vertices[0]), *vertices[1:]]
    a = _core.plan(w, h, c, bw, circles, polygons, good, closed, *rest)
    b = _core.plan(w, h, c, bw, circles, polygons, vertices, closed, *rest)
    assert a[7] == b[7]
    with pytest.raises(bp.errors.InvalidInputError, match=r"structure\.vertices\[1\]") as e:
        _core.plan(w, h, c, bw, circles, polygons, [vertices[0], (1.0, "y")], closed, *rest)
    assert (e.value.field, e.value.value) == ("structure.vertices[1]", "(1.0, 'y')")
    with pytest.raises(bp.errors.InvalidInputError, match=r"structure\.vertices"):
        _core.plan(w, h, c, bw, circles, polygons, "nope", closed, *rest)
    with pytest.raises(bp.errors.InvalidInputError, match=r"obstacles\.polygons\[0\]\[2\]"):
        _core.plan(w, h, c, bw, circles, [[(1.0, 1.0), (2.0, 1.0), None]], vertices, closed, *rest)
    with pytest.raises(bp.errors.InvalidInputError, match=r"obstacles\.polygons"):
        _core.plan(w, h, c, bw, circles, 5, vertices, closed, *rest)
    # the environment takes polygons as lists or arrays, or none
    square = [(100.0, 100.0), (200.0, 100.0), (200.0, 200.0), (100.0, 200.0)]
    for polys in ([square], [np.asarray(square)], (square,)):
        env = _core.Environment(800.0, 800.0, 5.0, [], polys)
        assert len(env) == 1 and not env.point_clear(150.0, 150.0) and env.point_clear(50.0, 50.0)
    assert len(_core.Environment(800.0, 800.0, 5.0, [])) == 0
