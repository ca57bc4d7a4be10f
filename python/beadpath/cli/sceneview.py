"""Printing a scene's summary (``beadpath scene info``): rich tables or JSON.

The summary itself is the library's (:func:`beadpath.sceneinfo.summarize`); this module
only lays it out. A scene with more than :data:`MAX_SOURCE_ROWS` source rows is shown
grouped by file and layer; ``--all`` lists every obstacle, one plain line each, with
its source.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import asdict
from pathlib import Path

import typer
from rich.markup import escape
from rich.table import Table

from beadpath.cli.common import console
from beadpath.scene import OBSTACLE_LISTS, Scene
from beadpath.sceneinfo import SceneSummary, SourceRow, obstacle_rows, summarize

__all__ = ["MAX_SOURCE_ROWS", "print_info"]

#: Most source rows listed one by one without ``--all`` (beyond: grouped by file and layer).
MAX_SOURCE_ROWS = 40


def _ids(first: int, last: int) -> str:
    return str(first) if first == last else f"{first}-{last}"


def _z(z: tuple[float, float] | None) -> str:
    return "-" if z is None else f"[{z[0]:g}, {z[1]:g}]"


def _box(b: tuple[float, float, float, float] | None) -> str:
    if b is None:
        return "none"
    return f"x [{b[0]:.6g}, {b[2]:.6g}], y [{b[1]:.6g}, {b[3]:.6g}]"


def _plural(n: int, word: str, many: str | None = None) -> str:
    return f"{n:,} {word if n == 1 else many or word + 's'}"


def _details(s: SceneSummary) -> dict[str, str]:
    """The detail column of the kinds table."""
    c = s.counts
    out = {kind: "" for kind in OBSTACLE_LISTS}
    if c.points:
        out["circles"] = f"{_plural(c.points, 'point')} (radius 0)"
    if c.regions:
        out["regions"] = _plural(c.holes, "hole")
    if c.polylines and c.widths is not None:
        lo, hi = c.widths
        width = f"width {lo:g} mm" if lo == hi else f"widths {lo:g}-{hi:g} mm"
        out["polylines"] = f"{_plural(c.arcs, 'arc')}, {width}"
    if s.rasters:
        cells = sum(r.cells for r in s.rasters)
        occupied = sum(r.occupied for r in s.rasters)
        res = sorted({r.resolution for r in s.rasters})
        shape = f"{s.rasters[0].rows} x {s.rasters[0].cols} = " if len(s.rasters) == 1 else ""
        reso = f"{res[0]:g} mm" if len(res) == 1 else f"{res[0]:g}-{res[-1]:g} mm"
        out["rasters"] = f"{shape}{cells:,} cells, {occupied:,} occupied, resolution {reso}"
    return out


def _kinds_table(s: SceneSummary, first_ids: dict[str, int]) -> Table:
    table = Table(title=f"obstacles ({s.counts.total:,})", title_justify="left")
    for col, justify in (("kind", "left"), ("ids", "right"), ("count", "right"), ("detail", "left")):
        table.add_column(col, justify=justify)  # type: ignore[arg-type]
    band = _band(s) is not None
    if band:
        table.add_column("left out by height", justify="right")
    details = _details(s)
    for kind in OBSTACLE_LISTS:
        n = getattr(s.counts, kind)
        if not n:
            continue
        row = [kind, _ids(first_ids[kind], first_ids[kind] + n - 1), f"{n:,}", details[kind]]
        if band:
            row.append(f"{s.left_out[kind]:,}")
        table.add_row(*map(escape, row))
    return table


def _band(s: SceneSummary) -> tuple[float, float] | None:
    """The heights that decide which obstacles are left out: the structure's band, or a
    print's layers'."""
    if s.print is not None:
        return s.band
    return s.structure.z if s.structure is not None else None


def _structures_table(s: SceneSummary) -> Table:
    rows = s.structures or []
    table = Table(title=f"structures ({len(rows):,})", title_justify="left")
    cols = ("id", "kind", "vertices", "legs", "bead width", "clearance", "layers")
    for col in cols:
        table.add_column(col, justify="left" if col in ("id", "kind") else "right")
    for r in rows:
        last = r.start_layer + r.layers - 1
        layers = f"{r.layers:,} ({r.start_layer:,}-{last:,})" if r.layers > 1 else f"1 ({r.start_layer:,})"
        table.add_row(
            escape(r.id),
            r.kind,
            f"{r.vertices:,}",
            f"{r.legs:,}",
            f"{r.bead_width:g}",
            f"{r.clearance:g}",
            layers,
        )
    return table


def _print_lines(s: SceneSummary) -> list[str]:
    """The print options, resolved (``Scene.print_options``)."""
    o = s.print or {}
    t = o["travel"]
    shift = "a quarter of each bead width" if o["max_layer_shift"] is None else f"{o['max_layer_shift']:g} mm"
    seam = o["seam"] + (f" {o['seam_vertex']}" if o["seam"] == "vertex" else "")
    band = _z(s.band)
    return [
        f"print: {_plural(s.layers or 1, 'layer')} of {o['layer_height']:g} mm from z0 {o['z0']:g} "
        f"(z {band}); layer mode {o['layer_mode']}, max layer shift {shift}",
        f"order {o['order']}; join {'yes' if o['join'] else 'no'}; seam {seam}; "
        f"travel clearance {t['clearance']:g}, lift {t['lift']} by {t['lift_height']:g} mm",
    ]


def _sources_table(rows: Iterable[SourceRow]) -> Table:
    table = Table(title="sources", title_justify="left")
    cols = ("ids", "kind", "file", "format", "item", "id", "layer", "count", "z", "note")
    for col in cols:
        table.add_column(col, justify="right" if col in ("ids", "count") else "left")
    for r in rows:
        cells = [
            _ids(*r.ids),
            r.kind,
            r.file if r.entry is not None else "(no source)",
            r.format,
            r.item,
            r.id or "",
            r.layer or "",
            f"{r.count:,}",
            _z(r.z),
            r.note,
        ]
        style = None if r.kept else "dim"
        table.add_row(*map(escape, cells), style=style)
    return table


def _grouped_table(rows: list[SourceRow]) -> Table:
    """The source rows grouped by kind, file, format and layer."""
    groups: dict[tuple[str, str, str, str], list[SourceRow]] = {}
    by = "kind, file and layer"
    for with_layer in (True, False):  # by layer too while that stays short
        groups = {}
        for r in rows:
            file = r.file if r.entry is not None else "(no source)"
            key = (r.kind, file, r.format, (r.layer or "") if with_layer else "*")
            groups.setdefault(key, []).append(r)
        if len(groups) <= MAX_SOURCE_ROWS:
            break
        by = "kind and file"
    table = Table(
        title=f"sources: {len(rows):,} rows by {by} (--all lists every obstacle)", title_justify="left"
    )
    for col in ("kind", "file", "format", "layer", "entries", "count", "z", "left out"):
        table.add_column(col, justify="right" if col in ("entries", "count", "left out") else "left")
    for (kind, file, fmt, layer), rs in groups.items():
        zs = [r.z for r in rs if r.z is not None]
        z = _z((min(v[0] for v in zs), max(v[1] for v in zs))) if zs else "-"
        left = sum(r.count for r in rs if not r.kept)
        table.add_row(
            *map(escape, (kind, file, fmt, layer)),
            f"{len(rs):,}",
            f"{sum(r.count for r in rs):,}",
            z,
            f"{left:,}",
        )
    return table


def _print_obstacles(scene: Scene) -> None:
    """Every obstacle, one plain line each (fast for 10^5 lines)."""
    rows = obstacle_rows(scene)
    width = max(2, len(str(len(rows) - 1)))
    lines = [f"{'id':>{width}}  kind       index  shape / source / z"]
    for r in rows:
        left = "" if r.kept else "  (left out by height)"
        src = f"  from {r.source}" if r.source else ""
        z = f"  z {_z(r.z)}" if r.z is not None else ""
        lines.append(f"{r.id:>{width}}  {r.kind:<9}  {r.index:>5}  {r.shape}{src}{z}{left}")
    typer.echo("\n".join(lines))


def print_info(scene: Scene, path: Path, as_json: bool = False, every: bool = False) -> None:
    """Print the summary of ``scene`` (read from ``path``): tables, or JSON with ``as_json``
    (with ``every``, the JSON gains ``obstacles``: one entry per obstacle)."""
    s = summarize(scene)
    if as_json:
        data = {"scene": str(path), **s.to_dict()}
        if every:
            data["obstacles"] = [asdict(r) for r in obstacle_rows(scene)]
        typer.echo(json.dumps(data, indent=2))
        return
    first, n = {}, 0
    for kind in OBSTACLE_LISTS:
        first[kind] = n
        n += getattr(s.counts, kind)
    st = s.structure
    default = " (default: half the bead width)" if s.clearance_default else ""
    if s.print is not None and s.structures is not None and len({r.bead_width for r in s.structures}) > 1:
        default = " (default: half each structure's bead width)" if s.clearance_default else ""
    lines = [
        f"[bold]{escape(s.name or path.stem)}[/] ({escape(str(path))})",
        f"units {s.units}; workspace {s.workspace[2]:g} x {s.workspace[3]:g}; "
        f"bead width {s.bead_width:g}; clearance {s.clearance:g}{default}",
    ]
    if s.print is None and st is not None:
        lines.append(
            f"structure {st.kind}: {_plural(st.vertices, 'vertex', 'vertices')}, "
            f"{_plural(st.legs, 'leg')}; z {_z(st.z) if st.z is not None else 'any (every obstacle)'}"
        )
    else:
        lines.extend(_print_lines(s))
    lines.append(f"obstacles within {_box(s.obstacle_bounds)}")
    for line in lines:
        console.print(line, highlight=False)
    if s.print is not None:
        console.print(_structures_table(s))
    if s.counts.total:
        console.print(_kinds_table(s, first))
    left = sum(s.left_out.values())
    p = s.primitives
    console.print(
        f"planners see {_plural(p['circles'], 'circle')} and {_plural(p['polygons'], 'polygon')} "
        f"({_plural(p['polygon_vertices'], 'vertex', 'vertices')})"
        + (f"; {_plural(left, 'obstacle')} left out by height (outside z {_z(_band(s))})" if left else ""),
        highlight=False,
    )
    if not s.sources:
        return
    if len(s.sources) <= MAX_SOURCE_ROWS:
        console.print(_sources_table(s.sources))
    else:
        console.print(_grouped_table(s.sources))
    if every:
        _print_obstacles(scene)
