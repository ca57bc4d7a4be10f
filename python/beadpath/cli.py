"""The ``beadpath`` command line (typer): parse, call the API, print.

Exit codes: 0 every leg has a clear path; 1 some leg has none (reasons printed);
2 bad input (the message, no traceback).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from beadpath import api
from beadpath.errors import BeadpathError
from beadpath.export.cli import register_commands
from beadpath.scene import Scene
from beadpath.study.cli import study_app

__all__ = ["DEMO_CASES", "PAPER_PLANNERS", "app", "demo_scene", "main"]

#: The paper's four planners; ``demo`` runs those of them that are registered.
PAPER_PLANNERS: tuple[str, ...] = ("dijkstra", "astar", "rrt", "prm")

#: The paper's four headline cases: (name, structure, arrangement, obstacle count).
DEMO_CASES: tuple[tuple[str, str, str, int], ...] = (
    ("random-open-256", "open", "random", 256),
    ("random-closed-64", "closed", "random", 64),
    ("periodic-open-128", "open", "periodic", 128),
    ("periodic-closed-128", "closed", "periodic", 128),
)

#: First seed tried for the demo scenes, and the planners' seed.
DEMO_SEED = 1


def demo_scene(structure: str, arrangement: str, count: int) -> tuple[Scene, int]:
    """The demo scene of a headline case and its seed.

    The paper reports its headline cases on instances where every vertex is clear (no
    planner can print through a vertex inside an obstacle's clearance), so the demo takes
    the first seed from :data:`DEMO_SEED` whose scene has all vertices clear.
    """
    for seed in range(DEMO_SEED, DEMO_SEED + 1000):
        scene = Scene.paper(structure=structure, arrangement=arrangement, count=count, seed=seed)
        if not scene.blocked_vertices():
            return scene, seed
    return Scene.paper(structure=structure, arrangement=arrangement, count=count, seed=DEMO_SEED), DEMO_SEED


_SMOOTH_HELP = "Smoothing after planning: none, shortcut, fillet or both."
_FILLET_RADIUS_HELP = "Smallest fillet radius (mm); default half the bead width."

#: Metric columns of the tables: (key, header, format).
_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("roughness", "roughness °", ".2f"),
    ("turns", "turns", ".1f"),
    ("offset", "offset mm", ".1f"),
    ("rmse", "rmse mm", ".1f"),
    ("deviation", "deviation", ".3f"),
    ("length", "length mm", ".1f"),
    ("sharpest_corner", "sharpest °", ".1f"),
    ("min_clearance", "min clear mm", ".2f"),
)

app = typer.Typer(
    help="beadpath: obstacle-avoiding toolpaths for robotic additive manufacturing.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)
scene_app = typer.Typer(help="Make scene files and their schema.", no_args_is_help=True)
app.add_typer(study_app, name="study")
app.add_typer(scene_app, name="scene")

register_commands(app)  # beadpath export, beadpath verify
# Wide tables when the output is not a terminal (files, CI logs); the terminal's width otherwise.
console = Console(width=None if sys.stdout.isatty() else 160)
err_console = Console(stderr=True, width=None if sys.stderr.isatty() else 160)


class BadInput(typer.Exit):
    """Bad input: the message was printed; exit code 2."""

    def __init__(self, message: str) -> None:
        err_console.print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)
        super().__init__(code=2)


def _fmt(value: Any, spec: str) -> str:
    if value is None:
        return "-"
    if isinstance(value, float) and math.isinf(value):
        return "inf"
    return format(value, spec)


def _parse_params(items: list[str] | None) -> dict[str, float]:
    params: dict[str, float] = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise BadInput(f"invalid --param = {item!r}: expected key=value, e.g. grid_size=12")
        try:
            params[key] = float(value)
        except ValueError:
            raise BadInput(f"invalid {key} = {value!r}: must be a number") from None
    return params


def _metrics_table(title: str, rows: list[tuple[str, api.PlanResult]]) -> Table:
    table = Table(title=title, title_justify="left")
    table.add_column("planner")
    table.add_column("status")
    for _, header, _ in _COLUMNS:
        table.add_column(header, justify="right")
    table.add_column("runtime ms", justify="right")
    for name, result in rows:
        m = result.metrics
        exact = sum(leg.status == "exact" for leg in result.legs)
        status = f"{result.status} {exact}/{len(result.legs)}"
        style = "green" if result.status == "exact" else "red"
        table.add_row(
            name,
            f"[{style}]{status}[/]",
            *(_fmt(m.get(key), spec) for key, _, spec in _COLUMNS),
            f"{result.runtime_s * 1e3:.2f}",
        )
    return table


def _write_outputs(result: api.PlanResult, out: Path, title: str | None = None) -> None:
    from beadpath.plot import plot_result

    result.save(out)
    plot_result(result, out / "plot.png", out / "plot.svg", title=title)


@app.command()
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
        int | None, typer.Option(help="Seed for randomised planners; default: the scene's.")
    ] = None,
    resolution: Annotated[
        float | None,
        typer.Option(help="Arc discretisation for the paper's metrics (mm); default bead width."),
    ] = None,
    time_limit: Annotated[float | None, typer.Option(help="Wall-time budget per leg (s).")] = None,
    smooth: Annotated[str | None, typer.Option(help=_SMOOTH_HELP)] = None,
    fillet_radius: Annotated[float | None, typer.Option(help=_FILLET_RADIUS_HELP)] = None,
    plot: Annotated[bool, typer.Option(help="Write plot.png and plot.svg.")] = True,
) -> None:
    """Plan SCENE; write toolpath.json, toolpath.csv, metrics.json and plot.png/.svg to --out."""
    try:
        scene = Scene.load(scene_path)
        defaults = scene.planner
        name = planner or (defaults.name if defaults else "astar")
        params = dict(defaults.params) if defaults and defaults.name == name else {}
        params.update(_parse_params(param))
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
            **params,
        )
    except BeadpathError as exc:
        raise BadInput(str(exc)) from None
    if plot:
        _write_outputs(result, out)
    else:
        result.save(out)
    console.print(
        _metrics_table(f"{scene.name or scene_path.name} (seed {seed})", [(result.planner, result)])
    )
    for leg in result.legs:
        if leg.status != "exact":
            console.print(f"leg {leg.index}: [red]{leg.status}[/]: {escape(leg.reason)}", highlight=False)
    console.print(f"wrote {out}/", highlight=False)
    if not result.exact:
        raise typer.Exit(code=1)


@app.command()
def demo(
    out: Annotated[Path, typer.Option("--out", "-o", help="Output directory.")] = Path("demo-out"),
    plot: Annotated[bool, typer.Option(help="Write a plot per case and planner.")] = True,
    smooth: Annotated[
        str | None, typer.Option(help=_SMOOTH_HELP + " Adds a smoothed row after each planner's.")
    ] = None,
    fillet_radius: Annotated[float | None, typer.Option(help=_FILLET_RADIUS_HELP)] = None,
) -> None:
    """The paper's four headline cases with every registered planner; tables and plots.

    The paper's four planners come first, then beadpath's own. Random cases use the first
    seed from 1 whose vertices are all clear (printed in the table title).
    """
    registered = [p.name for p in api.planners()]
    names = [n for n in PAPER_PLANNERS if n in registered]
    names += [n for n in registered if n not in PAPER_PLANNERS]
    for case, structure, arrangement, count in DEMO_CASES:
        scene, scene_seed = demo_scene(structure, arrangement, count)
        rows = []
        variants = [(None, "")] + ([(smooth, f" +{smooth}")] if smooth not in (None, "none") else [])
        for name in names:
            for mode, suffix in variants:
                try:
                    result = api.plan(scene, name, seed=DEMO_SEED, smooth=mode, fillet_radius=fillet_radius)
                except BeadpathError as exc:
                    raise BadInput(str(exc)) from None
                target = out / case / (f"{name}-{mode}" if suffix else name)
                if plot:
                    _write_outputs(result, target, title=case + suffix)
                else:
                    result.save(target)
                rows.append((name + suffix, result))
        seed_note = f", scene seed {scene_seed}" if arrangement == "random" else ""
        title = f"{case}: {count} {arrangement} obstacles, {structure}{seed_note}"
        console.print(_metrics_table(title, rows))
    console.print(
        "metrics: mean over exact legs; paper metrics on points at the bead width (20 mm); "
        "roughness wrapped to (-180, 180]",
        highlight=False,
    )
    console.print(f"wrote {out}/", highlight=False)


@app.command("planners")
def list_planners(
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
) -> None:
    """List the registered planners, their capabilities and parameters."""
    infos = api.planners()
    if as_json:
        from dataclasses import asdict

        typer.echo(json.dumps([asdict(p) for p in infos], indent=2))
        return
    table = Table(title="planners", show_lines=True)
    for col in ("name", "summary", "capabilities", "parameter", "default", "range", "doc"):
        table.add_column(col)
    for p in infos:
        caps = ", ".join(k for k in ("complete", "optimal", "any_angle", "randomized") if getattr(p, k))
        first = True
        for prm in p.params or [None]:
            cells = ["", "", ""] if not first else [p.name, p.summary, caps or "-"]
            if prm is None:
                table.add_row(*cells, "-", "", "", "")
            else:
                kind = " (integer)" if prm.integer else ""
                table.add_row(
                    *cells, prm.name, f"{prm.default:g}", f"[{prm.min:g}, {prm.max:g}]{kind}", prm.doc
                )
            first = False
    console.print(table)


@scene_app.command("paper")
def scene_paper(
    structure: Annotated[str, typer.Option(help="open or closed.")] = "closed",
    arrangement: Annotated[str, typer.Option(help="random or periodic.")] = "random",
    count: Annotated[int, typer.Option(min=0, help="Number of obstacles.")] = 64,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the random arrangement.")] = 1,
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="Scene file (.yaml/.json); stdout when omitted.")
    ] = None,
) -> None:
    """Write a scene of the paper (800 x 800 mm, bead 20 mm, clearance 20 mm, point obstacles)."""
    try:
        scene = Scene.paper(structure=structure, arrangement=arrangement, count=count, seed=seed)  # type: ignore[arg-type]
        if output is None:
            typer.echo(scene.to_yaml(), nl=False)
        else:
            scene.save(output)
            console.print(f"wrote {output}", highlight=False)
    except BeadpathError as exc:
        raise BadInput(str(exc)) from None


@scene_app.command("schema")
def scene_schema(
    output: Annotated[Path | None, typer.Option("--output", "-o", help="File; stdout when omitted.")] = None,
) -> None:
    """Print or write the JSON Schema of the scene format."""
    text = json.dumps(Scene.json_schema(), indent=2) + "\n"
    if output is None:
        typer.echo(text, nl=False)
    else:
        output.write_text(text, encoding="utf-8")


def main() -> None:
    """Entry point of the ``beadpath`` script."""
    try:
        app()
    except BeadpathError as exc:  # anything that slipped past a command's own handling
        err_console.print(f"error: {exc}", highlight=False, markup=False)
        sys.exit(2)


if __name__ == "__main__":
    main()
