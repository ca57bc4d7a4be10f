"""The core's exact clearance queries against the brute-force numpy oracle (hypothesis)."""

from __future__ import annotations

import math

import beadpath as bp
import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from oracle import (
    arc_point_distance,
    element_problems,
    point_segment_distance,
    segment_circle_distances,
    segment_polygon_distance,
)

coord = st.floats(0, 100, allow_nan=False)
circle = st.tuples(coord, coord, st.floats(0, 15))
circles_st = st.lists(circle, min_size=1, max_size=6)
clearance_st = st.floats(0.5, 10)


@settings(max_examples=400, deadline=None)
@given(circles=circles_st, c=clearance_st, a=st.tuples(coord, coord), b=st.tuples(coord, coord))
def test_segment_clear_matches_oracle(circles, c, a, b):
    arr = np.array(circles, dtype=float)
    env = bp.Environment(100.0, 100.0, c, arr, [])
    margin = segment_circle_distances(np.array(a), np.array(b), arr).min() - c
    assume(abs(margin) > 1e-6)
    assert env.segment_clear(*a, *b) == (margin > 0)
    expected = max(0.0, float(segment_circle_distances(np.array(a), np.array(b), arr).min()))
    assert math.isclose(env.segment_distance(*a, *b), expected, rel_tol=1e-9, abs_tol=1e-9)


@settings(max_examples=300, deadline=None)
@given(circles=circles_st, c=clearance_st, p=st.tuples(coord, coord))
def test_point_clear_matches_oracle(circles, c, p):
    arr = np.array(circles, dtype=float)
    env = bp.Environment(100.0, 100.0, c, arr, [])
    d = np.hypot(arr[:, 0] - p[0], arr[:, 1] - p[1]) - arr[:, 2]
    assume(abs(d.min() - c) > 1e-6)
    assert env.point_clear(*p) == (d.min() > c)


@settings(max_examples=300, deadline=None)
@given(
    circles=circles_st,
    c=clearance_st,
    centre=st.tuples(st.floats(30, 70), st.floats(30, 70)),
    r=st.floats(1, 25),
    start=st.floats(-math.pi, math.pi),
    sweep=st.floats(-2 * math.pi, 2 * math.pi).filter(lambda s: abs(s) > 1e-3),
)
def test_arc_clear_matches_oracle(circles, c, centre, r, start, sweep):
    arr = np.array(circles, dtype=float)
    env = bp.Environment(100.0, 100.0, c, arr, [])
    margin = (arc_point_distance(centre, r, start, sweep, arr[:, :2]) - arr[:, 2]).min() - c
    assume(abs(margin) > 1e-6)
    # The arcs stay within [5, 95]^2, so only the obstacles decide.
    assert env.arc_clear(centre[0], centre[1], r, start, sweep) == (margin > 0)
    elem = {
        "type": "arc",
        "center": list(centre),
        "radius": r,
        "start_angle": math.degrees(start),
        "end_angle": math.degrees(start + sweep),
        "ccw": sweep >= 0,
    }
    assert (not element_problems(elem, arr, [], c, 100.0, 100.0)) == (margin > 1e-6)


square = np.array([[40.0, 40.0], [60.0, 40.0], [60.0, 60.0], [40.0, 60.0]])


@settings(max_examples=300, deadline=None)
@given(c=clearance_st, a=st.tuples(coord, coord), b=st.tuples(coord, coord))
def test_segment_vs_polygon_matches_oracle(c, a, b):
    env = bp.Environment(100.0, 100.0, c, np.zeros((0, 3)), [square])
    d = segment_polygon_distance(np.array(a), np.array(b), square)
    assume(abs(d - c) > 1e-6)
    assert env.segment_clear(*a, *b) == (d > c)


def test_outside_workspace_is_not_clear():
    env = bp.Environment(100.0, 100.0, 1.0, np.zeros((0, 3)), [])
    assert env.point_clear(50.0, 50.0)
    assert not env.point_clear(-1.0, 50.0)
    assert not env.segment_clear(50.0, 50.0, 150.0, 50.0)


def test_oracle_itself_detects_a_collision():
    line = {"type": "line", "start": [0.0, 50.0], "end": [100.0, 50.0]}
    assert element_problems(line, np.array([[50.0, 55.0, 0.0]]), [], 10.0, 100.0, 100.0)
    assert not element_problems(line, np.array([[50.0, 65.0, 0.0]]), [], 10.0, 100.0, 100.0)
    assert element_problems(line, np.zeros((0, 3)), [square], 10.0 + 1e-3, 100.0, 100.0)
    assert point_segment_distance([0, 0], [10, 0], np.array([[5.0, 3.0]]))[0] == 3.0
