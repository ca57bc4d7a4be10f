"""beadpath side by side with the tools a user would pick instead, in one run.

``python -m benchmarks.peers --out DIR [--smoke]``: see :mod:`benchmarks.peers.tasks` for
the scenes, one ``*_adapter`` module per peer for how each tool is fed and timed,
:mod:`benchmarks.peers.runner` for medians, memory and the cross-check, and
:mod:`benchmarks.peers.report` for the JSON, markdown and plots. Peers that do not import
are listed as missing and left out.
"""
