"""The one table of scene importers: a new format is an importer module plus one line here.

Each :class:`ImporterEntry` names the format, the file suffixes that select it, a
sniffing function (the file's first bytes -> whether it is this format; used when the
suffix says nothing) and the importer (the :class:`~beadpath.io.model.Importer` protocol).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from beadpath.errors import InvalidInputError
from beadpath.io import cloud, dxf, geojson, ifc, ros_map
from beadpath.io.model import Importer, SceneParts

__all__ = ["IMPORTERS", "SNIFF_BYTES", "ImporterEntry", "import_file", "import_files", "importer_for"]

#: How many leading bytes of a file the sniffers see.
SNIFF_BYTES = 4096


@dataclass(frozen=True)
class ImporterEntry:
    """One scene format: ``name``, the ``suffixes`` that select it (lower case), ``sniff``
    (leading bytes -> is it this format?), ``load`` (the importer), a one-line ``doc``,
    the ``options`` (keyword names) its importer takes and the pip ``extra`` it needs
    (``None``: none)."""

    name: str
    suffixes: tuple[str, ...]
    sniff: Callable[[bytes], bool]
    load: Importer
    doc: str
    options: tuple[str, ...] = ()
    extra: str | None = None


#: Every scene importer by name.
IMPORTERS: dict[str, ImporterEntry] = {
    e.name: e
    for e in (
        # one line per format, in this order: dxf, ros, geojson, ifc, las, ply
        ImporterEntry(
            "dxf",
            (".dxf",),
            dxf.sniff_dxf,
            dxf.load_dxf,
            "DXF drawings (ezdxf): entities by layer role, blocks, curves outside within a tolerance.",
            ("units", "layers", "height", "line_width", "tolerance", "origin", "holes"),
            extra="dxf",
        ),
        ImporterEntry(
            "ros",
            (),  # a map.yaml: .yaml is a scene's suffix too, so the content tells (sniff_ros_map)
            ros_map.sniff_ros_map,
            ros_map.load_ros_map,
            "ROS map_server map (map.yaml + PGM/PNG image): one occupancy raster obstacle.",
            ("unknown", "units", "origin", "crop"),
        ),
        ImporterEntry(
            "geojson",
            (".geojson",),
            geojson.sniff_geojson,
            geojson.load_geojson,
            "GeoJSON features (role or layer property): obstacles, structures, workspace; plane or lon/lat.",
            ("default_radius", "line_width", "layers", "units", "origin", "crs", "to_crs", "height"),
        ),
        ImporterEntry(
            "ifc",
            (".ifc",),
            ifc.sniff_ifc,
            ifc.load_ifc,
            "IFC model: element footprints cut between two heights.",
            ("height", "layers", "units", "tolerance"),
            "ifc",
        ),
        ImporterEntry(
            "las",
            (".las", ".laz"),
            cloud.sniff_las,
            cloud.load_las,
            "LAS/LAZ point cloud: the points in a height band above the ground, as an occupancy raster.",
            cloud.OPTIONS,
            "scan",
        ),
        ImporterEntry(
            "ply",
            (".ply",),
            cloud.sniff_ply,
            cloud.load_ply,
            "PLY point cloud (its vertices): the points in a height band, as an occupancy raster.",
            cloud.OPTIONS,
        ),
    )
}


def importer_for(path: str | Path, fmt: str | None = None) -> ImporterEntry:
    """The importer of ``path``: ``fmt`` when given, else by suffix, else by content."""
    if fmt is not None:
        if fmt not in IMPORTERS:
            raise InvalidInputError.of("format", repr(fmt), f"must be one of {', '.join(IMPORTERS)}")
        return IMPORTERS[fmt]
    p = Path(path)
    suffix = p.suffix.lower()
    for e in IMPORTERS.values():
        if suffix in e.suffixes:
            return e
    try:
        with p.open("rb") as fh:
            head = fh.read(SNIFF_BYTES)
    except OSError as exc:
        raise InvalidInputError.of("path", repr(str(p)), f"cannot read: {exc}") from None
    for e in IMPORTERS.values():
        if e.sniff(head):
            return e
    if suffix in (".yaml", ".yml", ".json") and b"workspace" in head and b"structure" in head:
        raise InvalidInputError.of(
            "path",
            repr(str(p)),
            "this is a beadpath scene already: plan it as it is (beadpath plan), "
            "or import the site files it was made from",
        )
    raise InvalidInputError.of(
        "path",
        repr(str(p)),
        f"not a known scene format (by suffix or content): {', '.join(IMPORTERS)}; give the format",
    )


def import_file(path: str | Path, fmt: str | None = None, **options: Any) -> SceneParts:
    """Read ``path`` with its importer (:func:`importer_for`) and the format's ``options``.

    Options left at ``None`` are not passed; an option the format does not take is an
    :class:`InvalidInputError` naming it."""
    entry = importer_for(path, fmt)
    given = {k: v for k, v in options.items() if v is not None}
    for key in given:
        if key not in entry.options:
            takes = ", ".join(entry.options) or "none"
            raise InvalidInputError.of(
                key, repr(given[key]), f"the {entry.name} importer does not take it (it takes: {takes})"
            )
    p = Path(path)
    if not p.is_file():
        raise InvalidInputError.of("path", repr(str(p)), "no such file")
    return entry.load(p, **given)


def import_files(paths: list[str | Path], fmt: str | None = None, **options: Any) -> list[SceneParts]:
    """Read several files: each gets the ``options`` its format takes; an option no file's
    format takes is an :class:`InvalidInputError` naming it (but ``height``, which is also
    the structure's band of heights)."""
    if not paths:
        raise InvalidInputError.of("files", "[]", "give at least one file to import")
    entries = [importer_for(p, fmt) for p in paths]
    given = {k: v for k, v in options.items() if v is not None}
    for key, value in given.items():
        if key != "height" and not any(key in e.options for e in entries):
            names = ", ".join(dict.fromkeys(e.name for e in entries))
            raise InvalidInputError.of(key, repr(value), f"no importer of these files ({names}) takes it")
    return [
        import_file(p, e.name, **{k: v for k, v in given.items() if k in e.options})
        for p, e in zip(paths, entries, strict=True)
    ]
