"""``beadpath export``: a toolpath.json to printer or robot code (formats: the export registry).

TOOLPATH is a one-structure plan (``beadpath.toolpath/1``) or a print
(``beadpath.toolpath/2``: every structure and layer, with its travels, lifts and pump
stops; its layers and heights win over the settings', and a setting that contradicts
them exits 2 naming it). The toolpath is re-checked against its scene before anything is
written (:func:`beadpath.export.check_toolpath`, :func:`beadpath.export.check_print`);
outputs never replace an input, nor an existing file without ``--force``
(:mod:`beadpath.outputs`). The work is :func:`beadpath.cli.export_run.run_export`; the
common forms of the command run it without typer (:func:`beadpath.cli.export_run.direct`).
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
    from beadpath.cli.export_run import run_export

    with bad_input():
        run_export(
            toolpath, fmt, settings, output, force, say=lambda text: console.print(text, highlight=False)
        )
