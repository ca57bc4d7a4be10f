"""Real interruptions of real study runs in a subprocess: kill -9 and Ctrl-C (SIGINT)."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")

#: ~300 trials of a few ms each: a few seconds serially, long enough to interrupt.
CONFIG = {
    "name": "signals",
    "seeds": 30,
    "sweeps": [
        {
            "name": "grid",
            "x": "grid_size",
            "structures": ["open", "closed"],
            "counts": [32],
            "planners": ["astar"],
            "grid": {"grid_size": [3, 4, 5, 6, 8]},
        }
    ],
}
TOTAL = 2 * 5 * 30


def _start(cfg: Path, out: Path, *extra: str) -> subprocess.Popen:
    cmd = [sys.executable, "-m", "beadpath.study", "run", str(cfg), "--out", str(out), "--no-report", *extra]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _rows(out: Path) -> int:
    db = out / "study.sqlite"
    if not db.exists():
        return 0
    try:
        with sqlite3.connect(db, timeout=5) as c:
            return c.execute("SELECT COUNT(*) FROM trials").fetchone()[0]
    except sqlite3.OperationalError:  # table not created yet
        return 0


def _wait_rows(proc: subprocess.Popen, out: Path, at_least: int, timeout: float = 60) -> int:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        n = _rows(out)
        if n >= at_least:
            return n
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    raise AssertionError("the run made no progress")


def _check_db(out: Path) -> tuple[int, int]:
    with sqlite3.connect(out / "study.sqlite") as c:
        assert c.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        n, distinct = c.execute("SELECT COUNT(*), COUNT(DISTINCT trial_id) FROM trials").fetchone()
    return n, distinct


@pytest.fixture
def cfg_file(tmp_path: Path) -> Path:
    p = tmp_path / "study.yaml"
    p.write_text(yaml.safe_dump(CONFIG))
    return p


def test_kill_9_mid_run_loses_nothing_committed(cfg_file, tmp_path):
    out = tmp_path / "out"
    proc = _start(cfg_file, out, "--executor", "serial", "--no-progress")
    _wait_rows(proc, out, 30)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=10)
    assert proc.returncode == -signal.SIGKILL
    n, distinct = _check_db(out)
    assert 30 <= n < TOTAL and n == distinct
    res = subprocess.run(
        [sys.executable, "-m", "beadpath.study", "run", str(cfg_file), "--out", str(out), "--no-report",
         "--executor", "serial", "--no-progress"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert f"{TOTAL} trials: {n} already done, {TOTAL - n} run" in res.stdout
    assert _check_db(out) == (TOTAL, TOTAL)


def test_sigint_stops_after_in_flight_and_says_how_to_resume(cfg_file, tmp_path):
    out = tmp_path / "out"
    proc = _start(cfg_file, out, "--workers", "2")
    _wait_rows(proc, out, 20)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "interrupted" in stdout and "resume with" in stdout and str(out) in stdout
    n, distinct = _check_db(out)
    assert 20 <= n < TOTAL and n == distinct
    assert "trials/s" in stderr  # the progress bar ran
    proc = _start(cfg_file, out, "--workers", "2", "--no-progress")
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 0, stderr
    assert f"{n} already done" in stdout
    assert _check_db(out) == (TOTAL, TOTAL)
