"""``python -m beadpath.study``: the ``beadpath study`` commands without the main CLI."""

from beadpath.study.cli import study_app

if __name__ == "__main__":
    study_app(prog_name="beadpath study")
