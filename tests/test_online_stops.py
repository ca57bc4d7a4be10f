"""Stops of an online print (issue 17's leftovers): the study's false-negative stops,
made deterministic, now print on (and a truly overlapping way still stops), and a
stopped print's printed part (``printed.json``) is exported by the CLI, read back by an
independent G-code parser (gcodeparser) and verified clean against the site.

Checked by ``tests/online_check.py`` (numpy and shapely) and the bead rule of
``tests/print_check``."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
from beadpath import _core
from beadpath.cli import app
from beadpath.online import simulate
from beadpath.online.scenarios import online_events
from beadpath.study.spec import scene_spec_from_dict
from beadpath.toolpath import element_from_row
from gcodeparser import parse_gcode_lines
from online_check import clearance_problems, end_problems
from print_check import LegPath, _self_problem, plan_overlaps, polyline
from typer.testing import CliRunner

ROOT = Path(__file__).resolve().parents[1]
HEXAGON = ROOT / "examples" / "online-hexagon.yaml"
runner = CliRunner()

#: The online study's scenario axes (``python/beadpath/study/online.yaml``'s centre).
CENTRE = {"fov": 360.0, "hidden": 0.5, "late": 0, "lookahead": 20.0, "margin": 0.0, "noise": 0.0,
          "range": 150.0, "speed": 50.0}  # fmt: skip


def _trial(seed: int, planner: str, strategy: str, **axes: float):
    """An online study trial (closed hexagon, 64 random obstacles, scene seed = seed)."""
    scene = scene_spec_from_dict(
        {"arrangement": "random", "count": 64, "preset": "paper", "seed": seed, "structure": "closed"}
    ).build()
    known, events = online_events(scene, seed=seed, **{**CENTRE, **axes})
    return simulate(known, events, planner, strategy=strategy, seed=seed, offline=False)


def _checked(r) -> None:
    assert clearance_problems(r) == []
    assert end_problems(r) == []
    assert plan_overlaps(r.executed, zone="path") == []


def test_a_leg_printed_in_parts_may_turn_back_past_its_own_bead():
    """The study's "the bead of printed 2 comes within 13.0 mm of itself" (seed 20,
    noise and margin 5, ``always``): re-planned mid-leg, the leg went east around an
    obstacle and must come back west to its vertex below its own printed part. The joint
    zone cut from that part where the path goes on was the largest one (200 mm), so the
    planner ran straight back along it; the zone now shrinks to the corner's and the
    print completes, keeping every rule."""
    r = _trial(20, "tangent", "always", noise=5.0, margin=5.0)
    assert r.outcome == "completed", r.reason
    assert r.replans >= 10  # the leg was re-planned mid-leg many times
    _checked(r)


def test_a_sub_micrometre_bead_piece_is_no_internal_error():
    """The study's "internal check: polygon is not simple" (seed 5, hidden 1, late 8,
    range 75, tangent, ``always``): a printed piece 8e-7 mm long, 700 mm from the origin,
    with the clearance equal to the bead width, made a rectangle whose area rounds to 0.
    It is a disc now; whatever the outcome, no internal error and every rule kept."""
    r = _trial(5, "tangent", "always", hidden=1.0, late=8, range=75.0)
    assert "internal check" not in r.reason
    _checked(r)


def _rows(pts):
    return np.array([[0.0, *a, *b, 0.0] for a, b in itertools.pairwise(pts)], dtype=np.float64)


def _replan_from(prefix, goal, planner="tangent", circles=()):
    """Plan on from the end of a leg's printed part ``prefix`` (a polyline from the leg's
    start vertex) to ``goal``, around the part (the leg continues)."""
    site = _core.Site(800, 800, 20.0, list(circles), [], repair=True)
    printed = [(_rows(prefix), prefix[0], prefix[-1])]
    args = (planner, {}, 20.0, 0, None, None, None, "none", None, True)
    return site.plan([prefix[-1], goal], False, *args, True, printed=printed, continues=True)


def _whole(prefix, raw) -> np.ndarray:
    """The whole leg as one polyline: the printed part, then the new path."""
    path = polyline([element_from_row(row) for row in raw[8][0][5]])
    return np.concatenate([np.asarray(prefix, dtype=np.float64), path[1:]])


def test_a_continued_leg_keeps_the_rule_with_its_printed_part():
    """From the study's case, alone on an empty site: the part printed heads east-south-
    east, the goal lies west, so the leg must turn back along its own bead. Before: every
    cut of the part gave a path hugging the cut end's clearance circle, which comes back
    within the bead width of the part just inside the cut (tangent, astar and dijkstra
    failed). Now each planner finds a way (a stub square to the part, then around the whole
    part), and it keeps the within-leg rule (independent: print_check's sampled
    self-overlap test on the whole leg, printed part and new path)."""
    prefix = [(180.0, 619.0), (128.5, 377.2), (209.8, 329.7), (227.0, 319.55)]
    for planner in ("tangent", "astar", "dijkstra", "rrt_connect"):
        raw = _replan_from(prefix, (100.0, 319.0), planner)
        assert raw[0] == "exact", (planner, raw[8][0][3])
        whole = _whole(prefix, raw)
        assert np.allclose(whole[-1], (100.0, 319.0))
        leg = LegPath(0, 0, 0, whole, prefix[0], (100.0, 319.0), 20.0)
        assert _self_problem(leg) is None, planner


def test_a_turn_back_on_either_side_keeps_the_rule():
    """The same turn back in four mirror images (the stub goes to the side the goal is
    easier from), with a column beside the part: the leg completes and keeps the rule."""
    base = [(180.0, 619.0), (128.5, 377.2), (209.8, 329.7), (227.0, 319.55)]
    for sx, sy in ((1, 1), (-1, 1), (1, -1), (-1, -1)):

        def f(q, sx=sx, sy=sy):
            return (400.0 + sx * (q[0] - 400.0), 400.0 + sy * (q[1] - 400.0))

        prefix = [f(q) for q in base]
        goal = f((100.0, 319.0))
        raw = _replan_from(prefix, goal, "tangent", circles=[(*f((300.0, 250.0)), 5.0)])
        assert raw[0] == "exact", ((sx, sy), raw[8][0][3])
        leg = LegPath(0, 0, 0, _whole(prefix, raw), prefix[0], goal, 20.0)
        assert _self_problem(leg) is None, (sx, sy)


def test_a_way_that_overlaps_the_printed_part_still_stops():
    """The nozzle is inside a pocket the printed part wraps around, its mouth (35 mm)
    narrower than two bead widths, and the goal outside: every way out comes within the
    bead width of the part, so the re-plan fails with the bead rule's reason (no
    internal error, no path)."""
    # a square from (300, 500) round to 35 mm short of it, then down into the square
    prefix = [(300.0, 500.0), (300.0, 300.0), (500.0, 300.0), (500.0, 500.0), (335.0, 500.0), (335.0, 400.0)]
    for planner in ("tangent", "rrt_connect"):
        raw = _replan_from(prefix, (400.0, 700.0), planner)
        assert raw[0] != "exact"
        reason = str(raw[8][0][3])
        assert "internal check" not in reason
        assert "bead" in reason, reason


# ---------------------------------------------------------------- the printed part


def _gcode_moves(text: str) -> list[tuple[tuple, tuple, float]]:
    """Printing moves per gcodeparser: (start xy, end xy, E delta), E absolute or not."""
    pos = {"X": math.nan, "Y": math.nan}
    e_abs, e_last, out = False, 0.0, []
    for g in parse_gcode_lines(text):
        letter, num = g.command
        if (letter, num) == ("M", 82):
            e_abs = True
        elif (letter, num) == ("M", 83):
            e_abs = False
        elif (letter, num) == ("G", 92):
            e_last = float(g.params.get("E", 0.0))
        elif letter == "G" and num in (0, 1, 2, 3):
            start = (pos["X"], pos["Y"])
            for ax in "XY":
                if ax in g.params:
                    pos[ax] = float(g.params[ax])
            de = 0.0
            if "E" in g.params:
                e = float(g.params["E"])
                de, e_last = (e - e_last, e) if e_abs else (e, e_last)
            out.append((start, (pos["X"], pos["Y"]), de))
    return out


def _export_and_verify(out: Path, tmp: Path, scene_file: str) -> str:
    gcode = tmp / "printed.gcode"
    res = runner.invoke(app, ["export", str(out / "printed.json"), "--format", "gcode", "-o", str(gcode)])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["verify", str(gcode), "--scene", str(out / scene_file)])
    assert res.exit_code == 0, res.output
    assert "clean" in res.output
    return gcode.read_text(encoding="utf-8")


def _first_layer(text: str) -> list[tuple[tuple, tuple, float]]:
    layer = text.split(";LAYER:1")[0]
    return [m for m in _gcode_moves(layer) if m[2] > 0]


def test_a_stop_at_once_exports_what_was_printed(tmp_path):
    """A bucket put down over the path just ahead: the machine stops at 300 mm. The
    bucket lies on the bead just printed, so the program of what was printed verifies
    against the site as it was while printing (printed-world.yaml); the header says the
    print stopped; the first layer's extruding moves, read by gcodeparser, run from the
    first vertex to where the machine stopped, 300 mm."""
    events = {"lookahead": 20, "events": [{"at_length": 300, "add": {"circles": [[450, 700, 120]]}}]}
    (tmp_path / "ev.json").write_text(json.dumps(events))
    res = runner.invoke(app, ["simulate", str(HEXAGON), "--events", str(tmp_path / "ev.json"),
                              "--out", str(tmp_path / "s"), "--no-animation", "--no-offline"])  # fmt: skip
    assert res.exit_code == 1, res.output
    out = tmp_path / "s"
    data = json.loads((out / "printed.json").read_text())
    assert data["status"] == "exact" and all(leg["status"] == "exact" for leg in data["legs"])
    assert "STOPPED after 300.0 mm" in data["scene"]["name"]
    # toolpath.json (the whole structure, legs not printed failed) is still refused
    whole = ["export", str(out / "toolpath.json"), "--format", "gcode", "-o", str(tmp_path / "x.g")]
    res = runner.invoke(app, whole)
    assert res.exit_code == 2
    text = _export_and_verify(out, tmp_path, "printed-world.yaml")
    assert "; scene " in text and "STOPPED after 300.0 mm at (487.9, 692.1)" in text.splitlines()[1]
    moves = _first_layer(text)
    assert moves[0][0] == pytest.approx((700.0, 480.0))
    assert moves[-1][1] == pytest.approx((487.868, 692.132), abs=1e-3)
    assert sum(math.dist(a, b) for a, b, _ in moves) == pytest.approx(300.0, abs=1e-3)


def test_a_stop_after_the_look_ahead_verifies_against_the_world(tmp_path):
    """An obstacle on a vertex ahead: the machine prints the look-ahead and stops
    (170 mm). Nothing came at the stop, so the program of the printed part verifies
    against world.yaml, every obstacle there ever was; a completed print writes no
    printed.json."""
    scene = {"workspace": {"width": 800, "height": 400}, "bead_width": 20, "clearance": 20,
             "structure": {"kind": "open", "vertices": [[100, 200], [400, 200], [700, 200]]}}  # fmt: skip
    (tmp_path / "walls.json").write_text(json.dumps(scene))
    ev = {"lookahead": 20, "events": [{"at_length": 150, "add": {"circles": [[400, 210, 10]]}}]}
    (tmp_path / "ev.json").write_text(json.dumps(ev))
    res = runner.invoke(app, ["simulate", str(tmp_path / "walls.json"), "--events", str(tmp_path / "ev.json"),
                              "--out", str(tmp_path / "s"), "--no-animation", "--no-offline"])  # fmt: skip
    assert res.exit_code == 1, res.output
    text = _export_and_verify(tmp_path / "s", tmp_path, "world.yaml")
    moves = _first_layer(text)
    assert moves[0][0] == pytest.approx((100.0, 200.0))
    assert moves[-1][1] == pytest.approx((270.0, 200.0), abs=1e-6)
    # the same scene without the event completes: no printed part
    r = simulate(bp.Scene.from_dict(scene), None, "tangent", offline=False)
    assert r.outcome == "completed" and r.printed_part() is None
    r.save(tmp_path / "done")
    assert not (tmp_path / "done" / "printed.json").exists()


def test_a_print_of_several_structures_is_refused_clearly(tmp_path):
    """Online prints take one structure in one layer (yet): a print scene (structures,
    layers) is refused by `simulate` with exit 2 naming the scene, no traceback."""
    res = runner.invoke(app, ["simulate", str(ROOT / "examples" / "floor-plan.yaml"),
                              "--events", str(ROOT / "examples" / "online-events.yaml"),
                              "--out", str(tmp_path / "f"), "--no-animation"])  # fmt: skip
    assert res.exit_code == 2
    assert "invalid scene = a print" in res.output and "one structure" in res.output
    assert "Traceback" not in res.output


@pytest.mark.parametrize(
    ("seed", "axes"),
    [(15, {"late": 2, "range": 300.0}), (17, {"hidden": 1.0, "late": 8, "range": 75.0})],
)
def test_a_re_plan_just_before_a_vertex_goes_straight_to_it(seed, axes):
    """The study's astar stops "the bead of leg 1 comes within 0.0 mm of leg 0's": the
    look-ahead ended 5 to 15 mm before a vertex, and the rest of that leg went to the
    lattice node nearest the vertex, past it, and back (a spike); the next leg left the
    vertex through that node, so the two centre lines met there. Start and goal that
    share connector candidates are now joined by their own clear segment."""
    r = _trial(seed, "astar", "always", **axes)
    assert r.outcome == "completed", r.reason
    _checked(r)


def _short_first_leg(planner: str):
    """An open wall whose first leg is 14.9 mm long and ends 2.2 mm short of the
    12 mm lattice node nearest its end vertex, on an empty site."""
    scene = bp.Scene(
        workspace=bp.Workspace(width=800.0, height=800.0),
        bead_width=20.0,
        clearance=20.0,
        structure=bp.Structure(kind="open", vertices=[[94.05, 332.685], [100.0, 319.0], [319.0, 100.0]]),
        obstacles=bp.Obstacles(),
    )
    return bp.plan(scene, planner, grid_size=12.0)


@pytest.mark.parametrize("planner", ["astar", "dijkstra"])
def test_a_short_leg_is_its_own_straight_connector(planner):
    """The same spike offline: a leg shorter than the connectors' reach used to run to
    the node past its end and back, and the next leg's bead then met it at that node."""
    r = _short_first_leg(planner)
    assert r.status == "exact", [leg.reason for leg in r.legs]
    assert np.allclose(r.legs[0].points, [(94.05, 332.685), (100.0, 319.0)])


SEED9 = {"hidden": 0.25, "late": 8, "margin": 5.0, "noise": 5.0, "range": 300.0}


@pytest.mark.parametrize("strategy", ["unclear", "always"])
def test_a_first_leg_re_planned_keeps_the_closing_legs_way_in(strategy, monkeypatch):
    """The study's astar seed 9 stops "the bead of leg 5 comes within 0.0 mm of leg
    0's": 13 to 33 mm into the first leg of the closed hexagon an obstacle appeared, and
    the rest of that leg looped round the start vertex, where the closing leg must
    arrive. The first leg is now planned again keeping a bead width from the later legs'
    previous paths, then the later legs after it; the print completes, keeping every
    rule. Without that second try (patched out) it stops as before."""
    r = _trial(9, "astar", strategy, **SEED9)
    assert r.outcome == "completed", r.reason
    _checked(r)
    from beadpath.online.simulate import Simulator

    monkeypatch.setattr(Simulator, "_replan_reserving", lambda self, *a: ([], 0.0))
    old = _trial(9, "astar", strategy, **SEED9)
    assert old.outcome == "stopped" and "leg 5" in old.reason and "leg 0" in old.reason
