"""Motion timing (issue 18, parts 1 and 2): the core's profile against an independent
time-stepping integration of the same limits, and the program timing of exports."""

from __future__ import annotations

import math
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
from beadpath import _core
from beadpath.errors import InvalidInputError
from beadpath.export import load_settings
from beadpath.export.program import build_program
from beadpath.export.timing import Motion, program_timing


def _junction_limits(pts: np.ndarray, v: float, a: float, delta: float) -> np.ndarray:
    """The model's corner speeds, written out again (0 at the ends)."""
    out = np.zeros(len(pts))
    for k in range(1, len(pts) - 1):
        u = pts[k] - pts[k - 1]
        w = pts[k + 1] - pts[k]
        u, w = u / np.linalg.norm(u), w / np.linalg.norm(w)
        cos = float(np.clip(u @ w, -1, 1))
        sh = math.sqrt((1 + cos) / 2)
        out[k] = v if sh >= 1 - 1e-12 else min(v, math.sqrt(a * delta * sh / (1 - sh)))
    return out


def _integrate(pts: np.ndarray, v: float, a: float, delta: float, dt: float = 2e-5) -> float:
    """Time along ``pts`` by stepping: at each instant the machine goes as fast as it may
    (the path speed, and the braking curve of every corner and the end ahead) and
    accelerates at most ``a``."""
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    at = np.concatenate([[0.0], np.cumsum(seg)])
    lim = _junction_limits(pts, v, a, delta)
    total = at[-1]
    s, speed, t = 0.0, 0.0, 0.0
    while s < total - 1e-9:
        ahead = at > s + 1e-12
        allowed = min(v, float(np.min(np.sqrt(lim[ahead] ** 2 + 2 * a * (at[ahead] - s)))))
        new = min(speed + a * dt, allowed)
        step = 0.5 * (speed + new) * dt
        if step <= 0:
            new = min(a * dt, v)
            step = 0.5 * new * dt
        s += step
        speed = new
        t += dt
    return t


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_the_profile_matches_an_independent_integration(seed):
    rng = np.random.default_rng(seed)
    pts = np.cumsum(rng.uniform(-60, 60, (12, 2)), axis=0)
    v, a, delta = 50.0, 400.0, 0.5
    _, t = _core.motion_profile(pts, v, a, delta)
    ref = _integrate(pts, v, a, delta)
    assert t == pytest.approx(ref, rel=0.02)
    assert t >= np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)) / v


def test_a_wall_at_constant_speed_is_length_over_speed_plus_the_ramps():
    moves, t = _core.motion_profile([(0, 0), (1000, 0)], 50.0, 500.0, 0.05)
    assert t == pytest.approx(1000 / 50 + 50 / 500)
    assert moves[0].tolist() == pytest.approx([1000.0, 0.0, 50.0, 0.0, t])


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"v_max": 0}, "v_max"),
        ({"a_max": float("nan")}, "a_max"),
        ({"junction_deviation": -1}, "junction_deviation"),
        ({"radius": [1.0, 2.0]}, "radius"),
        ({"radius": [0.0]}, "radius[0]"),
        ({"v_axis": (0.0, 1.0)}, "v_axis.x"),
    ],
)
def test_bad_limits_are_named(kw, field):
    args = {"v_max": 50.0, "a_max": 100.0, "junction_deviation": 0.05, **kw}
    with pytest.raises(InvalidInputError) as err:
        _core.motion_profile([(0, 0), (10, 0)], **args)
    assert err.value.field == field
    with pytest.raises(InvalidInputError) as err:
        _core.motion_profile([(0, 0), (float("inf"), 0)], 1, 1, 1)
    assert err.value.field == "points[1]"


def test_a_program_is_timed_per_layer_and_leg_and_its_bead_widens_at_corners():
    scene = bp.Scene.paper("closed", "periodic", 9)
    res = bp.plan(scene, "astar")  # corners: the bead widens where the machine slows
    settings = load_settings(None)
    prog = build_program(res, settings, arcs="keep")
    t = program_timing(prog)
    print_length = prog.print_length
    assert t.print_s > print_length / settings.print_speed
    assert t.total_s == pytest.approx(t.print_s + t.travel_s)
    assert sum(t.per_layer.values()) == pytest.approx(t.total_s)
    assert sum(t.per_leg.values()) == pytest.approx(t.print_s)
    assert set(t.per_leg) == {leg.index for leg in res.legs}
    assert t.bead_width_min == prog.bead_width < t.bead_width_max
    assert 0 < t.slow_share < 1
    # gentler corners (a larger junction deviation) print faster and with a narrower bead
    fast = settings.model_copy(update={"motion": Motion(junction_deviation=2.0)})
    t2 = program_timing(build_program(res, fast, arcs="keep"))
    assert t2.print_s < t.print_s and t2.bead_width_max < t.bead_width_max
    assert "time estimate" in t.summary()


def test_export_prints_the_time_estimate_and_lists_the_profiles(tmp_path):
    from beadpath.cli.main import app
    from typer.testing import CliRunner

    scene = bp.Scene.load(Path(__file__).resolve().parent.parent / "examples/site-columns-and-walls.yaml")
    res = bp.plan(scene, "tangent")
    res.save(tmp_path / "out")
    runner = CliRunner()
    got = runner.invoke(
        app,
        [
            "export",
            str(tmp_path / "out/toolpath.json"),
            "--format",
            "gcode",
            "--settings",
            "concrete-pump",
            "-o",
            str(tmp_path / "wall.gcode"),
        ],
    )
    assert got.exit_code == 0, got.output
    assert "time estimate" in got.output and "bead width at constant flow" in got.output
    listed = runner.invoke(app, ["export", "--list-settings"])
    assert listed.exit_code == 0
    assert {"concrete-pump", "gantry-pump", "generic-marlin"} <= {
        ln.split()[0] for ln in listed.output.splitlines()
    }
