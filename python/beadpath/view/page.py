"""The viewer page: one self-contained HTML file (our own script and style inlined, the
data as JSON in a ``<script type="application/json">`` block, nothing fetched).

Every text the page shows from the input (titles, labels, program lines) travels inside
that JSON block, escaped so that it cannot close the block (``<``, ``>`` and ``&`` as
``\\u003c`` ...), and the script puts it on the page as text (``textContent``), never as
markup; the ``<title>`` is escaped as HTML.
"""

from __future__ import annotations

import html
import json
import re
from pathlib import Path
from typing import Any

__all__ = ["render_page", "script_json"]

_HERE = Path(__file__).parent

_TEMPLATE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta http-equiv="Content-Security-Policy"
 content="default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:">
<title>beadpath view: {title}</title>
<style>{css}</style>
</head>
<body>
<div id="bar">
<span id="title"></span>
<label>colour <select id="colour"></select></label>
<span id="layers"><label><input type="checkbox" id="all" checked> all layers</label>
<input type="range" id="layer" min="0" max="0" value="0" step="1"> <span id="layerlabel"></span></span>
<label><input type="checkbox" id="bead" checked> bead footprint</label>
<label><input type="checkbox" id="travels" checked> travels</label>
<label><input type="checkbox" id="zones" checked> clearance zones</label>
<label><input type="checkbox" id="ids" checked> obstacle ids</label>
<button id="zoomin" title="zoom in">+</button><button id="zoomout" title="zoom out">&minus;</button>
<button id="fit" title="fit the view (or double-click)">fit</button>
</div>
<div id="main">
<div id="stage"><canvas id="view"></canvas></div>
<div id="side">
<h2>legend</h2><div id="legend"></div>
<h2>selected</h2><div id="info">click a move to see its program line or element</div>
<h2>how to</h2><div>wheel: zoom &middot; drag: pan &middot; double-click: fit &middot;
hover: a leg's metrics</div>
</div>
</div>
<div id="tip"></div>
<script type="application/json" id="beadpath-data">{data}</script>
<script>{js}</script>
</body>
</html>
"""


def script_json(value: Any) -> str:
    """``value`` as compact JSON that is safe inside a ``<script>`` block: ``<``, ``>``
    and ``&`` written as JSON escapes (so no ``</script>`` or ``<!--`` can appear)."""
    text = json.dumps(value, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    return (
        text.replace("<", "\\u003c")
        .replace(">", "\\u003e")
        .replace("&", "\\u0026")
        .replace("\u2028", "\\u2028")
        .replace("\u2029", "\\u2029")
    )


def render_page(payload: dict[str, Any]) -> str:
    """The HTML page showing ``payload`` (:meth:`beadpath.view.data.ViewData.payload`)."""
    css = (_HERE / "viewer.css").read_text(encoding="utf-8")
    js = (_HERE / "viewer.js").read_text(encoding="utf-8")
    parts = {
        "title": html.escape(str(payload.get("title", ""))),
        "css": css,
        "js": js,
        "data": script_json(payload),
    }
    # one pass, so that no part is read as a placeholder of another
    return re.sub(r"\{(title|css|js|data)\}", lambda m: parts[m.group(1)], _TEMPLATE)
