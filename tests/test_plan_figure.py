"""``beadpath plan``'s figures drawn without matplotlib (:mod:`beadpath.figure`): the PNG
read back with Pillow (the colours at known places of the scene), the SVG parsed with
:mod:`xml.etree` and drawn by a real browser (headless chromium, when installed), hostile
scene names escaped, and the command run without importing matplotlib."""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
from beadpath.figure.plan import page, plan_figure
from beadpath.figure.raster import dashes
from beadpath.primitives import arc_of
from beadpath.scene import Raster
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
SITE = ROOT / "examples/site-columns-and-walls.yaml"
SVG = "{http://www.w3.org/2000/svg}"
WHITE, GREY, LEFT_OUT, ZONE = (255, 255, 255), (105, 105, 105), (209, 209, 209), (255, 219, 219)

CELLS = np.zeros((20, 30), bool)
CELLS[2:6, 3:10] = True
CELLS[10:18, 20:22] = True


def _every_kind(name: str = "every-kind") -> bp.Scene:
    """Circles (a point, one left out by height), a polygon, a region with a hole, a
    polyline with an arc, a raster turned by 0.3 rad."""
    return bp.Scene.from_dict(
        {
            "name": name,
            "workspace": {"width": 1000, "height": 1000},
            "bead_width": 20,
            "clearance": 15,
            "structure": {"kind": "open", "vertices": [[50, 950], [950, 950]], "z": [0, 100]},
            "obstacles": {
                "circles": [[200, 200, 30], [300, 200, 0], [800, 800, 20]],
                "polygons": [[[400, 100], [450, 100], [450, 150], [400, 150]]],
                "regions": [
                    {
                        "outer": [[100, 400], [500, 400], [500, 800], [100, 800]],
                        "holes": [[[200, 500], [400, 500], [400, 700], [200, 700]]],
                    }
                ],
                "polylines": [
                    {"points": [[600, 300], [800, 300], [900, 500]], "width": 30, "bulges": [0, 0.5]}
                ],
                "rasters": [Raster.of(CELLS, 10, (600, 600), 0.3).model_dump()],
                "sources": [
                    {"kind": "circles", "first": 2, "file": "plan.dxf", "format": "dxf", "z": [500, 900]},
                ],
            },
        }
    )


def _near(a: tuple[int, ...], b: tuple[int, ...], tol: int = 3) -> bool:
    return all(abs(x - y) <= tol for x, y in zip(a[:3], b[:3], strict=True))


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("site")
    scene = bp.Scene.load(SITE)
    result = bp.plan(scene, "tangent")
    plan_figure(result, out / "plot.png", out / "plot.svg")
    return scene, result, out


def test_the_png_shows_obstacles_zones_and_the_bead_where_they_are(site):
    scene, result, out = site
    width, height, f = page(scene)
    with Image.open(out / "plot.png") as im:
        assert im.format == "PNG" and im.size == (width, height)
        img = im.convert("RGB")

    def at(x: float, y: float) -> tuple[int, ...]:
        u, v = f.px([x, y])
        return img.getpixel((math.floor(u), math.floor(v)))

    assert _near(at(250, 150), GREY)  # the column's centre
    assert _near(at(250 + 40 + 12, 150), ZONE)  # within its clearance (25 mm)
    assert _near(at(250 - 40 - 35, 150), WHITE)  # beyond it
    assert _near(at(360, 270), GREY)  # the pipe run (a polygon)
    assert _near(at(360, 290 + 20), ZONE)  # its zone: the polygon grown by 25 mm
    # the corner (420, 290) grown round: 21.2 mm away is in the zone, 28.3 mm is not
    assert _near(at(435, 305), ZONE) and _near(at(440, 310), WHITE)
    assert _near(at(800, 100), WHITE)
    # the bead footprint (tab:blue at 25 % over white) beside the path, 10 mm off its centre line
    p = np.asarray(result.legs[0].points)
    a, b = p[0], p[1]
    n = np.array([-(b - a)[1], (b - a)[0]]) / np.hypot(*(b - a))
    bead = at(*((a + b) / 2 + 10 * n))
    assert _near(bead, (199, 221, 236), 6), bead
    # vertex 0 is a green dot
    g = at(60, 60)
    assert g[1] > g[0] + 60 and g[1] > g[2] + 60, g


def test_the_svg_has_a_viewbox_the_legend_ids_and_the_scale_bar(site):
    scene, _, out = site
    root = ET.parse(out / "plot.svg").getroot()
    width, height, _ = page(scene)
    assert root.attrib["viewBox"].split() == ["0", "0", str(width), str(height)]
    texts = [t.text for t in root.iter(f"{SVG}text")]
    for word in ("clearance 25 mm", "bead (30 mm)", "200 mm", "path (exact leg)", "site-columns-and-walls"):
        assert word in texts, word
    assert {str(k) for k in range(scene.obstacles.count())} <= set(texts)  # every obstacle id
    assert root.find(f"{SVG}title").text.startswith("site-columns-and-walls")
    assert len(list(root.iter(f"{SVG}circle"))) >= len(scene.obstacles.circles)


def test_a_hostile_scene_name_stays_text(tmp_path):
    name = "</text><script>alert(\"x\")</script> & <b>'q'\x01"
    scene = bp.Scene.load(SITE).model_copy(update={"name": name})
    plan_figure(bp.plan(scene, "tangent"), tmp_path / "p.png", tmp_path / "p.svg")
    root = ET.parse(tmp_path / "p.svg").getroot()
    assert not list(root.iter(f"{SVG}script")) and not list(root.iter(f"{SVG}b"))
    expected = name.replace("\x01", "\ufffd")
    assert expected in [t.text for t in root.iter(f"{SVG}text")]
    assert root.find(f"{SVG}title").text.startswith(expected)
    with Image.open(tmp_path / "p.png") as im:
        assert im.size[0] > 500


def test_every_kind_of_obstacle_is_drawn_as_itself(tmp_path):
    scene = _every_kind()
    result = bp.plan(scene, "tangent")
    plan_figure(result, tmp_path / "k.png", tmp_path / "k.svg")
    _, _, f = page(scene)
    img = Image.open(tmp_path / "k.png").convert("RGB")

    def at(x: float, y: float) -> tuple[int, ...]:
        u, v = f.px([x, y])
        return img.getpixel((math.floor(u), math.floor(v)))

    assert _near(at(200, 200), GREY) and _near(at(200 + 30 + 8, 200), ZONE)
    assert _near(at(300, 200), GREY, 40)  # the point: a dot of about 3 pixels
    assert _near(at(800, 800), LEFT_OUT)  # left out by its height: light grey, no zone
    assert _near(at(800 + 20 + 8, 800), WHITE)
    assert _near(at(300, 600), WHITE)  # the region's hole, 100 mm from its ring
    assert _near(at(150, 600), GREY) and _near(at(210, 600), ZONE)  # the ring; the zone inside the hole
    assert _near(at(700, 300), GREY) and _near(at(700, 300 + 15 + 10), ZONE)  # the polyline's band
    assert _near(at(700, 300 + 15 + 20), WHITE)
    cx, cy, r, a, sweep = arc_of((800, 300), (900, 500), 0.5)
    assert _near(at(cx + r * math.cos(a + sweep / 2), cy + r * math.sin(a + sweep / 2)), GREY)
    assert _near(at(850, 400), WHITE)  # the chord's midpoint, inside the arc
    c, s = math.cos(0.3), math.sin(0.3)

    def cell(row: int, column: int) -> tuple[float, float]:
        u, v = (column + 0.5) * 10, (row + 0.5) * 10
        return 600 + u * c - v * s, 600 + u * s + v * c

    assert _near(at(*cell(3, 5)), GREY) and _near(at(*cell(14, 21)), GREY)
    assert _near(at(*cell(15, 5)), WHITE)
    root = ET.parse(tmp_path / "k.svg").getroot()
    assert len(list(root.iter(f"{SVG}image"))) == 2  # the raster and its zone


def test_a_leg_without_a_path_is_a_dashed_chord_in_the_legend(tmp_path):
    d = bp.Scene.load(SITE).model_dump()
    d["structure"]["vertices"] = [[60, 60], [250, 150]]  # the goal inside a column
    scene = bp.Scene.from_dict(d)
    result = bp.plan(scene, "tangent")
    assert result.legs[0].status == "infeasible"
    plan_figure(result, tmp_path / "c.png", tmp_path / "c.svg")
    root = ET.parse(tmp_path / "c.svg").getroot()
    assert "infeasible leg (chord)" in [t.text for t in root.iter(f"{SVG}text")]
    assert any("stroke-dasharray" in p.attrib for p in root.iter(f"{SVG}path"))


def test_dashes_cover_the_line_on_and_off():
    pieces = dashes(np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]), (3.0, 1.0))
    on = sum(float(np.hypot(*np.diff(p, axis=0).T).sum()) for p in pieces)
    assert len(pieces) == 5 and on == pytest.approx(15)  # 20 long: dashes from 0, 4, 8, 12, 16
    assert np.allclose(pieces[2], [[8, 0], [10, 0], [10, 1]])  # a dash turns the corner
    dash_dot = dashes(np.array([[0.0, 0.0], [20.0, 0.0]]), (6.0, 2.0, 1.0, 2.0))
    assert [p[0, 0] for p in dash_dot] == [0, 8, 11, 19]  # 6 on, 2 off, 1 on, 2 off, ...


def test_the_command_writes_its_figures_without_matplotlib(tmp_path):
    code = (
        "import sys\n"
        f"sys.argv = ['beadpath', 'plan', {str(SITE)!r}, '-o', {str(tmp_path / 'out')!r}]\n"
        "from beadpath.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print('matplotlib' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.splitlines()[-1] == "False"
    assert (tmp_path / "out" / "plot.png").is_file()
    ET.parse(tmp_path / "out" / "plot.svg")


@pytest.mark.skipif(shutil.which("chromium") is None, reason="chromium not installed")
def test_a_browser_draws_the_svg_as_the_png_shows_it(site, tmp_path):
    scene, _, out = site
    width, height, f = page(scene)
    shot = tmp_path / "shot.png"
    subprocess.run(
        ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
         f"--window-size={width},{height}", f"--screenshot={shot}", (out / "plot.svg").as_uri()],
        capture_output=True, timeout=60, check=False,
    )  # fmt: skip
    if not shot.is_file():
        pytest.skip("chromium wrote no screenshot")
    img = Image.open(shot).convert("RGB")
    png = Image.open(out / "plot.png").convert("RGB")
    for x, y, colour in ((250, 150, GREY), (250 + 40 + 12, 150, ZONE), (800, 100, WHITE), (360, 270, GREY)):
        u, v = (math.floor(c) for c in f.px([x, y]))
        assert _near(img.getpixel((u, v)), colour), (x, y)
        assert _near(png.getpixel((u, v)), img.getpixel((u, v)))
