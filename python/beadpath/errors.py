"""The beadpath exception hierarchy: every class, in one place.

Every error raised on purpose by beadpath is a :class:`BeadpathError`; every error about
bad input is an :class:`InvalidInputError` (also a :class:`ValueError`) whose ``field``,
``value`` and ``reason`` say what is wrong, and whose message names them, e.g.
``invalid grid_size = -1: must be in [0.01, 100000] (side of a grid cell, mm)``. The
core (Rust) raises these classes too: the binding builds them from the core's error.

"No path" is never an exception: it is a plan status (``infeasible`` or ``failed``).
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "BeadpathError",
    "InternalError",
    "InvalidInputError",
    "ParseError",
    "ResourceLimitError",
    "SceneError",
    "SettingsError",
    "SiteFileError",
    "StudyConfigError",
    "UnknownPlannerError",
    "format_field",
    "join_problems",
    "scene_error_from_validation",
    "shorten",
]

#: Most problems one message lists (a list of 10,000 bad items is not 10,000 lines).
MOST_PROBLEMS = 10


class BeadpathError(Exception):
    """Base of every beadpath error."""


class InvalidInputError(BeadpathError, ValueError):
    """A field of the input has a bad value.

    ``field`` names it as the user wrote it (``grid_size``, ``structure.vertices[2]``),
    ``value`` is the offending value as text and ``reason`` what is wrong and what is
    allowed; each is ``None`` when the error does not say.
    """

    def __init__(
        self, message: str, *, field: str | None = None, value: Any = None, reason: str | None = None
    ) -> None:
        super().__init__(message)
        self.field = field
        self.value = value
        self.reason = reason

    @classmethod
    def of(cls, field: str, value: str, reason: str) -> InvalidInputError:
        """The error with the message ``invalid FIELD = VALUE: REASON`` (``value`` as text)."""
        return cls(f"invalid {field} = {value}: {reason}", field=field, value=value, reason=reason)


class UnknownPlannerError(InvalidInputError):
    """The planner name is not registered (``field`` is ``planner``, ``value`` the name)."""


class ResourceLimitError(InvalidInputError):
    """The request would need too much memory or work."""


class InternalError(BeadpathError):
    """A bug in beadpath (a Rust panic was caught); please report it."""


class SceneError(InvalidInputError):
    """A scene (file or model) failed validation; the message names the field and the value."""


class SettingsError(InvalidInputError):
    """Print settings failed validation; the message names the field path and the value."""


class StudyConfigError(InvalidInputError):
    """A study config failed validation; the message names the field and the value."""


class ParseError(InvalidInputError):
    """A program cannot be read: ``file``, ``line`` (1-based, 0 when none) and a message.

    The message reads ``FILE:LINE: MESSAGE``; ``field`` is the file, ``reason`` the message.
    """

    def __init__(self, message: str, file: str = "", line: int = 0) -> None:
        message = shorten(message, 1000)  # it may quote the line (a 5,000-character cell)
        self.file, self.line, self.message = file, line, message
        where = f"{file}:{line}: " if line else (f"{file}: " if file else "")
        super().__init__(where + message, field=file or None, reason=message)


class SiteFileError(InvalidInputError):
    """A site file (DXF, map, GeoJSON, IFC, scan) cannot be imported as it is.

    ``source`` is the file, ``item`` the entity in it (``handle 1F on layer WALLS``,
    ``features[3]``, ``line 12``, ``cells 40..52 of row 7``; empty when the whole file is
    meant). The message reads ``FILE: ITEM: invalid FIELD = VALUE: REASON`` and the
    reason says what to change.
    """

    def __init__(self, source: str, item: str, field: str, value: Any, reason: str) -> None:
        self.source, self.item = source, item
        text = _short(value, 60) if not isinstance(value, str) else _cut(value, 200)
        where = f"{source}: " + (f"{item}: " if item else "")
        super().__init__(f"{where}invalid {field} = {text}: {reason}", field=field, value=text, reason=reason)


def shorten(text: str, limit: int = 300) -> str:
    """``text`` when at most ``limit`` characters, else its start and end around `` ... ``:
    a library's message that quotes the file (a 5,000-character line) stays readable."""
    if len(text) <= limit:
        return text
    tail = limit // 3
    return text[: limit - tail - 5] + " ... " + text[-tail:]


def join_problems(lines: list[str], most: int = MOST_PROBLEMS) -> str:
    """``lines`` joined by ``; ``, the first ``most`` only and then how many more."""
    text = "; ".join(lines[:most])
    return text + (f"; ... and {len(lines) - most} more" if len(lines) > most else "")


def format_field(loc: tuple[Any, ...] | list[Any]) -> str:
    """Format a pydantic error location as a field path: ``obstacles.circles[3][2]``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:  # a key as the input wrote it, cut when it is long (a 5,000-character key)
            out += ("." if out else "") + shorten(str(part), 80)
    return out


def _short(value: Any, limit: int = 80) -> str:
    return _cut(repr(value), limit)


def _cut(text: str, limit: int) -> str:
    """``text``, cut to ``limit`` characters (``...`` at the end) when longer: a value the
    input can make as long as it likes (a 5,000-character name) never fills a message."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def scene_error_from_validation(exc: Any, source: str | None = None) -> SceneError:
    """Turn a :class:`pydantic.ValidationError` into a :class:`SceneError`.

    Each line of the message reads ``invalid FIELD = VALUE: REASON``; ``source`` (a file
    name) is prefixed when given. ``field``, ``value`` and ``reason`` are the first
    problem's.
    """
    lines = []
    first: tuple[str, Any, str] | None = None
    for err in exc.errors(include_url=False):
        field = format_field(err.get("loc", ()))
        ctx = err.get("ctx") or {}
        if err.get("type") == "scene":
            # Raised by the scene's cross-field checks (the core's): ctx carries them.
            field, value, reason = ctx.get("field", field), ctx.get("value"), str(ctx.get("reason"))
        else:
            reason = err.get("msg", "invalid")
            if err.get("type") == "extra_forbidden":
                reason = "unknown key"
            value = _short(err.get("input"))
            field = field or "scene"
        first = first or (field, value, reason)
        lines.append(f"invalid {field} = {value}: {reason}")
    head = f"{source}: " if source else ""
    field, value, reason = first or (None, None, None)
    return SceneError(head + join_problems(lines), field=field, value=value, reason=reason)
