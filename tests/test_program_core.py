"""The program built in the core (``program_build.rs``, ``program_process.rs``): a print's
G-code read back by verify's own parser and checked against what the print itself says
(printed length, E, lifts, where the pump goes on and off), computed here from the
print's legs and the parsed motion; and the binding refusing hostile tables."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
from beadpath import _core
from beadpath.errors import InvalidInputError
from beadpath.export import render, settings_from_dict
from beadpath.export.program import build_program
from beadpath.export.table import MoveRows, move_table
from beadpath.verify import parse_gcode
from test_print_export import LIFT, make_print

ON, OFF = "M42 P0 S1", "M42 P0 S0"


def _settings(**process):
    return settings_from_dict(
        {"base": "concrete-pump", "process": process} if process else {"base": "concrete-pump"}
    )


def _printed_by_plan(res) -> float:
    """The print's printed length from its legs: every stroke pass's legs, in 2D."""
    total = 0.0
    for layer in res.layers:
        for p in layer.passes:
            if p.kind == "stroke":
                total += sum(el.length for _, leg, _ in res.pass_legs(p) for el in leg.geometry())
    return total


def _vlen(m) -> float:
    """A parsed move's length in space."""
    if m.arc is not None:
        return math.hypot(m.arc.r * abs(m.arc.sweep), m.end[2] - m.start[2])
    return math.dist(m.start, m.end)


def _pump_points(text: str, moves) -> list[tuple[str, int]]:
    """Each pump command of the text: on/off and how many parsed moves come before it."""
    lines = [m.line for m in moves]
    out = []
    for ln, raw in enumerate(text.splitlines(), start=1):
        cmd = raw.split(";")[0].strip()
        if cmd in (ON, OFF) and "the bead" in raw:  # not the end template's
            out.append(("on" if cmd == ON else "off", sum(1 for x in lines if x < ln)))
    return out


@pytest.mark.parametrize("arcs", ["g2g3", "polyline"])
def test_the_core_program_reads_back_as_the_print_says(arcs):
    res = make_print()
    s = settings_from_dict({"base": "concrete-pump", "gcode": {"arcs": arcs}})
    text = render(res, "gcode", s)["print.gcode"]
    parsed = parse_gcode(text, "p", e_mode="relative")
    moves = [m for m in parsed.moves if m.start is not None]
    printing = [m for m in moves if m.printing]
    printed = sum(
        m.arc.r * abs(m.arc.sweep) if m.arc else math.dist(m.start[:2], m.end[:2]) for m in printing
    )
    # polylines circumscribe the arcs: a little longer, within the tolerance's share
    assert printed == pytest.approx(_printed_by_plan(res), rel=1e-6 if arcs == "g2g3" else 1e-3)
    # E: bead area x printed length (volumetric), plus the prime
    area = s.area_of(20.0, 10.0)
    prime = area * s.print_speed * s.process.purge.prime
    assert parsed.extruded == pytest.approx(area * printed + prime, rel=1e-6)
    # lifts: a lifted travel ends coming down by the plan's lift height at one XY
    lifts = [
        m for m in moves if not m.printing and m.start[:2] == m.end[:2] and m.start[2] - m.end[2] == LIFT
    ]
    want = sum(1 for x in res.layers for p in x.passes if p.kind == "travel" and p.travel.lift)
    assert len(lifts) == want == 3
    # the pump: on `lead` mm of path before every bead, off `lag` mm before its end
    lead, lag = s.process.pump.lead, s.process.pump.lag
    pumps = _pump_points(text, moves)
    beads = []
    for i, m in enumerate(moves):
        if m.printing and (i == 0 or not moves[i - 1].printing):
            beads.append([i, i])
        elif m.printing:
            beads[-1][1] = i
    ons = [k for kind, k in pumps if kind == "on"]
    offs = [k for kind, k in pumps if kind == "off"]
    assert len(ons) == len(offs) == len(beads)
    for (first, last), on, off in zip(beads, ons, offs, strict=True):
        ahead = sum(_vlen(m) for m in moves[on:first])
        assert all(not m.printing for m in moves[on:first])
        travel = 0.0
        j = first - 1
        while j >= 0 and not moves[j].printing:
            travel += _vlen(moves[j])
            j -= 1
        assert ahead == pytest.approx(min(lead, travel), abs=2e-3)  # 3 decimals written
        before_end = sum(_vlen(m) for m in moves[off : last + 1])
        assert before_end == pytest.approx(lag, abs=2e-3)


def test_moves_are_objects_on_demand_and_round_trip():
    res = make_print()
    prog = build_program(res, _settings())
    assert isinstance(prog.moves, MoveRows)
    objs = list(prog.moves)
    assert len(objs) == len(prog.moves) and objs[5] == prog.moves[5] and prog.moves[2:4] == objs[2:4]
    assert np.array_equal(move_table(objs), prog.moves.table, equal_nan=True)
    assert objs[0].start is None and math.isnan(objs[0].end[0])


def test_python_lengths_are_the_cores():
    # the core's lengths are math.hypot's bit for bit (the table's last column)
    rng = random.Random(5)
    pts = [(rng.uniform(-5e3, 5e3), rng.uniform(-5e3, 5e3)) for _ in range(300)]
    steps = [(1, 1, *p, 1.0, 0, 0, 0, 0, 0) for p in pts]
    table, _, gap = _core.build_print_moves(np.array(steps, dtype=np.float64), np.zeros((0, 10)), 0.05, False)
    assert gap is None
    for r in table[1:].tolist():
        assert r[18] == math.hypot(r[5] - r[2], r[6] - r[3])


def _step(*values):
    row = np.zeros((1, 10))
    row[0, : len(values)] = values
    return row


@pytest.mark.parametrize(
    ("steps", "elements", "field"),
    [
        (_step(1, 0, math.nan, 0, 0), np.zeros((0, 10)), "steps[0][2]"),
        (_step(1, 0, 0, 0, math.inf), np.zeros((0, 10)), "steps[0][4]"),
        (_step(12), np.zeros((0, 10)), "steps[0][0]"),
        (_step(9, 5), np.zeros((0, 10)), "steps[0][1]"),
        (_step(6, 0, 5, 0, 0), np.zeros((2, 10)), "steps[0][2]"),
        (_step(6, 0, 1e300, 0, 0), np.zeros((2, 10)), "steps[0][2]"),
        (_step(1, 0, 0, 0, 0, 1e300), np.zeros((0, 10)), "steps[0][5]"),
        (_step(4), np.full((1, 10), math.nan), "elements[0][0]"),
        (_step(4), np.array([[0, 1, 2, math.inf, 0, 0, 0, 0, 0, 0.0]]), "elements[0][3]"),
        (np.zeros((1, 3)), np.zeros((0, 10)), "steps"),
    ],
)
def test_hostile_steps_are_refused_naming_the_value(steps, elements, field):
    with pytest.raises(InvalidInputError) as err:
        _core.build_print_moves(steps, elements, 0.05, False)
    assert err.value.field == field


def test_hostile_arcs_tolerances_and_pump_values_are_refused():
    arc = np.array([[1, 10, 0, -10, 0, 0, 0, 10, 0, 1e9]])
    steps = np.vstack([_step(1, 0, 10, 0, 1), _step(6, 0, 1, 0, 1, 0, -1, -1, -1, 0)])
    with pytest.raises(InvalidInputError, match="chords"):
        _core.build_print_moves(steps, arc, 1e-9, False)
    with pytest.raises(InvalidInputError) as err:
        _core.build_print_moves(steps, arc, math.nan, False)
    assert err.value.field == "tolerance"
    table = np.zeros((1, 19))
    with pytest.raises(InvalidInputError) as err:
        _core.pump_split(table, -1.0, 0.0)
    assert err.value.field == "lead"
    table[0, 7] = math.inf
    with pytest.raises(InvalidInputError) as err:
        _core.pump_split(table, 1.0, 0.0)
    assert err.value.field == "moves[0].end.z"


def test_a_gap_is_named_by_the_pass():
    res = make_print()
    # layer 1 starts its wall where the nozzle is not (the travel to it left out)
    res.layers[1].passes.pop(0)
    with pytest.raises(
        InvalidInputError, match=r"layers\[1\]\.passes\[0\] = stroke 0 .* no travel joins them"
    ):
        build_program(res, _settings())
