"""Benchmark scripts for beadpath (figures in JSON; never timed assertions).

- :mod:`benchmarks.peers`: beadpath side by side with the tools a user would pick instead
  (``python -m benchmarks.peers --out DIR``).
- :mod:`benchmarks.headline`: per-leg and per-structure time of every registered planner on
  the paper's four headline cases.
- :mod:`benchmarks.baseline_pythonrobotics`: a pure-Python re-implementation of the paper
  library's planners' behaviour, timed against beadpath in the same run.
"""
