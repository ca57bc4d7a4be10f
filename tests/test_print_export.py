"""A print (toolpath.json ``beadpath.toolpath/2``): the codec (save, load, csv, metrics.json,
v1 still read) and every exporter writing every structure and layer, read back by the
project's independent verify parsers (structure order, z per layer, pump starts, lifts).

The prints are built by hand: straight walls in a small workspace, one partial-height
column that only the lower layers meet (so a wall has two stroke plans), travels straight.
"""

from __future__ import annotations

import csv
import json
import math
import re
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
from beadpath.cli import app
from beadpath.errors import InvalidInputError
from beadpath.export import render, settings_from_dict, write_program
from beadpath.export.program import build_program
from beadpath.print_result import (
    PRINT_FORMAT,
    Layer,
    LayerShift,
    Pass,
    PrintResult,
    Stroke,
    StrokePart,
    StrokePlan,
    Travel,
    load_result,
)
from beadpath.toolpath import LegResult
from beadpath.verify import parse_gcode, parse_krl, parse_points, parse_rapid
from test_export_fixtures import detour, write_case
from typer.testing import CliRunner

H = 10.0  # layer height
LIFT = 20.0  # lift height of a lifted travel
WALL = [(100.0, 100.0), (900.0, 100.0)]  # structure 0, open
ROOM = [(1100.0, 100.0), (1500.0, 100.0), (1500.0, 400.0), (1100.0, 400.0)]  # structure 1, closed
COLUMN = (500.0, 100.0, 5.0)  # on the wall's line, z 0..15: meets layers 0 and 1 only


#: The scene knows ``structures:`` (issue 16's scene) or only ``structure:``.
MANY = hasattr(bp.Scene, "print_structures")


def scene() -> bp.Scene:
    data = {
        "name": "two-walls",
        "workspace": {"width": 2000, "height": 1000},
        "bead_width": 20,
        "obstacles": {
            "circles": [list(COLUMN)],
            "sources": [{"kind": "circles", "first": 0, "count": 1, "z": [0, 15]}],
        },
    }
    if MANY:
        data["structures"] = [
            {"id": "wall", "kind": "open", "vertices": [list(p) for p in WALL]},
            {"id": "room", "kind": "closed", "vertices": [list(p) for p in ROOM]},
        ]
        data["print"] = {"layers": 3, "layer_height": H, "travel": {"lift_height": LIFT}}
    else:
        data["structure"] = {"kind": "open", "vertices": [list(p) for p in WALL]}
    return bp.Scene.from_dict(data)


def _leg(i: int, elements: list[dict]) -> LegResult:
    pts = [elements[0]["start"]]
    length = 0.0
    for e in elements:
        if e["type"] == "line":
            pts.append(e["end"])
            length += math.dist(e["start"], e["end"])
        else:
            a0, a1 = math.radians(e["start_angle"]), math.radians(e["end_angle"])
            c, r = e["center"], e["radius"]
            pts += [
                [c[0] + r * math.cos(a0 + (a1 - a0) * t / 8), c[1] + r * math.sin(a0 + (a1 - a0) * t / 8)]
                for t in range(1, 9)
            ]
            length += r * abs(a1 - a0)
    last = elements[-1]
    goal = last["end"] if last["type"] == "line" else pts[-1]
    return LegResult(
        index=i,
        start=tuple(elements[0]["start"]),
        goal=tuple(goal),
        status="exact",
        reason="",
        points=np.asarray(pts, dtype=np.float64),
        elements=elements,
        metrics={"length": length},
        stats={},
        runtime_s=0.0,
    )


def _line(a, b) -> list[dict]:
    return [{"type": "line", "start": list(a), "end": list(b)}]


def _travel(a, b, lift=False) -> Pass:
    t = Travel(
        start=a,
        goal=b,
        status="exact",
        reason="",
        cause="",
        lift=lift,
        elements=_line(a, b),
        points=np.asarray([a, b], dtype=np.float64),
        length=math.dist(a, b),
    )
    return Pass("travel", travel=t)


def _stroke(plan: int, start_vertex: int = 0, reversed: bool = False) -> Pass:
    return Pass("stroke", plan=plan, start_vertex=start_vertex, reversed=reversed)


def make_print(layer_passes=None) -> PrintResult:
    """Three layers: the wall (around the column in layers 0, 1; straight in layer 2) and
    the room; the wall reversed in layer 1, the room's seam at vertex 0, 2, 3 (reversed)."""
    sc = scene()
    cx, cy, r = COLUMN
    around = detour(WALL[0], WALL[1], (cx, cy), r + 10 + 0.5, True)
    strokes = [
        Stroke(0, list(WALL), False, [StrokePart(0, 0)], 20.0, 10.0, 0, 3),
        Stroke(1, list(ROOM), True, [StrokePart(1, k) for k in range(4)], 20.0, 10.0, 0, 3),
    ]
    room_legs = [_leg(k, _line(ROOM[k], ROOM[(k + 1) % 4])) for k in range(4)]
    plans = [
        StrokePlan(0, 0, [0, 1], "exact", [_leg(0, around)], {"length": 0.0}),
        StrokePlan(1, 0, [2], "exact", [_leg(0, _line(*WALL))], {"length": 800.0}),
        StrokePlan(2, 1, [0, 1, 2], "exact", room_legs, {"length": 1400.0}),
    ]
    if layer_passes is None:
        layer_passes = [
            [_stroke(0), _travel(WALL[1], ROOM[0]), _stroke(2, 0)],
            [
                _travel(ROOM[0], WALL[1], lift=True),
                _stroke(0, reversed=True),
                _travel(WALL[0], ROOM[2], lift=True),
                _stroke(2, 2),
            ],
            [
                _travel(ROOM[2], WALL[0], lift=True),
                _stroke(1),
                _travel(WALL[1], ROOM[3]),
                _stroke(2, 3, reversed=True),
            ],
        ]
    layers = [
        Layer(k, (k + 1) * H, (k * H, (k + 1) * H), "exact", passes, {"starts": 2.0, "travel_length": 1.0})
        for k, passes in enumerate(layer_passes)
    ]
    return PrintResult(
        status="exact",
        planner="hand",
        params={},
        seed=0,
        resolution=20.0,
        scene=sc,
        strokes=strokes,
        plans=plans,
        layers=layers,
        shifts=[],
        metrics={"length": 6600.0, "starts": 6.0, "min_clearance": math.inf},
        structure_metrics=[{"length": 2400.0}, {"length": 4200.0}],
        summary={"before_join": {"strokes": 2}, "after_join": {"strokes": 2}, "order": [0, 1]},
        options={
            "layers": 3,
            "layer_height": H,
            "z0": 0.0,
            "travel": {"lift": "when_needed", "lift_height": LIFT},
        },
        setup_s=0.01,
        runtime_s=0.02,
    )


def _runs(moves):
    """Per printing run (between pump stops): (z, first point, last point)."""
    runs, cur = [], None
    for m in moves:
        if m.printing:
            if cur is None:
                cur = [m.start[2], m.start[:2], m.end[:2]]
                runs.append(cur)
            cur[2] = m.end[:2]
            assert m.start[2] == pytest.approx(m.end[2]) == pytest.approx(cur[0])
        else:
            cur = None
    return [(z, tuple(a), tuple(b)) for z, a, b in runs]


def _which(a) -> str:
    return "wall" if a[1] == pytest.approx(100) and a[0] < 1000 else "room"


#: The runs the print must have: (layer z, structure, start point).
EXPECTED = [
    (10.0, "wall", WALL[0]),
    (10.0, "room", ROOM[0]),
    (20.0, "wall", WALL[1]),
    (20.0, "room", ROOM[2]),
    (30.0, "wall", WALL[0]),
    (30.0, "room", ROOM[3]),
]


def _check_runs(moves) -> None:
    runs = _runs(moves)
    assert len(runs) == 6  # six pump starts: two strokes in each of three layers
    for (z, a, b), (ez, which, start) in zip(runs, EXPECTED, strict=True):
        assert z == pytest.approx(ez)
        assert _which(a) == which
        assert a == pytest.approx(start, abs=1e-3)
        if which == "room":
            assert b == pytest.approx(start, abs=1e-3)  # closed: back at its seam


def _lifts(moves) -> int:
    """Travels that run horizontally above their layer's print z."""
    n, prev_high = 0, False
    for m in moves:
        if m.printing:
            prev_high = False
            continue
        flat = m.start[2] == pytest.approx(m.end[2]) and math.dist(m.start[:2], m.end[:2]) > 1
        # print z 10, 20, 30; safe z 35 (approach, retreat); lifted: layer z + 20 = 40, 50
        high = flat and not any(m.end[2] == pytest.approx(z) for z in (10.0, 20.0, 30.0, 35.0))
        if high and not prev_high:
            n += 1
        prev_high = high
    return n


SETTINGS = {"base": "generic-marlin"}  # its layers: 5 come from the profile, so the plan's win


@pytest.fixture
def printed():
    return make_print()


# ----------------------------------------------------------------------------- the codec


def test_round_trip_and_files(tmp_path, printed):
    d = printed.to_dict()
    assert d["format"] == PRINT_FORMAT == "beadpath.toolpath/2"
    back = PrintResult.from_dict(json.loads(json.dumps(d)))
    assert back.to_dict() == d
    assert back.layers[1].passes[0].travel.lift is True
    assert back.plans[2].legs[3].elements == printed.plans[2].legs[3].elements
    assert back.metrics["min_clearance"] == math.inf
    paths = printed.save(tmp_path / "out")
    assert set(paths) == {"toolpath.json", "toolpath.csv", "metrics.json"}
    loaded = load_result(paths["toolpath.json"])
    assert isinstance(loaded, PrintResult) and loaded.to_dict()["strokes"] == d["strokes"]
    assert PrintResult.load(paths["toolpath.json"]).status == "exact"
    rows = list(csv.reader(paths["toolpath.csv"].open()))
    assert rows[0] == ["layer", "pass", "kind", "stroke", "structure", "leg", "index", "x", "y"]
    layer1 = [r for r in rows[1:] if r[0] == "1"]
    assert layer1[0][2] == "travel"
    wall = [r for r in layer1 if r[2] == "stroke" and r[4] == "0"]
    assert (float(wall[0][7]), float(wall[0][8])) == WALL[1]  # reversed: from its last vertex
    room = [r for r in layer1 if r[2] == "stroke" and r[4] == "1"]
    assert (float(room[0][7]), float(room[0][8])) == ROOM[2] and room[0][5] == "2"  # seam at vertex 2
    m = json.loads(paths["metrics.json"].read_text())
    assert m["format"] == PRINT_FORMAT and len(m["layers"]) == 3 and len(m["structures"]) == 2
    assert m["plans"][0]["layers"] == [0, 1] and m["aggregate"]["runtime_s"] == 0.02


def test_v1_still_reads_as_a_plan(tmp_path):
    _, tp = write_case(tmp_path, "open")
    assert isinstance(load_result(tp), bp.PlanResult)


def test_load_result_refuses_other_formats(tmp_path):
    p = tmp_path / "t.json"
    p.write_text(json.dumps({"format": "beadpath.toolpath/9"}))
    with pytest.raises(InvalidInputError, match=r"invalid format = 'beadpath.toolpath/9'"):
        load_result(p)


@pytest.mark.parametrize(
    ("path", "value", "field"),
    [
        (("layers", 1, "passes", 0, "travel", "lift"), "yes", "layers[1].passes[0].travel.lift"),
        (("plans", 0, "stroke"), 9, "plans[0].stroke"),
        (("layers", 2, "passes", 1, "plan"), 7, "layers[2].passes[1].plan"),
        (("strokes", 1, "vertices", 2), [1, "x"], "strokes[1].vertices[2]"),
        (("layers", 0, "band"), [10, 0], "layers[0].band"),
        (("layers", 0, "passes", 0, "kind"), "jump", "layers[0].passes[0].kind"),
        (("plans", 2, "legs", 1, "elements", 0, "type"), "spline", "plans[2].legs[1].elements[0] type"),
        (("layers", 0, "passes", 2, "start_vertex"), 4, "layers[0].passes[2].start_vertex"),
    ],
)
def test_bad_fields_are_named(tmp_path, printed, path, value, field):
    d = json.loads(json.dumps(printed.to_dict()))
    node = d
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    p = tmp_path / "toolpath.json"
    p.write_text(json.dumps(d))
    with pytest.raises(InvalidInputError, match=re.escape(f"{p}: invalid {field}")):
        load_result(p)


def test_missing_key_is_named(tmp_path, printed):
    d = json.loads(json.dumps(printed.to_dict()))
    del d["layers"][1]["passes"][0]["travel"]["goal"]
    p = tmp_path / "toolpath.json"
    p.write_text(json.dumps(d))
    with pytest.raises(InvalidInputError, match=r"invalid layers\[1\]\.passes\[0\]\.travel\.goal: missing"):
        bp.export.load_toolpath(p)


# ----------------------------------------------------------------------------- the program


def test_program_layers_passes_and_lifts(printed):
    prog = build_program(printed, settings_from_dict(SETTINGS))
    assert prog.layers == 3 and prog.layer_height == H and prog.meta["lifts"] == 3
    prints = [m for m in prog.moves if m.kind == "print"]
    assert {m.layer: m.end[2] for m in prints} == {0: 10.0, 1: 20.0, 2: 30.0}
    order = []
    for m in prints:
        key = (m.layer, m.structure)
        if not order or order[-1] != key:
            order.append(key)
    assert order == [(0, 0), (0, 1), (1, 0), (1, 1), (2, 0), (2, 1)]
    lifted = [
        m
        for m in prog.moves
        if m.kind == "travel" and m.start and m.end[2] == pytest.approx(m.layer * H + H + LIFT)
    ]
    assert lifted and all(m.layer in (1, 2) for m in lifted)
    # the layer-1 wall runs backwards and goes round the column; layer 2 is straight
    wall1 = [m for m in prints if m.layer == 1 and m.structure == 0]
    assert wall1[0].start[:2] == pytest.approx(WALL[1]) and wall1[-1].end[:2] == pytest.approx(WALL[0])
    assert min(m.end[1] for m in wall1) < 100 - 10 or max(m.end[1] for m in wall1) > 100 + 10
    wall2 = [m for m in prints if m.layer == 2 and m.structure == 0]
    assert len(wall2) == 1
    # E uses the stroke's bead width x the plan's layer height
    assert prog.e_of(wall2[0]) == pytest.approx(20 * H * 800 / (math.pi * 1.75**2 / 4))
    assert "layers from the plan" in prog.note


@pytest.mark.parametrize("gcode", [{}, {"gcode": {"arcs": "g2g3", "e_mode": "absolute"}}])
def test_gcode_reads_back(tmp_path, printed, gcode):
    s = settings_from_dict({**SETTINGS, **gcode})
    (path,) = write_program(printed, "gcode", s, tmp_path / "print.gcode")
    text = path.read_text()
    assert "; layers from the plan (beadpath.toolpath/2): 3 layers" in text
    assert ";LAYER:2 Z=30.0000" in text and "; stroke 1 structure 1 leg 3" in text
    parsed = parse_gcode(text, str(path), e_mode="relative")
    _check_runs(parsed.moves)
    assert _lifts(parsed.moves) == 3
    if gcode:
        assert any(m.arc is not None for m in parsed.moves)


@pytest.mark.parametrize("rapid", [{}, {"rapid": {"extrusion": "triggl", "arcs": "movec"}}])
def test_rapid_reads_back(tmp_path, printed, rapid):
    paths = write_program(printed, "rapid", settings_from_dict({**SETTINGS, **rapid}), tmp_path / "print.mod")
    parsed = parse_rapid(paths[0])
    _check_runs(parsed.moves)
    assert _lifts(parsed.moves) == 3


def test_krl_reads_back(tmp_path, printed):
    paths = write_program(printed, "krl", settings_from_dict(SETTINGS), tmp_path / "bp_print.src")
    parsed = parse_krl(paths[0])
    _check_runs(parsed.moves)
    assert _lifts(parsed.moves) == 3


@pytest.mark.parametrize("fmt", ["csv", "json"])
def test_points_read_back(printed, fmt):
    texts = render(printed, fmt, settings_from_dict(SETTINGS))
    (text,) = texts.values()
    parsed = parse_points(text, "p", kind=fmt)
    _check_runs(parsed.moves)
    assert _lifts(parsed.moves) == 3
    if fmt == "csv":
        head = text.splitlines()[0]
        assert head == "x,y,z,speed,extrude,layer,leg,stroke,structure"


def test_svg_and_wkt(printed):
    svg = next(iter(render(printed, "svg", settings_from_dict(SETTINGS)).values()))
    assert all(f'inkscape:label="layer {k} z={(k + 1) * 10:g}"' in svg for k in range(3))
    # the column (z 0..15) is drawn in layers 0 and 1 only
    groups = svg.split('<g id="layer-')
    assert "<circle" not in groups[0].split('<g id="obstacles">')[1]
    assert ['cx="500.000"' in g for g in groups[1:]] == [True, True, False]
    wkt = next(iter(render(printed, "wkt", settings_from_dict(SETTINGS)).values())).splitlines()
    assert len(wkt) == 3 and all(line.count("(") == 3 for line in wkt)  # two strokes a layer


def test_meeting_strokes_get_a_pump_stop(tmp_path, printed):
    # the room printed right after itself in one layer: the stroke ends where the next starts
    res = make_print([[_stroke(2, 0), _stroke(2, 0)]])
    s = settings_from_dict(SETTINGS)
    assert len(_runs(parse_rapid(write_program(res, "rapid", s, tmp_path / "p.mod")[0]).moves)) == 2
    assert len(_runs(parse_krl(write_program(res, "krl", s, tmp_path / "bp_print.src")[0]).moves)) == 2
    texts = render(res, "csv", settings_from_dict(SETTINGS))
    parsed = parse_points(next(iter(texts.values())), "p")
    assert len(_runs(parsed.moves)) == 2
    gcode = next(iter(render(res, "gcode", settings_from_dict(SETTINGS)).values()))
    assert len(_runs(parse_gcode(gcode, "g", e_mode="relative").moves)) == 2


# ----------------------------------------------------------------------------- refusals


@pytest.mark.parametrize(
    ("settings", "field"),
    [
        ({"layers": 5}, "layers"),
        ({"layer_height": 12}, "layer_height"),
        ({"layers": None, "wall_height": 40, "layer_height": 10}, "wall_height"),
        ({"z_offset": 3}, "z_offset"),
        ({"bead": {"width": 25}}, "bead.width"),
    ],
)
def test_contradicting_settings_are_refused(printed, settings, field):
    s = settings_from_dict({**SETTINGS, **settings})
    with pytest.raises(InvalidInputError, match=rf"invalid {field} = .*the plan's layers and heights win"):
        render(printed, "gcode", s)


def test_agreeing_settings_and_profiles_pass(printed):
    for data in (
        {"base": "gantry-pump"},  # layer_height 10, wall_height 100 from the profile: not explicit
        {**SETTINGS, "layers": 3, "layer_height": 10, "z_offset": 0, "bead": {"width": 20}},
        {**SETTINGS, "layers": None, "wall_height": 30},
    ):
        render(printed, "gcode", settings_from_dict(data))
    render(printed, "gcode", bp.export.PrintSettings(layers=3))


def test_refusals_name_the_part(printed):
    res = make_print()
    res.layers[1].passes[0].travel.status = "infeasible"
    with pytest.raises(InvalidInputError, match=r"layers\[1\]\.passes\[0\]\.travel\.status = 'infeasible'"):
        render(res, "gcode", settings_from_dict(SETTINGS))
    res = make_print()
    del res.layers[1].passes[2]  # no travel from the wall's end to the room's seam
    with pytest.raises(InvalidInputError, match=r"layers\[1\]\.passes\[2\] = stroke 1 from \(1500, 400\)"):
        render(res, "gcode", settings_from_dict(SETTINGS))
    if MANY:
        res = make_print()
        res.strokes[1].parts[2] = StrokePart(2, 0)
        with pytest.raises(
            InvalidInputError, match=r"strokes\[1\]\.parts\[2\]\.structure = 2: the scene has 2"
        ):
            render(res, "gcode", settings_from_dict(SETTINGS))
        res.strokes[1].parts[2] = StrokePart(0, 1)
        with pytest.raises(
            InvalidInputError, match=r"strokes\[1\]\.parts\[2\]\.leg = 1: structure 0 has 1 legs"
        ):
            render(res, "gcode", settings_from_dict(SETTINGS))
    res = make_print()
    res.plans[2].legs[1].status = "failed"
    with pytest.raises(InvalidInputError, match=r"plans\[2\]\.legs\[1\]\.status = 'failed'"):
        render(res, "gcode", settings_from_dict(SETTINGS))
    res = make_print()
    res.shifts = [LayerShift(0, 0, 0, 0, 2, 15.5, 5.0)]
    with pytest.raises(InvalidInputError, match=r"shifts\[0\] = 15.5 mm"):
        render(res, "gcode", settings_from_dict(SETTINGS))


def test_check_print_uses_the_layers_obstacles(printed):
    # the straight wall is clear in layer 2 (the column ends at z 15) but not in layer 0
    res = make_print()
    res.plans[1].layers = [0]  # but layer 2 prints it
    with pytest.raises(
        InvalidInputError, match=r"layers\[2\]\.passes\[1\]\.plan = 1: plan 1 was planned for"
    ):
        render(res, "gcode", settings_from_dict(SETTINGS))
    res.plans[1].layers = [0, 2]
    with pytest.raises(
        InvalidInputError, match=r"plans\[1\]\.legs\[0\]\.elements\[0\].*comes .* from circle 0"
    ):
        render(res, "gcode", settings_from_dict(SETTINGS))
    res = make_print()
    t = res.layers[1].passes[0].travel
    t.elements = _line(t.start, (1200.0, 100.0))  # ends off its goal
    with pytest.raises(InvalidInputError, match=r"layers\[1\]\.passes\[0\]\.travel\.elements\[0\]\.end"):
        render(res, "gcode", settings_from_dict(SETTINGS))


# ----------------------------------------------------------------------------- the CLI


def test_cli_exports_a_print(tmp_path, printed):
    paths = printed.save(tmp_path / "out")
    res = CliRunner().invoke(
        app, ["export", str(paths["toolpath.json"]), "--format", "gcode", "-o", str(tmp_path / "p.gcode")]
    )
    assert res.exit_code == 0, res.output
    _check_runs(parse_gcode((tmp_path / "p.gcode").read_text(), "p", e_mode="relative").moves)
    bad = tmp_path / "bad.yaml"
    bad.write_text("base: generic-marlin\nlayer_height: 7\n")
    res = CliRunner().invoke(
        app, ["export", str(paths["toolpath.json"]), "-s", str(bad), "-o", str(tmp_path / "q.gcode")]
    )
    assert res.exit_code == 2 and "layer_height" in res.output and not Path(tmp_path / "q.gcode").exists()


# ----------------------------------------------------------------------------- random prints


def random_print(seed: int) -> PrintResult:
    """Open walls and closed rooms on rows of an empty workspace, each in its own layers
    (random start layer and count), printed in a random order per layer with random seams
    and directions; travels straight, some lifted."""
    rng = np.random.default_rng(seed)
    strokes, plans = [], []
    structures = []
    for i in range(int(rng.integers(2, 6))):
        y = 100.0 + 150 * i
        x0 = float(rng.integers(1, 5)) * 100
        if rng.random() < 0.5:
            v = [(x0, y), (x0 + 400, y), (x0 + 400, y + 80)]
            closed = False
        else:
            v = [(x0, y), (x0 + 300, y), (x0 + 300, y + 90), (x0, y + 90)]
            closed = True
        first, n = int(rng.integers(0, 3)), int(rng.integers(1, 4))
        structures.append(
            {
                "kind": "closed" if closed else "open",
                "vertices": [list(p) for p in v],
                "layers": n,
                "start_layer": first,
            }
        )
        legs = len(v) if closed else len(v) - 1
        strokes.append(Stroke(i, v, closed, [StrokePart(i, k) for k in range(legs)], 20.0, 10.0, first, n))
        plans.append(
            StrokePlan(
                i,
                i,
                list(range(first, first + n)),
                "exact",
                [_leg(k, _line(v[k], v[(k + 1) % len(v)])) for k in range(legs)],
                {},
            )
        )
    data = {"name": f"random-{seed}", "workspace": {"width": 2000, "height": 1000}, "bead_width": 20}
    if MANY:
        data["structures"] = structures
        data["print"] = {"layer_height": H, "travel": {"lift_height": LIFT}}
    else:
        data["structure"] = {"kind": "open", "vertices": [[10, 10], [20, 10]]}
    res = make_print()
    res.scene, res.strokes, res.plans, res.layers = bp.Scene.from_dict(data), strokes, plans, []
    pos = None
    for k in range(max(s.first_layer + s.layers for s in strokes)):
        passes = []
        here = [s for s in strokes if s.first_layer <= k < s.first_layer + s.layers]
        for j in rng.permutation(len(here)).tolist():
            s = here[j]
            p = _stroke(
                s.index, int(rng.integers(0, len(s.vertices))) if s.closed else 0, bool(rng.random() < 0.5)
            )
            start, end = _ends(res, p)
            if pos is not None and pos != start:
                passes.append(_travel(pos, start, lift=bool(rng.random() < 0.5)))
            passes.append(p)
            pos = end
        res.layers.append(Layer(k, (k + 1) * H, (k * H, (k + 1) * H), "exact", passes, {}))
    return res


def _ends(res: PrintResult, p: Pass):
    """Where a stroke pass starts and ends."""
    legs = res.pass_legs(p)
    start = legs[0][1].goal if legs[0][2] else legs[0][1].start
    end = legs[-1][1].start if legs[-1][2] else legs[-1][1].goal
    return start, end


@pytest.mark.parametrize("seed", range(6))
def test_random_prints_read_back_in_every_format(tmp_path, seed):
    res = random_print(seed)
    want = [(layer.z, ps) for layer in res.layers for ps in layer.passes if ps.kind == "stroke"]
    lifts = sum(1 for layer in res.layers for ps in layer.passes if ps.kind == "travel" and ps.travel.lift)
    s = settings_from_dict(SETTINGS)
    res = PrintResult.from_dict(json.loads(json.dumps(res.to_dict())))  # through the file form
    programs = {
        "gcode": parse_gcode(next(iter(render(res, "gcode", s).values())), "g", e_mode="relative"),
        "rapid": parse_rapid(write_program(res, "rapid", s, tmp_path / "p.mod")[0]),
        "krl": parse_krl(write_program(res, "krl", s, tmp_path / "bp_print.src")[0]),
        "csv": parse_points(next(iter(render(res, "csv", s).values())), "c"),
    }
    for fmt, parsed in programs.items():
        runs = _runs(parsed.moves)
        assert len(runs) == len(want), fmt  # one pump start per stroke pass
        for (z, a, b), (wz, ps) in zip(runs, want, strict=True):
            start, end = _ends(res, ps)
            assert z == pytest.approx(wz), fmt
            assert a == pytest.approx(start, abs=1e-3) and b == pytest.approx(end, abs=1e-3), fmt
        high = [m for m in parsed.moves if not m.printing and m.start[2] == pytest.approx(m.end[2])]
        lifted = (
            {round(m.end[2], 3) for m in high}
            - {round(z, 3) for z, _ in want}
            - {round(max(z for z, _ in want) + 5, 3)}
        )
        assert all(any(z == pytest.approx(x.z + LIFT) for x in res.layers) for z in lifted), fmt
        if lifts == 0:
            assert not lifted, fmt


# ----------------------------------------------------------------------------- real plans


def _real_scene(lift: str, seam: str) -> bp.Scene:
    return bp.Scene.from_dict(
        {
            "name": "real",
            "workspace": {"width": 3000, "height": 2000},
            "bead_width": 20,
            "structures": [
                {"id": "a", "kind": "open", "vertices": [[200, 200], [1400, 200], [1400, 900]]},
                {
                    "id": "b",
                    "kind": "closed",
                    "vertices": [[1800, 300], [2600, 300], [2600, 1200], [1800, 1200]],
                },
                {
                    "id": "c",
                    "kind": "open",
                    "vertices": [[200, 1500], [1500, 1500]],
                    "layers": 2,
                    "start_layer": 1,
                },
                {"id": "t", "kind": "open", "vertices": [[800, 200], [800, 800]]},
            ],
            "print": {"layers": 4, "layer_height": 10, "seam": seam, "join": True, "travel": {"lift": lift}},
            "obstacles": {
                "circles": [[1000, 900, 40], [2200, 800, 60], [600, 1500, 30]],
                "polygons": [[[1000, 1100], [1300, 1100], [1300, 1300], [1000, 1300]]],
                "sources": [{"kind": "circles", "first": 2, "count": 1, "z": [0, 15]}],
            },
        }
    )


@pytest.mark.skipif(not hasattr(bp, "plan_print"), reason="needs bp.plan_print")
@pytest.mark.parametrize(
    ("lift", "seam"), [("always", "staggered"), ("when_needed", "aligned"), ("never", "vertex")]
)
def test_real_plans_export_every_layer_and_pump_start(tmp_path, lift, seam):
    res = bp.plan_print(_real_scene(lift, seam), "tangent")
    assert res.exact
    paths = res.save(tmp_path / "out")
    res = load_result(paths["toolpath.json"])
    want = [(layer.z, ps) for layer in res.layers for ps in layer.passes if ps.kind == "stroke"]
    lifted = sum(1 for layer in res.layers for ps in layer.passes if ps.kind == "travel" and ps.travel.lift)
    assert len(want) == res.summary["after_join"]["starts"]
    s = settings_from_dict({"base": "gantry-pump"})
    prog = build_program(res, s)
    assert prog.meta["lifts"] == lifted == res.metrics.get("lifts", lifted)
    programs = {
        "gcode": parse_gcode(
            write_program(res, "gcode", s, tmp_path / "p.gcode")[0].read_text(), "g", e_mode="relative"
        ),
        "rapid": parse_rapid(write_program(res, "rapid", s, tmp_path / "p.mod")[0]),
        "krl": parse_krl(write_program(res, "krl", s, tmp_path / "bp_print.src")[0]),
        "json": parse_points(
            write_program(res, "json", s, tmp_path / "p.json")[0].read_text(), "j", kind="json"
        ),
    }
    for fmt, parsed in programs.items():
        runs = _runs(parsed.moves)
        assert len(runs) == len(want), fmt
        for (z, a, b), (wz, ps) in zip(runs, want, strict=True):
            start, end = _ends(res, ps)
            assert z == pytest.approx(wz) and a == pytest.approx(start, abs=1e-3), fmt
            assert b == pytest.approx(end, abs=1e-3), fmt
    res2 = CliRunner().invoke(
        app, ["export", str(paths["toolpath.json"]), "-f", "krl", "-o", str(tmp_path / "cli.src")]
    )
    assert res2.exit_code == 0, res2.output
