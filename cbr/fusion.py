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

import math
from typing import Mapping

import numpy as np
from scipy.stats import rankdata

from cbr.config import CombineSpec
from cbr.errors import ConfigError


def ranks(scores: np.ndarray) -> np.ndarray:
    """1-based ranks, best (highest) first, ties sharing their mean rank (scipy's rankdata).

    >>> ranks(np.array([0.2, 0.9, 0.2])).tolist()
    [2.5, 1.0, 2.5]
    """
    return rankdata(-np.asarray(scores, dtype=np.float64), method="average")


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
        if not math.isfinite(weight) or weight < 0:
            raise ConfigError(f"combine: the weight of {name} is {weight}; weights must be finite "
                              "and >= 0")
        if weight == 0.0:
            continue
        if spec.method == "rrf":
            total += weight / (spec.rrf_k + ranks(scores[name]))
        else:
            total += weight * normalise(scores[name], spec.normalise)
    return total
