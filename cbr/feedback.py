"""The feedback log: what ``revise`` learned, kept apart from the disposable cache.

One JSON record a line in ``feedback.jsonl`` beside the manifest (or in memory). Records are
appended and fsynced one at a time under the library's lock (the writers' lock of
cbr/retained.py, when one is given), so concurrent writers neither interleave lines nor share
an id; a line torn by a crash is skipped on reading, so every record written before it
survives. A record that cannot be written as strict JSON (NaN, objects) is refused before
anything is appended.

>>> log = FeedbackLog(None)
>>> log.add("abc", "box/1", True, "box", {"signals": {}})
1
>>> log.records()[0]["correct"]
True
"""

from __future__ import annotations

import json
import os
import time
from contextlib import nullcontext
from pathlib import Path
from typing import Any, Callable, ContextManager

from cbr.errors import InputError, StoreError

FEEDBACK_NAME = "feedback.jsonl"


class FeedbackLog:
    """Append-only ``revise`` records; ``path`` None keeps them in memory."""

    def __init__(self, path: str | Path | None,
                 lock: Callable[[], ContextManager[Any]] | None = None):
        self.path = Path(path) if path is not None else None
        self.lock = lock or nullcontext
        self._memory: list[dict[str, Any]] = []

    def add(self, target_hash: str, retrieved: str | None, correct: bool, label: str | None,
            record: dict[str, Any]) -> int:
        """Append one record; returns its id (1, 2, ... in the order written)."""
        entry = {"created": time.time(), "target_hash": target_hash, "retrieved": retrieved,
                 "correct": bool(correct), "label": label, **record}
        try:
            entry = json.loads(json.dumps(entry, allow_nan=False, default=_plain))
        except (TypeError, ValueError) as exc:
            raise InputError(f"a feedback record must be plain finite JSON data: {exc}") from None
        if self.path is None:
            entry["id"] = len(self._memory) + 1
            self._memory.append(entry)
            return entry["id"]
        with self.lock():
            entry["id"] = len(self.records()) + 1
            line = json.dumps(entry, allow_nan=False) + "\n"
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_APPEND | os.O_CREAT, 0o644)
                try:
                    size = os.fstat(fd).st_size
                    if size and os.pread(fd, 1, size - 1) != b"\n":
                        line = "\n" + line   # a line torn by a crash stays a line of its own
                    os.write(fd, line.encode("utf-8"))
                    os.fsync(fd)
                finally:
                    os.close(fd)
            except OSError as exc:
                raise StoreError(f"cannot append to {self.path}: {exc.strerror or exc}") from None
        return entry["id"]

    def records(self) -> list[dict[str, Any]]:
        if self.path is None:
            return [dict(r) for r in self._memory]
        if not self.path.is_file():
            return []
        out = []
        for line in self.path.read_text(encoding="utf-8", errors="replace").splitlines():
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line torn by a crash
            if isinstance(rec, dict):
                out.append(rec)
        return out

    def __len__(self) -> int:
        return len(self.records())


def _plain(value: Any) -> Any:
    """numpy scalars and arrays as plain JSON values."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")
