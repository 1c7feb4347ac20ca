"""Running a pipeline (cbr/pipeline.py) for one target over one candidate set.

Stages run in the pipeline's topological order. Each produces a ``StageOutput``: the case
positions it holds (a shortlist: the ones it kept), every held strategy's raw scores over them,
the stage's own ranking score (a shortlist's or a one-strategy rerank's: that strategy's raw
score; a combine's: the fused score) and the tiers below (the cases shortlists dropped, each
tier in the order its shortlist ranked them, the most recent shortlist's first).

Scoring goes through a ``Scorer``: a stage over the whole candidate set (scope ``library``), or
one after a shortlist with ``subset: mask``, asks for the strategy's scores against every case
(its prepared index) and keeps the candidates'; a stage after a shortlist with ``subset:
prepare`` asks for the shortlisted cases only, which a memory answers by ``prepare`` over just
those cases' representations when the strategy is ``decomposable`` (the same scores, for a
fraction of the comparisons), and otherwise by the full scores (no saving, and counted as
such). ``cost`` counts, per strategy, the cases scored.

>>> import numpy as np
>>> from cbr.pipeline import Pipeline
>>> p = Pipeline.parse([{"name": "mac", "kind": "shortlist", "strategy": "a", "k": 2},
...                     {"name": "fac", "kind": "rerank", "input": "mac", "strategies": ["b"]}],
...                    ["a", "b"])
>>> a, b = np.array([3.0, 2.0, 1.0, 0.0]), np.array([0.0, 1.0, 2.0, 3.0])
>>> r = run(p, np.arange(4), FixedScorer({"a": a, "b": b}))
>>> r.order.tolist(), r.cost
([1, 0, 2, 3], {'a': 4, 'b': 2})
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping, Protocol

import numpy as np

from cbr.config import CombineSpec
from cbr.fusion import fuse, weights_used
from cbr.pipeline import LIBRARY, CombineStage, Pipeline, RerankStage, ShortlistStage
from cbr.ranking import order as rank_order


class Scorer(Protocol):
    """One target's raw scores under a strategy: against every case (``full``, case order), or
    against the cases at ``positions`` only (``subset``, in that order). Both return
    (scores, cases scored)."""

    def full(self, name: str) -> tuple[np.ndarray, int]: ...

    def subset(self, name: str, positions: np.ndarray) -> tuple[np.ndarray, int]: ...


@dataclass
class FixedScorer:
    """A scorer over precomputed full score rows (tests, doctests): ``subset`` counts only the
    cases asked for."""

    rows: Mapping[str, np.ndarray]

    def full(self, name: str) -> tuple[np.ndarray, int]:
        return np.asarray(self.rows[name], dtype=np.float64), len(self.rows[name])

    def subset(self, name: str, positions: np.ndarray) -> tuple[np.ndarray, int]:
        return np.asarray(self.rows[name], dtype=np.float64)[positions], len(positions)


@dataclass
class FunctionScorer:
    """A scorer from two functions: ``full(name)`` and ``subset(name, positions)``."""

    full_fn: Callable[[str], tuple[np.ndarray, int]]
    subset_fn: Callable[[str, np.ndarray], tuple[np.ndarray, int]]

    def full(self, name: str) -> tuple[np.ndarray, int]:
        return self.full_fn(name)

    def subset(self, name: str, positions: np.ndarray) -> tuple[np.ndarray, int]:
        return self.subset_fn(name, positions)


@dataclass
class StageOutput:
    positions: np.ndarray                         # case positions held, in candidate order
    scores: dict[str, np.ndarray]                 # raw scores over ``positions``, per strategy
    score: np.ndarray | None                      # the stage's ranking score over ``positions``
    below: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)  # dropped tiers
    weights: dict[str, float] = field(default_factory=dict)


@dataclass
class StagedRanking:
    """Every candidate, best first: ``order`` (case positions) and ``score`` (the score the
    deciding stage gave it: the output's for the cases that reached it, the dropping
    shortlist's for the others); ``scores`` (strategy -> {position: raw score}, what was
    computed), ``weights`` (the output combine's), ``cost`` (strategy -> cases scored)."""

    order: np.ndarray
    score: np.ndarray
    reached: int                                  # how many of ``order`` reached the output
    scores: dict[str, dict[int, float]]
    weights: dict[str, float]
    cost: dict[str, int]


def _ranked(positions: np.ndarray, score: np.ndarray) -> np.ndarray:
    """Indices into ``positions``, best score first, ties in library order (cbr/ranking.py)."""
    return rank_order(score, positions)


def run(pipeline: Pipeline, candidates: np.ndarray, scorer: Scorer) -> StagedRanking:
    """The pipeline's ranking of ``candidates`` (case positions) for one target; every stage
    holds its cases in position order, so ties fall to library order as in ``retrieve``."""
    candidates = np.unique(np.asarray(candidates, dtype=np.int64))
    cost: dict[str, int] = {}
    full_rows: dict[str, np.ndarray] = {}
    seen: dict[str, dict[int, float]] = {}

    def score_by(name: str, positions: np.ndarray, scope: str, subset: str = "prepare") -> np.ndarray:
        if scope == LIBRARY or subset == "mask":
            if name not in full_rows:
                full_rows[name], n = scorer.full(name)
                cost[name] = cost.get(name, 0) + n
            s = full_rows[name][positions]
        elif name in full_rows:              # scored against every case already: no new work
            s = full_rows[name][positions]
        else:
            s, n = scorer.subset(name, positions)
            cost[name] = cost.get(name, 0) + n
        seen.setdefault(name, {}).update(zip(positions.tolist(), s.tolist()))
        return s

    done: dict[str, StageOutput] = {}
    for name in pipeline.order:
        stage = pipeline.stages[name]
        src = stage.inputs[0]
        base = StageOutput(candidates, {}, None) if src == LIBRARY else done[src]
        scope = LIBRARY if src == LIBRARY else pipeline.scope[src]
        if isinstance(stage, ShortlistStage):
            s = base.scores.get(stage.strategy)
            if s is None:
                s = score_by(stage.strategy, base.positions, scope, stage.subset)
            order = _ranked(base.positions, s)
            keep, drop = order[:stage.k], order[stage.k:]
            kept = np.sort(keep)           # candidate order, as every stage holds them
            below = ([(base.positions[drop], s[drop])] if len(drop) else []) + base.below
            done[name] = StageOutput(base.positions[kept], {stage.strategy: s[kept]}, s[kept], below)
        elif isinstance(stage, RerankStage):
            scores = dict(base.scores)
            for strategy in stage.strategies:
                if strategy not in scores:
                    scores[strategy] = score_by(strategy, base.positions, scope, stage.subset)
            score = scores[stage.strategies[0]] if len(stage.strategies) == 1 else None
            done[name] = StageOutput(base.positions, scores, score, base.below)
        else:
            assert isinstance(stage, CombineStage)
            scores = {}
            for source in stage.inputs:
                scores.update(done[source].scores)
            held = pipeline.held[name]
            scores = {n: scores[n] for n in held}
            spec = CombineSpec(stage.method, stage.strategy or held[0],
                               {k: float(v) for k, v in stage.weights.items()},
                               stage.normalise, stage.rrf_k)
            fused = fuse(scores, spec) if len(base.positions) else np.zeros(0)
            done[name] = StageOutput(base.positions, scores, fused, base.below,
                                     weights_used(list(held), spec))
    out = done[pipeline.output]
    score = out.score if out.score is not None else out.scores[pipeline.held[pipeline.output][0]]
    first = _ranked(out.positions, score)
    order = [out.positions[first]]
    final = [score[first]]
    for positions, s in out.below:
        tier = _ranked(positions, s)
        order.append(positions[tier])
        final.append(s[tier])
    weights = out.weights or {n: 1.0 for n in pipeline.held[pipeline.output][:1]}
    return StagedRanking(np.concatenate(order), np.concatenate(final).astype(np.float64),
                         len(first), seen, weights, cost)
