"""Robot programs as the controllers want them (issue 18, part 4): RAPID program modules
with a joint move to the start pose and the needs named in the header, KRL ``.src`` +
``.dat``, the real extensions, read back by verify's own parsers and checked against the
scene, and the names of the settings refused (exit 2, naming the field) when a controller
would not accept them."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import beadpath as bp
import pytest
import yaml
from beadpath.cli import app
from beadpath.export import settings_from_dict, write_program
from beadpath.export.rapid import OWN_NAMES
from beadpath.verify import verify_file
from beadpath.verify.krl import parse_krl
from beadpath.verify.rapid import parse_rapid
from typer.testing import CliRunner

runner = CliRunner()
SCENE = Path(__file__).parent.parent / "examples" / "site-columns-and-walls.yaml"


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    d = tmp_path_factory.mktemp("plan")
    res = runner.invoke(app, ["plan", str(SCENE), "--planner", "tangent", "--out", str(d), "--no-plot"])
    assert res.exit_code == 0, res.output
    return d / "toolpath.json", bp.Scene.load(SCENE)


def _export(toolpath, fmt, out, *extra):
    res = runner.invoke(app, ["export", str(toolpath), "--format", fmt, "-o", str(out), *extra])
    assert res.exit_code == 0, res.output
    return res.output


def _statements(text):
    """RAPID statements without comments, one per line as written."""
    return [ln.split("!", 1)[0].strip() for ln in text.splitlines() if ln.split("!", 1)[0].strip()]


@pytest.mark.parametrize("extrusion", ["do", "triggl"])
def test_rapid_program_modules(planned, tmp_path, extrusion):
    toolpath, scene = planned
    s = tmp_path / "s.yaml"
    s.write_text(
        yaml.safe_dump({"base": "generic-marlin", "rapid": {"extrusion": extrusion, "line_budget": 120}})
    )
    out = _export(toolpath, "rapid", tmp_path / "wall.rapid", "-s", str(s))
    assert "wrote wall.mod, not wall.rapid" in out and not (tmp_path / "wall.rapid").exists()
    main = (tmp_path / "wall.mod").read_text()
    parts = sorted(tmp_path.glob("wall_*.mod"))
    assert len(parts) >= 2
    # the header names what the program needs
    head = main.split("PERS", 1)[0]
    for needed in (
        "tooldata tExtruder",
        "wobjdata wobjSite",
        "digital output doExtrude",
        "jointtarget jStart",
    ):
        assert needed in head
    assert "CONST jointtarget jStart := [[0,0,0,0,90,0]," in main
    # the module names differ from every procedure name (RAPID refuses a clash)
    texts = [main, *(p.read_text() for p in parts)]
    modules = [m for t in texts for m in re.findall(r"^MODULE (\w+)", t, re.M)]
    procs = [p for t in texts for p in re.findall(r"^\s*PROC (\w+)\(\)", t, re.M)]
    assert modules[0] == "BeadpathPrint" and len(set(modules)) == len(modules) == 1 + len(parts)
    assert {m.lower() for m in modules}.isdisjoint(p.lower() for p in procs)
    assert len(set(procs)) == len(procs) and "main" in procs
    # main: the joint move to the start pose comes before any linear move or call
    body = _statements(main.split("PROC main()", 1)[1])
    first_motion = next(
        i for i, st in enumerate(body) if st.startswith(("Move", "TriggL", "TriggC", "print_layer"))
    )
    assert body[first_motion].startswith("MoveAbsJ jStart, vTravel, fine, tExtruder \\WObj:=wobjSite")
    calls = [st.rstrip(";") for st in body if st.startswith("print_layer")]
    assert calls == [p for p in procs if p != "main"]
    # read back by verify's own parser: the joint move and the first MoveL are the approach
    prog = parse_rapid(tmp_path / "wall.mod")
    assert prog.approach == 2 and not prog.skipped and prog.moves
    assert any(m.printing for m in prog.moves)
    rep = verify_file(tmp_path / "wall.mod", scene)
    assert rep.ok, rep.violations[:3]
    res = runner.invoke(app, ["verify", str(tmp_path / "wall.mod"), "--scene", str(SCENE)])
    assert res.exit_code == 0 and "clean" in res.output
    # the old names still verify: a main module saved as .rapid or .prg beside its parts
    for old in ("old.rapid", "old.prg"):
        shutil.copy(tmp_path / "wall.mod", tmp_path / old)
        res = runner.invoke(app, ["verify", str(tmp_path / old), "--scene", str(SCENE)])
        assert res.exit_code == 0 and "clean" in res.output, res.output
        (tmp_path / old).unlink()


def test_rapid_names_from_the_settings(planned, tmp_path):
    toolpath, _ = planned
    s = tmp_path / "s.yaml"
    rapid = {"module": "SitePrint", "tool": "tNozzle", "wobj": "wSite", "signal": "doPump", "start": "jSafe",
             "start_joints": [10, -20, 30, 0, 80, 5]}  # fmt: skip
    s.write_text(yaml.safe_dump({"base": "gantry-pump", "rapid": rapid}))
    _export(toolpath, "rapid", tmp_path / "site.mod", "-s", str(s))
    main = (tmp_path / "site.mod").read_text()
    assert main.startswith("MODULE SitePrint\n") and "CONST jointtarget jSafe := [[10,-20,30,0,80,5]," in main
    assert "MoveAbsJ jSafe, vTravel, fine, tNozzle \\WObj:=wSite;" in main and "SetDO doPump, 0;" in main
    assert "MODULE SitePrint_1" in (tmp_path / "site_1.mod").read_text()
    res = runner.invoke(app, ["verify", str(tmp_path / "site.mod"), "--scene", str(SCENE), "-s", str(s)])
    assert res.exit_code == 0 and "clean" in res.output, res.output


def test_krl_src_and_dat(planned, tmp_path):
    toolpath, scene = planned
    out = _export(toolpath, "krl", tmp_path / "wall.krl")
    assert "wrote wall.src, not wall.krl" in out
    src, dat = (tmp_path / "wall.src").read_text(), (tmp_path / "wall.dat").read_text()
    code = [ln.split(";", 1)[0].strip() for ln in src.splitlines() if ln.split(";", 1)[0].strip()]
    defs = [ln for ln in code if ln.startswith("DEF ")]
    assert defs[0] == "DEF wall( )" and code.count("END") == len(defs)
    dcode = [ln.split(";", 1)[0].strip() for ln in dat.splitlines() if ln.split(";", 1)[0].strip()]
    assert dcode[2] == "DEFDAT wall" and dcode[-1] == "ENDDAT"
    declared = {re.match(r"DECL \w+ (\w+)=", ln).group(1) for ln in dcode if ln.startswith("DECL")}
    # the .dat declares every name the .src uses that is not a system variable or a sub-program
    subs = {d[4:].split("(")[0].strip() for d in defs}
    used = {w for ln in code if not ln.startswith(("DEF ", "&")) for w in re.findall(r"\b[A-Za-z_]\w*\b", ln)}
    keywords = {"BAS", "INITMOV", "BASE_DATA", "TOOL_DATA", "PTP", "LIN", "CIRC", "C_DIS", "TRIGGER", "WHEN",
                "DISTANCE", "DELAY", "DO", "TRUE", "FALSE", "END", "X", "Y", "Z", "A", "B", "C", "BASE",
                "TOOL", "ADVANCE", "APO", "CDIS", "OUT", "VEL", "CP", "WAIT", "SEC"}  # fmt: skip
    assert used - keywords - subs <= declared, used - keywords - subs - declared
    assert {"BP_HOME", "BP_START", "BP_VEL_PRINT", "BP_VEL_TRAVEL", "BP_CDIS"} <= declared
    assert "DECL E6AXIS BP_HOME={A1 0,A2 -90,A3 90,A4 0,A5 0,A6 0," in dat
    # the first motion is the PTP to the start pose, then the approach, then LIN
    motions = [ln for ln in code if ln.split(" ")[0] in ("PTP", "LIN", "CIRC")]
    assert motions[:2] == ["PTP BP_HOME", "PTP BP_START"] and motions[2].startswith("LIN {")
    assert "BP_HOME: the safe start pose" in src and "$OUT[1]: extrusion" in src
    # verify reads the .src with its .dat: the joint move and the approach, then checks every move
    prog = parse_krl(tmp_path / "wall.src")
    assert prog.approach == 2 and not prog.skipped and any(m.printing for m in prog.moves)
    assert verify_file(tmp_path / "wall.src", scene).ok
    res = runner.invoke(app, ["verify", str(tmp_path / "wall.src"), "--scene", str(SCENE)])
    assert res.exit_code == 0 and "clean" in res.output
    shutil.copy(tmp_path / "wall.src", tmp_path / "wall.krl")  # the old extension, the same .dat
    res = runner.invoke(app, ["verify", str(tmp_path / "wall.krl"), "--scene", str(SCENE)])
    assert res.exit_code == 0 and "clean" in res.output
    # without its .dat the start pose is unknown: exit 2 naming it
    (tmp_path / "wall.dat").unlink()
    res = runner.invoke(app, ["verify", str(tmp_path / "wall.src"), "--scene", str(SCENE)])
    assert res.exit_code == 2 and "BP_HOME" in res.output


def test_krl_start_pose_from_the_settings(planned, tmp_path):
    toolpath, _ = planned
    s = tmp_path / "s.yaml"
    s.write_text(
        yaml.safe_dump({"krl": {"start": "xSafe", "start_axes": [5, -80, 100, 0, 20, 0], "output": 7}})
    )
    _export(toolpath, "krl", tmp_path / "w.src", "-s", str(s))
    src, dat = (tmp_path / "w.src").read_text(), (tmp_path / "w.dat").read_text()
    assert "PTP xSafe" in src and "DECL E6AXIS xSafe={A1 5,A2 -80,A3 100,A4 0,A5 20,A6 0," in dat
    assert "$OUT[7]=TRUE" in src
    res = runner.invoke(app, ["verify", str(tmp_path / "w.src"), "--scene", str(SCENE), "-s", str(s)])
    assert res.exit_code == 0 and "clean" in res.output, res.output


BAD = [
    ({"rapid": {"signal": "do extrude"}}, "rapid.signal", "RAPID name"),
    ({"rapid": {"signal": 'do"x'}}, "rapid.signal", "RAPID name"),
    ({"rapid": {"signal": "s" * 200}}, "rapid.signal", "at most 32"),
    ({"rapid": {"start": "j\nStart"}}, "rapid.start", "RAPID name"),
    ({"rapid": {"module": "M" * 17}}, "rapid.module", "at most 16"),
    ({"rapid": {"tool": "MODULE"}}, "rapid.tool", "reserved word"),
    ({"rapid": {"signal": "tExtruder"}}, "rapid.signal", "rapid.tool"),
    ({"rapid": {"start": "print_layer_2"}}, "rapid.start", "declares"),
    ({"rapid": {"wobj": "BeadpathPrint_1"}}, "rapid.wobj", "declares"),
    ({"rapid": {"start": "vPrint"}}, "rapid.start", "the program's own"),
    ({"rapid": {"start_joints": [0, 0, 0, 0, 400, 0]}}, "rapid.start_joints", "360"),
    ({"krl": {"start": "BP HOME"}}, "krl.start", "KRL name"),
    ({"krl": {"start": "h" * 200}}, "krl.start", "at most 24"),
    ({"krl": {"name": "PTP"}}, "krl.name", "reserved word"),
    ({"krl": {"start": "BP_CDIS"}}, "krl.start", "declares"),
    ({"rapid": {"tool": "tool0"}}, "rapid.tool", "the controller declares"),
    ({"rapid": {"start": "v1000"}}, "rapid.start", "the controller declares"),
]


@pytest.mark.parametrize(("data", "field", "reason"), BAD)
def test_bad_names_exit_2_naming_the_field(planned, tmp_path, data, field, reason):
    toolpath, _ = planned
    s = tmp_path / "s.yaml"
    s.write_text(yaml.safe_dump(data))
    fmt = "rapid" if "rapid" in data else "krl"
    res = runner.invoke(
        app, ["export", str(toolpath), "--format", fmt, "-s", str(s), "-o", str(tmp_path / "p")]
    )
    assert res.exit_code == 2, res.output
    assert f"invalid {field}" in res.output and reason in res.output
    assert "Traceback" not in res.output and not list(tmp_path.glob("p*"))
    with pytest.raises(bp.InvalidInputError) as exc:
        settings_from_dict(data)
    assert exc.value.field.startswith(field)


def test_krl_start_pose_differs_from_the_program_named_by_the_file(planned, tmp_path):
    toolpath, _ = planned
    s = tmp_path / "s.yaml"
    s.write_text(yaml.safe_dump({"krl": {"start": "xSafe_p1"}}))
    res = runner.invoke(
        app, ["export", str(toolpath), "--format", "krl", "-s", str(s), "-o", str(tmp_path / "xSafe.src")]
    )
    assert res.exit_code == 2 and "invalid krl.start = 'xSafe_p1'" in res.output
    assert not list(tmp_path.glob("xSafe*"))


def test_own_names_are_the_writers(planned):
    from beadpath.export import settings as settings_module

    assert settings_module._RAPID_OWN == OWN_NAMES


def test_library_write_program_uses_the_real_suffix(planned, tmp_path):
    toolpath, _ = planned
    from beadpath.export import load_toolpath

    result = load_toolpath(toolpath)
    paths = write_program(result, "rapid", settings_from_dict({}), tmp_path / "a.txt")
    assert paths[0] == tmp_path / "a.mod"
    paths = write_program(result, "krl", settings_from_dict({}), tmp_path / "b")
    assert paths == [tmp_path / "b.src", tmp_path / "b.dat"]


@pytest.mark.parametrize(
    ("fmt", "profile", "name", "switched"),
    [("rapid", "abb-robot", "wall.mod", "doPump"), ("krl", "kuka-robot", "wall.src", "$OUT[")],
)
def test_verify_without_the_signal_names_the_outputs_the_program_switches(
    planned, tmp_path, fmt, profile, name, switched
):
    # a robot program written with a profile whose extrusion output is not the default one,
    # verified without that profile: every move is travel, and the note says which outputs
    # the program does switch (so the operator knows what to pass)
    toolpath, _ = planned
    _export(toolpath, fmt, tmp_path / name, "--settings", profile)
    res = runner.invoke(app, ["verify", str(tmp_path / name), "--scene", str(SCENE)])
    assert res.exit_code == 0, res.output
    note = next(ln for ln in res.output.splitlines() if "is never set" in ln)
    assert f"the program switches {switched}" in note and "--settings" in note
    assert "printing moves 0" in res.output
    # with the profile the same program prints, and the note is gone
    res = runner.invoke(app, ["verify", str(tmp_path / name), "--scene", str(SCENE), "--settings", profile])
    assert res.exit_code == 0 and "is never set" not in res.output and "printing moves 0" not in res.output
