"""Scene model: round trips, schema, validation messages, paper presets."""

from __future__ import annotations

import json
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
import yaml
from beadpath.errors import InvalidInputError, SceneError
from hypothesis import given, settings
from hypothesis import strategies as st

CANONICAL = """
workspace: {width: 800, height: 800}
bead_width: 20
clearance: 20            # optional, default bead_width / 2
structure: {kind: closed, vertices: [[700, 480], [480, 700], [180, 619], [100, 319], [319, 100], [619, 180]]}
obstacles:
  circles: [[412.3, 77.0, 0.0], [120.5, 640.2, 15.0]]   # [x, y, radius]
  polygons: [[[300, 300], [340, 300], [340, 360], [300, 360]]]
"""

# the example scenes (an online print's events file is not a scene)
_EXAMPLE_DIR = Path(__file__).parent.parent / "examples"
EXAMPLES = sorted(p for p in _EXAMPLE_DIR.glob("*.yaml") if not p.name.endswith("-events.yaml"))


def _base() -> dict:
    return yaml.safe_load(CANONICAL)


def test_canonical_shape_loads(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(CANONICAL)
    s = bp.Scene.load(p)
    assert s.workspace.width == 800 and s.clearance == 20 and s.structure.closed
    assert s.circles_array().shape == (2, 3)
    assert s.polygons_arrays()[0].shape == (4, 2)
    assert len(s.structure.legs) == 6


@pytest.mark.parametrize("suffix", [".yaml", ".yml", ".json"])
def test_round_trip(tmp_path, suffix):
    s = bp.Scene.paper(structure="closed", arrangement="random", count=20, seed=5)
    p = s.save(tmp_path / f"scene{suffix}")
    assert bp.Scene.load(p) == s
    # And the canonical hand-written shape.
    c = bp.Scene.from_dict(_base())
    assert bp.Scene.load(c.save(tmp_path / f"c{suffix}")) == c


@settings(max_examples=50, deadline=None)
@given(
    circles=st.lists(
        st.tuples(st.floats(0, 800), st.floats(0, 800), st.floats(0, 50)).map(list), max_size=10
    ),
    clearance=st.one_of(st.none(), st.floats(0, 50)),
)
def test_round_trip_property(tmp_path_factory, circles, clearance):
    d = _base()
    d["obstacles"]["circles"] = circles
    d["clearance"] = clearance
    s = bp.Scene.from_dict(d)
    out = tmp_path_factory.mktemp("rt")
    for suffix in (".yaml", ".json"):
        assert bp.Scene.load(s.save(out / f"s{suffix}")) == s


def test_effective_clearance_defaults_to_half_bead():
    d = _base()
    del d["clearance"]
    d["bead_width"] = 30
    assert bp.Scene.from_dict(d).effective_clearance == 15
    assert bp.Scene.from_dict(_base()).effective_clearance == 20


def test_schema_is_up_to_date():
    shipped = Path(bp.__file__).parent / "scene.schema.json"
    assert json.loads(shipped.read_text()) == bp.Scene.json_schema(), (
        "regenerate with: beadpath scene schema -o python/beadpath/scene.schema.json"
    )


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_examples_load(path):
    s = bp.Scene.load(path)
    assert all(st.vertices for st in s.print_structures())


def _error(mutate) -> str:
    d = _base()
    mutate(d)
    with pytest.raises(SceneError) as info:
        bp.Scene.from_dict(d)
    assert isinstance(info.value, InvalidInputError)
    return str(info.value)


def _set(path, value):
    def mutate(d):
        obj = d
        for k in path[:-1]:
            obj = obj[k]
        obj[path[-1]] = value

    return mutate


@pytest.mark.parametrize(
    ("path", "value", "needles"),
    [
        (("obstacles", "circles", 0, 0), float("nan"), ["obstacles.circles[0][0]", "nan"]),
        (("structure", "vertices", 2, 1), float("inf"), ["structure.vertices[2][1]", "inf"]),
        (("obstacles", "circles", 1, 2), -3.0, ["obstacles.circles[1][2]", "-3"]),
        (("obstacles", "polygons", 0), [[0, 0], [1, 1]], ["obstacles.polygons[0]", "[[0, 0], [1, 1]]", "3"]),
        (("workspace", "width"), 0, ["workspace.width", "0"]),
        (("workspace", "height"), -5, ["workspace.height", "-5"]),
        (("bead_width",), 0, ["bead_width", "0"]),
        (("clearance",), -1, ["clearance", "-1"]),
        (("structure", "kind"), "spiral", ["structure.kind", "spiral", "open", "closed"]),
        (("structure", "vertices", 1), [900, 10], ["structure.vertices[1]", "(900, 10)", "outside"]),
        (("structure", "vertices"), [[1, 1], [2, 2]], ["structure.vertices", "2 vertices"]),
        (("workspace", "depth"), 3, ["workspace.depth", "3", "unknown key"]),
        (("colour",), "red", ["colour", "red", "unknown key"]),
    ],
)
def test_validation_names_field_and_value(path, value, needles):
    msg = _error(_set(path, value))
    for needle in needles:
        assert needle in msg, (needle, msg)


def test_load_errors_name_the_file(tmp_path):
    with pytest.raises(SceneError, match=r"missing\.yaml"):
        bp.Scene.load(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("workspace: [unclosed")
    with pytest.raises(SceneError, match="cannot parse"):
        bp.Scene.load(bad)
    txt = tmp_path / "s.txt"
    txt.write_text(CANONICAL)
    with pytest.raises(SceneError, match="extension"):
        bp.Scene.load(txt)
    lst = tmp_path / "list.json"
    lst.write_text("[1, 2]")
    with pytest.raises(SceneError, match="mapping"):
        bp.Scene.load(lst)


def test_paper_presets():
    s = bp.Scene.paper(structure="open", arrangement="random", count=256, seed=1)
    assert (s.workspace.width, s.workspace.height, s.bead_width, s.clearance) == (800, 800, 20, 20)
    assert s.structure.vertices == [(100.0, 100.0), (700.0, 700.0)]
    c = s.circles_array()
    assert c.shape == (256, 3) and (c[:, 2] == 0).all()
    assert np.array_equal(c, bp.Scene.paper("open", "random", 256, 1).circles_array())
    assert not np.array_equal(c, bp.Scene.paper("open", "random", 256, 2).circles_array())
    h = bp.Scene.paper(structure="closed", arrangement="periodic", count=128)
    assert len(h.structure.vertices) == 6 and h.structure.vertices[0] == (700.0, 480.0)
    assert h.circles_array().shape == (128, 3)
    assert h.meta["generator"]["arrangement"] == "periodic"
    with pytest.raises(SceneError, match="structure"):
        bp.Scene.paper(structure="ring")  # type: ignore[arg-type]
    with pytest.raises(SceneError, match="arrangement"):
        bp.Scene.paper(arrangement="poisson")  # type: ignore[arg-type]


def test_planner_defaults_and_meta_are_kept(tmp_path):
    d = _base()
    d["name"] = "site"
    d["planner"] = {"name": "prm", "params": {"n_knn": 5}, "seed": 3}
    d["meta"] = {"generator": {"arrangement": "random", "count": 2, "seed": 1}}
    s = bp.Scene.from_dict(d)
    back = bp.Scene.load(s.save(tmp_path / "s.yaml"))
    assert back.planner.name == "prm" and back.planner.params == {"n_knn": 5.0}
    assert back.meta == d["meta"]
