"""The export's per-move work done in the core (``program_timing``, ``gcode_lines``)
checked against independent Python: the written G-code re-read by verify's parser
(positions, E, feeds) and its time re-integrated from the parsed moves; hostile move
tables named, never a panic."""

from __future__ import annotations

import math

import beadpath as bp
import numpy as np
import pytest
from beadpath import _core
from beadpath.errors import InvalidInputError
from beadpath.export import load_settings, render
from beadpath.export.program import build_program
from beadpath.export.table import move_table
from beadpath.export.timing import Motion
from beadpath.verify.gcode import parse_gcode


@pytest.fixture(scope="module")
def plan():
    scene = bp.Scene.paper("closed", "periodic", 9)
    return bp.plan(scene, "astar")


def _settings(name: str, **update):
    s = load_settings(name)
    return s.model_copy(update=update) if update else s


def _runs(moves):
    """Runs of the parsed moves: consecutive moves of one kind (printing or not) in the
    plane, each starting where the last ended; a vertical move ends a run."""
    runs: list[list] = []
    for m in moves:
        vertical = m.xy_length == 0.0
        if vertical:
            runs.append([m])
            runs.append([])
            continue
        if runs and runs[-1] and runs[-1][-1].printing == m.printing and runs[-1][-1].end == m.start:
            runs[-1].append(m)
        else:
            runs.append([m])
    return [r for r in runs if r]


def _run_time(pts: np.ndarray, v: float, a: float, delta: float) -> float:
    """Rest to rest along ``pts``: corner speeds from the junction deviation, then the
    largest speeds that can be braked to the next and reached from the last, each
    segment a trapezoid (written out from the model, not from the core's code)."""
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    keep = np.concatenate([[True], seg > 0])
    pts, seg = pts[keep], seg[seg > 0]
    n = len(seg)
    if n == 0:
        return 0.0
    lim = np.zeros(n + 1)
    for k in range(1, n):
        u = (pts[k] - pts[k - 1]) / seg[k - 1]
        w = (pts[k + 1] - pts[k]) / seg[k]
        half = math.sqrt((1 + float(np.clip(u @ w, -1, 1))) / 2)
        lim[k] = v if half >= 1 - 1e-12 else min(v, math.sqrt(a * delta * half / (1 - half)))
    for k in range(n - 1, -1, -1):
        lim[k] = min(lim[k], math.sqrt(lim[k + 1] ** 2 + 2 * a * seg[k]))
    for k in range(n):
        lim[k + 1] = min(lim[k + 1], math.sqrt(lim[k] ** 2 + 2 * a * seg[k]))
    t = 0.0
    for k in range(n):
        v0, v1, s = lim[k], lim[k + 1], seg[k]
        top = min(v, math.sqrt((2 * a * s + v0**2 + v1**2) / 2))
        ramps = (top**2 - v0**2) / (2 * a) + (top**2 - v1**2) / (2 * a)
        t += (top - v0) / a + (top - v1) / a + max(0.0, s - ramps) / top
    return t


@pytest.mark.parametrize(
    ("profile", "update"),
    [
        ("generic-marlin", {}),
        ("generic-marlin", {"motion": Motion(junction_deviation=0.5, acceleration=300.0)}),
        ("clay", {}),
        (
            "generic-marlin",
            {"gcode": load_settings("generic-marlin").gcode.model_copy(update={"e_mode": "absolute"})},
        ),
    ],
)
def test_the_written_gcode_reparses_to_the_program_and_its_time(plan, profile, update):
    s = _settings(profile, **update)
    timing: list = []
    text = render(plan, "gcode", s, timing=timing)["print.gcode"]
    parsed = parse_gcode(text, e_mode=s.gcode.e_mode)
    prog = build_program(plan, s, arcs="keep" if s.gcode.arcs == "g2g3" else "polyline")

    # every printing move's E (the lines that move in the plane), summed, is the bead
    # area x printed length / feedstock area
    def e_words(line: str) -> list[float]:
        words = line.split(";")[0].split()
        moving = any(w[0] in "XY" for w in words)
        return [float(w[1:]) for w in words if w[0] == "E"] if moving else []

    es = [e for line in text.splitlines() for e in e_words(line)]
    want = prog.bead_area * prog.print_length / prog.feed_area
    if s.gcode.e_mode == "relative":
        assert sum(es) == pytest.approx(want, rel=1e-6)
    else:
        assert parsed.extruded == pytest.approx(want, rel=1e-6)
    # the parsed path is the program's: the same printed length
    printed = sum(m.xy_length for m in parsed.moves if m.printing)
    assert printed == pytest.approx(prog.print_length, rel=1e-5)
    # the time re-integrated from the parsed program (arcs as fine chords) agrees
    motion = s.motion or Motion()
    total = 0.0
    for run in _runs(parsed.moves):
        first = run[0]
        if first.xy_length == 0.0:  # a lift: straight at the travel limits
            h = abs(first.end[2] - first.start[2])
            total += _run_time(np.array([[0.0, 0.0], [h, 0.0]]), s.travel_speed, motion.acceleration, 0.0)
            continue
        pts = [first.start[:2]]
        for m in run:
            if m.arc is None:
                pts.append(m.end[:2])
            else:
                pts += [m.arc.point(t) for t in np.linspace(0, 1, 65)[1:]]
        v = s.print_speed if first.printing else s.travel_speed
        total += _run_time(np.array(pts), v, motion.acceleration, motion.junction_deviation)
    t = timing[0]
    assert t.total_s - t.wait_s == pytest.approx(total, rel=0.02)


def test_hostile_move_tables_are_named_not_panics(plan):
    s = load_settings("generic-marlin")
    table = move_table(build_program(plan, s).moves)
    args = (40.0, 120.0, 500.0, 0.05, 0.02)
    per_move, runs, _legs = _core.program_timing(table, *args)
    assert len(per_move) == len(table) and runs[:, 3].sum() == pytest.approx(per_move.sum())
    for row, col, value, field in [
        (3, 7, math.nan, "moves[3].end.z"),
        (2, 5, math.inf, "moves[2].end.x"),
        (4, 14, 1e300, "moves[4].layer"),
        (1, 0, 0.5, "moves[1].kind"),
    ]:
        bad = table.copy()
        bad[row, col] = value
        with pytest.raises(InvalidInputError) as err:
            _core.program_timing(bad, *args)
        assert err.value.field == field and repr(value) in str(err.value)
        with pytest.raises(InvalidInputError) as err:
            _core.gcode_lines(bad, 3, 5, True, 2400.0, 7200.0, "", 1.0, 1.0, {}, {}, [])
        assert err.value.field == field
    with pytest.raises(InvalidInputError) as err:
        _core.program_timing(table[:, :5].copy(), *args)
    assert err.value.field == "moves"
    with pytest.raises(InvalidInputError) as err:
        _core.gcode_lines(
            table, 3, 5, True, 2400.0, 7200.0, "", 1.0, 1.0, {}, {}, [(len(table) + 1, 0, 0.0, "")]
        )
    assert err.value.field == "events[0]"


def test_a_nan_in_a_toolpath_is_refused_naming_it(plan, tmp_path):
    import json

    plan.save(tmp_path / "out")
    path = tmp_path / "out" / "toolpath.json"
    data = json.loads(path.read_text())
    data["legs"][0]["elements"][1]["end"][0] = float("nan")
    path.write_text(json.dumps(data))
    from beadpath.export import load_toolpath

    with pytest.raises(InvalidInputError) as err:
        render(load_toolpath(path), "gcode", load_settings("generic-marlin"))
    assert "legs[0].elements[1].end[0] = nan" in str(err.value)
