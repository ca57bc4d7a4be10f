"""The interactive viewer: ``beadpath view`` writes one self-contained HTML page.

:func:`load_viewable` reads what can be viewed (a toolpath.json of either version, or a
program the verifier reads), :func:`~beadpath.view.data.view_data` turns it into the
page's data and :func:`~beadpath.view.page.render_page` into the page;
:func:`write_view` does all three. The page is our own small canvas script
(``viewer.js``, inlined): zoom and pan, obstacles with their ids and clearance zones, the
bead footprint, colour by leg, layer, clearance margin or metric, a tooltip with a leg's
metrics, a layer slider, and a click shows a move's program line or element index
(``docs/viewer.md``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

from beadpath.view.data import ViewData, view_data
from beadpath.view.page import render_page

if TYPE_CHECKING:
    from beadpath.print_result import PrintResult
    from beadpath.scene import Scene
    from beadpath.toolpath import PlanResult
    from beadpath.verify.model import ParsedProgram

__all__ = ["ViewData", "load_viewable", "render_page", "view_data", "write_view"]


def _is_toolpath(path: Path) -> bool:
    """True for a .json file whose ``format`` is a toolpath's (else it is print points)."""
    if path.suffix.lower() != ".json":
        return False
    try:
        with path.open("rb") as fh:
            head = fh.read(4096).decode("utf-8", "replace")
    except OSError:
        return True  # load_toolpath names the file and the error
    if '"beadpath.toolpath/' in head:
        return True
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return True
    return isinstance(data, dict) and str(data.get("format", "")).startswith("beadpath.toolpath/")


def load_viewable(path: str | Path, fmt: str | None = None) -> PlanResult | PrintResult | ParsedProgram:
    """A toolpath.json (v1 or v2, read and checked key by key by
    :func:`~beadpath.export.validate.load_toolpath`, as ``export`` reads it) or, for any
    other file, the program the verifier's parser of its extension (or ``fmt``) reads;
    :class:`~beadpath.errors.InvalidInputError` (or its ``ParseError``) naming the file
    otherwise."""
    from beadpath.errors import ParseError

    p = Path(path)
    if fmt is None and _is_toolpath(p):
        from beadpath.export.validate import load_toolpath

        return load_toolpath(p)
    from beadpath.verify import parse_file

    prog = parse_file(p, fmt)
    if not prog.moves:
        raise ParseError("no moves with a known start found: nothing to view", str(p))
    return prog


def write_view(
    item: PlanResult | PrintResult | ParsedProgram,
    out: str | Path,
    source: str = "",
    scene: Scene | None = None,
) -> ViewData:
    """Write the viewer page of ``item`` to ``out`` (see :func:`view_data` for
    ``source`` and ``scene``); the data it shows."""
    data = view_data(item, source, scene)
    Path(out).write_text(render_page(data.payload()), encoding="utf-8")
    return data
