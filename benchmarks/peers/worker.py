"""Peers that run as a separate program (Polyanya's Rust program, extremitypathfinder's
worker process): a JSON task on stdin, a JSON answer on stdout, a hard time cap.

A run that is still going at the cap is killed and raises :class:`OverCapError`, which the
runner records as "over cap" (and it then skips the tool on the larger tasks of the group)
instead of letting one slow tool block the benchmark.
"""

from __future__ import annotations

import json
import subprocess
from typing import Any


class OverCapError(Exception):
    """A run did not finish within its time cap (seconds in ``cap_s``)."""

    def __init__(self, cap_s: float) -> None:
        super().__init__(f"over the {cap_s:g} s cap")
        self.cap_s = cap_s


def run_json(cmd: list[str], payload: dict[str, Any], cap_s: float, cwd: str | None = None) -> dict[str, Any]:
    """Run ``cmd`` (in ``cwd``) with ``payload`` as JSON on stdin and return its JSON
    stdout; raise :class:`OverCapError` past ``cap_s`` seconds, ``RuntimeError`` (with its
    stderr's tail) when it exits non-zero."""
    try:
        res = subprocess.run(
            cmd,
            input=json.dumps(payload),
            capture_output=True,
            text=True,
            timeout=cap_s,
            check=False,
            cwd=cwd,
        )
    except subprocess.TimeoutExpired as exc:
        raise OverCapError(cap_s) from exc
    if res.returncode != 0:
        raise RuntimeError(f"{cmd[0]} exited {res.returncode}: {res.stderr.strip()[-300:]}")
    return json.loads(res.stdout)
