"""What every command shares: the consoles, bad input (exit 2) and small parsers.

Exit codes of every command: 0 success; 1 the command ran but the answer is "no" (a leg
without a path, a program with violations); 2 bad input (the message, no traceback);
130 an interrupted study run.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Annotated, Any

import typer

from beadpath.cli.consoles import err_console as _err_console
from beadpath.cli.consoles import out_console, print_error
from beadpath.errors import BeadpathError

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_NO",
    "BadInput",
    "Force",
    "bad_input",
    "console",
    "err_console",
    "fmt_value",
    "or_list",
    "parse_params",
]

#: Exit code of a command that ran but whose answer is "no".
EXIT_NO = 1
#: Exit code of bad input.
EXIT_BAD_INPUT = 2

# Wide tables when the output is not a terminal (files, CI logs); the terminal's width otherwise.
# No emoji codes: a ``:name:`` in a user's string (a scene name, a path) is printed as it is,
# and rich's table of emoji (12 M instructions) is not imported.
# (:mod:`beadpath.cli.consoles`)
console = out_console()
err_console = _err_console()


#: The ``--force`` option of every command that writes files (see :mod:`beadpath.outputs`).
Force = Annotated[
    bool, typer.Option("--force", help="Replace existing output files (an input is never replaced).")
]


class BadInput(typer.Exit):
    """Bad input: the message was printed; exit code 2."""

    def __init__(self, message: str) -> None:
        print_error(message)
        super().__init__(code=EXIT_BAD_INPUT)


@contextmanager
def bad_input() -> Iterator[None]:
    """Turn a :class:`~beadpath.errors.BeadpathError` raised inside into :class:`BadInput`."""
    try:
        yield
    except BeadpathError as exc:
        raise BadInput(str(exc)) from None


def fmt_value(value: Any, spec: str) -> str:
    """``value`` formatted with ``spec``; ``-`` for ``None``, ``inf`` for infinity."""
    if value is None:
        return "-"
    if isinstance(value, float) and math.isinf(value):
        return "inf"
    return format(value, spec)


def or_list(names: Sequence[str]) -> str:
    """``a, b or c`` (for help texts listing the choices)."""
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} or {names[-1]}"


def parse_params(items: list[str] | None) -> dict[str, float]:
    """``--param key=value`` items as numbers by key; :class:`BadInput` naming the item."""
    params: dict[str, float] = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise BadInput(f"invalid --param = {item!r}: expected key=value, e.g. grid_size=12")
        try:
            params[key] = float(value)
        except ValueError:
            raise BadInput(f"invalid {key} = {value!r}: must be a number") from None
    return params
