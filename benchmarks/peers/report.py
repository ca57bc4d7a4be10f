"""Outputs of a peer run: ``results.json``, ``report.md`` (tables with beadpath/peer ratios)
and log-log scaling plots (``scaling_cells``, ``scaling_obstacles``; PNG + SVG).

Ratios are written as ``peer time / beadpath time`` ("x12" = beadpath 12 times faster).
Each peer is set against its beadpath counterpart (:func:`counterpart`): grid peers against
``beadpath astar`` end to end (bp.plan builds its own grid) and against ``beadpath
grid_path astar`` for the search alone (same raster); OMPL planners against the beadpath
planner of the same algorithm when it is registered; Polyanya and extremitypathfinder
(exact shortest paths around polygonal stand-ins of the circles) against ``beadpath
tangent``, end to end and for the query alone on their kept mesh or graph, and their
query also against ``tangent``'s query on a prepared site (``beadpath tangent site``,
:mod:`benchmarks.peers.site_query`).
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
import platform
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

import beadpath as bp

from .runner import SLOW_REPS
from .site_query import TOOL_NAME as SITE_TOOL

#: OMPL planner -> beadpath planners to compare with, first registered one wins.
OMPL_COUNTERPARTS: dict[str, tuple[str, ...]] = {
    "RRT": ("rrt",),
    "RRTConnect": ("rrt_connect", "rrt"),
    "PRM": ("prm",),
    "RRTstar": ("rrt_star", "tangent"),
    "InformedRRTstar": ("informed_rrt_star", "rrt_star", "tangent"),
    "BITstar": ("informed_rrt_star", "tangent"),
    "PRMstar": ("prm_star", "prm"),
}

DOCS_START = "<!-- results:start -->"
DOCS_END = "<!-- results:end -->"


def counterpart(tool: str, names: set[str], plan: bool = False) -> str | None:
    """The beadpath tool ``tool`` is compared with (``None`` for beadpath's own tools)."""
    if tool.startswith("beadpath"):
        return None
    if tool.startswith("OMPL "):
        for p in OMPL_COUNTERPARTS.get(tool[5:], ()):
            if f"beadpath {p}" in names:
                return f"beadpath {p}"
        return None
    if tool.startswith(("Polyanya", "extremitypathfinder")):
        return "beadpath tangent" if "beadpath tangent" in names else None
    want = "beadpath grid_path astar" if plan else "beadpath astar"
    return want if want in names else None


# --------------------------------------------------------------------------- formatting


def _ms(s: float | None) -> str:
    if s is None or (isinstance(s, float) and math.isnan(s)):
        return "-"
    ms = s * 1e3
    if ms >= 1000:
        return f"{ms:,.0f}"
    if ms >= 10:
        return f"{ms:.1f}"
    return f"{ms:.3f}"


def _ratio(peer: float | None, ours: float | None) -> str:
    if not peer or not ours or math.isnan(peer) or math.isnan(ours):
        return "-"
    r = peer / ours
    return f"x{r:,.0f}" if r >= 100 else f"x{r:.1f}" if r >= 1 else f"x{r:.2f}"


def _num(x: float | None, fmt: str = ".1f") -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, fmt)


def _by_tool(task: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {r["tool"]: r for r in task["results"]}


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def _clear_cell(r: dict[str, Any], clearance: float) -> str:
    if r.get("min_clearance") is None:
        return "-"
    mark = "yes" if r.get("keeps_clearance") else f"**NO** ({r['min_clearance']:.2f} < {clearance:g})"
    return mark


# --------------------------------------------------------------------------- summary


def summary(records: list[dict[str, Any]]) -> dict[str, Any]:
    """The headline ratios the issue's targets ask for, from this run."""
    out: dict[str, Any] = {}
    head = [t for t in records if t["group"] == "headline"]
    grid = {}
    for t in head:
        r = _by_tool(t)
        if "pyastar2d" in r and "beadpath astar" in r:
            grid[t["name"]] = {
                "astar": r["pyastar2d"]["e2e_s"] / r["beadpath astar"]["e2e_s"],
                "dijkstra": r["pyastar2d"]["e2e_s"] / r["beadpath dijkstra"]["e2e_s"]
                if "beadpath dijkstra" in r
                else None,
            }
    out["grid_e2e_vs_pyastar2d_12mm"] = grid
    rate = {}
    for t in records:
        if t["group"] != "search_rate" or not t["name"].startswith("exhaust"):
            continue
        comp = t["params"].get("component", {})
        for r in t["results"]:
            if "error" in r:
                continue
            # A tool that counts what it settled is taken at its word (beadpath's
            # bidirectional Dijkstra proves the walled-in goal unreachable from the goal
            # side after a handful of nodes); the others exhaust the start's component.
            own = r.get("info", {}).get("expansions")
            n = (
                own
                if own is not None
                else (
                    comp.get("cut")
                    if r.get("rules") in ("octile-cut", "chebyshev-cut")
                    else comp.get("nocut")
                )
            )
            rate[r["tool"]] = {
                "cells": n,
                "plan_s": r["plan_s"],
                "cells_per_s": n / r["plan_s"] if n else None,
            }
    for t in records:
        if t["group"] == "search_rate" and t["name"].startswith("far"):
            for r in t["results"]:
                if "error" in r:
                    continue
                own = r.get("info", {}).get("expansions")
                again = r.get("info", {}).get("repeat_plan_s")
                rate.setdefault(r["tool"], {}).update(
                    far_query_s=r.get("plan_s"),
                    far_cells=own,
                    far_cells_per_s=own / r["plan_s"] if own and r.get("plan_s") else None,
                    far_cost=(r.get("costs") or [None])[0],
                    far_repeat_s=again,
                    far_repeat_cells_per_s=own / again if own and again else None,
                )
        if t["group"] == "search_rate" and t["name"].startswith("trivial"):
            for r in t["results"]:
                rate.setdefault(r["tool"], {})["trivial_query_s"] = r.get("plan_s")
    out["search_rate"] = rate
    rrt = {}
    for t in head:
        r = _by_tool(t)
        for peer in ("OMPL RRT", "OMPL RRTConnect"):
            ours = counterpart(peer, set(r))
            if peer not in r or ours is None or "error" in r[peer] or "error" in r[ours]:
                continue
            it_p = r[peer]["info"].get("iterations")
            it_o = r[ours]["info"].get("stats", {}).get("iterations")
            rrt.setdefault(peer, {})[t["name"]] = {
                "vs": ours,
                "time_ratio": r[peer]["plan_s"] / r[ours]["plan_s"],
                "e2e_ratio": r[peer]["e2e_s"] / r[ours]["e2e_s"],
                "ompl_iterations": it_p,
                "beadpath_iterations": it_o,
                "per_iteration_ratio": (r[peer]["plan_s"] / it_p) / (r[ours]["plan_s"] / it_o)
                if it_p and it_o
                else None,
            }
    out["rrt_vs_ompl"] = rrt
    quality = {}
    for t in head:
        r = _by_tool(t)
        row = {}
        for name, rec in r.items():
            if (name.startswith("OMPL") and rec.get("info", {}).get("time_per_leg_s")) or (
                name.startswith("beadpath") and rec["family"] != "grid"
            ):
                row[name] = {
                    "length": rec.get("length"),
                    "plan_s": rec.get("plan_s"),
                    "success": rec.get("success"),
                }
        quality[t["name"]] = row
    out["quality_vs_time"] = quality
    clear = []
    for t in records:
        for r in t["results"]:
            if t["group"] != "search_rate" and r.get("legs_solved") and not r.get("keeps_clearance"):
                clear.append(
                    {
                        "task": t["name"],
                        "tool": r["tool"],
                        "min_clearance": r["min_clearance"],
                        "clearance": t["clearance"],
                    }
                )
    for t in records:
        for r in t["results"]:
            sh = r.get("info", {}).get("shapely")
            if sh and sh.get("keeps_clearance") is False:
                clear.append(
                    {
                        "task": t["name"],
                        "tool": r["tool"] + " (shapely)",
                        "min_clearance": sh["min_clearance"],
                        "clearance": t["clearance"],
                    }
                )
    out["clearance_violations"] = clear
    out["exact_peers"] = exact_peers(records)
    out["crosscheck_disagreements"] = [
        {"task": t["name"], **c} for t in records for c in t["crosscheck"] if not c["agree"]
    ]
    return out


# --------------------------------------------------------------------------- markdown


def markdown(records: list[dict[str, Any]], status: dict[str, Any], meta: dict[str, Any]) -> str:
    """The report: peers, headline tables, scaling, search rate, cross-check, clearance."""
    lines: list[str] = []
    lines.append(
        f"Run of {meta['date']} on {meta['machine']} (beadpath {meta['beadpath']}, commit "
        f"{meta['commit']}; {meta['reps_policy']})."
    )
    lines.append("")
    lines.append(
        "Peers: "
        + ", ".join(
            f"{k} {v.get('version')}" if v["available"] else f"{k} (missing: {v['reason']})"
            for k, v in status.items()
        )
        + "."
    )
    lines.append("")
    s = summary(records)
    lines += _summary_md(s)
    for t in [t for t in records if t["group"] == "headline"]:
        lines += _task_md(t)
    lines += _scaling_md(records, "cells", "cells", lambda t: f"{t['grid_size']:g} mm ({t['cells']:,} cells)")
    lines += _scaling_md(records, "obstacles", "obstacles", lambda t: f"{t['obstacles']:,}")
    lines += _exact_peers_md(s["exact_peers"])
    lines += _search_md(records, s)
    lines += _crosscheck_md(records)
    lines += _clearance_md(s)
    return "\n".join(lines) + "\n"


def _summary_md(s: dict[str, Any]) -> list[str]:
    out = ["### Headline ratios (peer time / beadpath time)", ""]
    rows = []
    for case, v in s["grid_e2e_vs_pyastar2d_12mm"].items():
        cell = f"A* {_ratio(v['astar'], 1.0)}"
        if v.get("dijkstra"):
            cell += f", Dijkstra {_ratio(v['dijkstra'], 1.0)}"
        rows.append([f"grid end to end vs numpy raster + pyastar2d, 12 mm, {case}", cell])
    far_ref = (s["search_rate"].get("pyastar2d") or {}).get("far_query_s")
    for tool, v in s["search_rate"].items():
        if v.get("cells_per_s") or v.get("far_query_s"):
            parts = []
            if v.get("cells_per_s"):
                parts.append(f"exhaustive {v['cells_per_s'] / 1e6:.2f} M cells/s")
            if v.get("far_query_s"):
                far = f"far query {_ms(v['far_query_s'])} ms"
                if v.get("far_cells_per_s"):
                    far += f" ({v['far_cells_per_s'] / 1e6:.2f} M settled/s)"
                if far_ref and tool != "pyastar2d":
                    far += f", {_ratio(far_ref, v['far_query_s'])} vs pyastar2d"
                if v.get("far_repeat_s"):
                    far += f"; again on the same map {_ms(v['far_repeat_s'])} ms"
                    if v.get("far_repeat_cells_per_s"):
                        far += f" ({v['far_repeat_cells_per_s'] / 1e6:.2f} M settled/s)"
                parts.append(far)
            parts.append(f"trivial query {_ms(v.get('trivial_query_s'))} ms")
            rows.append([f"search on the raw 0.2 mm raster: {tool}", "; ".join(parts)])
    for peer, cases in s["rrt_vs_ompl"].items():
        for case, v in cases.items():
            per_it = f"{v['per_iteration_ratio']:.0f}" if v["per_iteration_ratio"] else "-"
            rows.append(
                [
                    f"{peer} vs {v['vs']}, {case} (planning)",
                    f"{_ratio(v['time_ratio'], 1.0)}; per iteration x{per_it} "
                    f"({v['ompl_iterations']} vs {v['beadpath_iterations']} iterations)",
                ]
            )
    out += _table(["comparison", "result"], rows)
    out.append("")
    return out


def _task_md(t: dict[str, Any]) -> list[str]:
    r = _by_tool(t)
    names = set(r)
    out = [
        f"### {t['name']} ({t['obstacles']} obstacles, {t['legs']} legs, clearance {t['clearance']:g} mm, "
        f"grid {t['grid_size']:g} mm)",
        "",
    ]
    rows = []
    for rec in t["results"]:
        if "error" in rec:
            rows.append([rec["tool"], "error", "-", "-", "-", "-", "-", "-", rec["error"][:80]])
            continue
        cp_e = counterpart(rec["tool"], names)
        cp_p = counterpart(rec["tool"], names, plan=True)
        note = []
        info = rec.get("info", {})
        if "iterations" in info:
            note.append(f"{info['iterations']:.0f} it")
        if info.get("stats", {}).get("iterations"):
            note.append(f"{info['stats']['iterations']:.0f} it")
        if rec.get("corner_cuts"):
            note.append(f"{rec['corner_cuts']} corner cuts")
        if info.get("time_per_leg_s"):
            note.append(f"{info['time_per_leg_s']:g} s/leg budget")
        if rec.get("crosscheck_agrees") is False:
            note.append("**cost disagrees**")
        succ = f"{rec['legs_solved']}/{rec['legs']}"
        if rec.get("reps", 1) > 1:
            succ += f" ({rec['success_runs']}/{rec['reps']} runs)"
        rows.append(
            [
                rec["tool"],
                succ,
                _ms(rec["e2e_s"]),
                _ms(rec["plan_s"]),
                _ratio(rec["e2e_s"], r[cp_e]["e2e_s"]) if cp_e else "",
                _ratio(rec["plan_s"], r[cp_p]["plan_s"]) if cp_p else "",
                _num(rec.get("length")),
                _clear_cell(rec, t["clearance"]),
                ", ".join(note),
            ]
        )
    out += _table(
        [
            "tool",
            "legs solved",
            "e2e ms",
            "plan ms",
            "e2e ratio",
            "plan ratio",
            "length mm",
            "keeps clearance",
            "notes",
        ],
        rows,
    )
    out.append("")
    return out


def _scaling_md(records: list[dict[str, Any]], group: str, key: str, label: Any) -> list[str]:
    tasks = [t for t in records if t["group"] == group]
    if not tasks:
        return []
    title = "Grid-size scaling" if group == "cells" else "Obstacle-count scaling (fixed density)"
    out = [f"### {title}: end-to-end ms (planning ms); ratio = peer / beadpath counterpart", ""]
    tools: list[str] = []
    for t in tasks:
        for rec in t["results"]:
            if rec["tool"] not in tools:
                tools.append(rec["tool"])
    rows = []
    for tool in tools:
        row = [tool]
        for t in tasks:
            r = _by_tool(t)
            rec = r.get(tool)
            if rec is None:
                why = next((k for k in t.get("skipped", []) if k["tool"] == tool), None)
                row.append("over cap" if why and why.get("over_cap") else "skipped")
                continue
            if "error" in rec:
                row.append("error")
                continue
            if "e2e_s" not in rec:
                row.append(f"over cap ({rec['cap_s']:g} s)")
                continue
            cp = counterpart(tool, set(r))
            cell = f"{_ms(rec['e2e_s'])} ({_ms(rec['plan_s'])})"
            if rec.get("over_cap"):
                cell += " over cap"
            if not rec.get("success"):
                cell += f" {rec['legs_solved']}/{rec['legs']} solved"
            elif not rec.get("keeps_clearance"):
                cell += " clearance NO"
            if cp and cp in r:
                cell += f" {_ratio(rec['e2e_s'], r[cp]['e2e_s'])}"
            row.append(cell)
        rows.append(row)
    out += _table(["tool"] + [label(t) for t in tasks], rows)
    out.append("")
    return out


def exact_peers(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per obstacle-scaling task: ``beadpath tangent`` beside Polyanya and
    extremitypathfinder (end to end, query alone, length and shapely clearance), with
    ratios peer / tangent."""
    rows = []
    for t in records:
        if t["group"] != "obstacles":
            continue
        r = _by_tool(t)
        tan = r.get("beadpath tangent")
        row: dict[str, Any] = {"task": t["name"], "obstacles": t["obstacles"], "peers": {}}
        if tan and "e2e_s" in tan:
            row["tangent"] = {k: tan.get(k) for k in ("e2e_s", "plan_s", "length", "success")}
        site = _site_row(r.get(SITE_TOOL), row.get("tangent"))
        if site:
            row["site"] = site
        over = {k["tool"]: k["reason"] for k in t.get("skipped", []) if k.get("over_cap")}
        for name in sorted({*r, *over}):
            if not name.startswith(("Polyanya", "extremitypathfinder")):
                continue
            rec = r.get(name)
            if rec is None or "e2e_s" not in rec:
                row["peers"][name] = {"over_cap": over.get(name) or f"over the {rec['cap_s']:g} s cap"}
                continue
            info = rec.get("info", {})
            p: dict[str, Any] = {
                "e2e_s": rec["e2e_s"],
                "plan_s": rec["plan_s"],
                "build_s": info.get("build_s"),
                "length": rec.get("length"),
                "success": rec.get("success"),
                "keeps_clearance": rec.get("keeps_clearance"),
                "shapely_min_clearance": (info.get("shapely") or {}).get("min_clearance"),
                "shapely_keeps_clearance": (info.get("shapely") or {}).get("keeps_clearance"),
            }
            tt = row.get("tangent")
            if tt and tt.get("e2e_s") and tt.get("success"):
                p["e2e_vs_tangent"] = rec["e2e_s"] / tt["e2e_s"]
                p["query_vs_tangent"] = rec["plan_s"] / tt["e2e_s"]
                if tt.get("length") and rec.get("length"):
                    p["length_vs_tangent"] = rec["length"] / tt["length"]
            if site and site.get("success"):
                for key in SITE_QUERIES:
                    if site.get(key):
                        p[f"query_vs_site_{key[:-2]}"] = rec["plan_s"] / site[key]
            row["peers"][name] = p
        rows.append(row)
    return rows


#: The prepared site's query times, in the order the report shows them.
SITE_QUERIES = ("first_s", "again_s", "warmed_s", "graph_first_s")


def _count(x: float | None) -> int | None:
    """A count the runner's medians turned into a float, as an int again."""
    return None if x is None else round(x)


def _site_row(rec: dict[str, Any] | None, tangent: dict[str, Any] | None) -> dict[str, Any] | None:
    """``tangent`` on a prepared site (:mod:`benchmarks.peers.site_query`): the site's
    build, its first, repeated and warmed query, and whether its length is ``tangent``'s
    by ``bp.plan``."""
    if rec is None or "e2e_s" not in rec:
        return None
    info = rec.get("info", {})
    out: dict[str, Any] = {
        "e2e_s": rec["e2e_s"],
        "build_s": info.get("build_s"),
        "first_s": rec["plan_s"],
        "again_s": info.get("again_s"),
        "again_reps": _count(info.get("again_reps")),
        "warmed_s": info.get("warmed_s"),
        "warm_legs": _count(info.get("warm_legs")),
        "graph_build_s": info.get("graph_build_s"),
        "graph_bytes": info.get("graph_bytes"),
        "graph_first_s": info.get("graph_first_s"),
        "graph_same": info.get("graph_same"),
        "graph_refused": info.get("graph_refused"),
        "length": rec.get("length"),
        "success": rec.get("success"),
        "keeps_clearance": rec.get("keeps_clearance"),
    }
    if tangent and tangent.get("success") and rec.get("success"):
        out["same_length_as_tangent"] = rec.get("length") == tangent.get("length")
    return out


def _graph_cell(site: dict[str, Any]) -> str:
    """The site-with-its-graph-built part of the prepared site's row."""
    if site.get("graph_refused"):
        return f"graph refused ({site['graph_refused']})"
    if site.get("graph_first_s") is None:
        return "graph -"
    mib = (site.get("graph_bytes") or 0) / (1 << 20)
    same = "" if site.get("graph_same", True) else ", differs"
    build = _ms(site.get("graph_build_s"))
    return f"graph {_ms(site['graph_first_s'])} ({build} build, {mib:,.0f} MiB{same})"


def _exact_peers_md(rows: list[dict[str, Any]]) -> list[str]:
    if not any(r["peers"] for r in rows):
        return []
    out = [
        "### Exact any-angle peers against `tangent` (obstacle scaling)",
        "",
        "Polyanya and extremitypathfinder plan around the circles inflated by the clearance and "
        "replaced by circumscribed 16- or 64-gons. *e2e*: mesh or graph build + query; *query*: "
        "the query alone on the kept mesh or graph (median). Ratios are peer time / `tangent` end to "
        "end (x2 = `tangent` twice as fast); *length* is peer length / `tangent`'s (>= 1: the "
        "stand-ins contain the circles); *shapely* is the least distance from the path to an "
        "obstacle by shapely (required: the clearance).",
        "",
        "*`tangent`, prepared site*: `tangent`'s own query (the path only) on a site made from "
        "the scene with `tangent` prepared on it beforehand (its e2e adds that build, like the "
        "peers' mesh build): *first* the leg's first query on the fresh site (its tangent lists "
        "built on demand), *again* the same leg asked again on that site (median of as many "
        "repetitions as Polyanya's query), *warmed* the leg's first query after other legs "
        "warmed a fresh site, *graph* the leg's first query on a site whose whole tangent graph "
        "was built beforehand (every wrap disc's lists complete: the counterpart of the kept mesh; "
        "its build time and bytes beside it). *query / site first*, *query / site again* and "
        "*query / site graph*: the peer's query / that query (x0.5 = the peer's query twice as "
        "fast).",
        "",
    ]
    body = []
    for r in rows:
        tt = r.get("tangent") or {}
        body.append(
            [
                f"{r['obstacles']:,}",
                "beadpath tangent",
                _ms(tt.get("e2e_s")),
                "",
                _ms(tt.get("plan_s")),
                "",
                "",
                "",
                "",
                _num(tt.get("length")) if tt.get("success", True) else "not solved",
                "",
            ]
        )
        site = r.get("site")
        if site:
            body.append(
                [
                    "",
                    "`tangent`, prepared site",
                    f"{_ms(site['e2e_s'])} ({_ms(site.get('build_s'))} build)",
                    "",
                    f"first {_ms(site['first_s'])}, again {_ms(site.get('again_s'))}, "
                    f"warmed {_ms(site.get('warmed_s'))}, {_graph_cell(site)}",
                    "",
                    "",
                    "",
                    "",
                    (
                        _num(site.get("length"))
                        + ("" if site.get("same_length_as_tangent", True) else " (differs)")
                    )
                    if site.get("success")
                    else "not solved",
                    "",
                ]
            )
        for name, v in sorted(r["peers"].items()):
            if "over_cap" in v:
                body.append(["", name, v["over_cap"], "", "", "", "", "", "", "", ""])
                continue
            solved = bool(v.get("success"))
            body.append(
                [
                    "",
                    name,
                    f"{_ms(v['e2e_s'])} ({_ms(v.get('build_s'))} build)",
                    _ratio(v.get("e2e_vs_tangent"), 1.0),
                    _ms(v["plan_s"]),
                    _ratio(v.get("query_vs_tangent"), 1.0),
                    _ratio(v.get("query_vs_site_first"), 1.0),
                    _ratio(v.get("query_vs_site_again"), 1.0),
                    _ratio(v.get("query_vs_site_graph_first"), 1.0),
                    f"{_num(v.get('length'))} ({_num(v.get('length_vs_tangent'), '.4f')})"
                    if solved
                    else "not solved",
                    _num(v.get("shapely_min_clearance"), ".3f"),
                ]
            )
    header = [
        "obstacles",
        "tool",
        "e2e ms",
        "e2e / tangent",
        "query ms",
        "query / tangent e2e",
        "query / site first",
        "query / site again",
        "query / site graph",
        "length mm (/ tangent)",
        "shapely clearance mm",
    ]
    out += _table(header, body)
    out.append("")
    out += _targets_md(rows)
    return out


#: The peer the targets of issue 19 part 3 name.
TARGET_PEER = "Polyanya 16-gon"


def _targets_md(rows: list[dict[str, Any]]) -> list[str]:
    """Issue 19's targets against :data:`TARGET_PEER`, size by size: `tangent` end to end
    faster than its build + query, and the prepared site's query within x2 of its query."""
    e2e, first, again, graph = [], [], [], []
    for r in rows:
        v = r["peers"].get(TARGET_PEER)
        if not v or "over_cap" in v:
            continue
        n = f"{r['obstacles']:,}"
        if v.get("e2e_vs_tangent"):
            e2e.append(
                f"{n} {'yes' if v['e2e_vs_tangent'] > 1 else 'no'} ({_ratio(v['e2e_vs_tangent'], 1.0)})"
            )
        pairs = (
            ("query_vs_site_first", first),
            ("query_vs_site_again", again),
            ("query_vs_site_graph_first", graph),
        )
        for key, acc in pairs:
            if v.get(key):
                acc.append(f"{n} {'yes' if v[key] >= 0.5 else 'no'} ({_ratio(v[key], 1.0)})")
    if not (e2e or first or again):
        return []
    out = [f"Targets against {TARGET_PEER} (issue 19, part 3):", ""]
    out.append(f"- `tangent` end to end faster than its build + query: {'; '.join(e2e) or '-'}")
    out.append(f"- prepared site, first query within x2 of its query: {'; '.join(first) or '-'}")
    out.append(f"- prepared site, the same query again within x2 of its query: {'; '.join(again) or '-'}")
    out.append(f"- site with its graph built, first query within x2 of its query: {'; '.join(graph) or '-'}")
    out.append("")
    return out


def _search_md(records: list[dict[str, Any]], s: dict[str, Any]) -> list[str]:
    if not s["search_rate"]:
        return []
    out = [
        "### Search on the raw 0.2 mm raster",
        "",
        "*exhaustive*: the goal walled in (cells settled: the tool's own count where it reports "
        "one, else the start's component); *far*: the same cells, reachable (opposite hexagon "
        "corners), settled cells as the tool counts them; *again*: the far query a second time "
        "on the same prepared input (the first query on a new map also pays for the fresh "
        "memory it touches); *trivial*: a neighbour cell (the fixed cost of one query). Query "
        "times only: building each tool's input is in the end-to-end times of the other tables.",
        "",
    ]
    rows = []
    for tool, v in s["search_rate"].items():
        rows.append(
            [
                tool,
                f"{int(v['cells']):,}" if v.get("cells") else "-",
                _ms(v.get("plan_s")),
                f"{v['cells_per_s'] / 1e6:.2f}" if v.get("cells_per_s") else "-",
                _ms(v.get("far_query_s")),
                f"{int(v['far_cells']):,}" if v.get("far_cells") else "-",
                f"{v['far_cells_per_s'] / 1e6:.2f}" if v.get("far_cells_per_s") else "-",
                _ms(v.get("far_repeat_s")),
                f"{v['far_repeat_cells_per_s'] / 1e6:.2f}" if v.get("far_repeat_cells_per_s") else "-",
                _ms(v.get("trivial_query_s")),
            ]
        )
    out += _table(
        [
            "tool",
            "exhaustive: cells settled",
            "ms",
            "M cells/s",
            "far query ms",
            "far: cells settled",
            "M cells/s",
            "far again ms",
            "M cells/s",
            "trivial query ms",
        ],
        rows,
    )
    out.append("")
    return out


def _crosscheck_md(records: list[dict[str, Any]]) -> list[str]:
    out = ["### Cross-check of optimal costs (same raster, same start and goal)", ""]
    rows = []
    for t in records:
        for c in t["crosscheck"]:
            rows.append(
                [
                    t["name"],
                    c["rules"],
                    c["reference"],
                    c["tool"],
                    f"{c['max_abs_diff']:.2e}",
                    "yes" if c["agree"] else "**NO**",
                ]
            )
    if not rows:
        return []
    out += _table(["task", "rules", "reference", "tool", "max cost diff (cells)", "agree"], rows)
    out.append("")
    out.append(
        "Rules: `octile-nocut` = 8-connected, diagonal sqrt 2, no corner cutting (beadpath, MovingAI); "
        "`octile-cut` = the same with corner cutting (scikit-image); `chebyshev-cut` = every move "
        "costs 1, corner cutting (pyastar2d, read from its source). networkx solves each rule set as "
        "an independent reference."
    )
    out.append("")
    return out


def _clearance_md(s: dict[str, Any]) -> list[str]:
    out = ["### Paths that do not keep the full clearance (measured by beadpath's exact environment)", ""]
    if not s["clearance_violations"]:
        return [*out, "None.", ""]
    rows = [
        [v["task"], v["tool"], f"{v['min_clearance']:.3f}", f"{v['clearance']:g}"]
        for v in s["clearance_violations"]
    ]
    out += _table(["task", "tool", "min clearance mm", "required mm"], rows)
    out.append("")
    return out


# --------------------------------------------------------------------------- plots


def plot_scaling(records: list[dict[str, Any]], group: str, out_dir: Path) -> list[Path]:
    """Log-log time against cells (``cells``) or obstacles (``obstacles``), every tool on
    one figure: end to end (left) and planning alone (right: for Polyanya and
    extremitypathfinder the query on the kept mesh or graph, and beside them ``tangent``'s
    query on a prepared site, first (dashed) and again (dotted)). Runs over their time cap keep
    their measured point; tools killed at the cap end where they were last measured, and the
    caps are drawn as dotted lines. The legend sits under the axes. Returns the PNG and SVG
    paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tasks = [t for t in records if t["group"] == group]
    if not tasks:
        return []
    xkey = "cells" if group == "cells" else "obstacles"
    series: dict[str, list[tuple[float, float, float]]] = {}
    site: list[tuple[float, float, float, float]] = []
    for t in tasks:
        for rec in t["results"]:
            if "error" in rec or "e2e_s" not in rec or not rec.get("success"):
                continue
            if rec["tool"] == SITE_TOOL:
                again = rec.get("info", {}).get("again_s")
                graph = rec.get("info", {}).get("graph_first_s")
                site.append((t[xkey], rec["plan_s"], again or math.nan, graph or math.nan))
                continue
            series.setdefault(rec["tool"], []).append((t[xkey], rec["e2e_s"], rec["plan_s"]))
    if not series:
        return []
    fig, axes = plt.subplots(1, 2, figsize=(14, 6.6), sharey=True)
    others = plt.get_cmap("tab20b").colors  # clear of the peers' red, orange, green, cyan
    strong = {"Polyanya 16-gon": "#d62728", "Polyanya 64-gon": "#ff7f0e"}
    strong |= {"extremitypathfinder 16-gon": "#2ca02c", "extremitypathfinder 64-gon": "#17becf"}
    markers = "osD^v<>ph*XP"
    names = sorted(series, key=lambda n: (n != "beadpath tangent", n not in strong, n))
    for i, tool in enumerate(names):
        pts = sorted(series[tool])
        xs = [p[0] for p in pts]
        style: dict[str, Any] = {"marker": markers[i % len(markers)], "ms": 4}
        if tool == "beadpath tangent":
            style.update(color="black", lw=2.8, ms=6, zorder=5)
        elif tool in strong:
            style.update(color=strong[tool], lw=2.2, ls="--", ms=6, zorder=4)
        else:
            ours = tool.startswith("beadpath")
            style.update(color=others[i % len(others)], lw=1.2, ls="-" if ours else "-.", alpha=0.75)
        axes[0].plot(xs, [max(p[1], 1e-7) for p in pts], label=tool, **style)
        axes[1].plot(xs, [max(p[2], 1e-7) for p in pts], label=tool, **style)
    if site:
        # tangent's query on a prepared site, beside the peers' query on their kept mesh
        pts = sorted(site)
        xs = [p[0] for p in pts]
        lines = (
            (1, "--", "o", "tangent, prepared site query"),
            (2, ":", "s", "tangent, prepared site, same query again"),
            (3, "-.", "^", "tangent, site with its graph built, first query"),
        )
        for k, ls, marker, label in lines:
            ys = [max(p[k], 1e-7) for p in pts]
            axes[1].plot(xs, ys, ls=ls, marker=marker, color="black", lw=2.0, ms=5, zorder=5, label=label)
    caps = sorted(
        {float(t["params"][k]) for t in tasks for k in ("time_cap_s", "peer_cap_s") if t["params"].get(k)}
    )
    xs_all = sorted({float(t[xkey]) for t in tasks})
    titles = ("end to end", "planning alone (query on a kept mesh, graph or site)")
    for ax, what in zip(axes, titles, strict=True):
        for j, cap in enumerate(caps):
            ax.axhline(cap, color="grey", ls=":", lw=1.2, label="time caps" if j == 0 else None)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks(xs_all)
        ax.set_xticklabels([f"{x:,.0f}" if group == "obstacles" else f"{x:.2g}" for x in xs_all], fontsize=8)
        ax.minorticks_off()
        ax.set_xlabel("grid cells" if group == "cells" else "obstacles (fixed density)")
        ax.set_title(what, fontsize=10)
        ax.grid(True, which="major", alpha=0.3)
    axes[0].set_ylabel("time per structure, s (median)")
    handles, labels = axes[0].get_legend_handles_labels()
    for h, label in zip(*axes[1].get_legend_handles_labels(), strict=True):
        if label not in labels:  # the lines drawn on the right only (the prepared site)
            handles.append(h)
            labels.append(label)
    ncol = 4 if len(labels) > 8 else max(1, len(labels))
    rows = math.ceil(len(labels) / ncol)
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8, frameon=False, handlelength=3.5)
    fig.suptitle(
        "time vs grid cells (closed hexagon, 64 random obstacles)"
        if group == "cells"
        else "time vs obstacles (random points at fixed density, open leg)"
    )
    fig.tight_layout(rect=(0.0, min(0.45, 0.035 * rows + 0.02), 1.0, 1.0))
    paths = []
    for ext in ("png", "svg"):
        p = out_dir / f"scaling_{group}.{ext}"
        fig.savefig(p, dpi=90 if ext == "png" else None)
        paths.append(p)
    plt.close(fig)
    return paths


# --------------------------------------------------------------------------- writing


def run_meta(smoke: bool, reps: int, slow_reps: int = SLOW_REPS) -> dict[str, Any]:
    """Where and how this run happened."""
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=False
        ).stdout.strip()
    except OSError:
        commit = "?"
    return {
        "date": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": f"{platform.machine()} Linux, {os.cpu_count()} cores (shared), "
        f"Python {platform.python_version()}",
        "beadpath": bp.__version__,
        "commit": commit or "?",
        "smoke": smoke,
        "reps": reps,
        "slow_reps": slow_reps,
        "reps_policy": f"after one uncounted warm-up run when it takes under 1 s, the median of {reps} "
        f"runs per task and tool ({reps * 5} when a run takes under 10 ms; "
        f"{min(reps, slow_reps)} over 4 s, 1 over 20 s)"
        if reps > 1
        else "one run per task and tool (smoke)",
        "loadavg": os.getloadavg(),
    }


def write_outputs(
    records: list[dict[str, Any]],
    status: dict[str, Any],
    out: Path,
    smoke: bool,
    reps: int,
    docs: bool = False,
    meta: dict[str, Any] | None = None,
    slow_reps: int = SLOW_REPS,
) -> list[Path]:
    """Write results.json, report.md and the plots into ``out``; with ``docs`` also
    update docs/benchmarks.md (between its markers) and docs/img/. ``meta`` (when
    re-rendering a saved run) keeps that run's date, machine and commit; ``slow_reps`` is
    the runner's count for slow tools (recorded in a new run's meta)."""
    meta = meta or run_meta(smoke, reps, slow_reps)
    data = {"meta": meta, "peers": status, "summary": summary(records), "tasks": records}
    paths = [out / "results.json", out / "report.md"]
    paths[0].write_text(json.dumps(data, indent=1, default=_json_default) + "\n", encoding="utf-8")
    md = markdown(records, status, meta)
    paths[1].write_text(md, encoding="utf-8")
    plots = plot_scaling(records, "cells", out) + plot_scaling(records, "obstacles", out)
    paths += plots
    if docs:
        root = Path(__file__).resolve().parents[2]
        img = root / "docs" / "img"
        img.mkdir(parents=True, exist_ok=True)
        for p in plots:
            if p.suffix == ".png":
                shutil.copy(p, img / f"bench_{p.name}")
                paths.append(img / f"bench_{p.name}")
        doc = root / "docs" / "benchmarks.md"
        if doc.exists():
            text = doc.read_text(encoding="utf-8")
            if DOCS_START in text and DOCS_END in text:
                new = f"{DOCS_START}\n{md}{DOCS_END}"
                text = re.sub(
                    re.escape(DOCS_START) + ".*?" + re.escape(DOCS_END), lambda _m: new, text, flags=re.S
                )
                doc.write_text(text, encoding="utf-8")
                paths.append(doc)
    return paths


def _json_default(x: Any) -> Any:
    try:
        import numpy as np

        if isinstance(x, np.generic):
            return x.item()
        if isinstance(x, np.ndarray):
            return x.tolist()
    except ImportError:
        pass
    return str(x)
