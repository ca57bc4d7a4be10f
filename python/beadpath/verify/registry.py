"""The one table of program parsers: a new format is a parser module plus one line here.

Each :class:`ProgramFormat` names the format (``--format``), the file suffixes it is
chosen by, the reader (a path and the options it declares -> a
:class:`~beadpath.verify.model.ParsedProgram`) and a one-line doc.
:func:`beadpath.verify.parse_file`, ``beadpath verify`` and the tests read this table.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from beadpath.errors import InvalidInputError
from beadpath.verify.gcode import read_gcode
from beadpath.verify.krl import parse_krl
from beadpath.verify.model import ParsedProgram
from beadpath.verify.points import read_csv, read_json
from beadpath.verify.rapid import parse_rapid

__all__ = ["EXTENSIONS", "PARSERS", "ProgramFormat", "format_for", "parser"]


@dataclass(frozen=True)
class ProgramFormat:
    """One program format: ``name``, the ``suffixes`` that select it (lower case), ``read``
    (path, options -> parsed program), the ``options`` it takes among ``e_mode`` (G-code
    E mode), ``signal`` (RAPID extrusion output) and ``output`` (KRL ``$OUT`` index), and a
    one-line ``doc``."""

    name: str
    suffixes: tuple[str, ...]
    read: Callable[..., ParsedProgram]
    options: tuple[str, ...]
    doc: str

    def parse(self, path: str | Path, **options: Any) -> ParsedProgram:
        """Read ``path`` with the options this format takes (the others are ignored)."""
        return self.read(Path(path), **{k: v for k, v in options.items() if k in self.options})


#: Every program format by name, in the order the CLI and docs list them.
PARSERS: dict[str, ProgramFormat] = {
    f.name: f
    for f in (
        ProgramFormat("gcode", (".gcode", ".nc", ".g"), read_gcode, ("e_mode",), "Marlin / RepRap G-code."),
        ProgramFormat(
            "rapid", (".mod", ".modx", ".prg", ".rapid"), parse_rapid, ("signal",), "ABB RAPID modules."
        ),
        ProgramFormat("krl", (".src", ".krl"), parse_krl, ("output",), "KUKA KRL (.src with its .dat)."),
        ProgramFormat("csv", (".csv",), read_csv, (), "Print points as CSV."),
        ProgramFormat("json", (".json",), read_json, (), "Print points as JSON."),
    )
}

#: Program formats by file extension (a view of :data:`PARSERS`).
EXTENSIONS: dict[str, str] = {suffix: f.name for f in PARSERS.values() for suffix in f.suffixes}


def parser(name: str) -> ProgramFormat:
    """The format called ``name``; :class:`InvalidInputError` naming it otherwise."""
    if name not in PARSERS:
        names = list(PARSERS)
        raise InvalidInputError(f"invalid format = {name!r}: must be {', '.join(names[:-1])} or {names[-1]}")
    return PARSERS[name]


def format_for(path: str | Path) -> str:
    """The program format of ``path`` from its extension."""
    suffix = Path(path).suffix.lower()
    if suffix not in EXTENSIONS:
        raise InvalidInputError(
            f"invalid program extension = {suffix!r}: use one of {', '.join(EXTENSIONS)} or --format"
        )
    return EXTENSIONS[suffix]
