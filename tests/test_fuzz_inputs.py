"""The mutation fuzzer (``benchmarks/fuzz_inputs.py``) keeps guarding: a small seeded run
finds nothing, and its verdicts flag what they must (a traceback, a crash, a hang, an exit
code, a message that names nothing or passes on a Python exception).

The long run is ``python -m benchmarks.fuzz_inputs --mutants 2000 --out fuzz-out``
(docs/contributing.md).
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

pytest.importorskip("ezdxf")
pytest.importorskip("ifcopenshell")
pytest.importorskip("laspy")
pytest.importorskip("PIL")
pytest.importorskip("shapely")

from benchmarks import fuzz_inputs as fz  # noqa: E402

CLI = fz.Target("plan", ("plan", "{file}"), ok=(0, 1))
API = fz.Target("load", api="scene_plan")


@pytest.mark.parametrize(
    ("target", "answer", "kind"),
    [
        (CLI, {"code": 2, "stderr": "error: s.yaml: invalid bead_width = -1: must be > 0"}, None),
        (CLI, {"code": 1, "stderr": ""}, None),
        (
            CLI,
            {"code": 2, "stderr": 'Traceback (most recent call last):\n  File "x.py", line 3\nKeyError: 1'},
            "traceback",
        ),
        (CLI, {"code": 3, "stderr": "error: s.yaml: invalid x = 1: no"}, "exit"),
        (CLI, {"code": "timeout", "stderr": ""}, "timeout"),
        (CLI, {"code": "signal 6", "stderr": ""}, "crash"),
        (CLI, {"code": 2, "stderr": "something went wrong"}, "no field"),
        (CLI, {"code": 2, "stderr": "error: s.yaml: invalid toolpath: KeyError: 'goal'"}, "leak"),
        (CLI, {"code": 2, "stderr": "error: s.yaml: invalid name = " + "x" * 5000}, "long message"),
        (CLI, {"code": -2, "stderr": "MemoryError"}, "memory"),
        (API, {"code": -1, "stderr": 'File "a.py", line 1\nAttributeError: no'}, "api"),
        (API, {"code": 2, "stderr": "bad", "named": False}, "no field"),
        (API, {"code": 2, "stderr": "invalid seed = -1: must be >= 0", "named": True}, None),
    ],
)
def test_verdicts(target, answer, kind):
    got = fz.judge(target, answer)
    assert (got[0] if got else None) == kind, got


def test_mutants_are_seeded(tmp_path):
    import random

    src = tmp_path / "scene.yaml"
    src.write_text("workspace: {width: 800, height: 800}\nbead_width: 20\n", encoding="utf-8")
    one = [fz.mutant(src, random.Random(7)) for _ in range(20)]
    two = [fz.mutant(src, random.Random(7)) for _ in range(20)]
    assert one == two
    assert any(m != src.read_bytes() for m in one)


def test_a_small_seeded_run_finds_nothing(tmp_path):
    run = fz.run(
        mutants=12, seed=0, out=tmp_path / "fuzz", timeout=60.0, log=lambda _: None, check_confirm=False
    )
    assert not run.rejected, run.rejected  # every valid seed file is accepted as it is
    report = [f"{f.kind} [{f.fmt} / {f.target}]: {f.where} ({f.stderr[-300:]!r})" for f in run.findings]
    assert not report, "\n".join(report)
    assert set(run.ran) == set(fz.targets())
    assert sum(run.ran.values()) >= 300
