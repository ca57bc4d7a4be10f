"""The build-alternating timer of ``benchmarks/alternate.py``: parsing and the loop."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.alternate import main, times_of  # noqa: E402


def test_times_are_read_from_grid_rate_lines():
    out = "9684 expansions in 0.902 ms: 10.74 M/s, cost 3333.4\n12 expansions in 3 ms: x\nno time here\n"
    assert times_of(out) == [0.902, 3.0]


def test_rounds_skip_and_medians(capsys):
    printer = f"{sys.executable} -c \"print('a in 5.0 ms'); print('b in 1.0 ms'); print('c in 3.0 ms')\""
    assert main(["--rounds", "2", "--skip", "1", f"x={printer}"]) == 0
    line = capsys.readouterr().out.strip()
    # per process the first time (5.0) is dropped: 1.0, 3.0 twice -> median 2.0, min 1.0, n 4
    assert "median      2.000 ms" in line and "min      1.000 ms" in line and line.endswith("n=4")


def test_a_failing_command_is_reported():
    assert main(["--rounds", "1", f'bad={sys.executable} -c "raise SystemExit(3)"']) == 1
