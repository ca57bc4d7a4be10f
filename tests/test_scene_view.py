"""Looking at a scene: ``scene info`` (counts, ids, sources, JSON) and ``scene plot``
(PNG/SVG/PDF read back), the plan plot of the site kinds, and bad input."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET

import beadpath as bp
import numpy as np
import pytest
from beadpath.cli import app
from beadpath.errors import InvalidInputError
from beadpath.plot import _dilate, _reduce, plot_result, plot_scene
from beadpath.primitives import arc_of as _arc
from beadpath.scene import Raster
from beadpath.sceneinfo import arc_box, obstacle_at, obstacle_id, obstacle_rows, summarize
from PIL import Image
from typer.testing import CliRunner

runner = CliRunner()

#: The raster: two blocks of cells, 44 occupied of 20 x 30.
CELLS = np.zeros((20, 30), bool)
CELLS[2:6, 3:10] = True
CELLS[10:18, 20:22] = True


def _scene_dict() -> dict:
    """A scene with every kind: 3 circles (one a point, one out of the height band), a
    polygon without a source, a region with a hole, a polyline with an arc, a raster."""
    return {
        "name": "every-kind",
        "workspace": {"width": 1000, "height": 1000},
        "bead_width": 20,
        "clearance": 15,
        "structure": {
            "kind": "closed",
            "vertices": [[50, 50], [950, 50], [950, 950], [50, 950]],
            "z": [0, 100],
        },
        "obstacles": {
            "circles": [[200, 200, 30], [300, 200, 0], [800, 800, 20]],
            "polygons": [[[400, 100], [450, 100], [450, 150], [400, 150]]],
            "regions": [
                {
                    "outer": [[100, 400], [500, 400], [500, 800], [100, 800]],
                    "holes": [[[200, 500], [400, 500], [400, 700], [200, 700]]],
                }
            ],
            "polylines": [{"points": [[600, 300], [800, 300], [900, 500]], "width": 30, "bulges": [0, 0.5]}],
            "rasters": [Raster.of(CELLS, 10, (600, 600), 0.3).model_dump()],
            "sources": [
                {"kind": "circles", "first": 0, "count": 2, "file": "plan.dxf", "format": "dxf",
                 "item": "CIRCLE", "id": "1F", "layer": "COLUMNS", "z": [0, 3000]},
                {"kind": "circles", "first": 2, "file": "plan.dxf", "format": "dxf", "item": "CIRCLE",
                 "id": "2A", "layer": "HIGH", "z": [500, 900]},
                {"kind": "regions", "first": 0, "file": "plan.dxf", "format": "dxf", "item": "HATCH",
                 "id": "3B", "layer": "SLAB"},
                {"kind": "polylines", "first": 0, "file": "plan.dxf", "format": "dxf", "item": "LWPOLYLINE",
                 "id": "4C", "layer": "PIPES", "note": "width from --line-width"},
                {"kind": "rasters", "first": 0, "file": "map.yaml", "format": "ros", "item": "cells"},
            ],
        },
    }  # fmt: skip


@pytest.fixture
def scene() -> bp.Scene:
    return bp.Scene.from_dict(_scene_dict())


@pytest.fixture
def scene_file(tmp_path, scene):
    return scene.save(tmp_path / "every.yaml")


# --------------------------------------------------------------------------- ids and summary


def test_obstacle_ids_follow_the_lists(scene):
    o = scene.obstacles
    expected = [("circles", 0), ("circles", 1), ("circles", 2), ("polygons", 0), ("regions", 0),
                ("polylines", 0), ("rasters", 0)]  # fmt: skip
    assert [obstacle_at(o, i) for i in range(o.count())] == expected
    assert [obstacle_id(o, k, i) for k, i in expected] == list(range(7))
    for bad in (-1, 7, True, 2.0):
        with pytest.raises(InvalidInputError, match="obstacle id"):
            obstacle_at(o, bad)
    with pytest.raises(InvalidInputError, match=r"obstacles\.polygons index"):
        obstacle_id(o, "polygons", 1)
    with pytest.raises(InvalidInputError, match="kind"):
        obstacle_id(o, "lines", 0)


def test_summary_counts_primitives_and_heights(scene):
    s = summarize(scene)
    c = s.counts
    assert (c.circles, c.points, c.polygons, c.regions, c.holes) == (3, 1, 1, 1, 1)
    assert (c.polylines, c.arcs, c.widths, c.rasters, c.total) == (1, 1, (30.0, 30.0), 1, 7)
    (r,) = s.rasters
    assert (r.id, r.rows, r.cols, r.cells, r.occupied, r.resolution) == (6, 20, 30, 600, 44, 10.0)
    prim = scene.primitives()  # what the planners see: the lowering's own counts
    assert s.primitives["circles"] == len(prim.circles) == 2 + 3  # 2 kept circles + 3 polyline discs
    assert s.primitives["polygons"] == len(prim.polygons)
    assert s.left_out == {"circles": 1, "polygons": 0, "regions": 0, "polylines": 0, "rasters": 0}
    assert (s.structure.kind, s.structure.vertices, s.structure.legs, s.structure.z) == (
        "closed",
        4,
        4,
        (0.0, 100.0),
    )
    assert (s.units, s.bead_width, s.clearance, s.clearance_default) == ("mm", 20.0, 15.0, False)
    assert s.workspace == (0.0, 0.0, 1000.0, 1000.0)


def test_obstacle_bounds_are_exact(scene):
    x0, y0, x1, y1 = summarize(scene).obstacle_bounds
    assert (x0, y0) == (100.0, 100.0)  # the region's corner, the polygon's bottom
    # the right: the arc's rightmost point (sampled densely) grown by the half width 15
    cx, _, r, a, sweep = _arc((800, 300), (900, 500), 0.5)
    t = a + sweep * np.linspace(0, 1, 100001)
    assert x1 == pytest.approx((cx + r * np.cos(t)).max() + 15, abs=1e-6)
    # the top: the raster's occupied cells (rows 2-17, columns 3-21) rotated by 0.3 rad
    c, s = math.cos(0.3), math.sin(0.3)
    assert y1 == pytest.approx(max(600 + u * s + v * c for u in (30, 220) for v in (20, 180)))


def test_arc_box_against_samples():
    rng = np.random.default_rng(3)
    for _ in range(50):
        p, q = tuple(rng.uniform(-100, 100, 2)), tuple(rng.uniform(-100, 100, 2))
        b = float(rng.uniform(-3, 3))
        box = arc_box(p, q, b)
        cx, cy, r, a, sweep = _arc(p, q, b)
        t = a + sweep * np.linspace(0, 1, 20001)
        xs, ys = cx + r * np.cos(t), cy + r * np.sin(t)
        assert box == pytest.approx((xs.min(), ys.min(), xs.max(), ys.max()), abs=1e-3 * max(r, 1))


def test_sources_by_entry_with_unsourced_runs(scene):
    rows = summarize(scene).sources
    assert [(r.entry, r.kind, r.ids, r.count) for r in rows] == [
        (0, "circles", (0, 1), 2),
        (1, "circles", (2, 2), 1),
        (None, "polygons", (3, 3), 1),
        (2, "regions", (4, 4), 1),
        (3, "polylines", (5, 5), 1),
        (4, "rasters", (6, 6), 1),
    ]
    assert rows[0].layer == "COLUMNS" and rows[0].z == (0.0, 3000.0) and rows[0].kept
    assert not rows[1].kept and rows[4].note == "width from --line-width"
    every = obstacle_rows(scene)
    assert [r.id for r in every] == list(range(7))
    assert every[2].source == "plan.dxf CIRCLE #2A on layer HIGH" and not every[2].kept
    assert every[3].source == "" and "4 vertices" in every[3].shape


# --------------------------------------------------------------------------- scene info


def test_info_prints_counts_and_sources(scene_file):
    res = runner.invoke(app, ["scene", "info", str(scene_file)])
    assert res.exit_code == 0, res.output
    out = res.output
    for needle in ("every-kind", "units mm", "bead width 20", "clearance 15", "closed: 4 vertices, 4 legs",
                   "z [0, 100]", "1 point", "1 hole", "1 arc, width 30 mm", "600 cells, 44 occupied",
                   "resolution 10 mm", "planners see 5 circles", "1 obstacle left out by height",
                   "COLUMNS", "1F", "(no source)", "width from --line-width", "map.yaml"):  # fmt: skip
        assert needle in out, (needle, out)


def test_info_json_parses(scene_file, scene):
    res = runner.invoke(app, ["scene", "info", str(scene_file), "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    assert data["counts"]["total"] == 7 and data["counts"]["holes"] == 1
    assert data["primitives"] == summarize(scene).primitives
    assert data["left_out"]["circles"] == 1
    assert [r["ids"] for r in data["sources"]] == [[0, 1], [2, 2], [3, 3], [4, 4], [5, 5], [6, 6]]
    assert data["sources"][0]["layer"] == "COLUMNS" and data["sources"][2]["entry"] is None
    assert data["rasters"][0]["cells"] == 600 and data["structure"]["z"] == [0.0, 100.0]
    assert "obstacles" not in data
    res = runner.invoke(app, ["scene", "info", str(scene_file), "--json", "--all"])
    every = json.loads(res.output)["obstacles"]
    assert [o["id"] for o in every] == list(range(7)) and every[6]["kind"] == "rasters"


def test_info_all_lists_every_obstacle(scene_file):
    res = runner.invoke(app, ["scene", "info", str(scene_file), "--all"])
    assert res.exit_code == 0, res.output
    lines = [ln.split() for ln in res.output.splitlines()]
    ids = [ln[0] for ln in lines if len(ln) > 2 and ln[0].isdigit() and ln[1] in bp.scene.OBSTACLE_LISTS]
    assert ids == [str(i) for i in range(7)]
    assert "(left out by height)" in res.output


def test_info_summarises_many_sources(tmp_path):
    n = 200
    d = {
        "workspace": {"width": 1000, "height": 1000},
        "structure": {"kind": "open", "vertices": [[1, 1], [999, 999]]},
        "obstacles": {
            "circles": [[5 * i, 500, 1] for i in range(n)],
            "sources": [{"kind": "circles", "first": i, "file": "a.dxf", "format": "dxf", "item": "CIRCLE",
                         "id": f"{i:X}", "layer": f"L{i % 3}"} for i in range(n)],
        },
    }  # fmt: skip
    p = bp.Scene.from_dict(d).save(tmp_path / "many.json")
    res = runner.invoke(app, ["scene", "info", str(p)])
    assert res.exit_code == 0, res.output
    assert "200 rows by kind, file and layer" in res.output and "--all" in res.output
    assert "C7" not in res.output  # the handles are not listed one by one
    res = runner.invoke(app, ["scene", "info", str(p), "--all"])
    assert "#C7 on layer L1" in res.output


def test_info_of_a_plain_scene():
    s = summarize(bp.Scene.paper("closed", "random", 64, 1))
    assert s.counts.circles == 64 and s.sources[0].entry is None and s.sources[0].ids == (0, 63)
    assert s.primitives == {"circles": 64, "polygons": 0, "polygon_vertices": 0}
    assert s.clearance == 20.0 and sum(s.left_out.values()) == 0


# --------------------------------------------------------------------------- scene plot


def test_plot_png_region_hole_is_background_ring_is_filled(tmp_path, scene):
    out = tmp_path / "scene.png"
    fig = plot_scene(scene, out)
    img = Image.open(out).convert("RGB")
    assert img.size == fig.size
    bg = img.getpixel((2, 2))
    assert bg == (255, 255, 255)
    hole = img.getpixel(fig.pixel(300, 600))  # the hole's centre
    ring = img.getpixel(fig.pixel(150, 600))  # the ring left of the hole
    assert hole == bg
    assert ring != bg and ring[2] > ring[1]  # the SLAB layer's purple
    # the polyline's band: its centre line is filled, 40 mm beside it is not
    assert img.getpixel(fig.pixel(700, 300)) != bg
    assert img.getpixel(fig.pixel(700, 340)) == bg
    # the arc bulges outside its chord: its midpoint side is filled
    cx, cy, r, a, sweep = _arc((800, 300), (900, 500), 0.5)
    mid = (cx + r * math.cos(a + sweep / 2), cy + r * math.sin(a + sweep / 2))
    assert img.getpixel(fig.pixel(*mid)) != bg
    assert img.getpixel(fig.pixel(850, 400)) == bg  # the chord's midpoint, 40 mm inside the arc
    # the left-out circle is grey, the kept column is coloured
    grey = img.getpixel(fig.pixel(800, 800))
    assert grey[0] == grey[1] == grey[2] and grey != bg
    col = img.getpixel(fig.pixel(200, 200))
    assert col[2] > col[0] + 50  # tab:blue
    # the raster: an occupied cell's centre (cell row 3, column 5) and a free one
    c, s = math.cos(0.3), math.sin(0.3)

    def cell(row, column):
        u, v = (column + 0.5) * 10, (row + 0.5) * 10
        return 600 + u * c - v * s, 600 + u * s + v * c

    assert img.getpixel(fig.pixel(*cell(3, 5))) != bg
    assert img.getpixel(fig.pixel(*cell(8, 15))) == bg


def test_plot_clearance_zones(tmp_path, scene):
    out = tmp_path / "zones.png"
    fig = plot_scene(scene, out, clearance=True)
    img = Image.open(out).convert("RGB")
    bg = (255, 255, 255)
    # 10 mm outside the region's outer ring and inside its hole: in the zone (c = 15)
    for x, y in ((90, 600), (210, 600)):
        px = img.getpixel(fig.pixel(x, y))
        assert px != bg and px[0] > px[1], (x, y, px)
    assert img.getpixel(fig.pixel(300, 600)) == bg  # the hole's centre: 100 mm from its ring
    assert img.getpixel(fig.pixel(60, 600)) == bg  # 40 mm outside
    # no zone around the circle left out by height (r 20 at (800, 800)), one around the column
    assert img.getpixel(fig.pixel(830, 800)) == bg
    px = img.getpixel(fig.pixel(240, 200))
    assert px != bg and px[0] > px[1]


def test_plot_svg_and_pdf(tmp_path, scene):
    svg, pdf = tmp_path / "scene.svg", tmp_path / "scene.pdf"
    plot_scene(scene, [svg, pdf], clearance=True)
    root = ET.parse(svg).getroot()
    assert root.tag.endswith("svg")
    ns = "{http://www.w3.org/2000/svg}"
    assert len(root.findall(f".//{ns}path")) > 10 and root.findall(f".//{ns}image")  # paths + the raster
    texts = "".join(t.text or "" for t in root.iter(f"{ns}text")) + svg.read_text()
    assert "SLAB" in texts and "COLUMNS" in texts
    assert pdf.read_bytes().startswith(b"%PDF")


def test_plot_cli_writes_each_output(tmp_path, scene_file):
    outs = [tmp_path / "a.png", tmp_path / "a.svg"]
    res = runner.invoke(app, ["scene", "plot", str(scene_file), "-o", str(outs[0]), "-o", str(outs[1])])
    assert res.exit_code == 0, res.output
    assert Image.open(outs[0]).format == "PNG"
    ET.parse(outs[1])
    res = runner.invoke(app, ["scene", "plot", str(scene_file), "-o", str(outs[0])])
    assert res.exit_code == 2 and "--force" in res.output
    res = runner.invoke(app, ["scene", "plot", str(scene_file), "-o", str(outs[0]), "--force", "--clearance"])
    assert res.exit_code == 0, res.output


def test_raster_reduction_keeps_every_cell():
    rng = np.random.default_rng(5)
    a = rng.random((37, 53)) < 0.02
    r = _reduce(a, 4)
    assert r.shape == (10, 14)
    for j, i in zip(*np.nonzero(a), strict=True):
        assert r[j // 4, i // 4]
    pad = np.zeros((40, 56), bool)
    pad[:37, :53] = a
    assert (r == pad.reshape(10, 4, 14, 4).any(axis=(1, 3))).all()


def test_dilation_is_the_grown_squares():
    a = np.zeros((9, 9), bool)
    a[4, 4] = True
    grown, margin = _dilate(a, 2.0)
    jj, ii = np.mgrid[: grown.shape[0], : grown.shape[1]] - (4 + margin)
    # a cell is in when its centre lies within 2 of the occupied unit square (half side 0.5)
    dist = np.hypot(np.maximum(abs(jj) - 0.5, 0), np.maximum(abs(ii) - 0.5, 0))
    assert (grown == (dist <= 2.0)).all()


def test_a_large_raster_is_drawn(tmp_path):
    cells = np.zeros((4000, 4000), bool)
    cells[1000:1003, :] = True  # a 3-cell line, thinner than a pixel once drawn
    d = {
        "workspace": {"width": 4000, "height": 4000},
        "structure": {"kind": "open", "vertices": [[10, 10], [3990, 3990]]},
        "obstacles": {"rasters": [Raster.of(cells, 1.0).model_dump()]},
    }
    fig = plot_scene(bp.Scene.from_dict(d), tmp_path / "big.png")
    img = Image.open(tmp_path / "big.png").convert("RGB")
    assert img.getpixel(fig.pixel(2000, 1001.5)) != (255, 255, 255)
    assert img.getpixel(fig.pixel(2000, 1500)) == (255, 255, 255)


# --------------------------------------------------------------------------- plan --plot


def test_plan_plot_draws_the_originals(tmp_path, scene):
    result = bp.plan(scene, "astar", grid_size=10)
    plot_result(result, tmp_path / "plan.png")
    img = Image.open(tmp_path / "plan.png")
    assert img.format == "PNG" and img.size[0] > 100
    res = runner.invoke(app, ["plan", str(scene.save(tmp_path / "s.yaml")), "-o", str(tmp_path / "o")])
    assert res.exit_code in (0, 1), res.output
    assert (tmp_path / "o" / "plot.png").stat().st_size > 0
    ET.parse(tmp_path / "o" / "plot.svg")


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("command", ["info", "plot"])
def test_missing_file_and_not_a_scene(tmp_path, command):
    extra = ["-o", str(tmp_path / "x.png")] if command == "plot" else []
    res = runner.invoke(app, ["scene", command, str(tmp_path / "missing.yaml"), *extra])
    assert res.exit_code == 2 and "missing.yaml" in res.output and "Traceback" not in res.output
    bad = tmp_path / "list.yaml"
    bad.write_text("[1, 2]\n")
    res = runner.invoke(app, ["scene", command, str(bad), *extra])
    assert res.exit_code == 2 and "a scene must be a mapping" in res.output
    wrong = tmp_path / "scene.txt"
    wrong.write_text("workspace: {}\n")
    res = runner.invoke(app, ["scene", command, str(wrong), *extra])
    assert res.exit_code == 2 and ".yaml, .yml or .json" in res.output
    assert not (tmp_path / "x.png").exists()


def test_plot_refuses_its_input_and_other_suffixes(tmp_path, scene_file):
    before = scene_file.read_bytes()
    for args in (["-o", str(scene_file)], ["-o", str(scene_file), "--force"]):
        res = runner.invoke(app, ["scene", "plot", str(scene_file), *args])
        assert res.exit_code == 2 and "it is an input" in res.output, res.output
    assert scene_file.read_bytes() == before
    res = runner.invoke(app, ["scene", "plot", str(scene_file), "-o", str(tmp_path / "fig.jpg")])
    assert res.exit_code == 2 and ".png, .svg, .pdf" in res.output
    res = runner.invoke(app, ["scene", "plot", str(scene_file)])
    assert res.exit_code == 2 and "--output" in res.output
    res = runner.invoke(app, ["scene", "plot", str(scene_file), "-o", str(tmp_path)])
    assert res.exit_code == 2 and "is a directory" in res.output


@pytest.mark.parametrize("command", ["info", "plot"])
def test_help(command):
    res = runner.invoke(app, ["scene", command, "--help"])
    assert res.exit_code == 0 and "Usage" in res.output and "SCENE" in res.output
