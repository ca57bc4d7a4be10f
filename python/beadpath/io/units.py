"""Length units of site files, and their factors to millimetres."""

from __future__ import annotations

from beadpath.errors import InvalidInputError

__all__ = ["UNITS", "mm_per"]

#: Millimetres per unit, by the names a user may give (``--units``).
UNITS: dict[str, float] = {
    "mm": 1.0,
    "cm": 10.0,
    "dm": 100.0,
    "m": 1000.0,
    "km": 1_000_000.0,
    "in": 25.4,
    "ft": 304.8,
    "yd": 914.4,
    "um": 0.001,
}


def mm_per(unit: str, field: str = "units") -> float:
    """Millimetres per ``unit`` (a name of :data:`UNITS`, any case); :class:`InvalidInputError`
    naming ``field`` otherwise."""
    key = unit.strip().lower() if isinstance(unit, str) else unit
    if key not in UNITS:
        raise InvalidInputError.of(field, repr(unit), f"must be one of {', '.join(UNITS)}")
    return UNITS[key]
