"""The SQLite store beside a library: representation cache, revise() feedback, memory metadata.

Representations are keyed by (case, strategy, parameter hash, image-content hash), so a changed
parameter or image never serves a stale entry. WAL journaling plus one transaction per write
keep the file openable after a crash at any point.
"""

from __future__ import annotations

import json
import sqlite3
import time
from pathlib import Path
from typing import Any, Iterable

from cbr.case import VCBRError
from cbr.registry import Representation, dumps_representation, loads_representation

STORE_NAME = ".vcbr-cache.sqlite"
SCHEMA_VERSION = "1"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS representations (
    case_id TEXT NOT NULL, strategy TEXT NOT NULL, params_hash TEXT NOT NULL,
    content_hash TEXT NOT NULL, blob BLOB NOT NULL, created REAL NOT NULL,
    PRIMARY KEY (case_id, strategy, params_hash, content_hash));
CREATE TABLE IF NOT EXISTS feedback (
    id INTEGER PRIMARY KEY AUTOINCREMENT, created REAL NOT NULL, target_hash TEXT NOT NULL,
    retrieved TEXT, correct INTEGER NOT NULL, label TEXT, record TEXT NOT NULL);
"""


class Store:
    """One SQLite file (or ``:memory:``) holding what a CaseMemory learns and caches."""

    def __init__(self, path: str | Path | None = None):
        self.path = str(path) if path is not None else ":memory:"
        try:
            self.db = sqlite3.connect(self.path, timeout=30.0)
            if self.path != ":memory:":
                self.db.execute("PRAGMA journal_mode=WAL")
            self.db.execute("PRAGMA synchronous=NORMAL")
            with self.db:
                self.db.executescript(_SCHEMA)
                self.db.execute("INSERT OR IGNORE INTO meta VALUES ('schema', ?)", (SCHEMA_VERSION,))
        except sqlite3.DatabaseError as exc:
            raise VCBRError(f"cannot open the memory store {self.path}: {exc}") from None

    def close(self) -> None:
        self.db.close()

    # -- representations -------------------------------------------------------------------
    def get_many(self, strategy: str, params_hash: str,
                 keys: Iterable[tuple[str, str]]) -> dict[tuple[str, str], Representation]:
        """Cached representations for (case_id, content_hash) keys; missing keys are absent."""
        wanted = set(keys)
        out: dict[tuple[str, str], Representation] = {}
        if len(wanted) <= 64:  # a few keys (a target): primary-key look-ups, no scan
            rows = [r for cid, content in wanted for r in self.db.execute(
                "SELECT case_id, content_hash, blob FROM representations WHERE case_id = ? AND "
                "strategy = ? AND params_hash = ? AND content_hash = ?",
                (cid, strategy, params_hash, content))]
        else:
            rows = self.db.execute(
                "SELECT case_id, content_hash, blob FROM representations "
                "WHERE strategy = ? AND params_hash = ?", (strategy, params_hash))
        for case_id, content, blob in rows:
            if (case_id, content) in wanted:
                try:
                    out[(case_id, content)] = loads_representation(blob)
                except VCBRError:
                    continue  # a corrupt entry is recomputed
        return out

    def put_many(self, strategy: str, params_hash: str,
                 items: Iterable[tuple[str, str, Representation]]) -> None:
        rows = [(cid, strategy, params_hash, content, dumps_representation(rep), time.time())
                for cid, content, rep in items]
        with self.db:
            self.db.executemany("INSERT OR REPLACE INTO representations VALUES (?,?,?,?,?,?)", rows)

    def count(self, strategy: str | None = None) -> int:
        if strategy is None:
            return self.db.execute("SELECT COUNT(*) FROM representations").fetchone()[0]
        return self.db.execute("SELECT COUNT(*) FROM representations WHERE strategy = ?",
                               (strategy,)).fetchone()[0]

    # -- feedback ---------------------------------------------------------------------------
    def add_feedback(self, target_hash: str, retrieved: str | None, correct: bool,
                     label: str | None, record: dict[str, Any]) -> int:
        with self.db:
            cur = self.db.execute(
                "INSERT INTO feedback (created, target_hash, retrieved, correct, label, record) "
                "VALUES (?,?,?,?,?,?)",
                (time.time(), target_hash, retrieved, int(correct), label, json.dumps(record)))
        return int(cur.lastrowid)

    def feedback(self) -> list[dict[str, Any]]:
        rows = self.db.execute("SELECT id, created, target_hash, retrieved, correct, label, record "
                               "FROM feedback ORDER BY id")
        return [{"id": r[0], "created": r[1], "target_hash": r[2], "retrieved": r[3],
                 "correct": bool(r[4]), "label": r[5], **json.loads(r[6])} for r in rows]
