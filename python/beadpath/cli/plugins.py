"""pydantic without its plugin loader's import when plugins are disabled.

pydantic asks ``pydantic.plugin._loader.get_plugins()`` for plugins each time it builds a
validator (the scene's models, typer's option types); that module imports
``importlib.metadata`` (with ``email``, ``zipfile``, ``csv``: about 54 M instructions,
4 % of ``beadpath plan --no-plot``) at its top, although with ``PYDANTIC_DISABLE_PLUGINS``
set to ``__all__``, ``1`` or ``true`` it returns no plugins without reading any entry
point. :func:`skip_plugin_loader` puts a stand-in module under that name, before pydantic
imports its own: the same answer while plugins are disabled, pydantic's own loader (imported
then, and put in its place) once they are not. The command line disables them
(:func:`beadpath.cli.main`); a user's own setting of the variable still wins.
"""

from __future__ import annotations

import os
import sys
import types
from collections.abc import Iterable
from typing import Any

__all__ = ["LOADER", "skip_plugin_loader"]

#: pydantic's plugin loader module.
LOADER = "pydantic.plugin._loader"
#: The values of ``PYDANTIC_DISABLE_PLUGINS`` for which pydantic loads no plugin at all.
_DISABLED = ("__all__", "1", "true")

#: pydantic's own loader, once the stand-in imported it.
_real: types.ModuleType | None = None


def _real_loader() -> types.ModuleType:
    """pydantic's own loader module, imported from its file (once) and put in ``sys.modules``."""
    global _real
    if _real is not None:
        return _real
    import importlib.machinery
    import importlib.util

    import pydantic.plugin

    spec = importlib.machinery.PathFinder.find_spec(LOADER, list(pydantic.plugin.__path__))
    if spec is None or spec.loader is None:  # pragma: no cover - a pydantic without the module
        raise ImportError(f"no module named {LOADER!r}")
    module = importlib.util.module_from_spec(spec)
    sys.modules[LOADER] = module
    spec.loader.exec_module(module)
    _real = module
    return module


def _get_plugins() -> Iterable[Any]:
    """No plugins while ``PYDANTIC_DISABLE_PLUGINS`` disables them all (read at each
    call, as pydantic does); else pydantic's own ``get_plugins()``."""
    if os.getenv("PYDANTIC_DISABLE_PLUGINS") in _DISABLED:
        return ()
    return _real_loader().get_plugins()


def _loader_attribute(name: str) -> Any:
    """Any other name of the stand-in: pydantic's own module's (the import system's
    questions, ``__path__`` and the like, are answered as for a plain module)."""
    if name.startswith("__"):
        raise AttributeError(name)
    return getattr(_real_loader(), name)


def _stand_in() -> types.ModuleType:
    module = types.ModuleType(LOADER, "Stand-in for pydantic's plugin loader (beadpath.cli.plugins).")
    module.get_plugins = _get_plugins  # type: ignore[attr-defined]
    module.__getattr__ = _loader_attribute  # type: ignore[attr-defined]
    return module


def skip_plugin_loader() -> bool:
    """Put the stand-in loader in place when plugins are disabled and pydantic's own loader
    is not imported yet; True when it was put in place."""
    if os.getenv("PYDANTIC_DISABLE_PLUGINS") not in _DISABLED or LOADER in sys.modules:
        return False
    sys.modules[LOADER] = _stand_in()
    return True
