"""Write the malformed-input corpus: small files under ``tests/corpus/`` and ``cases.yaml``.

Run from the repository root (``python tests/corpus/make_corpus.py``) after changing a
case; the files and the table are committed. Each case is one malformed input (a file
and the command that reads it, or an API call named in ``tests/test_corpus.py``), the
exit code or exception class it must give and a substring its message must hold (the
field). Big inputs (alias bombs, 10^6 circles, 10^5-deep nesting) are made by the test at
run time (``generate:``), never committed. The good inputs the commands need beside the
bad one (``scene.yaml``, ``toolpath.json``) are in ``base/``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

HERE = Path(__file__).parent

SCENE: dict[str, Any] = {
    "workspace": {"width": 800, "height": 800},
    "bead_width": 20,
    "structure": {"kind": "open", "vertices": [[100, 100], [700, 700]]},
    "obstacles": {"circles": [[400, 200, 10]], "polygons": [[[500, 600], [560, 600], [560, 640]]]},
}

PLAN = ["plan", "{file}", "--out", "{out}", "--no-plot"]
EXPORT_SETTINGS = ["export", "{toolpath}", "--settings", "{file}", "--output", "{out}/print.gcode"]
EXPORT = ["export", "{file}", "--output", "{out}/print.gcode"]
STUDY = ["study", "run", "{file}", "--out", "{out}", "--executor", "serial", "--no-progress", "--no-report"]
VERIFY = ["verify", "{file}", "--scene", "{scene}"]

cases: list[dict[str, Any]] = []


def _dump(data: Any) -> str:
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=None)


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def add(
    kind: str, name: str, text: str | bytes, cmd: list[str], field: str, klass: str, exit_code: int = 2
) -> None:
    """One file case: ``kind/name`` holds ``text``; ``cmd`` reads it; ``field`` in the message."""
    path = HERE / kind / name
    path.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    cases.append(
        {
            "id": f"{kind}/{name}",
            "class": klass,
            "file": f"{kind}/{name}",
            "cli": cmd,
            "exit": exit_code,
            "message": field,
        }
    )


def scene(name: str, over: dict[str, Any], field: str, klass: str, suffix: str = ".yaml") -> None:
    """A scene that is the base scene with ``over`` merged in (``None`` deletes a key)."""
    data = _merge(SCENE, over)
    data = _prune(data)
    text = json.dumps(data) if suffix == ".json" else _dump(data)
    add("scenes", name + suffix, text, PLAN, field, klass)


def _prune(d: Any) -> Any:
    if isinstance(d, dict):
        return {k: _prune(v) for k, v in d.items() if v is not None}
    return d


def scene_text(name: str, text: str | bytes, field: str, klass: str) -> None:
    """A scene file given as raw text."""
    add("scenes", name, text, PLAN, field, klass)


def settings(name: str, data: dict[str, Any] | str, field: str, klass: str) -> None:
    """A settings file (a mapping, dumped, or raw text) read by ``export --settings``."""
    text = data if isinstance(data, str) else _dump(data)
    add("settings", name + ".yaml", text, EXPORT_SETTINGS, field, klass)


STUDY_BASE: dict[str, Any] = {
    "name": "bad",
    "seeds": 2,
    "sweeps": [{"name": "s", "structures": ["open"], "counts": [4], "planners": ["astar"]}],
}


def study(
    name: str, over: dict[str, Any] | str, field: str, klass: str, sweep: dict[str, Any] | None = None
) -> None:
    """A study config: the base with ``over`` at the top and ``sweep`` in its sweep."""
    if isinstance(over, str):
        text = over
    else:
        data = _merge(STUDY_BASE, over)
        if sweep is not None:
            data["sweeps"] = [_prune(_merge(data["sweeps"][0], sweep))]
        text = _dump(_prune(data))
    add("studies", name + ".yaml", text, STUDY, field, klass)


def toolpath(name: str, data: Any, field: str, klass: str) -> None:
    """A toolpath.json read by ``export``."""
    text = data if isinstance(data, (str, bytes)) else json.dumps(data)
    add("toolpaths", name + ".json", text, EXPORT, field, klass)


def program(
    name: str, text: str | bytes, field: str, klass: str, extra: list[str] | None = None, exit_code: int = 2
) -> None:
    """A program read by ``verify`` against the base scene."""
    add("programs", name, text, VERIFY + (extra or []), field, klass, exit_code)


IMPORT = ["scene", "import", "{file}", "--output", "{out}/scene.yaml"]
VIEW = ["view", "{file}", "--output", "{out}/view.html"]


def site(name: str, text: str | bytes, field: str, klass: str) -> None:
    """A site file read by ``scene import``."""
    add("sites", name, text, IMPORT, field, klass)


def option(name: str, cmd: list[str], field: str, klass: str) -> None:
    """A command line whose option is bad (no file of its own: ``{scene}`` is the base)."""
    cases.append({"id": f"options/{name}", "class": klass, "cli": cmd, "exit": 2, "message": field})


def generated(name: str, gen: str, cmd: list[str], field: str, klass: str, exit_code: int = 2) -> None:
    """A big input made by the test at run time (``gen`` names the generator)."""
    cases.append(
        {
            "id": f"generated/{name}",
            "class": klass,
            "generate": gen,
            "cli": cmd,
            "exit": exit_code,
            "message": field,
        }
    )


def api(name: str, error: str, field: str, klass: str) -> None:
    """An API call (``tests/test_corpus.py``'s ``CALLS[name]``), its class and ``.field``."""
    cases.append({"id": f"api/{name}", "class": klass, "call": name, "error": error, "field": field})


def build_scenes() -> None:
    syn = "syntax / encoding"
    scene_text("unclosed_flow.yaml", "workspace: {width: 800, height: 800\n", "cannot parse", syn)
    scene_text("tab_indent.yaml", "workspace:\n\twidth: 800\n", "cannot parse", syn)
    scene_text("bad_json.json", '{"workspace": {"width": 800,}}', "cannot parse", syn)
    scene_text("empty.yaml", "", "scene", syn)
    scene_text("top_list.yaml", "- 1\n- 2\n", "scene", syn)
    scene_text("top_scalar.yaml", "hello\n", "scene", syn)
    scene_text("top_list.json", "[1, 2]", "scene", syn)
    scene_text("latin1.yaml", "name: caf\xe9\n".encode("latin-1"), "UTF-8", syn)
    scene_text("utf16.yaml", "name: x\n".encode("utf-16"), "UTF-8", syn)
    scene_text("latin1.json", '{"name": "caf\xe9"}'.encode("latin-1"), "UTF-8", syn)
    scene_text("wrong_suffix.txt", "workspace: {}\n", "extension", syn)
    scene_text("recursive_alias.yaml", "workspace: &w {width: 800, height: 800, x: *w}\n", "alias", syn)
    scene_text("unknown_tag.yaml", "bead_width: !!python/object:os.system 1\n", "cannot parse", syn)
    dup = "duplicate key"
    base = _dump(SCENE)
    scene_text("dup_top.yaml", base + "bead_width: 30\n", "bead_width", dup)
    scene_text("dup_workspace.yaml", base.replace("width: 800,", "width: 800, width: 900,", 1), "width", dup)
    scene_text(
        "dup_structure.yaml", base.replace("  kind: open\n", "  kind: open\n  kind: closed\n", 1), "kind", dup
    )
    scene_text("dup_key.json", '{"bead_width": 20, "bead_width": 30}', "bead_width", dup)
    toolpath("dup_key", '{"format": "a", "format": "b"}', "format", dup)
    scene_text(
        "dup_nested_block.yaml", "workspace:\n  width: 800\n  height: 800\n  height: 700\n", "height", dup
    )
    b = "a bool as a number"
    scene("bool_bead_width", {"bead_width": True}, "bead_width", b)
    scene("bool_clearance", {"clearance": False}, "clearance", b)
    scene("bool_width", {"workspace": {"width": True}}, "workspace.width", b)
    scene(
        "bool_vertex", {"structure": {"vertices": [[True, 100], [700, 700]]}}, "structure.vertices[0][0]", b
    )
    scene("bool_radius", {"obstacles": {"circles": [[400, 200, True]]}}, "obstacles.circles[0][2]", b)
    scene("bool_seed", {"planner": {"name": "rrt", "seed": True}}, "planner.seed", b)
    scene("bool_param", {"planner": {"name": "astar", "params": {"grid_size": True}}}, "planner.params", b)
    scene("bool_bead_width", {"bead_width": True}, "bead_width", b, suffix=".json")
    t = "wrong type / shape"
    scene("str_bead_width", {"bead_width": "20"}, "bead_width", t)
    scene("list_workspace", {"workspace": [800, 800]}, "workspace", t)
    scene("str_structure", {"structure": "open"}, "structure", t)
    scene("str_vertices", {"structure": {"vertices": "abc"}}, "structure.vertices", t)
    scene("vertex_three", {"structure": {"vertices": [[1, 2, 3], [700, 700]]}}, "structure.vertices[0]", t)
    scene("circle_two", {"obstacles": {"circles": [[400, 200]]}}, "obstacles.circles[0]", t)
    scene("circle_four", {"obstacles": {"circles": [[400, 200, 1, 2]]}}, "obstacles.circles[0]", t)
    scene("circle_str", {"obstacles": {"circles": [["a", 200, 1]]}}, "obstacles.circles[0][0]", t)
    scene("circles_map", {"obstacles": {"circles": {"a": 1}}}, "obstacles.circles", t)
    scene("polygon_two", {"obstacles": {"polygons": [[[1, 1], [2, 2]]]}}, "obstacles.polygons[0]", t)
    scene(
        "polygon_point3",
        {"obstacles": {"polygons": [[[1, 1, 1], [2, 2], [3, 1]]]}},
        "obstacles.polygons[0][0]",
        t,
    )
    scene("kind_triangle", {"structure": {"kind": "triangle"}}, "structure.kind", t)
    scene("name_list", {"name": [1]}, "name", t)
    scene("meta_list", {"meta": [1]}, "meta", t)
    scene("planner_str", {"planner": "astar"}, "planner", t)
    scene("seed_float", {"planner": {"name": "rrt", "seed": 1.5}}, "planner.seed", t)
    scene(
        "circle_str",
        {"obstacles": {"circles": [["a", 200, 1]]}},
        "obstacles.circles[0][0]",
        t,
        suffix=".json",
    )
    r = "out of range"
    scene("bead_width_zero", {"bead_width": 0}, "bead_width", r)
    scene("bead_width_negative", {"bead_width": -1}, "bead_width", r)
    scene_text("bead_width_nan.yaml", base.replace("bead_width: 20", "bead_width: .nan"), "bead_width", r)
    scene_text("bead_width_inf.yaml", base.replace("bead_width: 20", "bead_width: .inf"), "bead_width", r)
    scene_text(
        "bead_width_1e400.yaml", base.replace("bead_width: 20", "bead_width: 1.0e+400"), "bead_width", r
    )
    scene("clearance_negative", {"clearance": -1}, "clearance", r)
    scene("width_zero", {"workspace": {"width": 0}}, "workspace.width", r)
    scene("height_negative", {"workspace": {"height": -5}}, "workspace.height", r)
    scene("radius_negative", {"obstacles": {"circles": [[400, 200, -1]]}}, "obstacles.circles[0][2]", r)
    scene("vertex_outside", {"structure": {"vertices": [[100, 100], [900, 700]]}}, "vertices[1]", r)
    scene("vertex_negative", {"structure": {"vertices": [[-1, 100], [700, 700]]}}, "vertices[0]", r)
    scene("vertex_repeated", {"structure": {"vertices": [[100, 100], [100, 100]]}}, "vertices[1]", r)
    scene("one_vertex", {"structure": {"vertices": [[100, 100]]}}, "vertices", r)
    scene("closed_two", {"structure": {"kind": "closed"}}, "vertices", r)
    scene("seed_negative", {"planner": {"name": "rrt", "seed": -1}}, "planner.seed", r)
    scene("seed_2_64", {"planner": {"name": "rrt", "seed": 2**64}}, "planner.seed", r)
    scene("grid_size_negative", {"planner": {"name": "astar", "params": {"grid_size": -1}}}, "grid_size", r)
    scene("grid_size_tiny", {"planner": {"name": "astar", "params": {"grid_size": 1e-9}}}, "grid_size", r)
    scene(
        "vertex_outside",
        {"structure": {"vertices": [[100, 100], [900, 700]]}},
        "vertices[1]",
        r,
        suffix=".json",
    )
    scene(
        "polygon_after_circles_bad",
        {
            "obstacles": {
                "circles": [[10, 10, 1], [20, 20, 1]],
                "polygons": [[[300, 300], [340, 300], [300, 300]]],
            }
        },
        "obstacles.polygons[0]",
        r,
    )
    u = "unknown / missing key"
    scene("unknown_top", {"obstacle": {}}, "obstacle", u)
    scene("unknown_workspace", {"workspace": {"depth": 3}}, "workspace.depth", u)
    scene("unknown_structure", {"structure": {"closed": True}}, "structure.closed", u)
    scene("unknown_obstacles", {"obstacles": {"boxes": []}}, "obstacles.boxes", u)
    scene("missing_workspace", {"workspace": None}, "workspace", u)
    scene("missing_structure", {"structure": None}, "structure", u)
    scene("missing_vertices", {"structure": {"vertices": None}}, "structure.vertices", u)
    scene("missing_height", {"workspace": {"height": None}}, "workspace.height", u)
    scene("planner_unknown", {"planner": {"name": "rrtx"}}, "rrtx", u)
    scene("param_unknown", {"planner": {"name": "astar", "params": {"gridsize": 3}}}, "gridsize", u)


def build_settings() -> None:
    tpl = "template"
    for name, text, field in [
        ("tpl_attribute", "{name.foo}", "{name.foo}"),
        ("tpl_class", "{name.__class__}", "{name.__class__}"),
        ("tpl_dunder", "{__class__}", "{__class__}"),
        ("tpl_positional", "{0}", "{0}"),
        ("tpl_empty", "{}", "gcode.start"),
        ("tpl_index", "{name[0]}", "{name[0]}"),
        ("tpl_unclosed", "G1 {safe_z", "gcode.start"),
        ("tpl_stray_close", "G1 }", "gcode.start"),
        ("tpl_bad_spec", "{safe_z:q}", "gcode.start"),
        ("tpl_str_spec", "{name:.3f}", "gcode.start"),
        ("tpl_nested", "{safe_z:{layers}}", "gcode.start"),
        ("tpl_unknown", "{speed}", "{speed}"),
    ]:
        settings(name, {"gcode": {"start": text}}, field, tpl)
    settings("tpl_end_attribute", {"gcode": {"end": "{top_z.real}"}}, "{top_z.real}", tpl)
    b = "a bool as a number"
    settings("bool_layer_height", {"layer_height": True}, "layer_height", b)
    settings("bool_layers", {"layers": True}, "layers", b)
    settings("bool_speed", {"print_speed": True}, "print_speed", b)
    settings("bool_decimals", {"gcode": {"xy_decimals": True}}, "gcode.xy_decimals", b)
    settings("bool_krl_base", {"krl": {"base": False}}, "krl.base", b)
    settings("bool_zone", {"rapid": {"zone_fraction": True}}, "rapid.zone_fraction", b)
    r = "out of range"
    settings("travel_speed_1e308", {"travel_speed": 1e308}, "travel_speed", r)
    settings("print_speed_zero", {"print_speed": 0}, "print_speed", r)
    settings("layer_height_negative", {"layer_height": -1}, "layer_height", r)
    settings("layers_zero", {"layers": 0}, "layers", r)
    settings("layers_float", {"layers": 1.5}, "layers", r)
    settings("layers_and_wall", {"layers": 2, "wall_height": 20}, "layers", r)
    settings("wall_not_multiple", {"layer_height": 10, "wall_height": 25}, "wall_height", r)
    settings("quaternion_norm", {"rapid": {"quaternion": [1, 1, 0, 0]}}, "rapid.quaternion", r)
    settings("rapid_module_name", {"rapid": {"module": "1bad name"}}, "rapid.module", r)
    settings("krl_base_99", {"krl": {"base": 99}}, "krl.base", r)
    settings("e_decimals_3", {"gcode": {"e_decimals": 3}}, "gcode.e_decimals", r)
    settings("diameter_nan", "feedstock: {diameter: .nan}\n", "feedstock.diameter", r)
    settings("z_offset_huge", {"z_offset": 1e9}, "z_offset", r)
    settings("arc_tolerance_zero", {"arc_tolerance": 0}, "arc_tolerance", r)
    u = "unknown / missing key"
    settings("unknown_top", {"speed": 3}, "speed", u)
    settings("unknown_nested", {"gcode": {"arc": "g2g3"}}, "gcode.arc", u)
    settings("base_unknown", {"base": "nope"}, "base", u)
    settings("base_number", {"base": 3}, "base", u)
    settings("e_mode_bad", {"gcode": {"e_mode": "both"}}, "gcode.e_mode", u)
    settings("feedstock_kind_bad", {"feedstock": {"kind": "paste"}}, "feedstock.kind", u)
    syn = "syntax / encoding"
    settings("top_list", "- 1\n", "settings", syn)
    settings("unclosed", "gcode: {start: x\n", "cannot parse", syn)
    add("settings", "latin1.yaml", "name: caf\xe9\n".encode("latin-1"), EXPORT_SETTINGS, "UTF-8", syn)
    settings("dup_key", "layers: 2\nlayers: 3\n", "layers", "duplicate key")
    settings("dup_nested", "gcode:\n  e_mode: relative\n  e_mode: absolute\n", "e_mode", "duplicate key")


def build_studies() -> None:
    r = "out of range"
    study("seeds_billion", {"seeds": 1_000_000_000}, "seeds", r)
    study("seeds_zero", {"seeds": 0}, "seeds", r)
    study("seeds_negative", {"seeds": -1}, "seeds", r)
    study("seed_start_negative", {"seed_start": -1}, "seed_start", r)
    study("seed_start_2_64", {"seed_start": 2**64}, "seed_start", r)
    study("seed_start_overflow", {"seed_start": 2**64 - 1}, "seed_start", r)
    study("sweep_seeds_billion", {}, "sweeps[0].seeds", r, sweep={"seeds": 1_000_000_000})
    study("repetitions_zero", {}, "sweeps[0].repetitions", r, sweep={"repetitions": 0})
    study("repetitions_million", {}, "sweeps[0].repetitions", r, sweep={"repetitions": 10**6})
    study("count_negative", {}, "sweeps[0].counts[0]", r, sweep={"counts": [-1]})
    study("count_huge", {}, "sweeps[0].counts[0]", r, sweep={"counts": [10**7]})
    study("time_limit_zero", {"time_limit": 0}, "time_limit", r)
    study("near_success_one", {}, "near_success", r, sweep={"counts": {"near_success": 1, "of": "x"}})
    study(
        "too_many_trials",
        {"seeds": 100_000},
        "seeds",
        "too big / too deep",
        sweep={
            "counts": list(range(4, 14)),
            "planners": [{"name": "astar", "grid": {"grid_size": [4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]}}],
        },
    )
    study("param_out_of_range", {}, "grid_size", r, sweep={"params": {"grid_size": -1}})
    b = "a bool as a number"
    study("seeds_bool", {"seeds": True}, "seeds", b)
    study("time_limit_bool", {"time_limit": True}, "time_limit", b)
    study("param_bool", {}, "sweeps[0].params.grid_size", b, sweep={"params": {"grid_size": True}})
    study("count_bool", {}, "sweeps[0].counts[0]", b, sweep={"counts": [True]})
    study("grid_bool", {}, "sweeps[0].grid.grid_size[0]", b, sweep={"grid": {"grid_size": [False]}})
    study("seed_start_float", {"seed_start": 1.5}, "seed_start", "wrong type / shape")
    t = "wrong type / shape"
    study("top_list", "- 1\n", "study", t)
    study("sweeps_empty", {"sweeps": []}, "sweeps", t)
    study("name_pattern", {"name": "bad name!"}, "name", t)
    study("planners_str", {}, "sweeps[0].planners", t, sweep={"planners": "astar"})
    study(
        "counts_and_cases",
        {},
        "sweeps[0]",
        t,
        sweep={"cases": [{"structure": "open", "arrangement": "random", "count": 3}]},
    )
    study("counts_empty", {}, "sweeps[0]", t, sweep={"counts": []})
    study("grid_empty", {}, "grid.grid_size", t, sweep={"grid": {"grid_size": []}})
    study("structure_bad", {}, "sweeps[0].structures[0]", t, sweep={"structures": ["triangle"]})
    u = "unknown / missing key"
    study("planner_unknown", {}, "sweeps[0].planners[0]", u, sweep={"planners": ["rrtx"]})
    study("param_unknown", {}, "sweeps[0].params.gridsize", u, sweep={"params": {"gridsize": 3}})
    study("x_unknown", {}, "sweeps[0].x", u, sweep={"x": "speed"})
    study("oracle_unknown", {"oracle": "magic"}, "oracle", u)
    study("unknown_key", {"seed": 3}, "seed", u)
    study(
        "derived_unknown_sweep",
        {},
        "sweeps[0].counts.of",
        u,
        sweep={"counts": {"near_success": 0.5, "of": "nope"}},
    )
    study(
        "duplicate_sweep",
        {"sweeps": [STUDY_BASE["sweeps"][0], STUDY_BASE["sweeps"][0]]},
        "sweeps[1].name",
        u,
    )
    study("missing_sweeps", {"sweeps": None}, "sweeps", u)
    study("dup_key", _dump(STUDY_BASE) + "seeds: 3\n", "seeds", "duplicate key")
    add("studies", "latin1.yaml", "name: caf\xe9\n".encode("latin-1"), STUDY, "UTF-8", "syntax / encoding")
    study("unclosed", "name: [bad\n", "cannot parse", "syntax / encoding")


def build_toolpaths(good: dict[str, Any]) -> None:
    def mut(path: list[Any], value: Any) -> dict[str, Any]:
        data = json.loads(json.dumps(good))
        d = data
        for k in path[:-1]:
            d = d[k]
        if value is _DELETE:
            del d[path[-1]]
        else:
            d[path[-1]] = value
        return data

    syn = "syntax / encoding"
    toolpath("not_json", "this is not json", "cannot parse", syn)
    toolpath("empty", "", "cannot parse", syn)
    toolpath("truncated", json.dumps(good)[:200], "cannot parse", syn)
    toolpath("latin1", '{"format": "caf\xe9"}'.encode("latin-1"), "UTF-8", syn)
    toolpath("top_list", [1, 2], "toolpath", syn)
    t = "wrong type / shape"
    toolpath("format_wrong", mut(["format"], "beadpath-toolpath/99"), "format", t)
    toolpath("format_missing", mut(["format"], _DELETE), "format", t)
    toolpath("legs_missing", mut(["legs"], _DELETE), "legs", t)
    toolpath("legs_dict", mut(["legs"], {}), "legs", t)
    toolpath("leg_not_object", mut(["legs", 0], 3), "legs[0]", t)
    toolpath("leg_status_missing", mut(["legs", 0, "status"], _DELETE), "legs[0].status", t)
    toolpath("seed_str", mut(["seed"], "a"), "seed", t)
    toolpath("seed_bool", mut(["seed"], True), "seed", t)
    toolpath("points_bad", mut(["legs", 0, "points"], [[1, "a"]]), "legs[0].points[0]", t)
    toolpath("start_three", mut(["legs", 0, "start"], [1, 2, 3]), "legs[0].start", t)
    toolpath("metric_str", mut(["metrics", "length"], "long"), "metrics.length", t)
    toolpath("metric_bool", mut(["legs", 0, "metrics", "length"], True), "legs[0].metrics.length", t)
    toolpath("scene_missing", mut(["scene"], _DELETE), "scene", t)
    toolpath("scene_bool_bead", mut(["scene", "bead_width"], True), "bead_width", t)
    toolpath("runtime_str", mut(["legs", 0, "runtime_s"], "fast"), "legs[0].runtime_s", t)
    g = "bad geometry"
    el = good["legs"][0]["elements"][0]
    toolpath(
        "element_null", mut(["legs", 0, "elements", 0], {**el, "start": [None, 1]}), "legs[0].elements[0]", g
    )
    toolpath(
        "element_kind", mut(["legs", 0, "elements", 0], {**el, "type": "spline"}), "legs[0].elements[0]", g
    )
    toolpath("element_short", mut(["legs", 0, "elements", 0], {**el, "end": [7]}), "legs[0].elements[0]", g)
    toolpath(
        "element_off_start",
        mut(["legs", 0, "elements", 0], {**el, "start": [105.0, 100.0]}),
        "legs[0].elements[0]",
        g,
    )
    toolpath(
        "element_gap_end",
        mut(["legs", 0, "elements", 0], {**el, "end": [690.0, 700.0]}),
        "legs[0].elements[0]",
        g,
    )
    toolpath(
        "element_outside",
        mut(
            ["legs", 0, "elements"],
            [
                {"type": "line", "start": [100.0, 100.0], "end": [900.0, 100.0]},
                {"type": "line", "start": [900.0, 100.0], "end": [700.0, 700.0]},
            ],
        ),
        "legs[0].elements[0]",
        g,
    )
    toolpath("leg_index", mut(["legs", 0, "index"], 3), "legs[0].index", g)
    toolpath("legs_extra", mut(["legs"], good["legs"] * 2), "legs", g)
    toolpath(
        "through_obstacle",
        mut(["scene", "obstacles", "circles"], [[400.0, 400.0, 50.0]]),
        "legs[0].elements[0]",
        g,
    )


_DELETE = object()


def build_programs() -> None:
    syn = "syntax / encoding"
    program("latin1.gcode", "G1 X1 Y1 ; caf\xe9\n".encode("latin-1"), "latin1.gcode", syn)
    program("binary.gcode", b"\x00\x01\x02\xff\xfe", "binary.gcode", syn)
    program("junk_word.gcode", "G21\nG90\nG1 X10 Y10 #$%\n", "junk_word.gcode:3", syn)
    program("axis_no_value.gcode", "G21\nG90\nG1 X10 Y10\nG1 X Y20\n", "axis_no_value.gcode:4", syn)
    program(
        "arc_off_circle.gcode", "G21\nG90\nG1 X100 Y100\nG2 X200 Y100 I10 J0\n", "arc_off_circle.gcode:4", syn
    )
    program("arc_r_small.gcode", "G21\nG90\nG1 X100 Y100\nG2 X300 Y100 R5\n", "arc_r_small.gcode:4", syn)
    program("empty.csv", "", "empty.csv", syn)
    program("points_bad_json.json", "{not json", "points_bad_json.json", syn)
    program("points_no_list.json", '{"pts": []}', "points_no_list.json", syn)
    program("rapid_no_proc.mod", "MODULE M\nENDMODULE\n", "rapid_no_proc.mod", syn)
    program(
        "rapid_no_semicolon.mod",
        "MODULE M\nPROC main()\n  MoveL p1, v100, fine, tool0\nENDPROC\nENDMODULE\n",
        "rapid_no_semicolon.mod",
        syn,
    )
    program(
        "rapid_unknown_target.mod",
        "MODULE M\nPROC main()\n  MoveL nowhere, v100, fine, tool0;\nENDPROC\nENDMODULE\n",
        "rapid_unknown_target.mod:3",
        syn,
    )
    program("krl_no_def.src", "; nothing\n", "krl_no_def.src", syn)
    program("krl_unknown_pos.src", "DEF p()\n  LIN nowhere\nEND\n", "krl_unknown_pos.src:2", syn)
    program("unknown_suffix.xyz", "G1 X1\n", "--format", syn)
    o = "bad option"
    program("ok_tolerance_nan.gcode", "G21\nG90\n", "--tolerance", o, ["--tolerance", "nan"])
    program("ok_tolerance_negative.gcode", "G21\nG90\n", "--tolerance", o, ["--tolerance", "-1"])
    program("ok_tolerance_huge.gcode", "G21\nG90\n", "--tolerance", o, ["--tolerance", "1e9"])
    program("ok_path_tolerance_nan.gcode", "G21\nG90\n", "--path-tolerance", o, ["--path-tolerance", "nan"])
    program("ok_format_bad.gcode", "G21\nG90\n", "format", o, ["--format", "step"])


def build_options() -> None:
    o = "bad option"
    for name, extra, field in [
        ("plan_resolution_tiny", ["--planner", "tangent", "--resolution", "1e-9"], "resolution"),
        ("plan_resolution_zero", ["--resolution", "0"], "resolution"),
        ("plan_resolution_nan", ["--resolution", "nan"], "resolution"),
        ("plan_time_limit_zero", ["--time-limit", "0"], "time_limit"),
        ("plan_time_limit_nan", ["--time-limit", "nan"], "time_limit"),
        ("plan_seed_negative", ["--seed", "-1"], "--seed"),
        ("plan_seed_2_64", ["--seed", str(2**64)], "--seed"),
        ("plan_param_str", ["--param", "grid_size=a"], "grid_size"),
        ("plan_param_no_eq", ["--param", "grid_size"], "--param"),
        ("plan_param_unknown", ["--param", "gridsize=3"], "gridsize"),
        ("plan_planner_unknown", ["--planner", "rrtx"], "rrtx"),
        ("plan_smooth_bad", ["--smooth", "zigzag"], "smooth"),
        ("plan_fillet_zero", ["--smooth", "fillet", "--fillet-radius", "0"], "fillet_radius"),
        ("plan_n_sample_huge", ["--planner", "prm", "--param", "n_sample=1e12"], "n_sample"),
    ]:
        option(name, ["plan", "{scene}", "--out", "{out}", "--no-plot", *extra], field, o)
    option("plan_missing_scene", ["plan", "{out}/nope.yaml", "--out", "{out}"], "nope.yaml", o)
    study_ok = ["study", "run", "{study}", "--out", "{out}", "--no-progress", "--no-report"]
    option("study_workers_negative", [*study_ok, "-j", "-1"], "workers", o)
    option("study_workers_zero", [*study_ok, "-j", "0"], "workers", o)
    option("study_executor_bad", [*study_ok, "--executor", "threads"], "executor", o)
    option("study_dask_workers_zero", [*study_ok, "--dask-workers", "0"], "dask_workers", o)
    option("study_seeds_huge", [*study_ok, "--seeds", "1000000000"], "--seeds", o)
    option("study_scheduler_bad", [*study_ok, "--scheduler", "http://[bad"], "--scheduler", o)
    option("scene_paper_count", ["scene", "paper", "--count", "-1"], "--count", o)
    option("scene_paper_seed", ["scene", "paper", "--seed", str(2**64)], "--seed", o)
    option("scene_paper_structure", ["scene", "paper", "--structure", "triangle"], "structure", o)
    option(
        "export_format_bad",
        ["export", "{toolpath}", "--format", "step", "--output", "{out}/x"],
        "--format",
        o,
    )
    option(
        "export_settings_missing",
        ["export", "{toolpath}", "--settings", "{out}/none.yaml", "--output", "{out}/x"],
        "none.yaml",
        o,
    )
    option("verify_scene_missing", ["verify", "{toolpath}", "--scene", "{out}/none.yaml"], "none.yaml", o)


def _laz(chunks: int, version: int = 0) -> bytes:
    """A LAZ of 20 points (laspy, lazrs) whose chunk table says ``version`` and ``chunks``."""
    import struct
    import tempfile

    import laspy
    import numpy as np

    header = laspy.LasHeader(point_format=0, version="1.2")
    header.scales, header.offsets = np.array([0.001] * 3), np.zeros(3)
    las = laspy.LasData(header)
    las.x, las.y, las.z = np.linspace(0, 1, 20), np.linspace(0, 2, 20), np.zeros(20)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scan.laz"
        las.write(path)
        data = bytearray(path.read_bytes())
    to_points = struct.unpack_from("<I", data, 96)[0]
    table = struct.unpack_from("<q", data, to_points)[0]
    struct.pack_into("<II", data, table, version, chunks)
    return bytes(data)


def _print_toolpath() -> dict[str, Any]:
    """The toolpath.json of a small print (two layers of one square): ``base/print-toolpath.json``,
    planned once and kept (so that the corpus files stay the same)."""
    import subprocess
    import sys
    import tempfile

    kept = HERE / "base" / "print-toolpath.json"
    if kept.exists():
        return json.loads(kept.read_text(encoding="utf-8"))

    scene = {
        "workspace": {"width": 400, "height": 400},
        "bead_width": 20,
        "structures": [{"kind": "closed", "vertices": [[100, 100], [300, 100], [300, 300], [100, 300]]}],
        "print": {"layers": 2, "layer_height": 10},
    }
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "print.yaml").write_text(_dump(scene), encoding="utf-8")
        cmd = [sys.executable, "-m", "beadpath.cli", "plan", str(Path(tmp) / "print.yaml"), "--out", tmp]
        subprocess.run([*cmd, "--planner", "tangent", "--no-plot"], check=True, capture_output=True)
        kept.write_text((Path(tmp) / "toolpath.json").read_text(encoding="utf-8"), encoding="utf-8")
    return json.loads(kept.read_text(encoding="utf-8"))


def build_fuzzed() -> None:
    """The findings of ``benchmarks/fuzz_inputs.py``, one case each (reduced by hand)."""
    f = "found by fuzzing"
    # lazrs allocated the chunk table's count first: 4e9 chunks, 64 GB, an abort
    site("laz_chunk_count.laz", _laz(0xF000_0000), "number_of_chunks", f)
    site("laz_chunk_version.laz", _laz(1, version=0xF8E6_C40B), "chunk_table_version", f)
    # the library's message quoted a 5,000-character entity name whole
    ifc = (
        "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition [DesignTransferView]'),'2;1');\n"
        "FILE_NAME('a.ifc','2024-01-01T00:00:00',(''),(''),'','','');\nFILE_SCHEMA(('IFC4'));\nENDSEC;\n"
        f"DATA;\n#1=IF{'X' * 5000}CBEAM('0001',$,$,$,$,$,$,$,$);\nENDSEC;\nEND-ISO-10303-21;\n"
    )
    site("ifc_long_entity.ifc", ifc, "invalid entity = corrupt", f)
    # an origin of 3,000 numbers quoted whole
    origin = ", ".join(["1.5"] * 3000)
    site(
        "ros_long_origin.yaml",
        f"image: map.pgm\nresolution: 0.05\norigin: [{origin}]\nnegate: 0\n",
        "origin",
        f,
    )
    # the off-path check sampled a 1e11 mm move every 0.05 mm: 16 TB asked of numpy
    huge = "G21\nG90\nM83\nG0 X100 Y100 Z10\nG1 X100 Y1e11 E1 F1000\n"
    program("huge_move.gcode", huge, "at least 1e+11", f, ["--toolpath", "{toolpath}"], exit_code=1)
    # X 1e308: distances overflowed to inf - inf = nan, and the nearest obstacle's index with them
    far = "G21\nG90\nM83\nG0 X100 Y100 Z10\nG1 X1e308 Y100 E1 F1000\n"
    program("x_1e308.gcode", far, "x_1e308.gcode:5: invalid move", f)
    # a cell of 5,000 characters quoted whole in the reader's message
    long_cell = (
        "x,y,z,speed,extrude,layer,leg\n100.0,100.0,10.0,120.0,0,0,-1\n" + "x" * 5000 + ",1,1,1,1,0,0\n"
    )
    program("csv_long_cell.csv", long_cell, "csv_long_cell.csv:3", f)
    # Z 1e23 made a layer number of 23 digits: OverflowError in numpy
    rows = [
        "100.0,100.0,10.0,120.0,0,0,-1",
        "400.0,420.0,99999999999999999999999,40.0,1,0,0",
        "700.0,700.0,10.0,40.0,1,0,0",
        "700.0,700.0,20.0,120.0,0,1,-1",
        "100.0,100.0,20.0,120.0,0,1,-1",
        "400.0,420.0,20.0,40.0,1,1,1",
    ]
    csv = "x,y,z,speed,extrude,layer,leg\n" + "".join(r + "\n" for r in rows)
    program("csv_z_1e23.csv", csv, "layer 100000", f, ["--allow-unchecked", "--by-layer"], exit_code=1)
    # view read a toolpath without export's checks: "KeyError: 'goal'"
    good = json.loads((HERE / "base" / "toolpath.json").read_text(encoding="utf-8"))
    del good["legs"][0]["goal"]
    add("toolpaths", "view_goal_missing.json", json.dumps(good), VIEW, "legs[0].goal", f)
    api("import_file_unknown_format", "InvalidInputError", "path", f)
    # ezdxf's message quoted a 5,000-character line whole
    long_line = "0\nSECTION\n2\nENTITIES\n" + "x" * 5000 + " 3\nLINE\n0\nENDSEC\n0\nEOF\n"
    site("dxf_long_line.dxf", long_line, "not readable DXF", f)
    # a key of 5,000 characters named whole in the field path (an online stdin line's too)
    scene_text("long_key.json", json.dumps({**SCENE, "x" * 5000: 1}), "unknown key", f)
    # every one of 500 bad items listed in one message
    study("many_bad_planners", {}, "more", f, sweep={"planners": [[1.5, 2.5, 3.5]] * 500})
    generated("scene_many_bad_circles", "many_bad_circles_json", PLAN, "more", f)
    # an optional key of the wrong type: "AttributeError: 'str' object has no attribute 'get'"
    good = json.loads((HERE / "base" / "toolpath.json").read_text(encoding="utf-8"))
    toolpath("smooth_str", {**good, "smooth": "'"}, "invalid smooth = ", f)
    bad = json.loads(json.dumps(good))
    bad["legs"][0]["smooth_s"] = "0x10"
    toolpath("smooth_s_str", bad, "invalid legs[0].smooth_s = ", f)
    printed = json.loads(json.dumps(_print_toolpath()))
    printed["plans"][0]["legs"][0]["smooth_s"] = [1.5]
    toolpath("print_smooth_s_list", printed, "plans[0].legs[0].smooth_s", f)
    # an element that is not an object: view's traceback when it drew the leg
    bad = json.loads(json.dumps(good))
    bad["legs"][0]["elements"][0] = -1
    add("toolpaths", "view_element_int.json", json.dumps(bad), VIEW, "invalid legs[0].elements[0] = -1", f)
    # a block of lines repeated: every move met every copy, a report (and work) of n^2
    generated("program_repeated_block", "repeated_gcode_block", VERIFY, "maybe more", f, exit_code=1)
    by_layer = [*VERIFY, "--by-layer", "--layer-height", "10", "--allow-unchecked"]
    generated("program_piled_moves", "piled_gcode_moves", by_layer, "invalid moves = ", f)


def build_generated() -> None:
    big = "too big / too deep"  # also too much work
    generated("scene_alias_bomb", "alias_bomb_scene", PLAN, "nodes", big)
    generated("settings_alias_bomb", "alias_bomb_settings", EXPORT_SETTINGS, "nodes", big)
    generated("study_alias_bomb", "alias_bomb_study", STUDY, "nodes", big)
    generated("scene_million_circles_yaml", "million_circles_yaml", PLAN, "scene file", big)
    generated("scene_many_circles_nodes", "many_circles_yaml_nodes", PLAN, "nodes", big)
    generated("scene_deep_yaml", "deep_yaml", PLAN, "scene", big)
    generated("scene_deep_yaml_block", "deep_yaml_block", PLAN, "nesting", big)
    generated("scene_deep_json", "deep_json", PLAN, "nest", big)
    generated("toolpath_deep_json", "deep_json", EXPORT, "nest", big)
    generated("scene_many_vertices_json", "many_vertices_json", PLAN, "structure.vertices", big)
    generated("scene_too_many_circles_json", "too_many_circles_json", PLAN, "obstacles.circles", big)
    generated("program_huge_gcode_line", "huge_gcode_line", VERIFY, "huge.gcode", big)


def build_api() -> None:
    a = "API argument"
    for name, error, field in [
        ("plan_planner_int", "InvalidInputError", "planner"),
        ("plan_scene_list", "InvalidInputError", "scene"),
        ("plan_scene_dict", "InvalidInputError", "scene"),
        ("plan_seed_negative", "InvalidInputError", "seed"),
        ("plan_seed_2_64", "InvalidInputError", "seed"),
        ("plan_seed_float", "InvalidInputError", "seed"),
        ("plan_seed_bool", "InvalidInputError", "seed"),
        ("plan_grid_size_str", "InvalidInputError", "grid_size"),
        ("plan_grid_size_bool", "InvalidInputError", "grid_size"),
        ("plan_grid_size_list", "InvalidInputError", "grid_size"),
        ("plan_resolution_tiny", "ResourceLimitError", "resolution"),
        ("plan_resolution_str", "InvalidInputError", "resolution"),
        ("plan_time_limit_negative", "InvalidInputError", "time_limit"),
        ("plan_smooth_int", "InvalidInputError", "smooth"),
        ("plan_fillet_str", "InvalidInputError", "fillet_radius"),
        ("plan_unknown_planner", "UnknownPlannerError", "planner"),
        ("plan_prm_huge_n_sample", "InvalidInputError", "n_sample"),
        ("grid_path_float_cells", "InvalidInputError", "start"),
        ("grid_path_str_cell", "InvalidInputError", "start"),
        ("grid_path_three_cell", "InvalidInputError", "goal"),
        ("grid_path_bool_cell", "InvalidInputError", "start"),
        ("grid_path_huge_cell", "InvalidInputError", "start"),
        ("grid_path_negative_cell", "InvalidInputError", "goal"),
        ("grid_path_float_dtype", "InvalidInputError", "occupancy"),
        ("grid_path_object_dtype", "InvalidInputError", "occupancy"),
        ("grid_path_str_array", "InvalidInputError", "occupancy"),
        ("grid_path_3d", "InvalidInputError", "occupancy"),
        ("grid_path_1d", "InvalidInputError", "occupancy"),
        ("grid_path_empty", "InvalidInputError", "occupancy"),
        ("grid_path_ragged", "InvalidInputError", "occupancy"),
        ("grid_path_huge", "ResourceLimitError", "occupancy"),
        ("grid_path_planner_int", "InvalidInputError", "planner"),
        ("grid_map_huge", "ResourceLimitError", "occupancy"),
        ("grid_map_complex", "InvalidInputError", "occupancy"),
        ("grid_map_path_cell", "InvalidInputError", "start"),
        ("env_width_str", "InvalidInputError", "width"),
        ("env_clearance_bool", "InvalidInputError", "clearance"),
        ("env_circles_shape", "InvalidInputError", "obstacles.circles"),
        ("env_circles_dtype", "InvalidInputError", "obstacles.circles"),
        ("env_polygon_shape", "InvalidInputError", "obstacles.polygons[0]"),
        ("env_polygons_str", "InvalidInputError", "obstacles.polygons"),
        ("env_point_clear_str", "InvalidInputError", "x"),
        ("env_arc_distance_none", "InvalidInputError", "r"),
        ("scene_paper_seed_negative", "InvalidInputError", "seed"),
        ("scene_paper_seed_2_64", "InvalidInputError", "seed"),
        ("scene_paper_count_str", "InvalidInputError", "count"),
        ("scene_paper_count_huge", "InvalidInputError", "count"),
        ("scene_paper_structure", "InvalidInputError", "structure"),
        ("scene_from_dict_list", "SceneError", "scene"),
        ("scene_from_dict_bool", "SceneError", "bead_width"),
        ("scene_polygon_after_circles", "InvalidInputError", "obstacles.polygons[0]"),
        ("env_polygon_after_circles", "InvalidInputError", "obstacles.polygons[0]"),
        ("scene_too_many_vertices", "SceneError", "structure.vertices"),
        ("random_circles_count_str", "InvalidInputError", "count"),
        ("random_circles_count_huge", "InvalidInputError", "count"),
        ("random_circles_width_str", "InvalidInputError", "width"),
        ("random_circles_seed_float", "InvalidInputError", "seed"),
        ("periodic_spacing_tiny", "ResourceLimitError", "spacing"),
        ("periodic_rows_huge", "ResourceLimitError", "rows"),
        ("settings_from_dict_list", "SettingsError", "settings"),
        ("settings_from_dict_bool", "SettingsError", "layers"),
        ("parse_config_list", "StudyConfigError", "study"),
        ("parse_config_seeds", "StudyConfigError", "seeds"),
        ("with_seeds_huge", "StudyConfigError", "seeds"),
        ("load_toolpath_missing", "InvalidInputError", "toolpath path"),
    ]:
        api(name, error, field, a)


def main() -> None:
    """Write every case file, ``base/`` and ``cases.yaml``."""
    import subprocess
    import sys
    import tempfile

    (HERE / "base").mkdir(exist_ok=True)
    (HERE / "base" / "scene.yaml").write_text(_dump(SCENE), encoding="utf-8")
    (HERE / "base" / "study.yaml").write_text(_dump(STUDY_BASE), encoding="utf-8")
    good_path = HERE / "base" / "toolpath.json"
    if not good_path.exists():  # planned once; kept, so the corpus files stay the same
        with tempfile.TemporaryDirectory() as tmp:
            cmd = [sys.executable, "-m", "beadpath.cli", "plan", str(HERE / "base" / "scene.yaml")]
            cmd += ["--out", tmp, "--planner", "tangent", "--no-plot"]
            subprocess.run(cmd, check=True, capture_output=True)
            good_path.write_text((Path(tmp) / "toolpath.json").read_text(encoding="utf-8"), encoding="utf-8")
    good = json.loads(good_path.read_text(encoding="utf-8"))
    build_scenes()
    build_settings()
    build_studies()
    build_toolpaths(good)
    build_programs()
    build_options()
    build_generated()
    build_api()
    build_fuzzed()
    ids = [c["id"] for c in cases]
    dupes = {i for i in ids if ids.count(i) > 1}
    if dupes:
        raise SystemExit(f"repeated case ids: {sorted(dupes)}")
    head = "# The malformed-input corpus (written by make_corpus.py; see tests/test_corpus.py).\n"
    (HERE / "cases.yaml").write_text(
        head + yaml.safe_dump(cases, sort_keys=False, width=120), encoding="utf-8"
    )
    docs = HERE.parents[1] / "docs" / "reliability.md"
    text = docs.read_text(encoding="utf-8")
    start, end = text.index(TABLE_START) + len(TABLE_START), text.index(TABLE_END)
    docs.write_text(text[:start] + "\n" + render_table(cases) + text[end:], encoding="utf-8")
    print(f"{len(cases)} cases")


#: The markers of the corpus table in ``docs/reliability.md``.
TABLE_START, TABLE_END = "<!-- corpus table: make_corpus.py -->", "<!-- end of corpus table -->"


def render_table(rows: list[dict[str, Any]]) -> str:
    """The Markdown table of the cases: one row per class, one column per input."""
    kinds = list(dict.fromkeys(c["id"].split("/")[0] for c in rows))
    classes = list(dict.fromkeys(c["class"] for c in rows))
    count = {(k, c): 0 for k in kinds for c in classes}
    for c in rows:
        count[(c["id"].split("/")[0], c["class"])] += 1
    lines = [
        "| class | cases | " + " | ".join(kinds) + " |",
        "|---|---:|" + "---:|" * len(kinds),
    ]
    for klass in classes:
        cells = " | ".join(str(count[(k, klass)] or "") for k in kinds)
        lines.append(f"| {klass} | {sum(count[(k, klass)] for k in kinds)} | {cells} |")
    totals = " | ".join(str(sum(count[(k, c)] for c in classes)) for k in kinds)
    lines.append(f"| **all** | {len(rows)} | {totals} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
