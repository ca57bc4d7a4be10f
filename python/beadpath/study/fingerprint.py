"""Whether a study's report is up to date: a fingerprint of everything it is built from.

The report is a function of the store (its ``meta``, which holds the config, its trial rows
and example toolpaths), ``study.yaml``, the report's options and the code that draws it.
Rows are only ever inserted (``INSERT OR IGNORE`` on the trial id), so the store's part is
its row counts, largest row ids, the trial ids and path keys in order, and the summed run
times (a trial deleted and run again changes them). The code's part is the package version
and the size and modification time of every module of the package. :func:`save` writes
the fingerprint beside the report (:data:`FINGERPRINT_NAME`, with the files the report
wrote); :func:`report_is_current` is true when it matches and those files are all there.
A rerun of a finished study then skips the report (``beadpath study run`` says so).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import sqlite3
from pathlib import Path

from beadpath.study.store import DB_NAME

__all__ = ["FINGERPRINT_NAME", "code_digest", "fingerprint", "report_is_current", "save"]

#: The fingerprint file in a study directory.
FINGERPRINT_NAME = "report.fingerprint.json"
#: Its layout version.
_VERSION = 1


def code_digest(h: hashlib._Hash) -> None:
    """Feed ``h`` the package version and the size and modification time of every module
    of the package (the compiled extension's included); read once per process."""
    h.update(_code_state().encode())


@functools.lru_cache(maxsize=1)
def _code_state() -> str:
    import beadpath
    from beadpath._core import __version__

    root = Path(beadpath.__file__).parent
    files = [*root.rglob("*.py"), *root.glob("_core*.so"), *root.glob("_core*.pyd")]
    parts = [__version__]
    for p in sorted(files):
        st = p.stat()
        parts.append(f"{p.relative_to(root)}:{st.st_size}:{st.st_mtime_ns}")
    return "\n".join(parts)


def fingerprint(directory: str | Path, figures_on: bool = True) -> str:
    """The hex digest of what the report of ``directory`` is built from (see the module)."""
    d = Path(directory)
    h = hashlib.sha256(f"v{_VERSION} figures={figures_on}\n".encode())
    cfg = d / "study.yaml"
    h.update(cfg.read_bytes() if cfg.exists() else b"-")
    # read-only, without creating anything: a missing store has its own fingerprint
    db = d / DB_NAME
    if not db.exists():
        h.update(b"no store")
    else:
        conn = sqlite3.connect(f"{db.resolve().as_uri()}?mode=ro", uri=True)
        try:
            for key, value in conn.execute("SELECT key, value FROM meta ORDER BY key"):
                h.update(f"{key}={value}\n".encode())
            q = "SELECT COUNT(*), MAX(rowid), TOTAL(wall_s), TOTAL(runtime_s), TOTAL(setup_s) FROM trials"
            h.update(repr(conn.execute(q).fetchone()).encode())
            ids = conn.execute("SELECT trial_id FROM trials ORDER BY trial_id").fetchall()
            h.update("\n".join(t for (t,) in ids).encode())
            with contextlib.suppress(sqlite3.OperationalError):  # a store without paths
                h.update(repr(conn.execute("SELECT COUNT(*), MAX(rowid) FROM paths").fetchone()).encode())
                keys = conn.execute("SELECT trial_id, smooth FROM paths ORDER BY 1, 2").fetchall()
                h.update("\n".join(f"{t}/{m}" for t, m in keys).encode())
        finally:
            conn.close()
    code_digest(h)
    return h.hexdigest()


def _written(directory: Path, fig_dir: Path) -> list[str]:
    """The report's files, relative to ``directory``."""
    names = ["report.md", "report.html"]
    if fig_dir.is_dir():
        names += sorted(str(p.relative_to(directory)) for p in fig_dir.rglob("*") if p.is_file())
    return names


def save(directory: str | Path, figures_on: bool = True) -> Path:
    """Write the fingerprint of ``directory``'s report (just written) beside it."""
    d = Path(directory)
    data = {
        "version": _VERSION,
        "fingerprint": fingerprint(d, figures_on),
        "files": _written(d, d / "figures"),
    }
    out = d / FINGERPRINT_NAME
    out.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    return out


def report_is_current(directory: str | Path, figures_on: bool = True) -> bool:
    """True when ``directory`` holds a report built from its present store, config and
    code (the saved fingerprint matches) and every file that report wrote is still there."""
    d = Path(directory)
    try:
        saved = json.loads((d / FINGERPRINT_NAME).read_text(encoding="utf-8"))
        files = [str(f) for f in saved["files"]]
        if saved.get("version") != _VERSION or not isinstance(saved.get("fingerprint"), str):
            return False
    except (OSError, ValueError, KeyError, TypeError):
        return False
    if not all((d / f).is_file() for f in files) or "report.md" not in files:
        return False
    try:
        return bool(saved["fingerprint"] == fingerprint(d, figures_on))
    except (OSError, sqlite3.Error):
        return False
