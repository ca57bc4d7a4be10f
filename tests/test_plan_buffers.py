"""``_core.plan`` answers with buffers of ``f64`` rows (no numpy), and the API's results
make the same numpy arrays from them when first read: dtype, shape, values, writable."""

from __future__ import annotations

import copy
import pickle
from pathlib import Path

import beadpath as bp
import numpy as np
from beadpath import _core
from beadpath.toolpath import PlanResult

ROOT = Path(__file__).resolve().parents[1]


def _scene() -> bp.Scene:
    return bp.Scene.load(ROOT / "examples" / "site-columns-and-walls.yaml")


def _blocked() -> bp.Scene:
    # the middle vertex inside a column: both legs infeasible, no points
    return bp.Scene.from_dict(
        {
            "workspace": {"width": 400, "height": 300},
            "structure": {"kind": "open", "vertices": [[50, 50], [200, 150], [350, 250]]},
            "obstacles": {"circles": [[200, 150, 10]]},
        }
    )


def test_the_binding_answers_with_buffers_of_rows():
    s = _scene()
    args = (s.workspace.width, s.workspace.height, s.effective_clearance, s.bead_width)
    raw = _core.plan(*args, [], [], s.structure.vertices, False, "tangent", {})
    points, packed = raw[9], raw[10]
    assert isinstance(points, memoryview) and points.format == "d" and points.shape[1:] == (2,)
    assert isinstance(packed, memoryview) and packed.shape[1:] == (6,)
    leg = raw[8][0]
    assert leg[4].shape[1:] == (2,) and leg[5].shape[1:] == (6,)
    assert points.tolist()[0] == list(s.structure.vertices[0])


def test_the_results_arrays_are_numpy_float64_rows():
    r = bp.plan(_scene(), "tangent", smooth="fillet")
    assert r.status == "exact"
    for leg in r.legs:
        p = leg.points
        assert isinstance(p, np.ndarray) and p.dtype == np.float64 and p.ndim == 2 and p.shape[1] == 2
        assert p.flags.c_contiguous and p.flags.writeable
        assert leg.points is p  # made once
        assert len(leg.elements) > 0 and all(e["type"] in ("line", "arc") for e in leg.elements)
    tp = r.toolpath
    assert tp.points.dtype == np.float64 and tp.points.shape[1] == 2
    assert len(tp.elements) == sum(len(leg.elements) for leg in r.legs)


def test_the_arrays_read_back_from_the_file_are_the_same(tmp_path):
    r = bp.plan(_scene(), "tangent", smooth="both")
    r.save(tmp_path)  # written before any array is read: from the buffers
    back = PlanResult.load(tmp_path / "toolpath.json")
    for a, b in zip(r.legs, back.legs, strict=True):
        assert a.points.tobytes() == b.points.tobytes() and a.points.shape == b.points.shape
        assert list(a.elements) == list(b.elements)
    assert r.to_dict()["legs"] == back.to_dict()["legs"]


def test_a_leg_without_a_path_has_no_points():
    r = bp.plan(_blocked(), "tangent")
    assert r.status == "infeasible"
    for leg in r.legs:
        assert leg.points.shape == (0, 2) and leg.points.dtype == np.float64
        assert len(leg.elements) == 0 and list(leg.elements) == []
        assert leg.to_dict()["points"] == []
    assert r.toolpath.points.shape == (0, 2) and r.toolpath.elements == []


def test_a_leg_given_an_array_keeps_it():
    r = bp.plan(_scene(), "tangent")
    leg = r.legs[0]
    mine = np.zeros((3, 2))
    leg.points = mine
    assert leg.points is mine and leg.to_dict()["points"] == [[0.0, 0.0]] * 3


def test_a_result_pickles_and_copies_with_its_arrays():
    r = bp.plan(_scene(), "tangent")
    for other in (pickle.loads(pickle.dumps(r)), copy.deepcopy(r)):
        assert other.to_dict()["legs"] == r.to_dict()["legs"]
        assert other.toolpath.points.tobytes() == r.toolpath.points.tobytes()
        assert list(other.toolpath.elements) == list(r.toolpath.elements)
        assert isinstance(other.legs[0].points, np.ndarray)
    leg = copy.copy(r.legs[1])
    assert leg.points.shape == r.legs[1].points.shape
    assert pickle.loads(pickle.dumps(r.legs[0].elements)) == list(r.legs[0].elements)
