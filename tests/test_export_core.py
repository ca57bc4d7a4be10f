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


# --- a robot's headings and robtargets (``tangent_headings``, ``rapid_targets``) ---------


def _py_heading(r: list[float], end: bool) -> float | None:
    """The direction (deg) of a packed move at its end (or start), written out in Python."""
    if r[1] != 1.0:
        return None
    if r[8] == 1.0:
        ang = r[12] + (r[13] if end else 0.0)
        t = ang + (math.pi / 2 if r[13] > 0 else -math.pi / 2)
        return math.degrees(math.atan2(math.sin(t), math.cos(t)))
    dx, dy = r[5] - r[2], r[6] - r[3]
    if math.hypot(dx, dy) <= 1e-9:
        return None
    return math.degrees(math.atan2(dy, dx))


def _py_headings(rows: list[list[float]], offset: float, max_step: float):
    """The headings and turns in place, as the exporter computed them in Python."""

    def unwind(h: float, current: float) -> float:
        return h + 360.0 * round((current - h) / 360.0)

    first = next((r for r in rows if r[0] == 1.0), None)
    h0 = _py_heading(first, False) if first is not None else None
    current = (h0 or 0.0) + offset
    out, turns, prev = [], [], False
    for i, r in enumerate(rows):
        if r[0] == 1.0:
            start = _py_heading(r, False)
            if start is not None:
                want = unwind(start + offset, current)
                if not prev or abs(want - current) > max_step:
                    if abs(want - current) > 1e-9:
                        turns.append((i, want))
                    current = want
            end = _py_heading(r, True)
            if end is not None:
                current = unwind(end + offset, current)
        out.append(current)
        prev = r[0] == 1.0
    return out, turns


def _py_targets(rows, d: int, q, headings, movec: bool) -> list[list[str]]:
    """Each move's robtargets, as the RAPID writer wrote them in Python."""
    from beadpath.export.rapid import _arc_pieces, _n, _quaternion_text, turned
    from beadpath.toolpath import Arc

    def rt(p, h):
        qt = _quaternion_text(q if h is None else turned(q, h))
        xyz = ",".join(_n(v, d) for v in p)
        return f"[[{xyz}],[{qt}],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]]"

    out = []
    for i, r in enumerate(rows):
        if r[1] != 1.0 and math.isnan(r[5]):
            out.append([])
            continue
        h = headings[i] if headings else None
        if r[8] == 1.0 and movec and r[1] == 1.0:
            pieces = _arc_pieces(Arc(r[9], r[10], r[11], r[12], r[13]), (r[2], r[3], r[4]), r[7])
            out.append([t for via, end in pieces for t in (rt(via, h), rt(end, h))])
        else:
            out.append([rt((r[5], r[6], r[7]), h)])
    return out


def _robot_table(plan, seed: int) -> np.ndarray:
    """A print's packed moves with degenerate moves mixed in: zero-length lines, arcs of
    every sweep (a quarter turn exactly, a full turn, tiny, both ways), headings on the
    half turn, coordinates on a rounding tie."""
    prog = build_program(plan, _settings("abb-robot"), arcs="keep")
    t = move_table(prog.moves).copy()
    rng = np.random.default_rng(seed)
    k = len(t)
    extra = np.repeat(t[1:2], 40, axis=0)
    extra[:, 0:2] = 1.0  # printing, with a start
    for j, row in enumerate(extra):
        row[2:5] = rng.choice([0.0, 0.0005, 1.25, -3.0], 3)
        kind = j % 4
        if kind == 0:  # no length
            row[5:8], row[8] = row[2:5], 0.0
        elif kind == 1:  # straight, often exactly at 180 deg or on a tie
            row[5:8] = row[2:5] + rng.choice([-1.0, 0.0, 0.0625, 2.5], 3)
            row[8] = 0.0
        else:
            row[8] = 1.0
            row[9:11] = rng.choice([0.0, 1.5, -2.25], 2)
            row[11] = rng.choice([0.5, 10.0, 1e-6])
            row[12] = rng.choice([0.0, math.pi, -math.pi / 2, 1.0])
            row[13] = rng.choice([math.pi / 2, -math.pi / 2, 2 * math.pi, -1e-9, 3.0, -5.0])
            a = row[12] + row[13]
            row[5:7] = (row[9] + row[11] * math.cos(a), row[10] + row[11] * math.sin(a))
    return np.concatenate([t[: k // 2], extra, t[k // 2 :]])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_headings_and_robtargets_in_the_core_are_pythons(plan, seed):
    table = _robot_table(plan, seed)
    rows = table.tolist()
    for offset, max_step in ((0.0, 5.0), (-90.0, 0.0), (33.3, 400.0)):
        assert _core.tangent_headings(table, offset, max_step) == _py_headings(rows, offset, max_step)
    headings, _ = _py_headings(rows, 12.5, 5.0)
    q = (0.0, 0.0, 1.0, 0.0)
    for d, hs, movec in ((1, headings, True), (3, [], True), (0, headings, False), (6, [], False)):
        text, counts = _core.rapid_targets(table, d, q, hs, movec)
        want = _py_targets(rows, d, q, hs, movec)
        assert counts == [len(t) for t in want]
        assert text.split("\n") == [t for ts in want for t in ts]


def test_robot_numbers_refuse_bad_input(plan):
    table = move_table(build_program(plan, _settings("abb-robot"), arcs="keep").moves)
    with pytest.raises(InvalidInputError, match="headings"):
        _core.rapid_targets(table, 1, (1.0, 0.0, 0.0, 0.0), [0.0], True)
    with pytest.raises(InvalidInputError, match="decimals"):
        _core.rapid_targets(table, 99, (1.0, 0.0, 0.0, 0.0), [], True)
    with pytest.raises(InvalidInputError, match="moves"):
        _core.tangent_headings(np.zeros((2, 3)), 0.0, 5.0)


def _py_krl(rows, d: int, a: float, b: float, c: float, headings, circ: bool) -> list[list[str]]:
    """Each move's KRL motion lines, formatted here independently of the writer."""

    def pos(p) -> str:
        return ",".join(f"{k} {v:.{d}f}" for k, v in zip("XYZ", p, strict=True))

    out = []
    for i, r in enumerate(rows):
        if r[1] != 1.0:
            out.append([])
            continue
        ang = f"{a:g}" if not headings else f"{(a + headings[i] + 180) % 360 - 180:.3f}"
        tail = f",A {ang},B {b:g},C {c:g}}} C_DIS"
        if r[8] == 1.0 and circ:
            cx, cy, rad, start, sweep = r[9:14]
            n = max(1, math.ceil(abs(sweep) / (math.pi / 2) - 1e-12))
            pts = [
                (cx + rad * math.cos(start + t * sweep), cy + rad * math.sin(start + t * sweep), r[7])
                for t in (j / (2 * n) for j in range(1, 2 * n + 1))
            ]
            out.append([f"CIRC {{{pos(pts[2 * k])}}}, {{{pos(pts[2 * k + 1])}{tail}" for k in range(n)])
        else:
            out.append([f"LIN {{{pos(r[5:8])}{tail}"])
    return out


def test_krl_lines_in_the_core_are_pythons():
    # hand-made rows: rounding ties (0.125, 2.5, -0.0625), negative zero and values that
    # round to it, huge and tiny values, arcs of a quarter turn exactly, more than a turn,
    # tiny, both ways, and a lift without a start
    nan = math.nan
    rows = [
        [0, 0, nan, nan, nan, 5.0, 6.0, 7.0] + [0.0] * 11,
        [1, 1, 0, 0, 0, 0.125, 2.5, -0.0625] + [0.0] * 11,
        [1, 1, 0, 0, 0, -0.0, -0.0004, 1e-300] + [0.0] * 11,
        [0, 1, 0, 0, 0, 987654321.0, -123456789.5, 0.0005] + [0.0] * 11,
        [1, 1, 1, 0, 3, 0, 1, 3.0, 1, 0.0, 0.0, 1.0, 0.0, math.pi / 2] + [0.0] * 5,
        [1, 1, 1, 0, 3, 1, 0, 3.0, 1, 0.0, 0.0, 1.0, 0.0, -2.5 * math.pi] + [0.0] * 5,
        [1, 1, 1, 0, 3, 1, 0, 3.0, 1, 0.0, 0.0, 1e-6, 0.0, 1e-9] + [0.0] * 5,
        [1, 1, 2.5, -1.5, 0, 2.5, -1.5, 0.0] + [0.0] * 11,
    ]
    table = np.array(rows, dtype=np.float64)
    rows = table.tolist()
    headings = [0.0, 180.0, -180.0, 540.0, 179.9995, -0.0, 1e6 + 0.0625, -359.9999]
    for d, a, hs, circ in ((3, 0.0, [], True), (1, -90.5, headings, True), (6, 12.0, headings, False)):
        text, counts = _core.krl_motions(table, d, a, f"{a:g}", "B 90,C 0", hs, circ)
        want = _py_krl(rows, d, a, 90.0, 0.0, hs, circ)
        assert counts == [len(t) for t in want]
        assert text.split("\n") == [t for ts in want for t in ts]
    assert "A 180.000" in _core.krl_motions(table, 3, 0.0, "0", "B 90,C 0", headings, False)[0]
