"""Start-up stays light: ``import beadpath`` and the command line import the heavy libraries
only where they are used (checked in fresh interpreters, by ``sys.modules``), and the
top-level command list is the commands' own help."""

from __future__ import annotations

import importlib
import inspect
import json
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
    assert not any(m.startswith("beadpath.cli.") and m not in {"beadpath.cli.main", "beadpath.cli.common"}
                   for m in loaded), sorted(m for m in loaded if m.startswith("beadpath.cli."))  # fmt: skip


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
