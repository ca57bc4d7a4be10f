"""Process settings (issue 18, part 3, and the end of part 2): pump lead and lag,
retraction, priming, the purge line, layer times, the nozzle along the tangent and the
flow matched to the motion profile; every program read back by an independent parser
(gcodeparser) or verify's readers, and verified clean against its scene and toolpath."""

from __future__ import annotations

import itertools
import math
import re
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
from beadpath.errors import InvalidInputError
from beadpath.export import load_settings, render, settings_from_dict
from beadpath.export.events import bead_runs
from beadpath.export.program import build_program
from beadpath.export.settings import SettingsError, profile_names
from beadpath.verify import purge_path, verify_file
from gcodeparser import parse_gcode_lines

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "examples/site-columns-and-walls.yaml"


@pytest.fixture(scope="module")
def planned():
    scene = bp.Scene.load(SCENE)
    return scene, bp.plan(scene, "tangent")


def _gcode(result, data) -> tuple[str, object]:
    s = settings_from_dict(data)
    timing: list = []
    text = render(result, "gcode", s, timing=timing)["print.gcode"]
    return text, timing[0]


def _walk(text: str):
    """gcodeparser's reading: per line (line text, command, start xyz, end xyz, E delta, A)."""
    pos = {"X": math.nan, "Y": math.nan, "Z": math.nan}
    a = None
    out = []
    for g in parse_gcode_lines(text):
        letter, num = g.command
        start = dict(pos)
        de = 0.0
        if letter == "G" and num in (0, 1, 2, 3):
            for ax in "XYZ":
                if ax in g.params:
                    pos[ax] = float(g.params[ax])
            de = float(g.params.get("E", 0.0))
            if "A" in g.params:
                a = float(g.params["A"])
        out.append((g.gcode_str, (letter, num), start, dict(pos), de, a))
    return out


def _dist(p, q) -> float:
    return math.dist([p[k] for k in "XYZ"], [q[k] for k in "XYZ"])


def _write(tmp_path: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    return tmp_path / next(iter(files))


# ----------------------------------------------------------------------------- settings


@pytest.mark.parametrize(
    ("data", "field"),
    [
        ({"process": {"pump": {"lead": -1.0}}}, "process.pump.lead"),
        ({"process": {"pump": {"lag": 1e9}}}, "process.pump.lag"),
        ({"process": {"layer_time": {"min": float("nan")}}}, "process.layer_time.min"),
        ({"process": {"orientation": {"max_step": 0.0}}}, "process.orientation.max_step"),
        ({"process": {"orientation": {"rotary_axis": "X"}}}, "process.orientation.rotary_axis"),
        ({"process": {"purge": {"prime": -2.0}}}, "process.purge.prime"),
        ({"process": {"nozzle": {"diameter": 0.0}}}, "process.nozzle.diameter"),
        ({"process": {"pump": {"on_command": "M42 P0 S1\nG28"}}}, "process.pump.on_command"),
        ({"process": {"pump": {"on_command": "M42 P0 S1\r\nG0 X0"}}}, "process.pump.on_command"),
        ({"process": {"pump": {"off_command": "G0 X0 Y0"}}}, "process.pump.off_command"),
        ({"process": {"pump": {"off_command": "M42 P0 S0 ; off"}}}, "process.pump.off_command"),
        ({"process": {"pump": {"on_command": "M0"}}}, "process.pump.on_command"),
        ({"process": {"pump": {"on_command": "M600"}}}, "process.pump.on_command"),
        ({"process": {"pump": {"on_command": "M42\u2028G28"}}}, "process.pump.on_command"),
        (
            {"process": {"pump": {"flow": "matched", "flow_command": "M106 S{name}"}}},
            "process.pump.flow_command",
        ),
        ({"process": {"pump": {"flow_command": "M106 S{percent}"}}}, "process.pump.flow_command"),
        ({"base": "concrete-pump", "process": {"retract": {"length": 1.0}}}, "process.retract.length"),
        ({"process": {"bogus": 1}}, "process.bogus"),
    ],
)
def test_bad_process_settings_name_the_field(data, field):
    with pytest.raises(SettingsError) as err:
        settings_from_dict(data)
    assert err.value.field == field, str(err.value)


def test_the_profiles_are_listed_with_their_process(planned, tmp_path):
    from beadpath.cli.main import app
    from typer.testing import CliRunner

    assert {"concrete-pump", "clay", "generic-marlin", "abb-robot", "kuka-robot"} <= set(profile_names())
    out = CliRunner().invoke(app, ["export", "--list-settings"], env={"COLUMNS": "200"})
    assert out.exit_code == 0
    names = {ln.split()[0] for ln in out.output.splitlines() if ln and not ln.startswith(" ")}
    assert set(profile_names()) <= names
    assert "pump lead 30 mm / lag 20 mm" in out.output and "TOOL_DATA[2]" in out.output
    # a bad process setting in a file: exit 2 naming it, no traceback
    bad = tmp_path / "s.yaml"
    bad.write_text("base: concrete-pump\nprocess: {pump: {lead: -3}}\n")
    planned[1].save(tmp_path / "out")
    r = CliRunner().invoke(app, ["export", str(tmp_path / "out/toolpath.json"), "-s", str(bad)])
    assert r.exit_code == 2 and "process.pump.lead" in r.output and "Traceback" not in r.output


# ----------------------------------------------------------------------------- G-code


def test_pump_lead_and_lag_fall_at_their_distances_and_keep_the_volume(planned, tmp_path):
    scene, res = planned
    base = {"base": "concrete-pump", "process": {"layer_time": {"min": 0}, "purge": {"prime": 0}}}
    plain, _ = _gcode(res, {**base, "process": {**base["process"], "pump": {"lead": 0, "lag": 0}}})
    text, _ = _gcode(res, base)
    rows = _walk(text)
    ons = [i for i, r in enumerate(rows) if r[0].startswith("M42 P0 S1")]
    offs = [i for i, r in enumerate(rows) if r[0].startswith("M42 P0 S0") and "before the bead" in r[0]]
    beads = 10  # one bead per layer, ten layers
    assert len(ons) == beads and len(offs) == beads
    for i in ons:  # 30 mm of travel from the command to the bead (or all of a shorter travel)
        nxt = next(k for k in range(i, len(rows)) if rows[k][4] > 0)
        d = sum(_dist(rows[k][2], rows[k][3]) for k in range(i, nxt) if rows[k][1][0] == "G")
        last = max((k for k in range(i) if rows[k][4] > 0), default=None)
        travel = math.inf
        if last is not None:
            travel = sum(_dist(rows[k][2], rows[k][3]) for k in range(last + 1, nxt) if rows[k][1][0] == "G")
        assert d == pytest.approx(min(30.0, travel), abs=1e-3)
    for i in offs:  # 20 mm of bead after the command
        end = next(k for k in range(i + 1, len(rows)) if rows[k][1][0] == "G" and rows[k][4] == 0)
        d = sum(_dist(rows[k][2], rows[k][3]) for k in range(i, end) if rows[k][4] > 0)
        assert d == pytest.approx(20.0, abs=2e-3)
    # the split moves keep the volume of the program without them
    volume = sum(r[4] for r in rows if r[4] > 0)
    assert volume == pytest.approx(sum(r[4] for r in _walk(plain) if r[4] > 0), rel=1e-6)
    path = _write(tmp_path, {"w.gcode": text})
    assert verify_file(path, scene, toolpath=res, e_mode="relative").ok


def test_layer_waits_fill_the_materials_window(planned):
    _, res = planned
    s = settings_from_dict({"base": "concrete-pump"})
    text, timing = _gcode(res, {"base": "concrete-pump"})
    waits = [int(m.group(1)) / 1000 for m in re.finditer(r"^G4 P(\d+)", text, re.M)]
    assert timing.waits and len(waits) == len(timing.waits)
    for k, w in timing.waits.items():
        assert timing.per_layer[k] + w == pytest.approx(s.process.layer_time.min, abs=1e-3)
    assert timing.total_s == pytest.approx(timing.print_s + timing.travel_s + timing.wait_s)
    assert timing.wait_s == pytest.approx(sum(waits) + s.process.purge.prime, abs=0.01)
    # report only: no waits, each fast layer named; a slow layer over max named too
    text, timing = _gcode(res, {"base": "concrete-pump", "process": {"layer_time": {"action": "report"}}})
    assert "G4 P" not in text and any("layer 0 takes" in n for n in timing.notes)
    _, timing = _gcode(res, {"base": "concrete-pump", "process": {"layer_time": {"min": 0, "max": 5}}})
    assert sum("over the material's layer_time.max" in n for n in timing.notes) == 10


def test_the_rotary_axis_follows_the_tangent(planned, tmp_path):
    scene, res = planned
    data = {"base": "concrete-pump", "gcode": {"arcs": "polyline"}}
    data["process"] = {"orientation": {"mode": "tangent", "rotary_axis": "A", "offset": 90.0}}
    text, _ = _gcode(res, data)
    rows = _walk(text)
    printing = [r for r in rows if r[4] > 0 and r[1] == ("G", 1) and _dist(r[2], r[3]) > 1e-6]
    assert printing
    for r in printing:  # A = the segment's direction + 90, up to whole turns
        h = math.degrees(math.atan2(r[3]["Y"] - r[2]["Y"], r[3]["X"] - r[2]["X"])) + 90
        rounding = math.degrees(2e-4 / _dist(r[2], r[3]))  # X, Y have 4 decimals
        assert (r[5] - h + 180) % 360 - 180 == pytest.approx(0, abs=1e-3 + rounding)
    # unwound: A never jumps by a turn, and turns in place are moves without XYZ
    a = [r[5] for r in rows if r[5] is not None]
    assert max(abs(x - y) for x, y in itertools.pairwise(a)) <= 181
    turns = [r for r in rows if "turn the nozzle" in r[0]]
    assert turns and all(_dist(r[2], r[3]) == 0 for r in turns)
    assert verify_file(_write(tmp_path, {"a.gcode": text}), scene, toolpath=res, e_mode="relative").ok


def test_retraction_prime_and_the_nozzle_warning(planned, tmp_path):
    scene, res = planned
    data = {
        "base": "generic-marlin",
        "layers": 3,
        "open_wall": "travel",
        "bead": {"width": 20.0},
        "layer_height": 10.0,
        "process": {"retract": {"length": 0.8, "min_travel": 2.0}, "purge": {"prime": 1.5}},
    }
    text, timing = _gcode(res, data)
    s = settings_from_dict(data)
    # 20 mm bead from a 0.4 mm nozzle: 200 mm^2 / (pi 1.75^2 / 4) = 83 mm of filament per mm
    assert any("does not fit the 0.4 mm nozzle" in n and "83.2 mm of filament" in n for n in timing.notes)
    assert "83.2 mm of filament" in text
    rows = _walk(text)
    back = [r for r in rows if r[1] == ("G", 1) and r[4] == pytest.approx(-0.8)]
    forward = [r for r in rows if "unretract" in r[0]]
    assert len(back) == len(forward) == 2  # the open wall travels back twice
    assert all(_dist(r[2], r[3]) == 0 for r in back + forward)
    prime = next(r for r in rows if "prime" in r[0] and r[1] == ("G", 1))
    area = s.bead_area(scene.bead_width) / s.feedstock.area
    assert prime[4] == pytest.approx(area * s.print_speed * 1.5, rel=1e-5)
    path = _write(tmp_path, {"r.gcode": text})
    assert verify_file(path, scene, toolpath=res, e_mode="relative").ok


def test_matched_flow_writes_each_moves_speed_and_pump_rate(planned):
    _, res = planned
    data = {
        "base": "concrete-pump",
        "gcode": {"arcs": "polyline"},
        "process": {"pump": {"flow": "matched", "flow_command": "M710 S{percent:.1f}"}},
    }
    s = settings_from_dict(data)
    prog = build_program(res, s, arcs="polyline")
    from beadpath.export.events import apply_process

    timing = apply_process(prog, gcode=True)
    assert prog.speeds is not None
    for m, v, dt in zip(prog.moves, prog.speeds, timing.per_move, strict=True):
        if m.kind == "print" and dt > 0:
            assert v == pytest.approx(min(s.print_speed, m.xy_length / dt))
    text, _ = _gcode(res, data)
    feeds = {float(f) for f in re.findall(r"^G1 X\S+ Y\S+.* F([\d.]+)", text, re.M)}
    assert len(feeds) > 3 and max(feeds) <= s.print_speed * 60 + 0.1
    rates = [float(x) for x in re.findall(r"^M710 S([\d.]+)", text, re.M)]
    assert rates and min(rates) < 100 and max(rates) <= 100.05
    assert "flow matched" in text


# ----------------------------------------------------------------------------- robots


def _quat_matrix(q):
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def test_rapid_turns_the_tool_with_the_tangent_and_switches_with_triggequip(planned, tmp_path):
    scene, res = planned
    s = load_settings("abb-robot")
    files = render(res, "rapid", s, stem="wall")
    main = _write(tmp_path, files)
    text = "\n".join(files.values())
    assert "TriggEquip trOn, 0 \\Start, 0.200 \\DOp:=doPump, 1;" in text
    assert "TriggEquip trOff, 0 \\Start, 0.333 \\DOp:=doPump, 0;" in text
    assert "WaitTime \\InPos" in text
    prev = None
    checked = 0
    for m in re.finditer(r"(MoveL|TriggL) \[\[([-\d.]+),([-\d.]+),([-\d.]+)\],\[([^\]]+)\]", text):
        p = np.array([float(m.group(k)) for k in (2, 3, 4)])
        q = [float(v) for v in m.group(5).split(",")]
        r = _quat_matrix(q)
        assert np.allclose(r @ [0, 0, 1], [0, 0, -1], atol=1e-5)  # the tool points down
        if prev is not None and m.group(1) and np.linalg.norm((p - prev)[:2]) > 1.0 and p[2] == prev[2]:
            d = (p - prev)[:2] / np.linalg.norm((p - prev)[:2])
            x = (r @ [1, 0, 0])[:2]
            # the tool's x is the direction of the move it ends (polylines of arcs: within a step)
            if np.dot(x, d) > 0.99:
                checked += 1
        prev = p
    assert checked > 20
    rep = verify_file(main, scene, toolpath=res, signal="doPump")
    assert rep.ok, rep.violations[:3]


def test_krl_frames_carry_the_tangent_and_the_triggers_the_dead_time(planned, tmp_path):
    scene, res = planned
    s = load_settings("kuka-robot")
    files = render(res, "krl", s, stem="bp_print")
    src = _write(tmp_path, files)
    text = files["bp_print.src"]
    assert "TRIGGER WHEN DISTANCE=0 DELAY=-200 DO $OUT[5]=TRUE" in text
    assert "TRIGGER WHEN DISTANCE=0 DELAY=-333 DO $OUT[5]=FALSE" in text
    motion = [ln for ln in text.splitlines() if ln.startswith(("LIN {", "CIRC {"))]
    pts = []
    for ln in motion:
        m = re.match(r"^LIN \{X ([-\d.]+),Y ([-\d.]+),Z ([-\d.]+),A ([-\d.]+)", ln)
        pts.append(tuple(map(float, m.groups())) if m else None)  # None: a CIRC
    assert all(-180 < p[3] <= 180 for p in pts if p)
    straight = 0
    for a, b in itertools.pairwise(pts):
        if (
            a and b and a[2] == b[2] and math.dist(a[:2], b[:2]) > 50
        ):  # a long straight move: A is its direction
            h = math.degrees(math.atan2(b[1] - a[1], b[0] - a[0]))
            assert (b[3] - h + 180) % 360 - 180 == pytest.approx(0, abs=2e-3)
            straight += 1
    assert straight >= 10
    assert verify_file(src, scene, toolpath=res, output=5).ok


# ----------------------------------------------------------------------------- purge line


def test_a_purge_line_is_printed_first_and_checked(planned, tmp_path):
    scene, res = planned
    data = {"base": "concrete-pump", "process": {"purge": {"line": [[500.0, 20.0], [150.0, 20.0]]}}}
    text, timing = _gcode(res, data)
    rows = _walk(text)
    first = next(r for r in rows if r[4] > 0 and _dist(r[2], r[3]) > 0)
    assert (first[2]["X"], first[2]["Y"], first[3]["X"]) == (500.0, 20.0, 170.0)  # lag split 20 mm before 150
    assert any("purge line" in n for n in timing.notes)
    path = _write(tmp_path, {"p.gcode": text})
    s = settings_from_dict(data)
    assert verify_file(path, scene, toolpath=res, e_mode="relative", extra_path=purge_path(s)).ok
    # without it verify sees a bead off the toolpath
    rep = verify_file(path, scene, toolpath=res, e_mode="relative")
    assert rep.violations and {v.what for v in rep.violations} == {"off-path"}
    for line, why in [
        ([[100.0, 900.0], [600.0, 900.0]], "leaves the workspace"),
        ([[100.0, 560.0], [500.0, 560.0]], "travel from its end to the first bead"),
        ([[40.0, 75.0], [40.0, 300.0]], "from the toolpath of the first layer"),
        ([[10.0, 10.0], [10.0, 10.0]], "two different ends"),
    ]:
        with pytest.raises(InvalidInputError) as err:
            _gcode(res, {"base": "concrete-pump", "process": {"purge": {"line": line}}})
        assert err.value.field == "process.purge.line" and why in str(err.value), str(err.value)


def test_bead_runs():
    res_moves = [
        bp.export.Move(k, (0, 0, 0), (1, 0, 0), 0, 0) for k in ("travel", "print", "print", "travel")
    ]
    assert bead_runs(res_moves) == [(1, 2)]


# ----------------------------------------------------------------------------- a print


@pytest.fixture(scope="module")
def floor_plan(tmp_path_factory):
    """The shipped floor plan cut to two layers (room0 starts on layer 1): quick to verify."""
    text = (ROOT / "examples/floor-plan.yaml").read_text()
    text = re.sub(r"^(\s+)layers: \d+$", r"\1layers: 2", text, flags=re.M)
    path = tmp_path_factory.mktemp("fp") / "floor-plan.yaml"
    path.write_text(text)
    scene = bp.Scene.load(path)
    return scene, bp.plan(scene, "tangent")


@pytest.mark.parametrize(
    ("fmt", "profile", "opts"),
    [
        (
            "gcode",
            {"base": "concrete-pump", "process": {"orientation": {"mode": "tangent", "rotary_axis": "A"}}},
            {},
        ),
        ("rapid", {"base": "abb-robot"}, {"signal": "doPump"}),
    ],
)
def test_a_print_with_the_process_verifies_clean(floor_plan, tmp_path, fmt, profile, opts):
    """Many strokes, pump stops where strokes meet, lifted travels, two layers: every
    format with lead and lag, priming, layer times and the tangent verifies clean."""
    scene, res = floor_plan
    s = settings_from_dict(profile)
    timing: list = []
    files = render(res, fmt, s, stem="fp", timing=timing)
    path = _write(tmp_path, files)
    rep = verify_file(path, scene, toolpath=res, e_mode="relative", **opts)
    assert rep.ok, rep.violations[:3]
    assert rep.stats["layers"] == len(res.layers)
    assert timing[0].total_s > timing[0].print_s + timing[0].travel_s  # the prime is waited
