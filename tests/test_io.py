"""Scene importers: the registry and the GeoJSON importer (GeoJSON by hand and by shapely)."""

from __future__ import annotations

import json
import sys

import beadpath as bp
import pytest
from beadpath.cli import app
from beadpath.errors import InvalidInputError, SiteFileError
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
    assert [o.kind for o in parts.obstacles] == ["circle", "region", "circle", "circle"]
    tree = parts.obstacles[0]
    assert tree.circle == (300, 600, 15) and tree.provenance.id == "tree-1"
    assert tree.provenance.item == "features[2]" and tree.provenance.format == "geojson"
    holed = parts.obstacles[1]  # the hole is kept (a region), its ring closed by shapely
    assert len(holed.polygon) == 4 and holed.holes == (((520, 320), (540, 320), (540, 340)),)
    assert parts.obstacles[2].circle == (700, 250, 0)  # z ignored, default radius 0
    assert parts.warnings == []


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
        (_pt([1, 2], role="wall"), "features[2]: invalid properties.role = 'wall'"),
        (_pt([1, 2], radius=-5), "features[2]: invalid properties.radius = -5"),
        (_pt([1, "y"]), "features[2]: invalid geometry.coordinates[1] = 'y'"),
        (_pt([1, 2], radius=True), "features[2]: invalid properties.radius = True"),
        (
            _feature({"type": "MultiLineString", "coordinates": [[[1, 2], [3, 4]]]}, role="structure"),
            "features[2]: invalid geometry.type = 'MultiLineString': a structure must be LineString, Polygon",
        ),
        (_feature({"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [0, 0]]]}), "geometry.coordinates[0]"),
        (WORKSPACE, "features[2]: invalid properties.role = 'workspace': a file has one workspace"),
        (_feature(HOLED, role="structure"), "features[2]: invalid geometry.coordinates = <2 rings>"),
        (_pt([1, 2], role="structure"), "features[2]: invalid geometry.type = 'Point'"),
        ({"type": "Point"}, "features[2]: invalid type = 'Point': must be 'Feature'"),
        (
            _feature({"type": "LineString", "coordinates": [[1, 2], [1, 2]]}),
            "features[2]: invalid geometry.coordinates = <a point>",
        ),
        (_pt([1, 2], z_min=5), "features[2]: invalid properties.z_max = None: give z_max"),
    ],
)
def test_geojson_errors_name_the_feature_and_field(feature, needle):
    with pytest.raises(SiteFileError) as exc:
        parse_geojson(_collection(WORKSPACE, WALL, feature))
    assert needle in str(exc.value)


@pytest.mark.parametrize(
    ("data", "needle"),
    [([1, 2], "invalid GeoJSON = <list>"), ({"type": "Topology"}, "invalid type = 'Topology'"),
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
    assert "geojson" in IMPORTERS
    f = tmp_path / "site.json"  # no GeoJSON suffix: chosen by content
    f.write_text(json.dumps(SITE))
    assert importer_for(f).name == "geojson" and sniff_geojson(f.read_bytes())
    assert len(import_file(f).obstacles) == 4
    assert importer_for(tmp_path / "x.geojson").name == "geojson"
    other = tmp_path / "notes.txt"
    other.write_text("hello")
    with pytest.raises(InvalidInputError, match="not a known scene format"):
        importer_for(other)
    with pytest.raises(InvalidInputError, match="invalid format = 'dwg'"):
        importer_for(other, "dwg")
    bad = tmp_path / "bad.geojson"
    bad.write_text("{not json")
    with pytest.raises(SiteFileError, match=r"bad.geojson: line 1: invalid JSON = unreadable"):
        import_file(bad)


def test_shapely_geometries_import():
    shapely = pytest.importorskip("shapely.geometry")
    ring = shapely.Polygon([(300, 300), (400, 300), (400, 400)], holes=[[(340, 320), (360, 320), (350, 340)]])
    data = _collection(WORKSPACE, WALL, _feature(shapely.mapping(ring)))
    data = json.loads(json.dumps(data))  # shapely gives tuples; GeoJSON text gives lists
    parts = parse_geojson(data)
    assert len(parts.obstacles[0].polygon) == 3 and len(parts.obstacles[0].holes) == 1
    assert parts.obstacles[0].kind == "region" and parts.warnings == []


def test_cli_scene_import(tmp_path):
    src = tmp_path / "site.geojson"
    src.write_text(json.dumps(SITE))
    out = tmp_path / "scene.yaml"
    res = runner.invoke(app, ["scene", "import", str(src), "-o", str(out), "--bead-width", "10"])
    assert res.exit_code == 0, res.output
    scene = bp.Scene.load(out)
    assert scene.bead_width == 10 and len(scene.obstacles.circles) == 3
    res = runner.invoke(app, ["scene", "import", str(src)])
    assert res.exit_code == 0 and "workspace:" in res.stdout
    src.write_text(json.dumps(_collection(WORKSPACE, WALL, _feature({"type": "Point", "coordinates": [1]}))))
    res = runner.invoke(app, ["scene", "import", str(src)])
    assert res.exit_code == 2 and "features[2]: invalid geometry.coordinates" in res.output
    assert "Traceback" not in res.output


# ---- GeoJSON written by shapely ------------------------------------------------------------

sg = pytest.importorskip("shapely.geometry")


def _shapely_feature(geom, **props):
    return {"type": "Feature", "properties": props, "geometry": json.loads(json.dumps(sg.mapping(geom)))}


SHED = sg.Polygon(
    [(0, 0), (4000, 0), (4000, 3000), (0, 3000)],
    holes=[[(1000, 1000), (3000, 1000), (3000, 2000), (1000, 2000)]],
)
FENCE = sg.LineString([(-500, -500), (5000, -500), (5000, 4000)])
TREES = sg.MultiPoint([(6000, 1000), (6000, 2500)])


def _yard(**extra):
    return _collection(
        _shapely_feature(SHED, layer="shed", z_min=0, z_max=2400),
        _shapely_feature(FENCE, layer="fence", width=60, height=1200),
        _shapely_feature(TREES, layer="trees", radius=300),
        _shapely_feature(sg.LineString([(500, 3500), (3500, 3500)]), role="structure"),
        _shapely_feature(sg.box(-1000, -1000, 7000, 5000), layer="site-boundary"),
        *extra.get("more", ()),
    )


def test_geojson_by_shapely_regions_lines_points_heights_layers():
    parts = parse_geojson(_yard(), "yard.geojson")
    assert parts.workspace == (-1000, -1000, 7000, 5000)  # the layer "site-boundary": the default patterns
    assert [o.kind for o in parts.obstacles] == ["region", "polyline", "circle", "circle"]
    shed, fence, t1, _ = parts.obstacles
    got = sg.Polygon(shed.polygon, shed.holes)
    assert got.symmetric_difference(SHED).area == 0 and got.area == 4000 * 3000 - 2000 * 1000
    assert shed.z == (0, 2400) and shed.provenance.layer == "shed" and shed.provenance.item == "features[0]"
    line = fence.polyline
    assert (
        line.points == tuple(FENCE.coords) and line.width == 60 and not line.closed and fence.z == (0, 1200)
    )
    assert t1.circle == (6000, 1000, 300) and t1.z is None
    assert [s.kind for s in parts.structures] == ["open"] and parts.warnings == []
    # layers: the user's patterns first (trees ignored, the fence a structure)
    parts = parse_geojson(_yard(), layers=["ignore=tree*", "structure=fence"])
    assert [o.kind for o in parts.obstacles] == ["region"] and len(parts.structures) == 2


def test_geojson_units_origin_band_and_line_width():
    ring = sg.LinearRing([(0, 0), (2, 0), (2, 1)])
    more = [
        _shapely_feature(sg.LineString(ring.coords)),
        _shapely_feature(sg.MultiLineString([[(0, 0), (1, 1)], [(2, 2), (3, 3)]])),
    ]
    parts = parse_geojson(
        _yard(more=more), units="m", origin=(-1000, -1000), line_width=25, height=(1.5e6, 3e6)
    )
    assert parts.workspace == (0, 0, 8_000_000, 6_000_000)
    kinds = [o.kind for o in parts.obstacles]
    assert kinds == [
        "region",
        "circle",
        "circle",
        "polyline",
        "polyline",
        "polyline",
    ]  # the fence is below the band
    assert parts.warnings == ["features[1]: z 0..1.2e+06 mm outside the band 1.5e+06..3e+06, skipped"]
    shed = parts.obstacles[0]
    assert shed.z == (0, 2_400_000) and shed.polygon[0] == (1_000_000, 1_000_000)
    assert parts.obstacles[1].circle == (7_000_000, 2_000_000, 300_000)  # radius in the file's unit too
    closed = parts.obstacles[3].polyline
    assert closed.closed and len(closed.points) == 3 and closed.width == 25  # line_width is in mm
    assert [len(o.polyline.points) for o in parts.obstacles[4:]] == [2, 2]
    no_width = parse_geojson(_collection(_shapely_feature(sg.LineString([(0, 0), (5, 5)]))))
    assert no_width.obstacles[0].polyline.width == 0 and "the line itself" in no_width.warnings[0]


@pytest.mark.parametrize(
    ("geom", "needle"),
    [
        (sg.Polygon([(0, 0), (10, 10), (10, 0), (0, 10)]), "Self-intersection"),
        (
            sg.Polygon([(0, 0), (10, 0), (10, 10), (0, 10)], holes=[[(20, 20), (30, 20), (30, 30)]]),
            "Hole lies outside shell",
        ),
        (
            sg.MultiPolygon([sg.box(0, 0, 1, 1), sg.Polygon([(5, 5), (9, 9), (9, 5), (5, 9)])]),
            "geometry.coordinates[1] = <Self-intersection",
        ),
    ],
)
def test_geojson_invalid_polygons_name_the_feature_and_the_fix(geom, needle):
    with pytest.raises(SiteFileError) as exc:
        parse_geojson(_collection(WORKSPACE, _shapely_feature(geom)), "bad.geojson")
    text = str(exc.value)
    assert text.startswith("bad.geojson: features[1]: invalid geometry.coordinates") and needle in text
    assert "each ring must be simple" in text


def test_geojson_projected_crs_from_the_legacy_member_and_the_option():
    pyproj = pytest.importorskip("pyproj")
    data = _collection(_shapely_feature(sg.box(500_000, 5_300_000, 500_010, 5_300_020)))
    data["crs"] = {
        "type": "name",
        "properties": {"name": "urn:ogc:def:crs:EPSG::25832"},
    }  # ETRS89 / UTM 32N, m
    parts = parse_geojson(data)
    assert sg.Polygon(parts.obstacles[0].polygon).equals(sg.box(5e8, 5.3e9, 5.0001e8, 5.30002e9))
    assert parts.obstacles[0].provenance.note == "coordinates of ETRS89 / UTM zone 32N"
    # US survey feet (NY Long Island): 1200/3937 m per foot
    parts = parse_geojson(data, crs="EPSG:2263", origin=(500_000, 5_300_000))
    xmin, ymin, xmax, ymax = sg.Polygon(parts.obstacles[0].polygon).bounds
    assert (xmin, ymin) == (0, 0) and xmax == pytest.approx(10 * 1200 / 3937 * 1000, rel=1e-12)
    assert ymax == pytest.approx(2 * xmax)
    assert pyproj.CRS.from_epsg(2263).is_projected
    with pytest.raises(InvalidInputError, match="invalid crs = 'EPSG:999999'"):
        parse_geojson(data, crs="EPSG:999999")
    data["crs"] = {"type": "name", "properties": {"name": "urn:nowhere:42"}}
    with pytest.raises(SiteFileError, match=r"crs: invalid properties.name = 'urn:nowhere:42'"):
        parse_geojson(data, "x.geojson")


def test_geojson_geographic_coordinates_project_to_metres():
    pyproj = pytest.importorskip("pyproj")
    lon, lat = 11.5755, 48.1374  # Munich
    d = 0.0005  # degrees
    square = sg.box(lon, lat, lon + d, lat + d)
    tree = sg.Point(lon + d / 2, lat + d / 2)
    data = _collection(_shapely_feature(square), _shapely_feature(tree, radius=2))  # radius in metres
    for opts in ({"crs": "EPSG:4326"}, {"crs": "OGC:CRS84"}, {"crs": 4326}):
        parts = parse_geojson(data, origin=(lon, lat), **opts)
        got = sg.Polygon(parts.obstacles[0].polygon)
        # the geodesic area of the square (pyproj.Geod, on the ellipsoid) vs the UTM one: within 0.1 %
        geod_area = abs(pyproj.Geod(ellps="WGS84").geometry_area_perimeter(square)[0]) * 1e6
        assert got.area == pytest.approx(geod_area, rel=1e-3)
        assert min(sg.Point(c).distance(sg.Point(0, 0)) for c in got.exterior.coords) < 1e-3  # origin at 0
        x, y, r = parts.obstacles[1].circle
        assert r == 2000 and (x, y) == pytest.approx(got.centroid.coords[0], abs=1)
        assert "to WGS 84 / UTM zone 32N" in parts.obstacles[0].provenance.note
    data["crs"] = {"type": "name", "properties": {"name": "urn:ogc:def:crs:OGC:1.3:CRS84"}}
    parts = parse_geojson(data, to_crs="EPSG:25832")  # a given metric CRS
    east = parts.obstacles[0].polygon[0][0]
    assert 6.9e8 < east < 7.0e8  # about 690 km east (UTM 32N false easting 500 km + 90 km)
    with pytest.raises(InvalidInputError, match="invalid to_crs = 'EPSG:4326': must be a projected"):
        parse_geojson(data, to_crs="EPSG:4326")


def test_geojson_lonlat_without_crs_is_plane_with_a_warning():
    data = _collection(_shapely_feature(sg.box(11.57, 48.13, 11.58, 48.14)))
    parts = parse_geojson(data)
    assert parts.obstacles[0].polygon[0][0] in (11.57, 11.58) and "crs='EPSG:4326'" in parts.warnings[0]
    assert parse_geojson(_collection(_shapely_feature(sg.box(0, 0, 50, 40)))).warnings == []


def test_geojson_without_pyproj(monkeypatch):
    monkeypatch.setitem(sys.modules, "pyproj", None)
    data = _collection(_shapely_feature(sg.box(11.57, 48.13, 11.58, 48.14)))
    with pytest.raises(InvalidInputError, match=r"pip install 'beadpath\[geo\]'"):
        parse_geojson(data, crs="EPSG:4326")
    assert len(parse_geojson(data, units="m").obstacles) == 1  # plane data needs no pyproj


@pytest.mark.parametrize(
    ("opts", "field"),
    [({"units": "furlong"}, "units"), ({"origin": (1,)}, "origin"), ({"height": (5, 1)}, "height"),
     ({"line_width": -1}, "line_width"), ({"layers": ["tree"]}, r"layers\[0\]")],
)  # fmt: skip
def test_geojson_bad_options(opts, field):
    with pytest.raises(InvalidInputError, match=f"invalid {field} = "):
        parse_geojson(_yard(), **opts)


def test_geojson_files_bad_and_good(tmp_path):
    f = tmp_path / "yard.geojson"
    f.write_text(json.dumps(_yard()))
    parts = import_file(f, layers=["ignore=trees"], units="cm")
    assert len(parts.obstacles) == 2 and parts.source == str(f)
    f.write_text(json.dumps(_yard())[:200])
    with pytest.raises(SiteFileError, match=r"yard.geojson: line 1: invalid JSON = unreadable"):
        import_file(f)
    f.write_bytes(b"\xff\xfe{")
    with pytest.raises(SiteFileError, match="cannot read"):
        import_file(f)


def test_plan_on_the_imported_yard_keeps_the_clearance_of_the_written_shapes():
    """The yard in UTM metres (legacy crs member): planned with tangent and astar, checked
    with shapely against the shapes the file was written with (in mm)."""
    pytest.importorskip("pyproj")
    from shapely import affinity
    from shapely_clearance import least_clearance

    tree = sg.Point(2000, 3500)  # on the straight structure leg: the path goes round it
    data = _yard(more=[_shapely_feature(tree, layer="trees", radius=300)])

    def to_utm(geom):  # mm -> UTM 32N metres, around a real corner
        return affinity.translate(affinity.scale(geom, 0.001, 0.001, origin=(0, 0)), 691_000, 5_335_000)

    for f in data["features"]:
        g = to_utm(sg.shape(f["geometry"]))
        f["geometry"] = json.loads(json.dumps(sg.mapping(g)))
        for key in ("radius", "width", "z_max", "height"):
            if key in f["properties"]:
                f["properties"][key] /= 1000
    data["crs"] = {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::25832"}}
    parts = parse_geojson(data, "yard.geojson", origin=(691_000, 5_335_000))
    assert parts.workspace == pytest.approx((-1000, -1000, 7000, 5000))
    scene = parts.to_scene(bead_width=40, clearance=30)
    points = [(sg.Point(6000, 1000), 300), (sg.Point(6000, 2500), 300), (tree, 300)]
    originals = [(SHED, 0), (FENCE, 30), *points]
    for planner in ("tangent", "astar"):
        res = bp.plan(scene, planner=planner)
        assert res.status == "exact", (planner, [leg.reason for leg in res.legs])
        assert least_clearance(res, scene, originals) >= 30 - 1e-6, planner
    assert res.metrics["length"] > 3000 + 1  # not the straight leg through the tree


def test_geojson_empty_collection_and_every_feature_ignored():
    empty = parse_geojson(_collection())
    assert empty.obstacles == [] and empty.structures == [] and empty.workspace is None
    with pytest.raises(InvalidInputError, match="has 0 structure"):
        empty.to_scene()
    parts = parse_geojson(_yard(), layers=["ignore=*"])
    assert parts.obstacles == [] and len(parts.structures) == 1  # the role property still counts


def test_the_shipped_example_yard_imports_and_plans():
    pytest.importorskip("pyproj")
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "sites" / "geojson-yard" / "yard.geojson"
    parts = import_file(path)
    assert [o.kind for o in parts.obstacles] == ["region", "circle", "circle", "circle", "polyline"]
    assert parts.workspace == (691_000_000, 5_335_000_000, 691_020_000, 5_335_012_000)
    res = bp.plan(parts.to_scene(bead_width=40, clearance=30), planner="tangent")
    assert res.status == "exact" and res.metrics["min_clearance"] >= 30 - 1e-6
