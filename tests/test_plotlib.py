"""matplotlib imported for figures (``beadpath.plotlib``): the command line's lean import
leaves out only the ``set()`` docstrings' property lists; a library process keeps them,
and a plan's figure is the same image either way (checked pixel by pixel with Pillow).
``beadpath plan`` draws its figures without matplotlib (tests/test_plan_figure.py); the
command line's matplotlib figures are ``scene plot``'s and a print's."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from PIL import Image, ImageChops

ROOT = Path(__file__).resolve().parent.parent

DRAW = """
import sys
from beadpath import plotlib
if sys.argv[1] == "lean":
    plotlib.lean_import()
import beadpath as bp
from beadpath.plot import plot_result
scene = bp.Scene.load(sys.argv[2])
plot_result(bp.plan(scene, "tangent"), sys.argv[3])
import matplotlib.artist
from matplotlib.lines import Line2D
print(Line2D.set.__doc__.rstrip().splitlines()[-1])
print(matplotlib.artist.kwdoc is not plotlib._no_kwdoc)
"""


def _draw(mode: str, png: Path) -> list[str]:
    scene = ROOT / "examples/site-columns-and-walls.yaml"
    proc = subprocess.run(
        [sys.executable, "-c", DRAW, mode, str(scene), str(png)], capture_output=True, text=True, check=True
    )
    return proc.stdout.splitlines()


def test_the_lean_import_leaves_out_docstrings_only(tmp_path):
    from beadpath.plotlib import LEFT_OUT

    lean = _draw("lean", tmp_path / "lean.png")
    full = _draw("full", tmp_path / "full.png")
    assert lean == [LEFT_OUT, "True"]  # matplotlib's kwdoc is restored after the import
    assert full[0] != LEFT_OUT and full[1] == "True"
    with Image.open(tmp_path / "lean.png") as a, Image.open(tmp_path / "full.png") as b:
        assert a.size == b.size
        assert ImageChops.difference(a.convert("RGBA"), b.convert("RGBA")).getbbox() is None


def test_the_command_line_imports_matplotlib_leanly(tmp_path):
    code = (
        "import sys\n"
        f"sys.argv = ['beadpath', 'scene', 'plot', {str(ROOT / 'examples/site-columns-and-walls.yaml')!r}, "
        f"'-o', {str(tmp_path / 'out.png')!r}, '-o', {str(tmp_path / 'out.svg')!r}]\n"
        "from beadpath.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "from matplotlib.lines import Line2D\n"
        "print(Line2D.set.__doc__.rstrip().splitlines()[-1])\n"
        "print('matplotlib.pyplot' in sys.modules)\n"
    )
    from beadpath.plotlib import LEFT_OUT

    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.splitlines()[-2:] == [LEFT_OUT, "False"]  # lean, and without pyplot
    assert (tmp_path / "out.png").is_file() and (tmp_path / "out.svg").is_file()
