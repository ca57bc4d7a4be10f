"""The SQLite store: one file per study (``DIR/study.sqlite``), one row per trial.

WAL journal, ``synchronous=NORMAL``: each committed transaction survives a ``kill -9`` of
the writer (SQLite's WAL guarantees; only a power cut can lose the last commits), and the
file is never left corrupt. A single writer (the runner, in the parent process) commits
each finished batch of trials in one transaction. ``INSERT OR IGNORE`` on the trial id
primary key makes reruns and resumes idempotent.

Besides ``trials`` and ``meta``, the ``paths`` table holds the ``toolpath.json`` of the
example trials the report draws (:mod:`beadpath.study.examples`), keyed by trial id and
smoothing mode. Stores written before it existed get the table, empty, when opened, and
the print and online columns (NULL); :data:`SCHEMA` in ``meta`` says which layout wrote the file.
"""

from __future__ import annotations

import contextlib
import json
import sqlite3
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from beadpath.study.online import ONLINE_COLUMNS
from beadpath.study.worker import METRICS, PRINT_COLUMNS

__all__ = ["COLUMNS", "DB_NAME", "SCHEMA", "Store"]

#: The database file name inside a study directory.
DB_NAME = "study.sqlite"

#: The layout version the runner records in ``meta`` (2: the ``paths`` table). The print
#: and online columns (:data:`~beadpath.study.worker.PRINT_COLUMNS`,
#: :data:`~beadpath.study.online.ONLINE_COLUMNS`) are added to any store that lacks
#: them when it is opened, whatever its version.
SCHEMA = 2

#: Most ids per ``IN (...)`` query.
_CHUNK = 500

#: Every column of the ``trials`` table: (name, SQLite type).
COLUMNS: tuple[tuple[str, str], ...] = (
    ("trial_id", "TEXT PRIMARY KEY"),
    ("study", "TEXT NOT NULL"),
    ("scene", "TEXT NOT NULL"),
    ("scene_hash", "TEXT NOT NULL"),
    ("structure", "TEXT NOT NULL"),
    ("arrangement", "TEXT NOT NULL"),
    ("count", "INTEGER NOT NULL"),
    ("scene_seed", "INTEGER"),
    ("planner", "TEXT NOT NULL"),
    ("params", "TEXT NOT NULL"),
    ("seed", "INTEGER"),
    ("status", "TEXT NOT NULL"),
    ("reason", "TEXT NOT NULL"),
    ("legs", "INTEGER NOT NULL"),
    ("legs_exact", "INTEGER NOT NULL"),
    ("feasible", "INTEGER"),
    ("feasible_reason", "TEXT NOT NULL"),
    ("oracle", "TEXT NOT NULL"),
    ("oracle_length", "REAL"),
    *((m, "REAL") for m in METRICS),
    ("runtime_s", "REAL"),
    ("setup_s", "REAL"),
    ("wall_s", "REAL"),
    ("stats", "TEXT NOT NULL"),
    ("version", "TEXT NOT NULL"),
    ("host", "TEXT NOT NULL"),
    ("started_at", "TEXT NOT NULL"),
    ("finished_at", "TEXT NOT NULL"),
    *PRINT_COLUMNS,
    *ONLINE_COLUMNS,
)

_NAMES = [c for c, _ in COLUMNS]
_INSERT = "INSERT OR IGNORE INTO trials ({}) VALUES ({})".format(
    ", ".join(f'"{c}"' for c in _NAMES), ", ".join("?" * len(_NAMES))
)


class Store:
    """An open study database. Use as a context manager or call :meth:`close`."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.conn = sqlite3.connect(str(self.path), timeout=30, isolation_level=None)
        self.conn.execute("PRAGMA journal_mode=WAL")
        self.conn.execute("PRAGMA synchronous=NORMAL")
        cols = ", ".join(f'"{c}" {t}' for c, t in COLUMNS)
        self.conn.execute(f"CREATE TABLE IF NOT EXISTS trials ({cols})")
        self.conn.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        self.conn.execute("CREATE INDEX IF NOT EXISTS trials_scene ON trials (scene_hash)")
        # a store written before the print columns: add them (NULL in the old rows)
        have = {r[1] for r in self.conn.execute("PRAGMA table_info(trials)")}
        for name, kind in COLUMNS:
            if name not in have:
                with contextlib.suppress(sqlite3.OperationalError):  # read-only: read without them
                    self.conn.execute(f'ALTER TABLE trials ADD COLUMN "{name}" {kind}')
        # an old store on a read-only file: read it without paths
        with contextlib.suppress(sqlite3.OperationalError):
            self.conn.execute(
                "CREATE TABLE IF NOT EXISTS paths (trial_id TEXT NOT NULL, smooth TEXT NOT NULL, "
                "toolpath TEXT NOT NULL, PRIMARY KEY (trial_id, smooth))"
            )

    @classmethod
    def in_dir(cls, out_dir: str | Path) -> Store:
        """The store of a study directory."""
        return cls(Path(out_dir) / DB_NAME)

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the connection (the WAL is checkpointed by SQLite)."""
        self.conn.close()

    # ------------------------------------------------------------------ writing

    def add(self, rows: Sequence[dict[str, Any]], study: str) -> int:
        """Insert ``rows`` in one committed transaction; return how many were new."""
        if not rows:
            return 0
        q = _INSERT
        values = [tuple(study if c == "study" else r.get(c) for c in _NAMES) for r in rows]
        before = self.conn.total_changes
        self.conn.execute("BEGIN IMMEDIATE")
        try:
            self.conn.executemany(q, values)
            self.conn.execute("COMMIT")
        except BaseException:
            self.conn.execute("ROLLBACK")
            raise
        return self.conn.total_changes - before

    def add_paths(self, items: Sequence[tuple[str, str, str]]) -> int:
        """Insert ``(trial id, smooth mode, toolpath.json text)`` items in one committed
        transaction (existing keys are kept); return how many were new."""
        if not items:
            return 0
        before = self.conn.total_changes
        self.conn.execute("BEGIN IMMEDIATE")
        try:
            self.conn.executemany("INSERT OR IGNORE INTO paths VALUES (?, ?, ?)", items)
            self.conn.execute("COMMIT")
        except BaseException:
            self.conn.execute("ROLLBACK")
            raise
        return self.conn.total_changes - before

    def set_meta(self, key: str, value: Any) -> None:
        """Store a JSON value under ``key``."""
        self.conn.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, json.dumps(value)))

    # ------------------------------------------------------------------ reading

    def get_meta(self, key: str, default: Any = None) -> Any:
        """The JSON value under ``key``, or ``default``."""
        row = self.conn.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return default if row is None else json.loads(row[0])

    def done_ids(self) -> set[str]:
        """Ids of the finished trials."""
        return {r[0] for r in self.conn.execute("SELECT trial_id FROM trials")}

    def count(self) -> int:
        """Number of rows."""
        return int(self.conn.execute("SELECT COUNT(*) FROM trials").fetchone()[0])

    def rows(self, ids: Iterable[str] | None = None) -> list[dict[str, Any]]:
        """Rows as dicts, ordered by trial id (all, or those of ``ids``)."""
        if ids is None:
            return self._select("SELECT * FROM trials ORDER BY trial_id", ())
        want = sorted(set(ids))
        out: list[dict[str, Any]] = []
        for i in range(0, len(want), _CHUNK):
            part = want[i : i + _CHUNK]
            q = f"SELECT * FROM trials WHERE trial_id IN ({', '.join('?' * len(part))}) ORDER BY trial_id"
            out += self._select(q, part)
        return out

    def statuses(self) -> dict[str, dict[str, Any]]:
        """Every row's ``trial_id`` and ``status`` only, by trial id (what a derived
        sweep's counts are chosen from), without reading the other columns."""
        q = "SELECT trial_id, status FROM trials"
        return {t: {"trial_id": t, "status": st} for t, st in self.conn.execute(q)}

    def _select(self, query: str, args: Sequence[Any]) -> list[dict[str, Any]]:
        cur = self.conn.execute(query, args)
        names = [d[0] for d in cur.description]
        return [dict(zip(names, r, strict=True)) for r in cur]

    def _has_paths(self) -> bool:
        q = "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'paths'"
        return self.conn.execute(q).fetchone() is not None

    def path_count(self) -> int:
        """Number of stored toolpaths."""
        if not self._has_paths():
            return 0
        return int(self.conn.execute("SELECT COUNT(*) FROM paths").fetchone()[0])

    def path_keys(self) -> set[tuple[str, str]]:
        """The ``(trial id, smooth mode)`` keys of the stored toolpaths."""
        if not self._has_paths():
            return set()
        return {(r[0], r[1]) for r in self.conn.execute("SELECT trial_id, smooth FROM paths")}

    def paths(self) -> dict[tuple[str, str], dict[str, Any]]:
        """Every stored toolpath (the ``toolpath.json`` dict) by ``(trial id, smooth mode)``."""
        if not self._has_paths():
            return {}
        return {(r[0], r[1]): json.loads(r[2]) for r in self.conn.execute("SELECT * FROM paths")}

    def integrity(self) -> str:
        """``PRAGMA integrity_check`` (``ok`` when sound)."""
        return str(self.conn.execute("PRAGMA integrity_check").fetchone()[0])
