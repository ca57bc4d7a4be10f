"""The malformed-input corpus (issue 14, parts 3 and 10): every case of
``tests/corpus/cases.yaml`` gives a clear error naming the field, never a traceback, a
crash or a hang.

CLI cases run through one runner subprocess (``tests/corpus/driver.py``) with a timeout
per case: exit code 2, no ``Traceback`` in stderr, the message's substring present and
stderr at most ``LONGEST_MESSAGE`` characters (or, for a program verify must reject,
exit 1 and the violation on stdout). API
cases call ``CALLS[name]``: the exception class and its ``.field``. Big inputs are
generated here at run time (``GENERATORS``), never committed.
"""

from __future__ import annotations

import json
import queue
import re
import subprocess
import sys
import threading
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

import beadpath as bp
import numpy as np
import pytest
import yaml
from beadpath import errors, generate
from beadpath.export.settings import settings_from_dict
from beadpath.export.validate import load_toolpath
from beadpath.io import import_file
from beadpath.scene import MAX_STRUCTURE_VERTICES, Scene
from beadpath.study.config import load_config, parse_config

CORPUS = Path(__file__).parent / "corpus"
CASES: list[dict[str, Any]] = yaml.safe_load((CORPUS / "cases.yaml").read_text(encoding="utf-8"))
#: Seconds a case may take before it counts as a hang.
TIMEOUT = 20.0
#: Most characters of a bad input's stderr: longer, it quotes what the input made long.
LONGEST_MESSAGE = 3000

# --------------------------------------------------------------------------- generated inputs


def _bomb(levels: int = 9) -> str:
    """A YAML alias bomb: ``levels`` anchors of 9 aliases each (9^levels nodes expanded)."""
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


def _circles_yaml(n: int, spaced: bool = False) -> str:
    form = "[{}.25, {}.5, 0.0], " if spaced else "[{},{},0],"
    body = "".join(form.format(i % 797 + 1, i % 793 + 1) for i in range(n)).rstrip(", ")
    return (CORPUS / "base" / "scene.yaml").read_text(encoding="utf-8").split("obstacles:")[0] + (
        f"obstacles: {{circles: [{body}]}}\n"
    )


def _scene_json(**over: Any) -> str:
    data = yaml.safe_load((CORPUS / "base" / "scene.yaml").read_text(encoding="utf-8")) | over
    return json.dumps({k: v for k, v in data.items() if v != {}})


def _piled(n: int) -> str:
    """A program that prints the same move ``n`` times (a block of lines repeated)."""
    return "G21\nG90\nM83\nG0 X100 Y100 Z10\n" + "G1 X700 Y700 E1 F1000\nG0 X100 Y100\n" * n


# 1,000,001 circles (one over the limit) as the JSON text of an obstacles key
_CIRCLES_JSON = '"obstacles": {"circles": [' + ",".join(["[1, 2, 0]"] * 1_000_001) + "]}"

GENERATORS: dict[str, tuple[str, Callable[[], str]]] = {
    "alias_bomb_scene": (
        "bomb.yaml",
        lambda: "meta:\n" + "".join("  " + ln + "\n" for ln in _bomb().splitlines()),
    ),
    "alias_bomb_settings": ("bomb.yaml", _bomb),
    "alias_bomb_study": ("bomb.yaml", _bomb),
    "million_circles_yaml": ("million.yaml", lambda: _circles_yaml(1_000_000, spaced=True)),
    "many_circles_yaml_nodes": ("many.yaml", lambda: _circles_yaml(100_000)),
    "deep_yaml": ("deep.yaml", lambda: "a: " + "[" * 100_000 + "]" * 100_000 + "\n"),
    "deep_yaml_block": (
        "deep.yaml",
        lambda: "".join("  " * i + "a:\n" for i in range(100)) + "  " * 100 + "1\n",
    ),
    "deep_json": ("deep.json", lambda: "[" * 100_000 + "]" * 100_000),
    "many_vertices_json": (
        "verts.json",
        lambda: _scene_json(
            structure={
                "kind": "open",
                "vertices": [[1 + i % 700, 1 + i // 700] for i in range(MAX_STRUCTURE_VERTICES * 10)],
            }
        ),
    ),
    "too_many_circles_json": (
        "circles.json",
        lambda: _scene_json(obstacles={})[:-1] + ", " + _CIRCLES_JSON + "}",
    ),
    "huge_gcode_line": ("huge.gcode", lambda: "G21\nG1 X1 Y1 " + "Q" * 100_000 + "\n"),
    "many_bad_circles_json": ("circles.json", lambda: _scene_json(obstacles={"circles": [-1.5] * 5000})),
    "repeated_gcode_block": ("repeated.gcode", lambda: _piled(40)),
    "piled_gcode_moves": ("piled.gcode", lambda: _piled(3000)),
}

# --------------------------------------------------------------------------- API calls


def _scene() -> Scene:
    return Scene.paper("open", "periodic", 9)


_GRID = np.zeros((5, 5), bool)
_HUGE = np.broadcast_to(np.zeros((1, 1), bool), (40_000, 40_000))  # a view: nothing allocated
_ENV = bp.Environment(800, 800, 10, np.array([[400.0, 400.0, 5.0]]))
_BAD_POLYGON = {
    "workspace": {"width": 800, "height": 800},
    "structure": {"kind": "open", "vertices": [[100, 100], [700, 700]]},
    "obstacles": {"circles": [[10, 10, 1], [20, 20, 1]], "polygons": [[[300, 300], [340, 300], [300, 300]]]},
}
_STUDY = yaml.safe_load((CORPUS / "base" / "study.yaml").read_text(encoding="utf-8"))

CALLS: dict[str, Callable[[], Any]] = {
    "plan_planner_int": lambda: bp.plan(_scene(), planner=3),
    "plan_scene_list": lambda: bp.plan([1, 2]),
    "plan_scene_dict": lambda: bp.plan(_BAD_POLYGON),
    "plan_seed_negative": lambda: bp.plan(_scene(), seed=-1),
    "plan_seed_2_64": lambda: bp.plan(_scene(), seed=2**64),
    "plan_seed_float": lambda: bp.plan(_scene(), seed=1.5),
    "plan_seed_bool": lambda: bp.plan(_scene(), seed=True),
    "plan_grid_size_str": lambda: bp.plan(_scene(), grid_size="a"),
    "plan_grid_size_bool": lambda: bp.plan(_scene(), grid_size=True),
    "plan_grid_size_list": lambda: bp.plan(_scene(), grid_size=[1]),
    "plan_resolution_tiny": lambda: bp.plan(_scene(), "tangent", resolution=1e-9),
    "plan_resolution_str": lambda: bp.plan(_scene(), resolution="x"),
    "plan_time_limit_negative": lambda: bp.plan(_scene(), time_limit=-1),
    "plan_smooth_int": lambda: bp.plan(_scene(), smooth=3),
    "plan_fillet_str": lambda: bp.plan(_scene(), smooth="fillet", fillet_radius="1"),
    "plan_unknown_planner": lambda: bp.plan(_scene(), "rrtx"),
    "plan_prm_huge_n_sample": lambda: bp.plan(_scene(), "prm", n_sample=1e12),
    "grid_path_float_cells": lambda: bp.grid_path(_GRID, (1.7, 2.9), (4, 4)),
    "grid_path_str_cell": lambda: bp.grid_path(_GRID, "ab", (4, 4)),
    "grid_path_three_cell": lambda: bp.grid_path(_GRID, (0, 0), (1, 2, 3)),
    "grid_path_bool_cell": lambda: bp.grid_path(_GRID, (True, 0), (4, 4)),
    "grid_path_huge_cell": lambda: bp.grid_path(_GRID, (2**70, 0), (4, 4)),
    "grid_path_negative_cell": lambda: bp.grid_path(_GRID, (0, 0), (-1, 4)),
    "grid_path_float_dtype": lambda: bp.grid_path(np.full((5, 5), 0.5), (0, 0), (4, 4)),
    "grid_path_object_dtype": lambda: bp.grid_path(np.array([[None, 1]]), (0, 0), (0, 1)),
    "grid_path_str_array": lambda: bp.grid_path(np.array([["a", "b"]]), (0, 0), (0, 1)),
    "grid_path_3d": lambda: bp.grid_path(np.zeros((2, 2, 2), bool), (0, 0), (1, 1)),
    "grid_path_1d": lambda: bp.grid_path(np.zeros(4, bool), (0, 0), (1, 1)),
    "grid_path_empty": lambda: bp.grid_path(np.zeros((0, 3), bool), (0, 0), (1, 1)),
    "grid_path_ragged": lambda: bp.grid_path([[0, 1], [0]], (0, 0), (1, 1)),
    "grid_path_huge": lambda: bp.grid_path(_HUGE, (0, 0), (1, 1)),
    "grid_path_planner_int": lambda: bp.grid_path(_GRID, (0, 0), (4, 4), planner=1),
    "grid_map_huge": lambda: bp.GridMap(_HUGE),
    "grid_map_complex": lambda: bp.GridMap(np.zeros((3, 3), complex)),
    "grid_map_path_cell": lambda: bp.GridMap(_GRID).path((0.5, 0), (4, 4)),
    "env_width_str": lambda: bp.Environment("a", 800, 10, []),
    "env_clearance_bool": lambda: bp.Environment(800, 800, True, []),
    "env_circles_shape": lambda: bp.Environment(800, 800, 10, np.zeros((3, 2))),
    "env_circles_dtype": lambda: bp.Environment(800, 800, 10, np.array([["a", "b", "c"]])),
    "env_polygon_shape": lambda: bp.Environment(800, 800, 10, [], [np.zeros((3, 3))]),
    "env_polygons_str": lambda: bp.Environment(800, 800, 10, [], "abc"),
    "env_point_clear_str": lambda: _ENV.point_clear("x", 1),
    "env_arc_distance_none": lambda: _ENV.arc_distance(1, 1, None, 0, 1),
    "scene_paper_seed_negative": lambda: Scene.paper("open", "random", 9, seed=-1),
    "scene_paper_seed_2_64": lambda: Scene.paper("open", "random", 9, seed=2**64),
    "scene_paper_count_str": lambda: Scene.paper("open", "random", "a"),
    "scene_paper_count_huge": lambda: Scene.paper("open", "random", 10**9),
    "scene_paper_structure": lambda: Scene.paper("triangle"),
    "scene_from_dict_list": lambda: Scene.from_dict([1]),
    "scene_from_dict_bool": lambda: Scene.from_dict({**_BAD_POLYGON, "obstacles": {}, "bead_width": True}),
    "scene_polygon_after_circles": lambda: bp.plan(Scene.from_dict(_BAD_POLYGON)),
    "env_polygon_after_circles": lambda: Scene.from_dict(_BAD_POLYGON).environment(),
    "scene_too_many_vertices": lambda: Scene.from_dict(
        {**_BAD_POLYGON, "obstacles": {}, "structure": {"kind": "open", "vertices": [[1, 1]] * 20_000}}
    ),
    "random_circles_count_str": lambda: generate.random_circles("a", 800, 800, 1),
    "random_circles_count_huge": lambda: generate.random_circles(10**12, 800, 800, 1),
    "random_circles_width_str": lambda: generate.random_circles(3, "wide", 800, 1),
    "random_circles_seed_float": lambda: generate.random_circles(3, 800, 800, 1.5),
    "periodic_spacing_tiny": lambda: generate.periodic_circles(800, 800, spacing=1e-6),
    "periodic_rows_huge": lambda: generate.periodic_circles(800, 800, rows=100_000, cols=100_000),
    "settings_from_dict_list": lambda: settings_from_dict([1]),
    "settings_from_dict_bool": lambda: settings_from_dict({"layers": True}),
    "parse_config_list": lambda: parse_config([1]),
    "parse_config_seeds": lambda: parse_config({**_STUDY, "seeds": 10**9}),
    "with_seeds_huge": lambda: parse_config(_STUDY).with_seeds(10**9),
    "load_toolpath_missing": lambda: load_toolpath(CORPUS / "no-such-toolpath.json"),
    "import_file_unknown_format": lambda: import_file(CORPUS / "base" / "study.yaml"),
}

# --------------------------------------------------------------------------- the runner


class Runner:
    """The driver subprocess, restarted after a case that killed or hung it."""

    def __init__(self) -> None:
        self.proc: subprocess.Popen[str] | None = None
        self.lines: queue.Queue[str] = queue.Queue()

    def _start(self) -> subprocess.Popen[str]:
        proc = subprocess.Popen(
            [sys.executable, str(CORPUS / "driver.py")],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
        )
        self.lines = queue.Queue()
        out = proc.stdout
        assert out is not None
        threading.Thread(
            target=lambda: [self.lines.put(x) for x in out] + [self.lines.put("")], daemon=True
        ).start()
        return proc

    def run(self, argv: list[str]) -> dict[str, Any]:
        """Run one command line: ``{"code", "stderr"}``; fails the test on a crash or a hang."""
        if self.proc is None or self.proc.poll() is not None:
            self.proc = self._start()
        assert self.proc.stdin is not None
        self.proc.stdin.write(json.dumps(argv) + "\n")
        self.proc.stdin.flush()
        try:
            line = self.lines.get(timeout=TIMEOUT)
        except queue.Empty:
            self.close()
            pytest.fail(f"hang: no answer within {TIMEOUT:g} s")
        if not line:
            code = self.proc.wait()
            self.proc = None
            pytest.fail(f"crash: the process ended with code {code}")
        return json.loads(line)

    def close(self) -> None:
        """Stop the subprocess."""
        if self.proc is not None:
            self.proc.kill()
            self.proc.wait()
            self.proc = None


@pytest.fixture(scope="module")
def runner():
    r = Runner()
    yield r
    r.close()


def _fill(argv: list[str], values: dict[str, str]) -> list[str]:
    return [re.sub(r"\{(\w+)\}", lambda m: values[m.group(1)], a) for a in argv]


CLI_CASES = [c for c in CASES if "cli" in c]
API_CASES = [c for c in CASES if "call" in c]


@pytest.mark.parametrize("case", CLI_CASES, ids=[c["id"] for c in CLI_CASES])
def test_cli_case(case: dict[str, Any], runner: Runner, tmp_path: Path) -> None:
    out = tmp_path / "out"
    if "generate" in case:
        name, make = GENERATORS[case["generate"]]
        file = tmp_path / name
        file.write_text(make(), encoding="utf-8")
    else:
        file = CORPUS / case.get("file", "base/scene.yaml")
    values = {
        "file": str(file),
        "out": str(out),
        "scene": str(CORPUS / "base" / "scene.yaml"),
        "study": str(CORPUS / "base" / "study.yaml"),
        "toolpath": str(CORPUS / "base" / "toolpath.json"),
    }
    got = runner.run(_fill(case["cli"], values))
    stderr = got["stderr"]
    assert "Traceback" not in stderr, stderr
    assert got["code"] == case["exit"], stderr
    if case["exit"] == 2:
        assert case["message"] in stderr, stderr
        assert len(stderr) <= LONGEST_MESSAGE, stderr[:500]
    else:  # a program checked (exit 1): the violation is in the report on stdout
        assert case["message"] in got["stdout"], got["stdout"][-2000:]


@pytest.mark.parametrize("case", API_CASES, ids=[c["id"] for c in API_CASES])
def test_api_case(case: dict[str, Any]) -> None:
    cls = getattr(errors, case["error"])
    with pytest.raises(errors.BeadpathError) as info:
        CALLS[case["call"]]()
    assert isinstance(info.value, cls), repr(info.value)
    assert info.value.field == case["field"], str(info.value)
    assert case["field"] in str(info.value)


def test_every_call_and_generator_has_a_case() -> None:
    assert {c["call"] for c in API_CASES} == set(CALLS)
    assert {c["generate"] for c in CASES if "generate" in c} == set(GENERATORS)


def test_corpus_size_and_docs_table() -> None:
    """At least 150 malformed inputs; the counts by class in docs/reliability.md match."""
    assert len(CASES) >= 150
    counts = Counter(c["class"] for c in CASES)
    doc = (Path(__file__).parents[1] / "docs" / "reliability.md").read_text(encoding="utf-8")
    for klass, n in counts.items():
        assert f"| {klass} | {n} |" in doc, klass
    assert f"| **all** | {len(CASES)} |" in doc


def test_duplicate_key_names_key_and_line(tmp_path: Path) -> None:
    p = tmp_path / "s.yaml"
    p.write_text(
        (CORPUS / "base" / "scene.yaml").read_text(encoding="utf-8") + "bead_width: 3\n", encoding="utf-8"
    )
    with pytest.raises(errors.SceneError) as info:
        Scene.load(p)
    assert info.value.field == "bead_width"
    line = len(p.read_text(encoding="utf-8").splitlines())
    assert f"s.yaml:{line}:" in str(info.value)


def test_study_of_a_billion_seeds_is_refused_before_expanding(tmp_path: Path) -> None:
    p = tmp_path / "study.yaml"
    p.write_text(yaml.safe_dump({**_STUDY, "seeds": 10**9}), encoding="utf-8")
    with pytest.raises(errors.StudyConfigError) as info:
        load_config(p)
    assert info.value.field == "seeds"


def test_prm_stops_at_its_time_limit_while_building_the_roadmap() -> None:
    # the roadmap (200000 samples) takes several seconds; the leg's limit is 0.2 s
    r = bp.plan(_scene(), "prm", n_sample=200_000, time_limit=0.2)
    assert r.legs[0].status == "failed"
    assert "time limit" in r.legs[0].reason
