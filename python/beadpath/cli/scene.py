"""``beadpath scene``: write scene files of the paper, import scenes (formats: the io
registry), the scene format's JSON Schema, and look at a scene (``info``, ``plot``)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from beadpath.cli.common import Force, bad_input, console, err_console, or_list
from beadpath.errors import InvalidInputError
from beadpath.outputs import check_files, writing

if TYPE_CHECKING:
    from beadpath.scene import Scene

#: The site import formats (``--format``), in the io registry's order; the registry
#: (:data:`beadpath.io.IMPORTERS`) is imported when a command runs, and a test keeps the
#: two equal.
IMPORT_FORMAT_NAMES: tuple[str, ...] = ("dxf", "ros", "geojson", "ifc", "las", "ply")

__all__ = ["scene_app", "scene_import", "scene_info", "scene_paper", "scene_plot", "scene_schema"]

scene_app = typer.Typer(
    help="Make scene files and their schema; show what a scene holds.",
    no_args_is_help=True,
    rich_markup_mode=None,
)


@scene_app.command("paper")
def scene_paper(
    structure: Annotated[str, typer.Option(help="open or closed.")] = "closed",
    arrangement: Annotated[str, typer.Option(help="random or periodic.")] = "random",
    count: Annotated[int, typer.Option(min=0, max=1_000_000, help="Number of obstacles.")] = 64,
    seed: Annotated[
        int | None,
        typer.Option(
            min=0,
            max=2**64 - 1,
            help="Seed of the random arrangement; default a feasible one: the first seed from 1 "
            "whose structure has a clear path (closed random 64: 5; open random 128 and 256, "
            "closed random 32: 1), else 1.",
            show_default=False,
        ),
    ] = None,
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="Scene file (.yaml/.json); stdout when omitted.")
    ] = None,
    force: Force = False,
) -> None:
    """Write a scene of the paper (800 x 800 mm, bead 20 mm, clearance 20 mm, point obstacles).

    Without --seed a random case gets a feasible seed (every leg has a clear path), and
    the seed is said on stderr."""
    from beadpath.paper import default_seed
    from beadpath.scene import Scene

    with bad_input():
        if output is not None:
            check_files([output], force=force)
        if seed is None:
            seed, feasible = default_seed(structure, arrangement, count)
            if arrangement == "random":
                how = "a feasible seed (every leg has a clear path)" if feasible else "not checked feasible"
                err_console.print(f"seed {seed}: {how}; choose another with --seed", highlight=False)
        scene = Scene.paper(structure=structure, arrangement=arrangement, count=count, seed=seed)  # type: ignore[arg-type]
        _emit(scene, output)


def _pair(text: str | None, field: str, sep: str) -> tuple[float, float] | None:
    """``A<sep>B`` as two finite numbers (``--height 0:3000``, ``--origin 5e5,4e6``)."""
    if text is None:
        return None
    a, mid, b = text.partition(sep)
    try:
        x, y = float(a), float(b)
    except ValueError:
        x = y = math.nan
    if not mid or not (math.isfinite(x) and math.isfinite(y)):
        raise InvalidInputError.of(field, repr(text), f"must read A{sep}B with two finite numbers")
    return x, y


@scene_app.command("import")
def scene_import(
    sources: Annotated[
        list[Path],
        typer.Argument(metavar="FILE...", help="The site files to import (merged into one scene)."),
    ],
    fmt: Annotated[
        str | None,
        typer.Option(
            "--format", "-f", help=or_list(list(IMPORT_FORMAT_NAMES)) + "; default by suffix, then content."
        ),
    ] = None,
    units: Annotated[
        str | None, typer.Option(help="Length unit of the files (mm, cm, m, in, ft); default the file's own.")
    ] = None,
    layers: Annotated[
        list[str] | None,
        typer.Option(
            "--layers",
            "-l",
            metavar="ROLE=PATTERN",
            help="Layer roles (obstacle, structure, workspace, ignore) by name pattern, e.g. "
            "obstacle=COL*; repeat; the defaults after (docs/sites.md).",
        ),
    ] = None,
    height: Annotated[
        str | None,
        typer.Option(metavar="Z0:Z1", help="The print's band of heights (mm): the IFC cut, the scan's band."),
    ] = None,
    line_width: Annotated[
        float | None, typer.Option(help="Width (mm) of open lines that have none (pipes, walls as lines).")
    ] = None,
    tolerance: Annotated[
        float | None, typer.Option(help="Most error (mm) of a flattened curve, always outside it.")
    ] = None,
    cell: Annotated[float | None, typer.Option(help="Raster cell side (mm) of a scan.")] = None,
    ground: Annotated[
        float | None, typer.Option(help="Ground height (mm) of a scan; default estimated.")
    ] = None,
    min_cluster: Annotated[
        int | None, typer.Option(help="Drop scan clusters of fewer cells (noise).")
    ] = None,
    unknown: Annotated[
        str | None, typer.Option(help="Unknown cells of a map: obstacle (default) or free.")
    ] = None,
    origin: Annotated[
        str | None,
        typer.Option(metavar="X,Y", help="A point subtracted first (file units), e.g. a UTM origin."),
    ] = None,
    holes: Annotated[
        str | None,
        typer.Option(
            help="DXF: closed outlines nested on a layer become holes (nested, the default) or not (filled)."
        ),
    ] = None,
    crs: Annotated[
        str | None, typer.Option(help="The files' CRS when they do not say (GeoJSON), e.g. EPSG:4326.")
    ] = None,
    to_crs: Annotated[
        str | None, typer.Option(help="The metric CRS geographic coordinates go to; default the UTM zone.")
    ] = None,
    bead_width: Annotated[float, typer.Option(help="Bead width (mm).")] = 20.0,
    clearance: Annotated[
        float | None, typer.Option(help="Clearance (mm); default half the bead width.")
    ] = None,
    structure: Annotated[int, typer.Option(help="Which of the files' structures to print (0 = first).")] = 0,
    margin: Annotated[
        float | None, typer.Option(help="Room (mm) around everything when no file gives the workspace.")
    ] = None,
    name: Annotated[str | None, typer.Option(help="The scene's name; default the first file's stem.")] = None,
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="Scene file (.yaml/.json); stdout when omitted.")
    ] = None,
    force: Force = False,
) -> None:
    """Import a site (obstacles, structure, workspace) from DXF, ROS map, GeoJSON, IFC,
    LAS/LAZ or PLY files, merged into one scene; no FILE is ever replaced."""
    from beadpath.io import import_files
    from beadpath.io.assemble import merge_parts
    from beadpath.io.roles import parse_role_patterns

    with bad_input():
        if output is not None:
            check_files([output], sources, force=force)
        parse_role_patterns(layers)  # a bad ROLE=PATTERN is named before any file is read
        options = {
            "units": units,
            "layers": layers or None,
            "height": _pair(height, "height", ":"),
            "line_width": line_width,
            "tolerance": tolerance,
            "cell": cell,
            "ground": ground,
            "min_cluster": min_cluster,
            "unknown": unknown,
            "origin": _pair(origin, "origin", ","),
            "holes": holes,
            "crs": crs,
            "to_crs": to_crs,
        }
        parts = merge_parts(import_files(list(sources), fmt, **options))
        scene = parts.to_scene(
            bead_width=bead_width,
            clearance=clearance,
            structure=structure,
            margin=margin,
            name=name,
            height=options["height"],
        )
        for w in parts.warnings:
            err_console.print(f"warning: {w}", highlight=False, markup=False)
        _emit(scene, output)


@scene_app.command("schema")
def scene_schema(
    output: Annotated[Path | None, typer.Option("--output", "-o", help="File; stdout when omitted.")] = None,
    force: Force = False,
) -> None:
    """Print or write the JSON Schema of the scene format."""
    from beadpath.scene import Scene

    text = json.dumps(Scene.json_schema(), indent=2) + "\n"
    if output is None:
        typer.echo(text, nl=False)
    else:
        with bad_input():
            check_files([output], force=force)
            with writing(output):
                output.write_text(text, encoding="utf-8")


def _emit(scene: Scene, output: Path | None) -> None:
    """Print ``scene`` as YAML, or save it to ``output`` and say so."""
    if output is None:
        typer.echo(scene.to_yaml(), nl=False)
    else:
        with writing(output):
            scene.save(output)
        console.print(f"wrote {output}", highlight=False)


#: The ``SCENE`` argument of ``scene info`` and ``scene plot``.
SceneArg = Annotated[Path, typer.Argument(metavar="SCENE", help="Scene file (.yaml, .yml or .json).")]


@scene_app.command("info")
def scene_info(
    scene_path: SceneArg,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
    every: Annotated[
        bool, typer.Option("--all", help="List every obstacle with its source (not only a summary).")
    ] = False,
) -> None:
    """Print what SCENE holds: obstacles per kind, what the planners see, bounds, the
    structure, obstacles left out by height, and the source of each obstacle (with the
    obstacle ids other commands use: circles first, then polygons, regions, polylines, rasters)."""
    from beadpath.cli.sceneview import print_info
    from beadpath.scene import Scene

    with bad_input():
        scene = Scene.load(scene_path)
        print_info(scene, scene_path, as_json=as_json, every=every)


@scene_app.command("plot")
def scene_plot(
    scene_path: SceneArg,
    output: Annotated[
        list[Path],
        typer.Option("--output", "-o", help="Figure file: .png, .svg or .pdf (repeat for several)."),
    ],
    clearance: Annotated[
        bool, typer.Option("--clearance", help="Draw the clearance zones (obstacles grown by the clearance).")
    ] = False,
    title: Annotated[str | None, typer.Option(help="Title; default the scene's name.")] = None,
    dpi: Annotated[int, typer.Option(min=20, max=1200, help="Resolution of a PNG (dots per inch).")] = 110,
    force: Force = False,
) -> None:
    """Draw SCENE: the workspace, every obstacle as itself coloured by its source layer
    (grey when left out by height), the structure with its vertices numbered.

    Each obstacle carries its id (the numbers errors and `scene info` use) and a scale
    bar sits right of the plot."""
    from beadpath.plot import check_plot_paths, plot_scene
    from beadpath.scene import Scene

    with bad_input():
        check_files(output, [scene_path], force=force)
        outs = check_plot_paths(output)
        scene = Scene.load(scene_path)
        with writing(outs[0]):
            plot_scene(scene, outs, clearance=clearance, title=title, dpi=dpi)
    for p in outs:
        console.print(f"wrote {p}", highlight=False)
