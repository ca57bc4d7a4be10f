"""The viewer page (``beadpath view``, ``plan --out``'s view.html), in a real headless browser.

The browser tests drive Debian's ``chromium`` through ``chromedriver`` with selenium (CI
installs both, ``.ci/run``); they are skipped, with the reason, only when one of them is
missing. They read what the page exposes on ``window.beadpathView`` (counts, state) and
what it draws (canvas pixels), and act as a user does: hover, click, wheel, the slider.
With ``BEADPATH_DOCS_SCREENSHOT=1`` the print's screenshot is also written to
docs/img/viewer.png.
"""

from __future__ import annotations

import base64
import gzip
import json
import os
import re
import shutil
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
import yaml
from beadpath.cli import app
from beadpath.view import load_viewable, view_data, write_view
from beadpath.view.page import script_json
from typer.testing import CliRunner

runner = CliRunner()
ROOT = Path(__file__).parent.parent
EXAMPLES = ROOT / "examples"
CHROMIUM, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")

PRINT_SCENE = {
    "name": "viewer print",
    "workspace": {"width": 1000, "height": 800},
    "bead_width": 20,
    "structures": [
        {"id": "box", "kind": "closed", "vertices": [[100, 100], [600, 100], [600, 500], [100, 500]]},
        {"id": "wall", "kind": "open", "vertices": [[750, 100], [750, 700]], "layers": 2},
    ],
    "print": {"layers": 3, "layer_height": 10},
    "obstacles": {
        "circles": [[350, 100, 15], [750, 400, 10], [900, 700, 30]],
        "polygons": [[[200, 600], [300, 600], [300, 700], [200, 700]]],
    },
}

GCODE = """; a hand-written program
G21
G90
M82
G0 X100 Y100 Z5
G1 X400 Y100 E10
G1 X400 Y400 E20
G2 X100 Y400 I-150 J0 E30
G0 X100 Y100 Z15
G1 X400 Y100 Z15 E40
G1 X400 Y400 E50
"""


def _print_scene(tmp_path: Path) -> Path:
    p = tmp_path / "print.yaml"
    p.write_text(yaml.safe_dump(PRINT_SCENE))
    return p


@pytest.fixture(scope="module")
def pages(tmp_path_factory) -> dict[str, Path]:
    """The pages under test: a one-structure plan, a print and a G-code program."""
    d = tmp_path_factory.mktemp("viewer")
    plan = bp.plan(bp.Scene.load(EXAMPLES / "site-columns-and-walls.yaml"), "tangent")
    printed = bp.plan_print(bp.Scene.from_dict(PRINT_SCENE), "tangent")
    (d / "prog.gcode").write_text(GCODE)
    (d / "scene.yaml").write_text(yaml.safe_dump(PRINT_SCENE))
    out = {"plan": d / "plan.html", "print": d / "print.html", "program": d / "program.html"}
    write_view(plan, out["plan"], "plan")
    write_view(printed, out["print"], "print")
    write_view(load_viewable(d / "prog.gcode"), out["program"], "prog.gcode", bp.Scene.from_dict(PRINT_SCENE))
    out["_plan_result"] = plan  # type: ignore[assignment]
    out["_print_result"] = printed  # type: ignore[assignment]
    return out


def _payload(page: Path) -> dict:
    text = page.read_text(encoding="utf-8")
    m = re.search(r'<script type="application/json" id="beadpath-data">(.*?)</script>', text, re.S)
    assert m is not None
    return json.loads(m.group(1))


# --------------------------------------------------------------------------- no browser


def test_page_is_self_contained(pages):
    for name in ("plan", "print", "program"):
        text = pages[name].read_text(encoding="utf-8")
        assert "http://" not in text and "https://" not in text and "//cdn" not in text, name
        assert not re.search(r"<(script|link|img|iframe)[^>]*\s(src|href)=", text), name
        assert "default-src 'none'" in text  # the page may fetch nothing
        assert text.count("</script>") == 2


def test_data_counts(pages):
    plan, printed = pages["_plan_result"], pages["_print_result"]
    d = _payload(pages["plan"])
    assert len(d["group_info"]) == len(plan.legs)
    assert d["moves"] == sum(max(1, len(leg.elements)) for leg in plan.legs)
    assert d["obstacles"]["count"] == plan.scene.obstacles.count()
    p = _payload(pages["print"])
    assert len(p["layers"]) == len(printed.layers) == 3
    strokes = sum(
        len(printed.pass_legs(q)) for layer in printed.layers for q in layer.passes if q.kind == "stroke"
    )
    assert sum(g["kind"] == "leg" for g in p["group_info"]) == strokes
    assert p["obstacles"]["count"] == 4


def test_program_lines_and_arcs(pages):
    d = _payload(pages["program"])
    assert d["moves"] == 6  # the first G0 comes from an unknown position
    refs = np.frombuffer(base64.b64decode(d["refs"]), "<i4")
    assert refs.tolist() == [6, 7, 8, 9, 10, 11]
    texts = gzip.decompress(base64.b64decode(d["texts_gzip"])).decode().split("\n")
    assert texts[2] == "G2 X100 Y400 I-150 J0 E30"
    assert [layer["z"] for layer in d["layers"]] == [5.0, 15.0]
    pts = np.frombuffer(base64.b64decode(d["points"]), "<f4").reshape(-1, 2)
    # the arc's points lie on its circle (centre (250, 400), radius 150)
    offsets = np.frombuffer(base64.b64decode(d["offsets"]), "<u4")
    arc = pts[offsets[2] : offsets[3]]
    assert len(arc) > 5
    assert np.allclose(np.hypot(arc[:, 0] - 250, arc[:, 1] - 400), 150, atol=1e-3)


def test_hostile_text_stays_data(tmp_path):
    hostile = "</script><script>alert(1)</script><!--"
    scene = dict(PRINT_SCENE, name=hostile)
    text_json = script_json({"title": hostile, "x": "\u2028"})
    assert "</script>" not in text_json and "<!--" not in text_json
    assert json.loads(text_json)["title"] == hostile
    prog = tmp_path / "p.gcode"
    prog.write_text(
        GCODE.replace("; a hand-written program", "; </script><b>x</b>") + "G1 X1 Y1 E60 ; </script>\n"
    )
    s = tmp_path / "s.yaml"
    s.write_text(yaml.safe_dump(scene))
    out = tmp_path / "v.html"
    res = runner.invoke(app, ["view", str(prog), "--scene", str(s), "-o", str(out)])
    assert res.exit_code == 0, res.output
    text = out.read_text()
    assert text.count("</script>") == 2 and "<script>alert" not in text
    assert "&lt;/script&gt;" in text  # the title, escaped


def test_cli_view_and_bad_input(tmp_path, pages):
    src = tmp_path / "toolpath.json"
    pages["_print_result"].save(tmp_path)
    out = tmp_path / "v.html"
    res = runner.invoke(app, ["view", str(src), "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert out.stat().st_size > 0 and "moves" in res.output
    # refuses to replace an existing file without --force, and never an input
    assert runner.invoke(app, ["view", str(src), "-o", str(out)]).exit_code == 2
    res = runner.invoke(app, ["view", str(src), "-o", str(src), "--force"])
    assert res.exit_code == 2 and "input" in res.output
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "beadpath.toolpath/2", "layers": 3}')
    res = runner.invoke(app, ["view", str(bad), "-o", str(tmp_path / "b.html")])
    assert res.exit_code == 2 and "Traceback" not in res.output
    for name, content in (("x.gcode", "; nothing\n"), ("x.txt", "G1 X1\n")):
        (tmp_path / name).write_text(content)
        res = runner.invoke(app, ["view", str(tmp_path / name), "-o", str(tmp_path / "c.html")])
        assert res.exit_code == 2, (name, res.output)
    res = runner.invoke(app, ["view", str(tmp_path / "missing.json"), "-o", str(tmp_path / "d.html")])
    assert res.exit_code == 2


def test_plan_out_writes_view(tmp_path):
    out = tmp_path / "out"
    scene = _print_scene(tmp_path)
    res = runner.invoke(app, ["plan", str(scene), "--planner", "tangent", "--out", str(out)])
    assert res.exit_code == 0, res.output
    d = _payload(out / "view.html")
    assert len(d["layers"]) == 3
    res = runner.invoke(
        app, ["plan", str(scene), "--planner", "tangent", "--out", str(tmp_path / "o2"), "--no-plot"]
    )
    assert not (tmp_path / "o2" / "view.html").exists()


def test_view_data_of_a_plan_without_path():
    scene = bp.Scene.from_dict(
        {
            "workspace": {"width": 400, "height": 400},
            "structure": {"kind": "open", "vertices": [[50, 200], [350, 200]]},
            "obstacles": {"circles": [[350, 200, 30]]},
        }
    )
    result = bp.plan(scene, "tangent")
    assert not result.exact
    d = view_data(result, "x")
    assert d.kinds == [3] and d.group_info[0]["status"] != "exact"


# --------------------------------------------------------------------------- the browser


@pytest.fixture(scope="module")
def browser():
    """Headless Debian chromium under selenium, with the browser's console log kept."""
    if CHROMIUM is None or DRIVER is None:
        pytest.skip("chromium / chromedriver not installed (apt-get install chromium chromium-driver)")
    from selenium import webdriver  # the test extra has it: missing is a failure, not a skip
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--window-size=1200,800",
    ):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    drv = webdriver.Chrome(service=Service(DRIVER), options=options)
    yield drv
    drv.quit()


def _open(drv, page: Path) -> dict:
    drv.get("about:blank")
    drv.get_log("browser")  # drop what came before
    drv.get(page.as_uri())
    api = drv.execute_script("return window.beadpathView && window.beadpathView.ready && window.beadpathView")
    assert api, "the page's script did not finish"
    errors = [e for e in drv.get_log("browser") if e["level"] in ("SEVERE", "WARNING")]
    assert errors == [], errors
    return api


def _pixel(drv, x: float, y: float) -> list[int]:
    """The canvas pixel at page position (x, y) (CSS px), RGBA."""
    return drv.execute_script(
        "var c = document.getElementById('view'), b = c.getBoundingClientRect();"
        "var r = window.devicePixelRatio || 1;"
        "return Array.from(c.getContext('2d').getImageData(Math.round((arguments[0] - b.left) * r),"
        " Math.round((arguments[1] - b.top) * r), 1, 1).data);",
        x,
        y,
    )


def _hover(drv, k: int) -> None:
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    x, y = drv.execute_script(
        "var a = window.beadpathView; var p = a.movePoint(arguments[0]); return a.screenOf(p[0], p[1]);", k
    )
    canvas = drv.find_element(By.ID, "view")
    r = canvas.rect
    ActionChains(drv).move_to_element_with_offset(
        canvas, x - r["x"] - r["width"] / 2, y - r["y"] - r["height"] / 2
    ).perform()


def test_browser_plan_counts_and_drawing(browser, pages):
    api = _open(browser, pages["plan"])
    plan = pages["_plan_result"]
    assert api["legs"] == len(plan.legs) and api["obstacles"] == plan.scene.obstacles.count() == 7
    assert api["drawnObstacles"] == 7 and api["drawnMoves"] == api["moves"] > 0
    # a leg's middle is drawn in a colour (not the white background)
    x, y = browser.execute_script(
        "var a = window.beadpathView; var p = a.movePoint(0); return a.screenOf(p[0], p[1]);"
    )
    assert _pixel(browser, x, y)[:3] != [255, 255, 255]


def test_browser_hover_shows_metrics(browser, pages):
    from selenium.webdriver.common.by import By

    _open(browser, pages["plan"])
    _hover(browser, 0)
    tip = browser.find_element(By.ID, "tip")
    assert tip.is_displayed()
    text = tip.text
    leg = pages["_plan_result"].legs[0]
    assert "leg 0" in text and "length:" in text and "clearance margin:" in text
    assert f"{leg.metrics['length']:.4g}" in text or f"{round(leg.metrics['length'], 3)}" in text
    assert browser.execute_script("return window.beadpathView.state.hover") == 0


def test_browser_colour_modes(browser, pages):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import Select

    _open(browser, pages["plan"])
    select = Select(browser.find_element(By.ID, "colour"))
    values = [o.get_attribute("value") for o in select.options]
    assert {"leg", "layer", "kind", "margin", "m:length", "m:roughness"} <= set(values)
    select.select_by_value("margin")
    assert browser.execute_script("return window.beadpathView.state.colour") == "margin"
    assert "min clearance" in browser.find_element(By.ID, "legend").text
    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert errors == []


def test_browser_slider_changes_layer(browser, pages, tmp_path):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    api = _open(browser, pages["print"])
    assert api["layers"] == 3 and api["obstacles"] == 4
    assert api["drawnMoves"] == api["moves"]
    slider = browser.find_element(By.ID, "layer")
    slider.send_keys(Keys.ARROW_RIGHT)  # a user's keypress: layer 1
    state = browser.execute_script("return window.beadpathView.state")
    assert state["layer"] == 1
    drawn, of_layer = browser.execute_script(
        "var a = window.beadpathView; return [a.drawnMoves, a.movesOfLayer(1)];"
    )
    assert drawn == of_layer < api["moves"]
    assert "layer 1" in browser.find_element(By.ID, "layerlabel").text
    slider.send_keys(Keys.ARROW_RIGHT)
    assert browser.execute_script("return window.beadpathView.state.layer") == 2
    # layer 2 has the box only (the wall has 2 layers)
    shot = tmp_path / "viewer-print.png"
    browser.save_screenshot(str(shot))
    assert shot.stat().st_size > 0
    browser.find_element(By.ID, "all").click()
    assert browser.execute_script("return window.beadpathView.state.layer") == -1
    if os.environ.get("BEADPATH_DOCS_SCREENSHOT"):
        _docs_screenshot(browser)


def _docs_screenshot(drv) -> None:
    """docs/img/viewer.png: examples/floor-plan.yaml, layer 3, a leg's tooltip (< 300 KB)."""
    from PIL import Image
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    page = ROOT / "docs" / "img" / "viewer.html"
    write_view(bp.plan_print(bp.Scene.load(EXAMPLES / "floor-plan.yaml"), "tangent"), page, "floor-plan")
    try:
        _open(drv, page)
    finally:
        page.unlink()
    slider = drv.find_element(By.ID, "layer")
    for _ in range(3):
        slider.send_keys(Keys.ARROW_RIGHT)
    k = drv.execute_script(
        "var a = window.beadpathView; for (var k = a.moves - 1; k >= 0; k--)"
        " if (a.layerOf(k) === 3 && a.kindOf(k) === 0) return k; return -1;"
    )
    _hover(drv, k)
    raw = ROOT / "docs" / "img" / "viewer.png"
    drv.save_screenshot(str(raw))
    Image.open(raw).convert("RGB").save(raw, optimize=True)
    assert raw.stat().st_size < 300_000


def test_browser_zoom_changes_transform(browser, pages):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.actions.wheel_input import ScrollOrigin
    from selenium.webdriver.common.by import By

    _open(browser, pages["print"])
    before = browser.execute_script("return Object.assign({}, window.beadpathView.state)")
    canvas = browser.find_element(By.ID, "view")
    ActionChains(browser).scroll_from_origin(ScrollOrigin.from_element(canvas), 0, -300).perform()  # wheel up
    after = browser.execute_script("return Object.assign({}, window.beadpathView.state)")
    assert after["scale"] > before["scale"]
    browser.find_element(By.ID, "zoomout").click()
    assert browser.execute_script("return window.beadpathView.state.scale") < after["scale"]
    browser.find_element(By.ID, "fit").click()
    assert browser.execute_script("return window.beadpathView.state.scale") == pytest.approx(before["scale"])


def test_browser_click_shows_program_line(browser, pages):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    api = _open(browser, pages["program"])
    assert api["moves"] == 6 and api["layers"] == 2 and api["obstacles"] == 4
    browser.execute_script(
        "return new Promise(function (r) { (function w() {"
        " if (window.beadpathView.texts) r(); else setTimeout(w, 10); })(); })"
    )
    _hover(browser, 2)
    ActionChains(browser).click().perform()
    info = browser.find_element(By.ID, "info").text
    assert "line 8: G2 X100 Y400 I-150 J0 E30" in info
    assert browser.execute_script("return window.beadpathView.state.selected") == 2


def test_browser_site_kinds(browser, tmp_path):
    """A region with a hole, a thick polyline with an arc and a raster: drawn, no errors."""
    from beadpath.scene import Raster

    cells = np.zeros((4, 6), bool)
    cells[1:3, 2:5] = True
    scene = bp.Scene.from_dict(
        {
            "workspace": {"width": 1000, "height": 800},
            "bead_width": 20,
            "structure": {"kind": "open", "vertices": [[50, 750], [950, 750]]},
            "obstacles": {
                "regions": [{"outer": [[100, 100], [400, 100], [400, 400], [100, 400]],
                             "holes": [[[180, 180], [180, 320], [320, 320], [320, 180]]]}],
                "polylines": [{"points": [[500, 100], [700, 100], [700, 300]], "width": 20,
                               "bulges": [0.4, 0]}],
                "rasters": [Raster.of(cells, 40.0, (750.0, 400.0))],
            },
        }
    )  # fmt: skip
    page = tmp_path / "site.html"
    write_view(bp.plan(scene, "tangent"), page, "site")
    api = _open(browser, page)
    assert api["obstacles"] == api["drawnObstacles"] == 3

    def px(x, y):
        sx, sy = browser.execute_script(
            "return window.beadpathView.screenOf(arguments[0], arguments[1]);", x, y
        )
        return _pixel(browser, sx, sy)[:3]

    grey = [90, 90, 90]
    assert px(130, 130) == grey  # the region
    assert px(250, 250) == [255, 255, 255]  # its hole, outside the clearance zone
    assert px(700, 200) == grey  # the polyline
    assert px(750 + 40 * 3.5, 400 + 40 * 1.5) == grey  # an occupied cell (row 1, col 3)
    assert px(750 + 40 * 0.5, 400 + 40 * 0.5) != grey  # a free one


def test_benchmark_program_has_the_moves_asked(tmp_path):
    """benchmarks/viewer.py's program: the verifier's G-code reader finds every move."""
    import sys

    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from benchmarks.viewer import write_program

    prog = tmp_path / "b.gcode"
    assert write_program(prog, 4500) == 4500
    parsed = load_viewable(prog)
    assert len(parsed.moves) == 4500
    assert sum(m.printing for m in parsed.moves) == 4500 - 3  # one travel per layer of 2,000
    assert sum(m.arc is not None for m in parsed.moves) > 200
