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
_NOARC = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def move_table(moves: list[Move]) -> np.ndarray:
    """``moves`` as an ``(n, 19)`` float64 array (see the module docs)."""
    rows = []
    add = rows.append
    for m in moves:
        s = m.start
        a = m.arc
        if a is not None:
            xy = a.length
        elif s is None:
            xy = 0.0
        else:
            xy = math.hypot(m.end[0] - s[0], m.end[1] - s[1])
        add(
            (
                1.0 if m.kind == "print" else 0.0,
                0.0 if s is None else 1.0,
                *(_NONE3 if s is None else s),
                *m.end,
                *(_NOARC if a is None else (1.0, a.cx, a.cy, a.r, a.start, a.sweep)),
                m.layer,
                m.leg,
                m.stroke,
                m.structure,
                xy,
            )
        )
    if not rows:
        return np.zeros((0, COLUMNS), dtype=np.float64)
    return np.array(rows, dtype=np.float64)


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
