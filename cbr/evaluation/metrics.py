"""Outcomes of retrievals and their summaries: top-1, Wilson interval, top-3, MRR, confusion.

A summary of no targets has ``None`` for every rate (printed "n/a"), never 0.

>>> lo, hi = wilson(9, 10)
>>> round(lo, 3), round(hi, 3)
(0.596, 0.982)
"""

from __future__ import annotations

from collections import Counter, defaultdict
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from cbr.evaluation.protocol import Protocol
from cbr.ranking import order


def wilson(correct: int, n: int, confidence: float = 0.95) -> tuple[float, float] | None:
    """Wilson score interval of a proportion (scipy's ``binomtest(...).proportion_ci``); None
    for no trials."""
    if n == 0:
        return None
    from scipy.stats import binomtest     # here, not at the top: scipy.stats costs every command 1 s

    ci = binomtest(int(correct), int(n)).proportion_ci(confidence_level=confidence, method="wilson")
    return float(ci.low), float(ci.high)


@dataclass
class Outcome:
    """One target's retrieval under one strategy."""

    target: str
    retrieved: str
    correct: bool
    first_correct_rank: int | None   # rank of the first candidate with the right label
    true_label: str
    retrieved_label: str
    score: float | None = None       # the strategy's score of the retrieved case (an ensemble's: fused)
    weights: dict[str, float] | None = None   # an ensemble's weight of each strategy for this target
    abstained: bool = False          # the memory would have answered "abstained" (cbr/evaluation/abstention.py)


@dataclass
class StrategyResult:
    """One column of the results: a single ``strategy``, an ``ensemble`` (a combination of
    strategies) or the ``oracle`` (right when any single strategy is)."""

    strategy: str
    outcomes: list[Outcome]
    kind: str = "strategy"
    #: what one target's retrieval cost, when measured: ``ms`` (mean wall time of the similarity
    #: computations per target) and ``scored`` (strategy -> mean cases scored per target)
    cost: dict[str, Any] | None = None

    def summary(self) -> dict[str, Any]:
        n = len(self.outcomes)
        correct = sum(o.correct for o in self.outcomes)
        top3 = sum(o.first_correct_rank is not None and o.first_correct_rank <= 3 for o in self.outcomes)
        mrr = sum(1.0 / o.first_correct_rank for o in self.outcomes if o.first_correct_rank) / n if n else 0.0
        per_label: dict[str, dict[str, Any]] = {}
        by_label = defaultdict(list)
        for o in self.outcomes:
            by_label[o.true_label].append(o.correct)
        for label, flags in sorted(by_label.items()):
            per_label[label] = {"accuracy": sum(flags) / len(flags), "correct": sum(flags), "targets": len(flags)}
        confusion: dict[str, dict[str, int]] = {}
        for (t, r), k in sorted(Counter((o.true_label, o.retrieved_label) for o in self.outcomes).items()):
            confusion.setdefault(t, {})[r] = k
        interval = wilson(correct, n)
        answered = [o for o in self.outcomes if not o.abstained]
        right = sum(o.correct for o in answered)
        return {"strategy": self.strategy, "kind": self.kind, "accuracy": correct / n if n else None, "correct": correct,
                "targets": n, "wilson95": list(interval) if interval else None,
                # what retrieve delivers: the share answered, and top-1 on those (None: none answered)
                "coverage": len(answered) / n if n else None,
                "answered_accuracy": right / len(answered) if answered else None,
                "top3": top3 / n if n else None, "mrr": mrr if n else None,
                "per_label": per_label, "confusion": confusion} | \
            ({"cost": self.cost} if self.cost is not None else {})


@dataclass
class ProtocolResult:
    protocol: Protocol
    library: str
    results: list[StrategyResult]
    skipped: list[str] = field(default_factory=list)   # targets with an empty library
    #: expected top-1 accuracy of a uniformly random candidate: the mean over targets of the
    #: share of its candidates that carry its label (None: no target)
    chance: float | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"library": self.library, "protocol": self.protocol.to_dict(),
                "results": [r.summary() for r in self.results],
                "retrievals": [{"target": o.target, "strategy": r.strategy, "retrieved": o.retrieved,
                                "correct": o.correct, "score": o.score, "abstained": o.abstained}
                               | ({"weights": o.weights} if o.weights is not None else {})
                               for r in self.results for o in r.outcomes],
                "skipped_targets": self.skipped, "chance": self.chance}


def rank_outcome(scores: np.ndarray, candidates: np.ndarray, labels: np.ndarray, target: int,
                 ids: Sequence[str]) -> Outcome:
    """Rank candidates by score (the one rule of cbr/ranking.py) and describe the result."""
    at = order(scores, candidates)
    return ordered_outcome(np.asarray(candidates)[at], np.asarray(scores)[at], labels, target, ids)


def ordered_outcome(order: np.ndarray, score: np.ndarray, labels: np.ndarray, target: int,
                    ids: Sequence[str]) -> Outcome:
    """The outcome of a ranking given as case positions best first (``order``) and their scores."""
    hits = np.nonzero(labels[order] == labels[target])[0]
    best = int(order[0])
    return Outcome(ids[target], ids[best], bool(labels[best] == labels[target]),
                   int(hits[0]) + 1 if len(hits) else None, str(labels[target]), str(labels[best]),
                   float(score[0]))


def evaluation_rows(results: Sequence[ProtocolResult]) -> tuple[list[dict], list[dict]]:
    """The results of an evaluation as `vcbr evaluate --json` writes them: one row per protocol
    and column (its summary, with ``protocol`` naming the protocol: a long table, one
    ``pandas.DataFrame(rows)`` away) and, per protocol, the rest of ``ProtocolResult.to_dict``
    (library, protocol, retrievals, skipped targets, chance)."""
    rows, protocols = [], []
    for pr in results:
        d = pr.to_dict()
        rows += [{"protocol": pr.protocol.name, **s} for s in d.pop("results")]
        protocols.append(d)
    return rows, protocols


def protocol_rows(doc: dict) -> list[dict]:
    """``ProtocolResult.to_dict`` of each protocol again, from a `vcbr evaluate --json` document."""
    by: dict[str, list[dict]] = defaultdict(list)
    for r in doc["results"]:
        by[r["protocol"]].append({k: v for k, v in r.items() if k != "protocol"})
    return [{**p, "results": by[p["protocol"]["name"]]} for p in doc["protocols"]]
