"""Export: settings, every format, and an independent G-code parser (gcodeparser) agreeing
with the extrusion totals, the layer heights and the toolpath geometry."""

from __future__ import annotations

import math
import re
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
from beadpath.export import FORMATS, build_program, load_settings, render, settings_from_dict, write_program
from beadpath.export.program import Arc, arc_polyline
from beadpath.export.settings import SettingsError, profile_names
from beadpath.verify import toolpath_shapes
from beadpath.verify.geometry import path_distance
from gcodeparser import parse_gcode_lines
from test_export_fixtures import write_case

GCODE_VARIANTS = [
    {"base": "generic-marlin"},
    {"base": "generic-marlin", "gcode": {"e_mode": "absolute"}, "layers": 3},
    {"base": "generic-marlin", "gcode": {"arcs": "g2g3"}, "open_wall": "alternate", "layers": 4},
    {"base": "gantry-pump"},
    {"base": "gantry-pump", "gcode": {"arcs": "polyline", "e_mode": "absolute"}, "open_wall": "travel"},
    {
        "base": "gantry-pump",
        "bead": {"shape": "rectangle", "width": 12},
        "layer_height": 4,
        "wall_height": 20,
    },
]


@pytest.fixture(scope="module", params=["open", "closed"])
def case(request, tmp_path_factory):
    scene_path, tp_path = write_case(tmp_path_factory.mktemp(request.param), request.param)
    return request.param, scene_path, tp_path, bp.PlanResult.load(tp_path)


# ----------------------------------------------------------------------------- settings


def test_profiles_load_and_resolve():
    assert {"generic-marlin", "gantry-pump"} <= set(profile_names())
    g = load_settings()  # default: generic
    assert g.name == "generic-marlin" and g.gcode.e_mode == "relative" and g.gcode.arcs == "polyline"
    assert g.resolved_layer_height(20) == 10 and g.resolved_layers(20) == 5
    p = load_settings("gantry-pump")
    assert p.feedstock.kind == "volumetric" and p.feedstock.area == 1.0
    assert p.resolved_layers(20) == 10  # wall_height 100 / layer 10
    # stadium: (w - h) h + pi h^2 / 4
    assert p.bead_area(30) == pytest.approx(20 * 10 + math.pi * 25)
    s = settings_from_dict({"base": "gantry-pump", "layers": 3})  # layers replaces wall_height
    assert s.resolved_layers(20) == 3


@pytest.mark.parametrize(
    ("data", "field"),
    [
        ({"feedstock": {"diameter": -1.75}}, "feedstock.diameter"),
        ({"layer_height": 0}, "layer_height"),
        ({"print_speed": "fast"}, "print_speed"),
        ({"bead": {"shape": "oval"}}, "bead.shape"),
        ({"gcode": {"e_mode": "sometimes"}}, "gcode.e_mode"),
        ({"gcode": {"e_decimals": 3}}, "gcode.e_decimals"),
        ({"gcode": {"start": "G0 Z{nozzle_z}"}}, "gcode.start"),
        ({"layer_height": 3, "wall_height": 10}, "wall_height"),
        ({"layers": 2, "wall_height": 10}, "layers"),
        ({"rapid": {"quaternion": [1, 1, 0, 0]}}, "rapid.quaternion"),
        ({"krl": {"base": 0}}, "krl.base"),
        ({"colour": "red"}, "colour"),
        ({"base": "no-such-profile"}, "base"),
    ],
)
def test_bad_settings_name_the_field(data, field):
    with pytest.raises(SettingsError, match=rf"invalid {re.escape(field)} = "):
        settings_from_dict(data)


def test_stadium_narrower_than_layer_names_the_field():
    s = settings_from_dict({"bead": {"shape": "stadium", "width": 5}, "layer_height": 8})
    with pytest.raises(SettingsError, match=r"invalid bead\.width = 5"):
        s.bead_area(20)


def test_settings_file_errors_name_the_file(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text("base: generic-marlin\ntravel_speed: -3\n")
    with pytest.raises(SettingsError, match=r"s\.yaml: invalid travel_speed = -3"):
        load_settings(p)
    p.write_text("layers: [1, 2\n")
    with pytest.raises(SettingsError, match="cannot parse"):
        load_settings(p)


# ----------------------------------------------------------------------------- program


def test_circumscribed_polyline_stays_outside_and_near_the_arc():
    arc = Arc(3.0, -2.0, 25.0, 0.3, -2.1)
    tol = 0.02
    pts = np.array(arc_polyline(arc, tol))
    assert np.allclose(pts[0], arc.point(0)) and np.allclose(pts[-1], arc.point(1))
    radii = np.hypot(pts[:, 0] - 3, pts[:, 1] + 2)
    assert (radii >= 25 - 1e-9).all() and (radii <= 25 + tol + 1e-9).all()
    # every segment keeps >= r from the centre (each is tangent to the arc)
    a, b = pts[:-1], pts[1:]
    ab = b - a
    t = np.clip(((np.array([3.0, -2.0]) - a) * ab).sum(1) / (ab**2).sum(1), 0, 1)
    near = a + t[:, None] * ab
    assert (np.hypot(near[:, 0] - 3, near[:, 1] + 2) >= 25 - 1e-9).all()


def test_partial_toolpath_is_refused(case):
    _, _, _, result = case
    result.legs[0].status = "infeasible"
    try:
        with pytest.raises(bp.InvalidInputError, match=r"legs\[0\]\.status"):
            build_program(result, load_settings())
    finally:
        result.legs[0].status = "exact"


# ----------------------------------------------------------------------------- G-code


def _independent_read(text: str):
    """Moves per gcodeparser: (line, cmd, start xyz, end xyz, E delta, I, J)."""
    pos = {"X": None, "Y": None, "Z": None}
    e_abs = False
    e_last = 0.0
    out = []
    for g in parse_gcode_lines(text):
        letter, num = g.command
        if (letter, num) == ("M", 82):
            e_abs = True
        elif (letter, num) == ("M", 83):
            e_abs = False
        elif (letter, num) == ("G", 92):
            e_last = float(g.params.get("E", 0.0))
        elif letter == "G" and num in (0, 1, 2, 3):
            start = dict(pos)
            for ax in "XYZ":
                if ax in g.params:
                    pos[ax] = float(g.params[ax])
            de = 0.0
            if "E" in g.params:
                e = float(g.params["E"])
                de = e - e_last if e_abs else e
                e_last = e if e_abs else e_last
            out.append((g.line_index + 1, num, start, dict(pos), de, g.params.get("I"), g.params.get("J")))
    return out


@pytest.mark.parametrize("variant", GCODE_VARIANTS, ids=[f"variant{i}" for i in range(len(GCODE_VARIANTS))])
def test_gcode_agrees_with_independent_parser(case, variant):
    _name, _, _, result = case
    s = settings_from_dict(variant)
    text = render(result, "gcode", s)["print.gcode"]
    lines = text.splitlines()
    assert "G21" in [ln.split(";")[0].strip() for ln in lines]
    assert "G90" in [ln.split(";")[0].strip() for ln in lines]
    if s.gcode.e_mode == "relative":
        assert any(ln.startswith("M83") for ln in lines)
    else:
        i = next(k for k, ln in enumerate(lines) if ln.startswith("M82"))
        assert lines[i + 1].startswith("G92 E0")
    for ln in (ln for ln in lines if ln.startswith(("G1", "G2", "G3"))):
        for e in re.findall(r"\bE(-?\d+\.?\d*)", ln.split(";")[0]):
            assert len(e.split(".")[1]) >= 5, ln
    assert sum(ln.startswith(";LAYER:") for ln in lines) == s.resolved_layers(result.scene.bead_width)
    assert any(ln.startswith("; leg ") for ln in lines)

    w = result.scene.bead_width
    h = s.resolved_layer_height(w)
    layers = s.resolved_layers(w)
    moves = _independent_read(text)
    printing = [m for m in moves if m[4] > 0]
    assert printing and all(m[1] in (1, 2, 3) for m in printing)
    assert all(m[1] == 0 for m in moves if m[4] == 0 and m[2]["X"] is not None and m[2] != m[3])
    # volume: E x feedstock area == bead area x toolpath length x layers, within 0.1 %
    length = sum(leg.metrics["length"] for leg in result.legs)
    volume = sum(m[4] for m in printing) * s.feedstock.area
    assert volume == pytest.approx(s.bead_area(w) * length * layers, rel=1e-3)
    # every printing Z is a whole layer height
    zs = {m[3]["Z"] for m in printing}
    assert len(zs) == layers
    for z in zs:
        assert abs(z / h - round(z / h)) < 1e-6 and 1 <= round(z / h) <= layers
    # every XY (ends of printing moves, arc centres) is on the toolpath
    shapes = toolpath_shapes(result)
    ends = np.array([[m[3]["X"], m[3]["Y"]] for m in printing] + [[m[2]["X"], m[2]["Y"]] for m in printing])
    assert path_distance(ends, shapes).max() <= s.arc_tolerance + 1e-4
    centres = [(m[2]["X"] + m[5], m[2]["Y"] + m[6]) for m in printing if m[1] in (2, 3)]
    if s.gcode.arcs == "g2g3":
        assert centres, "arcs written as G2/G3"
        arcs = [sh[2] for sh in shapes if sh[2] is not None]
        for c in centres:
            assert min(math.dist(c, (a.cx, a.cy)) for a in arcs) < 1e-3
    else:
        assert not centres
    # a move per E: extrusion proportional to the move's length (E per mm constant)
    per_mm = s.bead_area(w) / s.feedstock.area
    for m in printing:
        if m[1] == 1:
            d = math.dist((m[2]["X"], m[2]["Y"]), (m[3]["X"], m[3]["Y"]))
            assert m[4] == pytest.approx(per_mm * d, rel=1e-3, abs=2e-5 + per_mm * 2e-4)


def test_open_wall_strategies(case):
    name, _, _, result = case
    if name != "open":
        pytest.skip("open walls only")
    travel = build_program(result, settings_from_dict({"base": "generic-marlin", "open_wall": "travel"}))
    alt = build_program(result, settings_from_dict({"base": "generic-marlin", "open_wall": "alternate"}))
    # travel: every layer starts at the first vertex; the way back is travel above the layer
    starts = [m.start[:2] for m in travel.moves if m.kind == "print" and m.start and m.leg == 0]
    first = [m for m in travel.moves if m.kind == "print"]
    assert first[0].start[:2] == (20.0, 60.0)
    back = [m for m in travel.moves if m.kind == "travel" and m.start and m.start[2] == m.end[2]]
    assert back and all(m.end[2] > travel.settings.layer_z(m.layer, 10) for m in back)
    assert starts
    # alternate: odd layers start at the last vertex, no XY travel between layers
    p1 = [m for m in alt.moves if m.kind == "print" and m.layer == 1]
    assert p1[0].start[:2] == pytest.approx((180.0, 60.0))
    xy_travel = [m for m in alt.moves if m.kind == "travel" and m.start and m.start[:2] != m.end[:2]]
    assert xy_travel == []  # the approach (from an unknown start) is the only XY travel
    assert alt.print_length == pytest.approx(travel.print_length)


# ----------------------------------------------------------------------------- other formats


def test_rapid_structure_and_split(case, tmp_path):
    _, _, _, result = case
    s = settings_from_dict(
        {"base": "generic-marlin", "layers": 20, "rapid": {"line_budget": 60, "extrusion": "triggl"}}
    )
    paths = write_program(result, "rapid", s, tmp_path / "wall.mod")
    assert paths[0] == tmp_path / "wall.mod" and len(paths) >= 3
    main = paths[0].read_text()
    assert "PERS tooldata tExtruder" in main and "PERS wobjdata wobjSite" in main
    assert f"CONST speeddata vPrint := [{s.print_speed:g}," in main
    zone = 0.1 * result.scene.bead_width
    assert f"CONST zonedata zBead := [FALSE,{zone:g}," in main
    assert "TriggIO trOn, 0 \\Start \\DOp:=doExtrude, 1;" in main
    # main calls one procedure per layer (or per part of a layer), after the joint move
    calls = re.findall(r"^\s+(print_layer_\d+(?:_\d+)?);$", main, re.M)
    assert calls and main.index("MoveAbsJ jStart") < main.index(calls[0])
    procs, modules = [], ["BeadpathPrint"]
    for k, p in enumerate(paths[1:]):
        text = p.read_text()
        assert len(text.splitlines()) <= 60
        assert "[0,1,0,0]" in text  # vertical tool quaternion
        modules += re.findall(r"^MODULE (\w+)$", text, re.M)
        assert modules[-1] == f"BeadpathPrint_{k + 1}"
        procs += re.findall(r"^\s+PROC (\w+)\(\)$", text, re.M)
    assert procs == calls  # called in order, each once
    assert not {m.lower() for m in modules} & {p.lower() for p in [*procs, "main"]}
    body = "".join(p.read_text() for p in paths[1:])
    assert "TriggL" in body and "MoveL" in body


def test_krl_structure(case, tmp_path):
    _, _, _, result = case
    s = settings_from_dict({"base": "gantry-pump", "layers": 20, "krl": {"line_budget": 50, "arcs": "circ"}})
    src, dat = write_program(result, "krl", s, tmp_path / "wall.src")
    assert dat == tmp_path / "wall.dat"
    text, dtext = src.read_text(), dat.read_text()
    assert "DEF wall( )" in text and "$BASE = BASE_DATA[1]" in text and "$TOOL = TOOL_DATA[1]" in text
    assert "$APO.CDIS = BP_CDIS" in text and "C_DIS" in text
    assert f"DECL REAL BP_VEL_PRINT={s.print_speed / 1000:.5f}" in dtext  # m/s
    subs = re.findall(r"^DEF (wall_p\d+)\( \)", text, re.M)
    assert len(subs) >= 2 and re.findall(r"^(wall_p\d+)\( \)$", text, re.M) == subs
    assert "TRIGGER WHEN DISTANCE=0 DELAY=0 DO $OUT[1]=TRUE" in text
    if any(e["type"] == "arc" for leg in result.legs for e in leg.elements):
        assert "CIRC {" in text


def test_points_and_svg(case):
    _, _, _, result = case
    s = load_settings("gantry-pump")
    import json

    csv_text = render(result, "csv", s)["print.csv"]
    rows = csv_text.splitlines()
    assert rows[0] == "x,y,z,speed,extrude,layer,leg"
    doc = json.loads(render(result, "json", s)["print.json"])
    assert doc["format"] == "beadpath.printpoints/1" and len(doc["points"]) == len(rows) - 1
    pts = doc["points"]
    assert {p["layer"] for p in pts} == set(range(s.resolved_layers(10)))
    assert all(p["speed"] == (s.print_speed if p["extrude"] else s.travel_speed) for p in pts)
    svg = render(result, "svg", s)["print.svg"]
    assert svg.count('inkscape:groupmode="layer"') == s.resolved_layers(10)
    assert svg.startswith("<?xml") and svg.rstrip().endswith("</svg>")


def test_every_format_renders(case):
    _, _, _, result = case
    for fmt in FORMATS:
        files = render(result, fmt, load_settings())
        assert files and all(t.strip() for t in files.values())


# ----------------------------------------------------------------------------- golden files

GOLDEN = Path(__file__).parent / "golden"


@pytest.mark.parametrize("fmt", list(FORMATS))
def test_golden(fmt, tmp_path):
    """Exported files equal tests/golden/ (regenerate: BEADPATH_REGEN_GOLDEN=1 pytest)."""
    import os

    _, tp = write_case(tmp_path, "open")
    result = bp.PlanResult.load(tp)
    s = settings_from_dict({"base": "gantry-pump", "layers": 2, "rapid": {"arcs": "movec"}})
    files = render(result, fmt, s, stem="golden-open")
    for name, text in files.items():
        ref = GOLDEN / name
        if os.environ.get("BEADPATH_REGEN_GOLDEN"):
            GOLDEN.mkdir(exist_ok=True)
            ref.write_text(text, encoding="utf-8")
        assert ref.exists(), f"missing golden file {ref}; regenerate with BEADPATH_REGEN_GOLDEN=1"
        assert text == ref.read_text(encoding="utf-8"), f"{name} differs from the golden file"
