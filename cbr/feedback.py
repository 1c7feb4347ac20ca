"""The feedback log: what ``revise`` learned, kept apart from the disposable cache.

One JSON record a line in ``feedback.jsonl`` beside the manifest (or in memory). Records are
appended and fsynced one at a time under the library's lock (the writers' lock of
cbr/retained.py, when one is given), so concurrent writers neither interleave lines nor share
an id; a line torn by a crash is skipped on reading, so every record written before it
survives. A record that cannot be written as strict JSON (NaN, objects) is refused before
anything is appended. The log is read and appended to only inside its library folder (the
log's own folder): a ``feedback.jsonl`` that is a symlink leading out of it (unless into a folder of
``$VCBR_ALLOW_OUTSIDE``, cbr/files.py) is refused with a ``StoreError``, never followed, even
when it was swapped in under a running memory.

>>> log = FeedbackLog(None)
>>> log.add("abc", "box/1", True, "box", {"signals": {}})
1
>>> log.records()[0]["correct"]
True
"""

from __future__ import annotations

import json
import logging
import os
import stat
import time
from contextlib import nullcontext
from pathlib import Path
from typing import Any, Callable, ContextManager

from cbr.errors import InputError, StoreError
from cbr.files import json_depth, load_json, read_file, resolve_inside, within

log = logging.getLogger(__name__)
FEEDBACK_NAME = "feedback.jsonl"
MAX_LOG_BYTES = 256 << 20     # a log this large is refused whole (rotate it): ~500 000 records
MAX_RECORD_BYTES = 1 << 20
MAX_RECORD_DEPTH = 64


class FeedbackLog:
    """Append-only ``revise`` records; ``path`` None keeps them in memory."""

    def __init__(self, path: str | Path | None,
                 lock: Callable[[], ContextManager[Any]] | None = None):
        self.path = Path(path) if path is not None else None
        self.lock = lock or nullcontext
        self._memory: list[dict[str, Any]] = []
        self._refused = 0      # lines skipped as not records, when last warned about

    def add(self, target_hash: str, retrieved: str | None, correct: bool, label: str | None,
            record: dict[str, Any]) -> int:
        """Append one record; returns its id (1, 2, ... in the order written)."""
        entry = {"created": time.time(), "target_hash": target_hash, "retrieved": retrieved,
                 "correct": bool(correct), "label": label, **record}
        try:
            text = json.dumps(entry, allow_nan=False, default=_plain)
        except (TypeError, ValueError, RecursionError) as exc:
            raise InputError(f"a feedback record must be plain finite JSON data: {exc}") from None
        if len(text) > MAX_RECORD_BYTES - 64 or json_depth(text.encode()) > MAX_RECORD_DEPTH:
            raise InputError(f"a feedback record must be at most {MAX_RECORD_BYTES - 64} bytes of "
                             f"JSON, nested at most {MAX_RECORD_DEPTH} deep")
        entry = json.loads(text)
        if self.path is None:
            entry["id"] = len(self._memory) + 1
            self._memory.append(entry)
            return entry["id"]
        with self.lock():
            entry["id"] = len(self.records()) + 1
            line = json.dumps(entry, allow_nan=False) + "\n"
            try:
                fd = self._open_for_append()
                try:
                    st = os.fstat(fd)
                    if not stat.S_ISREG(st.st_mode):
                        raise StoreError(f"cannot append to {self.path}: not a regular file")
                    size = st.st_size
                    if size and os.pread(fd, 1, size - 1) != b"\n":
                        line = "\n" + line   # a line torn by a crash stays a line of its own
                    os.write(fd, line.encode("utf-8"))
                    os.fsync(fd)
                finally:
                    os.close(fd)
            except OSError as exc:
                raise StoreError(f"cannot append to {self.path}: {exc.strerror or exc}") from None
        return entry["id"]

    def _open_for_append(self) -> int:
        """A descriptor of the log opened for appending (created if need be), inside its folder:
        the path resolved and checked first, the resolved path opened with ``O_NOFOLLOW`` (a
        symlink swapped in between is not followed) and, on Linux, the open file checked again."""
        assert self.path is not None
        folder = os.path.realpath(self.path.parent)
        real = resolve_inside(self.path, folder, "feedback log", StoreError)
        flags = os.O_RDWR | os.O_APPEND | os.O_CREAT | os.O_NONBLOCK | getattr(os, "O_NOFOLLOW", 0)
        fd = os.open(real, flags | getattr(os, "O_CLOEXEC", 0), 0o644)
        try:
            opened = os.readlink(f"/proc/self/fd/{fd}") if os.path.isdir("/proc/self/fd") else real
        except OSError:
            opened = real
        if not within(opened, folder):
            os.close(fd)
            raise StoreError(f"feedback log {self.path}: leaves the library folder (replaced while opened)")
        return fd

    def records(self) -> list[dict[str, Any]]:
        """Every record, in the order written. A line torn by a crash is skipped; so is a line
        that is not a record (nested deeper than ``MAX_RECORD_DEPTH``, longer than
        ``MAX_RECORD_BYTES``), with one warning, so the log stays usable. The log must be a
        regular file of at most ``MAX_LOG_BYTES`` inside its folder (cbr/files.py), else a
        ``StoreError``."""
        if self.path is None:
            return [dict(r) for r in self._memory]
        if not os.path.exists(self.path):      # none yet (or a symlink to where it will be)
            if os.path.lexists(self.path):
                resolve_inside(self.path, self.path.parent, "feedback log", StoreError)
            return []
        data = read_file(self.path, MAX_LOG_BYTES, "feedback log", StoreError,
                         inside=self.path.parent)    # never through a symlink out of the library
        out, refused = [], 0
        for line in data.decode("utf-8", errors="replace").splitlines():
            if not line.strip():
                continue
            try:
                rec = load_json(line, MAX_RECORD_BYTES, MAX_RECORD_DEPTH, "record", StoreError)
            except StoreError as exc:
                refused += "not valid JSON" not in str(exc)   # a torn line is no news
                continue
            if isinstance(rec, dict):
                out.append(rec)
        if refused != self._refused:
            self._refused = refused
            if refused:
                log.warning("%s: %d line(s) skipped: not records (nested more than %d deep, or "
                            "longer than %d bytes)", self.path, refused, MAX_RECORD_DEPTH,
                            MAX_RECORD_BYTES)
        return out

    def __len__(self) -> int:
        return len(self.records())


def _plain(value: Any) -> Any:
    """numpy scalars and arrays as plain JSON values."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")
