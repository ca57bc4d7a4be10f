"""The ``beadpath`` typer app: every command group registered on one app, and :func:`main`.

The commands live one group per module (:mod:`~beadpath.cli.plan`, :mod:`~beadpath.cli.demo`,
:mod:`~beadpath.cli.planners`, :mod:`~beadpath.cli.scene`, :mod:`~beadpath.cli.export`,
:mod:`~beadpath.cli.verify`, :mod:`~beadpath.cli.study`); they parse, call the library
and print. Exit codes: see :mod:`beadpath.cli.common`.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator, MutableMapping
from typing import Annotated, Any

import typer
from typer.core import TyperGroup

from beadpath.errors import BeadpathError

__all__ = ["COMMANDS", "app", "main"]

#: Every command in the help's order: name -> (module, attribute: a command function or a
#: typer sub-app, its one-line help). A command's module is imported only when that command
#: runs or shows its own help, so ``beadpath plan`` does not import the other commands;
#: the help line is the command's own (its docstring's first line or its sub-app's help;
#: a test keeps them equal).
COMMANDS: dict[str, tuple[str, str, str]] = {
    "export": (
        "beadpath.cli.export",
        "export_cmd",
        "Export TOOLPATH as G-code, ABB RAPID, KUKA KRL, print-points (CSV/JSON) or SVG.",
    ),
    "verify": (
        "beadpath.cli.verify",
        "verify_cmd",
        "Check every move of PROGRAM: workspace, clearance, crossings, and the toolpath if given.",
    ),
    "view": (
        "beadpath.cli.view",
        "view_cmd",
        "Write one self-contained HTML page (no network) to view TOOLPATH_OR_PROGRAM.",
    ),
    "plan": (
        "beadpath.cli.plan",
        "plan",
        "Plan SCENE; write toolpath.json, toolpath.csv, metrics.json and plot.png/.svg to --out.",
    ),
    "simulate": (
        "beadpath.cli.simulate",
        "simulate_cmd",
        "Print SCENE's structure online under EVENTS, re-planning as the site reveals itself.",
    ),
    "demo": (
        "beadpath.cli.demo",
        "demo",
        "The paper's four headline cases with every registered planner; tables and plots.",
    ),
    "online": (
        "beadpath.cli.online",
        "online_cmd",
        "Print SCENE online: obstacle events as JSON lines on stdin, G-code on stdout.",
    ),
    "planners": (
        "beadpath.cli.planners",
        "list_planners",
        "List the registered planners, their capabilities and parameters.",
    ),
    "study": (
        "beadpath.cli.study",
        "study_app",
        "Run the paper's study or your own: resumable, parallel, on Dask.",
    ),
    "scene": (
        "beadpath.cli.scene",
        "scene_app",
        "Make scene files and their schema; show what a scene holds.",
    ),
}


class _Commands(MutableMapping[str, Any]):
    """The top-level commands by name: every name of :data:`COMMANDS`, each imported and
    built on first access (plus any command added later)."""

    def __init__(self, markup: Any) -> None:
        self.markup = markup
        self.built: dict[str, Any] = {}

    def __getitem__(self, name: str) -> Any:
        if name not in self.built:
            if name not in COMMANDS:
                raise KeyError(name)
            module, attr, _ = COMMANDS[name]
            self.built[name] = _build(name, module, attr, self.markup)
        return self.built[name]

    def __contains__(self, name: object) -> bool:
        return name in COMMANDS or name in self.built

    def __iter__(self) -> Iterator[str]:
        return iter([*COMMANDS, *(n for n in self.built if n not in COMMANDS)])

    def __len__(self) -> int:
        return len(COMMANDS) + sum(n not in COMMANDS for n in self.built)

    def __setitem__(self, name: str, cmd: Any) -> None:
        self.built[name] = cmd

    def __delitem__(self, name: str) -> None:
        raise TypeError(f"the command {name!r} cannot be removed")


class _LazyGroup(TyperGroup):
    """The top-level group: its commands are built from :data:`COMMANDS` on first use;
    while the group's own help is written, a stand-in with each command's help line."""

    _listing = False

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.commands = _Commands(self.rich_markup_mode)

    def list_commands(self, ctx: Any) -> list[str]:
        """The command names, in the help's order."""
        return list(self.commands)

    def get_command(self, ctx: Any, cmd_name: str) -> Any:
        """The command ``cmd_name``, or None."""
        if self._listing and cmd_name in COMMANDS:
            short = COMMANDS[cmd_name][2]
            return typer.core.TyperCommand(cmd_name, help=short, short_help=short)
        return self.commands.get(cmd_name)

    def format_help(self, ctx: Any, formatter: Any) -> None:
        """The group's help, listing the commands without importing them."""
        self._listing = True
        try:
            super().format_help(ctx, formatter)
        finally:
            self._listing = False


def _build(name: str, module: str, attr: str, markup: Any) -> Any:
    """The click command of ``module.attr`` (a function or a typer sub-app) named ``name``."""
    import importlib

    from typer.main import get_command_from_info, get_group
    from typer.models import CommandInfo

    obj = getattr(importlib.import_module(module), attr)
    if isinstance(obj, typer.Typer):
        group = get_group(obj)
        group.name = name
        return group
    info = CommandInfo(name=name, callback=obj)
    return get_command_from_info(info, pretty_exceptions_short=True, rich_markup_mode=markup)


#: The help's markup: ``None``, click's plain help. With rich's boxed help (``"rich"``) a
#: ``--help`` imports ``typer.rich_utils`` (rich's console, markdown, syntax, traceback:
#: 42 % of the instructions of ``beadpath --help``); the commands' tables still use rich.
HELP_MARKUP: Any = None

app = typer.Typer(
    help="beadpath: obstacle-avoiding toolpaths for robotic additive manufacturing.",
    no_args_is_help=True,
    rich_markup_mode=HELP_MARKUP,
    pretty_exceptions_enable=False,
    add_completion=False,
    cls=_LazyGroup,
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


def main() -> None:
    """Entry point of the ``beadpath`` script."""
    try:
        app()
    except BeadpathError as exc:  # anything that slipped past a command's own handling
        from beadpath.cli.common import EXIT_BAD_INPUT, err_console  # rich: not for --help

        err_console.print(f"error: {exc}", highlight=False, markup=False)
        sys.exit(EXIT_BAD_INPUT)
