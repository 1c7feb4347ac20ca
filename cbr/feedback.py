"""The feedback log: what ``revise`` learned, kept apart from the disposable cache.

One JSON record a line in ``feedback.jsonl`` beside the manifest (or in memory). Records are
appended and fsynced one at a time; a line torn by a crash is skipped on reading, so every
record written before it survives.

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
from pathlib import Path
from typing import Any

FEEDBACK_NAME = "feedback.jsonl"


class FeedbackLog:
    """Append-only ``revise`` records; ``path`` None keeps them in memory."""

    def __init__(self, path: str | Path | None):
        self.path = Path(path) if path is not None else None
        self._memory: list[dict[str, Any]] = []

    def add(self, target_hash: str, retrieved: str | None, correct: bool, label: str | None,
            record: dict[str, Any]) -> int:
        """Append one record; returns its id (1, 2, ... in the order written)."""
        entry = {"created": time.time(), "target_hash": target_hash, "retrieved": retrieved,
                 "correct": bool(correct), "label": label, **record}
        if self.path is None:
            entry["id"] = len(self._memory) + 1
            self._memory.append(entry)
            return entry["id"]
        entry["id"] = len(self.records()) + 1
        line = json.dumps(entry, allow_nan=False, default=_plain) + "\n"
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            size = os.fstat(fd).st_size
            if size and os.pread(fd, 1, size - 1) != b"\n":   # a torn last line: start afresh
                line = "\n" + line
            os.write(fd, line.encode("utf-8"))
            os.fsync(fd)
        finally:
            os.close(fd)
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
