"""``python -m beadpath.cli``: the ``beadpath`` command."""

from beadpath.cli import main

if __name__ == "__main__":
    main()
