"""``beadpath verify``: check a program against a scene (parsers: the verify registry).

A print scene (``structures:`` or ``print:``) is checked layer by layer (obstacles of each
layer's band, travels against obstacles and wet beads, beads of a layer against each
other); ``--layer-height`` / ``--z0`` / ``--by-layer`` do the same for any scene.

Exit codes: 0 clean; 1 violations (a table: file, line, move, what, by how much), moves it
cannot check and statements it does not understand included unless ``--allow-unchecked``;
2 the program, scene, toolpath, settings or a tolerance is bad (the message, no traceback).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.markup import escape
from rich.table import Table

from beadpath.cli.common import EXIT_NO, BadInput, console, or_list
from beadpath.errors import BeadpathError

if TYPE_CHECKING:
    from beadpath.verify import Report

#: The program formats (``--format``), in the verify registry's order; the registry
#: (:data:`beadpath.verify.registry.PARSERS`) is imported when the command runs, and a test
#: keeps the two equal.
PROGRAM_FORMAT_NAMES: tuple[str, ...] = ("gcode", "rapid", "krl", "csv", "json")

__all__ = ["MAX_ROWS", "verify_cmd"]

#: Most violation rows printed (the count is always printed).
MAX_ROWS = 200


def verify_cmd(
    program: Annotated[
        Path, typer.Argument(metavar="PROGRAM", help="G-code, RAPID, KRL or print-points file.")
    ],
    scene_path: Annotated[Path, typer.Option("--scene", help="Scene file (.yaml/.json).")],
    settings: Annotated[
        str | None,
        typer.Option(
            "--settings", "-s", help="Settings YAML or profile (extrusion signal / output, E mode)."
        ),
    ] = None,
    fmt: Annotated[
        str | None,
        typer.Option("--format", "-f", help=or_list(list(PROGRAM_FORMAT_NAMES)) + "; default by extension."),
    ] = None,
    toolpath: Annotated[
        Path | None, typer.Option("--toolpath", help="toolpath.json: printing must stay on it.")
    ] = None,
    tolerance: Annotated[float, typer.Option(help="Slack for clearance and workspace (mm).")] = 1e-3,
    path_tolerance: Annotated[
        float, typer.Option(help="Most distance of a printing move from --toolpath (mm).")
    ] = 0.1,
    allow_unchecked: Annotated[
        bool,
        typer.Option(
            "--allow-unchecked",
            help="Do not fail on moves from an unknown position (homing, joint moves) or statements "
            "verify does not understand; count them in a note.",
        ),
    ] = False,
    by_layer: Annotated[
        bool,
        typer.Option(
            "--by-layer",
            help="Check layer by layer (a print scene always is): layers from the scene's print "
            "section, --layer-height/--z0, or the Z of the printing moves.",
        ),
    ] = False,
    layer_height: Annotated[
        float | None, typer.Option(help="Layer height (mm); default the scene's print section.")
    ] = None,
    z0: Annotated[float | None, typer.Option(help="Bottom of layer 0 (mm); default the scene's.")] = None,
    travel_clearance: Annotated[
        float | None,
        typer.Option(help="Nozzle clearance of travels from obstacles and wet beads' edges (mm)."),
    ] = None,
    lift_height: Annotated[
        float | None, typer.Option(help="Lift of a lifted travel (mm): its obstacles' band.")
    ] = None,
) -> None:
    """Check every move of PROGRAM: workspace, clearance, crossings, and the toolpath if given.

    Fails (exit 1) on anything it cannot check, unless --allow-unchecked."""
    from beadpath.export.settings import load_settings
    from beadpath.export.validate import load_toolpath
    from beadpath.scene import Scene
    from beadpath.verify import ParseError, check_tolerance, purge_path, verify_file
    from beadpath.verify.layers import check_length

    try:
        scene = Scene.load(scene_path)
        check_tolerance("--tolerance", tolerance, scene.bead_width)
        check_tolerance("--path-tolerance", path_tolerance, scene.bead_width)
        check_length("--layer-height", layer_height, positive=True)
        check_length("--z0", z0)
        check_length("--travel-clearance", travel_clearance, minimum=0.0)
        check_length("--lift-height", lift_height, minimum=0.0)
        s = load_settings(settings) if settings else None
        tp = load_toolpath(toolpath) if toolpath else None
        opts = {}
        if s is not None:
            opts = {"e_mode": s.gcode.e_mode, "signal": s.rapid.signal, "output": s.krl.output}
            opts["extra_path"] = purge_path(s)  # the purge line is printed besides the toolpath
        rep = verify_file(
            program,
            scene,
            fmt,
            tp,
            tolerance=tolerance,
            path_tolerance=path_tolerance,
            allow_unchecked=allow_unchecked,
            by_layer=True if by_layer else None,
            layer_height=layer_height,
            z0=z0,
            travel_clearance=travel_clearance,
            lift_height=lift_height,
            **opts,
        )
    except (BeadpathError, ParseError) as exc:
        raise BadInput(str(exc)) from None
    _print_report(rep, program)
    if not rep.ok:
        raise typer.Exit(code=EXIT_NO)


def _print_report(rep: Report, program: Path) -> None:
    """Notes, the summary line, then ``clean`` or the table of violations."""
    for note in rep.notes:
        console.print(f"note: {escape(note)}", highlight=False)
    summary = ", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}" for k, v in rep.stats.items())
    console.print(escape(summary), highlight=False)
    if rep.ok:
        console.print(f"[green]clean[/]: {escape(str(program))}", highlight=False)
        return
    table = Table(title=f"{len(rep.violations)} violations in {program.name}")
    layered = any(v.layer is not None for v in rep.violations)
    cols = ("file", "line", *(("layer",) if layered else ()), "move", "what", "detail", "by mm")
    for col in cols:
        table.add_column(col, overflow="fold")
    for v in rep.violations[:MAX_ROWS]:
        layer = (("-" if v.layer is None else str(v.layer)),) if layered else ()
        table.add_row(
            escape(Path(v.file).name),
            str(v.line),
            *layer,
            escape(v.move[:60]),
            v.what,
            escape(v.detail),
            f"{v.amount:.4g}" if v.amount else "-",
        )
    console.print(table)
    if len(rep.violations) > MAX_ROWS:
        console.print(f"... and {len(rep.violations) - MAX_ROWS} more", highlight=False)
