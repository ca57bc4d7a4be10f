"""A print's figures drawn without matplotlib (:mod:`beadpath.figure.printing`): the
travels and strokes where the print has them, in their colours (read back with Pillow),
the SVG's texts (parsed with :mod:`xml.etree`), one layer alone, and ``plan`` on a print
scene writing them without importing matplotlib."""

from __future__ import annotations

import itertools
import math
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from beadpath import api
from beadpath.figure.printing import order_colours, page, print_figure
from beadpath.plot import LIFT_COLOUR, TRAVEL_COLOUR, to_rgba
from beadpath.scene import Scene
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
FLOOR = ROOT / "examples/floor-plan.yaml"
SVG = "{http://www.w3.org/2000/svg}"


def _near(a, b, tol: int = 30) -> bool:
    return all(abs(x - round(255 * y)) <= tol for x, y in zip(a[:3], b[:3], strict=True))


@pytest.fixture(scope="module")
def printed():
    return api.plan_print(Scene.load(FLOOR), "tangent")


def _hits(img, frame, points: np.ndarray, rgba, step: int = 1) -> int:
    """How many pixels along ``points`` (mm), sampled densely, show ``rgba``."""
    hits = 0
    for a, b in itertools.pairwise(points):
        for t in np.linspace(0.05, 0.95, 12):
            u, v = frame.px(a + t * (b - a))
            hits += _near(img.getpixel((math.floor(u), math.floor(v))), rgba)
    return hits


def test_the_whole_print_shows_its_travels_and_strokes(printed, tmp_path):
    d = print_figure(printed, None, [tmp_path / "p.png", tmp_path / "p.svg"])
    img = Image.open(tmp_path / "p.png").convert("RGB")
    assert img.size == (d.width, d.height)
    _, _, f = page(printed.scene)
    travels = [p.travel for lay in printed.layers for p in lay.passes if p.kind == "travel" and p.travel]
    floor = [t for t in travels if t.status == "exact" and not t.lift and len(t.points) >= 2]
    lifted = [t for t in travels if t.status == "exact" and t.lift and len(t.points) >= 2]
    assert floor and lifted
    t = max(floor, key=lambda t: t.length)
    assert _hits(img, f, np.asarray(t.points), to_rgba(TRAVEL_COLOUR)) >= 4
    t = max(lifted, key=lambda t: t.length)
    assert _hits(img, f, np.asarray(t.points), to_rgba(LIFT_COLOUR)) >= 4
    first = printed.plans[0]
    colours = order_colours(len(printed.strokes))
    order = [int(i) for i in printed.summary.get("order") or []] or list(range(len(printed.strokes)))
    colour = colours[order.index(first.stroke)]
    pts = np.concatenate([np.asarray(leg.points) for leg in first.legs if leg.status == "exact"])
    assert _hits(img, f, pts, colour) >= 10
    root = ET.parse(tmp_path / "p.svg").getroot()
    texts = [t.text for t in root.iter(f"{SVG}text")]
    for word in ("travel", "lifted travel", "stroke 1 (first)", "grey numbers: obstacle ids", "floor-plan"):
        assert word in texts, word
    assert root.attrib["viewBox"].split()[2:] == [str(d.width), str(d.height)]


def test_one_layer_alone_with_its_beads(printed, tmp_path):
    d = print_figure(printed, 0, [tmp_path / "l0.png"])
    assert Image.open(tmp_path / "l0.png").size == (d.width, d.height)
    assert any(t.text.startswith("bead (") for t in d.texts)
    assert any("layer 0" in t.text for t in d.texts)


def test_viridis_ends_as_matplotlib_takes_it():
    c = order_colours(3)
    assert _near(tuple(round(255 * v) for v in c[0]), (0x44 / 255, 0x01 / 255, 0x54 / 255), 1)
    assert all(0 <= v <= 1 for rgba in c for v in rgba)


def test_plan_on_a_print_writes_its_figures_without_matplotlib(tmp_path):
    code = (
        "import sys\n"
        f"sys.argv = ['beadpath', 'plan', {str(FLOOR)!r}, '-o', {str(tmp_path / 'out')!r}, "
        "'--plot-layer', '1']\n"
        "from beadpath.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print('matplotlib' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.splitlines()[-1] == "False"
    for name in ("plot.png", "plot-layer-1.png"):
        assert Image.open(tmp_path / "out" / name).format == "PNG"
    ET.parse(tmp_path / "out" / "plot.svg")
