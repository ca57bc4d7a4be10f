"""A new user's first steps (issue 18, part 7): the default paper scene and the shipped
example plan clear, ``--version``, ``python -m beadpath``, the command names kept in
the CLI equal to the registries, a study of the user's own scene files, the demo's tables
in files, and the command line starting without the heavy libraries."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import beadpath as bp
import pytest
import yaml
from beadpath.cli import app
from typer.testing import CliRunner

runner = CliRunner()
ROOT = Path(__file__).parent.parent
EXAMPLE = ROOT / "examples" / "paper-random-closed-64-seed5.yaml"


def test_default_paper_scene_and_the_example_plan_clear(tmp_path):
    scene = tmp_path / "scene.yaml"
    res = runner.invoke(app, ["scene", "paper", "-o", str(scene)])
    assert res.exit_code == 0 and "seed 5: a feasible seed" in res.output
    for path in (scene, EXAMPLE):
        res = runner.invoke(app, ["plan", str(path), "--planner", "tangent", "--out", str(tmp_path / "o"),
                                  "--no-plot"])  # fmt: skip
        assert res.exit_code == 0, res.output
    assert not (ROOT / "examples" / "paper-random-closed-64-seed1.yaml").exists()
    assert "feasible" in runner.invoke(app, ["scene", "paper", "--help"]).output
    # a case without a known feasible seed says so; an explicit seed is kept silently
    res = runner.invoke(app, ["scene", "paper", "--count", "7"])
    assert res.exit_code == 0 and "seed 1: not checked feasible" in res.output
    res = runner.invoke(app, ["scene", "paper", "--seed", "1"])
    assert res.exit_code == 0 and "seed 1:" not in res.output


def test_feasible_seeds_are_feasible():
    from beadpath.paper import FEASIBLE_SEEDS

    for (structure, arrangement, count), seed in FEASIBLE_SEEDS.items():
        result = bp.plan(bp.Scene.paper(structure, arrangement, count, seed), "tangent")
        assert result.status == "exact", (structure, arrangement, count, seed)


def test_version():
    res = runner.invoke(app, ["--version"])
    assert res.exit_code == 0 and res.output.strip() == f"beadpath {bp.__version__}"
    proc = subprocess.run([sys.executable, "-m", "beadpath", "--version"], capture_output=True, text=True,
                          check=False)  # fmt: skip
    assert proc.returncode == 0 and proc.stdout.strip() == f"beadpath {bp.__version__}"


def test_cli_name_lists_match_the_registries():
    from beadpath.cli import export, scene, study, verify
    from beadpath.export.registry import EXPORTERS
    from beadpath.io import IMPORTERS
    from beadpath.study.config import MAX_SEEDS
    from beadpath.verify.registry import PARSERS

    assert tuple(EXPORTERS) == export.FORMAT_NAMES
    assert tuple(IMPORTERS) == scene.IMPORT_FORMAT_NAMES
    assert tuple(PARSERS) == verify.PROGRAM_FORMAT_NAMES
    assert study.MAX_SEEDS == MAX_SEEDS


HEAVY = ("numpy", "pydantic", "matplotlib", "shapely", "yaml", "beadpath._core", "beadpath.scene")


@pytest.mark.parametrize("args", [["--help"], ["--version"], ["export", "--help"], ["verify", "--help"]])
def test_start_up_imports_no_heavy_library(args):
    code = (
        "import sys\nfrom beadpath.cli import app\n"
        f"try:\n    app({args!r})\nexcept SystemExit:\n    pass\n"
        f"print(sorted(m for m in {HEAVY!r} if m in sys.modules))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    loaded = proc.stdout.strip().splitlines()[-1]
    want = ["beadpath._core"] if args == ["--version"] else []  # --version asks the core
    if len(args) > 1 and "'pydantic'" in loaded:  # typer's own parameter types may use pydantic
        want = ["pydantic"]
    assert loaded == repr(want), proc.stdout + proc.stderr


def test_lazy_package_names():
    code = (
        "import beadpath, sys; print('numpy' in sys.modules); "
        "print(beadpath.Scene.__name__, beadpath.scene.__name__)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.split() == ["False", "Scene", "beadpath.scene"]
    assert set(bp.__all__) <= set(dir(bp))
    with pytest.raises(AttributeError):
        bp.no_such_name  # noqa: B018


def test_study_of_own_scene_files(tmp_path):
    site = tmp_path / "site.yaml"
    site.write_text((ROOT / "examples" / "site-columns-and-walls.yaml").read_text())
    (tmp_path / "hexagon.yaml").write_text(EXAMPLE.read_text())
    cfg = tmp_path / "mine.yaml"
    cfg.write_text(yaml.safe_dump({
        "name": "mine", "seeds": 1, "scenes": ["site.yaml", "hexagon.yaml"],
        "sweeps": [{"name": "planners", "planners": ["tangent", "astar"]},
                   {"name": "one", "scene": "site.yaml", "planners": ["tangent"]}],
    }))  # fmt: skip
    out = tmp_path / "out"
    res = runner.invoke(app, ["study", "run", str(cfg), "-o", str(out), "-j", "1", "--no-progress"])
    assert res.exit_code == 0, res.output
    report = (out / "report.md").read_text()
    assert "## planners" in report and "## one" in report and "Path metrics" in report
    assert "x = `count`" not in report  # scene files have no obstacle count to sweep
    assert "site" in report and "hexagon" in report
    for paper_only in ("Table 1", "Where beadpath differs from the paper", "paper's literal form"):
        assert paper_only not in report
    # both forms are refused together, naming the field
    cfg.write_text(yaml.safe_dump({"name": "x", "sweeps": [
        {"name": "a", "scene": "site.yaml", "scenes": ["site.yaml"], "planners": ["tangent"]}]}))  # fmt: skip
    res = runner.invoke(app, ["study", "run", str(cfg), "-o", str(tmp_path / "o2")])
    assert res.exit_code == 2 and "sweeps[0]" in res.output and "scene or scenes" in res.output


def test_paper_study_keeps_its_paper_sections():
    from beadpath.study.config import load_config, paper_config_path

    assert load_config(paper_config_path()).on_paper_scenes


def test_demo_writes_its_tables(tmp_path):
    res = runner.invoke(app, ["demo", "--out", str(tmp_path), "--no-plot"])
    assert res.exit_code == 0, res.output
    md = (tmp_path / "tables.md").read_text()
    rows = list(csv.DictReader((tmp_path / "metrics.csv").open()))
    names = [p.name for p in bp.planners()]
    assert len(rows) == 4 * len(names)
    assert {r["case"] for r in rows} == {"random-open-256", "random-closed-64", "periodic-open-128",
                                         "periodic-closed-128"}  # fmt: skip
    for r in rows:
        assert r["planner"] in names and f"| {r['planner']} | {r['status']} {r['exact_legs']}/" in md
        if r["status"] == "exact":
            assert float(r["length"]) > 0
    assert md.count("## ") == 4 and "tables.md" in res.output


def test_console_script_answers_version_before_typer():
    code = (
        "import sys\nsys.argv = ['beadpath', '--version']\nfrom beadpath.cli import main\nmain()\n"
        "print(sorted(m for m in ('typer', 'rich', 'click', 'numpy', 'pydantic') if m in sys.modules))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.splitlines() == [f"beadpath {bp.__version__}", "[]"]
