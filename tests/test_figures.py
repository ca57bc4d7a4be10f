"""Static figures (issue 18, part 6): legends outside the data, labels that do not
overlap with 11 planners, spread as quantiles (never below zero), a scale bar, the bead
footprint and obstacle ids, SVGs with a viewBox; measured with matplotlib's renderer,
read back with Pillow and an XML parser."""

from __future__ import annotations

import itertools
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import beadpath as bp
import pytest
from beadpath.plotmarks import nice_length
from beadpath.study.analysis import point_stats, quantiles
from beadpath.study.figures import case_fig, summary_fig, sweep_fig

ROOT = Path(__file__).resolve().parent.parent
PLANNERS = [
    "tangent", "visibility", "astar", "theta_star", "lazy_theta_star", "dijkstra", "rrt",
    "rrt_star", "informed_rrt_star", "prm", "jump_point_search",
]  # fmt: skip


def _rows(k: int, n: int = 12) -> list[dict]:
    """A point's trials: a heavy tail of run times (a mean's interval would go below 0)."""
    rows = []
    for i in range(n):
        slow = i == n - 1
        rows.append(
            {
                "status": "exact" if i % 4 != 3 else "failed",
                "feasible": 1,
                "runtime_s": (2.0 if slow else 0.001 * (1 + i % 3)) * (1 + k / 10),
                "roughness": 5.0 + i + k,
                "turns": float(i % 5),
                "offset": 10.0 + k,
                "rmse": 3.0 + i / 3,
                "deviation": 1.0 + i / 100,
            }
        )
    return rows


@pytest.fixture(scope="module")
def renderer():
    import matplotlib

    matplotlib.use("Agg")
    return matplotlib


def _boxes_overlap(a, b) -> bool:
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def test_quantiles_stay_inside_the_data():
    vals = [0.001] * 9 + [5.0]
    med, q25, q75 = quantiles(vals)
    assert med == pytest.approx(0.001) and q25 >= 0 and q75 <= 5.0
    st = point_stats(_rows(0))
    _, lo, _ = st.runtime
    assert lo < 0  # the mean's normal interval of a heavy tail goes below zero ...
    assert st.spread["runtime"][1] > 0  # ... its quartiles do not
    assert nice_length(1000) == 200 and nice_length(8818.6) == 1000 and nice_length(37) == 5


def test_the_sweep_legend_covers_no_data_and_the_band_stays_above_zero(renderer):
    series = {
        (p, "random"): [(x, point_stats(_rows(k + x))) for x in (1, 2, 4, 8)] for k, p in enumerate(PLANNERS)
    }
    fig = sweep_fig(series, "obstacles", "a sweep", PLANNERS)
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    legend = fig.legends[0].get_window_extent(r)
    for ax in fig.axes:
        assert not _boxes_overlap(legend, ax.get_window_extent(r))
    runtime = fig.axes[1]
    for coll in runtime.collections:  # the bands (fill_between)
        for path in coll.get_paths():
            assert path.vertices[:, 1].min() >= 0
    assert runtime.get_ylim()[0] >= 0
    renderer.pyplot.close(fig)


def test_case_labels_do_not_overlap_with_eleven_planners(renderer):
    stats = {p: point_stats(_rows(k)) for k, p in enumerate(PLANNERS)}
    fig = case_fig(stats, "a case", PLANNERS)
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    labels = [t for t in fig.axes[0].get_yticklabels() if t.get_text()]
    assert [t.get_text() for t in labels] == PLANNERS
    boxes = [t.get_window_extent(r) for t in labels]
    for a, b in itertools.combinations(boxes, 2):
        assert not _boxes_overlap(a, b)
    titles = [ax.title.get_window_extent(r) for ax in fig.axes]
    for a, b in itertools.combinations(titles, 2):
        assert not _boxes_overlap(a, b)
    for ax in fig.axes:  # bars start at zero: no spread below it
        assert ax.get_xlim()[0] >= 0
        ticks = [t.get_window_extent(r) for t in ax.get_xticklabels() if t.get_text()]
        for a, b in itertools.combinations(ticks, 2):
            assert not _boxes_overlap(a, b)
    renderer.pyplot.close(fig)


def test_the_summary_legend_covers_no_data(renderer):
    table = {
        "closed": {p: {"roughness": 1.0 + k, "turns": 2.0, "offset": 3.0, "rmse": 1.0, "deviation": 1.1,
                       "runtime_s": 0.01 * (k + 1)} for k, p in enumerate(PLANNERS)},
    }  # fmt: skip
    fig = summary_fig(table, PLANNERS)
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    legend = fig.legends[0].get_window_extent(r)
    assert not _boxes_overlap(legend, fig.axes[0].get_window_extent(r))
    renderer.pyplot.close(fig)


def test_a_plan_figure_has_its_legend_scale_bar_ids_and_a_viewbox(tmp_path):
    from beadpath.plot import plot_result
    from PIL import Image

    scene = bp.Scene.load(ROOT / "examples/site-columns-and-walls.yaml")
    res = bp.plan(scene, "tangent")
    plot_result(res, tmp_path / "p.png", tmp_path / "p.svg")
    with Image.open(tmp_path / "p.png") as im:
        assert im.format == "PNG" and im.size[0] > im.size[1] > 300
    root = ET.parse(tmp_path / "p.svg").getroot()
    box = [float(v) for v in root.attrib["viewBox"].split()]
    assert box[:2] == [0, 0] and box[2] > 0 and box[3] > 0
    text = (tmp_path / "p.svg").read_text()
    # matplotlib writes text as glyphs, each with its character in a comment or id
    for word in ("clearance 25 mm", "bead (30 mm)", "200 mm"):
        assert word.replace(" ", "") in re.sub(r"\s", "", _svg_text(text)), word
    n = len(scene.obstacles.circles) + len(scene.obstacles.polygons)
    assert all(str(k) in _svg_text(text) for k in range(n))


@pytest.mark.parametrize("legend", [True, False])
def test_a_scene_figure_has_obstacle_ids_and_a_scale_bar(tmp_path, legend):
    from beadpath.plot import plot_scene

    scene = bp.Scene.load(ROOT / "examples/floor-plan.yaml")
    drawn = plot_scene(scene, [tmp_path / "s.png", tmp_path / "s.svg"], clearance=True, legend=legend)
    assert drawn.size[0] > drawn.size[1] > 300
    texts = set(_svg_texts((tmp_path / "s.svg").read_text()))
    n = scene.obstacles.count()
    assert {str(k) for k in range(n)} <= texts  # every id, each a text of its own
    assert "1 m" in texts  # the scale bar of a 9 m wide view
    assert ("grey numbers: obstacle ids" in texts) == legend


def _svg_texts(svg: str) -> list[str]:
    """Each text matplotlib drew into an SVG, whole (it keeps each in a comment)."""
    return [t.strip() for t in re.findall(r"<!--\s*(.*?)\s*-->", svg, re.S)]


def _svg_text(svg: str) -> str:
    """The strings matplotlib drew into an SVG (it keeps each text in a comment)."""
    return " ".join(re.findall(r"<!--\s*(.*?)\s*-->", svg, re.S))


def test_the_exported_svg_has_a_viewbox_of_the_workspace(tmp_path):
    from beadpath.export import load_settings, render

    scene = bp.Scene.load(ROOT / "examples/site-columns-and-walls.yaml")
    res = bp.plan(scene, "tangent")
    text = render(res, "svg", load_settings("concrete-pump"))["print.svg"]
    root = ET.fromstring(text)
    assert root.attrib["viewBox"].split()[2:] == [f"{scene.workspace.width:g}", f"{scene.workspace.height:g}"]
