"""``beadpath export``: a toolpath.json to printer or robot code (formats: the export registry).

TOOLPATH is a one-structure plan (``beadpath.toolpath/1``) or a print
(``beadpath.toolpath/2``: every structure and layer, with its travels, lifts and pump
stops; its layers and heights win over the settings', and a setting that contradicts
them exits 2 naming it). The toolpath is re-checked against its scene before anything is
written (:func:`beadpath.export.check_toolpath`, :func:`beadpath.export.check_print`);
outputs never replace an input, nor an existing file without ``--force``
(:mod:`beadpath.outputs`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from beadpath.cli.common import Force, bad_input, console, or_list

#: The export formats (``--format``), in the registry's order; the registry itself
#: (:data:`beadpath.export.registry.EXPORTERS`) is imported when a command runs, and a
#: test keeps the two equal.
FORMAT_NAMES: tuple[str, ...] = ("gcode", "rapid", "krl", "csv", "json", "svg", "wkt")

__all__ = ["export_cmd"]


def _list_settings() -> None:
    """Print each shipped profile (its comment and its main settings), and exit."""
    from beadpath.export.settings import profile_lines

    for line in profile_lines():
        console.print(line, highlight=False)
    raise typer.Exit(0)


def export_cmd(
    toolpath: Annotated[
        Path,
        typer.Argument(metavar="TOOLPATH", help="toolpath.json from `beadpath plan` (a plan or a print)."),
    ],
    fmt: Annotated[str, typer.Option("--format", "-f", help=or_list(list(FORMAT_NAMES)) + ".")] = "gcode",
    settings: Annotated[
        str | None,
        typer.Option(
            "--settings",
            "-s",
            help="Settings YAML or a profile name; default concrete-pump for beads of 5 mm or more, "
            "else generic-marlin.",
        ),
    ] = None,
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="Output file; default print.<ext> beside TOOLPATH.")
    ] = None,
    force: Force = False,
    list_settings: Annotated[
        bool,
        typer.Option(
            "--list-settings",
            is_eager=True,
            callback=lambda v: _list_settings() if v else None,
            help="List the shipped machine profiles (--settings NAME) and exit.",
        ),
    ] = False,
) -> None:
    """Export TOOLPATH as G-code, ABB RAPID, KUKA KRL, print-points (CSV/JSON) or SVG.

    A print (toolpath.json format beadpath.toolpath/2) is written with every structure and
    layer, its travels, lifts and pump stops; its layers and heights win over the settings'.
    """
    from beadpath.export import load_settings, load_toolpath, write_program
    from beadpath.export.registry import exporter
    from beadpath.export.settings import default_profile

    with bad_input():
        entry = exporter(fmt, field="--format")
        result = load_toolpath(toolpath)
        chosen = settings
        if settings is None:
            chosen = default_profile(result.scene.bead_width)
            console.print(
                f"settings: {chosen} (the default for a {result.scene.bead_width:g} mm bead; "
                "--settings to choose, --list-settings to see them)",
                highlight=False,
            )
        s = load_settings(chosen)
        inputs = (toolpath, *([settings] if settings and Path(settings).exists() else []))
        target = output or toolpath.with_name("print" + entry.suffix)
        timing: list = []
        paths = write_program(result, entry.name, s, target, inputs=inputs, force=force, timing=timing)
    if paths and paths[0] != target:
        console.print(
            f"note: {entry.name} programs are {entry.suffix} files: wrote {paths[0].name}, not {target.name}",
            highlight=False,
        )
    for p in paths:
        console.print(f"wrote {p}", highlight=False)
    for t in timing:
        console.print(t.summary(), highlight=False)
        for note in t.notes:
            console.print(note, highlight=False)
