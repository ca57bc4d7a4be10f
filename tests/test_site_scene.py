"""Site scenes: the new obstacle lists and their rules, heights, several files merged."""

from __future__ import annotations

import base64
import json
import zlib

import beadpath as bp
import numpy as np
import pytest
from beadpath.cli import app
from beadpath.errors import InvalidInputError, SceneError
from beadpath.io.assemble import merge_parts
from beadpath.io.model import (
    ImportedObstacle,
    ImportedStructure,
    Provenance,
    Raster,
    SceneParts,
    ThickPolyline,
)
from beadpath.scene import Raster as SceneRaster
from typer.testing import CliRunner

runner = CliRunner()


def _scene(**obstacles):
    return {
        "workspace": {"width": 1000, "height": 1000},
        "bead_width": 20,
        "structure": {"kind": "open", "vertices": [[100, 500], [900, 500]]},
        "obstacles": obstacles,
    }


SQUARE = [[400, 400], [600, 400], [600, 600], [400, 600]]
HOLE = [[450, 450], [550, 450], [550, 550], [450, 550]]


def test_site_lists_round_trip_through_yaml_and_json(tmp_path):
    cells = np.zeros((3, 5), bool)
    cells[1, 2:4] = True
    data = _scene(
        regions=[{"outer": SQUARE, "holes": [HOLE]}],
        polylines=[{"points": [[100, 100], [300, 100], [300, 300]], "width": 30, "bulges": [0, 0.5]}],
        rasters=[SceneRaster.of(cells, 10, (700, 700), 0.1).model_dump()],
        sources=[{"kind": "regions", "first": 0, "file": "a.dxf", "layer": "WALLS", "z": [0, 2500]}],
    )
    scene = bp.Scene.from_dict(data)
    for suffix in (".yaml", ".json"):
        back = bp.Scene.load(scene.save(tmp_path / f"s{suffix}"))
        assert back.to_dict() == scene.to_dict()
        assert (back.obstacles.rasters[0].occupied() == cells).all()
    src = scene.obstacles.source_of("regions", 0)
    assert src is not None and src.label() == "a.dxf #None".replace(" #None", "") + " on layer WALLS"
    assert scene.obstacles.source_of("circles", 0) is None
    assert scene.obstacles.count() == 3


@pytest.mark.parametrize(
    ("obstacles", "needle"),
    [
        (
            {"regions": [{"outer": [[0, 0], [10, 10], [10, 0], [0, 10]]}]},
            r"obstacles\.regions\[0\].*Self-intersection",
        ),
        (
            {"regions": [{"outer": SQUARE, "holes": [[[0, 0], [10, 0], [10, 10]]]}]},
            r"obstacles\.regions\[0\].*holes lie inside",
        ),
        (
            {"polylines": [{"points": [[0, 0], [1, 1], [2, 0]], "width": 5, "bulges": [0.1]}]},
            r"bulges = 1 values.*one per segment \(2\)",
        ),
        ({"polylines": [{"points": [[0, 0], [1, 1]], "width": -5}]}, r"width"),
        (
            {"polylines": [{"points": [[0, 0], [1, 1]], "width": 1, "closed": True}]},
            r"closed polyline needs >= 3",
        ),
        (
            {"sources": [{"kind": "circles", "first": 0}]},
            r"obstacles\.sources\[0\] = circles\[0:1\]: the scene has 0 circles",
        ),
        (
            {"circles": [[1, 1, 1]], "sources": [{"kind": "circles", "first": 0, "z": [5, 1]}]},
            r"sources\[0\]\.z",
        ),
    ],
)
def test_bad_site_obstacles_are_named(obstacles, needle):
    with pytest.raises(SceneError, match=needle):
        bp.Scene.from_dict(_scene(**obstacles))


def _raster(cells: str, rows=4, cols=4):
    return _scene(rasters=[{"resolution": 10, "rows": rows, "cols": cols, "cells": cells}])


def test_bad_rasters_are_named_and_never_inflate():
    with pytest.raises(SceneError, match=r"cells = .*not base64 zlib"):
        bp.Scene.from_dict(_raster("not base64!"))
    short = base64.b64encode(zlib.compress(b"\x00")).decode()
    with pytest.raises(SceneError, match=r"needs 2 bytes"):
        bp.Scene.from_dict(_raster(short))
    # a bomb: 100 MB of zeros behind a claim of 16 cells; decompression stops at what they need
    bomb = base64.b64encode(zlib.compress(bytes(100_000_000), 9)).decode()
    with pytest.raises(SceneError, match=r"needs 2 bytes"):
        bp.Scene.from_dict(_raster(bomb))
    with pytest.raises(SceneError, match=r"at most 100,000,000 cells"):
        bp.Scene.from_dict(_raster(short, rows=100_000, cols=100_000))
    with pytest.raises(SceneError, match=r"non-empty 2-D"):
        SceneRaster.of(np.zeros((0, 3), bool), 10)


def test_heights_leave_out_the_obstacles_that_miss_the_band():
    # a beam at 3-4 m over the wall's path; the wall prints at 0-1 m
    data = _scene(
        polygons=[[[450, 300], [550, 300], [550, 700], [450, 700]]],
        sources=[{"kind": "polygons", "first": 0, "file": "model.ifc", "z": [3000, 4000]}],
    )
    free = bp.plan(
        bp.Scene.from_dict({**data, "structure": {**data["structure"], "z": [0, 1000]}}), "tangent"
    )
    assert free.status == "exact" and free.metrics["length"] == pytest.approx(800)
    blocked = bp.plan(
        bp.Scene.from_dict({**data, "structure": {**data["structure"], "z": [0, 3000]}}), "tangent"
    )
    assert blocked.status == "exact" and blocked.metrics["length"] > 800 + 1
    touching = bp.Scene.from_dict({**data, "structure": {**data["structure"], "z": [3000, 3010]}})
    assert len(touching.polygons_arrays()) == 1  # closed ranges: touching heights meet
    with pytest.raises(SceneError, match=r"structure\.z"):
        bp.Scene.from_dict({**data, "structure": {**data["structure"], "z": [10, 0]}})


def _prov(src, item="x", **kw):
    return Provenance(src, "test", item, **kw)


def _parts(src, dx=0.0, workspace=None, structure=True):
    p = SceneParts(source=src, format="test", workspace=workspace)
    p.obstacles += [
        ImportedObstacle("circle", (200 + dx, 200, 5), None, _prov(src, "pt")),
        ImportedObstacle("circle", (220 + dx, 200, 5), None, _prov(src, "pt")),
        ImportedObstacle(
            "region",
            None,
            tuple(map(tuple, SQUARE)),
            _prov(src, "slab", id="S1"),
            holes=(tuple(map(tuple, HOLE)),),
            z=(0, 200),
        ),
        ImportedObstacle(
            "polyline",
            None,
            None,
            _prov(src, "pipe"),
            polyline=ThickPolyline(((700, 100), (900, 300)), 40, (0.3,)),
        ),
        ImportedObstacle(
            "raster", None, None, _prov(src, "cells"), raster=Raster(np.eye(4, dtype=bool), 10, (100, 800))
        ),
    ]
    if structure:
        p.structures.append(ImportedStructure("open", ((50, 50), (950, 950)), _prov(src, "wall")))
    p.warnings.append("something skipped")
    return p


def test_parts_become_a_scene_with_sources_in_runs_and_the_offset():
    scene = _parts("a.test").to_scene(margin=20)
    o = scene.obstacles
    assert (len(o.circles), len(o.regions), len(o.polylines), len(o.rasters)) == (2, 1, 1, 1)
    # the bounds of everything, grown by the margin: the structure from x = 50, the arc
    # of the pipe (bulge 0.3 on a 283 mm chord, 20 mm half-width) from y = 100 - 62.4
    low_y = 100 - (20 + 0.3 * np.hypot(200, 200) / 2) - 20
    assert scene.meta["import"]["offset"] == [-30, pytest.approx(-low_y)]
    assert o.circles[0] == (170, pytest.approx(200 - low_y), 5)
    assert [(s.kind, s.first, s.count, s.item) for s in o.sources] == [
        ("circles", 0, 2, "pt"),
        ("regions", 0, 1, "slab"),
        ("polylines", 0, 1, "pipe"),
        ("rasters", 0, 1, "cells"),
    ]
    assert o.sources[1].z == (0, 200) and o.sources[1].id == "S1"
    assert o.rasters[0].origin == (70, pytest.approx(800 - low_y)) and o.polylines[0].bulges == [0.3]


def test_several_files_merge_into_one_scene():
    merged = merge_parts(
        [_parts("a.test", workspace=(0, 0, 1000, 1000)), _parts("b.test", dx=300, structure=False)]
    )
    assert merged.source == "a.test + b.test" and len(merged.obstacles) == 10
    assert merged.warnings == ["a.test: something skipped", "b.test: something skipped"]
    scene = merged.to_scene()
    assert scene.workspace.width == 1000 and len(scene.obstacles.circles) == 4
    assert {s.file for s in scene.obstacles.sources} == {"a.test", "b.test"}
    with pytest.raises(InvalidInputError, match="at least one file"):
        merge_parts([])
    with pytest.raises(
        InvalidInputError, match=r"invalid structure = 0: b.test has 0 structure\(s\): draw the wall"
    ):
        _parts("b.test", structure=False).to_scene()


def _geojson(tmp_path, name, features):
    f = tmp_path / name
    f.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    return f


def _feature(geometry, **props):
    return {"type": "Feature", "properties": props, "geometry": geometry}


def test_cli_imports_several_files_into_one_scene(tmp_path):
    plan = _geojson(
        tmp_path,
        "plan.geojson",
        [
            _feature(
                {"type": "Polygon", "coordinates": [[[0, 0], [1000, 0], [1000, 800], [0, 800], [0, 0]]]},
                role="workspace",
            ),
            _feature({"type": "LineString", "coordinates": [[100, 400], [900, 400]]}, role="structure"),
        ],
    )
    clutter = _geojson(
        tmp_path, "clutter.geojson", [_feature({"type": "Point", "coordinates": [500, 400]}, radius=30)]
    )
    out = tmp_path / "site.yaml"
    r = runner.invoke(app, ["scene", "import", str(plan), str(clutter), "-o", str(out), "--height", "0:1200"])
    assert r.exit_code == 0, r.output
    scene = bp.Scene.load(out)
    assert scene.obstacles.circles == [(500, 400, 30)] and scene.structure.z == (0, 1200)
    assert bp.Scene.from_file([plan, clutter]).to_dict()["obstacles"] == scene.to_dict()["obstacles"]
    assert bp.plan(scene, "tangent").status == "exact"
    # bad options: exit 2 naming them; the output is not written, an input never replaced
    for args, needle in [
        (["--height", "0-1200"], "invalid height = '0-1200': must read A:B"),
        (["--origin", "1,nan"], "invalid origin = '1,nan'"),
        (["--cell", "20"], "invalid cell = 20.0: no importer of these files (geojson) takes it"),
        (["--layers", "wall"], "invalid layers[0] = 'wall': must read ROLE=PATTERN"),
    ]:
        r = runner.invoke(app, ["scene", "import", str(plan), "-o", str(tmp_path / "bad.yaml"), *args])
        assert r.exit_code == 2 and needle in " ".join(r.output.split()), (args, r.output)
        assert not (tmp_path / "bad.yaml").exists()
    r = runner.invoke(app, ["scene", "import", str(plan), "-o", str(plan), "--force"])
    assert r.exit_code == 2 and plan.read_text().startswith('{"type"')
    r = runner.invoke(app, ["scene", "import", str(tmp_path / "missing.geojson")])
    assert r.exit_code == 2 and "missing.geojson" in r.output


def test_the_core_and_python_lowerings_plan_alike():
    # the core lowers the site kinds itself (ear clipping); Python's primitives (GEOS
    # triangles) are another set with the same union: tangent's optimum is the same
    cells = np.zeros((12, 20), bool)
    cells[3:9, 8:10] = True
    cells[2, 2:15] = True
    data = {
        "workspace": {"width": 3000, "height": 2000},
        "bead_width": 20,
        "structure": {"kind": "open", "vertices": [[100, 1000], [2900, 420]]},
        "obstacles": {
            "regions": [
                {
                    "outer": [[500, 500], [900, 500], [900, 1500], [500, 1500]],
                    "holes": [[[600, 600], [800, 600], [800, 1400], [600, 1400]]],
                }
            ],
            "polylines": [
                {"points": [[1200, 700], [1400, 1300], [1700, 900]], "width": 40, "bulges": [0.0, 0.6]}
            ],
            "rasters": [SceneRaster.of(cells, 60.0, (1800, 500), 0.3).model_dump()],
        },
    }
    site = bp.Scene.from_dict(data)
    prims = site.primitives()
    plain = bp.Scene.from_dict(
        {
            **data,
            "obstacles": {
                "circles": prims.circles.tolist(),
                "polygons": [p.tolist() for p in prims.polygons],
            },
        }
    )
    assert len(site.environment()) == len(plain.environment())
    a, b = bp.plan(site, "tangent"), bp.plan(plain, "tangent")
    assert a.status == b.status == "exact"
    assert a.metrics["length"] == pytest.approx(b.metrics["length"], rel=1e-9)
    assert a.metrics["length"] > 2860  # it does go round things


def test_a_scene_given_to_import_is_named_as_one(tmp_path):
    scene = bp.Scene.from_dict(_scene())
    path = scene.save(tmp_path / "scene.yaml")
    r = runner.invoke(app, ["scene", "import", str(path)])
    assert r.exit_code == 2 and "this is a beadpath scene already" in " ".join(r.output.split())


def test_dxf_holes_option_reaches_the_importer(tmp_path):
    ezdxf = pytest.importorskip("ezdxf")
    doc = ezdxf.new()
    doc.header["$INSUNITS"] = 4  # mm
    msp = doc.modelspace()
    msp.add_lwpolyline([(0, 0), (900, 0), (900, 600), (0, 600)], close=True, dxfattribs={"layer": "WALLS"})
    msp.add_lwpolyline(
        [(100, 100), (800, 100), (800, 500), (100, 500)], close=True, dxfattribs={"layer": "WALLS"}
    )
    msp.add_lwpolyline([(-200, 700), (1100, 700)], dxfattribs={"layer": "STRUCTURE"})
    f = tmp_path / "walls.dxf"
    doc.saveas(f)
    kinds = {}
    for holes in ("nested", "filled"):
        out = tmp_path / f"{holes}.yaml"
        r = runner.invoke(app, ["scene", "import", str(f), "--holes", holes, "-o", str(out)])
        assert r.exit_code == 0, r.output
        o = bp.Scene.load(out).obstacles
        kinds[holes] = (len(o.regions), len(o.polygons))
    assert kinds == {"nested": (1, 0), "filled": (0, 2)}


def test_messages_name_obstacles_by_their_scene_ids():
    # ids: circles 0-1, polygons 2, regions 3, polylines 4 (the pipe), rasters 5
    cells = np.ones((2, 2), bool)
    data = _scene(
        circles=[[50, 50, 5], [950, 950, 5]],
        polygons=[[[700, 700], [720, 700], [720, 720]]],
        regions=[{"outer": SQUARE, "holes": [HOLE]}],
        polylines=[{"points": [[100, 300], [100, 700]], "width": 40}],
        rasters=[SceneRaster.of(cells, 10, (800, 100)).model_dump()],
    )
    data["structure"]["vertices"] = [
        [100, 515],
        [900, 500],
    ]  # the first within 20 mm of the pipe's arc? no: of its band
    scene = bp.Scene.from_dict(data)
    r = bp.plan(scene, "tangent")
    why = r.legs[0].reason
    assert r.legs[0].cause == "vertex_in_clearance" and "from obstacle 4;" in why, why
    # a circle left out by its height: the core numbers fewer obstacles, the message does not
    data["obstacles"]["sources"] = [{"kind": "circles", "first": 0, "z": [5000, 6000]}]
    data["structure"]["z"] = [0, 1000]
    r = bp.plan(bp.Scene.from_dict(data), "tangent")
    assert "from obstacle 4;" in r.legs[0].reason, r.legs[0].reason
