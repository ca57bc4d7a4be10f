"""Figures of a planned structure (matplotlib, imported only when a figure is drawn)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from beadpath.api import PlanResult

__all__ = ["plot_result"]

_STATUS_COLOURS = {"exact": "tab:blue", "failed": "tab:orange", "infeasible": "tab:red", "invalid": "tab:red"}


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_result(
    result: PlanResult,
    path_png: str | Path,
    path_svg: str | Path | None = None,
    title: str | None = None,
) -> None:
    """Draw ``result`` and save it as PNG (and SVG when ``path_svg`` is given).

    Shows the workspace, the obstacles (points as dots, circles and polygons filled) with
    their clearance zones translucent, each leg's path (legs without a path as a dashed
    chord), the vertices numbered, and the status in the title. Equal aspect, mm.
    """
    plt = _pyplot()
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle, Polygon, Rectangle

    scene = result.scene
    c = scene.effective_clearance
    w, h = scene.workspace.width, scene.workspace.height
    fig, ax = plt.subplots(figsize=(7, 7))
    try:
        ax.add_patch(Rectangle((0, 0), w, h, fill=False, edgecolor="black", linewidth=1.2))
        circles = scene.circles_array()
        if len(circles):
            zones = [Circle((x, y), r + c) for x, y, r in circles]
            ax.add_collection(PatchCollection(zones, facecolor="tab:red", alpha=0.12, edgecolor="none"))
            solid = [Circle((x, y), r) for x, y, r in circles if r > 0]
            if solid:
                ax.add_collection(
                    PatchCollection(solid, facecolor="dimgray", edgecolor="black", linewidth=0.4)
                )
            points = circles[circles[:, 2] == 0]
            if len(points):
                ax.plot(points[:, 0], points[:, 1], "k.", markersize=3)
        for poly in scene.polygons_arrays():
            if c > 0:
                zone = [Circle((x, y), c) for x, y in poly] + _edge_bands(poly, c)
                ax.add_collection(PatchCollection(zone, facecolor="tab:red", alpha=0.12, edgecolor="none"))
            ax.add_patch(Polygon(poly, closed=True, facecolor="tab:red", alpha=0.12, edgecolor="none"))
            ax.add_patch(Polygon(poly, closed=True, facecolor="dimgray", edgecolor="black", linewidth=0.6))
        for leg in result.legs:
            colour = _STATUS_COLOURS.get(leg.status, "black")
            if leg.status == "exact" and len(leg.points):
                ax.plot(leg.points[:, 0], leg.points[:, 1], "-", color=colour, linewidth=1.6)
            else:
                ax.plot(
                    [leg.start[0], leg.goal[0]],
                    [leg.start[1], leg.goal[1]],
                    "--",
                    color=colour,
                    linewidth=1.0,
                    alpha=0.8,
                )
        verts = scene.vertices_array()
        ax.plot(verts[:, 0], verts[:, 1], "o", color="tab:green", markersize=6, zorder=5)
        for i, (x, y) in enumerate(verts):
            ax.annotate(str(i), (x, y), textcoords="offset points", xytext=(6, 6), fontsize=9, zorder=6)
        ax.set_xlim(-0.02 * w, 1.02 * w)
        ax.set_ylim(-0.02 * h, 1.02 * h)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        exact = sum(leg.status == "exact" for leg in result.legs)
        head = title or (scene.name or "scene")
        ax.set_title(f"{head}\n{result.planner}: {result.status} ({exact}/{len(result.legs)} legs exact)")
        fig.savefig(path_png, dpi=110, bbox_inches="tight")
        if path_svg is not None:
            fig.savefig(path_svg, bbox_inches="tight")
    finally:
        plt.close(fig)


def _edge_bands(poly: Any, c: float) -> list[Any]:
    """Rectangles of half-width ``c`` around each polygon edge (part of its clearance zone)."""
    import numpy as np
    from matplotlib.patches import Polygon

    bands = []
    for a, b in zip(poly, np.roll(poly, -1, axis=0), strict=True):
        d = b - a
        n = np.hypot(*d)
        if n == 0:
            continue
        off = np.array([-d[1], d[0]]) / n * c
        bands.append(Polygon([a + off, b + off, b - off, a - off], closed=True))
    return bands
