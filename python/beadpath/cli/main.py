"""The ``beadpath`` typer app: every command group registered on one app, and :func:`main`.

The commands live one group per module (:mod:`~beadpath.cli.plan`, :mod:`~beadpath.cli.demo`,
:mod:`~beadpath.cli.planners`, :mod:`~beadpath.cli.scene`, :mod:`~beadpath.cli.export`,
:mod:`~beadpath.cli.verify`, :mod:`~beadpath.cli.study`); they parse, call the library
and print. Exit codes: see :mod:`beadpath.cli.common`.
"""

from __future__ import annotations

import sys
from typing import Annotated

import typer

from beadpath.cli.common import EXIT_BAD_INPUT, err_console
from beadpath.cli.demo import demo
from beadpath.cli.export import export_cmd
from beadpath.cli.online import online_cmd
from beadpath.cli.plan import plan
from beadpath.cli.planners import list_planners
from beadpath.cli.scene import scene_app
from beadpath.cli.simulate import simulate_cmd
from beadpath.cli.study import study_app
from beadpath.cli.verify import verify_cmd
from beadpath.cli.view import view_cmd
from beadpath.errors import BeadpathError

__all__ = ["app", "main"]

app = typer.Typer(
    help="beadpath: obstacle-avoiding toolpaths for robotic additive manufacturing.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)


def _version(value: bool) -> None:
    """``--version``: print the package version and stop."""
    if value:
        from beadpath._core import __version__

        typer.echo(f"beadpath {__version__}")
        raise typer.Exit()


@app.callback()
def _options(
    version: Annotated[
        bool | None,
        typer.Option("--version", callback=_version, is_eager=True, help="Print the version and exit."),
    ] = None,
) -> None:
    """beadpath: obstacle-avoiding toolpaths for robotic additive manufacturing."""


# The order of the help's command list.
app.command("export")(export_cmd)
app.command("verify")(verify_cmd)
app.command("view")(view_cmd)
app.command("plan")(plan)
app.command("simulate")(simulate_cmd)
app.command("demo")(demo)
app.command("online")(online_cmd)
app.command("planners")(list_planners)
app.add_typer(study_app, name="study")
app.add_typer(scene_app, name="scene")


def main() -> None:
    """Entry point of the ``beadpath`` script."""
    try:
        app()
    except BeadpathError as exc:  # anything that slipped past a command's own handling
        err_console.print(f"error: {exc}", highlight=False, markup=False)
        sys.exit(EXIT_BAD_INPUT)
