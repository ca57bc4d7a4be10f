"""The API's checks of one number, numpy's scalars included, without importing numpy.

A value can only be a numpy scalar when numpy is imported already (``sys.modules``), so
each check reads numpy's types from there and leaves numpy unimported otherwise: the
command line's ``plan`` never imports it (``docs/benchmarks.md``, session 14).
"""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["is_flag", "is_real", "is_whole"]


def _numpy_types(*names: str) -> tuple[type, ...]:
    """numpy's types ``names`` when numpy is imported, else none."""
    np = sys.modules.get("numpy")
    return () if np is None else tuple(getattr(np, n) for n in names)


# Each check answers a plain ``int``, ``float`` or ``bool`` (what a call passes nearly
# always) by its exact type first: with numpy imported, collecting numpy's types costs
# about 2 µs a call, a per cent of a small grid plan (``docs/benchmarks.md``, session 17).


def is_whole(value: Any) -> bool:
    """True for a Python or numpy integer (a bool is not one)."""
    if type(value) is int:
        return True
    if isinstance(value, bool):
        return False
    return isinstance(value, (int, *_numpy_types("integer")))


def is_real(value: Any) -> bool:
    """True for a Python or numpy integer or float (a bool is not one)."""
    if type(value) is float or type(value) is int:
        return True
    if isinstance(value, bool):
        return False
    return isinstance(value, (int, float, *_numpy_types("integer", "floating")))


def is_flag(value: Any) -> bool:
    """True for a Python or numpy bool."""
    if type(value) is bool:
        return True
    return isinstance(value, (bool, *_numpy_types("bool_")))
