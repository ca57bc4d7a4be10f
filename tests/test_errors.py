"""Typed errors end to end: every error kind of the core arrives as its
``beadpath.errors`` class with ``field``, ``value`` and ``reason``; every beadpath error
class is a ``BeadpathError``; the old import paths still give the same classes."""

from __future__ import annotations

import inspect

import beadpath as bp
import numpy as np
import pytest
from beadpath import _core, errors

SCENE = bp.Scene.paper("open", "periodic", 9)


def _error(cls: type[Exception], fn, *args, **kwargs) -> Exception:
    with pytest.raises(cls) as info:
        fn(*args, **kwargs)
    assert type(info.value) is cls
    return info.value


def test_invalid_input_from_the_core_has_field_value_reason():
    e = _error(errors.InvalidInputError, bp.plan, SCENE, "astar", grid_size=-1)
    assert (e.field, e.value) == ("grid_size", "-1")
    assert e.reason.startswith("must be in [")
    assert str(e) == f"invalid {e.field} = {e.value}: {e.reason}"
    assert isinstance(e, ValueError) and isinstance(e, errors.BeadpathError)


def test_structure_options_are_checked_by_the_core():
    for name, value, reason in [
        ("resolution", 0.0, "must be finite and > 0"),
        ("turn_tolerance", -1.0, "must be finite and >= 0"),
        ("time_limit", -2.0, "must be finite and > 0"),
        ("fillet_radius", -3.0, "must be finite and > 0"),
    ]:
        kwargs = {name: value, "smooth": "fillet"} if name == "fillet_radius" else {name: value}
        e = _error(errors.InvalidInputError, bp.plan, SCENE, "astar", **kwargs)
        assert (e.field, e.value, e.reason) == (name, f"{value:g}", reason)


def test_unknown_planner_names_the_planner():
    e = _error(errors.UnknownPlannerError, bp.plan, SCENE, "nope")
    assert (e.field, e.value) == ("planner", "nope")
    assert "astar" in e.reason and str(e).startswith('unknown planner "nope"; known planners: ')
    assert isinstance(e, errors.InvalidInputError) and isinstance(e, ValueError)


def test_resource_limit_names_the_field():
    e = _error(errors.ResourceLimitError, bp.plan, SCENE, "astar", grid_size=0.01)
    assert (e.field, e.value) == ("grid_size", "0.01")
    assert e.reason.startswith("needs ") and "over the limit of" in e.reason
    assert isinstance(e, ValueError)


def test_grid_queries_are_checked_by_the_core():
    grid = np.zeros((4, 4), dtype=bool)
    e = _error(errors.UnknownPlannerError, bp.grid_path, grid, (0, 0), (1, 1), "rrt")
    assert str(e) == 'unknown planner "rrt" for grid_path; known planners: astar, dijkstra'
    assert (e.field, e.value) == ("planner", "rrt")
    for start, goal, field in [
        ((-1, 0), (1, 1), "start"),
        ((0, 0), (1, -5), "goal"),
        ((0, 0), (4, 0), "goal"),
    ]:
        e = _error(errors.InvalidInputError, bp.grid_path, grid, start, goal)
        assert e.field == field and e.reason == "outside the 4 x 4 grid"
        e = _error(errors.InvalidInputError, bp.GridMap(grid).path, start, goal)
        assert e.field == field


def test_panic_is_internal_error():
    e = _error(errors.InternalError, _core._panic_for_test)
    assert "deliberate panic" in str(e) and isinstance(e, errors.BeadpathError)
    assert not isinstance(e, ValueError)


def test_scene_rules_come_from_the_core():
    with pytest.raises(errors.InvalidInputError) as info:
        _core.check_scene(100.0, 100.0, [(1.0, 1.0), (123.4567, 10.0)], False)
    e = info.value
    assert (e.field, e.value) == ("structure.vertices[1]", "(123.457, 10)")
    assert e.reason == "outside the workspace [0, 100] x [0, 100]"
    data = {
        "workspace": {"width": 100, "height": 100},
        "structure": {"kind": "closed", "vertices": [[1, 1], [2, 2]]},
    }
    e = _error(errors.SceneError, bp.Scene.from_dict, data)
    assert (e.field, e.value, e.reason) == (
        "structure.vertices",
        "2 vertices",
        "a closed structure needs >= 3",
    )
    assert str(e) == "invalid structure.vertices = 2 vertices: a closed structure needs >= 3"
    data["structure"] = {"kind": "open", "vertices": [[1, 1], [1, 1]]}
    e = _error(errors.SceneError, bp.Scene.from_dict, data, source="s.yaml")
    assert str(e) == "s.yaml: invalid structure.vertices[1] = (1, 1): repeats the previous vertex"


def test_resolve_params_is_the_core_rule():
    assert _core.resolve_params("astar", {}) == {p.name: p.default for p in _params("astar")}
    assert _core.resolve_params("astar", {"grid_size": 3})["grid_size"] == 3.0
    e = _error(errors.InvalidInputError, _core.resolve_params, "rrt", {"max_iter": 1.5})
    assert (e.field, e.value, e.reason) == ("max_iter", "1.5", "must be a whole number")
    e = _error(errors.InvalidInputError, _core.resolve_params, "rrt", {"bogus": 1.0})
    assert e.field == "bogus" and "has no such parameter" in e.reason
    _error(errors.UnknownPlannerError, _core.resolve_params, "nope", {})


def _params(name: str) -> list[bp.ParamInfo]:
    return next(p for p in bp.planners() if p.name == name).params


def test_every_beadpath_error_class_is_a_beadpath_error():
    classes = [c for _, c in inspect.getmembers(errors, inspect.isclass) if issubclass(c, Exception)]
    assert len(classes) == 10
    for cls in classes:
        assert issubclass(cls, errors.BeadpathError), cls
    for cls in (
        errors.SceneError,
        errors.SettingsError,
        errors.StudyConfigError,
        errors.ParseError,
        errors.SiteFileError,
    ):
        assert issubclass(cls, errors.InvalidInputError) and issubclass(cls, ValueError)


def test_old_import_paths_give_the_same_classes():
    from beadpath.export import SettingsError
    from beadpath.export.settings import SettingsError as SettingsErrorOfSettings
    from beadpath.study.config import StudyConfigError
    from beadpath.verify import ParseError
    from beadpath.verify.model import ParseError as ParseErrorOfModel

    assert SettingsError is SettingsErrorOfSettings is errors.SettingsError
    assert StudyConfigError is errors.StudyConfigError
    assert ParseError is ParseErrorOfModel is errors.ParseError
    e = errors.ParseError("no DEF found", "a.src", 3)
    assert (str(e), e.file, e.line, e.message) == ("a.src:3: no DEF found", "a.src", 3, "no DEF found")
    assert not hasattr(_core, "BeadpathError")  # the binding makes no exception types
