"""The Python API: results, files written, reading a toolpath back, bad input, panics."""

from __future__ import annotations

import csv
import json
import math

import beadpath as bp
import numpy as np
import pytest
from beadpath import errors

LEG_KEYS = {
    "index",
    "start",
    "goal",
    "status",
    "reason",
    "cause",
    "points",
    "elements",
    "metrics",
    "stats",
    "runtime_s",
    "smooth_s",
}
TOP_KEYS = {
    "format", "beadpath_version", "status", "planner", "params", "seed", "resolution", "scene", "metrics",
    "setup_s", "legs", "smooth",
}  # fmt: skip
METRIC_KEYS = {
    "roughness", "roughness_paper", "turns", "offset", "rmse", "deviation", "length", "total_turning",
    "sharpest_corner", "min_radius", "min_clearance", "arc_length",
}  # fmt: skip


@pytest.fixture(scope="module")
def scene():
    return bp.Scene.paper(structure="closed", arrangement="periodic", count=128)


def test_planners_registry():
    infos = bp.planners()
    names = [p.name for p in infos]
    assert len(names) == len(set(names)) and {"dijkstra", "astar", "rrt", "prm"} <= set(names)
    for p in infos:
        assert p.summary
        for prm in p.params:
            assert prm.min <= prm.default <= prm.max and prm.doc


def test_plan_result_shape(scene):
    r = bp.plan(scene, "astar", grid_size=12)
    assert r.status == "exact" and r.exact
    assert r.params == {"grid_size": 12.0, "node_offset_x": 0.5, "node_offset_y": 0.5, "landmarks": 0.0}
    assert set(r.metrics) == METRIC_KEYS
    assert r.runtime_s == pytest.approx(r.setup_s + sum(leg.runtime_s for leg in r.legs))
    tp = r.toolpath
    assert tp.points.shape[1] == 2
    assert tuple(tp.points[0]) == tuple(scene.structure.vertices[0])
    assert tuple(tp.points[-1]) == tuple(scene.structure.vertices[0])  # closed: back to the start
    assert len(tp.points) == sum(len(leg.points) for leg in r.legs) - (len(r.legs) - 1)
    assert len(tp.elements) == sum(len(leg.elements) for leg in r.legs)
    legs = [leg.metrics for leg in r.legs]
    assert r.metrics["length"] == pytest.approx(sum(m["length"] for m in legs), rel=1e-12)
    assert r.metrics["rmse"] == pytest.approx(np.mean([m["rmse"] for m in legs]), rel=1e-12)
    assert r.metrics["sharpest_corner"] == max(m["sharpest_corner"] for m in legs)
    assert r.metrics["min_clearance"] == min(m["min_clearance"] for m in legs)


def test_resolution_and_turn_tolerance_reach_the_core(scene):
    a = bp.plan(scene, "prm", seed=2)
    b = bp.plan(scene, "prm", seed=2, turn_tolerance=180.0)
    assert b.metrics["turns"] == 0 and a.metrics["turns"] > 0
    assert b.resolution == scene.bead_width
    assert bp.plan(scene, "astar", resolution=5.0).resolution == 5.0


def test_save_and_load(tmp_path, scene):
    r = bp.plan(scene, "rrt", seed=4)
    paths = r.save(tmp_path / "out")
    data = json.loads(paths["toolpath.json"].read_text())
    assert set(data) == TOP_KEYS
    assert data["format"] == "beadpath.toolpath/1" and data["beadpath_version"] == bp.__version__
    assert set(data["metrics"]) == METRIC_KEYS | {"runtime_s"}
    assert data["metrics"]["min_radius"] is None  # infinity is written as null
    assert bp.Scene.from_dict(data["scene"]) == scene
    for leg in data["legs"]:
        assert set(leg) == LEG_KEYS
        for e in leg["elements"]:
            assert e["type"] in ("line", "arc")
            assert set(e) == ({"type", "start", "end"} if e["type"] == "line" else
                              {"type", "center", "radius", "start_angle", "end_angle", "ccw"})  # fmt: skip
    with paths["toolpath.csv"].open() as fh:
        rows = list(csv.DictReader(fh))
    assert rows and set(rows[0]) == {"leg", "index", "x", "y"}
    assert len(rows) == sum(len(leg.points) for leg in r.legs)
    assert float(rows[0]["x"]) == r.legs[0].points[0, 0]
    m = json.loads(paths["metrics.json"].read_text())
    assert len(m["legs"]) == len(r.legs) and "aggregate" in m
    back = bp.PlanResult.load(paths["toolpath.json"])
    assert back.status == r.status and back.seed == 4 and back.scene == scene
    assert back.metrics == r.metrics and math.isinf(back.metrics["min_radius"])
    for b, leg in zip(back.legs, r.legs, strict=True):
        assert np.array_equal(b.points, leg.points) and b.elements == leg.elements
        assert b.status == leg.status and b.metrics == leg.metrics


def test_load_rejects_other_files(tmp_path):
    p = tmp_path / "x.json"
    p.write_text(json.dumps({"format": "something/9"}))
    with pytest.raises(bp.InvalidInputError, match="format"):
        bp.PlanResult.load(p)


def test_no_path_is_a_status_not_an_error():
    blocked = bp.Scene.from_dict(
        {
            "workspace": {"width": 100, "height": 100},
            "structure": {"kind": "open", "vertices": [[10, 10], [90, 90]]},
            "obstacles": {"circles": [[12, 10, 0]]},
        }
    )
    r = bp.plan(blocked, "astar")
    assert r.status == "infeasible" and r.metrics == {} and len(r.toolpath.points) == 0
    assert json.loads(json.dumps(r.to_dict()))["legs"][0]["metrics"] is None


# ----------------------------------------------------------------------------- bad input


def _raises(exc_type, needles, fn, *args, **kwargs):
    with pytest.raises(exc_type) as info:
        fn(*args, **kwargs)
    assert isinstance(info.value, errors.BeadpathError)
    for needle in needles:
        assert needle in str(info.value), (needle, str(info.value))


def test_unknown_planner(scene):
    _raises(bp.UnknownPlannerError, ["nope"], bp.plan, scene, "nope")


def test_negative_grid_size(scene):
    _raises(bp.InvalidInputError, ["grid_size", "-1"], bp.plan, scene, "astar", grid_size=-1)


def test_n_knn_zero(scene):
    _raises(bp.InvalidInputError, ["n_knn", "0"], bp.plan, scene, "prm", n_knn=0)


def test_unknown_parameter_and_non_number(scene):
    _raises(bp.InvalidInputError, ["bogus"], bp.plan, scene, "astar", bogus=1)
    _raises(bp.InvalidInputError, ["grid_size", "'big'"], bp.plan, scene, "astar", grid_size="big")
    _raises(bp.InvalidInputError, ["seed", "-3"], bp.plan, scene, "rrt", seed=-3)


def test_grid_too_large_is_refused(scene):
    _raises(bp.ResourceLimitError, ["grid_size", "0.01"], bp.plan, scene, "astar", grid_size=0.01)


def _unchecked(vertices):
    """A scene that skips pydantic validation, to reach the core's own checks."""
    base = bp.Scene.paper("open", "periodic", 9)
    structure = bp.Structure.model_construct(kind="open", vertices=vertices)
    return bp.Scene.model_construct(**{**dict(base), "structure": structure})


def test_nan_coordinates():
    _raises(bp.SceneError, ["structure.vertices[0][0]", "nan"], bp.Scene.from_dict,
            {"workspace": {"width": 10, "height": 10},
             "structure": {"kind": "open", "vertices": [[float("nan"), 1], [2, 2]]}})  # fmt: skip
    _raises(
        bp.InvalidInputError, ["structure.vertices[0]", "NaN"], bp.plan, _unchecked([(math.nan, 1.0), (5, 5)])
    )


def test_vertex_outside_workspace():
    _raises(bp.SceneError, ["structure.vertices[1]", "(900, 10)", "outside"], bp.Scene.from_dict,
            {"workspace": {"width": 800, "height": 800},
             "structure": {"kind": "open", "vertices": [[1, 1], [900, 10]]}})  # fmt: skip
    _raises(
        bp.InvalidInputError,
        ["structure.vertices[1]", "900"],
        bp.plan,
        _unchecked([(1.0, 1.0), (900.0, 10.0)]),
    )


def test_grid_path_bad_input():
    grid = np.zeros((4, 4), dtype=bool)
    _raises(bp.InvalidInputError, ["occupancy"], bp.grid_path, np.zeros(4, bool), (0, 0), (1, 1))
    _raises(bp.UnknownPlannerError, ["rrt"], bp.grid_path, grid, (0, 0), (1, 1), "rrt")
    _raises(bp.InvalidInputError, ["goal", "9"], bp.grid_path, grid, (0, 0), (9, 1))


def test_panic_becomes_internal_error_and_process_survives():
    with pytest.raises(errors.InternalError):
        bp._core._panic_for_test()
    assert isinstance(errors.InternalError("x"), errors.BeadpathError)
    # The interpreter and the extension still work afterwards.
    assert bp.plan(bp.Scene.paper("open", "periodic", 9), "astar").status == "exact"


def test_error_hierarchy():
    assert issubclass(errors.SceneError, errors.InvalidInputError)
    for cls in (errors.InvalidInputError, errors.UnknownPlannerError, errors.ResourceLimitError):
        assert issubclass(cls, errors.BeadpathError)


def test_core_takes_circles_as_list_or_array():
    """The binding reads a scene's list of circle triples as it is, or an (n, 3) array:
    the same plan either way; a malformed triple is an error naming its index."""
    from beadpath import _core

    scene = bp.Scene.paper("closed", "random", 64, 3)
    args = dict(planner="astar", params={"grid_size": 12.0})

    def run(circles: object) -> tuple:
        return _core.plan(
            scene.workspace.width,
            scene.workspace.height,
            scene.effective_clearance,
            scene.bead_width,
            circles,
            scene.polygons_arrays(),
            scene.vertices_array(),
            scene.structure.closed,
            args["planner"],
            args["params"],
        )

    a, b = run(scene.obstacles.circles), run(scene.circles_array())
    assert a[7] == b[7]  # the metrics
    assert [leg[4].tolist() for leg in a[8]] == [leg[4].tolist() for leg in b[8]]  # the legs' points
    bad = list(scene.obstacles.circles)
    bad[5] = (1.0, "two", 3.0)
    with pytest.raises(bp.errors.InvalidInputError, match=r"obstacles\.circles\[5\]"):
        run(bad)
    with pytest.raises(bp.errors.InvalidInputError, match=r"obstacles\.circles"):
        run("not circles")
