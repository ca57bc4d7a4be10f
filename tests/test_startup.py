"""Start-up stays light: ``import beadpath`` and the command line import the heavy libraries
only where they are used (checked in fresh interpreters, by ``sys.modules``), and the
top-level command list is the commands' own help."""

from __future__ import annotations

import importlib
import inspect
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import typer

ROOT = Path(__file__).resolve().parents[1]
#: Libraries ``import beadpath`` must not import.
HEAVY = (
    "numpy",
    "pydantic",
    "yaml",
    "matplotlib",
    "scipy",
    "shapely",
    "PIL",
    "typer",
    "rich",
    "dask",
    "distributed",
    "pyarrow",
    "ezdxf",
    "beadpath._core",
)


def _modules_after(code: str) -> set[str]:
    """The modules loaded after running ``code`` in a fresh interpreter (at exit)."""
    report = "sys.__stdout__.write('\\nMODULES ' + json.dumps(sorted(sys.modules)) + '\\n')"
    wrapped = f"import atexit, json, sys\natexit.register(lambda: {report})\n{code}"
    proc = subprocess.run([sys.executable, "-c", wrapped], capture_output=True, text=True, check=False)
    line = [x for x in proc.stdout.splitlines() if x.startswith("MODULES ")]
    assert line, proc.stdout + proc.stderr
    return set(json.loads(line[-1][len("MODULES ") :]))


def test_import_beadpath_imports_no_heavy_library():
    loaded = _modules_after("import beadpath")
    assert sorted(m for m in HEAVY if m in loaded) == []
    assert not any(m.startswith("beadpath.") for m in loaded), sorted(m for m in loaded if "beadpath" in m)


def _cli(args: list[str]) -> str:
    run = "from beadpath.cli import main\ntry:\n    main()\nexcept SystemExit:\n    pass\n"
    return f"sys.argv = ['beadpath', *{args!r}]\n{run}"


def test_plan_without_plots_imports_only_its_own_command(tmp_path):
    scene = ROOT / "examples" / "paper-periodic-open-128.yaml"
    loaded = _modules_after(_cli(["plan", str(scene), "--no-plot", "-o", str(tmp_path)]))
    assert (tmp_path / "toolpath.json").is_file()
    for lib in ("matplotlib", "scipy", "shapely", "PIL", "dask", "pyarrow", "ezdxf"):
        assert lib not in loaded, lib
    names = ("demo", "export", "verify", "view", "simulate", "online", "study")
    others = {f"beadpath.cli.{n}" for n in names}
    assert not others & loaded, sorted(others & loaded)
    # reading a scene file imports no site importer
    assert not {"beadpath.io.dxf", "beadpath.io.cloud", "beadpath.io.ifc"} & loaded
    # a scene that is not a print: the print's result classes are not imported
    assert "beadpath.print_result" not in loaded


def test_plan_without_plots_imports_no_plugin_loader_nor_emoji_table(tmp_path):
    # pydantic's plugin loader (importlib.metadata, email, zipfile) is not imported while
    # the command line disables plugins, nor rich's table of emoji codes
    scene = ROOT / "examples" / "paper-random-closed-64-seed5.yaml"
    out = tmp_path / "out"
    loaded = _modules_after(_cli(["plan", str(scene), "--no-plot", "--planner", "tangent", "-o", str(out)]))
    assert (out / "toolpath.json").is_file()
    assert {"pydantic", "beadpath.scene"} <= loaded  # the scene was validated by pydantic
    for name in ("importlib.metadata", "email", "zipfile", "rich._emoji_codes"):
        assert name not in loaded, name
    assert "beadpath.cli.plugins" in loaded  # pydantic.plugin._loader is its stand-in


NO_NUMPY_CASES = [
    "paper-random-closed-64-seed5.yaml",
    "paper-periodic-open-128.yaml",
    "site-columns-and-walls.yaml",
]


@pytest.mark.parametrize("name", NO_NUMPY_CASES)
def test_plan_without_plots_imports_no_numpy(tmp_path, name):
    # the binding's plan answers with buffers of rows, the API makes numpy arrays from
    # them only when they are read, and the files are written from the buffers
    out = tmp_path / "out"
    loaded = _modules_after(_cli(["plan", str(ROOT / "examples" / name), "--no-plot", "-o", str(out)]))
    assert {"toolpath.json", "toolpath.csv", "metrics.json"} <= {p.name for p in out.iterdir()}
    assert "numpy" not in loaded, sorted(m for m in loaded if m.startswith("numpy"))[:5]


def test_a_plans_arrays_are_made_when_read():
    code = (
        "import sys, beadpath as bp\n"
        "r = bp.plan(bp.Scene.load(sys.argv[1]), 'tangent')\n"
        "d = r.to_dict(); m = r.metrics_dict()\n"
        "print('numpy' in sys.modules, len(d['legs'][0]['points']) > 1)\n"
        "p = r.legs[0].points\n"
        "print('numpy' in sys.modules, type(p).__name__, p.dtype, p.ndim, p.flags.writeable)\n"
    )
    scene = str(ROOT / "examples" / "site-columns-and-walls.yaml")
    proc = subprocess.run([sys.executable, "-c", code, scene], capture_output=True, text=True, check=True)
    assert proc.stdout.split() == ["False", "True", "True", "ndarray", "float64", "2", "True"]


def _run(code: str, **env: str) -> list[str]:
    """The words ``code`` prints in a fresh interpreter, ``PYDANTIC_DISABLE_PLUGINS`` as in ``env``."""
    environ = {k: v for k, v in os.environ.items() if k != "PYDANTIC_DISABLE_PLUGINS"} | env
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=environ
    )
    return proc.stdout.split()


SKIP = (
    "import sys, os\n"
    "from beadpath.cli.plugins import LOADER, skip_plugin_loader\n"
    "print(skip_plugin_loader())\n"
    "from pydantic import TypeAdapter\n"
    "print(TypeAdapter(int).validate_python('3'), 'importlib.metadata' in sys.modules)\n"
)


def test_the_plugin_loader_stand_in_answers_as_pydantic_does():
    # disabled: no plugins, importlib.metadata never imported
    assert _run(SKIP, PYDANTIC_DISABLE_PLUGINS="__all__") == ["True", "3", "False"]
    # not disabled: nothing is put in place, pydantic's own loader runs
    assert _run(SKIP) == ["False", "3", "True"]
    # enabled again after the stand-in was put in place: pydantic's own loader takes its place
    later = (
        "del os.environ['PYDANTIC_DISABLE_PLUGINS']\n"
        "print(list(sys.modules[LOADER].get_plugins()), 'importlib.metadata' in sys.modules)\n"
        "print(sys.modules[LOADER].PYDANTIC_ENTRY_POINT_GROUP, TypeAdapter(float).validate_python(2))\n"
    )
    assert _run(SKIP + later, PYDANTIC_DISABLE_PLUGINS="1") == [
        "True",
        "3",
        "False",
        "[]",
        "True",
        "pydantic",
        "2.0",
    ]


def test_emoji_codes_in_user_strings_are_printed_as_they_are(tmp_path):
    scene = ROOT / "examples" / "paper-periodic-open-128.yaml"
    out = tmp_path / ":thumbs_up:"
    proc = subprocess.run(
        [sys.executable, "-m", "beadpath.cli", "plan", str(scene), "--no-plot", "-o", str(out)],
        capture_output=True, text=True, check=False, env={**os.environ, "COLUMNS": "200"},
    )  # fmt: skip
    assert f"wrote {out}/" in proc.stdout, proc.stdout + proc.stderr


def test_scene_models_are_built_on_first_validation():
    code = (
        "import beadpath.scene as s\n"
        "print(s.Scene.__pydantic_complete__, s.Obstacles.__pydantic_complete__)\n"
        "scene = s.Scene.paper(structure='open', count=4)\n"
        "print(s.Scene.__pydantic_complete__, len(scene.obstacles.circles))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.split() == ["False", "False", "True", "4"]


def test_default_lists_are_fresh_per_instance():
    from beadpath.scene import Obstacles, PlannerDefaults, PrintOptions, Scene

    a, b = Obstacles(), Obstacles()
    a.circles.append((1.0, 2.0, 3.0))
    assert b.circles == [] and b.sources == [] and a.regions is not b.regions
    assert PlannerDefaults(name="astar").params == {}
    p, q = PrintOptions(), PrintOptions()
    assert p.travel == q.travel and p.travel is not q.travel
    scene = Scene.paper(structure="open", count=1)
    assert scene.meta is not Scene.paper(structure="open", count=1).meta


def test_help_imports_no_command_module():
    loaded = _modules_after(_cli(["--help"]))
    not_commands = {"beadpath.cli.main", "beadpath.cli.common", "beadpath.cli.plugins"}
    commands = sorted(m for m in loaded if m.startswith("beadpath.cli.") and m not in not_commands)
    assert commands == [], commands


def test_the_command_list_is_the_commands_own_help():
    from beadpath.cli.main import COMMANDS, app

    for name, (module, attr, line) in COMMANDS.items():
        obj = getattr(importlib.import_module(module), attr)
        doc = obj.info.help if isinstance(obj, typer.Typer) else inspect.getdoc(obj)
        assert doc is not None, name
        assert line == " ".join(doc.split("\n\n")[0].split()), f"COMMANDS[{name!r}]: update its help line"
    group = typer.main.get_command(app)
    assert list(group.list_commands(None)) == list(COMMANDS)  # type: ignore[arg-type]


HELPS = [["plan", "--help"], ["study", "run", "--help"], ["scene", "paper", "--help"]]


@pytest.mark.parametrize("args", HELPS)
def test_a_command_still_shows_its_own_help(args):
    from beadpath.cli.main import app
    from typer.testing import CliRunner

    r = CliRunner().invoke(app, args)
    assert r.exit_code == 0 and "Usage" in r.output and args[-2] in r.output, r.output


def _site_plan(tmp_path: Path) -> Path:
    """The site example planned into ``tmp_path / "plan"`` (its folder)."""
    scene = ROOT / "examples" / "site-columns-and-walls.yaml"
    plan = tmp_path / "plan"
    subprocess.run(
        [sys.executable, "-m", "beadpath.cli", "plan", str(scene), "--no-plot", "-o", str(plan)],
        capture_output=True, check=True,
    )  # fmt: skip
    return plan


def test_export_runs_without_typer_rich_nor_the_verify_parsers(tmp_path):
    # the common form of `beadpath export` is read without typer (and the pydantic type
    # adapters it builds per option); its lines are printed without rich; export's
    # re-check imports verify's geometry, not its parsers; numpy.ma is not imported
    plan = _site_plan(tmp_path)
    out = tmp_path / "x.gcode"
    args = ["export", str(plan / "toolpath.json"), "-s", "concrete-pump", "--output", str(out)]
    loaded = _modules_after(_cli(args))
    assert out.is_file()
    for name in ("typer", "rich", "beadpath.cli.main", "beadpath.cli.common", "numpy.ma"):
        assert name not in loaded, name
    parsers = {f"beadpath.verify.{n}" for n in ("gcode", "rapid", "krl", "points", "check", "layers")}
    assert not parsers & loaded, sorted(parsers & loaded)
    # a form the direct reader leaves to typer still works, through typer
    loaded = _modules_after(_cli([*args, "--force", "--force"]))
    assert "typer" in loaded


def test_export_answers_the_same_without_typer(tmp_path):
    # the same lines, errors and exit codes through the direct reader and through typer
    # (a repeated --force is typer's)
    plan = _site_plan(tmp_path)
    tp = str(plan / "toolpath.json")
    bad = tmp_path / "bad.yaml"
    bad.write_text("process:\n  pump:\n    lead: -3\n")
    cases = [
        [tp, "-o", str(tmp_path / "a.gcode")],
        [tp, "--format=rapid", "-sabb-robot", "-o", str(tmp_path / "a.mod")],
        [tp, "-f", "nope"],
        [tp, "--settings", str(bad), "-o", str(tmp_path / "b.gcode")],
        [tp, "-o", tp],
    ]
    for case in cases:
        runs = []
        for extra in ([], ["--force", "--force"]):
            proc = subprocess.run(
                [sys.executable, "-m", "beadpath.cli", "export", *case, *extra],
                capture_output=True, text=True, check=False,
            )  # fmt: skip
            runs.append((proc.returncode, proc.stdout, proc.stderr))
            for p in tmp_path.glob("a*"):
                p.unlink()
        assert runs[0] == runs[1], case
    assert runs[0][0] == 2 and "error:" in runs[0][2]  # the last case: the output is its input
