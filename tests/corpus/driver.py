"""The corpus's CLI runner: a subprocess that runs ``beadpath`` command lines, one per line.

``tests/test_corpus.py`` starts it once and writes each case's command line as a JSON
list on stdin; it answers one JSON object per command, ``{"code", "stderr", "stdout"}``:
the exit code and what the command wrote to stderr and stdout. An exception that escapes the command is
answered with code ``-1`` and its traceback in ``stderr``. A command that aborts the
process (a Rust abort, a crash) ends the runner; one that hangs is seen by the test's
timeout. One interpreter for every case keeps the corpus fast (no import per case) while
a crash or a hang still fails only the case that caused it (the test restarts the runner).
"""

from __future__ import annotations

import contextlib
import io
import json
import sys
import traceback


def run(argv: list[str], stdin: bytes = b"") -> dict[str, object]:
    """Run ``beadpath ARGV`` in this process, ``stdin`` its standard input: its exit code,
    stderr and stdout (also the fuzzer's runner, ``benchmarks/fuzz_inputs.py``)."""
    from beadpath.cli.main import main

    err, out = io.StringIO(), io.StringIO()
    code: object = 0
    sys.argv = ["beadpath", *argv]
    old_stdin, sys.stdin = sys.stdin, io.TextIOWrapper(io.BytesIO(stdin))
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            try:
                main()
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
            except BaseException:
                code = -1
                err.write(traceback.format_exc())
    finally:
        sys.stdin = old_stdin
    return {"code": code, "stderr": err.getvalue(), "stdout": out.getvalue()}


def serve() -> None:
    """Answer command lines from stdin until it closes."""
    for line in sys.stdin:
        answer = run(json.loads(line))
        sys.stdout.write(json.dumps(answer) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    serve()
