"""The animation of an online print: the timeline it is drawn from agrees with the
simulation (the printed path lies on the plan the machine followed, the states follow
the obstacles' history), the frames hold each re-plan at its moment, and the pixels show
the re-plan (red before, green after) on its frames only."""

from __future__ import annotations

import math
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
from beadpath.errors import InvalidInputError
from beadpath.online.animate import Animation, animate
from beadpath.online.pieces import cut
from beadpath.online.player import player_html
from beadpath.online.timeline import OBSTACLE_STATES, Timeline
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "examples" / "online-hexagon.yaml"
EVENTS = ROOT / "examples" / "online-events.yaml"


@pytest.fixture(scope="module")
def result():
    return bp.simulate(bp.Scene.load(SCENE), EVENTS, "tangent", offline=False)


@pytest.fixture(scope="module")
def anim(result):
    a = Animation(result, 40, dpi=50)
    a.render()
    return a


def _point(pieces, s):
    """The point ``s`` mm along ``pieces`` (its own walk, not the timeline's)."""
    for e, _ in pieces:
        if s <= e.length + 1e-12:
            return e.point(min(max(s / e.length, 0.0), 1.0)) if e.length > 0 else e.point(0.0)
        s -= e.length
    e = pieces[-1][0]
    return e.point(1.0)


def test_the_printed_path_lies_on_the_plan_the_machine_followed(result):
    tl = Timeline(result)
    assert math.isclose(tl.total, result.printed_length, rel_tol=1e-12)
    assert [p.since for p in tl.plans] == sorted(p.since for p in tl.plans)
    assert len(tl.plans) == 1 + result.replans  # no stop in the example
    ends = [p.since for p in tl.plans[1:]] + [tl.total]
    for plan, end in zip(tl.plans, ends, strict=True):
        pieces = [(e, 0) for e in plan.elements]
        for s in np.linspace(plan.since, end, 25):
            assert math.dist(_point(pieces, s), _point(tl.printed, s)) < 1e-6
    for plan in tl.plans[1:]:
        c = result.changes[plan.change]
        # past the look-ahead the plan is the re-plan's path, from where it starts
        after = cut([(e, 0) for e in plan.elements], c.at_length + tl.lookahead)[1]
        assert [e for e, _ in after] == list(c.after)
        assert math.dist(_point(after, 0.0), c.from_point) < 1e-6


def test_the_path_ahead_is_the_look_ahead_then_the_rest(result):
    tl = Timeline(result)
    for s in (0.0, 100.0, 351.0, tl.total - 5.0):
        buffer, rest = tl.ahead(s)
        assert math.isclose(sum(e.length for e in buffer), min(tl.lookahead, tl.total - s), abs_tol=1e-6)
        plan = sum(e.length for e in tl.plan_at(s).elements)
        assert math.isclose(sum(e.length for e in buffer + rest), plan - s, abs_tol=1e-6)
        assert math.dist(tl.nozzle(s), _point(tl.printed, s)) < 1e-9
    assert tl.ahead(tl.total) == ([], [])
    assert tl.nozzle(tl.total) == tuple(result.scene.structure.vertices[0])  # closed: back at the start


def test_the_states_follow_the_obstacles_history(result):
    tl = Timeline(result)
    known, lurking, gone = (OBSTACLE_STATES.index(k) for k in ("known", "lurking", "gone"))
    obstacles = result.obstacles
    for t in obstacles:
        if t.origin == "scene" and t.gone_at is None:
            assert tl.states(0.0)[t.id] == known and tl.states(tl.total)[t.id] == known
        if t.origin == "hidden" and t.known_at is not None and t.known_at > 0:
            assert tl.states(t.known_at - 1e-3)[t.id] == lurking
            assert tl.states(t.known_at)[t.id] == known
        if t.origin == "hidden" and t.known_at is None:
            assert tl.states(tl.total)[t.id] == lurking  # never seen: faint to the end
    removed = next(c for c in result.changes if c.removed)
    assert tl.states(removed.at_length)[removed.removed[0]] == gone
    assert tl.states(removed.at_length - 1e-3)[removed.removed[0]] == known
    bucket = next(c for c in result.changes if c.added)
    assert tl.states(bucket.at_length - 1e-3)[bucket.added[0]] == OBSTACLE_STATES.index("absent")
    assert tl.states(bucket.at_length)[bucket.added[0]] == known


def test_the_frames_hold_each_replan_at_its_moment(result, anim):
    assert len(anim.lengths) == 40 and len(anim.render()) == 40
    assert anim.lengths[0] == 0.0 and math.isclose(anim.lengths[-1], result.printed_length)
    assert np.all(np.diff(anim.lengths) >= 0)
    acted = [c for c in result.changes if c.action in ("replanned", "stopped")]
    assert sorted(anim.moments) == [c.index for c in acted]
    for c in acted:
        k = anim.moments[c.index]
        assert anim.lengths[k] == c.at_length
        assert anim.shown[k] == c.index and anim.durations[k] > anim.durations[1]
    assert anim.still() == anim.moments[acted[0].index]
    assert all(im.shape == (anim.size[1], anim.size[0], 3) for im in anim.render())


def _near(image: np.ndarray, rgb: tuple[int, int, int], tol: int = 20) -> int:
    return int(np.sum(np.all(np.abs(image.astype(int) - rgb) <= tol, axis=2)))


def test_the_replan_shows_on_its_frames_only(result, anim):
    green, red = (26, 158, 26), (214, 39, 40)  # the after and before colours
    box = anim.ax.bbox  # the axes in pixels, from the bottom (the legend below left out)
    h = anim.size[1]
    rows, cols = slice(round(h - box.y1), round(h - box.y0)), slice(round(box.x0), round(box.x1))
    images = [im[rows, cols] for im in anim.render()]
    k = anim.still()
    assert _near(images[k], green) > 20 and _near(images[k], red) > 5
    quiet = [j for j, shown in enumerate(anim.shown) if shown is None]
    assert quiet
    for j in quiet:
        assert _near(images[j], green) < 5


def test_animate_writes_the_files_and_checks_its_options(result, tmp_path):
    paths, a = animate(result, tmp_path, ("gif", "html"), frames=6, dpi=40)
    assert set(paths) == {"animation.gif", "animation.html", "frame.png"}
    with Image.open(paths["animation.gif"]) as gif:
        assert gif.n_frames == 6 and gif.size == a.size
    for bad in (0, 1, 1001, 2.5, True, "10"):
        with pytest.raises(InvalidInputError, match="frames"):
            Animation(result, bad)
    with pytest.raises(InvalidInputError, match="dpi"):
        Animation(result, 10, dpi=10)
    with pytest.raises(InvalidInputError, match=r"formats\[0\]"):
        animate(result, tmp_path, ("mp4",))
    with pytest.raises(InvalidInputError, match="result"):
        Animation("not a result")  # type: ignore[arg-type]


def test_a_print_without_events_and_a_stopped_one_animate(tmp_path):
    scene = bp.Scene.paper("closed", "periodic", 9)
    quiet = bp.simulate(scene, None, "tangent", offline=False)
    a = Animation(quiet, 5, dpi=40)
    assert a.moments == {} and a.still() == 2 and len(a.render()) == 5
    v = scene.structure.vertices
    stop = {"events": [{"at_length": 10, "add": {"circles": [[v[1][0], v[1][1], 30]]}}]}
    stopped = bp.simulate(scene, stop, "tangent", offline=False)
    assert stopped.outcome == "stopped"
    b = Animation(stopped, 8, dpi=40)
    assert len(b.render()) == 8 and math.isclose(b.lengths[-1], stopped.printed_length)
    assert b.timeline.ahead(b.timeline.total) == ([], [])


def test_the_player_refuses_mismatched_frames():
    with pytest.raises(ValueError, match="as many"):
        player_html([b"x"], [100, 100], ["a"], "t")
    page = player_html([b"x"], [100], ["</script><b>"], "<t>")
    assert "</script><b>" not in page and "&lt;t&gt;" in page
