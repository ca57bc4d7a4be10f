"""What each layer of a site file is for: role patterns, and the defaults.

A role is one of :data:`ROLES`. A :class:`RoleMap` gives each layer name (a DXF layer, an
IFC class, a GeoJSON ``layer`` or ``role`` property) its role by shell-style patterns
matched case-insensitively: the user's patterns first, in the order given, then
:data:`DEFAULT_PATTERNS`; a name no pattern matches is an ``obstacle``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from fnmatch import fnmatchcase

from beadpath.errors import InvalidInputError

__all__ = ["DEFAULT_PATTERNS", "ROLES", "RoleMap", "parse_role_patterns"]

#: The roles of a layer: an obstacle, the structure's design vertices, the workspace
#: boundary, or nothing (dimensions, text, construction lines).
ROLES: tuple[str, ...] = ("obstacle", "structure", "workspace", "ignore")

#: The default patterns of each role but ``obstacle`` (which takes every other layer).
DEFAULT_PATTERNS: dict[str, tuple[str, ...]] = {
    "structure": ("*structure*", "*print*", "*design*", "*toolpath*"),
    "workspace": ("*workspace*", "*boundary*", "*bounds*", "*site-limit*", "*site_limit*"),
    "ignore": ("defpoints", "*dim*", "*text*", "*anno*", "*grid*", "*axis*", "*title*", "*viewport*"),
}


def parse_role_patterns(
    items: Iterable[str] | Mapping[str, str | Iterable[str]] | None,
) -> list[tuple[str, str]]:
    """``(role, pattern)`` pairs from ``ROLE=PATTERN`` strings (the CLI's ``--layers``)
    or a mapping ``{role: pattern or [patterns]}``; :class:`InvalidInputError` naming the
    item for a bad one."""
    if items is None:
        return []
    pairs: list[tuple[str, str]] = []
    if isinstance(items, Mapping):
        for role, pats in items.items():
            for pat in [pats] if isinstance(pats, str) else list(pats):
                pairs.append((str(role), pat))
    else:
        for i, item in enumerate(items):
            if not isinstance(item, str) or "=" not in item:
                raise InvalidInputError.of(
                    f"layers[{i}]", repr(item), "must read ROLE=PATTERN, e.g. obstacle=COL*"
                )
            role, _, pat = item.partition("=")
            pairs.append((role.strip(), pat.strip()))
    for i, (role, pat) in enumerate(pairs):
        if role not in ROLES:
            raise InvalidInputError.of(f"layers[{i}]", repr(role), f"role must be one of {', '.join(ROLES)}")
        if not pat or not isinstance(pat, str):
            raise InvalidInputError.of(f"layers[{i}]", repr(pat), "the pattern must not be empty")
    return pairs


@dataclass(frozen=True)
class RoleMap:
    """Layer name -> role: ``patterns`` (the user's, first) then the defaults."""

    patterns: tuple[tuple[str, str], ...] = ()
    defaults: Mapping[str, tuple[str, ...]] = field(default_factory=lambda: DEFAULT_PATTERNS)

    @classmethod
    def of(cls, items: Iterable[str] | Mapping[str, str | Iterable[str]] | None) -> RoleMap:
        """The map of the user's ``items`` (see :func:`parse_role_patterns`)."""
        return cls(tuple(parse_role_patterns(items)))

    def role(self, name: str | None) -> str:
        """The role of the layer ``name`` (``None`` or empty: ``obstacle``)."""
        key = (name or "").lower()
        for role, pat in self.patterns:
            if fnmatchcase(key, pat.lower()):
                return role
        for role, pats in self.defaults.items():
            if any(fnmatchcase(key, p) for p in pats):
                return role
        return "obstacle"
