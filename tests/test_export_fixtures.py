"""Hand-made toolpaths with arcs (in toolpath.json form) shared by the export and verify tests.

The geometry is exact: tangent lines from the vertices to an obstacle's clearance circle
and the arc between the tangent points, as the ``tangent`` planner would make them.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import beadpath as bp


def _tangent_point(p, c, r, ccw):
    """Tangent point on circle (c, r) of the line from p that leaves p and runs around the
    circle in direction ``ccw`` (the arc after it turns ccw or cw)."""
    dx, dy = p[0] - c[0], p[1] - c[1]
    d = math.hypot(dx, dy)
    base = math.atan2(dy, dx)
    alpha = math.acos(r / d)
    for th in (base + alpha, base - alpha):
        t = (c[0] + r * math.cos(th), c[1] + r * math.sin(th))
        tan = (-math.sin(th), math.cos(th)) if ccw else (math.sin(th), -math.cos(th))
        if (t[0] - p[0]) * tan[0] + (t[1] - p[1]) * tan[1] > 0:
            return t, th
    raise AssertionError("no tangent")


def detour(a, b, c, r, ccw):
    """Elements from a to b around the circle (c, r): line, arc (degrees), line."""
    t1, th1 = _tangent_point(a, c, r, ccw)
    t2, th2 = _tangent_point(b, c, r, not ccw)
    sweep = th2 - th1
    if ccw and sweep < 0:
        sweep += 2 * math.pi
    if not ccw and sweep > 0:
        sweep -= 2 * math.pi
    s = math.degrees(th1)
    return [
        {"type": "line", "start": list(a), "end": list(t1)},
        {
            "type": "arc",
            "center": list(c),
            "radius": r,
            "start_angle": s,
            "end_angle": s + math.degrees(sweep),
            "ccw": ccw,
        },
        {"type": "line", "start": list(t2), "end": list(b)},
    ]


def line(a, b):
    """A line element."""
    return [{"type": "line", "start": list(a), "end": list(b)}]


def _length(els):
    total = 0.0
    for e in els:
        if e["type"] == "line":
            total += math.dist(e["start"], e["end"])
        else:
            total += e["radius"] * math.radians(abs(e["end_angle"] - e["start_angle"]))
    return total


def _points(els):
    pts = [tuple(els[0]["start"])]
    for e in els:
        if e["type"] == "line":
            pts.append(tuple(e["end"]))
        else:
            s, t = math.radians(e["start_angle"]), math.radians(e["end_angle"])
            for k in range(1, 9):
                a = s + (t - s) * k / 8
                pts.append(
                    (e["center"][0] + e["radius"] * math.cos(a), e["center"][1] + e["radius"] * math.sin(a))
                )
    return [list(p) for p in pts]


def toolpath_dict(scene: bp.Scene, legs_elements: list[list[dict]]) -> dict:
    """A toolpath.json document for ``scene`` with the given elements per leg."""
    legs = []
    for i, ((a, b), els) in enumerate(zip(scene.structure.legs, legs_elements, strict=False)):
        legs.append(
            {
                "index": i,
                "start": list(a),
                "goal": list(b),
                "status": "exact",
                "reason": "",
                "points": _points(els),
                "elements": els,
                "metrics": {"length": _length(els)},
                "stats": {},
                "runtime_s": 0.0,
            }
        )
    return {
        "format": bp.api.TOOLPATH_FORMAT,
        "beadpath_version": bp.__version__,
        "status": "exact",
        "planner": "hand",
        "params": {},
        "seed": 0,
        "resolution": scene.bead_width,
        "scene": scene.to_dict(),
        "metrics": {"length": sum(leg["metrics"]["length"] for leg in legs)},
        "setup_s": 0.0,
        "legs": legs,
    }


def open_scene() -> bp.Scene:
    """A wall (20, 60) -> (180, 60) over a column at (100, 50) r 10; clearance 10 (zone r 20)."""
    return bp.Scene.from_dict(
        {
            "name": "golden-open",
            "workspace": {"width": 200, "height": 120},
            "bead_width": 10,
            "clearance": 10,
            "structure": {"kind": "open", "vertices": [[20, 60], [180, 60]]},
            "obstacles": {"circles": [[100, 50, 10]]},
        }
    )


def closed_scene() -> bp.Scene:
    """A rectangle (20,20) (180,20) (180,100) (20,100) whose top edge detours below a rebar
    stub at (100, 105) (point obstacle, clearance 10), and a column inside at (100, 60)."""
    return bp.Scene.from_dict(
        {
            "name": "golden-closed",
            "workspace": {"width": 200, "height": 120},
            "bead_width": 10,
            "clearance": 10,
            "structure": {"kind": "closed", "vertices": [[20, 20], [180, 20], [180, 100], [20, 100]]},
            "obstacles": {"circles": [[100, 105, 0], [100, 60, 5]]},
        }
    )


def open_toolpath() -> dict:
    """The open wall's toolpath: over the top of the column (a clockwise arc)."""
    sc = open_scene()
    return toolpath_dict(sc, [detour((20.0, 60.0), (180.0, 60.0), (100.0, 50.0), 20.0, ccw=False)])


def closed_toolpath() -> dict:
    """The rectangle's toolpath; the top edge (180,100)->(20,100) dips below the stub."""
    sc = closed_scene()
    r = 10.0 + 1e-9
    return toolpath_dict(
        sc,
        [
            line((20.0, 20.0), (180.0, 20.0)),
            line((180.0, 20.0), (180.0, 100.0)),
            detour((180.0, 100.0), (20.0, 100.0), (100.0, 105.0), r, ccw=False),
            line((20.0, 100.0), (20.0, 20.0)),
        ],
    )


def write_case(tmp: Path, name: str) -> tuple[Path, Path]:
    """Write scene.yaml and toolpath.json of ``open`` or ``closed`` into ``tmp``."""
    sc, tp = (open_scene(), open_toolpath()) if name == "open" else (closed_scene(), closed_toolpath())
    tmp.mkdir(parents=True, exist_ok=True)
    scene_path = sc.save(tmp / "scene.yaml")
    tp_path = tmp / "toolpath.json"
    tp_path.write_text(json.dumps(tp, indent=1), encoding="utf-8")
    return scene_path, tp_path
