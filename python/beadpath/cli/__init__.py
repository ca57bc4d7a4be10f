"""The ``beadpath`` command line (typer): parse, call the library, print.

One module per command group, no logic of its own; nothing in the library imports this
package (a test checks the import graph). :func:`main` is the console script's entry point.

Exit codes: 0 every leg has a clear path; 1 some leg has none (reasons printed);
2 bad input (the message, no traceback).
"""

from __future__ import annotations

from beadpath.cli.common import BadInput, console
from beadpath.cli.main import app, main
from beadpath.paper import DEMO_CASES, DEMO_SEED, PAPER_PLANNERS, demo_scene  # light: no scene at import

__all__ = ["DEMO_CASES", "DEMO_SEED", "PAPER_PLANNERS", "BadInput", "app", "console", "demo_scene", "main"]
