"""A program's moves packed for the core: one row of 19 float64 numbers per
:class:`~beadpath.export.program.Move` (the core's ``program_moves`` table), the form
the program-wide computations in Rust read (:func:`beadpath._core.program_timing`,
:func:`beadpath._core.gcode_lines`) and the vectorised number check uses.

Columns: ``print`` (1) or travel (0), ``has_start``, the start's x, y, z (NaN without
one), the end's x, y, z, ``has_arc``, the arc's centre x, y, radius, start angle and
sweep (rad; 0 without one), ``layer``, ``leg``, ``stroke``, ``structure`` and the move's
XY length (:attr:`~beadpath.export.program.Move.xy_length`, computed here so Python and
the core use the same value).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from beadpath.export.program import Move, PrintProgram

__all__ = ["COLUMNS", "move_table", "program_table"]

#: Columns of a packed move table.
COLUMNS = 19

_NONE3 = (math.nan, math.nan, math.nan)


def move_table(moves: list[Move]) -> np.ndarray:
    """``moves`` as an ``(n, 19)`` float64 array (see the module docs), filled column by
    column."""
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


def program_table(prog: PrintProgram) -> np.ndarray:
    """The packed table of ``prog.moves``, built once per list of moves (kept on the
    program while its ``moves`` stays the same list of the same length)."""
    moves = prog.moves
    cached = prog.packed
    if cached is not None and cached[0] is moves and cached[1] == len(moves):
        return cached[2]
    table = move_table(moves)
    prog.packed = (moves, len(moves), table)
    return table
