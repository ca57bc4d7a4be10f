"""The point-cloud importers: LAS/LAZ scans written with laspy, PLY written with trimesh."""

from __future__ import annotations

import itertools
import math
import struct
import sys

import laspy
import numpy as np
import pyproj
import pytest
import trimesh
from beadpath.errors import InvalidInputError, SiteFileError
from beadpath.io import cloud, import_file, importer_for
from beadpath.io.cloud import load_las, load_ply, read_ply, sniff_las, sniff_ply


def write_las(path, xyz_m, *, scale=0.001, offset=(0.0, 0.0, 0.0), crs=None, version="1.2", fmt=0):
    """A LAS (or LAZ, by suffix) file of the points ``xyz_m`` (metres), written by laspy."""
    header = laspy.LasHeader(point_format=fmt, version=version)
    header.scales = np.array([scale] * 3)
    header.offsets = np.array(offset)
    if crs is not None:
        header.add_crs(pyproj.CRS(crs))
    las = laspy.LasData(header)
    xyz = np.asarray(xyz_m, dtype=float).reshape(-1, 3)
    las.x, las.y, las.z = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    las.write(path)
    return path


def raster_of(parts):
    (obs,) = parts.obstacles
    assert obs.kind == "raster"
    return obs


def occupied(obs):
    """The occupied cells as a set of (x, y) cell corners (mm)."""
    r = obs.raster
    rows, cols = np.nonzero(r.cells)
    return {
        (r.origin[0] + c * r.resolution, r.origin[1] + j * r.resolution)
        for j, c in zip(rows, cols, strict=True)
    }


# points in metres: a floor (z = 0), posts in the band, one point below and one above the band
FLOOR = [(x / 10, y / 10, 0.0) for x in range(11) for y in range(6)]


def test_las_cells_band_and_workspace(tmp_path):
    pts = [
        *FLOOR,
        (0.205, 0.105, 0.5),  # cell (200, 100)
        (0.04, 0.3, 1.0),  # exactly on the edge x = 40: cell (40, 300)
        (0.5, 0.5, 0.05),  # exactly at the band's bottom: in
        (0.7, 0.5, 3.0),  # exactly at the band's top: in
        (0.9, 0.5, 0.049),  # 1 mm below the band: out
        (0.9, 0.3, 3.001),  # 1 mm above: out
    ]
    parts = load_las(write_las(tmp_path / "scan.las", pts), ground=0.0)
    obs = raster_of(parts)
    assert occupied(obs) == {(200.0, 100.0), (40.0, 300.0), (500.0, 500.0), (700.0, 500.0)}
    assert obs.z == (50.0, 3000.0) and obs.provenance.format == "las"
    assert obs.raster.resolution == 20.0 and obs.raster.yaw == 0.0
    assert parts.workspace == (0.0, 0.0, 1000.0, 500.0)
    assert any("taken as metres" in w for w in parts.warnings)
    assert "4 of 72 points in the band z = 50..3000 mm" in obs.provenance.note


def test_the_raster_covers_every_point_of_the_band(tmp_path):
    rng = np.random.default_rng(7)
    pts = np.column_stack([rng.uniform(-3, 5, 5000), rng.uniform(10, 12, 5000), rng.uniform(0, 1, 5000)])
    pts = np.round(pts, 3)
    obs = raster_of(load_las(write_las(tmp_path / "r.las", pts), ground=0.0, cell=37.5, height=(100, 600)))
    r = obs.raster
    mm = pts * 1000
    band = mm[(mm[:, 2] >= 100) & (mm[:, 2] <= 600)]
    # every band point lies in the closed square of an occupied cell; every occupied cell holds one
    i = (band[:, 0] - r.origin[0]) / r.resolution
    j = (band[:, 1] - r.origin[1]) / r.resolution
    assert i.min() >= 0 and j.min() >= 0 and i.max() <= r.cells.shape[1] and j.max() <= r.cells.shape[0]
    hit = np.zeros_like(r.cells)
    hit[np.floor(j).astype(int), np.floor(i).astype(int)] = True
    assert (hit == r.cells).all()
    assert r.origin[0] % 37.5 == 0 and r.origin[1] % 37.5 == 0


def test_ground_is_estimated_from_a_low_percentile(tmp_path):
    rng = np.random.default_rng(1)
    floor = np.column_stack([rng.uniform(0, 2, 2000), rng.uniform(0, 2, 2000), np.full(2000, 0.3)])
    below = [(1.0, 1.0, 0.1)] * 5  # stray points under the floor: fewer than 1 %
    post = [(0.5, 0.5, 0.36), (0.5, 0.5, 0.34)]  # 60 mm and 40 mm above the floor
    parts = load_las(write_las(tmp_path / "g.las", np.vstack([floor, below, post])))
    obs = raster_of(parts)
    assert obs.z == (50.0, 3000.0) and occupied(obs) == {(500.0, 500.0)}  # above the ground
    assert "z = 350..3300 mm (ground 300 mm, estimated)" in obs.provenance.note
    assert any("ground estimated at z = 300.0 mm" in w for w in parts.warnings)
    assert "estimated" in obs.provenance.note


def test_min_cluster_removes_small_8_connected_clusters(tmp_path):
    chair = [(1.0 + dx * 0.02, 1.0 + dy * 0.02, 0.2) for dx in range(2) for dy in range(2)]  # 4 cells
    diagonal = [(2.0, 2.0, 0.2), (2.02, 2.02, 0.2)]  # 2 cells touching at a corner
    noise = [(3.0, 0.5, 0.2)]
    path = write_las(tmp_path / "c.las", [*FLOOR, *chair, *diagonal, *noise])
    keep_all = raster_of(load_las(path, ground=0))
    assert len(occupied(keep_all)) == 7
    parts = load_las(path, ground=0, min_cluster=2)
    assert occupied(raster_of(parts)) == occupied(keep_all) - {(3000.0, 500.0)}
    assert any("1 clusters (1 cells) of fewer than 2 cells removed" in w for w in parts.warnings)
    assert len(occupied(raster_of(load_las(path, ground=0, min_cluster=3)))) == 4
    parts = load_las(path, ground=0, min_cluster=5)
    assert parts.obstacles == [] and any("no occupied cell is left" in w for w in parts.warnings)


def test_las_units_from_the_crs_and_the_units_option(tmp_path):
    path = write_las(tmp_path / "ft.las", [(10.0, 20.0, 0.0), (10.0, 20.0, 1.0)], scale=0.01, crs="EPSG:2263")
    parts = load_las(path, ground=0.0, cell=100)
    us_ft = 1200 / 3937 * 1000
    assert parts.workspace == pytest.approx((10 * us_ft, 20 * us_ft, 10 * us_ft, 20 * us_ft))
    assert raster_of(parts).z == (50.0, 3000.0)
    assert not any("metres" in w for w in parts.warnings)
    assert load_las(path, ground=0.0, units="ft").workspace == pytest.approx((3048.0, 6096.0, 3048.0, 6096.0))
    metric = write_las(tmp_path / "m.las", [(1, 2, 0), (1, 2, 1)], crs="EPSG:25832", version="1.4", fmt=6)
    parts = load_las(metric, ground=0.0)
    assert parts.workspace == (1000.0, 2000.0, 1000.0, 2000.0) and parts.warnings == []
    assert not any("metres" in w for w in parts.warnings)


def test_geographic_crs_is_refused(tmp_path):
    path = write_las(tmp_path / "geo.las", [(8.5, 47.3, 400.0)], scale=1e-6, crs="EPSG:4326")
    with pytest.raises(SiteFileError, match=r"geo\.las: CRS: invalid crs = .*reproject"):
        load_las(path)


def test_laz_and_origin(tmp_path):
    pts = [(x + 500000, y + 4000000, z) for x, y, z in [*FLOOR, (0.205, 0.105, 0.5)]]
    path = write_las(tmp_path / "scan.laz", pts, offset=(500000.0, 4000000.0, 0.0))
    assert importer_for(path).name == "las"
    parts = import_file(path, ground=0.0, origin=(500000, 4000000))
    assert occupied(raster_of(parts)) == {(200.0, 100.0)} and parts.workspace == (0.0, 0.0, 1000.0, 500.0)


# -- PLY ----------------------------------------------------------------------------------

PLY_POINTS = np.array(
    [[0, 0, 0], [1000, 600, 0], [205, 105, 500], [40, 300, 50], [700, 500, 3000], [900, 500, 3001]]
)
PLY_CELLS = {(200.0, 100.0), (40.0, 300.0), (700.0, 500.0)}


@pytest.mark.parametrize("encoding", ["binary", "ascii"])
def test_ply_written_by_trimesh(tmp_path, encoding):
    path = tmp_path / f"scan-{encoding}.ply"
    path.write_bytes(trimesh.PointCloud(PLY_POINTS).export(file_type="ply", encoding=encoding))
    assert importer_for(path).name == "ply" and sniff_ply(path.read_bytes()[:16])
    parts = load_ply(path, units="mm", ground=0)
    assert occupied(raster_of(parts)) == PLY_CELLS and parts.workspace == (0.0, 0.0, 1000.0, 600.0)
    assert not any("metres" in w for w in parts.warnings)
    metres = load_ply(path, ground=0, height=(50_000, 3_000_000), cell=20_000)
    assert any("taken as metres" in w for w in metres.warnings)
    assert occupied(raster_of(metres)) == {
        (200_000.0, 100_000.0),
        (40_000.0, 300_000.0),
        (700_000.0, 500_000.0),
    }


def test_ply_mesh_faces_are_skipped_with_a_warning(tmp_path):
    mesh = trimesh.creation.box(extents=(400, 200, 300))
    mesh.apply_translation((1000, 1000, 150))
    path = tmp_path / "box.ply"
    path.write_bytes(mesh.export(file_type="ply"))
    parts = load_ply(path, units="mm", ground=0, height=(0, 300), cell=100)
    assert occupied(raster_of(parts)) == {(800.0, 900.0), (800.0, 1100.0), (1200.0, 900.0), (1200.0, 1100.0)}
    assert any("12 face" in w and "only the vertices" in w for w in parts.warnings)


def test_ply_big_endian_other_properties_and_elements(tmp_path):
    dtype = np.dtype([("red", "u1"), ("z", ">f8"), ("x", ">i4"), ("y", ">f4"), ("intensity", ">u2")])
    rec = np.zeros(3, dtype=dtype)
    rec["x"], rec["y"], rec["z"], rec["red"] = [0, 205, 990], [0, 105, 990], [0, 500, 10], 7
    head = (
        "ply\nformat binary_big_endian 1.0\n"
        "element camera 2\nproperty list uchar float view\nproperty int id\n"
        "element vertex 3\nproperty uchar red\nproperty double z\nproperty int x\nproperty float y\n"
        "property ushort intensity\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"
    )
    camera = struct.pack(">B2fi", 2, 1.0, 2.0, 5) + struct.pack(">B3fi", 3, 1.0, 2.0, 3.0, 6)
    path = tmp_path / "be.ply"
    path.write_bytes(head.encode() + camera + rec.tobytes())
    pts, others = read_ply(path)
    assert pts.tolist() == [[0, 0, 0], [205, 105, 500], [990, 990, 10]] and others == ["2 camera"]
    assert occupied(raster_of(load_ply(path, units="mm", ground=0))) == {(200.0, 100.0)}
    text = (
        "ply\nformat ascii 1.0\nelement note 1\nproperty list uchar int v\nelement vertex 2\n"
        "property float z\nproperty float y\nproperty float x\nend_header\n3 1 2 3\n1 2 3\n4 5 6\n"
    )
    (tmp_path / "a.ply").write_text(text)
    assert read_ply(tmp_path / "a.ply")[0].tolist() == [[3, 2, 1], [6, 5, 4]]


# -- bad files (issue 15 part 10) -----------------------------------------------------------


def test_no_points_in_the_band(tmp_path):
    path = write_las(tmp_path / "flat.las", FLOOR)
    with pytest.raises(
        SiteFileError, match=r"flat\.las: points: invalid height = \(50, 3000\): no point of the 66"
    ) as e:
        load_las(path, ground=0.0)
    assert "change height or ground" in str(e.value) and e.value.source == str(path)


def test_absurd_extent_names_the_bounds_and_the_cell(tmp_path):
    path = write_las(tmp_path / "far.las", [(0, 0, 1), (2_000_000, 1, 1)], scale=0.01)
    with pytest.raises(
        SiteFileError, match=r"far\.las: points: invalid cell = 1: .*x 0\.\.2e\+09.* over the limit"
    ):
        load_las(path, ground=0.0, cell=1)


def test_corrupt_and_truncated_las(tmp_path):
    path = write_las(tmp_path / "ok.las", FLOOR)
    data = path.read_bytes()
    (tmp_path / "cut.las").write_bytes(data[: len(data) - 100])
    with pytest.raises(
        SiteFileError, match=r"cut\.las: points: invalid point_count = 66: the file ends after 61 points"
    ):
        load_las(tmp_path / "cut.las")
    (tmp_path / "junk.las").write_bytes(b"LASF" + bytes(range(256)) * 2)
    with pytest.raises(
        SiteFileError, match=r"junk\.las: header: invalid version = 20\.21: must be 1\.0 to 1\.4"
    ):
        load_las(tmp_path / "junk.las")
    for name, at, value, needle in [
        ("vlrs.las", 100, struct.pack("<I", 4_000_000_000), "invalid number_of_vlrs = 4,000,000,000"),
        ("format.las", 104, bytes([50]), "invalid point_format = 50: must be 0 to 10"),
        ("offset.las", 96, struct.pack("<I", 10**9), "invalid offset_to_point_data = 1000000000"),
    ]:
        broken = bytearray(data)
        broken[at : at + len(value)] = value
        (tmp_path / name).write_bytes(bytes(broken))
        with pytest.raises(SiteFileError, match=name.replace(".", r"\.") + ": header: " + needle):
            load_las(tmp_path / name)
    nan = bytearray(data)
    nan[131:139] = struct.pack("<d", float("nan"))  # the x scale factor
    (tmp_path / "nan.las").write_bytes(bytes(nan))
    with pytest.raises(SiteFileError, match=r"nan\.las: header: invalid scales"):
        load_las(tmp_path / "nan.las")
    laz = write_las(tmp_path / "ok.laz", np.random.default_rng(0).uniform(0, 1, (5000, 3)))
    data = laz.read_bytes()
    (tmp_path / "cut.laz").write_bytes(data[: len(data) // 2])
    # its chunk table (at the end) is cut off: refused before lazrs reads a chunk
    with pytest.raises(SiteFileError, match=r"cut\.laz: header: invalid chunk_table_offset = \d+: must be"):
        load_las(tmp_path / "cut.laz")


def test_empty_cloud(tmp_path):
    path = write_las(tmp_path / "empty.las", np.zeros((0, 3)))
    with pytest.raises(
        SiteFileError, match=r"empty\.las: points: invalid points = 0: the file holds no points"
    ):
        load_las(path)


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_ply_non_finite_coordinates(tmp_path, bad):
    pts = PLY_POINTS.astype(float)
    pts[3, 1] = bad
    path = tmp_path / "bad.ply"
    path.write_bytes(trimesh.PointCloud(pts).export(file_type="ply"))
    with pytest.raises(
        SiteFileError, match=rf"bad\.ply: vertex 3: invalid y = {bad!r}: every coordinate must be finite"
    ):
        load_ply(path, units="mm")


def test_truncated_ply(tmp_path):
    binary = trimesh.PointCloud(PLY_POINTS).export(file_type="ply")
    (tmp_path / "b.ply").write_bytes(binary[:-10])
    with pytest.raises(
        SiteFileError, match=r"b\.ply: vertex 5: invalid element vertex = 6: the file ends after 5 vertices"
    ):
        load_ply(tmp_path / "b.ply")
    ascii_ = trimesh.PointCloud(PLY_POINTS).export(file_type="ply", encoding="ascii")
    (tmp_path / "a.ply").write_bytes(ascii_[: ascii_.rindex(b"\n", 0, len(ascii_) - 1) + 1])
    with pytest.raises(SiteFileError, match=r"a\.ply: vertex 5: .*the file ends after 5 vertices"):
        load_ply(tmp_path / "a.ply")
    (tmp_path / "h.ply").write_bytes(binary[:40])
    with pytest.raises(SiteFileError, match=r"h\.ply: header: invalid end_header = missing"):
        load_ply(tmp_path / "h.ply")
    (tmp_path / "w.ply").write_bytes(ascii_.replace(b"205.", b"abc.", 1))
    with pytest.raises(SiteFileError, match=r"w\.ply: vertex 2: invalid values = .*must be numbers"):
        load_ply(tmp_path / "w.ply")


@pytest.mark.parametrize(
    ("header", "needle"),
    [
        (
            "format ascii 1.0\nelement face 1\nproperty list uchar int v\n",
            "invalid element = vertex: missing",
        ),
        (
            "format ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n",
            "invalid vertex property = z",
        ),
        ("format binary_middle_endian 1.0\n", "invalid format"),
        ("format ascii 1.0\nelement vertex 1\nproperty quad x\n", "invalid property"),
        ("element vertex 1\nproperty float x\n", "invalid format = missing"),
        ("format ascii 1.0\nelement vertex many\n", "invalid element"),
    ],
)
def test_bad_ply_headers(tmp_path, header, needle):
    (tmp_path / "x.ply").write_bytes(f"ply\n{header}end_header\n1 2 3\n".encode())
    with pytest.raises(SiteFileError, match=r"x\.ply: header( line \d+)?: " + needle):
        load_ply(tmp_path / "x.ply")


def test_sniffers():
    assert sniff_las(b"LASF\x00\x00") and not sniff_las(b"ply\n")
    assert sniff_ply(b"ply\nformat ascii 1.0\n") and not sniff_ply(b"plyx")


@pytest.mark.parametrize(
    ("options", "field"),
    [
        ({"cell": 0}, "cell"),
        ({"cell": float("nan")}, "cell"),
        ({"height": (3000, 50)}, "height"),
        ({"height": 50}, "height"),
        ({"ground": "low"}, "ground"),
        ({"min_cluster": 0}, "min_cluster"),
        ({"min_cluster": 2.5}, "min_cluster"),
        ({"units": "parsec"}, "units"),
        ({"origin": (1, 2, 3)}, "origin"),
    ],
)
def test_bad_options(tmp_path, options, field):
    path = write_las(tmp_path / "o.las", FLOOR)
    with pytest.raises(InvalidInputError) as e:
        load_las(path, **options)
    assert e.value.field == field and not isinstance(e.value, SiteFileError)


def test_point_cap(tmp_path, monkeypatch):
    path = write_las(tmp_path / "many.las", FLOOR)
    monkeypatch.setattr(cloud, "MAX_POINTS", 10)
    with pytest.raises(
        SiteFileError, match=r"many\.las: header: invalid point_count = 66: over the limit of 10"
    ):
        load_las(path)


# -- import -> plan -> an independent check against the points as written -----------------


def _slab(rng):
    """A slab scan (metres): the floor, rebar chairs (small cylinders) and a column, with noise."""
    gx, gy = np.meshgrid(np.arange(0, 3.0, 0.04), np.arange(0, 2.0, 0.04))
    floor = np.column_stack([gx.ravel(), gy.ravel(), rng.normal(0, 0.002, gx.size)])
    parts = [floor]
    for cx, cy in [(0.8, 1.0), (1.2, 0.95), (1.6, 1.05), (2.0, 1.0)]:
        t, z = np.meshgrid(np.linspace(0, 2 * np.pi, 120, endpoint=False), np.arange(0.0, 0.08, 0.01))
        parts.append(
            np.column_stack([cx + 0.025 * np.cos(t.ravel()), cy + 0.025 * np.sin(t.ravel()), z.ravel()])
        )
    col = np.column_stack(
        [rng.uniform(2.4, 2.6, 3000), rng.uniform(0.3, 0.5, 3000), rng.uniform(0, 1.5, 3000)]
    )
    parts.append(col)
    return np.round(np.vstack(parts), 3)


@pytest.mark.parametrize("planner", ["tangent", "astar"])
@pytest.mark.parametrize("fmt", ["las", "ply"])
def test_plan_on_an_imported_scan_keeps_the_clearance_from_the_points_as_written(tmp_path, planner, fmt):
    import beadpath as bp
    import shapely
    from beadpath.io.model import ImportedStructure, Provenance
    from site_check import min_distance

    pts = _slab(np.random.default_rng(3))
    if fmt == "las":
        parts = load_las(write_las(tmp_path / "slab.las", pts), ground=0.0, cell=20)
    else:
        (tmp_path / "slab.ply").write_bytes(trimesh.PointCloud(pts * 1000).export(file_type="ply"))
        parts = load_ply(tmp_path / "slab.ply", units="mm", ground=0.0, cell=20)
    wall = ((300.0, 1000.0), (2300.0, 1000.0), (2800.0, 250.0))  # through the chairs, past the column
    parts.structures.append(ImportedStructure("open", wall, Provenance("wall", "test", "wall")))
    scene = parts.to_scene(bead_width=20, clearance=25, height=(0, 1000))
    assert len(scene.obstacles.rasters) == 1
    res = bp.plan(scene, planner=planner)
    assert res.status == "exact"
    mm = pts * 1000
    band = mm[(mm[:, 2] >= 50) & (mm[:, 2] <= 3000)]
    assert len(band) > 1000
    assert min_distance(res, scene, shapely.MultiPoint(band[:, :2])) >= 25 - 1e-6
    straight = sum(math.dist(a, b) for a, b in itertools.pairwise(wall))
    assert res.metrics["length"] > straight + 10  # round the chairs and the column


def test_missing_extras_name_the_pip_extra(tmp_path, monkeypatch):
    path = write_las(tmp_path / "x.las", [*FLOOR, (0.5, 0.5, 0.5)])
    monkeypatch.setitem(sys.modules, "scipy", None)
    with pytest.raises(
        InvalidInputError, match=r"min_cluster = 2: needs the optional extra: pip install 'beadpath\[scan\]'"
    ):
        load_las(path, ground=0.0, min_cluster=2)
    assert len(load_las(path, ground=0.0).obstacles) == 1  # scipy is only needed for min_cluster
    monkeypatch.setitem(sys.modules, "laspy", None)
    with pytest.raises(InvalidInputError, match=r"invalid format = 'las': needs the optional extra"):
        load_las(path)


def test_geotiff_units_without_pyproj(tmp_path, monkeypatch):
    path = write_las(tmp_path / "ft.las", [(10.0, 20.0, 0.0), (10.0, 20.0, 1.0)], scale=0.01, crs="EPSG:2263")
    monkeypatch.setitem(sys.modules, "pyproj", None)
    # an EPSG code alone: its units need pyproj
    with pytest.raises(
        InvalidInputError, match=r"units = None: the file's CRS is EPSG:2263 and reading it needs"
    ):
        load_las(path, ground=0.0)
    assert load_las(path, ground=0.0, units="ft").workspace == pytest.approx((3048.0, 6096.0, 3048.0, 6096.0))
    # the GeoTIFF keys' ProjLinearUnitsGeoKey (9003: US survey foot), read without pyproj
    las = laspy.read(path)
    geo = las.header.vlrs.get("GeoKeyDirectoryVlr")[0]
    entry = type(geo.geo_keys[0])()
    entry.id, entry.tiff_tag_location, entry.count, entry.value_offset = 3076, 0, 1, 9003
    geo.geo_keys.append(entry)
    geo.geo_keys_header.number_of_keys += 1
    las.write(tmp_path / "keys.las")
    parts = load_las(tmp_path / "keys.las", ground=0.0, cell=100)
    us_ft = 1200 / 3937 * 1000
    assert parts.workspace == pytest.approx((10 * us_ft, 20 * us_ft, 10 * us_ft, 20 * us_ft))


def test_the_slab_scan_example_imports_as_its_readme_says():
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "examples" / "sites" / "slab-scan"
    parts = import_file(root / "slab.laz", height=(20, 1500), min_cluster=3)
    obs = raster_of(parts)
    assert parts.workspace == (0.0, 0.0, 6000.0, 4000.0) and obs.z == (20.0, 1500.0)
    assert obs.raster.cells.shape == (200, 291) and int(obs.raster.cells.sum()) == 301
    assert parts.warnings[1] == "146 clusters (148 cells) of fewer than 3 cells removed"
    assert (root / "slab.laz").stat().st_size < 1_000_000
