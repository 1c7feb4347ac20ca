"""Training the learned selector from leave-one-out outcomes, and nested leave-one-out.

The training data of a library: for every target of a training protocol (default: plain
leave-one-out), its signals and, per strategy, whether that strategy's top-1 was right. Nested
evaluation trains, for each target t, a model on every other target u's outcome computed with t
removed from u's candidates, so t's own outcome, and t's presence in any other retrieval, never
trains the model that judges t.
"""

from __future__ import annotations

import numpy as np

from cbr.errors import ConfigError
from cbr.meta.ranking import RankingTable
from cbr.meta.model import LearnedSelector, learned_features, logit


MIN_TRAINING = 4   # outcomes a selector is fitted on, at least


def best_two(matrix: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per row: the best and second-best candidate (ties: lower index), -1 where none."""
    s = np.where(mask, matrix, -np.inf)
    first = np.argmax(s, axis=1)
    rows = np.arange(len(s))
    has1 = np.isfinite(s[rows, first])
    s[rows, first] = -np.inf
    second = np.argmax(s, axis=1)
    has2 = np.isfinite(s[rows, second])
    return np.where(has1, first, -1), np.where(has2, second, -1)


class OutcomeTable:
    """Per strategy, each row's top-1 with and without any one case among its candidates."""

    def __init__(self, matrices: dict[str, np.ndarray], labels: np.ndarray, mask: np.ndarray,
                 rows: np.ndarray):
        self.names = list(matrices)
        self.labels = labels
        self.rows = rows                               # training targets (case indices)
        self.best = {}
        self.rankings = {}
        for n, m in matrices.items():
            b1, b2 = best_two(m[rows], mask[rows])
            self.best[n] = (b1, b2)
            self.rankings[n] = RankingTable(m[rows], mask[rows], labels)

    def ranking(self, exclude: int | None = None) -> np.ndarray:
        """(rows, 3 x strategies) ranking signals, ``exclude`` removed as for ``correct``."""
        keep = self.rows != exclude if exclude is not None else np.ones(len(self.rows), bool)
        return np.concatenate([self.rankings[n].features(exclude)[keep] for n in self.names], axis=1)

    def correct(self, exclude: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(rows used, (rows, strategies) bool): top-1 correctness with ``exclude`` removed
        from every candidate list and from the rows."""
        keep = self.rows != exclude if exclude is not None else np.ones(len(self.rows), bool)
        out = np.zeros((int(keep.sum()), len(self.names)), bool)
        for j, n in enumerate(self.names):
            b1, b2 = self.best[n]
            pick = b1.copy()
            if exclude is not None:
                pick = np.where(b1 == exclude, b2, b1)
            pick = pick[keep]
            ok = pick >= 0
            out[ok, j] = self.labels[pick[ok]] == self.labels[self.rows[keep][ok]]
        return self.rows[keep], out


def fit_selector(x: np.ndarray, y: np.ndarray, strategies: list[str], output: str = "weights",
                 c: float = 1.0, meta: dict | None = None) -> LearnedSelector:
    """One L2-regularised logistic regression per strategy on standardised signals."""
    from sklearn.linear_model import LogisticRegression

    nf = len(learned_features(strategies))
    if x.ndim != 2 or x.shape[1] != nf or len(x) != len(y):
        raise ConfigError(f"training data must be (n, {nf}) signals and (n, strategies) outcomes")
    if len(x) < MIN_TRAINING:
        raise ConfigError(f"too little training data: {len(x)} outcomes ({MIN_TRAINING} at least)")
    mean = x.mean(axis=0)
    scale = x.std(axis=0)
    scale[scale == 0] = 1.0
    z = (x - mean) / scale
    coef = np.zeros((len(strategies), x.shape[1]))
    intercept = np.zeros(len(strategies))
    for j in range(len(strategies)):
        yj = y[:, j].astype(int)
        if yj.min() == yj.max():  # always right or always wrong: a constant model
            intercept[j] = logit(float(yj.mean()))
            continue
        model = LogisticRegression(C=c, max_iter=1000).fit(z, yj)
        coef[j] = model.coef_[0]
        intercept[j] = model.intercept_[0]
    info = {"training_outcomes": int(len(x)),
            "accuracy_in_training": {s: float(y[:, j].mean()) for j, s in enumerate(strategies)}}
    info.update(meta or {})
    return LearnedSelector(list(strategies), mean, scale, coef, intercept, output, info)
