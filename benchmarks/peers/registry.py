"""The peer adapters, one module each, and which of them import here."""

from __future__ import annotations

import importlib
from typing import Any

from .common import Tool

#: Adapter modules in table order (beadpath first).
ADAPTERS = (
    "beadpath_adapter",
    "pyastar2d_adapter",
    "skimage_adapter",
    "networkx_adapter",
    "pathfinding_adapter",
    "ompl_adapter",
    "polyanya_adapter",
    "extremitypathfinder_adapter",
)


def all_tools() -> tuple[list[Tool], dict[str, dict[str, Any]]]:
    """Tools of every adapter whose package imports, and per adapter its availability
    (``{"available": bool, "version" or "reason": str}``)."""
    tools: list[Tool] = []
    status: dict[str, dict[str, Any]] = {}
    for name in ADAPTERS:
        mod = importlib.import_module(f"{__package__}.{name}")
        ok, detail = mod.available()
        status[mod.NAME] = {"available": ok, "version" if ok else "reason": detail}
        if ok:
            tools.extend(mod.tools())
    return tools, status
