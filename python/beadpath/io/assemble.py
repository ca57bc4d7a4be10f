"""From imported parts to a scene: several files merged, the workspace moved to the origin.

:func:`merge_parts` joins the parts of several files (a DXF floor plan and the scan of
the clutter on the slab); :func:`parts_to_scene` makes the :class:`~beadpath.scene.Scene`:

- the workspace is the files' own (the union when several give one) or, when none does,
  the bounding box of every obstacle and structure grown by ``margin``;
- every coordinate is moved so that the workspace's lower-left corner is the origin (the
  shift is ``meta.import.offset``: add it to a scene point to get the file's);
- each obstacle goes to its list (circles, polygons, regions, polylines, rasters) and its
  provenance and height range to ``obstacles.sources`` (one entry per run of obstacles of
  one list with the same provenance);
- the ``structure``-th structure is the one to print; ``height`` is its band of heights.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from beadpath.errors import InvalidInputError
from beadpath.io.model import ImportedObstacle, SceneParts
from beadpath.scene import Raster, Scene

__all__ = ["DEFAULT_MARGIN", "merge_parts", "parts_to_scene"]

#: Room (mm) around everything imported when no file gives the workspace.
DEFAULT_MARGIN = 200.0

_LIST_OF = {
    "circle": "circles",
    "polygon": "polygons",
    "region": "regions",
    "polyline": "polylines",
    "raster": "rasters",
}


def merge_parts(parts: list[SceneParts]) -> SceneParts:
    """One :class:`SceneParts` of several files' parts, in the order given (each part
    keeps its provenance; warnings are prefixed with their file when there are several)."""
    if not parts:
        raise InvalidInputError.of("files", "[]", "give at least one file to import")
    if len(parts) == 1:
        return parts[0]
    out = SceneParts(
        source=" + ".join(p.source for p in parts), format="+".join(dict.fromkeys(p.format for p in parts))
    )
    boxes = [p.workspace for p in parts if p.workspace is not None]
    if boxes:
        out.workspace = (
            min(b[0] for b in boxes),
            min(b[1] for b in boxes),
            max(b[2] for b in boxes),
            max(b[3] for b in boxes),
        )
    for p in parts:
        out.obstacles.extend(p.obstacles)
        out.structures.extend(p.structures)
        out.warnings.extend(f"{p.source}: {w}" for w in p.warnings)
    return out


def _bounds(parts: SceneParts, margin: float) -> tuple[float, float, float, float]:
    boxes = [o.bounds() for o in parts.obstacles]
    for s in parts.structures:
        xs, ys = [v[0] for v in s.vertices], [v[1] for v in s.vertices]
        boxes.append((min(xs), min(ys), max(xs), max(ys)))
    if not boxes:
        raise InvalidInputError.of(
            "workspace", "None", f"{parts.source} has no workspace, obstacle or structure"
        )
    return (
        min(b[0] for b in boxes) - margin,
        min(b[1] for b in boxes) - margin,
        max(b[2] for b in boxes) + margin,
        max(b[3] for b in boxes) + margin,
    )


def _source_key(o: ImportedObstacle) -> tuple[Any, ...]:
    p = o.provenance
    return (p.source, p.format, p.item, p.id, p.layer, p.note, o.z)


def parts_to_scene(
    parts: SceneParts,
    *,
    bead_width: float = 20.0,
    clearance: float | None = None,
    name: str | None = None,
    structure: int = 0,
    margin: float | None = None,
    height: tuple[float, float] | None = None,
) -> Scene:
    """The scene of ``parts`` (see the module doc). :class:`InvalidInputError` without a
    structure, and :class:`~beadpath.errors.SceneError` for parts the scene rejects."""
    if (
        isinstance(structure, bool)
        or not isinstance(structure, int)
        or not 0 <= structure < len(parts.structures)
    ):
        n = len(parts.structures)
        raise InvalidInputError.of(
            "structure",
            repr(structure),
            f"{parts.source} has {n} structure(s)"
            + ("" if n else ": draw the wall to print on a layer named STRUCTURE (or map one with --layers)"),
        )
    pad = DEFAULT_MARGIN if margin is None else margin
    if not (isinstance(pad, (int, float)) and pad >= 0):
        raise InvalidInputError.of("margin", repr(margin), "must be a number >= 0 (mm)")
    x0, y0, x1, y1 = parts.workspace if parts.workspace is not None else _bounds(parts, float(pad))

    def move(p: tuple[float, float]) -> list[float]:
        return [p[0] - x0, p[1] - y0]

    lists: dict[str, list[Any]] = {k: [] for k in _LIST_OF.values()}
    sources: list[dict[str, Any]] = []
    for o in parts.obstacles:
        kind = _LIST_OF[o.kind]
        if o.kind == "circle":
            assert o.circle is not None
            item: Any = [o.circle[0] - x0, o.circle[1] - y0, o.circle[2]]
        elif o.kind == "polygon":
            item = [move(p) for p in o.polygon or ()]
        elif o.kind == "region":
            item = {
                "outer": [move(p) for p in o.polygon or ()],
                "holes": [[move(p) for p in h] for h in o.holes],
            }
        elif o.kind == "polyline":
            pl = o.polyline
            assert pl is not None
            item = {"points": [move(p) for p in pl.points], "width": pl.width, "closed": pl.closed}
            if pl.bulges and any(pl.bulges):
                item["bulges"] = list(pl.bulges)
        else:
            r = o.raster
            assert r is not None
            item = Raster.of(r.cells, r.resolution, (r.origin[0] - x0, r.origin[1] - y0), r.yaw).model_dump()
        index = len(lists[kind])
        lists[kind].append(item)
        key = _source_key(o)
        last = sources[-1] if sources else None
        if (
            last is not None
            and last["kind"] == kind
            and last["_key"] == key
            and last["first"] + last["count"] == index
        ):
            last["count"] += 1
            continue
        p = o.provenance
        entry: dict[str, Any] = {
            "kind": kind,
            "first": index,
            "count": 1,
            "file": p.source,
            "format": p.format,
            "item": p.item,
        }
        if p.id is not None:
            entry["id"] = p.id
        if p.layer is not None:
            entry["layer"] = p.layer
        if p.note:
            entry["note"] = p.note
        if o.z is not None:
            entry["z"] = list(o.z)
        entry["_key"] = key
        sources.append(entry)
    for e in sources:
        del e["_key"]
    s = parts.structures[structure]
    meta: dict[str, Any] = {
        "format": parts.format,
        "source": parts.source,
        "offset": [-x0, -y0],
        "structure": s.provenance.label(),
    }
    if parts.warnings:
        meta["warnings"] = list(parts.warnings)
    struct: dict[str, Any] = {"kind": s.kind, "vertices": [move(p) for p in s.vertices]}
    if height is not None:
        struct["z"] = [float(height[0]), float(height[1])]
    data = {
        "name": name or Path(parts.source.split(" + ")[0]).stem,
        "workspace": {"width": x1 - x0, "height": y1 - y0},
        "bead_width": bead_width,
        "clearance": clearance,
        "structure": struct,
        "obstacles": {
            **{k: v for k, v in lists.items() if v or k in ("circles", "polygons")},
            "sources": sources,
        },
        "meta": {"import": meta},
    }
    return Scene.from_dict(data, source=parts.source)
