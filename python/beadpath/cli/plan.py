"""``beadpath plan``: plan a scene file, print its metrics, write the results.

The module does not postpone its annotations (no ``from __future__ import annotations``):
typer reads the command's signature at every run, and annotations that are objects
already need no ``eval`` (one compile of each option's text, about 2 % of a plan's
start-up)."""

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.markup import escape

from beadpath.cli.common import EXIT_NO, bad_input, console, parse_params
from beadpath.cli.output import (
    FILLET_RADIUS_HELP,
    OUTPUT_NAMES,
    SMOOTH_HELP,
    layer_plot_names,
    metrics_table,
    print_problems,
    print_tables,
    stroke_labels,
    write_outputs,
)
from beadpath.errors import InvalidInputError
from beadpath.outputs import check_dir
from beadpath.study.print_options import PRINT_OPTIONS, check_print_option, with_print_options

if TYPE_CHECKING:
    from beadpath.print_result import PrintResult
    from beadpath.scene import Scene

__all__ = ["plan"]


def _choices(name: str) -> str:
    return " | ".join(PRINT_OPTIONS[name].choices)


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
    layer_mode: Annotated[
        str | None,
        typer.Option("--layer-mode", help=f"Print: {_choices('layer_mode')}; default the scene's."),
    ] = None,
    join: Annotated[
        bool | None,
        typer.Option(
            "--join/--no-join", help="Print: join structures that meet into as few strokes as possible."
        ),
    ] = None,
    order: Annotated[
        str | None, typer.Option(help=f"Print: {_choices('order')}; default the scene's.")
    ] = None,
    seam: Annotated[str | None, typer.Option(help=f"Print: {_choices('seam')}; default the scene's.")] = None,
    max_layer_shift: Annotated[
        float | None,
        typer.Option(help="Print: most a leg may move between layers (mm); default the scene's."),
    ] = None,
    lift: Annotated[str | None, typer.Option(help=f"Print: {_choices('lift')}; default the scene's.")] = None,
    plot_layer: Annotated[
        list[int] | None,
        typer.Option(
            "--plot-layer", help="Print: also plot layer K alone, as plot-layer-K.png (repeatable)."
        ),
    ] = None,
) -> None:
    """Plan SCENE; write toolpath.json, toolpath.csv, metrics.json and plot.png/.svg to --out.

    A print scene (`structures:` or `print:`) is planned as a print: every structure and
    layer with the travels between them; the print flags override the scene's `print:`
    section (on a one-structure scene they make it a print). --out may exist: those files
    of a previous run are replaced, nothing else; SCENE never."""
    from beadpath import api
    from beadpath.scene import Scene
    from beadpath.toolpath import PlanResult

    with bad_input():
        check_dir(out, OUTPUT_NAMES, (scene_path,))
        scene = Scene.load(scene_path)
        overrides = {
            "layer_mode": layer_mode, "join": join, "order": order, "seam": seam,
            "max_layer_shift": max_layer_shift, "lift": lift,
        }  # fmt: skip
        for key, value in overrides.items():
            if value is not None:
                check_print_option(key, value, "--" + key.replace("_", "-"))
        scene = with_print_options(scene, overrides)
        layers = sorted(set(plot_layer or []))
        for k in layers:
            if not scene.is_print() or not 0 <= k < scene.layer_count():
                have = f"0 .. {scene.layer_count() - 1}" if scene.is_print() else "none: not a print"
                raise InvalidInputError.of("--plot-layer", str(k), f"the print's layers are {have}")
        check_dir(out, layer_plot_names(layers), (scene_path,))
        defaults = scene.planner
        name = planner or (defaults.name if defaults else "astar")
        params = dict(defaults.params) if defaults and defaults.name == name else {}
        params.update(parse_params(param))
        if seed is None:
            seed = defaults.seed if defaults else 0
        if scene.is_print():
            printed = api.plan_print(
                scene, name, seed=seed, resolution=resolution, time_limit=time_limit, smooth=smooth,
                fillet_radius=fillet_radius, **params,
            )  # fmt: skip
    if scene.is_print():
        _report_print(printed, scene_path, scene, seed, out, plot, layers)
        return
    with bad_input():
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
    assert isinstance(result, PlanResult)  # a scene that is not a print: one structure
    write_outputs(result, out, plot=plot, inputs=(scene_path,))
    console.print(metrics_table(f"{scene.name or scene_path.name} (seed {seed})", [(result.planner, result)]))
    for leg in result.legs:
        if leg.status != "exact":
            console.print(f"leg {leg.index}: [red]{leg.status}[/]: {escape(leg.reason)}", highlight=False)
    console.print(f"wrote {out}/", highlight=False)
    if not result.exact:
        raise typer.Exit(code=EXIT_NO)


def _report_print(
    result: "PrintResult",
    scene_path: Path,
    scene: "Scene",
    seed: int,
    out: Path,
    plot: bool,
    layers: list[int],
) -> None:
    """Write a print's files (and the plots of ``layers``), print its tables and its
    problems; exit 1 unless exact."""
    write_outputs(result, out, plot=plot, inputs=(scene_path,), layers=layers)
    for table in print_tables(f"{scene.name or scene_path.name} (seed {seed})", result):
        console.print(table)
    labels = stroke_labels(result)
    order = [int(i) for i in result.summary.get("order") or []]
    if order:
        text = ", ".join(f"{i} ({labels[i]})" for i in order[:50]) + (" ..." if len(order) > 50 else "")
        console.print(f"print order: {escape(text)}", highlight=False)
    for problem in print_problems(result):
        console.print(f"[red]{escape(problem)}[/]", highlight=False)
    console.print(f"wrote {out}/", highlight=False)
    if not result.exact:
        raise typer.Exit(code=EXIT_NO)
