"""matplotlib as beadpath's figures import it: a :class:`~matplotlib.figure.Figure` made
without :mod:`matplotlib.pyplot`, and, for a command-line run, a leaner import.

Where a ``beadpath plan`` run spends its time (issue 18's "plan with plots under 1 s"):
importing matplotlib is most of it, and most of that import is not loading code but
writing documentation. Each :class:`~matplotlib.artist.Artist` subclass (about 115 of
them are defined on import) builds the docstring of its ``set()`` method by inspecting
every setter of the class (``matplotlib.artist.kwdoc``: ``inspect.getdoc`` and a regular
expression per setter, some 8,000 docstrings in all). A process that never calls
``help()`` has no use for that text.

- :func:`figure` makes a figure and its axes with no figure manager or GUI backend
  (``pyplot`` is a sixth of the import, and its figures must be closed);
  :meth:`~matplotlib.figure.Figure.savefig` picks the Agg or SVG canvas by suffix.
- :func:`lean_import` (set by the command line, :func:`beadpath.cli.main`): the first
  import of matplotlib's figure modules then leaves the ``set()`` docstrings' property
  lists out (the signatures are kept, and nothing matplotlib draws changes). A library
  user's process, where ``help(line.set)`` may matter, imports matplotlib as it is.
"""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["LEFT_OUT", "figure", "import_matplotlib", "lean_import"]

#: The ``set()`` docstrings' property list after a lean import.
LEFT_OUT = "(the property list is left out: beadpath imported matplotlib for figures only)"
#: The modules a beadpath figure needs, imported together (their artist classes included).
_MODULES = (
    "matplotlib.figure",
    "matplotlib.backends.backend_agg",
    "matplotlib.backends.backend_svg",
    "matplotlib.collections",
    "matplotlib.lines",
    "matplotlib.patches",
    "mpl_toolkits.axes_grid1.anchored_artists",
)

_LEAN = [False]


def lean_import(on: bool = True) -> None:
    """Make the next first import of matplotlib (:func:`import_matplotlib`) lean: the
    command line calls it; see the module doc."""
    _LEAN[0] = on


def _no_kwdoc(artist: Any) -> str:
    return LEFT_OUT


def import_matplotlib() -> None:
    """Import the modules beadpath's figures use (once), leanly when :func:`lean_import`
    was called and matplotlib's artists were not imported yet."""
    import importlib

    if all(m in sys.modules for m in _MODULES):
        return
    if not _LEAN[0] or "matplotlib.artist" in sys.modules:
        for m in _MODULES:
            importlib.import_module(m)
        return
    import matplotlib.artist as artist

    kwdoc = artist.kwdoc
    artist.kwdoc = _no_kwdoc  # looked up at each subclass's creation
    try:
        for m in _MODULES:
            importlib.import_module(m)
    finally:
        artist.kwdoc = kwdoc


def figure(figsize: tuple[float, float], dpi: float | None = None) -> tuple[Any, Any]:
    """A figure of ``figsize`` (inches, ``dpi``) with one axes, made without
    :mod:`matplotlib.pyplot`: ``(figure, axes)``."""
    import_matplotlib()
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi)
    return fig, fig.add_subplot()
