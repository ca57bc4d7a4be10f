"""The ROS map_server importer: maps written with numpy + Pillow, read back cell by cell."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from beadpath.errors import InvalidInputError, SiteFileError
from beadpath.io import import_file, importer_for, ros_map
from beadpath.io.ros_map import load_ros_map, sniff_ros_map
from PIL import Image

# the usual map_saver values: 0 occupied (black), 254 free (white), 205 unknown (grey)
OCC, FREE, UNK = 0, 254, 205


def write_map(tmp_path, pixels, name="map", suffix=".pgm", pil=None, **meta):
    """``name.yaml`` + its image (``pixels`` top row first, as an image is stored)."""
    arr = np.asarray(pixels, dtype=np.uint8)
    Image.fromarray(arr, pil).save(tmp_path / f"{name}{suffix}")
    fields = {"image": f"{name}{suffix}", "resolution": 0.05, "origin": [0.0, 0.0, 0.0]}
    fields.update({"occupied_thresh": 0.65, "free_thresh": 0.196, "negate": 0})
    fields.update(meta)
    text = "".join(f"{k}: {v!r}\n" if isinstance(v, float) else f"{k}: {v}\n" for k, v in fields.items())
    (tmp_path / f"{name}.yaml").write_text(text)
    return tmp_path / f"{name}.yaml"


def cells_of(parts):
    (obs,) = parts.obstacles
    assert obs.kind == "raster" and obs.provenance.format == "ros"
    return obs.raster


IMAGE = [  # 3 rows x 4 columns, top row first
    [OCC, FREE, FREE, UNK],
    [FREE, OCC, FREE, FREE],
    [FREE, FREE, FREE, OCC],
]


def test_trinary_pgm_cells_flipped_with_resolution_and_origin(tmp_path):
    path = write_map(tmp_path, IMAGE, origin=[1.5, -2.0, 0.0], resolution=0.1)
    parts = load_ros_map(path)
    r = cells_of(parts)
    assert r.resolution == pytest.approx(100.0) and r.origin == (1500.0, -2000.0) and r.yaw == 0.0
    # raster row 0 is the image's bottom row; the unknown cell is an obstacle by default
    expected = np.array([[0, 0, 0, 1], [0, 1, 0, 0], [1, 0, 0, 1]], dtype=bool)
    assert r.cells.dtype == bool and (r.cells == expected).all()
    assert parts.workspace == pytest.approx((1500.0, -2000.0, 1900.0, -1700.0))
    assert "1 unknown cells obstacles" in parts.obstacles[0].provenance.note


def test_unknown_free_and_png_give_the_same_map(tmp_path):
    pgm = load_ros_map(write_map(tmp_path, IMAGE), unknown="free")
    png = load_ros_map(write_map(tmp_path, IMAGE, name="png", suffix=".png"), unknown="free")
    expected = np.array([[0, 0, 0, 1], [0, 1, 0, 0], [1, 0, 0, 0]], dtype=bool)
    assert (cells_of(pgm).cells == expected).all() and (cells_of(png).cells == expected).all()


def test_thresholds_are_strict_as_in_map_server(tmp_path):
    # p = (255 - v) / 255; with the thresholds equal to p of v = 100 and v = 200 those two
    # values are neither occupied nor free (unknown), v = 99 occupied and v = 201 free
    occ_t, free_t = (255 - 100) / 255.0, (255 - 200) / 255.0
    row = [[99, 100, 150, 200, 201]]
    path = write_map(tmp_path, row, occupied_thresh=occ_t, free_thresh=free_t)
    assert cells_of(load_ros_map(path, unknown="free")).cells.tolist() == [[True, False, False, False, False]]
    assert cells_of(load_ros_map(path)).cells.tolist() == [[True, True, True, True, False]]


def test_negate_swaps_black_and_white(tmp_path):
    path = write_map(tmp_path, [[0, 255, 205]], negate=1)
    # negate: p = v / 255: white occupied, black free, 205 (p 0.80) occupied
    assert cells_of(load_ros_map(path, unknown="free")).cells.tolist() == [[False, True, True]]


def test_rgb_is_averaged(tmp_path):
    # (0, 0, 255): mean 85, p 0.667 > 0.65 occupied; (255, 255, 0): mean 170, p 0.333 unknown
    rgb = [[[0, 0, 255], [255, 255, 0], [250, 250, 250]]]
    path = write_map(tmp_path, rgb, suffix=".png")
    assert cells_of(load_ros_map(path, unknown="free")).cells.tolist() == [[True, False, False]]
    assert cells_of(load_ros_map(path)).cells.tolist() == [[True, True, False]]


def test_alpha_is_averaged_in_trinary_and_marks_unknown_in_scale(tmp_path):
    la = [[[255, 0], [128, 255], [128, 0], [0, 0]]]  # transparent white, opaque grey, transparent grey, black
    trinary = write_map(tmp_path, la, name="t", suffix=".png", pil="LA")
    scale = write_map(tmp_path, la, name="s", suffix=".png", pil="LA", mode="scale")
    # trinary (alpha averaged in): means 127.5, 191.5 (p 0.5, 0.249: unknown), 64, 0 (occupied)
    assert cells_of(load_ros_map(trinary, unknown="free")).cells.tolist() == [[False, False, True, True]]
    # scale (alpha left out): white free; opaque grey graded (occupied); transparent grey unknown;
    # black occupied
    assert cells_of(load_ros_map(scale, unknown="free")).cells.tolist() == [[False, True, False, True]]
    assert cells_of(load_ros_map(scale)).cells.tolist() == [[False, True, True, True]]


def test_raw_mode_values_are_occupancy(tmp_path):
    path = write_map(tmp_path, [[0, 10, 50, 100, 101, 255]], mode="raw")
    # raw: 0..100 a percentage (free below free_thresh 0.196), above 100 unknown
    assert cells_of(load_ros_map(path, unknown="free")).cells.tolist() == [
        [False, False, True, True, False, False]
    ]
    assert cells_of(load_ros_map(path)).cells.tolist() == [[False, False, True, True, True, True]]
    neg = write_map(tmp_path, [[255, 155, 0]], name="n", mode="raw", negate=1)
    assert cells_of(load_ros_map(neg, unknown="free")).cells.tolist() == [[False, True, False]]


def test_rotated_origin_places_the_lower_left_pixel_at_the_pose(tmp_path):
    yaw = math.pi / 6
    path = write_map(tmp_path, [[FREE, FREE], [OCC, FREE]], origin=[2.0, 1.0, yaw], resolution=0.5)
    parts = load_ros_map(path)
    r = cells_of(parts)
    assert (
        r.origin == (2000.0, 1000.0) and r.yaw == yaw and r.cells.tolist() == [[True, False], [False, False]]
    )
    # the far corner of the 1 m x 1 m map, rotated about the lower-left pixel's corner
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [
        (2000 + x * c - y * s, 1000 + x * s + y * c) for x, y in ((0, 0), (1000, 0), (1000, 1000), (0, 1000))
    ]
    xs, ys = [p[0] for p in corners], [p[1] for p in corners]
    assert parts.workspace == pytest.approx((min(xs), min(ys), max(xs), max(ys)))
    assert any("rotated" in w for w in parts.warnings)


def test_units_origin_and_crop(tmp_path):
    img = [[UNK] * 6, [UNK, FREE, OCC, FREE, UNK, UNK], [UNK, FREE, FREE, FREE, UNK, UNK], [UNK] * 6]
    path = write_map(tmp_path, img, resolution=10, origin=[100, 200, 0])
    parts = load_ros_map(path, units="mm", origin=(40, 50), crop=True)
    r = cells_of(parts)
    # rows 1..2 of the image (raster rows 1..2), columns 1..3: the known cells
    assert r.resolution == 10.0 and r.origin == (70.0, 160.0)
    assert r.cells.tolist() == [[False, False, False], [False, True, False]]
    assert any("cropped" in w for w in parts.warnings)
    assert parts.workspace == pytest.approx((70.0, 160.0, 100.0, 180.0))


def test_crop_follows_the_rotation(tmp_path):
    path = write_map(tmp_path, [[UNK, UNK], [UNK, OCC]], resolution=1.0, origin=[0.0, 0.0, math.pi / 2])
    r = cells_of(load_ros_map(path, crop=True))
    # the kept cell is column 1 of raster row 0: 1 m along the map's x axis, which points up
    assert r.cells.tolist() == [[True]] and r.origin == pytest.approx((0.0, 1000.0))


def test_the_registry_picks_ros_by_content(tmp_path):
    path = write_map(tmp_path, IMAGE)
    assert importer_for(path).name == "ros"
    parts = import_file(path, unknown="free", crop=False)
    assert load_ros_map(str(path)).obstacles[0].raster.cells.shape == (3, 4)  # a str path too
    assert parts.format == "ros" and len(parts.obstacles) == 1
    head = path.read_bytes()
    assert sniff_ros_map(head)
    assert not sniff_ros_map(b"name: site\nworkspace: {width: 100, height: 100}\nresolution: 5\n")
    assert not sniff_ros_map(b"  image: a.pgm\n  resolution: 0.05\n  origin: [0, 0, 0]\n")  # not top level
    with pytest.raises(InvalidInputError, match="does not take it"):
        import_file(path, cell=20)


def test_an_all_free_map_has_no_obstacle(tmp_path):
    parts = load_ros_map(write_map(tmp_path, [[FREE, FREE]]))
    assert parts.obstacles == [] and any("no occupied" in w for w in parts.warnings)
    assert parts.workspace == pytest.approx((0, 0, 100, 50))


# -- bad files (issue 15 part 10): each error names the file and the item --------------


def test_missing_image(tmp_path):
    path = write_map(tmp_path, IMAGE)
    (tmp_path / "map.pgm").unlink()
    with pytest.raises(
        SiteFileError, match=r"map\.yaml: image: invalid image = 'map\.pgm': no such file"
    ) as e:
        load_ros_map(path)
    assert e.value.source == str(path)


def test_truncated_pgm(tmp_path):
    path = write_map(tmp_path, np.zeros((40, 50), dtype=np.uint8))
    data = (tmp_path / "map.pgm").read_bytes()
    (tmp_path / "map.pgm").write_bytes(data[: len(data) // 2])
    with pytest.raises(SiteFileError, match=r"map\.yaml: image 'map\.pgm': .*cannot read the image"):
        load_ros_map(path)


def test_not_an_image(tmp_path):
    path = write_map(tmp_path, IMAGE)
    (tmp_path / "map.pgm").write_bytes(b"this is not an image\n")
    with pytest.raises(SiteFileError, match="cannot read the image"):
        load_ros_map(path)


@pytest.mark.parametrize(
    ("meta", "needle"),
    [
        ({"resolution": 0}, "invalid resolution = 0"),
        ({"resolution": -0.05}, "invalid resolution = -0.05"),
        ({"resolution": ".nan"}, "invalid resolution = nan"),
        ({"resolution": 1e9}, "invalid resolution = 1000000000.0"),
        ({"resolution": "fine"}, "invalid resolution = 'fine'"),
        ({"origin": [0, 0]}, None),  # allowed, with a warning
        ({"origin": [0, ".inf", 0]}, "invalid origin"),
        ({"origin": "here"}, "invalid origin = 'here'"),
        ({"mode": "fancy"}, "invalid mode = 'fancy'"),
        ({"negate": 2}, "invalid negate = 2"),
        ({"occupied_thresh": 1.5}, "invalid occupied_thresh = 1.5"),
        ({"free_thresh": 0.9}, "invalid free_thresh = 0.9: must not exceed occupied_thresh"),
    ],
)
def test_bad_fields_name_the_file_and_the_field(tmp_path, meta, needle):
    path = write_map(tmp_path, IMAGE, **meta)
    if needle is None:
        parts = load_ros_map(path)
        assert any("no yaw" in w for w in parts.warnings)
        return
    with pytest.raises(
        SiteFileError, match=r"map\.yaml: \w+: " + needle.replace(".", r"\.").replace("(", r"\(")
    ):
        load_ros_map(path)


def test_missing_keys_and_bad_yaml(tmp_path):
    (tmp_path / "a.yaml").write_text("image: a.pgm\norigin: [0, 0, 0]\n")
    with pytest.raises(SiteFileError, match=r"a\.yaml: resolution: invalid resolution = missing"):
        load_ros_map(tmp_path / "a.yaml")
    (tmp_path / "b.yaml").write_text("image: [unclosed\n")
    with pytest.raises(SiteFileError, match=r"b\.yaml"):
        load_ros_map(tmp_path / "b.yaml")
    (tmp_path / "c.yaml").write_text("- just\n- a list\n")
    with pytest.raises(SiteFileError, match=r"c\.yaml: invalid map = list"):
        load_ros_map(tmp_path / "c.yaml")
    (tmp_path / "d.yaml").write_text("image: d.pgm\nimage: e.pgm\nresolution: 1\norigin: [0, 0, 0]\n")
    with pytest.raises(SiteFileError, match="duplicate key"):
        load_ros_map(tmp_path / "d.yaml")


def test_image_over_the_cell_limit_is_refused_before_decoding(tmp_path, monkeypatch):
    path = write_map(tmp_path, np.zeros((30, 40), dtype=np.uint8))
    monkeypatch.setattr(ros_map, "MAX_CELLS", 1000)
    with pytest.raises(SiteFileError, match="40 x 30 pixels: must have 1 to 1,000 pixels"):
        load_ros_map(path)


def test_16_bit_images_are_refused(tmp_path):
    path = write_map(tmp_path, IMAGE)
    Image.fromarray(np.zeros((3, 4), dtype=np.uint16)).save(tmp_path / "map.png")
    (tmp_path / "map.yaml").write_text(path.read_text().replace("map.pgm", "map.png"))
    with pytest.raises(SiteFileError, match="pixel mode I;16 is not read"):
        load_ros_map(path)


@pytest.mark.parametrize(
    ("options", "field"),
    [
        ({"unknown": "maybe"}, "unknown"),
        ({"crop": "yes"}, "crop"),
        ({"units": "furlong"}, "units"),
        ({"origin": (1,)}, "origin"),
    ],
)
def test_bad_options(tmp_path, options, field):
    path = write_map(tmp_path, IMAGE)
    with pytest.raises(InvalidInputError) as e:
        load_ros_map(path, **options)
    assert e.value.field == field


# -- import -> plan -> an independent check against the map as written --------------------


def _room(rows=60, cols=80):
    """A room as map_saver writes it: walls 2 cells thick, a box, an unknown patch; image rows top first."""
    img = np.full((rows, cols), FREE, dtype=np.uint8)
    img[:2], img[-2:], img[:, :2], img[:, -2:] = OCC, OCC, OCC, OCC
    img[20:36, 30:46] = OCC  # the box: image rows 20..35, columns 30..45
    img[3:10, 3:10] = UNK
    return img


@pytest.mark.parametrize("planner", ["tangent", "astar"])
@pytest.mark.parametrize("yaw", [0.0, 0.3])
def test_plan_on_an_imported_map_keeps_the_clearance_from_the_map_as_written(tmp_path, planner, yaw):
    import beadpath as bp
    from beadpath.io.model import ImportedStructure, Provenance
    from site_check import cells_geometry, min_distance

    img = _room()
    path = write_map(tmp_path, img, origin=[-1.0, 0.5, yaw], resolution=0.05)
    parts = load_ros_map(path)
    # a wall straight through the box (map frame, mm), placed in the file's frame by the yaw
    c, s = math.cos(yaw), math.sin(yaw)
    local = [(400.0, 1500.0), (2600.0, 1500.0), (2600.0, 600.0)]
    wall = tuple((-1000 + x * c - y * s, 500 + x * s + y * c) for x, y in local)
    parts.structures.append(ImportedStructure("open", wall, Provenance("wall", "test", "wall")))
    scene = parts.to_scene(bead_width=20, clearance=30)
    assert len(scene.obstacles.rasters) == 1
    res = bp.plan(scene, planner=planner)
    assert res.status == "exact"
    # the original: every cell the image says is occupied or unknown (obstacles by default)
    original = cells_geometry((img != FREE)[::-1], 50.0, (-1000.0, 500.0), yaw)
    assert min_distance(res, scene, original) >= 30 - 1e-6
    # and the path went round the box: it is longer than the straight wall
    straight = sum(math.dist(a, b) for a, b in itertools.pairwise(wall))
    assert res.metrics["length"] > straight + 10


def test_the_room_map_example_imports_as_its_readme_says():
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "examples" / "sites" / "room-map"
    parts = import_file(root / "room.yaml")
    r = cells_of(parts)
    assert parts.workspace == (-2000.0, -1500.0, 8000.0, 6500.0)
    assert r.cells.shape == (160, 200) and int(r.cells.sum()) == 16192
    assert parts.obstacles[0].provenance.note.endswith("12960 unknown cells obstacles")
