"""``beadpath view``: write the interactive viewer page of a toolpath or a program."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from beadpath.cli.common import Force, bad_input, console, or_list

__all__ = ["view_cmd"]

_FORMATS = ["gcode", "rapid", "krl", "csv", "json"]


def view_cmd(
    source: Annotated[
        Path,
        typer.Argument(
            metavar="TOOLPATH_OR_PROGRAM",
            help="A toolpath.json (a plan or a print) or a program (.gcode, .mod, .src, .csv, .json).",
        ),
    ],
    output: Annotated[Path, typer.Option("--output", "-o", help="The HTML file to write.")] = Path(
        "view.html"
    ),
    scene_path: Annotated[
        Path | None,
        typer.Option(
            "--scene",
            "-s",
            help="Scene file: the obstacles, bead and clearance (a program's; a toolpath's own otherwise).",
        ),
    ] = None,
    fmt: Annotated[
        str | None,
        typer.Option("--format", "-f", help=f"Program format ({or_list(_FORMATS)}); default by extension."),
    ] = None,
    force: Force = False,
) -> None:
    """Write one self-contained HTML page (no network) to view TOOLPATH_OR_PROGRAM.

    In the page: zoom (wheel) and pan (drag); obstacles with their ids and clearance zones;
    the bead footprint; legs, travels and layers (a slider); colour by leg, layer,
    clearance margin or a metric; hover a leg for its metrics; click a move for its
    program line or element index."""
    from beadpath.outputs import check_files, writing
    from beadpath.scene import Scene
    from beadpath.view import load_viewable, write_view

    with bad_input():
        check_files([output], (source, scene_path), force=force)
        scene = Scene.load(scene_path) if scene_path is not None else None
        item = load_viewable(source, fmt)
        with writing(output):
            data = write_view(item, output, source=source.name, scene=scene)
    size = output.stat().st_size
    console.print(
        f"wrote {escape(str(output))}: {data.moves:,} moves, {len(data.layers)} layers, "
        f"{data.obstacles.get('count', 0):,} obstacles ({size / 1e6:.2f} MB)",
        highlight=False,
    )
