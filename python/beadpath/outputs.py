"""The one place that decides whether a command may write a file: outputs never replace inputs.

Every command that writes (``plan``, ``demo``, ``export``, ``scene paper|import|schema|plot``,
``study run|paper|report|export``) names its outputs and its inputs first:

- an output that *is* an input (the same path after resolving, or :func:`os.path.samefile`)
  is always refused, ``--force`` or not;
- an output **file** that exists is refused unless ``force`` (``--force``);
- an output **directory** (``--out DIR``) may exist: the command's own files in it (those
  of a previous run) are replaced, nothing else in it is touched; a file where the
  directory should be is refused;
- a failed write (permission, a directory in the way, a full disk) is an error naming the
  path, never a traceback.

Every refusal is an :class:`~beadpath.errors.InvalidInputError` (exit 2 in the CLI).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

from beadpath.errors import InvalidInputError

__all__ = ["check_dir", "check_files", "same_file", "writing"]


def same_file(a: Path, b: Path) -> bool:
    """True when ``a`` and ``b`` are the same file (resolved paths, or hard links / symlinks)."""
    try:
        if a.resolve() == b.resolve():
            return True
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False


def _refuse_inputs(path: Path, inputs: list[Path], option: str) -> None:
    for src in inputs:
        if same_file(path, src):
            raise InvalidInputError(
                f"invalid {option} = {str(path)!r}: it is an input of this command ({src}); "
                "choose another output"
            )


def _check_parent(path: Path, option: str) -> None:
    """Refuse ``path`` when its nearest existing parent is not a directory."""
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise InvalidInputError(f"invalid {option} = {str(path)!r}: {parent} is not a directory")
            return


def check_files(
    outputs: Iterable[str | Path],
    inputs: Iterable[str | Path | None] = (),
    force: bool = False,
    option: str = "--output",
) -> None:
    """Refuse to write the files ``outputs``: when one is an input, is a directory, or
    exists and ``force`` is false; also when its folder is a file."""
    srcs = [Path(p) for p in inputs if p is not None]
    for out in map(Path, outputs):
        _refuse_inputs(out, srcs, option)
        if out.is_dir():
            raise InvalidInputError(f"invalid {option} = {str(out)!r}: is a directory; give a file name")
        if out.exists() and not force:
            raise InvalidInputError(f"invalid {option} = {str(out)!r}: exists; use --force to replace it")
        _check_parent(out, option)


def check_dir(
    directory: str | Path,
    names: Iterable[str],
    inputs: Iterable[str | Path | None] = (),
    option: str = "--out",
) -> None:
    """Refuse to write the files ``names`` into ``directory`` when it is not a directory
    (or its nearest existing parent is a file) or when one of them is an input. Files of
    those names from a previous run are replaced; nothing else is touched."""
    d = Path(directory)
    srcs = [Path(p) for p in inputs if p is not None]
    if d.exists() and not d.is_dir():
        raise InvalidInputError(f"invalid {option} = {str(d)!r}: is a file, not a directory")
    _check_parent(d, option)
    _refuse_inputs(d, srcs, option)
    for name in names:
        p = d / name
        _refuse_inputs(p, srcs, option)
        if p.is_dir():
            raise InvalidInputError(f"invalid {option} = {str(d)!r}: {p} is a directory in the way")


@contextmanager
def writing(path: str | Path) -> Iterator[None]:
    """Turn an :class:`OSError` raised inside (permission, is a directory, disk full) into
    :class:`InvalidInputError` ``cannot write PATH: reason``."""
    try:
        yield
    except OSError as exc:
        where = exc.filename if exc.filename else path
        raise InvalidInputError(f"cannot write {where}: {exc.strerror or exc}") from None
