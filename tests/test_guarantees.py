"""Issue 14, the guarantees: user text cannot inject commands, export re-checks its input,
numbers are finite, verify fails on what it cannot check, outputs never replace inputs."""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path

import beadpath as bp
import pytest
from beadpath.cli import app
from beadpath.errors import InvalidInputError
from beadpath.export import check_toolpath, load_toolpath, render, settings_from_dict
from beadpath.export.sanitize import KRL_NAME_LIMIT, RAPID_NAME_LIMIT, comment, identifier
from beadpath.export.settings import SettingsError
from beadpath.verify import parse_gcode
from gcodeparser import parse_gcode_lines
from hypothesis import given
from hypothesis import settings as hypothesis_settings
from hypothesis import strategies as st
from test_export_fixtures import open_toolpath, write_case
from typer.testing import CliRunner

runner = CliRunner()

EVIL = [
    "wall\nG28\nG1 X0 Y0 E100",
    "wall\rG28\rG1 X0 Y0 E100",
    "wall\r\nG1 X0 Y0 E100",
    "wall\x00G28",
    "wall\u2028G1 X0 Y0 E100",
    "wall\u2029G28",
    "wall\x85G28",
    "wall\x0bG28\x0cG1 X0",
    "quote \" and 'single' and back\\slash",
    "x" * 5000,
    "ENDPROC\nENDMODULE\nMODULE evil\nPROC main()\nMoveL [[0,0,0]],v10,fine,tool0;",
    "END\nDEF evil( )\nLIN {X 0,Y 0,Z 0}",
]


def _result(name: str, planner: str = "hand") -> bp.PlanResult:
    tp = open_toolpath()
    tp["scene"]["name"] = name
    tp["planner"] = planner
    return _load(tp)


def _load(tp: dict) -> bp.PlanResult:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "toolpath.json"
        p.write_text(json.dumps(tp), encoding="utf-8")
        return bp.PlanResult.load(p)


def _code(text: str, marker: str) -> list[str]:
    """The program's lines with comments (from ``marker``) removed, blank lines dropped."""
    out = []
    for line in text.splitlines():
        s = line.split(marker, 1)[0].rstrip()
        if s.strip():
            out.append(s)
    return out


# ------------------------------------------------------------------------- injection


def test_comment_and_identifier_are_safe():
    for text in EVIL:
        c = comment(text)
        assert re.fullmatch(r"[\x20-\x7e]*", c) and len(c) <= 120
        for limit in (RAPID_NAME_LIMIT, KRL_NAME_LIMIT):
            n = identifier(text, limit)
            assert re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", n) and len(n) <= limit
    assert identifier("9lives", 24) == "bp_9lives" and identifier("", 24) == "bp"


@pytest.mark.parametrize("evil", EVIL)
def test_names_cannot_inject_gcode(evil):
    base = {"base": "gantry-pump", "layers": 2}
    plain = render(_result("wall"), "gcode", settings_from_dict({**base, "name": "p"}))
    text = render(_result(evil, planner=evil), "gcode", settings_from_dict({**base, "name": evil}))[
        "print.gcode"
    ]
    ref = plain["print.gcode"]
    assert re.fullmatch(r"[\x20-\x7e\n]*", text)
    # the independent parser sees the same commands, and only comments differ
    assert [(g.command, g.params) for g in parse_gcode_lines(text)] == [
        (g.command, g.params) for g in parse_gcode_lines(ref)
    ]
    assert _code(text, ";") == _code(ref, ";")
    mine, theirs = parse_gcode(text), parse_gcode(ref)
    assert len(mine.moves) == len(theirs.moves) and mine.unchecked == theirs.unchecked


@pytest.mark.parametrize("evil", EVIL)
@pytest.mark.parametrize(("fmt", "marker"), [("rapid", "!"), ("krl", ";"), ("svg", "<title>")])
def test_names_cannot_inject_rapid_krl_svg(evil, fmt, marker):
    settings = settings_from_dict({"name": evil})
    plain = render(_result("wall"), fmt, settings_from_dict({"name": "p"}), stem="print")
    texts = render(_result(evil, planner=evil), fmt, settings, stem="print")
    assert list(texts) == list(plain)
    for name, text in texts.items():
        assert re.fullmatch(r"[\x20-\x7e\n]*", text), name
        assert _code(text, marker) == _code(plain[name], marker), name


@hypothesis_settings(max_examples=60, deadline=None)
@given(name=st.text(max_size=200))
def test_any_text_cannot_inject(name):
    plain = render(_result("wall"), "gcode", settings_from_dict({}))["print.gcode"]
    text = render(_result(name, planner=name), "gcode", settings_from_dict({"name": name}))["print.gcode"]
    assert re.fullmatch(r"[\x20-\x7e\n]*", text)
    assert _code(text, ";") == _code(plain, ";")


def test_template_values_cannot_inject():
    s = settings_from_dict({"name": "a\nG28\nG1 X0 E9", "gcode": {"start": "; start {name}\nG4 S1"}})
    text = render(_result("wall"), "gcode", s)["print.gcode"]
    assert "\nG28" not in text and "; start a?G28?G1 X0 E9\nG4 S1" in text


def test_krl_stem_is_a_valid_name_and_output_must_match(tmp_path):
    texts = render(_result("wall"), "krl", settings_from_dict({}), stem="my print-1")
    assert set(texts) == {"my_print_1.src", "my_print_1.dat"}
    assert "DEF my_print_1( )" in texts["my_print_1.src"]
    long = render(_result("wall"), "krl", settings_from_dict({}), stem="k" * 40)
    src = next(iter(long.values()))
    assert all(len(m) <= KRL_NAME_LIMIT for m in re.findall(r"DEF (\w+)", src))
    _, tp = write_case(tmp_path, "open")
    r = runner.invoke(app, ["export", str(tp), "-f", "krl", "-o", str(tmp_path / "my print.src")])
    assert r.exit_code == 2 and "my_print.src" in r.output


# ----------------------------------------------------------------------- export input


def _broken(tmp_path: Path, edit) -> Path:
    tp = open_toolpath()
    edit(tp)
    p = tmp_path / "toolpath.json"
    p.write_text(json.dumps(tp), encoding="utf-8")
    return p


def _elements(tp):
    return tp["legs"][0]["elements"]


def _through(tp):
    # the straight wall through the column instead of the detour
    tp["legs"][0]["elements"] = [{"type": "line", "start": [20.0, 60.0], "end": [180.0, 60.0]}]


def _outside(tp):
    els = _elements(tp)
    els[:] = [
        {"type": "line", "start": [20.0, 60.0], "end": [20.0, 130.0]},
        {"type": "line", "start": [20.0, 130.0], "end": [180.0, 130.0]},
        {"type": "line", "start": [180.0, 130.0], "end": [180.0, 60.0]},
    ]


def _off_vertex(tp):
    _elements(tp)[-1]["end"] = [180.0, 110.0]


def _gap(tp):
    _elements(tp)[2]["start"][0] += 0.5


def _radius_zero(tp):
    _elements(tp)[1]["radius"] = 0


def _radius_nan(tp):
    _elements(tp)[1]["radius"] = float("nan")


def _angle_inf(tp):
    _elements(tp)[1]["end_angle"] = float("inf")


@pytest.mark.parametrize(
    ("edit", "words"),
    [
        (_through, ["legs[0].elements[0]", "circle 0", "clearance"]),
        (_outside, ["legs[0].elements[0]", "workspace"]),
        (_off_vertex, ["legs[0].elements[2].end", "off the leg's vertex"]),
        (_gap, ["legs[0].elements[2].start", "gap of 0.5"]),
        (_radius_zero, ["legs[0].elements[1].radius", "= 0"]),
        (_radius_nan, ["legs[0].elements[1].radius", "nan"]),
        (_angle_inf, ["legs[0].elements[1].end_angle", "inf"]),
    ],
)
def test_export_refuses_a_bad_toolpath(tmp_path, edit, words):
    p = _broken(tmp_path, edit)
    with pytest.raises(InvalidInputError) as exc:
        check_toolpath(load_toolpath(p))
    for w in words:
        assert w in str(exc.value), str(exc.value)
    r = runner.invoke(app, ["export", str(p), "-o", str(tmp_path / "p.gcode")])
    assert r.exit_code == 2 and "Traceback" not in r.output, r.output
    assert words[0] in r.output
    assert not (tmp_path / "p.gcode").exists()


def test_export_accepts_the_exact_toolpath(tmp_path):
    _, tp = write_case(tmp_path, "closed")
    check_toolpath(load_toolpath(tp))  # the clearance is met to 1e-9 mm
    _, tp = write_case(tmp_path / "o", "open")
    check_toolpath(load_toolpath(tp))


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("not json {", ["not a readable JSON file"]),
        ("[1, 2]", ["toolpath", "JSON object"]),
        (json.dumps({"format": "other/1"}), ["format", "other/1"]),
        (json.dumps({"format": "beadpath.toolpath/1"}), ["status", "missing"]),
    ],
)
def test_corrupt_toolpath_names_the_field(tmp_path, text, words):
    p = tmp_path / "toolpath.json"
    p.write_text(text, encoding="utf-8")
    r = runner.invoke(app, ["export", str(p)])
    assert r.exit_code == 2 and "Traceback" not in r.output
    for w in words:
        assert w in r.output, r.output


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda tp: tp.__setitem__("legs", "many"), "legs"),
        (lambda tp: tp["legs"][0].pop("elements"), "legs[0].elements"),
        (lambda tp: tp["legs"][0].__setitem__("start", [1, "a"]), "legs[0].start"),
        (lambda tp: tp["legs"][0].__setitem__("runtime_s", "slow"), "legs[0].runtime_s"),
        (lambda tp: tp["legs"][0]["points"].__setitem__(0, None), "legs[0].points[0]"),
        (lambda tp: tp.__setitem__("seed", 1.5), "seed"),
        (lambda tp: tp["legs"][0]["metrics"].__setitem__("length", "long"), "legs[0].metrics.length"),
        (lambda tp: tp["scene"].__setitem__("bead_width", -1), "bead_width"),
    ],
)
def test_wrong_types_name_the_field(tmp_path, edit, field):
    p = _broken(tmp_path, edit)
    with pytest.raises(InvalidInputError, match=re.escape(field)):
        load_toolpath(p)
    r = runner.invoke(app, ["export", str(p)])
    assert r.exit_code == 2 and field in r.output and "Traceback" not in r.output


# ---------------------------------------------------------------------------- numbers


@pytest.mark.parametrize(
    ("data", "field"),
    [
        ({"travel_speed": 1e308}, "travel_speed"),
        ({"print_speed": float("inf")}, "print_speed"),
        ({"layer_height": 1e300}, "layer_height"),
        ({"travel_lift": float("nan")}, "travel_lift"),
        ({"z_offset": -1e200}, "z_offset"),
        ({"rapid": {"tool_tcp": [0, 0, 1e12]}}, "rapid.tool_tcp"),
        ({"krl": {"orientation": [0, 1e9, 0]}}, "krl.orientation"),
        ({"rapid": {"zone_fraction": 1e9}}, "rapid.zone_fraction"),
    ],
)
def test_settings_refuse_insane_numbers(data, field):
    with pytest.raises(SettingsError, match=rf"invalid {re.escape(field)}"):
        settings_from_dict(data)


def test_no_program_holds_a_non_finite_number():
    s = settings_from_dict({"travel_speed": 1e5, "print_speed": 1e5, "layers": 3})
    for fmt in ("gcode", "rapid", "krl", "csv", "json", "svg"):
        for text in render(_result("wall"), fmt, s).values():
            assert not re.search(r"(?i)\b(inf|nan)\b", text), fmt
    bad = copy.deepcopy(open_toolpath())
    bad["scene"]["bead_width"] = 1e300
    with pytest.raises(InvalidInputError):
        render(_load(bad), "gcode", settings_from_dict({}))


def test_sanitise_leaves_plain_names_alone():
    assert comment("paper-random-closed-64-seed5") == "paper-random-closed-64-seed5"
    assert identifier("BP_Print", RAPID_NAME_LIMIT) == "BP_Print"


# --------------------------------------------------------------- verify: what it cannot check


def _exported(tmp_path: Path, fmt: str = "gcode") -> tuple[Path, Path, Path]:
    scene_path, tp = write_case(tmp_path / "case", "open")
    suffix = {"gcode": ".gcode", "rapid": ".mod", "krl": ".src"}[fmt]
    out = tmp_path / f"p{suffix}"
    r = runner.invoke(app, ["export", str(tp), "-f", fmt, "-o", str(out)])
    assert r.exit_code == 0, r.output
    return scene_path, tp, out


def _verify(program: Path, scene: Path, *extra: str):
    return runner.invoke(app, ["verify", str(program), "--scene", str(scene), *extra])


def _insert_after_first(path: Path, prefix: str, lines: list[str]) -> None:
    text = path.read_text().splitlines()
    i = next(k for k, ln in enumerate(text) if ln.strip().startswith(prefix))
    text[i + 1 : i + 1] = lines
    path.write_text("\n".join(text) + "\n")


def test_exported_programs_verify_clean(tmp_path):
    for fmt in ("gcode", "rapid", "krl"):
        scene, _, out = _exported(tmp_path / fmt, fmt)
        r = _verify(out, scene)
        assert r.exit_code == 0 and "clean" in r.output, (fmt, r.output)
        assert "approach moves" in r.output


def test_motion_after_homing_fails_unless_allowed(tmp_path):
    scene, _, out = _exported(tmp_path)
    # what the injection used to write: homing, then an extruding move from nowhere
    _insert_after_first(out, "G1 ", ["G28", "G1 X100 Y55 E100", "G1 X20 Y60 E1"])
    r = _verify(out, scene)
    assert r.exit_code == 1 and "unchecked" in r.output and "G28" in r.output, r.output
    r = _verify(out, scene, "--allow-unchecked")
    assert "could not be checked (allowed)" in r.output
    # the move that follows (known start again) is still checked: it crosses the column
    assert r.exit_code == 1 and "clearance" in r.output


@pytest.mark.parametrize("line", ["G29", "M600", "X10 Y10", "G2 X30 Y60", "G92 X0 Y0", "G53 G0 X0", "D5"])
def test_unsupported_gcode_fails(tmp_path, line):
    scene, _, out = _exported(tmp_path)
    _insert_after_first(out, "G1 ", [line])
    r = _verify(out, scene)
    assert r.exit_code == 1 and "unsupported" in r.output, r.output
    r = _verify(out, scene, "--allow-unchecked")
    assert "could not be checked (allowed)" in r.output  # G92 X0 Y0 then shifts the frame: exit 1
    assert r.exit_code == (1 if line.startswith("G92") else 0), r.output


def test_printing_before_the_first_known_position_fails(tmp_path):
    scene, _, _ = _exported(tmp_path)
    g = tmp_path / "blind.gcode"
    g.write_text("M83\nG1 X20 Y60 Z5 E3\nG1 X30 Y60 E1\n")
    r = _verify(g, scene)
    assert r.exit_code == 1 and "printing move from an unknown position" in r.output


@pytest.mark.parametrize(
    ("fmt", "lines", "what"),
    [
        ("rapid", ["MoveAbsJ [[0,0,0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]], v100, fine, tool0;"], "unchecked"),
        (
            "rapid",
            ["MoveLDO [[0,0,0],[1,0,0,0],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]], v100, fine, t, do1, 1;"],
            "unsupported",
        ),
        ("rapid", ["GoSomewhere;"], "unsupported"),
        ("krl", ["SLIN {X 0, Y 0, Z 0}"], "unsupported"),
        ("krl", ["PTP {A1 0, A2 -90, A3 90, A4 0, A5 0, A6 0}", "LIN {X 30, Y 60, Z 10}"], "unchecked"),
        ("krl", ["elsewhere( )"], "unsupported"),
        ("krl", ["$BASE = BASE_DATA[2]"], "unsupported"),
    ],
)
def test_rapid_krl_unchecked_and_unsupported(tmp_path, fmt, lines, what):
    scene, _, out = _exported(tmp_path, fmt)
    target = out if fmt == "krl" else tmp_path / "p_1.mod"
    _insert_after_first(target, "MoveL" if fmt == "rapid" else "LIN ", lines)
    r = _verify(out, scene)
    assert r.exit_code == 1 and what in r.output, r.output
    r = _verify(out, scene, "--allow-unchecked")
    assert "could not be checked (allowed)" in r.output


@pytest.mark.parametrize(
    ("option", "value"),
    [
        ("--tolerance", "nan"),
        ("--tolerance", "inf"),
        ("--tolerance", "-1"),
        ("--tolerance", "1e9"),
        ("--path-tolerance", "nan"),
        ("--path-tolerance", "-0.1"),
        ("--path-tolerance", "1e9"),
    ],
)
def test_tolerances_are_bounded(tmp_path, option, value):
    scene, tp, out = _exported(tmp_path)
    r = _verify(out, scene, "--toolpath", str(tp), option, value)
    assert r.exit_code == 2 and f"{option} = {float(value):g}" in r.output and "Traceback" not in r.output


def test_path_tolerance_zero_runs(tmp_path):
    scene, tp, out = _exported(tmp_path)
    r = _verify(out, scene, "--toolpath", str(tp), "--path-tolerance", "0")
    assert r.exit_code in (0, 1) and "Traceback" not in r.output, r.output
    r = _verify(out, scene, "--toolpath", str(tp), "--tolerance", "0")  # the text's rounding shows
    assert r.exit_code == 1 and "clearance" in r.output and "Traceback" not in r.output


def test_a_huge_tolerance_cannot_hide_a_clearance_cut(tmp_path):
    scene, _, out = _exported(tmp_path)
    _insert_after_first(out, "G1 ", ["G1 X100 Y62 E1 ; 8 mm inside the clearance"])
    assert _verify(out, scene, "--tolerance", "1e9").exit_code == 2
    r = _verify(out, scene, "--tolerance", "5")
    assert r.exit_code == 1 and "clearance" in r.output


# ------------------------------------------------------------------ outputs never replace inputs


def test_export_never_replaces_its_input(tmp_path):
    _, tp = write_case(tmp_path, "open")
    before = tp.read_bytes()
    for extra in ([], ["--force"]):
        r = runner.invoke(app, ["export", str(tp), "-f", "json", "-o", str(tp), *extra])
        assert r.exit_code == 2 and "is an input" in r.output, r.output
    settings = tmp_path / "s.yaml"
    settings.write_text("layers: 2\n")
    r = runner.invoke(
        app, ["export", str(tp), "-s", str(settings), "-f", "csv", "-o", str(settings.with_suffix(".csv"))]
    )
    assert r.exit_code == 0, r.output
    r = runner.invoke(app, ["export", str(tp), "-s", str(settings), "-o", str(settings), "--force"])
    assert r.exit_code == 2 and "is an input" in r.output
    assert tp.read_bytes() == before and settings.read_text() == "layers: 2\n"


def test_export_replaces_an_output_only_with_force(tmp_path):
    _, tp = write_case(tmp_path, "open")
    out = tmp_path / "p.gcode"
    assert runner.invoke(app, ["export", str(tp), "-o", str(out)]).exit_code == 0
    r = runner.invoke(app, ["export", str(tp), "-o", str(out)])
    assert r.exit_code == 2 and "--force" in r.output and str(out) in r.output
    assert runner.invoke(app, ["export", str(tp), "-o", str(out), "--force"]).exit_code == 0
    # a RAPID part module in the way counts too
    (tmp_path / "r_1.mod").write_text("keep me")
    r = runner.invoke(app, ["export", str(tp), "-f", "rapid", "-o", str(tmp_path / "r.mod")])
    assert r.exit_code == 2 and "r_1.mod" in r.output and not (tmp_path / "r.mod").exists()
    r = runner.invoke(app, ["export", str(tp), "-o", str(tmp_path)])
    assert r.exit_code == 2 and "is a directory" in r.output


def test_plan_out_directory_rules(tmp_path, monkeypatch):
    scene = tmp_path / "scene.yaml"
    assert runner.invoke(app, ["scene", "paper", "--count", "4", "-o", str(scene)]).exit_code == 0
    afile = tmp_path / "afile"
    afile.write_text("x")
    r = runner.invoke(app, ["plan", str(scene), "--out", str(afile), "--no-plot"])
    assert r.exit_code == 2 and "is a file" in r.output and "Traceback" not in r.output
    r = runner.invoke(app, ["plan", str(scene), "--out", str(afile / "sub"), "--no-plot"])
    assert r.exit_code == 2 and "not a directory" in r.output
    out = tmp_path / "out"
    for _ in range(2):  # a previous run's files are replaced
        assert runner.invoke(app, ["plan", str(scene), "--out", str(out), "--no-plot"]).exit_code == 0
    monkeypatch.chdir(tmp_path)
    assert runner.invoke(app, ["plan", "scene.yaml", "--out", ".", "--no-plot"]).exit_code == 0
    # a scene called toolpath.json in the output directory is never replaced
    sj = out / "toolpath.json"
    sj.write_text(json.dumps(bp.Scene.load(scene).to_dict()))
    r = runner.invoke(app, ["plan", str(sj), "--out", str(out), "--no-plot"])
    assert r.exit_code == 2 and "is an input" in r.output
    assert bp.Scene.from_dict(json.loads(sj.read_text())).structure


def test_scene_outputs(tmp_path):
    out = tmp_path / "s.yaml"
    assert runner.invoke(app, ["scene", "paper", "-o", str(out)]).exit_code == 0
    r = runner.invoke(app, ["scene", "paper", "-o", str(out)])
    assert r.exit_code == 2 and "--force" in r.output
    assert runner.invoke(app, ["scene", "paper", "-o", str(out), "--force"]).exit_code == 0
    geo = tmp_path / "site.geojson"
    geo.write_text(json.dumps({"type": "FeatureCollection", "features": []}))
    r = runner.invoke(app, ["scene", "import", str(geo), "-o", str(geo), "--force"])
    assert r.exit_code == 2 and "is an input" in r.output
    r = runner.invoke(app, ["scene", "schema", "-o", "/dev/full", "--force"])  # a full disk
    assert r.exit_code == 2 and "cannot write /dev/full" in r.output and "Traceback" not in r.output
    r = runner.invoke(app, ["scene", "schema", "-o", str(out)])
    assert r.exit_code == 2 and "--force" in r.output


def test_study_outputs(tmp_path):
    d = tmp_path / "st"
    d.mkdir()
    cfg = d / "study.yaml"
    cfg.write_text("name: x\nsweeps: []\n")
    r = runner.invoke(app, ["study", "run", str(cfg), "--out", str(d), "--executor", "serial"])
    assert r.exit_code == 2 and "is an input" in r.output and cfg.read_text() == "name: x\nsweeps: []\n"
    (d / "study.sqlite").write_text("")
    r = runner.invoke(app, ["study", "export", str(d), "-o", str(d / "study.sqlite"), "--force"])
    assert r.exit_code == 2 and "is an input" in r.output


# ---------------------------------------------------------------------------------- Dask


def _listening(pid_root: int) -> list[tuple[str, int]]:
    psutil = pytest.importorskip("psutil")
    me = psutil.Process(pid_root)
    out = []
    for p in [me, *me.children(recursive=True)]:
        try:
            conns = p.net_connections(kind="inet")
        except psutil.Error:
            continue
        out += [(c.laddr.ip, c.laddr.port) for c in conns if c.status == psutil.CONN_LISTEN]
    return out


def test_local_dask_cluster_is_loopback_only_without_dashboard():
    pytest.importorskip("distributed")
    import os
    import urllib.error
    import urllib.request

    from beadpath.study.executors import DaskExecutor

    ex = DaskExecutor(n_workers=1)
    try:
        ports = _listening(os.getpid())
        assert ports and all(ip == "127.0.0.1" for ip, _ in ports), ports
        assert 8787 not in {p for _, p in ports}
        http = ex.client.scheduler_info()["services"].get("dashboard")
        with pytest.raises(urllib.error.HTTPError) as exc:
            urllib.request.urlopen(f"http://127.0.0.1:{http}/status", timeout=5)
        assert exc.value.code == 404
    finally:
        ex.close()


def test_dask_missing_or_bad_workers_are_bad_input(monkeypatch):
    import sys

    from beadpath.study.executors import make_executor

    monkeypatch.setitem(sys.modules, "distributed", None)  # as if the extra were not installed
    with pytest.raises(InvalidInputError, match="Dask is not installed"):
        make_executor(scheduler="tcp://127.0.0.1:8786")
    r = runner.invoke(app, ["study", "paper", "--out", "x", "--scheduler", "tcp://127.0.0.1:8786"])
    assert r.exit_code == 2 and "beadpath[dask]" in r.output and "Traceback" not in r.output
    for args in (["-j", "-1"], ["-j", "0"], ["--dask-workers", "-2"]):
        r = runner.invoke(app, ["study", "paper", "--out", "x", *args])
        assert r.exit_code == 2 and args[1] in r.output and "Traceback" not in r.output, r.output


def test_write_errors_name_the_path(tmp_path, monkeypatch):
    _, tp = write_case(tmp_path, "open")
    scene = tmp_path / "scene.yaml"

    def denied(self, *args, **kwargs):
        raise PermissionError(13, "Permission denied", str(self))

    monkeypatch.setattr(Path, "write_text", denied)  # as for a read-only folder (tests may run as root)
    out = tmp_path / "ro" / "p.gcode"
    r = runner.invoke(app, ["export", str(tp), "-o", str(out)])
    assert r.exit_code == 2 and f"cannot write {out}: Permission denied" in r.output, r.output
    r = runner.invoke(app, ["plan", str(scene), "--out", str(tmp_path / "ro"), "--no-plot"])
    assert r.exit_code == 2 and "cannot write" in r.output and "Permission denied" in r.output, r.output
