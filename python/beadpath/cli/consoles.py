"""The command line's consoles, typer-free, and a line printer that needs rich only when
a line needs it.

Every command prints through rich (:data:`beadpath.cli.common.console`): wide lines (160
columns) when the output is not a terminal, no emoji codes, markup in ``[...]``.
:func:`say` prints a line exactly as ``out_console().print(text, highlight=False)``
would, without importing rich when it can: output not a terminal, the text printable
ASCII without ``[`` (no markup), single spaces between words and no word longer than
the width; rich's word wrap is then the greedy one :func:`wrap` computes. Any other line
goes through rich.
"""

from __future__ import annotations

import sys
from functools import cache
from typing import Any

__all__ = ["WIDTH", "err_console", "out_console", "print_error", "say", "wrap"]

#: The width of a console whose output is not a terminal.
WIDTH = 160


@cache
def out_console() -> Any:
    """The console of standard output (rich, imported on first use)."""
    from rich.console import Console

    return Console(width=None if sys.stdout.isatty() else WIDTH, emoji=False)


@cache
def err_console() -> Any:
    """The console of standard error (rich, imported on first use)."""
    from rich.console import Console

    return Console(stderr=True, width=None if sys.stderr.isatty() else WIDTH, emoji=False)


def print_error(message: str) -> None:
    """``error: message`` on standard error (``error:`` in bold red on a terminal)."""
    from rich.markup import escape

    err_console().print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)


def _plain(text: str, width: int) -> bool:
    """True when rich would print ``text`` as the word wrap of :func:`wrap`: printable
    ASCII, no markup, single spaces between words, none at either end, no word wider
    than ``width``."""
    if not text.isascii() or not text.isprintable() or "[" in text or "  " in text:
        return False
    if text != text.strip(" "):
        return False
    return all(len(w) <= width for w in text.split(" "))


def wrap(text: str, width: int) -> list[str]:
    """The lines rich's word wrap cuts a plain ``text`` into (see :func:`_plain`): each
    word with its space goes on the line while the word itself fits; a line keeps its
    trailing space when it fits in ``width``."""
    lines: list[str] = []
    start = 0
    offset = 0
    pos = 0
    for word in text.split(" "):
        if offset and offset + len(word) > width:
            lines.append(text[start:pos][:width])
            start = pos
            offset = 0
        offset += len(word) + 1
        pos += len(word) + 1
    lines.append(text[start:])
    return lines


def say(text: str) -> None:
    """Print ``text`` on standard output as rich would (``highlight=False``)."""
    if sys.stdout.isatty() or not _plain(text, WIDTH):
        out_console().print(text, highlight=False)
        return
    sys.stdout.write("".join(line + "\n" for line in wrap(text, WIDTH)))
