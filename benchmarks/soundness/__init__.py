"""Seeded random-scene soundness run (issue 14, part 10).

``python -m benchmarks.soundness --scenes N --seed S --out DIR [--planners a,b] [--kinds]
[--timeout SEC] [--time-limit SEC] [-j JOBS] [--strict-points]`` generates ``N`` seeded
scenes of several families, a share of them degenerate on purpose
(:mod:`benchmarks.soundness.scenes`), plans each with every registered planner in worker
processes with a hard timeout (:mod:`benchmarks.soundness.run`), checks every exact leg
with the verifier's independent geometry (:mod:`benchmarks.soundness.check`), compares the
planners with the exact planner and with each other, and writes ``DIR/soundness.json``,
``DIR/soundness.md`` and ``DIR/cases/*.yaml`` (replay one with ``beadpath plan FILE``).
The exit code is 0 when violations, crashes, hangs and contradictions are all zero.
"""

from benchmarks.soundness.run import main, run

__all__ = ["main", "run"]
