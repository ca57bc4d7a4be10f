"""``beadpath export``'s work, typer-free: :func:`run_export`, and :func:`direct`, which
runs it from plain arguments without typer.

typer (with the pydantic type adapters it builds for every option) and rich are a fifth
of the command's start-up. :func:`direct` reads the arguments the common way
(``TOOLPATH [-f FORMAT] [-s SETTINGS] [-o OUTPUT] [--force]``, each option once, as
``--opt V``, ``--opt=V`` or ``-oV``) and answers exactly as the typer command
(:func:`beadpath.cli.export.export_cmd`) does: the same lines (:func:`~beadpath.cli.consoles.say`),
the same errors and exit codes. Anything else (``--help``, ``--list-settings``, an
unknown or repeated option, a value that starts with ``-``, no TOOLPATH or two) is left
to typer, which then parses and answers it.
"""

from __future__ import annotations

import errno
import os
import sys
from collections.abc import Callable
from pathlib import Path

__all__ = ["direct", "parse_direct", "run_export"]

#: The options :func:`direct` reads: every spelling -> the parameter.
OPTIONS: dict[str, str] = {
    "--format": "fmt",
    "-f": "fmt",
    "--settings": "settings",
    "-s": "settings",
    "--output": "output",
    "-o": "output",
}


def run_export(
    toolpath: Path,
    fmt: str,
    settings: str | None,
    output: Path | None,
    force: bool,
    say: Callable[[str], None],
) -> None:
    """Export ``toolpath`` (the command's arguments) and print what was done with ``say``;
    :class:`~beadpath.errors.BeadpathError` on bad input, before anything is written."""
    from beadpath.export import load_settings, load_toolpath, write_program
    from beadpath.export.registry import exporter
    from beadpath.export.settings import default_profile

    entry = exporter(fmt, field="--format")
    result = load_toolpath(toolpath)
    chosen = settings
    if settings is None:
        chosen = default_profile(result.scene.bead_width)
        say(
            f"settings: {chosen} (the default for a {result.scene.bead_width:g} mm bead; "
            "--settings to choose, --list-settings to see them)"
        )
    s = load_settings(chosen)
    inputs = (toolpath, *([settings] if settings and Path(settings).exists() else []))
    target = output or toolpath.with_name("print" + entry.suffix)
    timing: list = []
    paths = write_program(result, entry.name, s, target, inputs=inputs, force=force, timing=timing)
    if paths and paths[0] != target:
        say(f"note: {entry.name} programs are {entry.suffix} files: wrote {paths[0].name}, not {target.name}")
    for p in paths:
        say(f"wrote {p}")
    for t in timing:
        say(t.summary())
        for note in t.notes:
            say(note)


def parse_direct(args: list[str]) -> dict | None:
    """``export``'s arguments (after the command's name) as :func:`run_export`'s keywords,
    or ``None`` when they are not in the plain form :func:`direct` reads (typer's then)."""
    got: dict = {"force": False}
    positional: list[str] = []
    k = 0
    while k < len(args):
        a = args[k]
        k += 1
        if not a.startswith("-"):
            positional.append(a)
            continue
        if a == "--force":
            if got["force"]:
                return None
            got["force"] = True
            continue
        name, value = a, None
        if a.startswith("--") and "=" in a:
            name, _, value = a.partition("=")
        elif not a.startswith("--") and len(a) > 2:
            name, value = a[:2], a[2:]
            if value.startswith("="):
                return None
        key = OPTIONS.get(name)
        if key is None or key in got:
            return None
        if value is None:
            if k == len(args):
                return None
            value = args[k]
            k += 1
        if not value or value.startswith("-"):
            return None
        got[key] = value
    if len(positional) != 1 or not positional[0]:
        return None
    return {
        "toolpath": Path(positional[0]),
        "fmt": got.get("fmt", "gcode"),
        "settings": got.get("settings"),
        "output": Path(got["output"]) if "output" in got else None,
        "force": got["force"],
    }


def direct(args: list[str]) -> bool:
    """Run ``beadpath export ARGS`` without typer when :func:`parse_direct` reads them
    (then exit: 0 done, 2 bad input with the message, as the typer command); ``False``
    when typer must."""
    if any(k.endswith("_COMPLETE") for k in os.environ):  # a shell completion request
        return False
    kwargs = parse_direct(args)
    if kwargs is None:
        return False
    from beadpath.cli.consoles import print_error, say
    from beadpath.errors import BeadpathError

    try:
        try:
            run_export(**kwargs, say=say)
        except BeadpathError as exc:
            print_error(str(exc))
            sys.exit(2)
        sys.stdout.flush()
    except KeyboardInterrupt:
        sys.exit(130)
    except OSError as exc:
        if exc.errno != errno.EPIPE:
            raise
        # the reader went away (`| head`): exit 1 quietly, as typer does, with nothing
        # left to flush into the closed pipe at exit
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(1)
    sys.exit(0)
