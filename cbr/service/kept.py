"""What a service keeps between requests, and the memory that requests may decode at once.

A retrieval is kept so that reuse, revise and explain can refer to it: its candidates, and the
target as the compressed bytes uploaded (``EncodedImage``), decoded only while one of those
steps runs. Kept retrievals live under a count (``--keep``) and a byte budget (``--keep-mb``);
the oldest are forgotten first. ``WorkBudget`` bounds the decoded pixels of all requests in
flight: a request whose images do not fit waits for others to finish (one alone always runs).

>>> kept = KeptRetrievals(max_count=2, max_bytes=10_000)
>>> a, b, c = (kept.add(_Sized(4_000)) for _ in range(3))
>>> kept.get(a) is None, kept.get(c) is not None, kept.stats()["count"], kept.stats()["bytes"]
(True, True, 2, 8000)
>>> _ = kept.add(_Sized(9_000)); kept.stats()["count"], kept.stats()["evicted"]
(1, 3)
"""

from __future__ import annotations

import secrets
import threading
import time
from collections import OrderedDict
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Iterator

from cbr.case import Demonstration, ImageSource
from cbr.memory import Retrieval
from cbr.service.errors import ServiceError
from cbr.service.uploads import EncodedImage

#: a rough size of a kept retrieval's Python objects besides the image bytes: a base, and per
#: candidate (its scores, one per strategy)
BASE_BYTES = 2048
CANDIDATE_BYTES = 256
#: decoding an image makes working copies (colour conversion, grey, resizing): this many times
#: its decoded size is counted while it is in use
WORK_FACTOR = 2


@dataclass
class Kept:
    """A retrieval kept for reuse, revise and explain; ``target`` holds ``EncodedImage``s."""

    target: Demonstration
    retrieval: Retrieval
    k: int
    strategy: str | None
    created: float = field(default_factory=time.time)
    #: per strategy: its weight and its own top case with its score (routers/retrievals.py)
    strategies: list[dict[str, Any]] = field(default_factory=list)

    @property
    def nbytes(self) -> int:
        """What keeping it costs: the uploaded bytes and an estimate of the rest."""
        images = sum(len(src.data) for src in (self.target.initial, self.target.final)
                     if isinstance(src, EncodedImage))
        per = CANDIDATE_BYTES * (1 + len(self.retrieval.weights))
        return images + BASE_BYTES + per * len(self.retrieval.candidates)


class _Sized:
    """A stand-in for a ``Kept`` of a given size (doctests)."""

    def __init__(self, nbytes: int):
        self.nbytes = nbytes


class KeptRetrievals:
    """Retrievals by id, at most ``max_count`` and ``max_bytes`` (the newest one is always kept:
    the service refuses a budget below one request's largest body); the oldest go first and
    ``forget`` is called with each id dropped."""

    def __init__(self, max_count: int, max_bytes: int, forget: Callable[[str], None] | None = None):
        self.max_count = max_count
        self.max_bytes = max_bytes
        self._forget = forget or (lambda rid: None)
        self._items: OrderedDict[str, tuple[Any, int]] = OrderedDict()
        self._bytes = 0
        self._evicted = 0
        self._lock = threading.Lock()

    def add(self, kept: Any) -> str:
        rid = secrets.token_hex(8)
        size = int(kept.nbytes)
        dropped = []
        with self._lock:
            self._items[rid] = (kept, size)
            self._bytes += size
            while len(self._items) > 1 and (len(self._items) > self.max_count or self._bytes > self.max_bytes):
                old, (_, old_size) = self._items.popitem(last=False)
                self._bytes -= old_size
                self._evicted += 1
                dropped.append(old)
        for old in dropped:
            self._forget(old)
        return rid

    def get(self, rid: str) -> Any | None:
        with self._lock:
            found = self._items.get(rid)
            if found is None:
                return None
            self._items.move_to_end(rid)
            return found[0]

    def __contains__(self, rid: object) -> bool:
        with self._lock:
            return rid in self._items

    def stats(self) -> dict[str, int]:
        with self._lock:
            return {"count": len(self._items), "bytes": self._bytes, "max_count": self.max_count,
                    "max_bytes": self.max_bytes, "evicted": self._evicted}


class WorkBudget:
    """Bytes of decoded images that requests in flight may hold together: ``hold(n)`` waits
    until ``n`` more fit (or nothing else is held), at most ``wait`` seconds, then 503."""

    def __init__(self, capacity: int, wait: float = 120.0):
        self.capacity = capacity
        self.wait = wait
        self.used = 0
        self.peak = 0
        self._cond = threading.Condition()

    @contextmanager
    def hold(self, n: int) -> Iterator[None]:
        deadline = time.monotonic() + self.wait
        with self._cond:
            while self.used and self.used + n > self.capacity:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise ServiceError(503, f"the server is busy decoding other large images "
                                            f"({self.used} bytes in use); try again")
                self._cond.wait(left)
            self.used += n
            self.peak = max(self.peak, self.used)
        try:
            yield
        finally:
            with self._cond:
                self.used -= n
                self._cond.notify_all()


class Decoding:
    """Who is using the pixels of which uploaded images: ``use(images)`` holds their decoded
    size in the work budget while the block runs, and releases the pixels when the last user
    of an image leaves (they are decoded again, from the kept bytes, when next needed)."""

    def __init__(self, budget: WorkBudget):
        self.budget = budget
        self._users: dict[int, int] = {}
        self._lock = threading.Lock()

    @contextmanager
    def use(self, images: Iterable[ImageSource], also: Iterable[ImageSource] = ()) -> Iterator[None]:
        """``images``: uploads to hold (decoded in the block by whoever reads them); ``also``:
        library images a step may decode (a candidate case's), released after the block."""
        mine = [src for src in images if isinstance(src, EncodedImage)]
        weight = WORK_FACTOR * sum(src.decoded_bytes for src in mine)
        with self.budget.hold(weight):
            with self._lock:
                for src in mine:
                    self._users[id(src)] = self._users.get(id(src), 0) + 1
            try:
                yield
            finally:
                with self._lock:
                    for src in mine:
                        left = self._users[id(src)] - 1
                        if left:
                            self._users[id(src)] = left
                        else:
                            del self._users[id(src)]
                            src.release()
                for src in also:
                    if src.path is not None:          # a file's pixels: read again when needed
                        src.release()


def candidate_images(retrieval: Retrieval) -> list[ImageSource]:
    """The images of a retrieval's candidate cases (reuse and explain decode them)."""
    return [src for c in retrieval.candidates for src in (c.case.initial, c.case.final)]
