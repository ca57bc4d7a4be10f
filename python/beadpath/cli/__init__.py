"""The ``beadpath`` command line (typer): parse, call the library, print.

One module per command group, no logic of its own; nothing in the library imports this
package (a test checks the import graph). :func:`main` is the console script's entry point.

Exit codes: 0 every leg has a clear path; 1 some leg has none (reasons printed);
2 bad input (the message, no traceback).

The names below are imported on first use (PEP 562), so ``beadpath --version`` answers
before typer and rich are imported.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING

from beadpath._lazy import lazy_getattr
from beadpath.paper import DEMO_CASES, DEMO_SEED, PAPER_PLANNERS, demo_scene  # light: no scene at import

if TYPE_CHECKING:
    from beadpath.cli.common import BadInput, console
    from beadpath.cli.main import app

__all__ = ["DEMO_CASES", "DEMO_SEED", "PAPER_PLANNERS", "BadInput", "app", "console", "demo_scene", "main"]

#: Where the lazily imported names live.
_LAZY = {"BadInput": "beadpath.cli.common", "console": "beadpath.cli.common", "app": "beadpath.cli.main"}


__getattr__ = lazy_getattr("beadpath.cli", _LAZY, globals())


def main() -> None:
    """Entry point of the ``beadpath`` script (:func:`beadpath.cli.main.main`); a lone
    ``--version`` is answered at once, as the app's own ``--version`` would. matplotlib,
    when a command draws, is imported leanly (:func:`beadpath.plotlib.lean_import`), and
    pydantic loads no plugins (``PYDANTIC_DISABLE_PLUGINS``, unless set) and, while it loads
    none, does not import its plugin loader (:func:`beadpath.cli.plugins.skip_plugin_loader`).
    ``export`` in its common forms runs without typer (:func:`beadpath.cli.export_run.direct`)."""
    if sys.argv[1:] == ["--version"]:
        from beadpath._core import __version__

        print(f"beadpath {__version__}")
        return
    import os

    # pydantic (the scene's models, typer's option types) otherwise looks for plugins
    # among every installed distribution's entry points at its first validation; the
    # command line uses none (a user's own setting of the variable wins)
    os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    from beadpath.cli.plugins import skip_plugin_loader

    skip_plugin_loader()  # nor does it import the plugin loader's importlib.metadata
    from beadpath.plotlib import lean_import

    lean_import()  # figures only: matplotlib's set() docstrings are not needed here
    if sys.argv[1:2] == ["export"]:
        from beadpath.cli.export_run import direct

        if direct(sys.argv[2:]):  # the common forms of export run without typer (and exit)
            return
    from beadpath.cli.main import main as run

    run()
