"""Ranking signals: how confident each strategy's own ranking of the candidates looks.

Computed per target from a strategy's scores over the candidates (never from the target's label):

| signal | what it measures |
|---|---|
| `<strategy>:purity` | share of the strategy's top 5 candidates whose label is its top-1's label |
| `<strategy>:margin` | (best - second best score) / standard deviation of the scores |
| `<strategy>:gap` | (best score - mean score) / standard deviation of the scores |

A strategy whose top five agree and whose best stands out is more often right; the learned
selector weighs these with the image signals.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

TOP = 5
KINDS = ("purity", "margin", "gap")


def ranking_names(strategies: Sequence[str]) -> list[str]:
    return [f"{s}:{k}" for s in strategies for k in KINDS]


class RankingTable:
    """Per row (a target) and strategy: the top candidates and score sums, so that the ranking
    signals can be recomputed exactly with any one candidate removed (nested evaluation)."""

    def __init__(self, matrix: np.ndarray, mask: np.ndarray, labels: np.ndarray):
        s = np.where(mask, matrix, -np.inf)
        self.matrix, self.mask, self.labels = matrix, mask, labels
        self.ids = np.argsort(-s, axis=1, kind="stable")[:, : TOP + 1]
        self.scores = np.take_along_axis(s, self.ids, axis=1)
        self.s1 = np.where(mask, matrix, 0.0).sum(axis=1)
        self.s2 = np.where(mask, matrix ** 2, 0.0).sum(axis=1)
        self.count = mask.sum(axis=1).astype(np.float64)

    def features(self, exclude: int | None = None) -> np.ndarray:
        """(rows, 3): purity, margin, gap of every row, with ``exclude`` not a candidate."""
        ids, sc = self.ids, self.scores
        s1, s2, n = self.s1.copy(), self.s2.copy(), self.count.copy()
        if exclude is not None:
            present = self.mask[:, exclude]
            v = np.where(present, self.matrix[:, exclude], 0.0)
            s1, s2, n = s1 - v, s2 - v * v, n - present
            drop = ids == exclude
            order = np.argsort(drop, axis=1, kind="stable")     # the dropped one moves last
            ids, sc = np.take_along_axis(ids, order, 1), np.take_along_axis(sc, order, 1)
        ids, sc = ids[:, :TOP], sc[:, :TOP]
        return summarise(ids, sc, s1, s2, n, self.labels)


def summarise(ids, sc, s1, s2, n, labels) -> np.ndarray:
    valid = np.isfinite(sc)
    lab = labels[ids]
    purity = np.where(valid, lab == lab[:, :1], False).sum(axis=1) / np.maximum(valid.sum(axis=1), 1)
    mean = s1 / np.maximum(n, 1)
    sd = np.sqrt(np.maximum(s2 / np.maximum(n, 1) - mean ** 2, 0.0)) + 1e-9
    best = np.where(valid[:, 0], sc[:, 0], 0.0)
    second = np.where(valid[:, 1], sc[:, 1], best) if sc.shape[1] > 1 else best
    return np.stack([purity, (best - second) / sd, (best - mean) / sd], axis=1)


def ranking_signals(scores: Mapping[str, np.ndarray], candidate_labels: np.ndarray) -> dict[str, float]:
    """The ranking signals of one retrieval: ``scores[strategy]`` over the same candidates."""
    out = {}
    labels = np.asarray(candidate_labels, dtype=object)
    for name, s in scores.items():
        s = np.asarray(s, dtype=np.float64)
        order = np.argsort(-s, kind="stable")[:TOP]
        f = summarise(order[None], s[order][None], np.array([s.sum()]), np.array([(s ** 2).sum()]),
                      np.array([float(len(s))]), labels)[0]
        out.update({f"{name}:{k}": float(v) for k, v in zip(KINDS, f)})
    return out
