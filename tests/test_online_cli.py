"""``beadpath simulate`` (issue 17, part 4): the done-when command on the shipped examples
in a real subprocess, its files read back by independent tools (Pillow for the GIF and
the player's frames, ``beadpath verify`` for the exported program), and bad input
answered with exit 2 naming the field, never a traceback."""

from __future__ import annotations

import base64
import io
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from beadpath.cli import app
from PIL import Image
from typer.testing import CliRunner

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "examples" / "online-hexagon.yaml"
EVENTS = ROOT / "examples" / "online-events.yaml"
runner = CliRunner()


def _run(*args: str | Path) -> tuple[int, str]:
    res = runner.invoke(app, ["simulate", *map(str, args)])
    return res.exit_code, res.output


@pytest.fixture(scope="module")
def done(tmp_path_factory) -> tuple[Path, subprocess.CompletedProcess[str]]:
    """The done-when command, run from a fresh directory as a user would."""
    cwd = tmp_path_factory.mktemp("done")
    proc = subprocess.run(
        [sys.executable, "-c", "from beadpath.cli import main; main()", "simulate", str(SCENE),
         "--events", str(EVENTS), "--planner", "tangent", "--out", "sim/"],
        cwd=cwd, capture_output=True, text=True, check=False,
    )  # fmt: skip
    return cwd / "sim", proc


def test_the_done_when_command_writes_the_toolpath_the_replans_and_the_animation(done):
    out, proc = done
    assert proc.returncode == 0, proc.stderr
    for name in ("toolpath.json", "toolpath.csv", "metrics.json", "world.yaml", "replans.json",
                 "simulation.json", "animation.gif", "frame.png", "offline/toolpath.json"):  # fmt: skip
        assert (out / name).is_file(), name
    assert not (out / "animation.html").exists()  # gif unless told
    summary = json.loads((out / "simulation.json").read_text())
    changes = json.loads((out / "replans.json").read_text())["changes"]
    assert summary["outcome"] == "completed" and summary["replans"] >= 1
    assert summary["replans"] == sum(c["from_point"] is not None for c in changes)
    assert summary["changes"] == len(changes)
    # the table and the summary name what the files hold
    text = proc.stdout
    assert "completed" in text and "competitive ratio" in text
    assert f"{summary['competitive_ratio']:.4f}" in text
    for c in changes:
        if c["action"] == "replanned":
            assert re.search(rf"│\s+{c['index']} │\s+{c['at_length']:.1f} │", text), c["index"]
    assert "beadpath export sim/toolpath.json --format gcode -o sim/print.gcode" in text
    assert "beadpath verify sim/print.gcode --scene sim/world.yaml" in text
    # world.yaml holds every obstacle the site ever held: the scene's and the events'
    world = yaml.safe_load((out / "world.yaml").read_text())
    scene = yaml.safe_load(SCENE.read_text())
    events = yaml.safe_load(EVENTS.read_text())
    added = sum(len(e.get("add", {}).get("circles", [])) for e in events["events"])
    expected = len(scene["obstacles"]["circles"]) + len(events["hidden"]["circles"]) + added
    assert len(world["obstacles"]["circles"]) == expected


def test_the_gif_has_the_frames_and_the_size_the_command_says(done):
    out, proc = done
    m = re.search(r"animation: (\d+) frames of (\d+) x (\d+) px", proc.stdout)
    assert m, proc.stdout
    n, w, h = map(int, m.groups())
    assert 1 < n <= 120
    with Image.open(out / "animation.gif") as gif:
        assert gif.format == "GIF" and gif.size == (w, h)
        assert gif.n_frames == n
        gif.seek(0)
        first = gif.convert("RGB").tobytes()
        gif.seek(n - 1)
        last = gif.convert("RGB").tobytes()
    assert first != last
    with Image.open(out / "frame.png") as still:
        assert still.size == (w, h)


def test_the_exported_program_verifies_against_the_world(done, tmp_path):
    out, _ = done
    gcode = tmp_path / "x.gcode"
    res = runner.invoke(app, ["export", str(out / "toolpath.json"), "--format", "gcode", "-o", str(gcode)])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["verify", str(gcode), "--scene", str(out / "world.yaml")])
    assert res.exit_code == 0, res.output
    assert "clean" in res.output


def test_the_html_player_is_self_contained(tmp_path):
    code, text = _run(SCENE, "--events", EVENTS, "--out", tmp_path / "h", "--animation", "html",
                      "--frames", "12", "--no-offline")  # fmt: skip
    assert code == 0, text
    out = tmp_path / "h"
    assert not (out / "animation.gif").exists() and not (out / "offline").exists()
    page = (out / "animation.html").read_text(encoding="utf-8")
    assert "http://" not in page and "https://" not in page
    assert "<link" not in page and 'src="' not in page.replace('src="data:', "")
    frames = json.loads(re.search(r"const FRAMES = (\[.*?\]);", page).group(1))
    assert len(frames) == 12
    sizes = set()
    for uri in frames:
        head, _, data = uri.partition(",")
        assert head == "data:image/png;base64"
        with Image.open(io.BytesIO(base64.b64decode(data))) as im:
            assert im.format == "PNG"
            sizes.add(im.size)
    with Image.open(out / "frame.png") as still:
        assert sizes == {still.size}
    code, text = _run(SCENE, "--events", EVENTS, "--out", tmp_path / "b", "--animation", "both",
                      "--frames", "5", "--no-offline")  # fmt: skip
    assert (
        code == 0
        and (tmp_path / "b" / "animation.gif").is_file()
        and (tmp_path / "b" / "animation.html").is_file()
    )


def test_no_animation_writes_none(tmp_path):
    code, text = _run(
        SCENE, "--events", EVENTS, "--out", tmp_path / "n", "--no-animation", "--strategy", "always"
    )
    out = tmp_path / "n"
    assert not any((out / n).exists() for n in ("animation.gif", "animation.html", "frame.png"))
    summary = json.loads((out / "simulation.json").read_text())
    changes = json.loads((out / "replans.json").read_text())["changes"]
    assert summary["strategy"] == "always"
    # every change after the start is a re-plan
    assert all(c["from_point"] is not None for c in changes if c["action"] != "planned")
    assert summary["replans"] == sum(c["action"] != "planned" for c in changes) > 0
    assert code == (0 if summary["outcome"] == "completed" else 1), text


def _write(path: Path, data: object) -> Path:
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("events", "field"),
    [
        ({"events": [{"at_length": -5, "add": {"circles": [[1, 2, 3]]}}]}, "events[0].at_length"),
        ({"sensor": {"range": 100, "colour": "red"}}, "sensor.colour"),
        ({"events": [{"at_length": 5, "remove": [999]}]}, "events[0].remove[0]"),
        ({"hidden": {"circles": [[1, 2, 3]]}}, "hidden"),
        ({"lookahead": "far"}, "lookahead"),
    ],
)
def test_a_bad_events_file_exits_2_naming_the_field(tmp_path, events, field):
    code, text = _run(SCENE, "--events", _write(tmp_path / "ev.yaml", events), "--out", tmp_path / "o")
    assert code == 2, text
    assert field in text and "Traceback" not in text
    assert not (tmp_path / "o").exists()


def test_bad_input_of_every_other_kind_exits_2(tmp_path):
    code, text = _run(SCENE, "--events", tmp_path / "missing.yaml", "--out", tmp_path / "o")
    assert code == 2 and "missing.yaml" in text
    code, text = _run(SCENE, "--events", EVENTS, "--out", tmp_path / "o", "--planner", "bogus")
    assert code == 2 and "bogus" in text
    code, text = _run(SCENE, "--events", EVENTS, "--out", tmp_path / "o", "--strategy", "sometimes")
    assert code == 2 and "sometimes" in text
    code, text = _run(SCENE, "--events", EVENTS, "--out", tmp_path / "o", "--frames", "1")
    assert code == 2
    code, text = _run(SCENE, "--events", EVENTS, "--out", tmp_path / "o", "--param", "grid_size")
    assert code == 2 and "grid_size" in text
    (tmp_path / "file").write_text("x")
    code, text = _run(SCENE, "--events", EVENTS, "--out", tmp_path / "file")
    assert code == 2 and "is a file" in text


def test_out_may_not_hold_an_input_nor_an_earlier_run_without_force(tmp_path):
    d = tmp_path / "work"
    d.mkdir()
    scene = Path(shutil.copy(SCENE, d / "world.yaml"))  # the name of an output
    code, text = _run(scene, "--events", EVENTS, "--out", d, "--force", "--no-animation")
    assert code == 2 and "input" in text
    assert scene.read_bytes() == SCENE.read_bytes()
    events = Path(shutil.copy(EVENTS, d / "events.yaml"))  # any input inside --out
    code, text = _run(SCENE, "--events", events, "--out", d, "--force", "--no-animation")
    assert code == 2 and "holds an input" in text
    out = tmp_path / "run"
    assert _run(SCENE, "--events", EVENTS, "--out", out, "--no-animation")[0] == 0
    before = (out / "simulation.json").read_bytes()
    code, text = _run(SCENE, "--events", EVENTS, "--out", out, "--no-animation")
    assert code == 2 and "--force" in text and "exists" in text
    assert (out / "simulation.json").read_bytes() == before
    code, text = _run(SCENE, "--events", EVENTS, "--out", out, "--no-animation", "--force", "--seed", "3")
    assert code == 0, text
    assert json.loads((out / "metrics.json").read_text())["seed"] == 3


def test_a_stop_exits_1_with_the_files_written(tmp_path):
    # a bucket put down over the path just ahead of the nozzle: the look-ahead is not clear
    events = _write(tmp_path / "stop.yaml", {"lookahead": 20, "events": [
        {"at_length": 300, "add": {"circles": [[450, 700, 120]]}}]})  # fmt: skip
    code, text = _run(SCENE, "--events", events, "--out", tmp_path / "s", "--frames", "8")
    assert code == 1, text
    assert "stopped" in text and "Traceback" not in text
    # toolpath.json is refused; the hint is printed.json's program and its printing site
    assert "refuses" in text and "printed.json" in text and "printed-world.yaml" in text
    summary = json.loads((tmp_path / "s" / "simulation.json").read_text())
    assert summary["outcome"] == "stopped" and summary["stops"] == 1
    assert summary["printed_length"] == pytest.approx(300.0)
    with Image.open(tmp_path / "s" / "animation.gif") as gif:
        assert gif.n_frames == 8


def test_the_command_line_copies_of_the_library_constants_agree_and_start_light():
    from beadpath.cli import simulate as cli
    from beadpath.online import STRATEGIES, animate

    assert tuple(s.value for s in cli.Strategy) == STRATEGIES
    assert cli.ANIMATION_FILES == animate.ANIMATION_FORMATS
    assert (cli.DEFAULT_FRAMES, cli.MAX_FRAMES) == (animate.DEFAULT_FRAMES, animate.MAX_FRAMES)
    # `beadpath --help` imports the command without numpy, pydantic or shapely
    code = "import sys, beadpath.cli.main; print(sorted({'numpy', 'pydantic', 'shapely'} & set(sys.modules)))"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == "[]"
