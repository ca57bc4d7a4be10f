"""``beadpath online`` (issue 17, part 5): a real subprocess fed events on stdin while it
prints, its G-code read back by an independent parser (gcodeparser) and its printing
path checked against every obstacle by shapely; ``beadpath verify`` on the output; the
stop, the bad line, EOF at once; and, in process with a scripted clock, the bounded
look-ahead (no line is written for a piece outside the committed look-ahead).
"""

from __future__ import annotations

import io
import json
import math
import os
import subprocess
import sys
import threading
from pathlib import Path

import beadpath as bp
import pytest
from beadpath.cli.main import app
from beadpath.online import Simulator, load_events
from beadpath.online.stream import Incoming, LineReader, Stream
from gcodeparser import parse_gcode_lines
from shapely.geometry import LineString, Point
from typer.testing import CliRunner

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "examples" / "online-hexagon.yaml"
EVENTS = ROOT / "examples" / "online-events.yaml"
#: A guard against a hung process, not a timing threshold.
HANG = 120


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(Path(bp.__file__).resolve().parents[1]) + os.pathsep + env.get("PYTHONPATH", "")
    return env


class Running:
    """``beadpath online`` as a subprocess; stdout lines collected on a thread."""

    def __init__(self, *args: str) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "beadpath.cli", "online", *args],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            bufsize=1,
            env=_env(),
        )
        self.lines: list[str] = []
        self.printing = threading.Event()
        self._t = threading.Thread(target=self._read, daemon=True)
        self._t.start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for ln in self.proc.stdout:
            self.lines.append(ln.rstrip("\n"))
            if ln.startswith("G1 "):
                self.printing.set()

    def send(self, *lines: str) -> None:
        assert self.proc.stdin is not None
        for ln in lines:
            self.proc.stdin.write(ln + "\n")
        self.proc.stdin.flush()

    def finish(self) -> tuple[int, list[str], str]:
        assert self.proc.stdin is not None
        self.proc.stdin.close()
        err = self.proc.stderr.read() if self.proc.stderr else ""
        code = self.proc.wait(timeout=HANG)
        self._t.join(timeout=HANG)
        return code, self.lines, err


def _printing_segments(text: str) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """The XY segments of the moves that extrude, per gcodeparser (relative E: E > 0)."""
    x = y = None
    out = []
    for g in parse_gcode_lines(text):
        letter, num = g.command
        if letter != "G" or num not in (0, 1, 2, 3):
            continue
        assert num in (0, 1), "the default profile writes arcs as G1 polylines"
        nx, ny = g.params.get("X", x), g.params.get("Y", y)
        if num == 1 and float(g.params.get("E", 0.0)) > 0:
            assert x is not None and y is not None
            out.append(((float(x), float(y)), (float(nx), float(ny))))
        x, y = nx, ny
    return out


def _least_clearance(segments, circles) -> float:
    least = math.inf
    for a, b in segments:
        piece = LineString([a, b]) if a != b else Point(a)
        for cx, cy, r in circles:
            least = min(least, piece.distance(Point(cx, cy)) - r)
    return least


def _every_circle(extra: list[list[float]]) -> list[list[float]]:
    """Every circle the site ever holds, read from the files themselves (not the world)."""
    import yaml

    scene = yaml.safe_load(SCENE.read_text())
    events = yaml.safe_load(EVENTS.read_text())
    out = list(scene["obstacles"]["circles"]) + list(events["hidden"]["circles"])
    for e in events["events"]:
        out += e.get("add", {}).get("circles", [])
    return out + extra


def _status(lines: list[str]) -> str:
    assert lines, "no output"
    assert lines[-1].startswith("; beadpath: "), lines[-5:]
    return lines[-1]


def _verify(gcode: Path, world: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "beadpath.cli", "verify", str(gcode), "--scene", str(world), *extra],
        capture_output=True,
        text=True,
        env=_env(),
        timeout=HANG,
    )


def _leg5_middle() -> tuple[float, float]:
    """A point of the first plan's last leg (far ahead of the nozzle at the start)."""
    sim = Simulator(bp.Scene.load(SCENE), load_events(EVENTS), "tangent")
    sim.start()
    leg = [e for e, k in sim.rest if k == 5]
    e = leg[len(leg) // 2]
    return e.point(0.5)


# ----------------------------------------------------------------------------- a real run


def test_event_on_stdin_while_running_replans_and_stays_clear(tmp_path):
    x, y = _leg5_middle()
    bucket = [round(x, 3), round(y, 3), 15.0]
    out = tmp_path / "run"
    # 8 decimals: the written numbers' rounding (< 1e-8 mm) stays inside the check's 1e-6
    settings = tmp_path / "fine.yaml"
    settings.write_text("base: generic-marlin\ngcode: {xy_decimals: 8}\n")
    run = Running(
        str(SCENE),
        "--events",
        str(EVENTS),
        "--settings",
        str(settings),
        "--time-scale",
        "10",
        "--out",
        str(out),
    )
    assert run.printing.wait(HANG), "no printing line came out"
    written_before = len(run.lines)
    run.send(json.dumps({"add": {"circles": [bucket]}}))
    code, lines, err = run.finish()
    assert code == 0, err
    assert _status(lines).startswith("; beadpath: completed: ")
    assert "1 stdin events applied, 0 bad stdin lines skipped" in lines[-1]
    assert len(lines) > written_before
    # the stream's event is obstacle 65 (32 scene, 32 hidden, 1 from the file) and re-planned
    ours = [ln for ln in err.splitlines() if "stdin line 1: added 65" in ln]
    assert ours and "re-planned" in ours[0], err
    text = "\n".join(lines) + "\n"
    segments = _printing_segments(text)
    assert segments[0][0] == (700.0, 480.0) and segments[-1][1] == (700.0, 480.0)
    scene = bp.Scene.load(SCENE)
    assert _least_clearance(segments, _every_circle([bucket])) >= scene.effective_clearance - 1e-6
    gcode = tmp_path / "stream.gcode"
    gcode.write_text(text)
    world = bp.Scene.load(out / "world.yaml")
    assert len(world.obstacles.circles) == 66
    checked = _verify(
        gcode, out / "world.yaml", "--settings", str(settings), "--toolpath", str(out / "toolpath.json")
    )
    assert checked.returncode == 0, checked.stdout + checked.stderr
    assert "clean" in checked.stdout


def test_an_event_enclosing_the_nozzle_stops(tmp_path):
    run = Running(str(SCENE), "--events", str(EVENTS), "--time-scale", "10")
    assert run.printing.wait(HANG)
    run.send(json.dumps({"add": {"circles": [[400.0, 400.0, 390.0]]}}))
    code, lines, err = run.finish()
    assert code == 1, err
    status = _status(lines)
    assert status.startswith("; beadpath: stopped: ") and "committed look-ahead" in status
    assert "stdin line 1: added 65" in err
    # lines past the nozzle were sent: the quick stop comes before the status line
    assert lines[-2].startswith("M410")


def test_a_bad_line_is_skipped_with_a_warning_and_counted():
    run = Running(str(SCENE), "--time-scale", "0")
    run.send("{not json", '{"add": {"circles": [[1, 2]]}}')
    code, lines, err = run.finish()
    assert code == 2, err
    assert _status(lines).startswith("; beadpath: completed: ")
    assert "2 bad stdin lines skipped" in lines[-1]
    assert "stdin line 1" in err and "not JSON" in err
    assert "stdin line 2.add.circles[0][2]" in err
    assert "Traceback" not in err


def test_strict_stops_at_a_bad_line():
    run = Running(str(SCENE), "--time-scale", "0", "--strict")
    run.send('{"remove": [999]}')
    code, lines, err = run.finish()
    assert code == 2, err
    assert _status(lines).startswith("; beadpath: stopped: bad input: invalid stdin line 1.remove[0] = 999")
    assert "Traceback" not in err


def test_eof_at_once_completes(tmp_path):
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "beadpath.cli",
            "online",
            str(SCENE),
            "--time-scale",
            "0",
            "-o",
            str(tmp_path),
        ],
        input="",
        capture_output=True,
        text=True,
        env=_env(),
        timeout=HANG,
    )
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert _status(lines).startswith("; beadpath: completed: ")
    gcode = tmp_path / "stream.gcode"
    gcode.write_text(proc.stdout)
    checked = _verify(gcode, tmp_path / "world.yaml")
    assert checked.returncode == 0, checked.stdout


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--format", "rapid"], "cannot be sent a move at a time"),
        (["--format", "krl"], "cannot be sent a move at a time"),
        (["--format", "svg"], "--format"),
        (["--time-scale", "-1"], "--time-scale"),
        (["--time-scale", "nan"], "--time-scale"),
        (["--events", "missing.yaml"], "missing.yaml"),
        (["--planner", "nope"], "nope"),
    ],
)
def test_bad_options_exit_2_before_any_program_line(args, needle):
    res = CliRunner().invoke(app, ["online", str(SCENE), *args], input="")
    assert res.exit_code == 2, res.output
    assert needle in " ".join(res.stderr.split())
    assert res.stdout == ""
    assert res.exception is None or isinstance(res.exception, SystemExit)


# ----------------------------------------------------------------------------- in process


class Scripted:
    """Lines that arrive at given clock times; ``wait`` moves the clock on."""

    def __init__(self, items: list[tuple[float, str]]) -> None:
        self.t = 0.0
        self.items = list(items)
        self.n = 0

    def clock(self) -> float:
        return self.t

    def ready(self) -> list[Incoming]:
        out = []
        while self.items and self.items[0][0] <= self.t:
            self.n += 1
            out.append(Incoming(self.n, text=self.items.pop(0)[1]))
        if not self.items:
            out.append(Incoming(self.n + 1, eof=True))
        return out

    def wait(self, timeout: float) -> None:
        self.t += timeout


class Watched(io.StringIO):
    """An output that records, at every line, how far the lines run ahead of the nozzle."""

    stream: Stream | None = None
    ahead: list[float]

    def write(self, s: str) -> int:
        if self.stream is not None and not self.stream.sim.done:
            self.ahead.append(self.stream.emitted - self.stream.sim.s)
        return super().write(s)


@pytest.mark.parametrize("profile", ["generic-marlin", "gantry-pump"])
def test_lines_only_for_the_committed_look_ahead(tmp_path, profile):
    scene = bp.Scene.load(SCENE)
    events = load_events(EVENTS)
    src = Scripted([(1.0, json.dumps({"add": {"circles": [[*_leg5_middle(), 15.0]]}}))])
    out = Watched()
    out.ahead = []
    st = Stream(
        scene, events, "tangent", settings=profile, out=out, err=io.StringIO(), time_scale=1, clock=src.clock
    )
    out.stream = st
    assert st.run(src) == 0
    assert st.applied == 1 and st.sim.replans >= 2
    assert max(out.ahead) <= events.lookahead + 1e-6
    assert abs(st.emitted - st.sim.s) <= 1e-6
    gcode = tmp_path / "stream.gcode"
    gcode.write_text(out.getvalue())
    st.result().save(tmp_path / "sim")
    checked = _verify(
        gcode,
        tmp_path / "sim" / "world.yaml",
        "--settings",
        profile,
        "--toolpath",
        str(tmp_path / "sim" / "toolpath.json"),
    )
    assert checked.returncode == 0, checked.stdout + checked.stderr


def test_the_line_reader_reports_long_and_undecodable_lines():
    data = b'{"remove": [1]}\n' + b"x" * 50 + b"\n" + b"\xff\xfe\n" + b"last"
    reader = LineReader(io.BytesIO(data), limit=20)
    items: list[Incoming] = []
    while not (items and items[-1].eof):
        reader.wait(0.01)
        items += reader.ready()
    assert [i.n for i in items] == [1, 2, 3, 4, 5]
    assert items[0].text == '{"remove": [1]}'
    assert "51 bytes" in items[1].error
    assert "not UTF-8" in items[2].error
    assert items[3].text == "last" and items[4].eof


def _stream(events: dict | None = None, **kw):
    out, err = io.StringIO(), io.StringIO()
    ev = None if events is None else bp.online.Events.from_dict(events)
    st = Stream(bp.Scene.load(SCENE), ev, "tangent", out=out, err=err, **kw)
    return st, out, err


def test_no_clear_first_plan_writes_only_the_status_line():
    st, out, _ = _stream({"events": [{"add": {"circles": [[700.0, 480.0, 30.0]]}}]}, time_scale=0)
    assert st.run(Scripted([])) == 1
    lines = out.getvalue().splitlines()
    assert len(lines) == 1 and lines[0].startswith("; beadpath: stopped: ")


def test_no_clear_way_on_prints_the_look_ahead_then_stops_and_lifts():
    src = Scripted([(0.5, json.dumps({"add": {"circles": [[100.0, 319.0, 30.0]]}}))])
    st, out, err = _stream(time_scale=1, clock=src.clock)
    assert st.run(src) == 1
    lines = out.getvalue().splitlines()
    assert "no clear way on" in lines[-1] and "vertex (100, 319)" in lines[-1]
    assert not any(ln.startswith("M410") for ln in lines)
    assert lines[-3:-1] == ["G0 Z15.000 F7200", "M84 ; motors off"]  # generic-marlin's end
    assert abs(st.emitted - st.sim.s) <= 1e-6  # the whole look-ahead printed, nothing more
    assert "stdin line 1: added 32: stop" in err.getvalue()


def test_hidden_stdin_obstacles_need_a_sensor():
    line = json.dumps({"add": {"circles": [[400.0, 790.0, 1.0]]}, "hidden": True})
    st, _, err = _stream(time_scale=0)
    assert st.run(Scripted([(0.0, line)])) == 2
    assert "stdin line 1.hidden" in err.getvalue() and "needs a sensor" in err.getvalue()
    st, _, err = _stream({"sensor": {"range": 100}}, time_scale=0)
    assert st.run(Scripted([(0.0, line)])) == 0
    assert st.applied == 1 and st.sim.world.obstacles[-1].hidden


def test_a_stream_needs_a_look_ahead():
    with pytest.raises(bp.InvalidInputError, match=r"events\.lookahead"):
        _stream({"lookahead": 0})


def test_as_fast_as_possible_takes_every_line_already_in_the_pipe():
    r, w = os.pipe()
    lines = [json.dumps({"add": {"circles": [[10.0 * k, 790.0, 1.0]]}}) for k in range(1, 6)]
    os.write(w, ("\n".join(lines) + "\n").encode())
    os.close(w)
    with os.fdopen(r, "rb") as fh:
        st, _, _ = _stream(time_scale=0)
        assert st.run(LineReader(fh)) == 0
    assert st.applied == 5
    assert [c.at_length for c in st.sim.changes] == [0.0] * 5


class Closing(io.StringIO):
    """An output whose reader goes away after ``n`` lines."""

    def __init__(self, n: int) -> None:
        super().__init__()
        self.n = n

    def write(self, s: str) -> int:
        if self.getvalue().count("\n") >= self.n:
            raise BrokenPipeError(32, "Broken pipe")
        return super().write(s)


def test_a_closed_output_stops_the_stream():
    out, err = Closing(30), io.StringIO()
    st = Stream(bp.Scene.load(SCENE), out=out, err=err, time_scale=0)
    assert st.run(Scripted([])) == 1
    assert st.broken and "output closed" in st.reason
    assert "output closed" in err.getvalue()


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child process is POSIX")
def test_ctrl_c_ends_the_program_with_a_status_line():
    import signal

    run = Running(str(SCENE), "--time-scale", "2")
    assert run.printing.wait(HANG)
    run.proc.send_signal(signal.SIGINT)
    code, lines, err = run.finish()
    assert code == 130, err
    assert _status(lines).startswith("; beadpath: stopped: interrupted")
    assert "Traceback" not in err


def test_the_feed_is_the_speed_the_loop_models():
    # the events' speed when given: the program's print feed follows it
    st, out, _ = _stream({"speed": 25}, time_scale=0)
    st.run(Scripted([]))
    feeds = {
        float(g.params["F"])
        for g in parse_gcode_lines(out.getvalue())
        if g.command == ("G", 1) and "F" in g.params
    }
    assert feeds == {25 * 60.0} and "events' speed 25 mm/s" in out.getvalue()
    # else the settings' print speed is both (generic-marlin: 40 mm/s)
    st, out, _ = _stream(time_scale=0)
    st.run(Scripted([]))
    feeds = {
        float(g.params["F"])
        for g in parse_gcode_lines(out.getvalue())
        if g.command == ("G", 1) and "F" in g.params
    }
    assert feeds == {40 * 60.0} and st.sim.events.speed == 40
    assert "speed 40 mm/s from the settings" in out.getvalue()


class Trickle(io.BytesIO):
    """A stream that gives at most 7 bytes a read (a line arrives in pieces)."""

    def read1(self, n: int = -1) -> bytes:
        return super().read1(min(7, n if n > 0 else 7))


def test_the_line_reader_reads_past_a_long_line_arriving_in_pieces():
    data = b"y" * 45 + b"\n" + b'{"remove": [1]}\n' + b"z" * 30
    reader = LineReader(Trickle(data), limit=20)
    items: list[Incoming] = []
    while not (items and items[-1].eof):
        reader.wait(0.01)
        items += reader.ready()
    assert "46 bytes" in items[0].error
    assert items[1].text == '{"remove": [1]}'
    assert "30 bytes" in items[2].error and items[3].eof


def test_the_command_line_copies_of_the_stream_constants_agree():
    """The CLI keeps copies (its help imports no library); they are the library's."""
    from beadpath.cli import online as cli
    from beadpath.online import STRATEGIES
    from beadpath.online.stream import FORMATS

    assert cli.FORMATS == FORMATS and cli.STRATEGIES == STRATEGIES
