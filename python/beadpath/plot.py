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
                ax.add_collection(PatchCollection(solid, facecolor="dimgray", edgecolor="black", linewidth=0.4))
            points = circles[circles[:, 2] == 0]
            if len(points):
                ax.plot(points[:, 0], points[:, 1], "k.", markersize=3)
        for poly in scene.polygons_arrays():
            if c > 0:
                # The clearance zone of a polygon: its outline stroked at width 2c (in data units).
                xs = list(poly[:, 0]) + [poly[0, 0]]
                ys = list(poly[:, 1]) + [poly[0, 1]]
                (zone,) = ax.plot(xs, ys, color="tab:red", alpha=0.12, solid_capstyle="round",
                                  solid_joinstyle="round")
                zone.set_linewidth(_data_to_points(ax, fig, 2 * c))
            ax.add_patch(Polygon(poly, closed=True, facecolor="tab:red", alpha=0.12, edgecolor="none"))
            ax.add_patch(Polygon(poly, closed=True, facecolor="dimgray", edgecolor="black", linewidth=0.6))
        for leg in result.legs:
            colour = _STATUS_COLOURS.get(leg.status, "black")
            if leg.status == "exact" and len(leg.points):
                ax.plot(leg.points[:, 0], leg.points[:, 1], "-", color=colour, linewidth=1.6)
            else:
                ax.plot([leg.start[0], leg.goal[0]], [leg.start[1], leg.goal[1]], "--", color=colour,
                        linewidth=1.0, alpha=0.8)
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


def _data_to_points(ax: Any, fig: Any, length: float) -> float:
    """A length in data units (x axis) as a line width in points, for the current limits."""
    w = ax.get_xlim()
    ax.set_xlim(w)  # freeze
    bbox = ax.get_window_extent()
    span = abs(w[1] - w[0]) or 1.0
    return length * bbox.width / span * 72.0 / fig.dpi
