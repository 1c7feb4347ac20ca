"""One strategy's prepared index over a memory's cases, kept in consecutive segments.

A retain indexes only the new cases (a small second segment) while that segment stays under a
tenth of the first, and scores are the segments' scores concatenated; a strategy that is not
``decomposable`` (its scores depend on every case at once) is always prepared whole.

>>> from cbr.protocols import StrategyBase
>>> class Mean(StrategyBase):
...     name, version = "mean", "1"
...     def similarity(self, rep, prepared):
...         return np.array([-abs(r["v"][0] - rep["v"][0]) for r in prepared])
>>> reps = [{"v": np.array([float(i)])} for i in range(3)]
>>> index = StrategyIndex(Mean())
>>> index.scores(reps[0], reps).tolist()
[-0.0, -1.0, -2.0]
"""

from __future__ import annotations

import logging
import time
from typing import Any, Sequence

import numpy as np

from cbr.errors import InputError
from cbr.protocols import Representation, Strategy


log = logging.getLogger(__name__)


class StrategyIndex:
    """Segments (start, end, prepared) covering cases 0..n of one strategy."""

    def __init__(self, strategy: Strategy, grow_share: float = 0.1, grow_min: int = 32):
        self.strategy = strategy
        self.grow_share = grow_share
        self.grow_min = grow_min
        self.segments: list[tuple[int, int, Any]] = []

    def update(self, reps: Sequence[Representation]) -> list[tuple[int, int, Any]]:
        """Bring the segments up to ``len(reps)`` cases (the same cases, maybe more at the end)."""
        n = len(reps)
        if self.segments and self.segments[-1][1] == n:
            return self.segments
        if self.segments and self.strategy.decomposable:
            base = self.segments[0][1]
            if 0 <= n - base <= max(self.grow_min, int(base * self.grow_share)):
                self.segments = [self.segments[0], (base, n, self._prepare(reps, base, n))]
                return self.segments
        self.segments = [(0, n, self._prepare(reps, 0, n))]
        return self.segments

    def _prepare(self, reps: Sequence[Representation], start: int, end: int) -> Any:
        t = time.perf_counter()
        prepared = self.strategy.prepare(reps[start:end] if start or end < len(reps) else reps)
        log.info("%s: indexed cases %d-%d in %.2f s", self.strategy.name, start, end,
                 time.perf_counter() - t)
        return prepared

    def invalidate(self) -> None:
        """Forget every segment (cases were removed or changed): the next use prepares anew."""
        self.segments = []

    def prepared(self, reps: Sequence[Representation]) -> Any:
        """The index over all cases as one object (segments merged)."""
        segments = self.update(reps)
        if len(segments) > 1:
            self.segments = segments = [(0, len(reps), self._prepare(reps, 0, len(reps)))]
        return segments[0][2]

    def scores(self, rep: Representation, reps: Sequence[Representation]) -> np.ndarray:
        """The strategy's score of ``rep`` against every case, in case order."""
        parts = [np.asarray(self.strategy.similarity(rep, prep), dtype=np.float64).ravel()
                 for start, end, prep in self.update(reps) if end > start]
        out = np.concatenate(parts) if parts else np.zeros(0)
        if len(out) != len(reps) or not np.isfinite(out).all():
            bad = len(reps) if len(out) != len(reps) else int((~np.isfinite(out)).sum())
            raise InputError(f"strategy {self.strategy.name}: {bad} of {len(reps)} scores are "
                             "missing, NaN or infinite; its representations may be damaged")
        return out
