"""Scene importers: obstacles, structures and the workspace read from other formats.

What goes here: one module per format (``dxf``, ``ros_map``, ``geojson``, ``ifc``,
``cloud``), each with one importer function ``(path, **options) -> SceneParts``
(the :class:`~beadpath.io.model.Importer` protocol) and, when the format can be told by
its content, a sniffing function; and one table, :data:`~beadpath.io.registry.IMPORTERS`,
that names each format, its file suffixes and its sniffer. A new format is one module
plus one line in that table. Importers only read and convert: the scene's rules stay in
:class:`beadpath.scene.Scene` (and the core); :mod:`beadpath.io.assemble` merges the parts
of several files and makes the scene; :mod:`beadpath.io.roles` maps layers to roles and
:mod:`beadpath.io.units` units to millimetres.

>>> from beadpath.io import import_file
>>> # parts = import_file("site.geojson")
>>> # parts.to_scene(bead_width=20).save("scene.yaml")

Bad input raises :class:`beadpath.errors.InvalidInputError` naming the feature and the
field, e.g. ``invalid features[2].properties.radius = -5: must be a number >= 0``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from beadpath._lazy import lazy_getattr

if TYPE_CHECKING:
    from beadpath.io.model import ImportedObstacle, ImportedStructure, Importer, Provenance, SceneParts
    from beadpath.io.registry import IMPORTERS, ImporterEntry, import_file, import_files, importer_for

#: Where each name lives: imported on first use (PEP 562), so that reading a scene file
#: (:mod:`beadpath.io.text`) does not import every format's importer.
_LAZY: dict[str, str] = {
    **dict.fromkeys(
        ("ImportedObstacle", "ImportedStructure", "Importer", "Provenance", "SceneParts"), "beadpath.io.model"
    ),
    **dict.fromkeys(
        ("IMPORTERS", "ImporterEntry", "import_file", "import_files", "importer_for"), "beadpath.io.registry"
    ),
}


__getattr__ = lazy_getattr("beadpath.io", _LAZY, globals())


def __dir__() -> list[str]:
    """The module's names with the lazy ones."""
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "IMPORTERS",
    "ImportedObstacle",
    "ImportedStructure",
    "Importer",
    "ImporterEntry",
    "Provenance",
    "SceneParts",
    "import_file",
    "import_files",
    "importer_for",
]
