"""``beadpath export``: a toolpath.json to printer or robot code."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from beadpath.errors import BeadpathError

__all__ = ["export_cmd", "register_commands"]


def export_cmd(
    toolpath: Annotated[Path, typer.Argument(metavar="TOOLPATH", help="toolpath.json from `beadpath plan`.")],
    fmt: Annotated[
        str, typer.Option("--format", "-f", help="gcode, rapid, krl, csv, json or svg.")
    ] = "gcode",
    settings: Annotated[
        str | None,
        typer.Option("--settings", "-s", help="Settings YAML or a profile name; default generic-marlin."),
    ] = None,
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="Output file; default print.<ext> beside TOOLPATH.")
    ] = None,
) -> None:
    """Export TOOLPATH as G-code, ABB RAPID, KUKA KRL, print-points (CSV/JSON) or SVG."""
    from beadpath import api
    from beadpath.cli import BadInput, console
    from beadpath.export import FORMATS, load_settings, write_program

    try:
        if fmt not in FORMATS:
            raise BadInput(f"invalid --format = {fmt!r}: must be one of {', '.join(FORMATS)}")
        result = api.PlanResult.load(toolpath)
        s = load_settings(settings)
        out = output or toolpath.with_name("print" + FORMATS[fmt])
        paths = write_program(result, fmt, s, out)
    except BeadpathError as exc:
        raise BadInput(str(exc)) from None
    for p in paths:
        console.print(f"wrote {p}", highlight=False)


def register_commands(app: typer.Typer) -> None:
    """Register ``beadpath export`` and ``beadpath verify`` on the main app."""
    from beadpath.verify.cli import verify_cmd

    app.command("export")(export_cmd)
    app.command("verify")(verify_cmd)
