"""Scene importers: the registry and the GeoJSON importer (hand-written GeoJSON)."""

from __future__ import annotations

import json

import beadpath as bp
import pytest
from beadpath.cli import app
from beadpath.errors import InvalidInputError
from beadpath.io import IMPORTERS, import_file, importer_for
from beadpath.io.geojson import parse_geojson, sniff_geojson
from typer.testing import CliRunner

runner = CliRunner()


def _feature(geometry, **props):
    return {"type": "Feature", "properties": props, "geometry": geometry}


def _square(x, y, side):
    return [[x, y], [x + side, y], [x + side, y + side], [x, y + side], [x, y]]


WORKSPACE = _feature({"type": "Polygon", "coordinates": [_square(100, 100, 800)]}, role="workspace")
HOLE = [_square(500, 300, 100), [[520, 320], [540, 320], [540, 340]]]
WALL = _feature({"type": "LineString", "coordinates": [[200, 200], [800, 800]]}, role="structure")


def _collection(*features):
    return {"type": "FeatureCollection", "features": list(features)}


SITE = _collection(
    WORKSPACE,
    WALL,
    {**_feature({"type": "Point", "coordinates": [300, 600]}, radius=15), "id": "tree-1"},
    _feature(
        {"type": "Polygon", "coordinates": [_square(500, 300, 100), [[520, 320], [540, 320], [540, 340]]]}
    ),
    _feature({"type": "MultiPoint", "coordinates": [[700, 250, 3.0], [250, 700]]}),
)


def test_geojson_parts_with_provenance_and_warnings():
    parts = parse_geojson(SITE, "site.geojson")
    assert parts.workspace == (100, 100, 900, 900)
    assert [s.kind for s in parts.structures] == ["open"]
    assert [o.kind for o in parts.obstacles] == ["circle", "polygon", "circle", "circle"]
    tree = parts.obstacles[0]
    assert tree.circle == (300, 600, 15) and tree.provenance.id == "tree-1"
    assert tree.provenance.item == "features[2]" and tree.provenance.format == "geojson"
    hole = parts.obstacles[1]
    assert len(hole.polygon) == 4 and "hole" in hole.provenance.note
    assert parts.obstacles[2].circle == (700, 250, 0)  # z ignored, default radius 0
    assert parts.warnings == [
        "features[3].geometry.coordinates: 1 hole(s) filled (the scene has no polygons with holes yet)"
    ]


def test_geojson_to_scene_moves_the_workspace_to_the_origin_and_plans():
    scene = parse_geojson(SITE, "site.geojson").to_scene(bead_width=20)
    assert (scene.workspace.width, scene.workspace.height) == (800, 800)
    assert scene.structure.vertices == [(100, 100), (700, 700)]
    assert scene.obstacles.circles[0] == (200, 500, 15)
    assert scene.meta["import"]["offset"] == [-100, -100] and scene.name == "site"
    assert bp.plan(scene, "astar").status == "exact"


def test_geojson_closed_structure_and_multipolygon():
    hexagon = [[400, 100], [700, 250], [700, 550], [400, 700], [100, 550], [100, 250], [400, 100]]
    data = _collection(
        _feature({"type": "Polygon", "coordinates": [_square(0, 0, 800)]}, role="workspace"),
        _feature({"type": "Polygon", "coordinates": [hexagon]}, role="structure"),
        _feature({"type": "MultiPolygon", "coordinates": [[_square(380, 380, 40)], [_square(10, 10, 20)]]}),
    )
    parts = parse_geojson(data)
    assert parts.structures[0].kind == "closed" and len(parts.structures[0].vertices) == 6
    assert len(parts.obstacles) == 2
    scene = parts.to_scene()
    assert scene.structure.closed and len(scene.obstacles.polygons) == 2


def _pt(coords, **props):
    return _feature({"type": "Point", "coordinates": coords}, **props)


HOLED = {"type": "Polygon", "coordinates": [_square(1, 1, 5), _square(2, 2, 1)]}


@pytest.mark.parametrize(
    ("feature", "needle"),
    [
        (_pt([1, 2], role="wall"), "features[2].properties.role = 'wall'"),
        (_pt([1, 2], radius=-5), "features[2].properties.radius = -5"),
        (_pt([1, "y"]), "features[2].geometry.coordinates[1] = 'y'"),
        (_pt([1, 2], radius=True), "features[2].properties.radius = True"),
        (_feature({"type": "LineString", "coordinates": [[1, 2], [3, 4]]}), "features[2].geometry.type"),
        (_feature({"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [0, 0]]]}), "geometry.coordinates[0]"),
        (WORKSPACE, "features[2].properties.role = 'workspace': a file has one workspace"),
        (_feature(HOLED, role="structure"), "features[2].geometry.coordinates = '2 rings'"),
        (_pt([1, 2], role="structure"), "features[2].geometry.type = 'Point'"),
        ({"type": "Point"}, "features[2].type = 'Point': must be 'Feature'"),
    ],
)
def test_geojson_errors_name_the_feature_and_field(feature, needle):
    with pytest.raises(InvalidInputError) as exc:
        parse_geojson(_collection(WORKSPACE, WALL, feature))
    assert needle in str(exc.value)


@pytest.mark.parametrize(
    ("data", "needle"),
    [([1, 2], "invalid GeoJSON = 'list'"), ({"type": "Topology"}, "invalid type = 'Topology'"),
     ({"type": "FeatureCollection"}, "invalid features = None")],
)  # fmt: skip
def test_geojson_errors_at_the_top(data, needle):
    with pytest.raises(InvalidInputError, match=needle.replace("(", r"\(")):
        parse_geojson(data)


def test_to_scene_needs_a_structure_and_grows_a_missing_workspace():
    # no workspace: the bounding box of everything, grown by the margin
    scene = parse_geojson(_collection(WALL)).to_scene(margin=50)
    assert (scene.workspace.width, scene.workspace.height) == (700, 700)
    assert scene.meta["import"]["offset"] == [-150, -150]
    with pytest.raises(InvalidInputError, match=r"invalid structure = 0: .* has 0 structure"):
        parse_geojson(_collection(WORKSPACE)).to_scene()
    outside = _feature({"type": "LineString", "coordinates": [[200, 200], [950, 800]]}, role="structure")
    with pytest.raises(InvalidInputError, match=r"structure.vertices\[1\]"):
        parse_geojson(_collection(WORKSPACE, outside)).to_scene()


def test_registry_by_suffix_content_and_name(tmp_path):
    assert "geojson" in IMPORTERS and list(IMPORTERS)[-2:] == ["las", "ply"]
    f = tmp_path / "site.json"  # no GeoJSON suffix: chosen by content
    f.write_text(json.dumps(SITE))
    assert importer_for(f).name == "geojson" and sniff_geojson(f.read_bytes())
    assert len(import_file(f).obstacles) == 4
    assert importer_for(tmp_path / "x.geojson").name == "geojson"
    other = tmp_path / "notes.txt"
    other.write_text("hello")
    with pytest.raises(InvalidInputError, match="not a known scene format"):
        importer_for(other)
    with pytest.raises(InvalidInputError, match="invalid format = 'dxf'"):
        importer_for(other, "dxf")
    bad = tmp_path / "bad.geojson"
    bad.write_text("{not json")
    with pytest.raises(InvalidInputError, match=r"invalid GeoJSON = .*bad.geojson.*: line 1"):
        import_file(bad)


def test_shapely_geometries_import():
    shapely = pytest.importorskip("shapely.geometry")
    ring = shapely.Polygon([(300, 300), (400, 300), (400, 400)], holes=[[(340, 320), (360, 320), (350, 340)]])
    data = _collection(WORKSPACE, WALL, _feature(shapely.mapping(ring)))
    data = json.loads(json.dumps(data))  # shapely gives tuples; GeoJSON text gives lists
    parts = parse_geojson(data)
    assert len(parts.obstacles[0].polygon) == 3 and parts.warnings


def test_cli_scene_import(tmp_path):
    src = tmp_path / "site.geojson"
    src.write_text(json.dumps(SITE))
    out = tmp_path / "scene.yaml"
    res = runner.invoke(app, ["scene", "import", str(src), "-o", str(out), "--bead-width", "10"])
    assert res.exit_code == 0, res.output
    assert "hole(s) filled" in res.output
    scene = bp.Scene.load(out)
    assert scene.bead_width == 10 and len(scene.obstacles.circles) == 3
    res = runner.invoke(app, ["scene", "import", str(src)])
    assert res.exit_code == 0 and "workspace:" in res.stdout
    src.write_text(json.dumps(_collection(WORKSPACE, WALL, _feature({"type": "Point", "coordinates": [1]}))))
    res = runner.invoke(app, ["scene", "import", str(src)])
    assert res.exit_code == 2 and "features[2].geometry.coordinates" in res.output
    assert "Traceback" not in res.output
