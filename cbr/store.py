"""The representation cache beside a library: one SQLite file, safe to delete.

Representations are keyed by (case, encoder, parameter hash, image-content hash), so a changed
parameter or image never serves a stale entry, and each is checked when read: a blob larger
than ``MAX_BLOB_BYTES``, whose arrays declare more than ``MAX_REPRESENTATION_BYTES`` (checked
in the archive's directory and each array's header before anything is inflated), that holds
NaN or Inf, or that has another layout than the encoder declares (an older version, a damaged
entry) is a miss and is recomputed. Beside each blob is a digest of its row's key and the blob
(``entry_digest``): a blob swapped between cases or altered in place no longer matches, and is
a miss too; ``vcbr cache verify`` counts both kinds.

The cache is disposable; nothing precious lives in it (feedback is cbr/feedback.py). A cache
that SQLite reports damaged (on open or on any read or write), or that another schema version
wrote, is set aside as ``.vcbr-cache.sqlite.damaged-<time>`` with one warning and rebuilt; the
command goes on. WAL journaling plus one transaction per write keep the file openable after a
crash at any point. A read-only cache (``read_only=True``, or a library folder that is not
writable) is opened ``immutable``: nothing is written beside it, new representations are kept
in memory.
"""

from __future__ import annotations

import hashlib
import io
import logging
import os
import sqlite3
import threading
import time
import urllib.parse
import zipfile
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

import numpy as np

from cbr.errors import StoreError
from cbr.protocols import Encoder, Representation, check_layout
from cbr.registry import params_hash

log = logging.getLogger(__name__)

STORE_NAME = ".vcbr-cache.sqlite"
SCHEMA_VERSION = "2"     # 2: a digest of (key, blob) beside each blob
SIDE_FILES = ("-wal", "-shm")
MAX_BLOB_BYTES = 256 << 20
MAX_REPRESENTATION_BYTES = 256 << 20
MAX_FIELDS = 4096

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS representations (
    case_id TEXT NOT NULL, strategy TEXT NOT NULL, params_hash TEXT NOT NULL,
    content_hash TEXT NOT NULL, blob BLOB NOT NULL, digest TEXT NOT NULL, created REAL NOT NULL,
    PRIMARY KEY (case_id, strategy, params_hash, content_hash));
"""


def entry_digest(case_id: str, strategy: str, params: str, content: str, blob: Any) -> str:
    """SHA-256 of a row's key and blob: a blob moved to another row (swapped between cases,
    copied from another version) or altered no longer matches its row, and is a miss."""
    h = hashlib.sha256("\0".join((case_id, strategy, params, content, "")).encode("utf-8", "surrogatepass"))
    if isinstance(blob, (bytes, bytearray, memoryview)):
        h.update(blob)
    else:
        h.update(repr(type(blob)).encode())   # not a blob at all: it never matches
    return h.hexdigest()[:32]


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
    """Inverse of ``dumps_representation``; refuses pickled content, NaN and Inf, and arrays
    that declare more than ``MAX_REPRESENTATION_BYTES`` (before reading them)."""
    if not isinstance(blob, bytes) or len(blob) > MAX_BLOB_BYTES:
        raise StoreError("corrupt cached representation: not bytes, or too large")
    out: Representation = {}
    try:
        with zipfile.ZipFile(io.BytesIO(blob)) as zf:
            infos = zf.infolist()
            if len(infos) > MAX_FIELDS or sum(i.file_size for i in infos) > MAX_REPRESENTATION_BYTES:
                raise StoreError("corrupt cached representation: it declares too much data")
            for info in infos:
                with zf.open(info) as fh:
                    version = np.lib.format.read_magic(fh)
                    shape, fortran, dtype = (np.lib.format.read_array_header_1_0(fh) if version == (1, 0)
                                             else np.lib.format.read_array_header_2_0(fh))
                    if dtype.hasobject or int(np.prod(shape, dtype=np.float64)) * dtype.itemsize > info.file_size:
                        raise StoreError(f"corrupt cached representation: field {info.filename!r} "
                                         "declares more data than it holds")
                with zf.open(info) as fh:
                    arr = np.lib.format.read_array(fh, allow_pickle=False)
                if arr.dtype.kind in "fc" and not np.isfinite(arr).all():
                    raise StoreError(f"corrupt cached representation: field {info.filename!r} holds NaN or Inf")
                name = info.filename[:-4] if info.filename.endswith(".npy") else info.filename
                out[name] = arr
    except StoreError:
        raise
    except (ValueError, OSError, EOFError, zipfile.BadZipFile, zipfile.LargeZipFile, KeyError,
            TypeError, NotImplementedError, RuntimeError, OverflowError, MemoryError) as exc:
        raise StoreError(f"corrupt cached representation: {str(exc)[:200]}") from None
    return out


def _decoded(work: Callable[[], Any]) -> Any:
    """``work()``, a UnicodeDecodeError turned into the damage it is: SQLite's message about a
    damaged file may quote bytes of it that are not UTF-8, and Python fails to decode the
    message itself."""
    try:
        return work()
    except UnicodeDecodeError as exc:
        raise sqlite3.DatabaseError(f"malformed file (an error that is not UTF-8 at byte {exc.start})") from None


def _damage(exc: sqlite3.Error) -> bool:
    """Whether an SQLite error says the file itself is bad (not busy, locked or read-only)."""
    if not isinstance(exc, sqlite3.OperationalError):
        return isinstance(exc, sqlite3.DatabaseError)
    text = str(exc).lower()
    return any(s in text for s in ("no such table", "no such column", "has no column", "columns but",
                                   "malformed", "not a database"))


class Store:
    """One SQLite file (or ``:memory:``) caching representations."""

    def __init__(self, path: str | Path | None = None, read_only: bool = False):
        self.path = str(path) if path is not None else ":memory:"
        self.read_only = read_only and self.path != ":memory:"
        self.lock = threading.RLock()  # a server's threads share the one connection, in turn
        self._overlay: dict[tuple[str, str, str, str], Representation] = {}
        self._warned = False
        self.db: sqlite3.Connection | None = self._connect()

    # -- connection, damage -----------------------------------------------------------------
    def _connect(self) -> sqlite3.Connection | None:
        if self.read_only:
            if not os.path.isfile(self.path):
                return None
            uri = f"file:{urllib.parse.quote(os.path.abspath(self.path))}?mode=ro&immutable=1"
            try:
                db = sqlite3.connect(uri, uri=True, check_same_thread=False)
                _decoded(lambda: self._check_schema(db))
                return db
            except sqlite3.Error as exc:
                self._warn(f"the representation cache {self.path} cannot be read ({exc}); "
                           "it is left as it is and representations are computed in memory")
                return None
        try:
            return self._open_writable()
        except sqlite3.Error as exc:
            if not _damage(exc):
                self._warn(f"the representation cache {self.path} cannot be opened ({exc}); "
                           "representations are computed without it")
                return None
            try:
                self._set_aside(exc)
                return self._open_writable()
            except sqlite3.Error as exc2:
                self._warn(f"the representation cache {self.path} cannot be rebuilt ({exc2}); "
                           "representations are computed without it")
                return None

    def _open_writable(self) -> sqlite3.Connection:
        db = sqlite3.connect(self.path, timeout=30.0, check_same_thread=False)
        try:
            _decoded(lambda: self._initialise(db))
        except BaseException:
            db.close()
            raise
        return db

    def _initialise(self, db: sqlite3.Connection) -> None:
        if self.path != ":memory:":
            db.execute("PRAGMA journal_mode=WAL")
        db.execute("PRAGMA synchronous=NORMAL")
        with db:
            db.executescript(_SCHEMA)
            db.execute("INSERT OR IGNORE INTO meta VALUES ('schema', ?)", (SCHEMA_VERSION,))
        self._check_schema(db)

    @staticmethod
    def _check_schema(db: sqlite3.Connection) -> None:
        row = db.execute("SELECT value FROM meta WHERE key = 'schema'").fetchone()
        if row is None or row[0] != SCHEMA_VERSION:
            raise sqlite3.DatabaseError(f"schema {row[0] if row else None!r}, not {SCHEMA_VERSION!r}: "
                                        "written by another version")

    def _warn(self, message: str) -> None:
        if not self._warned:
            log.warning(message)
            self._warned = True

    def _set_aside(self, exc: BaseException) -> None:
        """Rename the damaged file (and its WAL side files) out of the way, with one warning."""
        stamp = time.strftime("%Y%m%dT%H%M%S") + f".{time.time_ns() % 10**9:09d}"
        aside = f"{self.path}.damaged-{stamp}"
        for suffix in ("", *SIDE_FILES):
            try:
                os.replace(self.path + suffix, aside + suffix)
            except FileNotFoundError:
                pass   # no such side file, or another process set it aside first
            except OSError as err:
                self._warn(f"the representation cache {self.path} is damaged ({exc}) and cannot "
                           f"be set aside ({err.strerror or err}); going on without it")
                raise sqlite3.OperationalError("cannot set the damaged cache aside") from None
        log.warning(f"the representation cache {self.path} is damaged ({exc}); set aside as "
                    f"{os.path.basename(aside)} and rebuilt")

    def _guard(self, work: Callable[[sqlite3.Connection], Any], default: Any, writes: bool) -> Any:
        """``work(db)``; on damage the cache is set aside and rebuilt (a write is retried on the
        new file, a read is a miss); on other SQLite errors the cache is skipped."""
        if self.db is None:
            return default
        try:
            return _decoded(lambda: work(self.db))
        except sqlite3.Error as exc:
            if self.read_only or not _damage(exc):
                self._warn(f"the representation cache {self.path} is not usable now ({exc}); "
                           "going on without it")
                return default
            self.db.close()
            try:
                self._set_aside(exc)
            except sqlite3.OperationalError:
                self.db = None
                return default
            self.db = self._connect()
            if writes and self.db is not None:
                try:
                    return work(self.db)
                except sqlite3.Error as exc2:
                    self._warn(f"the representation cache {self.path} is not usable ({exc2})")
            return default

    def close(self) -> None:
        if self.db is not None:
            self.db.close()
            self.db = None

    # -- representations --------------------------------------------------------------------
    def get_many(self, encoder: Encoder,
                 keys: Iterable[tuple[str, str]]) -> dict[tuple[str, str], Representation]:
        with self.lock:
            return self._get_many(encoder, keys)

    def put_many(self, encoder: Encoder, items: Iterable[tuple[str, str, Representation]]) -> None:
        with self.lock:
            self._put_many(encoder, items)

    def _get_many(self, encoder: Encoder,
                  keys: Iterable[tuple[str, str]]) -> dict[tuple[str, str], Representation]:
        """Cached representations for (case_id, content_hash) keys; missing keys are absent, and
        so is an entry that does not decode or has another layout than the encoder declares."""
        wanted = set(keys)
        name, ph = encoder.name, params_hash(encoder)

        def read(db: sqlite3.Connection) -> list[tuple[str, str, bytes, str]]:
            if len(wanted) <= 64:  # a few keys (a target): primary-key look-ups, no scan
                return [r for cid, content in wanted for r in db.execute(
                    "SELECT case_id, content_hash, blob, digest FROM representations WHERE "
                    "case_id = ? AND strategy = ? AND params_hash = ? AND content_hash = ?",
                    (cid, name, ph, content))]
            return db.execute("SELECT case_id, content_hash, blob, digest FROM representations "
                              "WHERE strategy = ? AND params_hash = ?", (name, ph)).fetchall()

        layout = encoder.layout()
        out: dict[tuple[str, str], Representation] = {}
        moved = 0
        for case_id, content, blob, digest in self._guard(read, [], writes=False):
            if (case_id, content) in wanted:
                if entry_digest(case_id, name, ph, content, blob) != digest:
                    moved += 1      # swapped between rows or altered: recomputed
                    continue
                try:
                    rep = loads_representation(blob)
                except StoreError:
                    continue  # a corrupt entry is recomputed
                if check_layout(rep, layout) is None:
                    out[(case_id, content)] = rep
        if moved:
            self._warn(f"the representation cache {self.path}: {moved} stored representation(s) "
                       "do not match their case (swapped or altered); they are computed again")
        for cid, content in wanted - set(out):
            rep = self._overlay.get((cid, name, ph, content))
            if rep is not None:
                out[(cid, content)] = rep
        return out

    def _put_many(self, encoder: Encoder, items: Iterable[tuple[str, str, Representation]]) -> None:
        ph = params_hash(encoder)
        items = list(items)
        if self.read_only or self.db is None:
            for cid, content, rep in items:
                self._overlay[(cid, encoder.name, ph, content)] = rep
            return
        rows = []
        for cid, content, rep in items:
            blob = dumps_representation(rep)
            rows.append((cid, encoder.name, ph, content, blob,
                         entry_digest(cid, encoder.name, ph, content, blob), time.time()))

        def write(db: sqlite3.Connection) -> bool:
            with db:
                db.executemany("INSERT OR REPLACE INTO representations (case_id, strategy, "
                               "params_hash, content_hash, blob, digest, created) "
                               "VALUES (?,?,?,?,?,?,?)", rows)
            return True

        if not self._guard(write, False, writes=True):
            for cid, content, rep in items:
                self._overlay[(cid, encoder.name, ph, content)] = rep

    def stored_keys(self, encoder: Encoder) -> set[tuple[str, str]]:
        """The (case_id, content_hash) keys held for an encoder under its current parameters,
        without reading the blobs (a damaged one is still found when read, and recomputed):
        what a resumed ``vcbr encode`` skips."""
        name, ph = encoder.name, params_hash(encoder)

        def read(db: sqlite3.Connection) -> set[tuple[str, str]]:
            return set(db.execute("SELECT case_id, content_hash FROM representations "
                                  "WHERE strategy = ? AND params_hash = ?", (name, ph)))

        with self.lock:
            found = self._guard(read, set(), writes=False)
            found |= {(cid, content) for cid, n, p, content in self._overlay if (n, p) == (name, ph)}
            return found

    def count(self, strategy: str | None = None) -> int:
        def read(db: sqlite3.Connection) -> int:
            if strategy is None:
                return db.execute("SELECT COUNT(*) FROM representations").fetchone()[0]
            return db.execute("SELECT COUNT(*) FROM representations WHERE strategy = ?",
                              (strategy,)).fetchone()[0]

        with self.lock:
            return self._guard(read, 0, writes=False)

    # -- maintenance (vcbr cache verify | clear) ----------------------------------------------
    def verify(self) -> list[str]:
        """Problems found by SQLite's ``quick_check`` and by decoding every stored blob; [] when
        the cache is sound. Reads only."""
        if self.db is None:
            return [] if not os.path.exists(self.path) else [f"{self.path} cannot be opened"]
        try:
            problems = [r[0] for r in self.db.execute("PRAGMA quick_check").fetchall() if r[0] != "ok"]
            bad = moved = total = 0
            for cid, name, ph, content, blob, digest in self.db.execute(
                    "SELECT case_id, strategy, params_hash, content_hash, blob, digest "
                    "FROM representations"):
                total += 1
                try:
                    loads_representation(blob)
                except StoreError:
                    bad += 1
                    continue
                moved += entry_digest(cid, name, ph, content, blob) != digest
        except sqlite3.Error as exc:
            return [f"SQLite: {exc}"]
        if bad:
            problems.append(f"{bad} of {total} stored representations do not decode")
        if moved:
            problems.append(f"{moved} of {total} stored representations do not match their key "
                            "(swapped between cases or altered; each is recomputed when read)")
        return problems[:20]


def cache_files(path: str | Path) -> list[Path]:
    """The cache file, its WAL side files and the damaged copies set aside beside it."""
    path = Path(path)
    found = [Path(str(path) + s) for s in ("", *SIDE_FILES) if os.path.lexists(str(path) + s)]
    return found + sorted(path.parent.glob(path.name + ".damaged-*"))
