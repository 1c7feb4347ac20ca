"""Score fusion: per-strategy scores made comparable over the candidates, then combined.

Raw scores of different strategies live on different scales (a SIFT match count, a Tversky sum
over levels, an inverse transformation distance), so before weighting they are normalised over
the candidate set of one retrieval:

- ``minmax``: (s - min) / (max - min); all-equal scores give 0 (they carry no preference).
- ``rank``: 1 for the best candidate down to 0 for the worst, ties share their mean rank.
- ``zscore``: (s - mean) / std, 0 where std is 0.

``rrf`` (reciprocal-rank fusion) sums w / (k + rank) with rank 1 for the best.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from cbr.config import CombineSpec


def ranks(scores: np.ndarray) -> np.ndarray:
    """1-based ranks, best (highest) first, ties sharing their mean rank (what scipy's
    ``rankdata(-scores, method="average")`` gives; numpy only, since importing scipy.stats
    costs a cold command-line retrieval about a second).

    >>> ranks(np.array([0.2, 0.9, 0.2])).tolist()
    [2.5, 1.0, 2.5]
    """
    s = -np.asarray(scores, dtype=np.float64)
    n = len(s)
    if n == 0:
        return np.zeros(0)
    order = np.argsort(s, kind="mergesort")
    ordered = s[order]
    first = np.ones(n, bool)
    first[1:] = ordered[1:] != ordered[:-1]
    starts = np.flatnonzero(first)
    ends = np.append(starts[1:], n)
    out = np.empty(n)
    out[order] = ((starts + ends + 1) / 2.0)[np.cumsum(first) - 1]
    return out


def normalise(scores: np.ndarray, method: str) -> np.ndarray:
    s = np.asarray(scores, dtype=np.float64)
    if len(s) == 0:
        return s
    if method == "minmax":
        lo, hi = s.min(), s.max()
        return np.zeros_like(s) if hi - lo <= 0 else (s - lo) / (hi - lo)
    if method == "rank":
        if len(s) == 1:
            return np.ones_like(s)
        return 1.0 - (ranks(s) - 1.0) / (len(s) - 1.0)
    if method == "zscore":
        sd = s.std()
        return np.zeros_like(s) if sd <= 0 else (s - s.mean()) / sd
    raise ValueError(f"unknown normalisation {method!r}")


def fuse(scores: Mapping[str, np.ndarray], spec: CombineSpec,
         weights: Mapping[str, float] | None = None) -> np.ndarray:
    """One combined score per candidate from every strategy's scores over the same candidates.

    ``weights`` (e.g. from the meta-selector) override ``spec.weights``; a strategy without a
    weight counts 1. With ``single`` the named strategy's raw scores are returned.
    """
    names = list(scores)
    if spec.method == "single":
        return np.asarray(scores[spec.strategy or names[0]], dtype=np.float64)
    w = dict(spec.weights)
    if weights is not None:
        w = dict(weights)
    n = len(next(iter(scores.values())))
    total = np.zeros(n, dtype=np.float64)
    for name in names:
        weight = float(w.get(name, 1.0))
        if weight == 0.0:
            continue
        if spec.method == "rrf":
            total += weight / (spec.rrf_k + ranks(scores[name]))
        else:
            total += weight * normalise(scores[name], spec.normalise)
    return total
