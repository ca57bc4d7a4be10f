"""Robots as the pump needs them (issue 18's leftovers): the pump rate matched to the speed
(RAPID ``TriggSpeed`` or ``SetAO``, KRL ``ANOUT ON ... $VEL_ACT``) and the pump stopped with
its lag before a layer wait and restarted with its lead after it. Each program is read back
by verify's own RAPID and KRL readers (no other RAPID/KRL parser exists for Python) and
verified clean against its scene and toolpath."""

from __future__ import annotations

import re
from pathlib import Path

import beadpath as bp
import pytest
from beadpath.export import render, settings_from_dict
from beadpath.export.events import Event, apply_process
from beadpath.export.program import build_program
from beadpath.export.rapid import to_rapid
from beadpath.verify import verify_file
from beadpath.verify.krl import parse_krl
from beadpath.verify.rapid import parse_rapid

ROOT = Path(__file__).resolve().parent.parent
MATCHED = {"process": {"pump": {"flow": "matched"}}}
MOTION = re.compile(r"^\s*(MoveL|MoveC|TriggL|TriggC) ")


@pytest.fixture(scope="module")
def planned():
    scene = bp.Scene.load(ROOT / "examples/site-columns-and-walls.yaml")
    return scene, bp.plan(scene, "tangent")


def _write(tmp_path: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    return tmp_path / next(iter(files))


def _program_lines(files: dict[str, str]) -> list[str]:
    """The program modules' lines in execution order (main calls the layers in order)."""
    return [ln for name, text in files.items() if re.search(r"_\d+\.mod$", name) for ln in text.splitlines()]


def test_rapid_triggspeed_rides_on_every_printing_move(planned, tmp_path):
    scene, res = planned
    s = settings_from_dict({"base": "abb-robot", **MATCHED})
    files = render(res, "rapid", s, stem="wall")
    main = _write(tmp_path, files)
    text = files["wall.mod"]
    m = re.search(r"TriggSpeed trFlow, 0 \\Start, ([\d.]+), aoFlow, ([\d.]+);", text)
    assert m and float(m.group(2)) == pytest.approx(s.rapid.flow_at_print / s.print_speed, rel=1e-5)
    assert "VAR triggdata trFlow;" in text and "SetAO aoFlow, 0;" in text
    prog = parse_rapid(main, signal="doPump")
    printing = [mv for mv in prog.moves if mv.printing]
    assert len(printing) > 20
    for mv in prog.moves:  # the flow trigger rides on exactly the printing moves
        assert (re.search(r"\btrFlow\b", mv.text) is not None) == mv.printing, mv.text
    rep = verify_file(main, scene, toolpath=res, signal="doPump")
    assert rep.ok, rep.violations[:3]
    assert any("aoFlow follows the TCP speed" in n for n in rep.notes)


def test_rapid_setao_follows_the_motion_profile(planned, tmp_path):
    scene, res = planned
    s = settings_from_dict({"base": "abb-robot", "rapid": {"extrusion": "do"}, **MATCHED})
    prog = build_program(res, s, arcs="keep")
    apply_process(prog, gcode=False)
    assert prog.speeds is not None
    want = {
        f"{s.rapid.flow_at_print * v / s.print_speed:.2f}"
        for mv, v in zip(prog.moves, prog.speeds, strict=True)
        if mv.kind == "print"
    }
    files = render(res, "rapid", s, stem="wall")
    lines = _program_lines(files)
    values = [ln.split(",")[1].strip(" ;") for ln in lines if ln.strip().startswith("SetAO aoFlow,")]
    shown = set(values) - {"0"}
    assert len(shown) > 3 and shown <= want
    assert max(map(float, shown)) <= s.rapid.flow_at_print + 1e-9
    # before every printing MoveL the output holds a rate, before a travel 0
    ao = None
    for ln in lines:
        if ln.strip().startswith("SetAO aoFlow,"):
            ao = ln.split(",")[1].strip(" ;")
        elif MOTION.match(ln) and ", vPrint," in ln:
            assert ao not in (None, "0"), ln
    main = _write(tmp_path, files)
    assert verify_file(main, scene, toolpath=res, signal="doPump").ok


def test_krl_anout_follows_vel_act(planned, tmp_path):
    scene, res = planned
    s = settings_from_dict({"base": "kuka-robot", "krl": {"flow_output": 3, "flow_at_print": 0.6}, **MATCHED})
    files = render(res, "krl", s, stem="bp_print")
    src = files["bp_print.src"].splitlines()
    assert src[3] == "SIGNAL BP_FLOW $ANOUT[3]"  # in the declaration part, right after DEF
    on = [ln for ln in src if ln.startswith("ANOUT ON BP_FLOW")]
    assert len(on) == 1
    # KRL's form: signal = factor * control element, DELAY (s, negative: ahead), the limits
    lag = s.process.pump.lag / s.print_speed
    assert on[0].split(" ;")[0] == (
        f"ANOUT ON BP_FLOW = BP_FLOW_K * $VEL_ACT DELAY={-min(lag, 0.2):.3f} MINIMUM=0.0 MAXIMUM=1.0"
    )
    # a variable in ANOUT is declared in a data list: the program's own .dat
    dat = files["bp_print.dat"]
    factor = float(re.search(r"^DECL REAL BP_FLOW_K=([\d.]+) ;", dat, re.M).group(1))
    assert factor * s.print_speed / 1000 == pytest.approx(0.6, rel=1e-4)  # 0.6 at print speed
    assert src.index(on[0]) < min(i for i, ln in enumerate(src) if ln.startswith("LIN {"))
    assert "ANOUT OFF BP_FLOW" in src
    path = _write(tmp_path, files)
    assert [k for k in parse_krl(path, output=5).skipped if k.what == "unsupported"] == []
    assert verify_file(path, scene, toolpath=res, output=5).ok


def test_krl_anout_without_a_lag_has_no_delay(planned):
    _, res = planned
    s = settings_from_dict({"base": "kuka-robot", "process": {"pump": {"flow": "matched", "lag": 0}}})
    src = render(res, "krl", s, stem="bp_print")["bp_print.src"].splitlines()
    on = next(ln for ln in src if ln.startswith("ANOUT ON"))
    assert on.startswith("ANOUT ON BP_FLOW = BP_FLOW_K * $VEL_ACT MINIMUM=0.0 MAXIMUM=1.0 ;")


_KRL = """DEF t( )
SIGNAL FLOW $ANOUT[1]
SIGNAL GLUE $ANOUT[2]
$OUT[1] = FALSE
LIN {{X 0,Y 0,Z 5}} C_DIS
{anout}
$OUT[1] = TRUE
LIN {{X 10,Y 0,Z 5}} C_DIS
END
"""


@pytest.mark.parametrize(
    "anout",
    [
        "ANOUT ON FLOW = 0.5 * $VEL_ACT",
        "ANOUT ON FLOW = K * $VEL_ACT + 0.1 DELAY=-0.12",
        "ANOUT ON FLOW = 0.5 * $VEL_ACT DELAY=0.1 MINIMUM=-0.5 MAXIMUM=0.9",
        "ANOUT ON FLOW = 0.5 * $ANIN[1] MAXIMUM=1.0\nANOUT OFF FLOW",
        "ANOUT ON FLOW = 0.5 * $VEL_ACT\nANOUT ON GLUE = 0.2 * $VEL_ACT\nANOUT OFF FLOW\nANOUT OFF GLUE",
    ],
)
def test_krl_reader_takes_anout_in_krls_form(tmp_path, anout):
    p = tmp_path / "t.src"
    p.write_text(_KRL.format(anout=anout))
    prog = parse_krl(p)
    assert [k.detail for k in prog.skipped if k.what == "unsupported"] == []
    assert not any("ANOUT" in n for n in prog.notes)
    assert len(prog.moves) == 1 and prog.moves[0].printing


@pytest.mark.parametrize(
    ("anout", "why"),
    [
        ("ANOUT ON FLOW = $VEL_ACT", "not in KRL's form"),
        ("ANOUT ON FLOW 0.5 * $VEL_ACT", "not in KRL's form"),
        ("ANOUT FLOW = 0.5 * $VEL_ACT", "not in KRL's form"),
        ("ANOUT ON FLOW = 0.5 * $VEL_ACT LAG=0.1", "option LAG"),
        ("ANOUT ON FLOW = 0.5 * $VEL_ACT DELAY=0.1 DELAY=0.2", "DELAY given twice"),
        ("ANOUT ON FLOW = 0.5 * $VEL_ACT MAXIMUM=1.5", "MAXIMUM=1.5: outside -1.0 to 1.0"),
        ("ANOUT ON FLOW = 0.5 * $VEL_ACT MINIMUM=0.8 MAXIMUM=0.2", "not below MAXIMUM"),
        ("ANOUT OFF GLUE", "without an ANOUT ON"),
    ],
)
def test_krl_reader_names_an_anout_not_in_krls_form(tmp_path, anout, why):
    p = tmp_path / "t.src"
    p.write_text(_KRL.format(anout=anout))
    details = [k.detail for k in parse_krl(p).skipped if k.what == "unsupported"]
    assert len(details) == 1 and why in details[0], details


def test_krl_reader_counts_the_analog_outputs_on_and_notes_undeclared_signals(tmp_path):
    p = tmp_path / "t.src"
    five = "\n".join(f"ANOUT ON S{i} = 0.1 * $VEL_ACT" for i in range(5))
    p.write_text(_KRL.format(anout=five))
    prog = parse_krl(p)
    details = [k.detail for k in prog.skipped if k.what == "unsupported"]
    assert len(details) == 1 and "more than 4 ANOUT ON at once" in details[0]
    assert any("ANOUT signal S0, S1, S2, S3 is not declared here" in n for n in prog.notes)


def test_rapid_stops_the_pump_its_lag_ahead_before_each_layer_wait(planned, tmp_path):
    scene, res = planned
    s = settings_from_dict({"base": "abb-robot"})
    timing: list = []
    files = render(res, "rapid", s, stem="wall", timing=timing)
    assert "TriggEquip trStop, 0, 0.333 \\DOp:=doPump, 0;" in files["wall.mod"]
    lines = _program_lines(files)
    waits = [i for i, ln in enumerate(lines) if "WaitTime \\InPos" in ln and "layer_time.min" in ln]
    assert len(waits) == len(timing[0].waits) > 0
    for i in waits:
        before = next(ln for ln in reversed(lines[:i]) if MOTION.match(ln))
        assert "trStop" in before and ", fine," in before and ", vPrint," in before
        assert not any("SetDO" in ln for ln in lines[i - 3 : i])  # no switch without the lag
    main = _write(tmp_path, files)
    assert verify_file(main, scene, toolpath=res, signal="doPump").ok


def test_krl_stops_the_pump_its_lag_ahead_before_each_layer_wait(planned, tmp_path):
    scene, res = planned
    s = settings_from_dict({"base": "kuka-robot"})
    timing: list = []
    files = render(res, "krl", s, stem="bp_print", timing=timing)
    src = files["bp_print.src"].splitlines()
    waits = [i for i, ln in enumerate(src) if ln.startswith("WAIT SEC") and "layer_time.min" in ln]
    assert len(waits) == len(timing[0].waits) > 0
    for i in waits:
        k = next(j for j in range(i - 1, 0, -1) if src[j].startswith(("LIN ", "CIRC ")))
        assert src[k - 1] == "TRIGGER WHEN DISTANCE=1 DELAY=-333 DO $OUT[5]=FALSE"
        assert not src[i - 1].startswith("$OUT")
    path = _write(tmp_path, files)
    prog = parse_krl(path, output=5)
    assert [k for k in prog.skipped if k.what == "unsupported"] == []
    assert verify_file(path, scene, toolpath=res, output=5).ok


def test_a_bead_going_on_across_a_wait_restarts_the_pump_with_its_lead(planned, tmp_path):
    """A wait inside a bead (as a bead that climbs into the next layer would have): the
    pump stops its lag ahead of the wait and runs its lead time before the nozzle moves on."""
    _, res = planned
    s = settings_from_dict({"base": "abb-robot"})
    prog = build_program(res, s, arcs="keep")
    apply_process(prog, gcode=False)
    i = next(k for k in range(1, len(prog.moves)) if prog.moves[k - 1].kind == prog.moves[k].kind == "print")
    prog.events.setdefault(i, []).insert(0, Event("wait", seconds=7.0, layer=0))
    files = to_rapid(prog, stem="wall")
    lines = _program_lines(files)
    w = next(k for k, ln in enumerate(lines) if "WaitTime \\InPos, 7.00" in ln)
    before = next(ln for ln in reversed(lines[:w]) if MOTION.match(ln))
    assert "trStop" in before and ", fine," in before
    lead = s.process.pump.lead / s.travel_speed
    assert lines[w + 1].strip() == "SetDO doPump, 1;"
    assert lines[w + 2].strip().startswith(f"WaitTime \\InPos, {lead:.2f};")
    after = next(ln for ln in lines[w:] if MOTION.match(ln))
    assert ", vPrint," in after and "trOn" not in after  # already on: no second switch
    main = _write(tmp_path, files)
    moves = parse_rapid(main, signal="doPump").moves
    k = next(j for j, mv in enumerate(moves) if mv.text.strip().rstrip(";") in after)
    assert moves[k].printing and moves[k - 1].printing
