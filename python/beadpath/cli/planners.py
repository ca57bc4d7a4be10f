"""``beadpath planners``: the planner registry as a table or JSON."""

from __future__ import annotations

import json
from dataclasses import asdict
from typing import Annotated

import typer
from rich.table import Table

from beadpath.cli.common import console

__all__ = ["CAPABILITIES", "list_planners"]

#: The capability flags shown, in order.
CAPABILITIES: tuple[str, ...] = ("complete", "optimal", "any_angle", "randomized")


def list_planners(
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
) -> None:
    """List the registered planners, their capabilities and parameters."""
    from beadpath import api

    infos = api.planners()
    if as_json:
        typer.echo(json.dumps([asdict(p) for p in infos], indent=2))
        return
    table = Table(title="planners", show_lines=True)
    for col in ("name", "summary", "capabilities", "parameter", "default", "range", "doc"):
        table.add_column(col)
    for p in infos:
        caps = ", ".join(k for k in CAPABILITIES if getattr(p, k))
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
