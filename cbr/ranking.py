"""Ranking: the one rule by which candidates are ordered, for retrieval, staged retrieval and
evaluation alike: best score first, ties in library order (the lower case position first).

``order`` is the rule; ``rank`` applies it to every strategy's scores over the candidates
fused by a config's combination (cbr/fusion.py), which is what ``retrieve`` answers and what
the evaluation's ensemble column measures.

>>> order(np.array([0.5, 0.9, 0.5]), np.array([7, 3, 2])).tolist()
[1, 2, 0]
>>> r = rank({"a": np.array([1.0, 3.0, 3.0])}, np.array([4, 5, 6]), CombineSpec("weighted"))
>>> r.positions.tolist(), r.weights
([5, 6, 4], {'a': 1.0})
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from cbr.config import CombineSpec
from cbr.fusion import fuse, weights_used


def order(scores: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """Indices into ``scores`` (one per candidate, the candidates' case ``positions``), best
    first, ties by position."""
    return np.lexsort((np.asarray(positions), -np.asarray(scores, dtype=np.float64)))


@dataclass
class Ranked:
    """Candidates best first: their case ``positions`` and the fused ``score`` of each, the
    indices into the candidates that gave that order (``at``), and the ``weights`` fusion used."""

    positions: np.ndarray
    score: np.ndarray
    at: np.ndarray
    weights: dict[str, float]


def rank(scores: Mapping[str, np.ndarray], positions: np.ndarray, combine: CombineSpec,
         weights: Mapping[str, float] | None = None) -> Ranked:
    """The candidates at ``positions`` ranked by ``scores`` (strategy -> raw scores over them)
    fused by ``combine`` (``weights``, e.g. a selector's, override the spec's)."""
    positions = np.asarray(positions, dtype=np.int64)
    fused = fuse(scores, combine, weights) if len(positions) else np.zeros(0)
    at = order(fused, positions)
    return Ranked(positions[at], np.asarray(fused, dtype=np.float64)[at], at,
                  weights_used(list(scores), combine, weights))
