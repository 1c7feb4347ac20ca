"""What a running service holds: one warm memory, its locks, the recent retrievals.

Reads (retrieve, list, explain) hold a shared lock and run concurrently; writes (retain, remove,
relabel, revise) hold the exclusive lock, one at a time, and go through the library's
inter-process lock (cbr/retained.py) like ``vcbr retain``. Before every request the manifest is
checked (one ``stat``): when another process changed it, the memory re-reads it under the
exclusive lock. After every write and refresh the indexes and the abstention calibration are
brought up to date before any read runs, so reads never change the memory.

A write leaves index merges larger than a few cases for later (cbr/segments.py): a background
thread runs them (``CaseMemory.compact``) under the shared lock after each write, so reads go
on while it works and the next write waits for it.

Recent retrievals are kept (cbr/service/kept.py) under a count and a byte budget; the images
of the requests in flight are bounded by a work budget (twice a largest pair of images by
default, so two of the largest allowed requests decode at once and more wait).
"""

from __future__ import annotations

import logging
import shutil
import tempfile
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from cbr.memory import CaseMemory
from cbr.service.kept import WORK_FACTOR, Decoding, Kept, KeptRetrievals, WorkBudget

log = logging.getLogger(__name__)


class RWLock:
    """Many readers or one writer; a waiting writer keeps new readers out (no starvation)."""

    def __init__(self) -> None:
        self._cond = threading.Condition(threading.Lock())
        self._readers = 0
        self._writer = False
        self._waiting = 0

    @contextmanager
    def read(self) -> Iterator[None]:
        with self._cond:
            while self._writer or self._waiting:
                self._cond.wait()
            self._readers += 1
        try:
            yield
        finally:
            with self._cond:
                self._readers -= 1
                if not self._readers:
                    self._cond.notify_all()

    @contextmanager
    def write(self) -> Iterator[None]:
        with self._cond:
            self._waiting += 1
            while self._writer or self._readers:
                self._cond.wait()
            self._waiting -= 1
            self._writer = True
        try:
            yield
        finally:
            with self._cond:
                self._writer = False
                self._cond.notify_all()


@dataclass
class Limits:
    """What one request may send (docs/serve.md)."""

    max_body: int = 32 * 1024 * 1024        # bytes per request
    max_pixels: int = 40_000_000            # per image
    max_k: int = 1000
    max_batch: int = 32
    keep_bytes: int = 256 * 1024 * 1024     # kept retrievals, all together (--keep-mb)
    work_bytes: int | None = None           # decoded images in flight; None: two largest pairs

    @property
    def work(self) -> int:
        """The work budget: ``work_bytes``, or two pairs of the largest images allowed."""
        return self.work_bytes or 2 * 2 * WORK_FACTOR * 3 * self.max_pixels


__all__ = ["Kept", "Limits", "RWLock", "ServiceState"]


class ServiceState:
    def __init__(self, memory: CaseMemory, limits: Limits | None = None, token: str | None = None,
                 keep: int = 128, explain_dir: Path | None = None):
        self.memory = memory
        self.limits = limits or Limits()
        self.token = token or None
        self.lock = RWLock()
        self.keep = keep
        self.retrievals = KeptRetrievals(keep, self.limits.keep_bytes, self._forget)
        self.decoding = Decoding(WorkBudget(self.limits.work))
        self._kept_lock = threading.Lock()
        self._own_explain_dir = explain_dir is None
        self.explain_dir = Path(explain_dir or tempfile.mkdtemp(prefix="vcbr-explain-"))
        self._explain_locks: dict[str, threading.Lock] = {}
        self.started = time.time()
        self.refreshes = 0
        self.compactions = 0
        self._compact = threading.Event()
        self._closed = False
        self._compactor = threading.Thread(target=self._compacting, name="vcbr-compact", daemon=True)
        self._compactor.start()

    # -- the memory --------------------------------------------------------------------------
    def warm(self) -> None:
        """Selector, reuse step, every index and the calibration ready (exclusive)."""
        with self.lock.write():
            self._ready()

    def _ready(self) -> None:
        self.memory.refresh()
        _ = self.memory.selector, self.memory.reuser
        self.memory.prepare_all()
        self.memory.retriever.confidence_model()     # fitted now, not at the first request

    @contextmanager
    def reading(self) -> Iterator[CaseMemory]:
        if self.memory.stale():
            with self.lock.write():
                if self.memory.stale():
                    self._ready()
                    self.refreshes += 1
        with self.lock.read():
            yield self.memory

    @contextmanager
    def writing(self) -> Iterator[CaseMemory]:
        with self.lock.write():
            self.memory.refresh()
            try:
                yield self.memory
            finally:
                self._ready()
                self._compact.set()

    def _compacting(self) -> None:
        """The background merges: after each write, ``compact`` under the shared lock."""
        while True:
            self._compact.wait()
            self._compact.clear()
            if self._closed:
                return
            try:
                with self.lock.read():
                    if self.memory.compact():
                        self.compactions += 1
            except Exception:       # noqa: BLE001 - a failed merge leaves the segments as they were
                log.exception("index merge failed; the index stays in segments")

    # -- retrievals --------------------------------------------------------------------------
    def keep_retrieval(self, kept: Kept) -> str:
        return self.retrievals.add(kept)

    def kept(self, rid: str) -> Kept | None:
        return self.retrievals.get(rid)

    def _forget(self, rid: str) -> None:
        with self._kept_lock:
            self._explain_locks.pop(rid, None)
        shutil.rmtree(self.explain_dir / rid, ignore_errors=True)

    def explain_lock(self, rid: str) -> threading.Lock:
        with self._kept_lock:
            return self._explain_locks.setdefault(rid, threading.Lock())

    def close(self) -> None:
        self._closed = True
        self._compact.set()
        if self._own_explain_dir:
            shutil.rmtree(self.explain_dir, ignore_errors=True)
