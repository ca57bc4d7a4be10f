"""The command line: files written, exit codes 0 / 1 / 2, demo, planners, scene."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import beadpath as bp
import pytest
import yaml
from beadpath.cli import DEMO_CASES, PAPER_PLANNERS, app
from typer.testing import CliRunner

runner = CliRunner()
#: The grid planners' default node offsets (cell centres), in every resolved parameter set.
_CENTRES = {"node_offset_x": 0.5, "node_offset_y": 0.5}
#: astar's parameters beyond the grid's (no landmarks by default)
_ASTAR = {**_CENTRES, "landmarks": 0.0}
EXAMPLES = Path(__file__).parent.parent / "examples"


def _scene_file(tmp_path: Path, circles=(), vertices=((100, 100), (700, 700))) -> Path:
    p = tmp_path / "scene.yaml"
    p.write_text(
        yaml.safe_dump(
            {
                "workspace": {"width": 800, "height": 800},
                "structure": {"kind": "open", "vertices": [list(v) for v in vertices]},
                "obstacles": {"circles": [list(c) for c in circles]},
            }
        )
    )
    return p


def test_plan_writes_everything(tmp_path):
    out = tmp_path / "out"
    res = runner.invoke(
        app, ["plan", str(EXAMPLES / "paper-periodic-open-128.yaml"), "--planner", "astar",
              "--param", "grid_size=10", "--seed", "3", "--out", str(out)],
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    for name in ("toolpath.json", "toolpath.csv", "metrics.json", "plot.png", "plot.svg"):
        assert (out / name).stat().st_size > 0, name
    data = json.loads((out / "toolpath.json").read_text())
    assert {"status", "planner", "params", "metrics", "legs", "seed", "scene"} <= set(data)
    assert data["params"] == {"grid_size": 10.0, **_ASTAR} and data["seed"] == 3
    for leg in data["legs"]:
        assert {"status", "reason", "points", "elements", "metrics", "runtime_s"} <= set(leg)
    assert "rmse" in res.output and "astar" in res.output
    assert bp.PlanResult.load(out / "toolpath.json").status == "exact"


def test_plan_uses_scene_planner_defaults(tmp_path):
    res = runner.invoke(
        app, ["plan", str(EXAMPLES / "site-columns-and-walls.yaml"), "-o", str(tmp_path), "--no-plot"]
    )
    assert res.exit_code == 0, res.output
    data = json.loads((tmp_path / "toolpath.json").read_text())
    assert data["planner"] == "astar" and data["params"] == {"grid_size": 10.0, **_ASTAR}


def test_plan_exit_1_when_a_leg_has_no_path(tmp_path):
    scene = _scene_file(tmp_path, circles=[(105, 100, 0)])
    res = runner.invoke(app, ["plan", str(scene), "--out", str(tmp_path / "o")])
    assert res.exit_code == 1, res.output
    assert "vertex (100, 100)" in res.output
    assert (tmp_path / "o" / "toolpath.json").exists()


@pytest.mark.parametrize(
    ("args", "needles"),
    [
        (["--planner", "nope"], ["nope"]),
        (["--param", "grid_size=-1"], ["grid_size", "-1"]),
        (["--param", "grid_size"], ["--param", "key=value"]),
        (["--param", "grid_size=abc"], ["grid_size", "abc"]),
        (["--planner", "prm", "--param", "n_knn=0"], ["n_knn", "0"]),
        (["--param", "grid_size=0.01"], ["grid_size", "0.01"]),
        (["--seed", "minus"], ["seed"]),
    ],
)
def test_plan_exit_2_on_bad_input(tmp_path, args, needles):
    scene = _scene_file(tmp_path)
    res = runner.invoke(app, ["plan", str(scene), "--out", str(tmp_path / "o"), *args])
    assert res.exit_code == 2, res.output
    assert "Traceback" not in res.output
    for needle in needles:
        assert needle in res.output, (needle, res.output)


def test_plan_exit_2_on_bad_scene(tmp_path):
    scene = _scene_file(tmp_path, vertices=((100, 100), (900, 10)))
    res = runner.invoke(app, ["plan", str(scene), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert "structure.vertices[1]" in res.output and "(900, 10)" in res.output
    res = runner.invoke(app, ["plan", str(tmp_path / "missing.yaml")])
    assert res.exit_code == 2 and "missing.yaml" in res.output


def test_demo_runs_into_a_directory(tmp_path):
    res = runner.invoke(app, ["demo", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    names = [p.name for p in bp.planners() if p.name in PAPER_PLANNERS]
    assert names
    for case, *_ in DEMO_CASES:
        assert case in res.output
        for name in names:
            d = tmp_path / case / name
            assert (d / "toolpath.json").exists() and (d / "plot.png").exists(), d


def test_planners_lists_registry():
    res = runner.invoke(app, ["planners"])
    assert res.exit_code == 0
    for p in bp.planners():
        assert p.name in res.output
    res = runner.invoke(app, ["planners", "--json"])
    data = json.loads(res.output)
    assert [d["name"] for d in data] == [p.name for p in bp.planners()]
    assert all("default" in prm for d in data for prm in d["params"])


def test_scene_paper_and_schema(tmp_path):
    out = tmp_path / "scene.yaml"
    args = ["scene", "paper", "--structure", "closed", "--arrangement", "random", "--count", "64",
            "--seed", "1", "-o", str(out)]  # fmt: skip
    assert runner.invoke(app, args).exit_code == 0
    assert bp.Scene.load(out) == bp.Scene.paper("closed", "random", 64, 1)
    default = tmp_path / "default.yaml"
    res = runner.invoke(app, ["scene", "paper", "-o", str(default)])  # the default: a feasible seed
    assert res.exit_code == 0 and "seed 5: a feasible seed" in res.output
    assert bp.Scene.load(default) == bp.Scene.load(EXAMPLES / "paper-random-closed-64-seed5.yaml")
    assert bp.Scene.load(default) == bp.Scene.paper("closed", "random", 64, 5)
    res = runner.invoke(app, ["scene", "paper", "--structure", "ring"])
    assert res.exit_code == 2 and "ring" in res.output
    schema = tmp_path / "schema.json"
    assert runner.invoke(app, ["scene", "schema", "-o", str(schema)]).exit_code == 0
    assert json.loads(schema.read_text()) == bp.Scene.json_schema()


@pytest.mark.parametrize("args", [[], ["plan"], ["demo"], ["planners"], ["scene"], ["scene", "paper"]])
def test_help_everywhere(args):
    res = runner.invoke(app, [*args, "--help"])
    assert res.exit_code == 0 and "Usage" in res.output


def test_module_entry_point_subprocess(tmp_path):
    scene = _scene_file(tmp_path, circles=[(400, 420, 5)])
    proc = subprocess.run(
        [sys.executable, "-c", "from beadpath.cli import main; main()", "plan", str(scene), "--out",
         str(tmp_path / "o"), "--planner", "bogus"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert proc.returncode == 2
    assert "bogus" in proc.stderr and "Traceback" not in proc.stderr
