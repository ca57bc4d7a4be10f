"""The plot and the ``plan`` command of a print (many structures, many layers): the
figure read back as a PNG (a travel's colour where the travel is), the summary tables,
the print flags overriding the scene's ``print:`` section, and ``--out``.

The prints are built by hand (:func:`hand_print`: straight walls, each leg one line,
travels straight) so that every pixel tested is known."""

from __future__ import annotations

import itertools
import json
import math
import re

import beadpath as bp
import numpy as np
import pytest
import yaml
from beadpath.cli import app
from beadpath.errors import InvalidInputError
from beadpath.plot import LIFT_COLOUR, TRAVEL_COLOUR, plot_print
from beadpath.print_result import Layer, Pass, PrintResult, Stroke, StrokePart, StrokePlan, Travel
from beadpath.toolpath import LegResult
from matplotlib.colors import to_rgb
from PIL import Image
from typer.testing import CliRunner

runner = CliRunner()

Point = tuple[float, float]


def _line(a: Point, b: Point) -> dict:
    return {"type": "line", "start": [float(a[0]), float(a[1])], "end": [float(b[0]), float(b[1])]}


def _leg(k: int, a: Point, b: Point) -> LegResult:
    d = math.dist(a, b)
    return LegResult(
        index=k, start=a, goal=b, status="exact", reason="", points=np.array([a, b], float),
        elements=[_line(a, b)], metrics={"length": d}, stats={}, runtime_s=0.0,
    )  # fmt: skip


def _travel(a: Point, b: Point, lift: bool = False, status: str = "exact") -> Travel:
    ok = status == "exact"
    return Travel(
        start=a, goal=b, status=status, reason="" if ok else "no clear travel", cause="" if ok else "travel",
        lift=lift, elements=[_line(a, b)] if ok else [],
        points=np.array([a, b], float) if ok else np.zeros((0, 2)),
        length=math.dist(a, b) if ok else math.inf,
    )  # fmt: skip


def hand_print(
    scene: bp.Scene,
    walls: list[tuple[list[Point], bool]],
    layers: int = 2,
    lifts: set[int] = frozenset(),
    height: float = 10.0,
) -> PrintResult:
    """A print of ``walls`` (vertices, closed) in list order, every layer the same: each
    wall one stroke planned straight, travels straight from one stroke's end to the next
    one's start (travel ``i`` of a layer lifted when ``i`` is in ``lifts``), and from the
    end of a layer to the start of the next."""
    strokes, plans = [], []
    for i, (verts, closed) in enumerate(walls):
        n = len(verts) if closed else len(verts) - 1
        strokes.append(
            Stroke(i, [tuple(map(float, v)) for v in verts], closed, [StrokePart(i, k) for k in range(n)],
                   scene.bead_width, scene.effective_clearance, 0, layers)
        )  # fmt: skip
        legs = [_leg(k, verts[k], verts[(k + 1) % len(verts)]) for k in range(n)]
        plans.append(
            StrokePlan(
                i, i, list(range(layers)), "exact", legs, {"length": sum(g.metrics["length"] for g in legs)}
            )
        )
    out_layers = []
    prev_end = None
    total_travel = 0.0
    n_travels = n_lifts = 0
    for k in range(layers):
        passes: list[Pass] = []
        length = 0.0
        travels = lifted = 0
        for i, s in enumerate(strokes):
            start = s.vertices[0]
            if prev_end is not None:
                t = _travel(prev_end, start, lift=travels in lifts)
                passes.append(Pass("travel", travel=t))
                length += t.length
                lifted += t.lift
                travels += 1
            passes.append(Pass("stroke", plan=i))
            prev_end = s.vertices[0] if s.closed else s.vertices[-1]
        metrics = {"travel_length": length, "travels": travels, "lifts": lifted, "starts": len(strokes)}
        band = (k * height, (k + 1) * height)
        out_layers.append(Layer(k, band[1], band, "exact", passes, metrics))
        total_travel += length
        n_travels += travels
        n_lifts += lifted
    counts = {"strokes": len(strokes), "starts": len(strokes) * layers, "travel_length": total_travel}
    return PrintResult(
        status="exact", planner="hand", params={}, seed=0, resolution=scene.bead_width, scene=scene,
        strokes=strokes, plans=plans, layers=out_layers, shifts=[],
        metrics={"length": sum(p.metrics["length"] for p in plans) * layers, "travel_length": total_travel,
                 "travels": n_travels, "lifts": n_lifts, "starts": len(strokes) * layers,
                 "strokes": len(strokes)},
        structure_metrics=[dict(p.metrics) for p in plans],
        summary={"before_join": counts, "after_join": counts, "order": list(range(len(strokes)))},
        options={"layer_mode": "all", "join": False, "order": "given", "seam": "aligned"},
        setup_s=0.0, runtime_s=0.0,
    )  # fmt: skip


#: Three walls of a floor: two open, one closed room; a column, a low slab (z 0..15: only
#: layer 0 meets it) and a high beam (z 25..40: only layer 2).
WALLS: list[tuple[list[Point], bool]] = [
    ([(100, 100), (900, 100)], False),
    ([(900, 300), (900, 900)], False),
    ([(200, 400), (600, 400), (600, 800), (200, 800)], True),
]


def _scene(**extra) -> bp.Scene:
    d = {
        "name": "three-walls",
        "workspace": {"width": 1000, "height": 1000},
        "bead_width": 20,
        "structure": {"kind": "open", "vertices": [[100, 100], [900, 100]]},
        "obstacles": {
            "circles": [[400, 250, 30], [750, 600, 30], [100, 950, 20]],
            "sources": [
                {"kind": "circles", "first": 0, "layer": "COLUMN", "z": [0, 3000]},
                {"kind": "circles", "first": 1, "layer": "SLAB", "z": [0, 15]},
                {"kind": "circles", "first": 2, "layer": "BEAM", "z": [25, 40]},
            ],
        },
    }
    d.update(extra)
    return bp.Scene.from_dict(d)


def _near(px: tuple[int, ...], colour: str, tol: int = 60) -> bool:
    want = [round(255 * c) for c in to_rgb(colour)]
    return sum(abs(int(a) - b) for a, b in zip(px[:3], want, strict=True)) <= tol


def _along(fig, img, a: Point, b: Point, colour: str, n: int = 40) -> int:
    """How many of ``n`` points on the segment a-b show ``colour`` (dashes leave gaps)."""
    hits = 0
    for t in np.linspace(0.1, 0.9, n):
        x, y = a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])
        hits += _near(img.getpixel(fig.pixel(x, y)), colour)
    return hits


# --------------------------------------------------------------------------- the plot


def test_plot_print_travels_where_they_are(tmp_path):
    res = hand_print(_scene(), WALLS, layers=3, lifts={1})
    out = tmp_path / "print.png"
    fig = plot_print(res, 0, out)
    img = Image.open(out).convert("RGB")
    assert img.size == fig.size
    # layer 0's travels: (900, 100) -> (900, 300) on the floor, (900, 900) -> (200, 400) lifted
    assert _along(fig, img, (900, 100), (900, 300), TRAVEL_COLOUR) >= 10
    assert _along(fig, img, (900, 900), (200, 400), LIFT_COLOUR) >= 5
    assert _along(fig, img, (900, 900), (200, 400), TRAVEL_COLOUR) == 0
    # nothing of a travel's colour where no travel is (a wall, the empty middle)
    assert _along(fig, img, (150, 100), (850, 100), TRAVEL_COLOUR) == 0
    assert _along(fig, img, (300, 550), (500, 550), TRAVEL_COLOUR) == 0
    # layer 0 has no travel from an earlier layer; layer 1 has (200, 400) -> (100, 100)
    assert _along(fig, img, (200, 400), (100, 100), TRAVEL_COLOUR) == 0
    fig1 = plot_print(res, 1, tmp_path / "l1.png")
    img1 = Image.open(tmp_path / "l1.png").convert("RGB")
    assert _along(fig1, img1, (200, 400), (100, 100), TRAVEL_COLOUR) >= 10


def test_plot_print_strokes_coloured_by_order(tmp_path):
    res = hand_print(_scene(), WALLS, layers=1)
    fig = plot_print(res, 0, tmp_path / "p.png")
    img = Image.open(tmp_path / "p.png").convert("RGB")
    from beadpath.plot import _order_colours

    first, _, last = _order_colours(3)
    # the first wall dark (viridis' start), the room light (its end)
    hits_first = sum(_near(img.getpixel(fig.pixel(x, 100)), first, 40) for x in range(200, 800, 25))
    hits_last = sum(_near(img.getpixel(fig.pixel(400, y)), last, 40) for y in (400,)) + sum(
        _near(img.getpixel(fig.pixel(600, y)), last, 40) for y in range(450, 750, 25)
    )
    assert hits_first >= 15 and hits_last >= 8


def test_plot_print_obstacles_of_the_layer(tmp_path):
    res = hand_print(_scene(), WALLS, layers=3)
    grey = []
    for k in range(3):
        fig = plot_print(res, k, tmp_path / f"l{k}.png", clearance=False)
        img = Image.open(tmp_path / f"l{k}.png").convert("RGB")
        slab, beam, column = (img.getpixel(fig.pixel(*c)) for c in ((750, 600), (100, 950), (400, 250)))
        assert column[0] != column[1] or column[1] != column[2]  # the column meets every layer: coloured
        grey.append((slab[0] == slab[1] == slab[2], beam[0] == beam[1] == beam[2]))
    # the slab (z 0..15) meets layer 0 and 1 (bands 0..10, 10..20), the beam (25..40) layers 2 only
    assert grey == [(False, True), (False, True), (True, False)]


def test_plot_print_whole_print_and_files(tmp_path):
    res = hand_print(_scene(), WALLS, layers=2, lifts={1})
    outs = [tmp_path / "all.png", tmp_path / "all.svg"]
    fig = plot_print(res, None, outs)
    img = Image.open(outs[0]).convert("RGB")
    assert _along(fig, img, (200, 400), (100, 100), TRAVEL_COLOUR) >= 10  # layer 1's first travel
    assert _along(fig, img, (900, 900), (200, 400), LIFT_COLOUR) >= 5
    assert outs[1].read_text().lstrip().startswith(("<?xml", "<svg"))
    with pytest.raises(InvalidInputError, match="layer"):
        plot_print(res, 7, tmp_path / "x.png")
    with pytest.raises(InvalidInputError, match="extension"):
        plot_print(res, 0, tmp_path / "x.txt")


def test_plot_print_travel_without_a_path(tmp_path):
    res = hand_print(_scene(), WALLS, layers=1)
    lay = res.layers[0]
    lay.passes[1] = Pass("travel", travel=_travel((900, 100), (900, 300), status="infeasible"))
    fig = plot_print(res, 0, tmp_path / "bad.png")
    img = Image.open(tmp_path / "bad.png").convert("RGB")
    assert _along(fig, img, (900, 100), (900, 300), "tab:red") >= 5
    assert _along(fig, img, (900, 100), (900, 300), TRAVEL_COLOUR) == 0


# --------------------------------------------------------------------------- the plan command

PRINT_SCENE = {
    "name": "three-walls",
    "workspace": {"width": 1000, "height": 1000},
    "bead_width": 20,
    "structures": [
        {"id": "south", "kind": "open", "vertices": [[100, 100], [900, 100]]},
        {"id": "east", "kind": "open", "vertices": [[900, 300], [900, 900]]},
        {"id": "room", "kind": "closed", "vertices": [[200, 400], [600, 400], [600, 800], [200, 800]]},
    ],
    "print": {"layers": 3, "layer_height": 10},
    "obstacles": _scene().obstacles.model_dump(mode="json", exclude_none=True),
}


@pytest.fixture
def fake_plan_print(monkeypatch):
    """``api.plan_print`` replaced by :func:`hand_print` of the scene's structures; the
    calls (scene, planner, keywords) are recorded."""
    from beadpath import api

    calls = []

    def fake(scene, planner="tangent", **kw):
        calls.append((scene, planner, kw))
        walls = [(list(map(tuple, s.vertices)), s.kind == "closed") for s in scene.print_structures()]
        res = hand_print(scene, walls, layers=scene.layer_count(), lifts={1}, height=scene.layer_height())
        res.planner = planner
        return res

    monkeypatch.setattr(api, "plan_print", fake, raising=False)
    return calls


def _write(tmp_path, data: dict, name: str = "print.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data))
    return p


def test_plan_print_scene_prints_the_tables(tmp_path, fake_plan_print):
    scene = _write(tmp_path, PRINT_SCENE)
    res = runner.invoke(app, ["plan", str(scene), "-o", str(tmp_path / "out"), "-p", "tangent"])
    assert res.exit_code == 0, res.output
    out = res.output
    for needle in (
        "joining",
        "structures",
        "layers (print order",
        "south",
        "east",
        "room",
        "print order: 0 (south)",
    ):
        assert needle in out, (needle, out)
    # 3 layers x 3 strokes = 9 pump starts; the per-structure rows give legs and layers
    assert re.search(r"│ tangent\s*│ exact\s*│\s*3 │\s*3 │\s*9 │", out), out
    assert re.search(r"│ 2\s*│ room\s*│ closed\s*│\s*4 │ 0-2", out), out
    # layer 0 has no travel from a layer before; layers 1-2 are alike: one row
    assert re.search(r"│ 0\s*│\s*10 │ exact\s*│ 0 1 2\s*│\s*3 │\s*2 │", out), out
    assert re.search(r"│ 1-2\s*│ 20-30 │ exact\s*│ 0 1 2\s*│\s*3 │\s*3 │", out), out
    called, planner, _ = fake_plan_print[0]
    assert planner == "tangent" and called.print.layer_mode == "all"


def test_plan_print_flags_override_the_print_section(tmp_path, fake_plan_print):
    scene = _write(tmp_path, PRINT_SCENE)
    before = scene.read_text()
    args = ["--layer-mode", "each", "--join", "--order", "given", "--seam", "staggered",
            "--max-layer-shift", "3", "--lift", "always"]  # fmt: skip
    res = runner.invoke(app, ["plan", str(scene), "-o", str(tmp_path / "out"), "--no-plot", *args])
    assert res.exit_code == 0, res.output
    got = fake_plan_print[0][0].print
    assert (got.layer_mode, got.join, got.order, got.seam, got.max_layer_shift, got.travel.lift) == (
        "each", True, "given", "staggered", 3.0, "always",
    )  # fmt: skip
    assert got.layers == 3 and got.layer_height == 10  # the rest of the section kept
    assert scene.read_text() == before  # the scene file is not touched
    res = runner.invoke(app, ["plan", str(scene), "-o", str(tmp_path / "out"), "--no-plot", "--no-join"])
    assert res.exit_code == 0 and fake_plan_print[1][0].print.join is False


def test_plan_print_flag_makes_a_one_structure_scene_a_print(tmp_path, fake_plan_print):
    one = {k: v for k, v in PRINT_SCENE.items() if k not in ("structures", "print")}
    one["structure"] = {"kind": "open", "vertices": [[100, 100], [900, 100]]}
    scene = _write(tmp_path, one)
    res = runner.invoke(
        app, ["plan", str(scene), "-o", str(tmp_path / "out"), "--no-plot", "--lift", "never"]
    )
    assert res.exit_code == 0, res.output
    got = fake_plan_print[0][0]
    assert got.is_print() and got.print.travel.lift == "never"


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--layer-mode", "some"], "--layer-mode"),
        (["--order", "random"], "--order"),
        (["--seam", "middle"], "--seam"),
        (["--lift", "sometimes"], "--lift"),
        (["--max-layer-shift", "-1"], "--max-layer-shift"),
    ],
)
def test_plan_print_bad_flags_exit_2(tmp_path, fake_plan_print, args, needle):
    scene = _write(tmp_path, PRINT_SCENE)
    res = runner.invoke(app, ["plan", str(scene), "-o", str(tmp_path / "out"), *args])
    assert res.exit_code == 2, res.output
    assert needle in res.output and "Traceback" not in res.output
    assert not fake_plan_print


def test_plan_print_problems_and_exit_1(tmp_path, monkeypatch):
    from beadpath import api
    from beadpath.print_result import LayerShift

    def fake(scene, planner="tangent", **kw):
        walls = [(list(map(tuple, s.vertices)), s.kind == "closed") for s in scene.print_structures()]
        res = hand_print(scene, walls, layers=2)
        res.layers[1].passes[1] = Pass("travel", travel=_travel((900, 100), (900, 300), status="infeasible"))
        res.layers[1].status = "infeasible"
        res.shifts.append(LayerShift(2, 1, 2, 1, 1, 7.5, 5.0))
        res.status = "infeasible"
        return res

    monkeypatch.setattr(api, "plan_print", fake, raising=False)
    scene = _write(tmp_path, PRINT_SCENE)
    res = runner.invoke(app, ["plan", str(scene), "-o", str(tmp_path / "out"), "--no-plot"])
    assert res.exit_code == 1, res.output
    assert "layer 1 travel (900, 100) -> (900, 300): infeasible (travel)" in res.output
    assert "layer 1 stroke 2 leg 1 (structure room leg 1): shifts 7.50 mm" in res.output


def test_plan_print_out_writes_the_files_and_the_plot(tmp_path, fake_plan_print):
    scene = _write(tmp_path, PRINT_SCENE)
    out = tmp_path / "out"
    res = runner.invoke(app, ["plan", str(scene), "-o", str(out)])
    assert res.exit_code == 0, res.output
    for name in ("toolpath.json", "toolpath.csv", "metrics.json", "plot.png", "plot.svg"):
        assert (out / name).stat().st_size > 0, name
    assert json.loads((out / "toolpath.json").read_text())["format"] == "beadpath.toolpath/2"
    assert Image.open(out / "plot.png").format == "PNG"
    data = json.loads((out / "toolpath.json").read_text())
    assert [s["id"] for s in data["scene"]["structures"]] == ["south", "east", "room"]
    res = runner.invoke(app, ["plan", str(scene), "-o", str(out), "--no-plot", "--plot-layer", "2"])
    assert res.exit_code == 0, res.output
    assert Image.open(out / "plot-layer-2.png").format == "PNG"
    res = runner.invoke(app, ["plan", str(scene), "-o", str(out), "--plot-layer", "3"])
    assert res.exit_code == 2 and "--plot-layer" in res.output and "0 .. 2" in res.output
    # a second run replaces the files; the scene is never touched
    before = scene.read_text()
    res = runner.invoke(app, ["plan", str(scene), "-o", str(out), "--join"])
    assert res.exit_code == 0, res.output
    assert json.loads((out / "toolpath.json").read_text())["scene"]["print"]["join"] is True
    assert scene.read_text() == before


def test_scene_plot_of_a_print_draws_every_structure(tmp_path):
    from beadpath.plot import plot_scene

    svg = tmp_path / "scene.svg"
    fig = plot_scene(bp.Scene.from_dict(PRINT_SCENE), [tmp_path / "scene.png", svg])
    text = svg.read_text()
    assert all(sid in text for sid in ("south", "east", "room"))
    img = Image.open(tmp_path / "scene.png").convert("RGB")
    green = [img.getpixel(fig.pixel(x, y)) for x, y in ((900, 300), (600, 800), (100, 100))]
    assert all(_near(px, "tab:green", 80) for px in green), green


# --------------------------------------------------------------------------- with the core's plan_print


def test_plan_print_with_the_core_writes_a_plot_of_its_travels(tmp_path):
    from beadpath.print_result import PrintResult

    scene = _write(tmp_path, PRINT_SCENE)
    out = tmp_path / "out"
    res = runner.invoke(app, ["plan", str(scene), "-p", "tangent", "-o", str(out), "--layer-mode", "each"])
    assert res.exit_code == 0, res.output
    assert "joining" in res.output and "room" in res.output
    result = PrintResult.load(out / "toolpath.json")
    assert result.options["layer_mode"] == "each" and len(result.layers) == 3
    fig = plot_print(result, 1, tmp_path / "layer1.png")
    img = Image.open(tmp_path / "layer1.png").convert("RGB")
    travels = [p.travel for p in result.layers[1].passes if p.kind == "travel" and p.travel is not None]
    assert travels
    for t in travels:
        colour = LIFT_COLOUR if t.lift else TRAVEL_COLOUR
        pts = np.asarray(t.points).reshape(-1, 2)
        hits = sum(_along(fig, img, tuple(a), tuple(b), colour, 10) for a, b in itertools.pairwise(pts))
        length = sum(math.dist(a, b) for a, b in itertools.pairwise(pts))
        assert hits or length < 60, (t.start, t.goal)
