"""The export and verify registries: one table each, read by the library, the CLI and its help;
a new format is one writer / parser plus one entry."""

from __future__ import annotations

import beadpath as bp
import pytest
from beadpath.cli import app
from beadpath.errors import InvalidInputError
from beadpath.export import FORMATS, render
from beadpath.export.registry import EXPORTERS, ExportFormat
from beadpath.verify import EXTENSIONS, ParsedProgram, parse_file
from beadpath.verify.registry import PARSERS, ProgramFormat, format_for
from typer.testing import CliRunner

runner = CliRunner()


@pytest.fixture(scope="module")
def toolpath(tmp_path_factory):
    out = tmp_path_factory.mktemp("tp")
    bp.plan(bp.Scene.paper("open", "periodic", 9), "astar", grid_size=10).save(out)
    return out / "toolpath.json"


def test_export_table_and_its_views():
    assert FORMATS == {
        "gcode": ".gcode",
        "rapid": ".mod",
        "krl": ".src",
        "csv": ".csv",
        "json": ".json",
        "svg": ".svg",
        "wkt": ".wkt",
    }
    assert all(f.doc and f.suffix.startswith(".") and name == f.name for name, f in EXPORTERS.items())
    res = runner.invoke(app, ["export", "--help"], env={"COLUMNS": "200"})
    assert "gcode, rapid, krl, csv, json, svg or wkt." in res.output


def test_verify_table_and_its_views():
    assert EXTENSIONS == {
        ".gcode": "gcode",
        ".nc": "gcode",
        ".g": "gcode",
        ".mod": "rapid",
        ".modx": "rapid",
        ".prg": "rapid",
        ".rapid": "rapid",
        ".src": "krl",
        ".krl": "krl",
        ".csv": "csv",
        ".json": "json",
    }
    assert format_for("a/B.NC") == "gcode"
    with pytest.raises(
        InvalidInputError, match="invalid format = 'svg': must be gcode, rapid, krl, csv or json"
    ):
        parse_file("x.gcode", "svg")
    res = runner.invoke(app, ["verify", "--help"], env={"COLUMNS": "200"})
    # click wraps the help to the terminal: compare the words
    assert "gcode, rapid, krl, csv or json; default by extension." in " ".join(res.output.split())


def _count_writer(prog, stem):
    return {f"{stem}.txt": f"{len(prog.moves)} moves\n"}


def test_a_new_export_format_is_one_entry(toolpath, monkeypatch):
    monkeypatch.setitem(
        EXPORTERS, "txt", ExportFormat("txt", ".txt", _count_writer, lambda s: False, "Counts.")
    )
    assert list(render(bp.PlanResult.load(toolpath), "txt", bp.export.load_settings(None))) == ["print.txt"]
    res = runner.invoke(app, ["export", str(toolpath), "-f", "txt"])
    assert res.exit_code == 0, res.output
    assert (toolpath.parent / "print.txt").read_text().endswith(" moves\n")
    res = runner.invoke(app, ["export", str(toolpath), "-f", "dxf"])
    assert res.exit_code == 2 and "invalid --format = 'dxf'" in res.output


def _read_txt(path, output=1):
    return ParsedProgram(format=f"txt{output}")


def test_a_new_program_format_is_one_entry(tmp_path, monkeypatch):
    monkeypatch.setitem(PARSERS, "txt", ProgramFormat("txt", (".txt",), _read_txt, ("output",), "Text."))
    f = tmp_path / "p.txt"
    f.write_text("")
    # the format takes only the options it declares
    assert parse_file(f, "txt", output=3, e_mode="relative").format == "txt3"
