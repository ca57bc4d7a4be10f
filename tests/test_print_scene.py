"""A print's scene (issue 16): ``structures:``, the ``print:`` section, layer bands and the
layer groups of partial-height obstacles. Old ``structure:`` scenes stay as they were."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
import yaml
from beadpath.cli.main import app
from beadpath.errors import InvalidInputError, SceneError
from beadpath.primitives import KIND_CODES, kept, layer_groups
from beadpath.scene import (
    MAX_LAYERS,
    MAX_PRINT_VERTICES,
    MAX_STRUCTURE_VERTICES,
    MAX_STRUCTURES,
    PrintOptions,
    Scene,
)
from beadpath.sceneinfo import summarize
from typer.testing import CliRunner

ROOT = Path(__file__).resolve().parents[1]
#: The one-structure example scenes (the print examples have ``structures:``).
EXAMPLES = sorted(
    p
    for p in (ROOT / "examples").glob("*.yaml")
    if "\nstructures:" not in p.read_text() and not p.name.endswith("-events.yaml")  # events: not scenes
)

PRINT = """
workspace: {width: 6000, height: 4000}
bead_width: 40
structures:
  - {id: north, kind: open, vertices: [[500, 500], [5500, 500]], layers: 30}
  - {kind: closed, vertices: [[1000, 1000], [2000, 1000], [2000, 2000], [1000, 2000]], bead_width: 30}
  - {id: stub, kind: open, vertices: [[3000, 500], [3000, 1500], [3500, 1500]], start_layer: 5, layers: 4}
print:
  layers: 10
  layer_height: 20
  z0: 100
  layer_mode: each
  order: given
  join: true
  seam: staggered
  travel: {clearance: 25, lift: always, lift_height: 50}
obstacles:
  circles: [[3000, 600, 50], [3000, 2000, 10], [4500, 3000, 30]]
  polygons: [[[4000, 1000], [4100, 1000], [4100, 1100]]]
  sources:
    - {kind: circles, first: 0, count: 1, z: [0, 200]}
    - {kind: polygons, first: 0, z: [400, 5000]}
    - {kind: circles, first: 2, z: [250, 260]}
"""


def _print() -> dict:
    return yaml.safe_load(PRINT)


def _scene(d: dict) -> Scene:
    return Scene.from_dict(d)


# --------------------------------------------------------------------------- old scenes


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_old_scenes_are_not_prints_and_keep_their_dict(path):
    s = Scene.load(path)
    raw = yaml.safe_load(path.read_text())
    assert not s.is_print() and s.structures is None and s.print is None
    d = s.to_dict()
    assert (
        "structures" not in d
        and "print" not in d
        and set(d) <= set(raw) | {"bead_width", "obstacles", "meta"}
    )
    assert Scene.from_dict(d) == s
    # the old structure as a one-element list, every key resolved
    (ps,) = s.print_structures()
    assert (ps.id, ps.kind, ps.vertices, ps.bead_width, ps.layers, ps.start_layer) == (
        "s0",
        s.structure.kind,
        s.structure.vertices,
        s.bead_width,
        1,
        0,
    )
    assert ps.legs == s.structure.legs and s.layer_count() == 1
    assert summarize(s).structures is None
    assert {"structures", "layers", "band", "print"}.isdisjoint(summarize(s).to_dict())


def test_paper_scene_dict_is_unchanged():
    s = bp.Scene.paper("closed", "random", 8, seed=3)
    assert list(s.to_dict()) == [
        "name",
        "workspace",
        "bead_width",
        "clearance",
        "structure",
        "obstacles",
        "meta",
    ]
    assert s.height_band() is None and s.is_plain()
    assert s.vertices_array().shape == (6, 2)


# --------------------------------------------------------------------------- a print


def test_print_scene_resolves_its_structures():
    s = _scene(_print())
    assert s.is_print() and s.structure is None
    got = [(p.id, p.kind, p.bead_width, p.layers, p.start_layer) for p in s.print_structures()]
    assert got == [
        ("north", "open", 40.0, 30, 0),
        ("s1", "closed", 30.0, 10, 0),
        ("stub", "open", 40.0, 4, 5),
    ]
    ps = s.print_structures()
    assert [len(p.legs) for p in ps] == [1, 4, 2]
    assert ps[2].layer_range == range(5, 9)
    assert s.layer_count() == 30
    # the resolved copies are new objects: the scene is untouched
    ps[0].vertices.append((1.0, 1.0))
    assert len(s.structures[0].vertices) == 2
    assert s.structures[1].id is None and s.structures[1].layers is None
    # clearance: the scene's, or each structure's own bead width / 2
    assert s.clearance_for(30.0) == 15.0 and s.effective_clearance == 20.0
    d = _print()
    d["clearance"] = 12
    assert _scene(d).clearance_for(30.0) == 12.0


def test_print_options_resolved():
    s = _scene(_print())
    assert s.print_options() == {
        "layers": 10,
        "layer_height": 20.0,
        "z0": 100.0,
        "layer_mode": "each",
        "max_layer_shift": None,
        "order": "given",
        "join": True,
        "seam": "staggered",
        "seam_vertex": 0,
        "travel": {"clearance": 25.0, "lift": "always", "lift_height": 50.0},
    }
    assert s.max_layer_shift(40.0) == 10.0 and s.max_layer_shift(30.0) == 7.5
    assert s.lift_height() == 50.0 and s.travel_clearance() == 25.0 and s.layer_height() == 20.0


def test_print_options_defaults():
    d = _print()
    d["print"] = {}
    d["bead_width"] = 30
    d["clearance"] = 7
    s = _scene(d)
    assert s.is_print()
    assert s.print_options() == {
        "layers": 1,
        "layer_height": 15.0,
        "z0": 0.0,
        "layer_mode": "all",
        "max_layer_shift": None,
        "order": "auto",
        "join": False,
        "seam": "aligned",
        "seam_vertex": 0,
        "travel": {"clearance": 7.0, "lift": "when_needed", "lift_height": 30.0},
    }
    del d["print"]  # structures: alone is a print with every default
    s = _scene(d)
    assert s.is_print() and s.print is None and s.print_options()["layer_height"] == 15.0
    assert s.max_layer_shift(30.0) == 7.5 and s.layer_count() == 30
    d["print"] = {"max_layer_shift": 3}
    assert _scene(d).max_layer_shift(30.0) == 3.0


def test_print_options_are_a_print_section():
    s = _scene(_print())
    opts = s.print_options()
    again = Scene.from_dict({**_print(), "print": opts})
    assert again.print_options() == opts
    assert PrintOptions.model_validate(opts).travel.lift_height == 50.0


def test_old_structure_with_print_section_is_a_print():
    d = yaml.safe_load((ROOT / "examples" / "paper-random-closed-64-seed5.yaml").read_text())
    d["print"] = {"layers": 12}
    s = _scene(d)
    assert s.is_print() and s.structure is not None and s.structures is None
    (ps,) = s.print_structures()
    assert (ps.id, ps.layers, ps.start_layer, ps.bead_width) == ("s0", 12, 0, s.bead_width)
    assert s.layer_count() == 12 and s.height_band() == (0.0, 12 * s.bead_width / 2)
    assert s.vertices_array().shape == (6, 2)
    info = summarize(s).to_dict()
    assert info["structure"]["kind"] == "closed" and info["structures"][0]["id"] == "s0"
    assert info["layers"] == 12 and info["print"]["layers"] == 12


def test_layer_band_and_z():
    s = _scene(_print())
    assert s.layer_band(0) == (100.0, 120.0)
    assert s.layer_band(7) == (100.0 + 7 * 20.0, 100.0 + 8 * 20.0)
    assert s.layer_z(7) == 100.0 + 8 * 20.0
    assert s.height_band() == (100.0, 100.0 + 30 * 20.0)
    assert s.layer_band(MAX_LAYERS - 1)[1] == 100.0 + MAX_LAYERS * 20.0
    # an old scene: z0 0, half the bead width
    old = bp.Scene.paper("open", "periodic", 4)
    assert old.layer_band(2) == (20.0, 30.0)
    assert s.layer_band(np.int64(3)) == s.layer_band(3)


@pytest.mark.parametrize("k", [-1, MAX_LAYERS, True, 1.0, "2", None])
def test_layer_band_refuses_a_bad_layer(k):
    with pytest.raises(InvalidInputError, match=r"invalid layer = ") as e:
        _scene(_print()).layer_band(k)
    assert e.value.field == "layer" and e.value.value == repr(k)


@pytest.mark.parametrize("suffix", [".yaml", ".yml", ".json"])
def test_round_trip(tmp_path, suffix):
    s = _scene(_print())
    assert Scene.from_dict(s.to_dict()) == s
    assert Scene.from_dict(json.loads(json.dumps(s.to_dict()))) == s
    p = s.save(tmp_path / f"print{suffix}")
    back = Scene.load(p)
    assert back == s and back.to_dict() == s.to_dict()
    assert back.print_options() == s.print_options()
    # unset keys stay unset (not written as their defaults)
    d = s.to_dict()
    assert "id" not in d["structures"][1] and "layers" not in d["structures"][1]
    assert "max_layer_shift" not in d["print"] and d["print"]["travel"]["lift_height"] == 50.0


def test_yaml_is_canonical():
    text = _scene(_print()).to_yaml()
    assert "  - [500.0, 500.0]\n  - [5500.0, 500.0]\n" in text and "z: [250.0, 260.0]" in text
    assert text.index("structures:") < text.index("print:") < text.index("obstacles:")
    assert Scene.from_dict(yaml.safe_load(text)) == _scene(_print())


def test_old_structure_methods_name_the_print():
    s = _scene(_print())
    for call in (s.vertices_array, s.blocked_vertices):
        with pytest.raises(InvalidInputError, match=r"invalid structure = none: .*print_structures") as e:
            call()
        assert e.value.field == "structure"


def test_schema_says_exactly_one_structure_key():
    schema = Scene.json_schema()
    assert "structure" not in schema.get("required", [])
    assert {tuple(o["required"]) for o in schema["oneOf"]} == {("structure",), ("structures",)}
    assert "print" in schema["properties"] and "PrintOptions" in schema["$defs"]
    for name in ("PrintStructure", "PrintOptions", "TravelOptions"):
        props = schema["$defs"][name]["properties"]
        undocumented = [k for k, v in props.items() if not v.get("description")]
        assert not undocumented, f"{name}: {undocumented} lack a description"


# --------------------------------------------------------------------------- bad values


def _set(path: str, value):
    """A mutation of the print scene's dict setting ``path`` (dots and [i]) to ``value``."""

    def apply(d: dict) -> None:
        keys: list = []
        for part in path.replace("]", "").replace("[", ".").split("."):
            keys.append(int(part) if part.isdigit() else part)
        cur = d
        for k in keys[:-1]:
            cur = cur.setdefault(k, {}) if isinstance(k, str) else cur[k]
        if value is _DELETE:
            del cur[keys[-1]]
        else:
            cur[keys[-1]] = value

    return apply


_DELETE = object()


def _many(*fs):
    def apply(d: dict) -> None:
        for f in fs:
            f(d)

    return apply


# (mutation, field the error names, text of the value in the message)
BAD = [
    (_set("structures[2].vertices[1]", [9000, 10]), "structures[2].vertices[1]", "(9000, 10)"),
    (_set("structures[1].vertices[1]", [1000, 1000]), "structures[1].vertices[1]", "(1000, 1000)"),
    (_set("structures[0].vertices", [[1, 1]]), "structures[0].vertices", "1 vertices"),
    (_set("structures[1].vertices", [[1, 1], [2, 2]]), "structures[1].vertices", "2 vertices"),
    (_set("structures[0].vertices[0]", [1, float("nan")]), "structures[0].vertices[0][1]", "nan"),
    (_set("structures[0].vertices[0]", [True, 1]), "structures[0].vertices[0][0]", "True"),
    (_set("structures[1].kind", "triangle"), "structures[1].kind", "'triangle'"),
    (_set("structures[1].colour", "red"), "structures[1].colour", "'red'"),
    (_set("structures[0].layers", 0), "structures[0].layers", "0"),
    (_set("structures[0].layers", -3), "structures[0].layers", "-3"),
    (_set("structures[0].layers", MAX_LAYERS + 1), "structures[0].layers", str(MAX_LAYERS + 1)),
    (_set("structures[0].layers", True), "structures[0].layers", "True"),
    (_set("structures[0].layers", 2.5), "structures[0].layers", "2.5"),
    (_set("structures[0].layers", 3.0), "structures[0].layers", "3.0"),
    (_set("structures[0].layers", "3"), "structures[0].layers", "'3'"),
    (_set("structures[2].start_layer", -1), "structures[2].start_layer", "-1"),
    (_set("structures[2].start_layer", True), "structures[2].start_layer", "True"),
    (_set("structures[2].start_layer", MAX_LAYERS), "structures[2].start_layer", str(MAX_LAYERS)),
    (
        _set("structures[2].start_layer", MAX_LAYERS - 3),
        "structures[2].layers",
        f"start_layer {MAX_LAYERS - 3}",
    ),
    (_set("structures[1].start_layer", MAX_LAYERS - 5), "structures[1].start_layer", "+ layers 10"),
    (_set("structures[1].bead_width", 0), "structures[1].bead_width", "0"),
    (_set("structures[1].bead_width", -1), "structures[1].bead_width", "-1"),
    (_set("structures[1].bead_width", float("inf")), "structures[1].bead_width", "inf"),
    (_set("structures[1].bead_width", True), "structures[1].bead_width", "True"),
    (_set("structures[0].id", ""), "structures[0].id", "''"),
    (_set("structures[0].id", " north"), "structures[0].id", "' north'"),
    (_set("structures[0].id", "no\nrth"), "structures[0].id", "'no\\nrth'"),
    (_set("structures[0].id", "x" * 65), "structures[0].id", "xxxx"),
    (_set("structures[0].id", 5), "structures[0].id", "5"),
    (_set("structures[2].id", "north"), "structures[2].id", "'north'"),
    (_set("structures[0].id", "s1"), "structures[1].id", "'s1'"),
    (_set("structures", []), "structures", "[]"),
    (_set("structures", {"kind": "open"}), "structures", "{'kind': 'open'}"),
    (_set("structures[1]", "room"), "structures[1]", "'room'"),
    (_set("structure", {"kind": "open", "vertices": [[1, 1], [2, 2]]}), "structures", "given with structure"),
    (_set("structures", _DELETE), "structure", "missing"),
    (_set("print.layers", 0), "print.layers", "0"),
    (_set("print.layers", MAX_LAYERS + 1), "print.layers", str(MAX_LAYERS + 1)),
    (_set("print.layers", True), "print.layers", "True"),
    (_set("print.layers", 1.5), "print.layers", "1.5"),
    (_set("print.layer_height", 0), "print.layer_height", "0"),
    (_set("print.layer_height", -2), "print.layer_height", "-2"),
    (_set("print.layer_height", float("nan")), "print.layer_height", "nan"),
    (_set("print.layer_height", True), "print.layer_height", "True"),
    (_set("print.layer_height", 1e307), "print.layer_height", "1e+307"),
    (
        _many(_set("bead_width", 1.5e307), _set("print.layer_height", _DELETE)),
        "print.layer_height",
        "7.5e+306",
    ),
    (_set("print.z0", float("inf")), "print.z0", "inf"),
    (_set("print.z0", "0"), "print.z0", "'0'"),
    (
        _many(_set("print.z0", 1.7e308), _set("print.travel.lift_height", 1.7e308)),
        "print.travel.lift_height",
        "reaches inf",
    ),
    (_set("print.layer_mode", "some"), "print.layer_mode", "'some'"),
    (_set("print.max_layer_shift", -1), "print.max_layer_shift", "-1"),
    (_set("print.max_layer_shift", float("nan")), "print.max_layer_shift", "nan"),
    (_set("print.order", "random"), "print.order", "'random'"),
    (_set("print.join", "yes"), "print.join", "'yes'"),
    (_set("print.join", 1), "print.join", "1"),
    (_set("print.seam", "left"), "print.seam", "'left'"),
    (_set("print.seam_vertex", 2), "print.seam_vertex", "2"),  # seam is staggered
    (_many(_set("print.seam", "vertex"), _set("print.seam_vertex", 4)), "print.seam_vertex", "4"),
    (_many(_set("print.seam", "vertex"), _set("print.seam_vertex", -1)), "print.seam_vertex", "-1"),
    (_many(_set("print.seam", "vertex"), _set("print.seam_vertex", True)), "print.seam_vertex", "True"),
    (_set("print.travel.clearance", -1), "print.travel.clearance", "-1"),
    (_set("print.travel.lift", "sometimes"), "print.travel.lift", "'sometimes'"),
    (_set("print.travel.lift", True), "print.travel.lift", "True"),
    (_set("print.travel.lift_height", 0), "print.travel.lift_height", "0"),
    (_set("print.travel.speed", 3), "print.travel.speed", "3"),
    (_set("print.travel", "up"), "print.travel", "'up'"),
    (_set("print.colour", "red"), "print.colour", "'red'"),
    (_set("print", [1]), "print", "[1]"),
]


@pytest.mark.parametrize(("mutate", "field", "value"), BAD, ids=[f"{f}={v}" for _, f, v in BAD])
def test_bad_values_name_the_field_index_and_value(mutate, field, value):
    d = _print()
    mutate(d)
    with pytest.raises(SceneError) as e:
        Scene.from_dict(d, source="print.yaml")
    assert isinstance(e.value, InvalidInputError)
    assert e.value.field == field, str(e.value)
    assert f"invalid {field} = " in str(e.value) and value in str(e.value), str(e.value)
    assert str(e.value).startswith("print.yaml: ")


def test_seam_vertex_fits_every_closed_structure():
    d = _print()
    d["print"]["seam"] = "vertex"
    d["print"]["seam_vertex"] = 3
    s = _scene(d)  # the room has 4 vertices; open structures do not count
    assert s.print_options()["seam_vertex"] == 3
    d["structures"].append({"kind": "closed", "vertices": [[100, 100], [200, 100], [200, 200]]})
    with pytest.raises(SceneError, match=r"invalid print.seam_vertex = 3: structures\[3\] is closed with 3"):
        _scene(d)


def test_structure_z_is_not_for_a_print():
    d = yaml.safe_load((ROOT / "examples" / "paper-random-closed-64-seed5.yaml").read_text())
    d["structure"]["z"] = [0, 100]
    Scene.from_dict(d)  # not a print: fine
    d["print"] = {}
    with pytest.raises(SceneError, match=r"invalid structure.z = \[0.0, 100.0\]: a print's heights") as e:
        Scene.from_dict(d)
    assert e.value.field == "structure.z"
    d = _print()
    d["structures"][0]["z"] = [0, 100]
    with pytest.raises(SceneError, match=r"invalid structures\[0\].z = \[0, 100\]: unknown key"):
        Scene.from_dict(d)


def test_counts_are_refused_before_validation():
    d = _print()
    d["structures"] = [{"kind": "open"}] * (MAX_STRUCTURES + 1)
    with pytest.raises(SceneError, match=rf"invalid structures = {MAX_STRUCTURES + 1:,} items: at most") as e:
        Scene.from_dict(d)
    assert e.value.field == "structures"
    d = _print()
    d["structures"][1]["vertices"] = [[0, 0]] * (MAX_STRUCTURE_VERTICES + 1)
    with pytest.raises(SceneError, match=r"invalid structures\[1\].vertices = 10,001 items") as e:
        Scene.from_dict(d)
    n = MAX_PRINT_VERTICES // MAX_STRUCTURE_VERTICES + 1
    d["structures"] = [{"kind": "open", "vertices": [[0, 0]] * MAX_STRUCTURE_VERTICES}] * n
    with pytest.raises(
        SceneError, match=rf"invalid structures = {n * MAX_STRUCTURE_VERTICES:,} vertices"
    ) as e:
        Scene.from_dict(d)


def test_every_structure_at_the_layer_limit_is_valid():
    d = _print()
    d["structures"][0]["layers"] = MAX_LAYERS
    d["structures"][2]["start_layer"] = MAX_LAYERS - 4
    s = _scene(d)
    assert s.layer_count() == MAX_LAYERS


# --------------------------------------------------------------------------- layer groups


def _brute_masks(scene: Scene, k: int, lift: float) -> tuple[dict, dict]:
    """Per list, the obstacles meeting layer k's band and its band lifted: the definition."""
    b, t = scene.layer_band(k)
    out = []
    for top in (t, t + lift):
        masks = {}
        for kind in KIND_CODES:
            mask = np.ones(len(getattr(scene.obstacles, kind)), bool)
            for src in scene.obstacles.sources:
                if src.kind == kind and src.z is not None and not (src.z[0] <= top and b <= src.z[1]):
                    mask[src.first : src.first + src.count] = False
            masks[kind] = mask
        out.append(masks)
    return out[0], out[1]


def _same(a: dict, b: dict) -> bool:
    return all(np.array_equal(a[k], b[k]) for k in KIND_CODES)


def _check_groups(scene: Scene, n: int, lift: float) -> list:
    groups = layer_groups(scene, n, lift)
    seen = sorted(k for g in groups for k in g.layers)
    assert seen == list(range(n))
    assert [g.layers[0] for g in groups] == sorted(g.layers[0] for g in groups)
    for g in groups:
        assert g.layers == sorted(g.layers)
        for k in g.layers:
            keep, travel = _brute_masks(scene, k, lift)
            assert _same(g.kept, keep) and _same(g.travel_kept, travel), (k, g)
    for i, g in enumerate(groups):  # groups differ
        for h in groups[i + 1 :]:
            assert not (_same(g.kept, h.kept) and _same(g.travel_kept, h.travel_kept))
    return groups


def test_layer_groups_of_the_print_scene():
    s = _scene(_print())  # layers: [100 + 20 k, 120 + 20 k]
    groups = _check_groups(s, s.layer_count(), s.lift_height())
    # circle 0 z [0, 200]: layers 0-5 (layer 5's band [200, 220] touches 200); circle 2
    # z [250, 260]: layers 7-8; the polygon z [400, 5000]: layers 14 on ([380, 400] touches)
    by_layer = {k: g for g in groups for k in g.layers}
    want = {5: [True, True, False], 6: [False, True, False], 7: [False, True, True], 8: [False, True, True]}
    for k, mask in want.items():
        assert by_layer[k].kept["circles"].tolist() == mask, k
    assert by_layer[9].kept["circles"].tolist() == [False, True, False]
    assert by_layer[13].kept["polygons"].tolist() == [False]
    assert by_layer[14].kept["polygons"].tolist() == [True]
    # travels rise 50 mm: layer 12's lifted band [340, 410] meets the polygon; layer 6's
    # [220, 290] meets circle 2 but not circle 0 (a lifted band only reaches up)
    assert by_layer[12].travel_kept["polygons"].tolist() == [True]
    assert by_layer[12].kept["polygons"].tolist() == [False]
    assert by_layer[5].travel_kept["circles"].tolist() == [True, True, True]
    assert by_layer[6].travel_kept["circles"].tolist() == [False, True, True]
    assert by_layer[9].travel_kept["circles"].tolist() == [False, True, False]
    assert by_layer[7] is by_layer[8] and by_layer[6] is not by_layer[7]
    # with no lift the travel masks are the printing masks, groups by printing alone
    for g in _check_groups(s, s.layer_count(), 0.0):
        assert _same(g.kept, g.travel_kept)


def test_layer_groups_join_layers_that_are_not_consecutive():
    d = _print()
    d["obstacles"] = {
        "circles": [[3000, 2000, 10]],
        "sources": [{"kind": "circles", "first": 0, "z": [190, 250]}],
    }
    s = _scene(d)  # bands [100 + 20 k, 120 + 20 k]: layers 4-7 meet [190, 250]
    groups = _check_groups(s, 12, 0.0)
    assert [g.layers for g in groups] == [[0, 1, 2, 3, 8, 9, 10, 11], [4, 5, 6, 7]]
    assert groups[0].kept["circles"].tolist() == [False] and groups[1].kept["circles"].tolist() == [True]


def test_layer_groups_without_heights_is_one_group():
    d = _print()
    for src in d["obstacles"]["sources"]:
        del src["z"]
    s = _scene(d)
    (g,) = layer_groups(s, 30, 40.0)
    assert g.layers == list(range(30)) and all(m.all() for m in g.kept.values())
    assert layer_groups(s, 0, 0.0) == []
    assert s.is_plain()
    old = bp.Scene.paper("open", "random", 5)
    (g,) = layer_groups(old, 3, 1.0)
    assert g.layers == [0, 1, 2] and g.kept["circles"].shape == (5,)


@pytest.mark.parametrize("chunk", [None, 7])
def test_layer_groups_random_against_the_definition(monkeypatch, chunk):
    if chunk is not None:  # a few segments at a time: the same groups
        monkeypatch.setattr("beadpath.primitives._CHUNK_CELLS", chunk)
    rng = np.random.default_rng(16)
    for trial in range(40):
        h = float(rng.choice([0.1, 1.0, 7.5, 20.0, 1 / 3]))
        z0 = float(rng.choice([0.0, -50.0, 13.25, 1e6]))
        n = int(rng.integers(1, 60))
        count = int(rng.integers(1, 25))
        sources = []
        for i in range(count):
            # ends on layer boundaries (touching cases) half the time
            if rng.random() < 0.5:
                a = z0 + int(rng.integers(-3, n + 3)) * h
                b = z0 + int(rng.integers(-3, n + 3)) * h
            else:
                a, b = (float(x) for x in z0 + rng.uniform(-3 * h, (n + 3) * h, 2))
            lo, hi = min(a, b), max(a, b)
            src = {"kind": "circles", "first": i, "z": [lo, hi]}
            if rng.random() < 0.15:
                del src["z"]
            sources.append(src)
        if count > 3:  # an obstacle with two sources: kept only where both meet
            sources.append({"kind": "circles", "first": 0, "count": 2, "z": [z0 + h * n / 3, z0 + h * n]})
        d = {
            "workspace": {"width": 1000, "height": 1000},
            "bead_width": 2 * h,
            "structures": [{"kind": "open", "vertices": [[10, 10], [900, 10]], "layers": n}],
            "print": {"layer_height": h, "z0": z0},
            "obstacles": {"circles": [[500, 500 + i, 1] for i in range(count)], "sources": sources},
        }
        s = _scene(d)
        lift = float(rng.choice([0.0, h, 2.5 * h, 100 * h]))
        groups = _check_groups(s, n, lift)
        if all(
            len([x for x in sources if x["first"] <= i < x["first"] + x.get("count", 1)]) == 1
            for i in range(count)
        ):
            union = np.zeros(count, bool)
            for g in groups:
                union |= g.kept["circles"]
            assert np.array_equal(union, kept(s)["circles"]), trial  # kept = meets some layer


@pytest.mark.parametrize(
    ("layers", "lift", "field"),
    [
        (-1, 0.0, "layers"),
        (True, 0.0, "layers"),
        (2.0, 0.0, "layers"),
        (MAX_LAYERS + 1, 0.0, "layers"),
        (3, -1.0, "lift"),
        (3, float("nan"), "lift"),
        (3, float("inf"), "lift"),
        (3, True, "lift"),
        (3, "1", "lift"),
    ],
)
def test_layer_groups_refuses_bad_arguments(layers, lift, field):
    with pytest.raises(InvalidInputError, match=rf"invalid {field} = ") as e:
        layer_groups(_scene(_print()), layers, lift)
    assert e.value.field == field


def test_kept_masks_build_environments():
    s = _scene(_print())
    assert not s.is_plain()
    # the scene's own environment: obstacles meeting some layer ([100, 700])
    assert kept(s)["circles"].tolist() == [True, True, True] and kept(s)["polygons"].tolist() == [True]
    groups = layer_groups(s, s.layer_count(), 0.0)
    counts = [s.environment(keep=g.kept).counts() for g in groups]
    assert counts[0][:2] == (2, 0)  # layer 0: circles 0 and 1, not the polygon
    assert s.environment(keep=groups[-1].kept, clearance=3.0).counts()[:2] == (1, 1)
    env = s.environment(clearance=0.0)
    assert env.point_clear(3000, 652) and not s.environment(clearance=5.0).point_clear(3000, 652)


# --------------------------------------------------------------------------- scene info


def test_summary_of_a_print():
    s = _scene(_print())
    info = summarize(s)
    assert info.structure is None and info.layers == 30 and info.band == (100.0, 700.0)
    assert [
        (r.id, r.kind, r.legs, r.bead_width, r.clearance, r.layers, r.start_layer) for r in info.structures
    ] == [
        ("north", "open", 1, 40.0, 20.0, 30, 0),
        ("s1", "closed", 4, 30.0, 15.0, 10, 0),
        ("stub", "open", 2, 40.0, 20.0, 4, 5),
    ]
    d = info.to_dict()
    assert d["structure"] is None and d["print"] == s.print_options() and d["band"] == [100.0, 700.0]
    assert json.loads(json.dumps(d)) == d
    # circle 0 (z [0, 200]) meets layers 0-4: kept; none is left out
    assert d["left_out"]["circles"] == 0


def test_scene_info_cli_shows_a_print(tmp_path):
    p = _scene(_print()).save(tmp_path / "print.yaml")
    runner = CliRunner()
    res = runner.invoke(app, ["scene", "info", str(p)], env={"COLUMNS": "200"})
    assert res.exit_code == 0, res.output
    for text in (
        "structures (3)",
        "north",
        "stub",
        "30 layers of 20 mm",
        "layer mode each",
        "order given",
        "join yes",
        "seam staggered",
        "lift always by 50 mm",
        "travel clearance 25",
        "4 (5-8)",
    ):
        assert text in res.output, text
    res = runner.invoke(app, ["scene", "info", str(p), "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    assert [r["id"] for r in data["structures"]] == ["north", "s1", "stub"] and data["layers"] == 30


def test_scene_info_leaves_out_obstacles_above_every_layer(tmp_path):
    d = _print()
    d["obstacles"]["sources"][2]["z"] = [5000, 6000]
    s = _scene(d)
    assert kept(s)["circles"].tolist() == [True, True, False]
    assert summarize(s).left_out["circles"] == 1
    res = CliRunner().invoke(app, ["scene", "info", str(s.save(tmp_path / "p.yaml"))], env={"COLUMNS": "200"})
    assert res.exit_code == 0 and "left out by height (outside z [100, 700])" in res.output, res.output
    assert math.isclose(s.height_band()[1], 700.0)


def test_scene_copy_is_independent():
    s = _scene(_print())
    t = copy.deepcopy(s)
    assert t == s and t.print_structures()[0].id == "north"


def test_the_example_of_docs_formats_md_is_a_valid_print():
    text = (ROOT / "docs" / "formats.md").read_text()
    block = text[text.index("### Prints") :].split("```yaml\n", 1)[1].split("```", 1)[0]
    s = Scene.from_dict(yaml.safe_load(block))
    assert s.is_print() and [p.id for p in s.print_structures()] == ["north", "room", "s2"]
    assert s.print_options()["travel"] == {"clearance": 25.0, "lift": "when_needed", "lift_height": 40.0}
    # every key of the print section has a row in the table
    for key in PrintOptions.model_fields:
        assert f"`print.{key}" in text, key
    for key in ("clearance", "lift", "lift_height"):
        assert f"`print.travel.{key}`" in text, key
