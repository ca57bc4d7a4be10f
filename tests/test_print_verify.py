"""Verify, layer by layer: hand-written G-code of multi-layer prints (bead crossings, travels
through wet beads, obstacles that meet only some layers, exact distances at the bead
width) and the exporters' programs checked the same way."""

from __future__ import annotations

import math
import re
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest
import yaml
from beadpath.cli import app
from beadpath.errors import InvalidInputError
from beadpath.export import settings_from_dict, write_program
from beadpath.verify import parse_gcode, print_spec, verify_file
from beadpath.verify.check import check_program
from beadpath.verify.distance import arc_arc
from beadpath.verify.model import VArc
from beadpath.verify.pieces import cut, length, point_at
from test_export_fixtures import write_case
from typer.testing import CliRunner

W = 40.0  # bead width of every scene here; clearance 20, layer height 20
U = [[100, 100], [900, 100], [900, 900], [100, 900]]


def scene_file(tmp_path: Path, vertices=U, kind="open", obstacles=None, name="scene.yaml") -> Path:
    data = {
        "workspace": {"width": 1000, "height": 1000},
        "bead_width": W,
        "structure": {"kind": kind, "vertices": vertices},
    }
    if obstacles:
        data["obstacles"] = obstacles
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def gcode(tmp_path: Path, text: str, name="p.gcode") -> Path:
    path = tmp_path / name
    path.write_text("G21\nG90\nM82\n" + text.strip() + "\n")
    return path


def layer_of_u(z: float, e0: int, path=U) -> str:
    """The open U printed at Z ``z`` (E counting from ``e0``), from its first vertex."""
    lines = [f"G0 X{path[0][0]} Y{path[0][1]} Z{z:g}"]
    for k, (x, y) in enumerate(path[1:], start=1):
        lines.append(f"G1 X{x} Y{y} E{e0 + k}")
    return "\n".join(lines)


def check(tmp_path, text, scene=None, **options):
    scene = scene or bp.Scene.load(scene_file(tmp_path))
    options.setdefault("layer_height", 20.0)
    return verify_file(gcode(tmp_path, text), scene, **options)


def whats(rep):
    return [(v.what, v.line, v.layer) for v in rep.violations]


# ----------------------------------------------------------------------------- clean prints


def test_clean_two_layers_with_a_lifted_travel(tmp_path):
    # layer 0 at Z20, lift by 2 h over the wet bead, back to the start, layer 1 at Z40
    text = "\n".join([layer_of_u(20, 0), "G0 Z60", "G0 X100 Y100", "G0 Z40", layer_of_u(40, 3)])
    rep = check(tmp_path, text)
    assert rep.ok, rep.violations
    assert rep.stats["layers"] == 2
    assert rep.stats["legs"] == 6
    assert rep.stats["layer height mm"] == 20


def test_layers_read_from_the_moves(tmp_path):
    text = "\n".join([layer_of_u(20, 0), "G0 Z60", "G0 X100 Y100", "G0 Z40", layer_of_u(40, 3)])
    scene = bp.Scene.load(scene_file(tmp_path))
    rep = verify_file(gcode(tmp_path, text), scene, by_layer=True)
    assert rep.ok, rep.violations
    assert rep.stats["layers"] == 2
    spec = print_spec(scene, parse_gcode(text).moves)
    assert (spec.layer_height, spec.z0, spec.source) == (20.0, 0.0, "moves")
    assert spec.band(1) == (20.0, 40.0)


def test_a_closed_square_and_its_corners_are_clean(tmp_path):
    sq = [[100, 100], [900, 100], [900, 900], [100, 900]]
    scene = bp.Scene.load(scene_file(tmp_path, sq, "closed"))
    text = "\n".join([layer_of_u(20, 0, [*sq, sq[0]]), "G0 Z60", "G0 Z40", layer_of_u(40, 4, [*sq, sq[0]])])
    rep = check(tmp_path, text, scene)
    assert rep.ok, rep.violations


# ------------------------------------------------------------------------ beads of a layer


def test_a_bead_crossing_names_layer_line_and_distance(tmp_path):
    # layer 1 goes back across its own first leg
    text = "\n".join(
        [layer_of_u(20, 0), "G0 Z60", "G0 X100 Y100", "G0 Z40", layer_of_u(40, 3), "G1 X500 Y50 E9"]
    )
    rep = check(tmp_path, text)
    assert whats(rep) == [("crossing", 15, 1)]
    v = rep.violations[0]
    assert "layer 1" in v.detail and "line 12" in v.detail
    assert v.amount == pytest.approx(W)


@pytest.mark.parametrize(("gap", "ok"), [(40.0, True), (39.9995, True), (39.99, False), (39.0, False)])
def test_beads_exactly_one_width_apart_are_clear(tmp_path, gap, ok):
    # an open U whose two long legs run `gap` apart (they share no vertex: no joint zone)
    u = [[100, 100], [900, 100], [900, 100 + gap], [100, 100 + gap]]
    scene = bp.Scene.load(scene_file(tmp_path, u))
    rep = check(tmp_path, layer_of_u(20, 0, u), scene)
    assert rep.ok is ok, rep.violations
    if not ok:
        (v,) = rep.violations
        assert (v.what, v.line, v.layer) == ("crossing", 7, 0)
        assert v.amount == pytest.approx(W - gap, abs=1e-9)
        assert f"{gap:.4g} mm from the bead of line 5" in v.detail


def test_beads_one_width_apart_with_tolerance_zero(tmp_path):
    u = [[100, 100], [900, 100], [900, 140], [100, 140]]
    scene = bp.Scene.load(scene_file(tmp_path, u))
    assert check(tmp_path, layer_of_u(20, 0, u), scene, tolerance=0.0).ok
    u[2][1] = u[3][1] = 139.999
    scene = bp.Scene.load(scene_file(tmp_path, u))
    assert not check(tmp_path, layer_of_u(20, 0, u), scene, tolerance=0.0).ok


def test_beads_of_different_layers_may_lie_on_each_other(tmp_path):
    # the same path in both layers (the usual wall) is no crossing, but the same path twice in
    # one layer is
    twice = "\n".join([layer_of_u(20, 0), "G0 Z60", "G0 X100 Y100", "G0 Z20", layer_of_u(20, 3)])
    rep = check(tmp_path, twice)
    assert [(v.what, v.layer) for v in rep.violations] == [("crossing", 0)] * 3


def test_a_sharp_corner_is_a_joint_zone_not_a_crossing(tmp_path):
    # legs meeting at 30 degrees overlap near the vertex, as the design asks
    v = [[100, 100], [900, 100], [900 - 800 * math.cos(math.pi / 6), 100 + 800 * math.sin(math.pi / 6)]]
    v = [[round(x, 6), round(y, 6)] for x, y in v]
    scene = bp.Scene.load(scene_file(tmp_path, v))
    assert check(tmp_path, layer_of_u(20, 0, v), scene).ok


def test_a_fold_within_one_leg_is_an_overlap(tmp_path):
    # one leg (no design vertex between) that runs out and comes back 20 mm beside itself
    scene = bp.Scene.load(scene_file(tmp_path, [[100, 100], [100, 500]]))
    text = "G0 X100 Y100 Z20\nG1 X800 Y100 E1\nG1 X800 Y120 E2\nG1 X100 Y120 E3\nG1 X100 Y500 E4"
    rep = check(tmp_path, text, scene)
    assert ("crossing", 7, 0) in whats(rep)
    assert any("the same leg" in v.detail for v in rep.violations)


def test_arc_beads_exactly_one_width_apart(tmp_path):
    # two concentric arcs printed apart (lifted travel between): radii 200 and 240 = clear
    scene = bp.Scene.load(scene_file(tmp_path, [[100, 100], [100, 200]]))
    text = "\n".join(
        [
            "G0 X700 Y500 Z20",
            "G3 X300 Y500 I-200 J0 E1",  # upper half circle of radius 200 around (500, 500)
            "G0 Z60",
            "G0 X740 Y500",
            "G0 Z20",
            "G3 X260 Y500 I-240 J0 E2",  # radius 240
        ]
    )
    assert check(tmp_path, text, scene).ok
    rep = check(
        tmp_path, text.replace("X740", "X739.9").replace("X260 Y500 I-240", "X260.1 Y500 I-239.9"), scene
    )
    # the nozzle comes down 39.9 mm from the wet arc's end (inside the travel's end zone:
    # no wet-bead), then prints 39.9 mm beside it
    assert [(v.what, v.line) for v in rep.violations] == [("crossing", 9)]
    assert rep.violations[0].amount == pytest.approx(0.1, abs=1e-6)


# ------------------------------------------------------------------------------- wet beads


def test_a_travel_through_a_wet_bead(tmp_path):
    # after layer 0 the travel (not lifted) leaves the last leg's end leaning back over it
    # (65 degrees: within 40 mm of the bead beyond the end zone), crosses the first leg,
    # then grazes along it to its start (closer than 40 mm outside the end zone there)
    text = "\n".join([layer_of_u(20, 0), "G0 X500 Y50", "G0 X100 Y100", "G0 Z40", layer_of_u(40, 3)])
    rep = check(tmp_path, text)
    assert whats(rep) == [("wet-bead", 8, 1), ("wet-bead", 8, 1), ("wet-bead", 9, 1)]
    across = rep.violations[0]
    assert "line 5" in across.detail and "needs 40 mm" in across.detail
    assert across.amount == pytest.approx(40.0)
    assert "line 7" in rep.violations[1].detail


def test_a_lifted_travel_passes_over_the_wet_bead(tmp_path):
    text = "\n".join(
        [layer_of_u(20, 0), "G0 Z60", "G0 X500 Y50", "G0 X100 Y100", "G0 Z40", layer_of_u(40, 3)]
    )
    assert check(tmp_path, text).ok


def test_a_travel_near_a_wet_bead_keeps_the_travel_clearance(tmp_path):
    # a travel parallel to the first leg: 40 mm from its centre line = 20 from its edge = clear
    base = layer_of_u(20, 0)
    for y, ok in ((140.0, True), (139.9, False)):
        text = "\n".join([base, "G0 Z60", f"G0 X300 Y{y}", "G0 Z20", f"G0 X700 Y{y}", "G0 Z60"])
        rep = check(tmp_path, text)
        assert rep.ok is ok, rep.violations
        if not ok:
            # the descent at (300, y) and the move along (the rise at (700, y) is the
            # travel's end: the bead within 40 mm of it is in the end zone)
            assert whats(rep) == [("wet-bead", 10, 0), ("wet-bead", 11, 0)]
            assert rep.violations[1].amount == pytest.approx(0.1, abs=1e-9)
    # with a travel clearance of 10 mm, 30 mm from the centre line is enough
    text = "\n".join([base, "G0 Z60", "G0 X300 Y130", "G0 Z20", "G0 X700 Y130", "G0 Z60"])
    assert not check(tmp_path, text).ok
    assert check(tmp_path, text, travel_clearance=10.0).ok


def test_a_travel_leaving_a_bead_end_is_in_its_joint_zone(tmp_path):
    # from the U's end (100, 900) down its open side at a right angle to the last leg: inside
    # the joint zone (radius 40) near the bead's end, 40 mm from it beyond
    rep = check(tmp_path, "\n".join([layer_of_u(20, 0), "G0 X100 Y700", "G0 Z60"]))
    assert rep.ok, rep.violations
    # the same nozzle dragged back along the last leg runs through it
    rep = check(tmp_path, "\n".join([layer_of_u(20, 0), "G0 X600 Y900", "G0 Z60"]))
    assert whats(rep) == [("wet-bead", 8, 0)]


# ------------------------------------------------------------------------ obstacles by layer


def _post(z):
    """A square post whose edge is 15 mm from the first leg's centre line (clearance 20)."""
    obstacles = {"polygons": [[[480, 115], [520, 115], [520, 155], [480, 155]]]}
    if z is not None:
        obstacles["sources"] = [{"kind": "polygons", "first": 0, "count": 1, "z": z}]
    return obstacles


@pytest.mark.parametrize(
    ("z", "bad_layers"),
    [
        (None, {0, 1, 2}),
        ([45, 300], {2}),
        ([0, 10], {0}),
        ([30, 35], {1}),
        ([40, 40], {1, 2}),
        ([70, 90], set()),
    ],
)
def test_an_obstacle_meets_the_layers_of_its_heights(tmp_path, z, bad_layers):
    scene = bp.Scene.load(scene_file(tmp_path, obstacles=_post(z)))
    lift = "G0 Z{:g}\nG0 X100 Y100\nG0 Z{:g}"
    text = "\n".join(
        [layer_of_u(20, 0), lift.format(200, 40), layer_of_u(40, 3), lift.format(200, 60), layer_of_u(60, 6)]
    )
    rep = check(tmp_path, text, scene, lift_height=40)
    printing = {
        (v.layer, v.line) for v in rep.violations if v.what == "clearance" and "travel" not in v.detail
    }
    assert {layer for layer, _ in printing} == bad_layers
    for v in rep.violations:
        if "travel" not in v.detail:
            assert v.amount == pytest.approx(5.0)
            assert "polygon 0" in v.detail and f"layer {v.layer}" in v.detail


def test_a_travel_keeps_the_travel_clearance_from_obstacles(tmp_path):
    # a post 15 mm beside a lifted travel: the travel band reaches up to the lift
    obstacles = {
        "polygons": [[[480, 515], [520, 515], [520, 555], [480, 555]]],
        "sources": [{"kind": "polygons", "first": 0, "count": 1, "z": [50, 60]}],
    }
    scene = bp.Scene.load(scene_file(tmp_path, obstacles=obstacles))
    text = "\n".join([layer_of_u(20, 0), "G0 Z60", "G0 X300 Y500", "G0 X700 Y500", "G0 Z20"])
    rep = check(tmp_path, text, scene)
    assert [(v.what, v.line) for v in rep.violations] == [("clearance", 10)]
    assert "travel 15 mm" in rep.violations[0].detail and "travel clearance is 20" in rep.violations[0].detail
    assert check(tmp_path, text, scene, travel_clearance=15.0).ok
    # below the lift's reach the post is no obstacle of the travel
    obstacles["sources"][0]["z"] = [100, 200]
    scene = bp.Scene.load(scene_file(tmp_path, obstacles=obstacles, name="high.yaml"))
    assert check(tmp_path, text, scene).ok


# ------------------------------------------------------------------------ layer heights


def test_printing_off_the_layer_heights(tmp_path):
    text = "\n".join([layer_of_u(20, 0), "G0 Z60", "G0 X100 Y100", "G0 Z45", layer_of_u(45, 3)])
    rep = check(tmp_path, text)
    assert {v.what for v in rep.violations} == {"layer"}
    assert [v.line for v in rep.violations] == [12, 13, 14]
    assert "5 mm off the height of layer 1" in rep.violations[0].detail
    # a Z that changes while printing
    rep = check(tmp_path, "G0 X100 Y100 Z20\nG1 X900 Y100 Z40 E1")
    assert [v.what for v in rep.violations] == ["layer"]
    assert "while Z changes" in rep.violations[0].detail
    # below the first layer
    rep = check(tmp_path, "G0 X100 Y100 Z0\nG1 X900 Y100 E1")
    assert "below the first layer" in rep.violations[0].detail


def test_bad_layer_options_are_named(tmp_path):
    for key, value in (("layer_height", 0.0), ("layer_height", math.nan), ("travel_clearance", -1.0)):
        with pytest.raises(InvalidInputError, match=key):
            check(tmp_path, layer_of_u(20, 0), **{key: value})


def test_one_structure_scenes_keep_the_old_check(tmp_path):
    # without layer options a scene that is not a print is checked as before
    text = "\n".join([layer_of_u(20, 0), "G0 X500 Y50", "G0 X100 Y100", "G0 Z40", layer_of_u(40, 3)])
    scene = bp.Scene.load(scene_file(tmp_path))
    rep = verify_file(gcode(tmp_path, text), scene)
    assert rep.ok and "legs" not in rep.stats
    assert all(v.layer is None for v in rep.violations)


# ----------------------------------------------------------------------------- exporters

EXT = {"gcode": ".gcode", "rapid": ".mod", "krl": ".src", "csv": ".csv", "json": ".json"}


@pytest.mark.parametrize("kind", ["open", "closed"])
@pytest.mark.parametrize("fmt", list(EXT))
def test_exported_programs_are_clean_layer_by_layer(tmp_path, kind, fmt):
    scene_path, tp_path = write_case(tmp_path, kind)
    result = bp.PlanResult.load(tp_path)
    s = settings_from_dict(
        {"base": "gantry-pump", "layers": 3, "rapid": {"arcs": "movec"}, "krl": {"arcs": "circ"}}
    )
    out = write_program(result, fmt, s, tmp_path / f"p{EXT[fmt]}")[0]
    scene = bp.Scene.load(scene_path)
    rep = verify_file(out, scene, toolpath=result, signal=s.rapid.signal, by_layer=True)
    assert rep.ok, rep.violations[:3]
    assert rep.stats["layers"] == 3
    assert rep.stats["layer height mm"] == pytest.approx(s.resolved_layer_height(scene.bead_width))


def test_an_exported_program_with_a_layer_printed_twice_fails(tmp_path):
    scene_path, tp_path = write_case(tmp_path, "closed")
    result = bp.PlanResult.load(tp_path)
    s = settings_from_dict({"base": "generic-marlin", "layers": 2})
    out = write_program(result, "gcode", s, tmp_path / "p.gcode")[0]
    h = s.resolved_layer_height(result.scene.bead_width)
    out.write_text(re.sub(rf"Z{2 * h:g}(?:\.0*)?(?=\s|$)", f"Z{h:g}", out.read_text(), flags=re.M))
    rep = verify_file(out, bp.Scene.load(scene_path), by_layer=True)
    assert "crossing" in {v.what for v in rep.violations}
    assert {v.layer for v in rep.violations if v.what == "crossing"} == {0}


# ----------------------------------------------------------------------------- the CLI


def test_cli_by_layer(tmp_path):
    scene = scene_file(tmp_path)
    good = gcode(
        tmp_path, "\n".join([layer_of_u(20, 0), "G0 Z60", "G0 X100 Y100", "G0 Z40", layer_of_u(40, 3)])
    )
    bad = gcode(tmp_path, "\n".join([layer_of_u(20, 0), "G0 X500 Y50", "G0 X100 Y100"]), "bad.gcode")
    runner = CliRunner()
    res = runner.invoke(app, ["verify", str(good), "--scene", str(scene), "--layer-height", "20"])
    assert res.exit_code == 0, res.output
    assert "layers 2" in res.output and "clean" in res.output
    res = runner.invoke(
        app, ["verify", str(bad), "--scene", str(scene), "--layer-height", "20"], terminal_width=250
    )
    assert res.exit_code == 1, res.output
    assert "wet-bead" in res.output and "layer" in res.output
    res = runner.invoke(app, ["verify", str(good), "--scene", str(scene), "--by-layer"])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["verify", str(good), "--scene", str(scene), "--layer-height", "-2"])
    assert res.exit_code == 2 and "--layer-height = -2" in res.output


# ---------------------------------------------------------------------------- the geometry


def test_arc_arc_distance_against_sampling():
    rng = np.random.default_rng(7)
    for _ in range(120):
        c1, c2 = rng.uniform(-5, 5, 2), rng.uniform(-5, 5, 2)
        r1, r2 = rng.uniform(0.1, 5, 2)
        s1, s2 = rng.uniform(-4, 4, 2)
        w1, w2 = rng.uniform(-6.3, 6.3, 2)
        d = arc_arc(*(np.array([x]) for x in (*c1, r1, s1, w1, *c2, r2, s2, w2)))[0]
        t = np.linspace(0, 1, 400)
        p = np.c_[c1[0] + r1 * np.cos(s1 + t * w1), c1[1] + r1 * np.sin(s1 + t * w1)]
        q = np.c_[c2[0] + r2 * np.cos(s2 + t * w2), c2[1] + r2 * np.sin(s2 + t * w2)]
        sampled = np.sqrt(((p[:, None] - q[None]) ** 2).sum(-1)).min()
        step = max(r1 * abs(w1), r2 * abs(w2)) / 400
        assert d <= sampled + 1e-9
        assert sampled - d <= step


def test_cut_keeps_exactly_the_parts_outside_a_disc():
    rng = np.random.default_rng(3)
    for _ in range(200):
        if rng.random() < 0.5:
            s = (tuple(rng.uniform(-5, 5, 2)), tuple(rng.uniform(-5, 5, 2)), None)
        else:
            a = VArc(*rng.uniform(-3, 3, 2), rng.uniform(0.5, 4), rng.uniform(-4, 4), rng.uniform(-6.3, 6.3))
            s = (a.point(0), a.point(1), a)
        v, z = tuple(rng.uniform(-5, 5, 2)), rng.uniform(0.1, 5)
        parts = cut(s, v, z)
        for p in parts:
            assert all(math.dist(point_at(p, u), v) >= z - 1e-9 for u in np.linspace(0, 1, 21))
        outside = (
            sum(1 for u in np.linspace(0, 1, 2001) if math.dist(point_at(s, u), v) >= z) / 2001 * length(s)
        )
        assert sum(length(p) for p in parts) == pytest.approx(outside, abs=length(s) * 2e-3 + 1e-9)


def test_check_program_takes_a_print_spec(tmp_path):
    scene = bp.Scene.load(scene_file(tmp_path))
    prog = parse_gcode(layer_of_u(20, 0))
    spec = print_spec(scene, prog.moves, layer_height=10.0, z0=10.0)
    rep = check_program(prog, scene, layers=spec)
    assert rep.ok and rep.stats["layers"] == 1


def test_site_obstacles_meet_the_layers_of_their_heights(tmp_path):
    # a thick polyline (a wall of width 20) 25 mm beside the first leg: its edge is 15 mm
    # from the centre line (clearance 20), but it stands only from Z 30 up
    obstacles = {
        "polylines": [{"points": [[300, 125], [700, 125]], "width": 20}],
        "sources": [{"kind": "polylines", "first": 0, "count": 1, "z": [30, 1000], "id": "W1"}],
    }
    scene = bp.Scene.load(scene_file(tmp_path, obstacles=obstacles))
    text = "\n".join([layer_of_u(20, 0), "G0 Z200", "G0 X100 Y100", "G0 Z40", layer_of_u(40, 3), "G0 Z200"])
    rep = check(tmp_path, text, scene)
    assert whats(rep) == [("clearance", 12, 1)]
    assert "obstacles.polylines[0]" in rep.violations[0].detail
    assert rep.violations[0].amount == pytest.approx(5.0)


def test_the_planned_site_exported_is_clean_layer_by_layer(tmp_path):
    scene = bp.Scene.load(Path(__file__).parents[1] / "examples" / "site-columns-and-walls.yaml")
    result = bp.plan(scene, "tangent")
    assert result.exact
    s = settings_from_dict({"base": "generic-marlin", "layers": 3})
    out = write_program(result, "gcode", s, tmp_path / "site.gcode")[0]
    rep = verify_file(out, scene, toolpath=result, by_layer=True)
    assert rep.ok, rep.violations[:3]
    assert rep.stats["layers"] == 3


# ------------------------------------------------------------------ print scenes (structures:)


def print_scene(structures, **print_options) -> bp.Scene:
    options = {"layers": 2, "layer_height": 20, **print_options}
    return bp.Scene.from_dict(
        {
            "workspace": {"width": 1000, "height": 1000},
            "bead_width": W,
            "structures": structures,
            "print": options,
        }
    )


WALL = {"id": "wall", "kind": "open", "vertices": [[100, 500], [900, 500]]}
STEM = {"id": "stem", "kind": "open", "vertices": [[500, 500], [500, 900]]}


def t_program(z0=20.0, stem_start=(500, 500), lifted=True) -> str:
    lines, e = [], 0
    for k in range(2):
        z = z0 + 20 * k
        e += 1
        lines += [f"G0 X100 Y500 Z{z:g}" if k == 0 else f"G0 X100 Y500\nG0 Z{z:g}", f"G1 X900 Y500 E{e}"]
        if lifted:
            lines.append(f"G0 Z{z + 40:g}")
        e += 1
        sx, sy = stem_start
        lines += [f"G0 X{sx} Y{sy}", f"G0 Z{z:g}", f"G1 X500 Y900 E{e}", f"G0 Z{z + 40:g}"]
    return "\n".join(lines)


def test_a_t_junction_is_a_joint(tmp_path):
    scene = print_scene([WALL, STEM])
    rep = verify_file(gcode(tmp_path, t_program()), scene)  # a print: layer by layer, no options
    assert rep.ok, rep.violations
    assert rep.stats["layers"] == 2
    assert rep.stats["legs"] == 6  # the wall is split at the T point in each layer


def test_a_travel_along_the_wet_wall_to_the_t(tmp_path):
    scene = print_scene([WALL, STEM])
    rep = verify_file(gcode(tmp_path, t_program(lifted=False)), scene)
    assert {(v.what, v.layer) for v in rep.violations} == {("wet-bead", 0), ("wet-bead", 1)}
    assert all("line" in v.detail and "needs 40 mm" in v.detail for v in rep.violations)


def test_a_stem_stopping_short_of_the_wall_crosses_its_bead(tmp_path):
    # the stem drawn 20 mm short of the wall: no junction, and its bead runs into the wall's
    stem = {**STEM, "vertices": [[500, 520], [500, 900]]}
    scene = print_scene([WALL, stem])
    rep = verify_file(gcode(tmp_path, t_program(stem_start=(500, 520))), scene)
    crossings = [v for v in rep.violations if v.what == "crossing"]
    assert [v.layer for v in crossings] == [0, 1]
    assert all(v.amount == pytest.approx(20.0) for v in crossings)


@pytest.mark.parametrize(("gap", "ok"), [(30.0, True), (29.9, False)])
def test_beads_of_different_widths_keep_their_mean_apart(tmp_path, gap, ok):
    a = {"id": "a", "kind": "open", "vertices": [[100, 100], [900, 100]], "bead_width": 40}
    b = {"id": "b", "kind": "open", "vertices": [[100, 100 + gap], [900, 100 + gap]], "bead_width": 20}
    scene = print_scene([a, b], layers=1)
    y = f"Y{100 + gap:g}"
    text = f"G0 X100 Y100 Z20\nG1 X900 Y100 E1\nG0 Z60\nG0 X100 {y}\nG0 Z20\nG1 X900 {y} E2\nG0 Z60"
    rep = verify_file(gcode(tmp_path, text), scene)
    assert rep.ok is ok, rep.violations
    if not ok:
        assert [(v.what, v.line, v.amount) for v in rep.violations] == [("crossing", 9, pytest.approx(0.1))]
        assert "must be 30 mm apart" in rep.violations[0].detail


def test_the_print_section_sets_layers_heights_and_travel_clearance(tmp_path):
    # z0 100: layer 0 at Z 120; two layers only
    scene = print_scene([WALL], z0=100, travel={"clearance": 10})
    text = "G0 X100 Y500 Z120\nG1 X900 Y500 E1\nG0 Z160\nG0 X100 Y500\nG0 Z140\nG1 X900 Y500 E2"
    assert verify_file(gcode(tmp_path, text), scene).ok
    rep = verify_file(gcode(tmp_path, text.replace("Z140", "Z20").replace("Z120", "Z0")), scene)
    assert {v.what for v in rep.violations} == {"layer"}
    third = text + "\nG0 Z200\nG0 X100 Y500\nG0 Z160\nG1 X900 Y500 E3"
    rep = verify_file(gcode(tmp_path, third), scene)
    assert [(v.what, v.layer) for v in rep.violations] == [("layer", 2)]
    assert "the print's layers are 0 to 1" in rep.violations[0].detail
    # a travel 30 mm beside the wet wall keeps the travel clearance 10 from its edge
    near = "G0 X100 Y500 Z120\nG1 X900 Y500 E1\nG0 Z160\nG0 X300 Y530\nG0 Z120\nG0 X700 Y530\nG0 Z160"
    assert verify_file(gcode(tmp_path, near), scene).ok
    assert not verify_file(gcode(tmp_path, near.replace("Y530", "Y529")), scene).ok


def test_a_print_scene_checks_each_layer_against_its_obstacles(tmp_path):
    scene = bp.Scene.from_dict(
        {
            **print_scene([WALL], layers=3).to_dict(),
            "obstacles": {
                "circles": [[500, 535, 0]],  # a point 35 mm off the wall's line, clearance 20
                "polygons": [[[300, 520], [340, 520], [340, 560], [300, 560]]],  # 20 mm off
                "sources": [
                    {"kind": "circles", "first": 0, "count": 1, "z": [45, 60]},
                    {"kind": "polygons", "first": 0, "count": 1, "z": [0, 5]},
                ],
            },
        }
    )
    text = "\n".join(
        f"G0 X100 Y500\nG0 Z{20 * (k + 1)}\nG1 X900 Y500 E{k + 1}\nG0 Z{20 * (k + 1) + 40}" for k in range(3)
    )
    rep = verify_file(gcode(tmp_path, text), scene)
    assert rep.ok, rep.violations  # 35 and 20 mm: clear in every layer
    text = text.replace("Y500", "Y520")  # 15 mm from the point, on the square's edge
    rep = verify_file(gcode(tmp_path, text), scene)
    bad = [(v.layer, v.what) for v in rep.violations if "travel" not in v.detail]
    assert bad == [(0, "clearance"), (2, "clearance")]
    assert "polygon 0" in rep.violations[0].detail
    assert "circle 0 (500, 535, r 0)" in next(v for v in rep.violations if v.layer == 2).detail


def test_cli_on_a_print_scene(tmp_path):
    path = tmp_path / "print.yaml"
    print_scene([WALL, STEM]).save(path)
    good = gcode(tmp_path, t_program(), "good.gcode")
    bad = gcode(tmp_path, t_program(lifted=False), "bad.gcode")
    runner = CliRunner()
    res = runner.invoke(app, ["verify", str(good), "--scene", str(path)])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["verify", str(bad), "--scene", str(path)], terminal_width=250)
    assert res.exit_code == 1 and "wet-bead" in res.output, res.output


# ------------------------------------------------------------ real prints, planned and exported


def _planned_scene(lift: str) -> bp.Scene:
    return bp.Scene.from_dict(
        {
            "workspace": {"width": 3000, "height": 2000},
            "bead_width": 20,
            "structures": [
                {
                    "id": "room",
                    "kind": "closed",
                    "vertices": [[200, 200], [1400, 200], [1400, 1200], [200, 1200]],
                },
                {"id": "t", "kind": "open", "vertices": [[800, 200], [800, 900]]},  # a T onto the room
                {
                    "id": "low",
                    "kind": "open",
                    "vertices": [[1800, 300], [2700, 300], [2700, 1500]],
                    "layers": 2,
                },
                {"id": "top", "kind": "open", "vertices": [[1800, 1800], [2800, 1800]], "start_layer": 1},
            ],
            "print": {"layers": 4, "layer_height": 10, "join": True, "travel": {"lift": lift}},
            "obstacles": {
                "circles": [[1000, 900, 40], [2200, 800, 60], [2300, 1800, 30]],
                "polygons": [[[400, 500], [600, 500], [600, 700], [400, 700]]],
                "sources": [{"kind": "circles", "first": 2, "count": 1, "z": [0, 15]}],
            },
        }
    )


@pytest.mark.skipif(not hasattr(bp, "plan_print"), reason="needs bp.plan_print")
@pytest.mark.parametrize("lift", ["always", "when_needed", "never"])
def test_planned_prints_exported_are_clean_layer_by_layer(tmp_path, lift):
    scene = _planned_scene(lift)
    res = bp.plan_print(scene, "tangent")
    assert res.exact
    paths = res.save(tmp_path / "out")
    for base in ("generic-marlin", "gantry-pump"):
        s = settings_from_dict({"base": base})
        for fmt, ext in EXT.items():
            out = write_program(res, fmt, s, tmp_path / f"p{ext}")[0]
            tp = res if fmt == "gcode" else None  # the off-path check samples finely: once is enough
            rep = verify_file(out, scene, toolpath=tp, signal=s.rapid.signal, e_mode=s.gcode.e_mode)
            assert rep.ok, (base, fmt, rep.violations[:3])
            assert rep.stats["layers"] == scene.layer_count() == 5
    # the CLI with the print's toolpath.json
    scene_path = tmp_path / "scene.yaml"
    scene.save(scene_path)
    args = ["verify", str(tmp_path / "p.gcode"), "--scene", str(scene_path)]
    res_cli = CliRunner().invoke(app, [*args, "--toolpath", str(paths["toolpath.json"]), "-s", "gantry-pump"])
    assert res_cli.exit_code == 0, res_cli.output
    # layer 1 printed at layer 0's height: its beads lie on layer 0's
    s = settings_from_dict({"base": "generic-marlin"})
    out = write_program(res, "gcode", s, tmp_path / "twice.gcode")[0]
    text = re.sub(r"Z20(?:\.0*)?(?=\s|$)", "Z10", out.read_text(), flags=re.M)
    out.write_text(text)
    rep = verify_file(out, scene, e_mode=s.gcode.e_mode)
    assert "crossing" in {v.what for v in rep.violations}
    assert {v.layer for v in rep.violations if v.what == "crossing"} == {0}


def test_obstacles_above_the_print_are_still_numbered_as_the_scene_lists_them(tmp_path):
    # circle 0 stands above every layer (the planners never see it); circle 1 is 15 mm from
    # the wall in every layer: named by its own index
    scene = bp.Scene.from_dict(
        {
            **print_scene([WALL], layers=2).to_dict(),
            "obstacles": {
                "circles": [[500, 500, 10], [700, 515, 0]],
                "polygons": [[[200, 700], [240, 700], [240, 740]]],
                "sources": [{"kind": "circles", "first": 0, "count": 1, "z": [500, 600]}],
            },
        }
    )
    text = "G0 X100 Y500 Z20\nG1 X900 Y500 E1\nG0 Z60\nG0 X100 Y500\nG0 Z40\nG1 X900 Y500 E2\nG0 Z80"
    rep = verify_file(gcode(tmp_path, text), scene)
    # the two layers' beads and the travel back along the wall (lines 5, 7, 9)
    assert [(v.what, v.line, v.layer) for v in rep.violations] == [
        ("clearance", 5, 0),
        ("clearance", 7, 1),
        ("clearance", 9, 1),
    ]
    assert all("circle 1 (700, 515, r 0)" in v.detail for v in rep.violations)
