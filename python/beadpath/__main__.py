"""``python -m beadpath``: the ``beadpath`` command (same as ``python -m beadpath.cli``)."""

from beadpath.cli import main

if __name__ == "__main__":
    main()
