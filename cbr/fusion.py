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

from cbr.config import CombineSpec
from cbr.errors import ConfigError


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


def weights_used(names: list[str] | tuple[str, ...], spec: CombineSpec,
                 weights: Mapping[str, float] | None = None) -> dict[str, float]:
    """The weight each strategy gets in ``fuse``: ``weights`` if given, else ``spec.weights``,
    1 for a strategy neither names; with ``single``, 1 for the named strategy and 0 for the rest.

    >>> weights_used(["a", "b"], CombineSpec("weighted", weights={"a": 0.5}))
    {'a': 0.5, 'b': 1.0}
    """
    if spec.method == "single":
        chosen = spec.strategy or names[0]
        return {n: 1.0 if n == chosen else 0.0 for n in names}
    w = dict(spec.weights) if weights is None else dict(weights)
    out = {n: float(w.get(n, 1.0)) for n in names}
    for name, weight in out.items():
        if not math.isfinite(weight) or weight < 0:
            raise ConfigError(f"combine: the weight of {name} is {weight}; weights must be finite "
                              "and >= 0")
    return out


def contributions(scores: Mapping[str, np.ndarray], spec: CombineSpec,
                  weights: Mapping[str, float] | None = None) -> dict[str, np.ndarray]:
    """Each strategy's part of the combined score, per candidate: its weight times its
    normalised score (``rrf``: weight / (k + rank); ``single``: the named strategy's raw score,
    0 for the rest). ``fuse`` is their sum, so an explanation can show what decided.

    >>> parts = contributions({"a": np.array([0.0, 2.0]), "b": np.array([1.0, 0.0])},
    ...                       CombineSpec("weighted", weights={"a": 2.0}))
    >>> {n: p.tolist() for n, p in parts.items()}
    {'a': [0.0, 2.0], 'b': [1.0, 0.0]}
    """
    names = list(scores)
    w = weights_used(names, spec, weights)
    n = len(next(iter(scores.values()))) if names else 0
    out = {}
    for name in names:
        if w[name] == 0.0:
            out[name] = np.zeros(n, dtype=np.float64)
        elif spec.method == "single":
            out[name] = np.asarray(scores[name], dtype=np.float64)
        elif spec.method == "rrf":
            out[name] = w[name] / (spec.rrf_k + ranks(scores[name]))
        else:
            out[name] = w[name] * normalise(scores[name], spec.normalise)
    return out


def fuse(scores: Mapping[str, np.ndarray], spec: CombineSpec,
         weights: Mapping[str, float] | None = None) -> np.ndarray:
    """One combined score per candidate from every strategy's scores over the same candidates:
    the sum of their ``contributions``.

    ``weights`` (e.g. from the meta-selector) override ``spec.weights``; a strategy without a
    weight counts 1. With ``single`` the named strategy's raw scores are returned.
    """
    if spec.method == "single":
        return np.asarray(scores[spec.strategy or list(scores)[0]], dtype=np.float64)
    parts = contributions(scores, spec, weights)
    total = np.zeros(len(next(iter(scores.values()))), dtype=np.float64)
    for part in parts.values():   # in strategy order, as the contributions are shown
        total += part
    return total
