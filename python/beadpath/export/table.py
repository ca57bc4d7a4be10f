"""A program's moves packed for the core: one row of 19 float64 numbers per move (the
core's ``program_moves`` table), the form the program is built in
(:func:`beadpath._core.build_print_moves`), split for the pump
(:func:`beadpath._core.pump_split`), timed (:func:`beadpath._core.program_timing`) and
written (:func:`beadpath._core.gcode_lines`), and the vectorised number check reads.

Columns: ``print`` (1) or travel (0), ``has_start``, the start's x, y, z (NaN without
one), the end's x, y, z, ``has_arc``, the arc's centre x, y, radius, start angle and
sweep (rad; 0 without one), ``layer``, ``leg``, ``stroke``, ``structure`` and the move's
XY length (:attr:`~beadpath.export.program.Move.xy_length`, as Python computes it).

:class:`MoveRows` shows a table as a sequence of :class:`~beadpath.export.program.Move`
objects, each built when it is read, for the writers and callers that want objects.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, overload

import numpy as np

from beadpath.export.program import Move
from beadpath.toolpath import Arc

if TYPE_CHECKING:
    from beadpath.export.program import PrintProgram

__all__ = ["COLUMNS", "MoveRows", "move_of_row", "move_table", "program_table"]

#: Columns of a packed move table.
COLUMNS = 19

_NONE3 = (math.nan, math.nan, math.nan)


def move_table(moves: Sequence[Move]) -> np.ndarray:
    """``moves`` as an ``(n, 19)`` float64 array (see the module docs), filled column by
    column (a :class:`MoveRows` gives its own table)."""
    if isinstance(moves, MoveRows):
        return moves.table
    n = len(moves)
    t = np.zeros((n, COLUMNS), dtype=np.float64)
    if n == 0:
        return t
    starts = [m.start for m in moves]
    t[:, 0] = [m.kind == "print" for m in moves]
    t[:, 1] = [s is not None for s in starts]
    t[:, 2:5] = [_NONE3 if s is None else s for s in starts]
    t[:, 5:8] = [m.end for m in moves]
    for i, m in enumerate(moves):
        a = m.arc
        if a is not None:
            t[i, 8:14] = (1.0, a.cx, a.cy, a.r, a.start, a.sweep)
    t[:, 14] = [m.layer for m in moves]
    t[:, 15] = [m.leg for m in moves]
    t[:, 16] = [m.stroke for m in moves]
    t[:, 17] = [m.structure for m in moves]
    # the length as Move.xy_length computes it (math.hypot), so Python and the core agree
    t[:, 18] = [m.xy_length for m in moves]
    return t


def move_of_row(r: Sequence[float]) -> Move:
    """The :class:`~beadpath.export.program.Move` of one packed row (a list of 19 floats)."""
    return Move(
        "print" if r[0] == 1.0 else "travel",
        (r[2], r[3], r[4]) if r[1] == 1.0 else None,
        (r[5], r[6], r[7]),
        int(r[14]),
        int(r[15]),
        Arc(r[9], r[10], r[11], r[12], r[13]) if r[8] == 1.0 else None,
        int(r[16]),
        int(r[17]),
    )


class MoveRows(Sequence["Move"]):
    """A packed move table read as a sequence of moves: ``rows[i]`` builds move ``i``
    (:func:`move_of_row`); iterating builds them one by one. The table is not copied."""

    __slots__ = ("table",)

    def __init__(self, table: np.ndarray) -> None:
        if table.ndim != 2 or table.shape[1] != COLUMNS:
            raise ValueError(f"a move table has shape (n, {COLUMNS}), not {table.shape}")
        #: The packed table, ``(n, 19)`` float64.
        self.table = table

    def __len__(self) -> int:
        return int(self.table.shape[0])

    @overload
    def __getitem__(self, i: int) -> Move: ...
    @overload
    def __getitem__(self, i: slice) -> list[Move]: ...
    def __getitem__(self, i: int | slice) -> Move | list[Move]:
        if isinstance(i, slice):
            return [move_of_row(r) for r in self.table[i].tolist()]
        return move_of_row(self.table[i].tolist())

    def __iter__(self) -> Iterator[Move]:
        for r in self.table.tolist():
            yield move_of_row(r)

    def __repr__(self) -> str:
        return f"MoveRows({len(self)} moves)"


def program_table(prog: PrintProgram) -> np.ndarray:
    """The packed table of ``prog.moves``: a :class:`MoveRows`'s own, else packed once per
    list of moves (kept on the program while its ``moves`` stays the same list of the
    same length)."""
    moves = prog.moves
    if isinstance(moves, MoveRows):
        return moves.table
    cached = prog.packed
    if cached is not None and cached[0] is moves and cached[1] == len(moves):
        return cached[2]
    table = move_table(moves)
    prog.packed = (moves, len(moves), table)
    return table
