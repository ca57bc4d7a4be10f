"""SVG of the print: the workspace, obstacles with their clearance zones, and one
Inkscape layer (``<g inkscape:groupmode="layer">``) per print layer with the printed
path (arcs as exact SVG arcs) and the travel (dashed). y points up as in the scene.
In a print (``beadpath.toolpath/2``) an obstacle with a height range is drawn in the
layers whose band it meets only.
"""

from __future__ import annotations

import math

from beadpath.export.program import PrintProgram
from beadpath.export.sanitize import comment

__all__ = ["svg_files", "to_svg"]


def _escape(text: str) -> str:
    """``text`` with ``&``, ``<`` and ``>`` as entities (what :func:`xml.sax.saxutils.escape`
    does, without its import of :mod:`urllib.request`, a tenth of a second of start-up)."""
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def to_svg(prog: PrintProgram) -> str:
    """The program as an SVG document."""
    sc = prog.result.scene
    w, h = sc.workspace.width, sc.workspace.height
    c = sc.effective_clearance

    def pt(x: float, y: float) -> str:
        return f"{x:.3f},{h - y:.3f}"

    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" '
        f'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" '
        f'width="{w:g}mm" height="{h:g}mm" viewBox="0 0 {w:g} {h:g}">',
        f"<title>{_escape(comment(sc.name or 'beadpath print'))}: {prog.layers} layers</title>",
        f'<rect x="0" y="0" width="{w:g}" height="{h:g}" fill="white" stroke="black" stroke-width="1"/>',
        '<g id="obstacles">',
    ]
    # a print: an obstacle with a height range is drawn in the layers whose band it meets
    ranged = {}
    if prog.is_print:
        for kind in ("circles", "polygons"):
            for i in range(len(getattr(sc.obstacles, kind))):
                src = sc.obstacles.source_of(kind, i)
                if src is not None and src.z is not None:
                    ranged[(kind, i)] = src.z

    def obstacles(keep) -> list[str]:
        lines = []
        for i, (x, y, r) in enumerate(sc.obstacles.circles):
            if keep(("circles", i)):
                lines.append(
                    f'<circle cx="{x:.3f}" cy="{h - y:.3f}" r="{r + c:.3f}" fill="red" fill-opacity="0.12"/>'
                )
                lines.append(f'<circle cx="{x:.3f}" cy="{h - y:.3f}" r="{max(r, 1.0):.3f}" fill="dimgray"/>')
        for i, poly in enumerate(sc.obstacles.polygons):
            if keep(("polygons", i)):
                d = " ".join(pt(x, y) for x, y in poly)
                lines.append(
                    f'<polygon points="{d}" fill="dimgray" stroke="red" stroke-opacity="0.12" '
                    f'stroke-width="{2 * c:.3f}" stroke-linejoin="round"/>'
                )
        return lines

    out += obstacles(lambda key: key not in ranged)
    out.append("</g>")
    bands = {x.index: x.band for x in prog.result.layers} if prog.is_print else {}  # type: ignore[union-attr]
    for k in range(prog.layers):
        z = prog.layer_z(k)
        out.append(f'<g id="layer-{k}" inkscape:groupmode="layer" inkscape:label="layer {k} z={z:g}">')
        if ranged and k in bands:
            lo, hi = bands[k]
            out += obstacles(
                lambda key, lo=lo, hi=hi: key in ranged and ranged[key][0] <= hi and ranged[key][1] >= lo
            )
        for kind, style in (
            ("print", f'stroke="steelblue" stroke-width="{prog.bead_width:g}" stroke-opacity="0.5"'),
            ("travel", 'stroke="gray" stroke-width="1" stroke-dasharray="4 3"'),
        ):
            d: list[str] = []
            last = None
            for m in prog.moves:
                if m.layer != k or m.kind != kind or m.start is None:
                    continue
                if last is None or math.dist(last, m.start[:2]) > 1e-9:
                    d.append("M " + pt(*m.start[:2]))
                if m.arc is None:
                    d.append("L " + pt(*m.end[:2]))
                else:
                    large = int(abs(m.arc.sweep) > math.pi)
                    sweep_flag = int(m.arc.sweep < 0)  # y is flipped
                    d.append(f"A {m.arc.r:.3f} {m.arc.r:.3f} 0 {large} {sweep_flag} {pt(*m.end[:2])}")
                last = m.end[:2]
            if d:
                out.append(f'<path d="{" ".join(d)}" fill="none" {style} stroke-linecap="round"/>')
        out.append("</g>")
    out.append("</svg>")
    return "\n".join(out) + "\n"


def svg_files(prog: PrintProgram, stem: str) -> dict[str, str]:
    """The program drawn as ``{stem}.svg``."""
    return {f"{stem}.svg": to_svg(prog)}
