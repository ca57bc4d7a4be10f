"""``beadpath simulate``: print a structure online under an events file (issue 17, part 4;
``docs/online.md``, "Simulate").

Runs :func:`beadpath.online.simulate`, writes what
:meth:`~beadpath.online.result.SimulationResult.save` writes and the animation
(:func:`beadpath.online.animate.animate`) into ``--out``, and prints the changes and the
figures. Exit codes: 0 the structure was printed to the end, 1 the machine stopped
(the files are written), 2 bad input (the message names the field, no traceback).

``--out`` is the simulation's own directory: it may not hold an input, and files of an
earlier run in it are replaced only with ``--force`` (an input never).
"""

from __future__ import annotations

import time
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.markup import escape
from rich.table import Table

from beadpath.cli.common import EXIT_NO, Force, bad_input, console, fmt_value, parse_params
from beadpath.cli.output import FILLET_RADIUS_HELP, SMOOTH_HELP
from beadpath.errors import InvalidInputError
from beadpath.outputs import check_dir, same_file, writing

if TYPE_CHECKING:
    from beadpath.online.result import SimulationResult

__all__ = ["SIMULATION_NAMES", "simulate_cmd"]

#: The files ``simulate`` writes into ``--out`` besides the animation's.
SIMULATION_NAMES: tuple[str, ...] = (
    "toolpath.json",
    "toolpath.csv",
    "metrics.json",
    "world.yaml",
    "replans.json",
    "simulation.json",
)
#: The offline plan's files (without ``--no-offline``).
OFFLINE_NAMES: tuple[str, ...] = ("offline/toolpath.json", "offline/toolpath.csv", "offline/metrics.json")
#: The still frame written with the animation.
FRAME_NAME = "frame.png"
#: Most changes listed in the table (the re-plans and stops first); replans.json has all.
MAX_ROWS = 40
#: The animation's formats and files, its default and largest frame counts: those of
#: :mod:`beadpath.online.animate` (pinned by tests/test_online_cli.py), written here so
#: that the command line starts without numpy and pydantic (``beadpath --help``).
ANIMATION_FILES = {"gif": "animation.gif", "html": "animation.html"}
DEFAULT_FRAMES = 120
MAX_FRAMES = 1000


class AnimationFormat(str, Enum):
    """The animation's formats (``--animation``)."""

    gif = "gif"
    html = "html"
    both = "both"


class Strategy(str, Enum):
    """The re-planning strategies (``--strategy``; :data:`beadpath.online.STRATEGIES`,
    pinned by tests/test_online_cli.py)."""

    unclear = "unclear"
    always = "always"


def output_names(offline: bool, formats: tuple[str, ...]) -> tuple[str, ...]:
    """The files a run writes into ``--out``."""
    names = SIMULATION_NAMES + (OFFLINE_NAMES if offline else ())
    names += tuple(ANIMATION_FILES[f] for f in formats)
    return names + ((FRAME_NAME,) if formats else ())


def check_out(out: Path, names: tuple[str, ...], inputs: tuple[Path, ...], force: bool) -> None:
    """Refuse ``out`` when it is a file, holds an input, or holds one of ``names``
    (without ``force``); :class:`InvalidInputError` naming ``--out``."""
    check_dir(out, names, inputs)
    if out.is_dir():
        for src in inputs:
            if src.exists() and any(same_file(out, p) for p in src.resolve().parents):
                raise InvalidInputError(
                    f"invalid --out = {str(out)!r}: it holds an input of this command ({src}); "
                    "choose a directory of the simulation's own"
                )
    if not force:
        there = [n for n in names if (out / n).exists()]
        if there:
            more = f" (and {len(there) - 1} more)" if len(there) > 1 else ""
            raise InvalidInputError(
                f"invalid --out = {str(out)!r}: {there[0]}{more} exists from an earlier run; "
                "use --force to replace, or choose another directory"
            )


def simulate_cmd(
    scene_path: Annotated[
        Path, typer.Argument(metavar="SCENE", help="Scene file (.yaml/.json) with one structure.")
    ],
    events: Annotated[
        Path,
        typer.Option("--events", "-e", help="Events file (.yaml/.json): sensor, hidden obstacles, events."),
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output directory (the simulation's own).")] = Path(
        "sim"
    ),
    planner: Annotated[
        str | None,
        typer.Option(
            "--planner",
            "-p",
            help="Registry name (see `beadpath planners`); default the scene's, or tangent.",
        ),
    ] = None,
    strategy: Annotated[
        Strategy,
        typer.Option(help="Re-plan when the path ahead becomes unclear, or on every change."),
    ] = Strategy.unclear,
    seed: Annotated[
        int | None,
        typer.Option(
            min=0,
            max=2**64 - 1,
            help="Seed of randomised planners and the sensor's noise; default the scene's.",
        ),
    ] = None,
    param: Annotated[
        list[str] | None,
        typer.Option("--param", help="Planner parameter key=value (repeatable), e.g. grid_size=12."),
    ] = None,
    resolution: Annotated[
        float | None,
        typer.Option(help="Arc discretisation for the paper's metrics (mm); default bead width."),
    ] = None,
    time_limit: Annotated[
        float | None, typer.Option(help="Wall-time budget per leg of each plan (s).")
    ] = None,
    smooth: Annotated[str | None, typer.Option(help=SMOOTH_HELP)] = None,
    fillet_radius: Annotated[float | None, typer.Option(help=FILLET_RADIUS_HELP)] = None,
    avoid_beads: Annotated[
        bool,
        typer.Option(
            "--avoid-beads/--no-avoid-beads",
            help="Plan the first path's legs around each other's beads (a re-plan always does).",
        ),
    ] = True,
    offline: Annotated[
        bool,
        typer.Option(
            "--offline/--no-offline",
            help="Also plan with full knowledge (offline/, the competitive ratio).",
        ),
    ] = True,
    animation: Annotated[
        AnimationFormat,
        typer.Option(help="Animation: animation.gif, animation.html (a player) or both."),
    ] = AnimationFormat.gif,
    no_animation: Annotated[
        bool, typer.Option("--no-animation", help="Write no animation (nor frame.png).")
    ] = False,
    frames: Annotated[
        int, typer.Option(min=2, max=MAX_FRAMES, help="Most frames of the animation.")
    ] = DEFAULT_FRAMES,
    force: Force = False,
) -> None:
    """Print SCENE's structure online under EVENTS, re-planning as the site reveals itself.

    Writes to --out: toolpath.json, toolpath.csv, metrics.json (the executed path; its
    scene is world.yaml, every obstacle the site held), replans.json (every change and the
    reaction), simulation.json (the figures), offline/ (the plan with full knowledge) and
    the animation (animation.gif and/or animation.html, and frame.png: the first re-plan).
    Exit 0 printed to the end, 1 stopped, 2 bad input."""
    formats: tuple[str, ...] = ()
    if not no_animation:
        formats = ("gif", "html") if animation is AnimationFormat.both else (animation.value,)
    from beadpath.online import load_events, simulate
    from beadpath.online.animate import animate
    from beadpath.scene import Scene

    inputs = (scene_path, events)
    with bad_input():
        check_out(out, output_names(offline, formats), inputs, force)
        scene = Scene.load(scene_path)
        ev = load_events(events)
        defaults = scene.planner
        name = planner or (defaults.name if defaults else "tangent")
        params: dict[str, Any] = dict(defaults.params) if defaults and defaults.name == name else {}
        params.update(parse_params(param))
        if seed is None:
            seed = defaults.seed if defaults else 0
        t0 = time.perf_counter()
        result = simulate(
            scene, ev, name, offline=offline, strategy=strategy.value, seed=seed, resolution=resolution,
            time_limit=time_limit, smooth=smooth, fillet_radius=fillet_radius, avoid_beads=avoid_beads,
            **params,
        )  # fmt: skip
        wall = time.perf_counter() - t0
        with writing(out):
            result.save(out)
    anim_line = ""
    if formats:
        with bad_input():
            t1 = time.perf_counter()
            _, anim = animate(result, out, formats, frames)
            took = time.perf_counter() - t1
        w, h = anim.size
        anim_line = (
            f"animation: {len(anim.lengths)} frames of {w} x {h} px "
            f"({', '.join(ANIMATION_FILES[f] for f in formats)}, {FRAME_NAME}) in {took:.2f} s"
        )
    console.print(changes_table(result))
    console.print(summary_table(result, wall, scene.name or scene_path.name))
    if anim_line:
        console.print(anim_line, highlight=False)
    console.print(f"wrote {out}/", highlight=False)
    gcode = out / "print.gcode"
    if result.outcome == "completed":
        console.print(
            f"export and verify:\n  beadpath export {out / 'toolpath.json'} --format gcode -o {gcode}\n"
            f"  beadpath verify {gcode} --scene {out / 'world.yaml'}",
            highlight=False,
            markup=False,
        )
    elif (out / "printed.json").exists():
        console.print(
            "the machine stopped: toolpath.json holds the whole structure (a leg ends where the "
            "print stopped, so `beadpath export` refuses it); printed.json is what was printed:\n"
            f"  beadpath export {out / 'printed.json'} --format gcode -o {out / 'printed.gcode'}\n"
            f"  beadpath verify {out / 'printed.gcode'} --scene {out / 'printed-world.yaml'}",
            highlight=False,
            markup=False,
        )
    else:
        console.print(
            "the machine stopped before printing anything: there is no program to export",
            highlight=False,
            markup=False,
        )
    if result.outcome != "completed":
        raise typer.Exit(code=EXIT_NO)


def _short(text: str, n: int) -> str:
    return text if len(text) <= n else text[: n - 1] + "\u2026"


def changes_table(result: SimulationResult) -> Table:
    """The changes and the machine's reactions (the re-plans and stops first when there
    are more than :data:`MAX_ROWS`)."""
    from beadpath.online.animate import ACTED

    changes = result.changes
    shown = changes
    if len(changes) > MAX_ROWS:
        acted = [c for c in changes if c.action in ACTED]
        kept = [c for c in changes if c.action not in ACTED]
        shown = sorted((acted + kept)[:MAX_ROWS], key=lambda c: c.index)
    table = Table(title=f"changes ({len(changes)}; replans.json has each in full)", title_justify="left")
    for h in ("#", "length mm", "time s", "what", "action", "latency ms", "reason"):
        table.add_column(h, justify="right" if h in ("#", "length mm", "time s", "latency ms") else "left")
    style = {"replanned": "green", "stopped": "red"}
    for c in shown:
        action = escape(c.action + (" (late)" if c.late else ""))
        table.add_row(
            str(c.index),
            f"{c.at_length:.1f}",
            f"{c.at_time:.2f}",
            escape(_short(c.what(), 40)),
            f"[{style[c.action]}]{action}[/]" if style.get(c.action) else action,
            f"{c.latency_s * 1e3:.2f}" if c.from_point is not None else "-",
            escape(_short(c.reason, 60)),
        )
    if not changes:
        table.caption = "no change: the site held nothing the start did not know"
    elif len(shown) < len(changes):
        table.caption = f"{len(changes) - len(shown)} kept changes not listed"
    return table


def summary_table(result: SimulationResult, wall_s: float, name: str) -> Table:
    """The outcome and the figures of the run."""
    lat = result.latencies
    s = result.summary()
    offline = result.offline
    off_len = offline.metrics.get("length") if offline is not None and offline.status == "exact" else None
    table = Table(
        title=f"{name}: {result.planner} ({result.strategy})", title_justify="left", show_header=False
    )
    table.add_column("")
    table.add_column("", justify="right")
    outcome = "[green]completed[/]" if result.outcome == "completed" else f"[red]{escape(result.outcome)}[/]"
    table.add_row("outcome", outcome)
    if result.reason:
        table.add_row("reason", escape(_short(result.reason, 100)))
    table.add_row("printed length mm", f"{result.printed_length:.1f}")
    table.add_row("print time s", f"{result.printed_length / result.speed:.1f}")
    table.add_row("changes", str(len(result.changes)))
    table.add_row("re-plans", f"{result.replans} ({s['late_replans']} late)")
    table.add_row(
        "latency max / median ms",
        f"{max(lat) * 1e3:.2f} / {s['latency_s']['median'] * 1e3:.2f}" if lat else "- (no re-plan)",
    )
    if offline is None:
        table.add_row("offline length mm", "- (--no-offline)")
    else:
        table.add_row(
            "offline length mm", fmt_value(off_len, ".1f") if off_len is not None else offline.status
        )
    table.add_row("competitive ratio", fmt_value(result.competitive_ratio, ".4f"))
    table.add_row("simulation wall time ms", f"{result.run_s * 1e3:.1f}")
    table.add_row("with the offline plan ms", f"{wall_s * 1e3:.1f}")
    return table
