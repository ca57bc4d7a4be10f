"""``beadpath demo``: the paper's headline cases with every registered planner.

The tables are printed and also written into the output directory: ``tables.md`` (one
Markdown table per case, the columns of the printed ones) and ``metrics.csv`` (one row
per case and planner, every metric).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Annotated

import typer

from beadpath.cli.common import bad_input, console
from beadpath.cli.output import FILLET_RADIUS_HELP, SMOOTH_HELP

__all__ = ["DEMO_FILES", "demo"]

#: The files ``demo`` writes at the top of its output directory (besides one directory per case).
DEMO_FILES: tuple[str, ...] = ("tables.md", "metrics.csv")

#: Footnote of the tables.
_NOTE = (
    "metrics: mean over exact legs; paper metrics on points at the bead width (20 mm); "
    "roughness wrapped to (-180, 180]"
)


def demo(
    out: Annotated[Path, typer.Option("--out", "-o", help="Output directory.")] = Path("demo-out"),
    plot: Annotated[bool, typer.Option(help="Write a plot per case and planner.")] = True,
    smooth: Annotated[
        str | None, typer.Option(help=SMOOTH_HELP + " Adds a smoothed row after each planner's.")
    ] = None,
    fillet_radius: Annotated[float | None, typer.Option(help=FILLET_RADIUS_HELP)] = None,
) -> None:
    """The paper's four headline cases with every registered planner; tables and plots.

    The paper's four planners come first, then beadpath's own. Random cases use the first
    seed from 1 whose vertices are all clear (printed in the table title). The tables are
    also written to OUT/tables.md and OUT/metrics.csv.
    """
    from beadpath import api
    from beadpath.cli.output import metrics_table, write_outputs
    from beadpath.outputs import check_dir, writing
    from beadpath.paper import DEMO_CASES, DEMO_SEED, demo_scene, planner_order

    with bad_input():
        check_dir(out, DEMO_FILES)
    names = planner_order([p.name for p in api.planners()])
    variants = [(None, "")] + ([(smooth, f" +{smooth}")] if smooth not in (None, "none") else [])
    tables: list[tuple[str, list]] = []
    for case, structure, arrangement, count in DEMO_CASES:
        scene, scene_seed = demo_scene(structure, arrangement, count)
        rows = []
        for name in names:
            for mode, suffix in variants:
                with bad_input():
                    result = api.plan(scene, name, seed=DEMO_SEED, smooth=mode, fillet_radius=fillet_radius)
                target = out / case / (f"{name}-{mode}" if suffix else name)
                write_outputs(result, target, plot=plot, title=case + suffix)
                rows.append((name + suffix, result))
        seed_note = f", scene seed {scene_seed}" if arrangement == "random" else ""
        title = f"{case}: {count} {arrangement} obstacles, {structure}{seed_note}"
        console.print(metrics_table(title, rows))
        tables.append((title, [(case, *row) for row in rows]))
    console.print(_NOTE, highlight=False)
    with bad_input(), writing(out):
        out.mkdir(parents=True, exist_ok=True)
        (out / "tables.md").write_text(tables_markdown(tables), encoding="utf-8")
        (out / "metrics.csv").write_text(metrics_csv(tables), encoding="utf-8")
    console.print(f"wrote {out}/ (tables: {out / 'tables.md'}, {out / 'metrics.csv'})", highlight=False)


def _cells(result) -> list[str]:
    """The printed table's cells of one result: status, the metric columns, run time."""
    from beadpath.cli.common import fmt_value
    from beadpath.cli.output import COLUMNS

    exact = sum(leg.status == "exact" for leg in result.legs)
    m = result.metrics
    return [
        f"{result.status} {exact}/{len(result.legs)}",
        *(fmt_value(m.get(key), spec) for key, _, spec in COLUMNS),
        f"{result.runtime_s * 1e3:.2f}",
    ]


def tables_markdown(tables: list[tuple[str, list]]) -> str:
    """One Markdown table per ``(title, [(case, planner, result), ...])``, the printed columns."""
    from beadpath.cli.output import COLUMNS

    head = ["planner", "status", *(h for _, h, _ in COLUMNS), "runtime ms"]
    lines = ["# beadpath demo: the paper's headline cases", ""]
    for title, rows in tables:
        lines += [f"## {title}", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for _, name, result in rows:
            lines.append("| " + " | ".join([name, *_cells(result)]) + " |")
        lines.append("")
    lines.append(_NOTE)
    return "\n".join(lines) + "\n"


def metrics_csv(tables: list[tuple[str, list]]) -> str:
    """``case,planner,status,exact_legs,legs,runtime_s`` and every metric, one row per result."""
    keys: list[str] = []
    for _, rows in tables:
        for _, _, result in rows:
            keys += [k for k in result.metrics if k not in keys]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["case", "planner", "status", "exact_legs", "legs", "runtime_s", *keys])
    for _, rows in tables:
        for case, name, result in rows:
            exact = sum(leg.status == "exact" for leg in result.legs)
            w.writerow(
                [case, name, result.status, exact, len(result.legs), f"{result.runtime_s:.6g}"]
                + ["" if result.metrics.get(k) is None else repr(result.metrics[k]) for k in keys]
            )
    return buf.getvalue()
