"""``beadpath online``: print a scene's structure online as a streaming process for a
real machine (:mod:`beadpath.online.stream`).

Obstacle events come in as JSON lines on standard input (``{"add": {"circles": [[x, y,
r]]}}``, ``{"remove": [3]}``, ``{"move": {"id": 4, "by": [10, 0]}}``, ``"hidden": true``),
each applied where the nozzle is; G-code goes out on standard output a line at a time,
only for pieces inside the committed look-ahead; status goes to standard error. The
last line of the program is ``; beadpath: completed: ...`` or ``; beadpath: stopped:
<reason>``. Exit codes: 0 completed; 1 stopped (a change left no clear way to finish, or
the committed look-ahead unclear); 2 bad input (the scene, events, settings or an
option, before anything is written; a bad stdin line is skipped with a warning and
makes the exit code 2 at the end, or stops the print at once with ``--strict``); 130
interrupted (Ctrl-C: the program ends after the lines already sent). An output that
closes stops the print (exit 1).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Annotated

import typer

from beadpath.cli.common import bad_input, err_console, or_list, parse_params
from beadpath.outputs import check_dir, writing

__all__ = ["OUT_NAMES", "online_cmd"]

#: The files ``--out`` receives (:meth:`SimulationResult.save` without the offline plan).
OUT_NAMES = ("toolpath.json", "toolpath.csv", "metrics.json", "world.yaml", "replans.json", "simulation.json")


#: The formats a stream writes (:data:`beadpath.online.stream.FORMATS`) and the
#: re-planning strategies (:data:`beadpath.online.STRATEGIES`), copied so the help
#: needs no library import (tests/test_online_stream.py keeps them equal).
FORMATS = ("gcode",)
STRATEGIES = ("unclear", "always")


def online_cmd(
    scene_path: Annotated[Path, typer.Argument(metavar="SCENE", help="Scene file (.yaml, .yml or .json).")],
    planner: Annotated[
        str, typer.Option("--planner", "-p", help="Registry name (see `beadpath planners`).")
    ] = "tangent",
    events_path: Annotated[
        Path | None,
        typer.Option(
            "--events",
            help="Events file (sensor, lookahead, speed, hidden obstacles, timed events), as "
            "`beadpath simulate` reads it.",
        ),
    ] = None,
    fmt: Annotated[
        str,
        typer.Option("--format", "-f", help=or_list(list(FORMATS)) + " (RAPID and KRL cannot be streamed)."),
    ] = "gcode",
    settings: Annotated[
        str | None,
        typer.Option(
            "--settings", "-s", help="Export settings YAML or a profile name; default generic-marlin."
        ),
    ] = None,
    time_scale: Annotated[
        float,
        typer.Option(
            "--time-scale",
            help="Run the clock this many times faster than real time; 0: as fast as possible "
            "(only the stdin lines already arrived are applied).",
        ),
    ] = 1.0,
    strict: Annotated[
        bool, typer.Option("--strict", help="Stop at a bad stdin line (exit 2) instead of skipping it.")
    ] = False,
    strategy: Annotated[str, typer.Option(help=f"Re-planning: {or_list(list(STRATEGIES))}.")] = "unclear",
    param: Annotated[
        list[str] | None,
        typer.Option("--param", help="Planner parameter key=value (repeatable), e.g. grid_size=12."),
    ] = None,
    seed: Annotated[int, typer.Option(min=0, max=2**64 - 1, help="Seed (planners, sensor noise).")] = 0,
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            help="Also write the executed toolpath, world.yaml (every obstacle) and the re-plan log here "
            "at the end.",
        ),
    ] = None,
) -> None:
    """Print SCENE online: obstacle events as JSON lines on stdin, G-code on stdout.

    A line is written only once its piece is inside the committed look-ahead (never
    re-planned). The last line is `; beadpath: completed: ...` or `; beadpath: stopped:
    <reason>`; exit 0 completed, 1 stopped, 2 bad input (a bad stdin line is skipped and
    counted, or stops the print with --strict), 130 interrupted."""
    with bad_input():
        from beadpath.online.events import load_events
        from beadpath.online.stream import LineReader, Stream, check_format
        from beadpath.scene import Scene

        check_format(fmt)
        inputs = (
            scene_path,
            events_path,
            *([Path(settings)] if settings and Path(settings).exists() else []),
        )
        if out is not None:
            check_dir(out, OUT_NAMES, inputs)
        scene = Scene.load(scene_path)
        events = load_events(events_path) if events_path is not None else None
        stream = Stream(
            scene,
            events,
            planner,
            settings=settings,
            out=sys.stdout,
            err=sys.stderr,
            time_scale=time_scale,
            strict=strict,
            strategy=strategy,
            seed=seed,
            **parse_params(param),
        )
        stream.start()
    code = stream.run(LineReader(sys.stdin.buffer))
    if stream.broken:  # nothing more can reach the closed output (not even Python's last flush)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    if out is not None:
        with bad_input(), writing(out):
            stream.result().save(out)
        err_console.print(f"wrote {out}/", highlight=False)
    raise typer.Exit(code=code)
