"""One level's postings (feature hash, count, case) gathered case by case, in hash-range parts,
spilled to a temporary file per part past a memory budget: what ``index.build_index`` sorts.

A 10,000-case sampled index gathers about 150 million postings over its seven levels (16 bytes
each); held in memory with the sort's scratch they made a 7.6 GB build. Here each case's
postings go straight to the part of their hash's top bits (the parts ``build_index`` sorts one
at a time), and a level's buffered postings past ``budget`` bytes are appended to the parts'
files, so the build holds one part and the buffers, not the level.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from typing import Iterator

import numpy as np

POSTING = np.dtype([("h", "<i8"), ("c", "<i4"), ("o", "<i4")])
BUDGET = 64 << 20      # bytes of postings a level buffers before they are written to its parts


def part_bits(total: int, part_size: int) -> int:
    """Bits of the hash (its top ones) that number the parts of ``total`` postings, so that a
    part holds about ``part_size``."""
    return min(16, max(0, int(math.ceil(math.log2(max(1, total) / part_size)))))


class Postings:
    """A level's postings in ``2 ** bits`` parts by the top bits of the hash (as uint64)."""

    def __init__(self, bits: int, budget: int = BUDGET):
        self.bits, self.budget = bits, budget
        self.cases = 0
        self._buffer: list[np.ndarray] = []
        self._buffered = 0
        self._folder: str | None = None
        self._written = np.zeros(1 << bits, np.int64)

    def add(self, hashes: np.ndarray, counts: np.ndarray) -> None:
        """The next case's features (its number is the count of cases added before it)."""
        rec = np.empty(len(hashes), POSTING)
        rec["h"], rec["c"], rec["o"] = hashes, counts, self.cases
        self.cases += 1
        self._buffer.append(rec)
        self._buffered += rec.nbytes
        if self._buffered > self.budget:
            self._spill()

    def _by_part(self, rec: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``rec`` ordered by part (stably: cases stay in order), and each part's edges."""
        if not self.bits:
            return rec, np.array([0, len(rec)])
        part = (rec["h"].view(np.uint64) >> np.uint64(64 - self.bits)).astype(np.int64)
        order = np.argsort(part, kind="stable")
        return rec[order], np.searchsorted(part[order], np.arange((1 << self.bits) + 1))

    def _spill(self) -> None:
        if not self._buffer:
            return
        rec, edges = self._by_part(np.concatenate(self._buffer))
        self._buffer, self._buffered = [], 0
        if self._folder is None:
            self._folder = tempfile.mkdtemp(prefix="vcbr-postings-")
        for p in np.flatnonzero(np.diff(edges)):
            with open(os.path.join(self._folder, f"{p}.bin"), "ab") as fh:
                rec[edges[p]:edges[p + 1]].tofile(fh)
            self._written[p] += edges[p + 1] - edges[p]

    def parts(self) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Each part's (hashes, counts, cases), in part order, cases in the order added; the
        spilled files are deleted as they are read."""
        try:
            rec, edges = self._by_part(np.concatenate(self._buffer) if self._buffer
                                       else np.empty(0, POSTING))
            self._buffer, self._buffered = [], 0
            for p in range(1 << self.bits):
                tail = rec[edges[p]:edges[p + 1]]
                if self._written[p]:
                    path = os.path.join(self._folder or "", f"{p}.bin")
                    tail = np.concatenate([np.fromfile(path, POSTING), tail])
                    os.unlink(path)
                yield tail["h"], tail["c"], tail["o"]
                del tail
        finally:
            self.close()

    def close(self) -> None:
        if self._folder is not None:
            shutil.rmtree(self._folder, ignore_errors=True)
            self._folder = None
