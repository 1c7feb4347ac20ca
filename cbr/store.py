"""The representation cache beside a library: one SQLite file, safe to delete.

Representations are keyed by (case, encoder, parameter hash, image-content hash), so a changed
parameter or image never serves a stale entry, and each is checked against the encoder's
declared layout when read: a blob of another layout (an older version, a damaged entry) is a
miss and is recomputed. WAL journaling plus one transaction per write keep the file openable
after a crash at any point. What cannot be recomputed (feedback) lives elsewhere
(cbr/feedback.py).
"""

from __future__ import annotations

import io
import sqlite3
import threading
import time
from pathlib import Path
from typing import Iterable, Mapping

import numpy as np

from cbr.errors import StoreError
from cbr.protocols import Encoder, Representation, check_layout
from cbr.registry import params_hash

STORE_NAME = ".vcbr-cache.sqlite"
SCHEMA_VERSION = "1"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS representations (
    case_id TEXT NOT NULL, strategy TEXT NOT NULL, params_hash TEXT NOT NULL,
    content_hash TEXT NOT NULL, blob BLOB NOT NULL, created REAL NOT NULL,
    PRIMARY KEY (case_id, strategy, params_hash, content_hash));
"""


def dumps_representation(rep: Mapping[str, np.ndarray]) -> bytes:
    """Serialise a representation as an .npz archive (numeric arrays only, never pickle)."""
    buf = io.BytesIO()
    arrays = {}
    for key, arr in rep.items():
        a = np.asarray(arr)
        if a.dtype == object:
            raise StoreError(f"representation field {key!r} is an object array; use numeric arrays")
        arrays[key] = a
    np.savez(buf, **arrays)
    return buf.getvalue()


def loads_representation(blob: bytes) -> Representation:
    """Inverse of ``dumps_representation``; refuses pickled content."""
    try:
        with np.load(io.BytesIO(blob), allow_pickle=False) as npz:
            return {k: npz[k] for k in npz.files}
    except (ValueError, OSError, EOFError) as exc:
        raise StoreError(f"corrupt cached representation: {exc}") from None


class Store:
    """One SQLite file (or ``:memory:``) caching representations."""

    def __init__(self, path: str | Path | None = None):
        self.path = str(path) if path is not None else ":memory:"
        self.lock = threading.RLock()  # a server's threads share the one connection, in turn
        try:
            self.db = sqlite3.connect(self.path, timeout=30.0, check_same_thread=False)
            if self.path != ":memory:":
                self.db.execute("PRAGMA journal_mode=WAL")
            self.db.execute("PRAGMA synchronous=NORMAL")
            with self.db:
                self.db.executescript(_SCHEMA)
                self.db.execute("INSERT OR IGNORE INTO meta VALUES ('schema', ?)", (SCHEMA_VERSION,))
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"cannot open the representation cache {self.path}: {exc}") from None

    def close(self) -> None:
        self.db.close()

    def get_many(self, encoder: Encoder,
                 keys: Iterable[tuple[str, str]]) -> dict[tuple[str, str], Representation]:
        with self.lock:
            return self._get_many(encoder, keys)

    def put_many(self, encoder: Encoder, items: Iterable[tuple[str, str, Representation]]) -> None:
        with self.lock:
            self._put_many(encoder, items)

    def count(self, strategy: str | None = None) -> int:
        with self.lock:
            return self._count(strategy)

    def _get_many(self, encoder: Encoder,
                  keys: Iterable[tuple[str, str]]) -> dict[tuple[str, str], Representation]:
        """Cached representations for (case_id, content_hash) keys; missing keys are absent, and
        so is an entry that does not decode or has another layout than the encoder declares."""
        wanted = set(keys)
        name, ph = encoder.name, params_hash(encoder)
        out: dict[tuple[str, str], Representation] = {}
        if len(wanted) <= 64:  # a few keys (a target): primary-key look-ups, no scan
            rows = [r for cid, content in wanted for r in self.db.execute(
                "SELECT case_id, content_hash, blob FROM representations WHERE case_id = ? AND "
                "strategy = ? AND params_hash = ? AND content_hash = ?",
                (cid, name, ph, content))]
        else:
            rows = self.db.execute(
                "SELECT case_id, content_hash, blob FROM representations "
                "WHERE strategy = ? AND params_hash = ?", (name, ph))
        layout = encoder.layout()
        for case_id, content, blob in rows:
            if (case_id, content) in wanted:
                try:
                    rep = loads_representation(blob)
                except StoreError:
                    continue  # a corrupt entry is recomputed
                if check_layout(rep, layout) is None:
                    out[(case_id, content)] = rep
        return out

    def _put_many(self, encoder: Encoder, items: Iterable[tuple[str, str, Representation]]) -> None:
        ph = params_hash(encoder)
        rows = [(cid, encoder.name, ph, content, dumps_representation(rep), time.time())
                for cid, content, rep in items]
        with self.db:
            self.db.executemany("INSERT OR REPLACE INTO representations VALUES (?,?,?,?,?,?)", rows)

    def _count(self, strategy: str | None = None) -> int:
        if strategy is None:
            return self.db.execute("SELECT COUNT(*) FROM representations").fetchone()[0]
        return self.db.execute("SELECT COUNT(*) FROM representations WHERE strategy = ?",
                               (strategy,)).fetchone()[0]
