"""``beadpath plan``: plan a scene file, print its metrics, write the results."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from beadpath import api
from beadpath.cli.common import EXIT_NO, bad_input, console, parse_params
from beadpath.cli.output import FILLET_RADIUS_HELP, OUTPUT_NAMES, SMOOTH_HELP, metrics_table, write_outputs
from beadpath.outputs import check_dir
from beadpath.scene import Scene

__all__ = ["plan"]


def plan(
    scene_path: Annotated[Path, typer.Argument(metavar="SCENE", help="Scene file (.yaml, .yml or .json).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output directory.")] = Path("out"),
    planner: Annotated[
        str | None,
        typer.Option(
            "--planner", "-p", help="Registry name (see `beadpath planners`); default: the scene's."
        ),
    ] = None,
    param: Annotated[
        list[str] | None,
        typer.Option("--param", help="Planner parameter key=value (repeatable), e.g. grid_size=12."),
    ] = None,
    seed: Annotated[
        int | None,
        typer.Option(
            min=0, max=2**64 - 1, help="Seed for randomised planners (0 .. 2^64 - 1); default: the scene's."
        ),
    ] = None,
    resolution: Annotated[
        float | None,
        typer.Option(help="Arc discretisation for the paper's metrics (mm); default bead width."),
    ] = None,
    time_limit: Annotated[float | None, typer.Option(help="Wall-time budget per leg (s).")] = None,
    smooth: Annotated[str | None, typer.Option(help=SMOOTH_HELP)] = None,
    fillet_radius: Annotated[float | None, typer.Option(help=FILLET_RADIUS_HELP)] = None,
    avoid_beads: Annotated[
        bool,
        typer.Option(
            "--avoid-beads",
            help="Plan each leg around the beads printed before it (centre lines >= bead width apart).",
        ),
    ] = False,
    plot: Annotated[bool, typer.Option(help="Write plot.png and plot.svg.")] = True,
) -> None:
    """Plan SCENE; write toolpath.json, toolpath.csv, metrics.json and plot.png/.svg to --out.

    --out may exist: those files of a previous run are replaced, nothing else; SCENE never."""
    with bad_input():
        check_dir(out, OUTPUT_NAMES, (scene_path,))
        scene = Scene.load(scene_path)
        defaults = scene.planner
        name = planner or (defaults.name if defaults else "astar")
        params = dict(defaults.params) if defaults and defaults.name == name else {}
        params.update(parse_params(param))
        if seed is None:
            seed = defaults.seed if defaults else 0
        result = api.plan(
            scene,
            name,
            seed=seed,
            resolution=resolution,
            time_limit=time_limit,
            smooth=smooth,
            fillet_radius=fillet_radius,
            avoid_beads=avoid_beads,
            **params,
        )
    write_outputs(result, out, plot=plot, inputs=(scene_path,))
    console.print(metrics_table(f"{scene.name or scene_path.name} (seed {seed})", [(result.planner, result)]))
    for leg in result.legs:
        if leg.status != "exact":
            console.print(f"leg {leg.index}: [red]{leg.status}[/]: {escape(leg.reason)}", highlight=False)
    console.print(f"wrote {out}/", highlight=False)
    if not result.exact:
        raise typer.Exit(code=EXIT_NO)
