"""Leave-one-out evaluation: every strategy (and the config's combination) under each protocol.

Each case is encoded once per strategy configuration (the memory's cache) and one score matrix
per strategy (every case as a target against every case) is computed once; every protocol is
then a selection of columns, so a full evaluation is O(N^2) cheap comparisons.
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np
from tqdm import tqdm

from cbr.errors import ConfigError, InputError
from cbr.evaluation.metrics import Outcome, ProtocolResult, StrategyResult, rank_outcome
from cbr.evaluation.protocol import Protocol, value
from cbr.fusion import fuse, weights_used

ENSEMBLE = "ensemble"
ORACLE = "oracle"
WeightsFn = Callable[[Protocol, int, np.ndarray], "dict[str, float] | None"]


def score_matrices(memory, names: Sequence[str]) -> dict[str, np.ndarray]:
    """Every case as a target against every case, per strategy: (N, N) raw scores."""
    out = {}
    for name in names:
        reps = memory.representations(name)
        rows = [memory.similarity(name, r)
                for r in tqdm(reps, desc=f"compare {name}", unit="target",
                              disable=not memory.show_progress)]
        out[name] = np.vstack(rows) if rows else np.zeros((0, 0))
    return out


def evaluate(memory, protocols: Sequence[Protocol], strategies: Sequence[str] | None = None,
             ensemble: bool = True, matrices: dict[str, np.ndarray] | None = None,
             weights_fn: WeightsFn | None = None) -> list[ProtocolResult]:
    """Evaluate each strategy (and the config's combination) under each protocol.

    ``weights_fn(protocol, target_index, candidate_indices) -> weights or None`` supplies
    per-target ensemble weights (the meta-selector); by default the config's combination is used.
    """
    if not memory.cases:
        raise InputError(f"the case memory {memory.name} is empty: nothing to evaluate")
    names = list(strategies or memory.strategies)
    memory.encode_all(names)
    matrices = matrices or score_matrices(memory, names)
    cases = memory.cases
    ids = [c.id for c in cases]
    results = []
    for protocol in protocols:
        labels = np.array([str(value(c, protocol.label_field)) for c in cases], dtype=object)
        targets = protocol.target_indices(cases)
        mask = protocol.candidate_mask(cases, targets)
        per: dict[str, list[Outcome]] = {n: [] for n in names}
        if ensemble and len(names) > 1:
            per[ENSEMBLE] = []
        if len(names) > 1:
            per[ORACLE] = []
        skipped, chance = [], []
        for row, t in enumerate(targets):
            cand = np.nonzero(mask[row])[0]
            if len(cand) == 0:
                skipped.append(ids[t])
                continue
            chance.append(float(np.mean(labels[cand] == labels[t])))
            sub = {n: matrices[n][t, cand] for n in names}
            for n in names:
                per[n].append(rank_outcome(sub[n], cand, labels, t, ids))
            if ENSEMBLE in per:
                weights = weights_fn(protocol, t, cand) if weights_fn else None
                fused = fuse(sub, memory.config.combine, weights)
                outcome = rank_outcome(fused, cand, labels, t, ids)
                outcome.weights = weights_used(names, memory.config.combine, weights)
                per[ENSEMBLE].append(outcome)
            if ORACLE in per:  # right if any single strategy's top-1 is right: the bound of selection
                singles = [per[n][-1] for n in names]
                per[ORACLE].append(next((o for o in singles if o.correct), singles[0]))
        kinds = {ENSEMBLE: "ensemble", ORACLE: "oracle"}
        results.append(ProtocolResult(protocol, memory.name,
                                      [StrategyResult(n, o, kinds.get(n, "strategy"))
                                       for n, o in per.items()], skipped,
                                      float(np.mean(chance)) if chance else None))
    return results


def evaluate_memory(memory, protocols: Sequence[Protocol], strategies: Sequence[str] | None = None,
                    ensemble: bool = True, matrices: dict[str, np.ndarray] | None = None
                    ) -> list[ProtocolResult]:
    """``evaluate`` with the memory's own combination: when the config combines by a selector,
    the selector's ``evaluation_weights`` (nested for a learned one) give the per-target weights."""
    names = list(strategies or memory.strategies)
    memory.encode_all(names)
    matrices = matrices or score_matrices(memory, names)
    weights_fn = None
    if memory.config.combine.method == "selector" and ensemble and len(names) > 1:
        weights_fn = memory.selector.evaluation_weights(memory, matrices, names)
    return evaluate(memory, protocols, names, ensemble=ensemble, matrices=matrices,
                    weights_fn=weights_fn)


def compare_combinations(memory, results: list[ProtocolResult], others: Mapping[str, object],
                         strategies: Sequence[str] | None = None,
                         matrices: dict[str, np.ndarray] | None = None) -> list[ProtocolResult]:
    """Add, per protocol, the ensemble of each memory in ``others`` (the same library opened
    with another config) as a column named by its key, before the oracle. Score matrices are
    shared when a config's strategies have the same parameters as ``memory``'s."""
    names = list(strategies or memory.strategies)
    for label, other in others.items():
        missing = [n for n in names if n not in other.strategies]
        if missing:
            raise ConfigError(f"{label}: strategy {missing[0]!r} is not in that config; it has "
                              f"{', '.join(other.strategies)}")
        same = all(type(other.strategies[n]) is type(memory.strategies[n]) and
                   other.strategies[n].get_params() == memory.strategies[n].get_params() for n in names)
        extra = evaluate_memory(other, [pr.protocol for pr in results], names,
                                matrices=matrices if same and matrices else None)
        for pr, ex in zip(results, extra):
            column = next(r for r in ex.results if r.strategy == ENSEMBLE)
            at = next((i for i, r in enumerate(pr.results) if r.kind == "oracle"), len(pr.results))
            pr.results.insert(at, StrategyResult(label, column.outcomes, "ensemble"))
    return results
