"""Printing and saving plan results (shared by ``plan`` and ``demo``)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from rich.markup import escape
from rich.table import Table

from beadpath.cli.common import bad_input, fmt_value
from beadpath.outputs import check_dir, writing

if TYPE_CHECKING:
    from beadpath.api import PlanResult
    from beadpath.print_result import PrintResult

__all__ = [
    "COLUMNS",
    "FILLET_RADIUS_HELP",
    "OUTPUT_NAMES",
    "SMOOTH_HELP",
    "layer_plot_names",
    "metrics_table",
    "print_problems",
    "print_tables",
    "stroke_labels",
    "structure_ids",
    "write_outputs",
]

#: The files ``plan`` and ``demo`` write into their output directory.
OUTPUT_NAMES: tuple[str, ...] = (
    "toolpath.json",
    "toolpath.csv",
    "metrics.json",
    "plot.png",
    "plot.svg",
    "view.html",
)

SMOOTH_HELP = "Smoothing after planning: none, shortcut, fillet or both."
FILLET_RADIUS_HELP = "Smallest fillet radius (mm); default half the bead width."

#: Metric columns of the tables: (key, header, format).
COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("roughness", "roughness °", ".2f"),
    ("turns", "turns", ".1f"),
    ("offset", "offset mm", ".1f"),
    ("rmse", "rmse mm", ".1f"),
    ("deviation", "deviation", ".3f"),
    ("length", "length mm", ".1f"),
    ("sharpest_corner", "sharpest °", ".1f"),
    ("min_clearance", "min clear mm", ".2f"),
)


def metrics_table(title: str, rows: list[tuple[str, PlanResult]]) -> Table:
    """A table of one row per ``(name, result)``: status, the metric columns, run time."""
    table = Table(title=title, title_justify="left")
    table.add_column("planner")
    table.add_column("status")
    for _, header, _ in COLUMNS:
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
            *(fmt_value(m.get(key), spec) for key, _, spec in COLUMNS),
            f"{result.runtime_s * 1e3:.2f}",
        )
    return table


def write_outputs(
    result: PlanResult | PrintResult,
    out: Path,
    plot: bool = True,
    title: str | None = None,
    inputs: tuple[Path, ...] = (),
    layers: list[int] | tuple[int, ...] = (),
) -> None:
    """Save ``result`` into ``out`` (toolpath.json, toolpath.csv, metrics.json) and, with
    ``plot``, plot.png and plot.svg, drawn without matplotlib (a plan:
    :func:`beadpath.figure.plan_figure`; a print: the whole print,
    :func:`beadpath.figure.printing.print_figure`,
    and each of ``layers`` alone as plot-layer-K.png) and the viewer page view.html
    (:func:`beadpath.view.write_view`); bad input (exit 2) when one of them
    is an input, the directory is a file, or a write fails (see :mod:`beadpath.outputs`)."""
    from beadpath.toolpath import PlanResult  # not print_result: a plan's start-up skips it

    with bad_input():
        check_dir(out, OUTPUT_NAMES + layer_plot_names(layers), inputs)
        with writing(out):
            result.save(out)
            if not isinstance(result, PlanResult):  # a print; beadpath's own renderer, as for a plan
                from beadpath.figure.printing import print_figure

                if plot:
                    print_figure(result, None, [out / "plot.png", out / "plot.svg"], title=title)
                for k, name in zip(layers, layer_plot_names(layers), strict=True):
                    print_figure(result, k, [out / name], title=title)
            elif plot:  # beadpath's own renderer: no matplotlib import (issue 18)
                from beadpath.figure.plan import plan_figure

                plan_figure(result, out / "plot.png", out / "plot.svg", title=title)
            if plot:
                from beadpath.view import write_view

                write_view(result, out / "view.html", source="toolpath.json")


# --------------------------------------------------------------------------- prints


def layer_plot_names(layers: list[int] | tuple[int, ...]) -> tuple[str, ...]:
    """The file names of the plots of single layers: ``plot-layer-K.png``."""
    return tuple(f"plot-layer-{k}.png" for k in layers)


#: Most rows of a print's layer table (consecutive layers alike are one row) and most
#: problems listed.
MAX_LAYER_ROWS = 60
MAX_PROBLEMS = 20


def _status(status: str, text: str | None = None) -> str:
    style = "green" if status == "exact" else "red"
    return f"[{style}]{escape(text or status)}[/]"


def structure_ids(result: PrintResult) -> list[str]:
    """The scene's structure ids (``s0``, ``s1``, ... where a structure has none)."""
    structures = result.scene.print_structures()
    return [str(getattr(st, "id", None) or f"s{i}") for i, st in enumerate(structures)]


def stroke_labels(result: PrintResult) -> list[str]:
    """Each stroke as the ids of its structures joined by ``+`` (``north+east``)."""
    ids = structure_ids(result)
    return ["+".join(dict.fromkeys(ids[p.structure] for p in s.parts)) for s in result.strokes]


def _span(first: int, last: int) -> str:
    return str(first) if first == last else f"{first}-{last}"


def _m(metrics: dict[str, Any], key: str, spec: str) -> str:
    return fmt_value(metrics.get(key), spec)


def print_tables(title: str, result: PrintResult) -> list[Table]:
    """The tables of a print: the whole print, before and after joining (strokes, pump
    starts and stops, the tour's travel estimate, the planned travel length: planned only
    after joining), one row per structure and one per run of alike layers (same status,
    order and travels)."""
    m = result.metrics
    whole = Table(title=title, title_justify="left")
    heads = ("planner", "status", "layers", "strokes", "starts", "travels", "travel mm", "lifts", "shifts",
             "length mm", "min clear mm", "runtime ms")  # fmt: skip
    for i, h in enumerate(heads):
        whole.add_column(h, justify="left" if i < 2 else "right")
    over = sum(s.shift > s.limit for s in result.shifts)
    whole.add_row(
        escape(result.planner), _status(result.status), str(len(result.layers)), _m(m, "strokes", ".0f"),
        _m(m, "starts", ".0f"), _m(m, "travels", ".0f"), _m(m, "travel_length", ".1f"), _m(m, "lifts", ".0f"),
        _status("exact" if not over else "shift", str(over)), _m(m, "length", ".1f"),
        _m(m, "min_clearance", ".2f"), f"{result.runtime_s * 1e3:.2f}",
    )  # fmt: skip
    tables = [whole]

    join = Table(title="joining", title_justify="left")
    for h in ("", "strokes", "starts / stops", "travel estimate mm", "travel mm"):
        join.add_column(h, justify="right" if h else "left")
    for key, label in (("before_join", "before"), ("after_join", "after")):
        d = result.summary.get(key) or {}
        join.add_row(
            label, _m(d, "strokes", ".0f"), _m(d, "starts", ".0f"), _m(d, "travel_estimate", ".1f"),
            _m(d, "travel_length", ".1f"),
        )  # fmt: skip
    tables.append(join)

    ids = structure_ids(result)
    labels = stroke_labels(result)
    per = Table(title="structures", title_justify="left")
    for h in ("structure", "id", "kind", "legs", "layers", "stroke", "status", "length mm", "min clear mm",
              "roughness °", "sharpest °"):  # fmt: skip
        per.add_column(h, justify="right" if h in ("legs", "length mm", "min clear mm", "roughness °",
                                                   "sharpest °") else "left")  # fmt: skip
    structures = result.scene.print_structures()
    for i, st in enumerate(structures):
        strokes = [s for s in result.strokes if any(p.structure == i for p in s.parts)]
        plans = [p for p in result.plans if result.strokes[p.stroke] in strokes]
        status = (
            "exact"
            if plans and all(p.status == "exact" for p in plans)
            else next((p.status for p in plans if p.status != "exact"), "-")
        )
        first = min((s.first_layer for s in strokes), default=0)
        last = max((s.first_layer + s.layers - 1 for s in strokes), default=-1)
        sm = result.structure_metrics[i] if i < len(result.structure_metrics) else {}
        layers = _span(first, last) if last >= first else "-"
        if len(strokes) == 1:
            where = str(strokes[0].index)
        else:
            where = ", ".join(f"{s.index} ({escape(labels[s.index])})" for s in strokes) or "-"
        per.add_row(
            str(i), escape(ids[i]), str(st.kind), str(len(st.legs)), layers, where, _status(status),
            _m(sm, "length", ".1f"), _m(sm, "min_clearance", ".2f"), _m(sm, "roughness", ".2f"),
            _m(sm, "sharpest_corner", ".1f"),
        )  # fmt: skip
    tables.append(per)

    lay = Table(title="layers (print order: strokes by index)", title_justify="left")
    for h in ("layers", "z mm", "status", "order", "starts", "travels", "travel mm", "lifts", "shifts"):
        lay.add_column(h, justify="left" if h in ("layers", "status", "order") else "right")
    rows: list[tuple[Any, list[Any]]] = []
    shifted_in: dict[int, int] = {}  # layer -> its shifts over the limit
    for sh in result.shifts:
        if sh.shift > sh.limit:
            shifted_in[sh.layer] = shifted_in.get(sh.layer, 0) + 1
    for layer in result.layers:
        order = [result.plans[p.plan].stroke for p in layer.passes if p.kind == "stroke"]
        lm = layer.metrics
        alike = (layer.status, tuple(order), lm.get("starts"), lm.get("travels"),
               round(float(lm.get("travel_length") or 0.0), 3), lm.get("lifts"),
               shifted_in.get(layer.index, 0))  # fmt: skip
        if rows and rows[-1][0] == alike and rows[-1][1][-1].index == layer.index - 1:
            rows[-1][1].append(layer)
        else:
            rows.append((alike, [layer]))
    for (status, order, starts, travels, length, lifts, shifted), group in rows[:MAX_LAYER_ROWS]:
        z = group[0].z if len(group) == 1 else None
        lay.add_row(
            _span(group[0].index, group[-1].index),
            f"{z:g}" if z is not None else f"{group[0].z:g}-{group[-1].z:g}",
            _status(status), " ".join(map(str, order)) or "-",
            fmt_value(starts, ".0f"), fmt_value(travels, ".0f"), f"{length:.1f}", fmt_value(lifts, ".0f"),
            _status("exact" if not shifted else "shift", str(shifted)),
        )  # fmt: skip
    if len(rows) > MAX_LAYER_ROWS:
        lay.add_row(f"... {len(rows) - MAX_LAYER_ROWS} more rows", *[""] * 8)
    tables.append(lay)
    return tables


def print_problems(result: PrintResult) -> list[str]:
    """One line per part of the print that is not exact: a stroke plan's leg, a travel,
    a layer shift over its limit (at most :data:`MAX_PROBLEMS`, then how many more)."""
    labels = stroke_labels(result) if result.strokes else []
    ids = structure_ids(result)
    out: list[str] = []

    def why(status: str, cause: str, reason: str) -> str:
        return status + (f" ({cause})" if cause else "") + f": {reason}"

    for plan in result.plans:
        span = f" layers {_span(plan.layers[0], plan.layers[-1])}" if plan.layers else ""
        for leg in plan.legs:
            if leg.status != "exact":
                head = f"stroke {plan.stroke} ({labels[plan.stroke]}){span} leg {leg.index}"
                out.append(f"{head}: {why(leg.status, leg.cause, leg.reason)}")
    for layer in result.layers:
        for p in layer.passes:
            t = p.travel
            if p.kind == "travel" and t is not None and t.status != "exact":
                a, b = t.start, t.goal
                head = f"layer {layer.index} travel ({a[0]:g}, {a[1]:g}) -> ({b[0]:g}, {b[1]:g})"
                out.append(f"{head}: {why(t.status, t.cause, t.reason)}")
    for s in result.shifts:
        if s.shift > s.limit:
            head = f"layer {s.layer} stroke {s.stroke} leg {s.leg}"
            head += f" (structure {ids[s.structure]} leg {s.structure_leg})"
            out.append(f"{head}: shifts {s.shift:.2f} mm from layer {s.layer - 1}, over {s.limit:g} mm")
    if len(out) > MAX_PROBLEMS:
        out = [*out[:MAX_PROBLEMS], f"... {len(out) - MAX_PROBLEMS} more"]
    return out
