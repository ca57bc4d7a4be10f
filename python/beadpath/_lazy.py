"""A package's names imported from their modules on first use (PEP 562), so importing the
package does not import them: one ``__getattr__`` for the packages that defer imports."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any


def lazy_getattr(package: str, names: dict[str, str], namespace: dict[str, Any]) -> Callable[[str], Any]:
    """The module ``__getattr__`` of ``package``: a name of ``names`` (name -> module) is
    imported from its module on first use and kept in ``namespace`` (the package's
    globals), so later lookups do not come here; any other name is an AttributeError."""

    def lookup(name: str) -> Any:
        module = names.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        import importlib

        value = getattr(importlib.import_module(module), name)
        namespace[name] = value
        return value

    return lookup
