"""Running a comparison's independent parts (its levels) on threads.

A strategy's comparison of one target with a large index is a few independent numpy passes, one
per level (fractal's block sizes, SIFT transformation's blur levels); numpy's gathers, minimums
and sums release the GIL, so on a machine with more than one core the levels of one query run
side by side. ``threads`` is the strategies' parameter of that name: 0 chooses one thread per
core (at most one per part) for an index of at least ``MIN_CASES`` cases, and one below, where
starting threads costs more than they save.

>>> out = {}
>>> each_part(lambda i: out.__setitem__(i, i * i), [2, 0, 1], threads=2)
>>> sorted(out.items())
[(0, 0), (1, 1), (2, 4)]
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from typing import Callable, Sequence

MIN_CASES = 1000


def thread_count(threads: int, n_cases: int, parts: int) -> int:
    """The threads to use: ``threads`` if set, else one per core (at most ``parts``) from
    ``MIN_CASES`` cases, else one."""
    if threads:
        return threads
    return min(os.cpu_count() or 1, parts) if n_cases >= MIN_CASES else 1


def each_part(work: Callable[[int], None], order: Sequence[int], threads: int) -> None:
    """``work(part)`` for every part in ``order`` (largest first balances the threads), on
    ``threads`` threads; the first exception is raised."""
    if threads > 1 and len(order) > 1:
        with ThreadPoolExecutor(min(threads, len(order))) as pool:
            list(pool.map(work, order))
    else:
        for part in order:
            work(part)
