"""The beadpath exception hierarchy.

Every error raised on purpose by beadpath is a :class:`BeadpathError`. The core (Rust)
defines the base classes; Python adds :class:`SceneError` for a scene that fails
validation. Every message names the field and the value, e.g.
``invalid grid_size = -1: must be in [0.01, 100000] (side of a grid cell, mm)``.

"No path" is never an exception: it is a plan status (``infeasible`` or ``failed``).
"""

from __future__ import annotations

from typing import Any

from beadpath._core import (
    BeadpathError,
    InternalError,
    InvalidInputError,
    ResourceLimitError,
    UnknownPlannerError,
)

__all__ = [
    "BeadpathError",
    "InternalError",
    "InvalidInputError",
    "ResourceLimitError",
    "SceneError",
    "UnknownPlannerError",
    "format_field",
    "scene_error_from_validation",
]


class SceneError(InvalidInputError):
    """A scene (file or model) failed validation; the message names the field and the value."""


def format_field(loc: tuple[Any, ...] | list[Any]) -> str:
    """Format a pydantic error location as a field path: ``obstacles.circles[3][2]``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _short(value: Any, limit: int = 80) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def scene_error_from_validation(exc: Any, source: str | None = None) -> SceneError:
    """Turn a :class:`pydantic.ValidationError` into a :class:`SceneError`.

    Each line of the message reads ``invalid FIELD = VALUE: REASON``; ``source`` (a file
    name) is prefixed when given.
    """
    lines = []
    for err in exc.errors(include_url=False):
        field = format_field(err.get("loc", ()))
        ctx = err.get("ctx") or {}
        if err.get("type") == "scene":
            # Raised by the scene's own cross-field checks: ctx carries field and value.
            field = ctx.get("field", field)
            lines.append(f"invalid {field} = {ctx.get('value')}: {ctx.get('reason')}")
            continue
        reason = err.get("msg", "invalid")
        if err.get("type") == "extra_forbidden":
            reason = "unknown key"
        value = _short(err.get("input"))
        lines.append(f"invalid {field or 'scene'} = {value}: {reason}")
    head = f"{source}: " if source else ""
    return SceneError(head + "; ".join(lines))
