"""Leave-one-out evaluation: every strategy (and the config's combination) under each protocol.

Each case is encoded once per strategy configuration (the memory's cache) and one score matrix
per strategy (every case as a target against every case) is computed once; every protocol is
then a selection of columns, so a full evaluation is O(N^2) cheap comparisons.

A protocol with a ``camera`` (cbr/evaluation/camera.py) replaces each of its targets' rows by
the scores of that target's copy through the camera against the clean cases; its candidates are
the clean protocol's (the target's original excluded, as the target always is), and a selector
sees the copies (``CameraView``): their image signals, their rankings, their outcomes when it is
trained nested.
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np
from tqdm import tqdm

from cbr.errors import ConfigError, InputError
from cbr.evaluation.metrics import Outcome, ProtocolResult, StrategyResult, rank_outcome
from cbr.evaluation.camera import Camera
from cbr.evaluation.protocol import Protocol, value
from cbr.fusion import fuse, weights_used

ENSEMBLE = "ensemble"
ORACLE = "oracle"
WeightsFn = Callable[[Protocol, int, np.ndarray], "dict[str, float] | None"]


class CameraView:
    """The memory as a camera protocol sees it: ``cases`` holds, at each target's position, the
    target's copy through the camera (id suffixed ``@camera``, encoded and cached as a target);
    everything else (the clean cases' representations, indexes, config) is the memory's."""

    def __init__(self, memory, camera: Camera, targets: Sequence[int]):
        self._memory = memory
        self.camera = camera
        cases = list(memory.cases)
        for t in targets:
            cases[int(t)] = camera.demonstration(memory.cases[int(t)])
        self.cases = cases
        self.targets = np.array(sorted({int(t) for t in targets}), dtype=np.int64)

    def __getattr__(self, name):
        return getattr(self._memory, name)

    def matrices(self, names: Sequence[str], clean: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """The clean score matrices with every target's row scored from its camera copy."""
        out = {}
        copies = [self.cases[t] for t in self.targets]
        for name in names:
            m = np.array(clean[name], dtype=np.float64, copy=True)
            reps = self._memory.cached_encode(self._memory.strategies[name], copies)
            for t, rep in zip(self.targets, reps):
                m[t] = self._memory.similarity(name, rep)
            out[name] = m
        return out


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
             weights_fn: WeightsFn | None = None,
             weights_for: Callable[..., WeightsFn | None] | None = None) -> list[ProtocolResult]:
    """Evaluate each strategy (and the config's combination) under each protocol.

    ``weights_fn(protocol, target_index, candidate_indices) -> weights or None`` supplies
    per-target ensemble weights (the meta-selector); by default the config's combination is used.
    ``weights_for(view, matrices)`` instead builds one per camera (a protocol with a ``camera``
    is evaluated on its ``CameraView``; ``weights_fn`` then applies to clean protocols only).
    """
    if not memory.cases:
        raise InputError(f"the case memory {memory.name} is empty: nothing to evaluate")
    names = list(strategies or memory.strategies)
    memory.encode_all(names)
    matrices = matrices or score_matrices(memory, names)
    results = []
    views: dict[Camera, tuple] = {}
    for protocol in protocols:
        if protocol.camera is None:
            results.append(_evaluate_one(memory, protocol, names, ensemble, matrices,
                                         weights_fn if weights_for is None else
                                         weights_for(memory, matrices)))
            continue
        if protocol.camera not in views:
            targets = sorted({int(t) for p in protocols if p.camera == protocol.camera
                              for t in p.target_indices(memory.cases)})
            view = CameraView(memory, protocol.camera, targets)
            mats = view.matrices(names, matrices)
            views[protocol.camera] = (view, mats, weights_for(view, mats) if weights_for else None)
        view, mats, wfn = views[protocol.camera]
        results.append(_evaluate_one(view, protocol, names, ensemble, mats, wfn))
    return results


def _evaluate_one(memory, protocol: Protocol, names: Sequence[str], ensemble: bool,
                  matrices: Mapping[str, np.ndarray], weights_fn: WeightsFn | None) -> ProtocolResult:
    cases = memory.cases
    ids = [c.id for c in cases]
    labels = np.array([str(value(c, protocol.label_field)) for c in cases], dtype=object)
    targets = protocol.target_indices(cases)
    mask = protocol.candidate_mask(cases, targets)
    per: dict[str, list[Outcome]] = {n: [] for n in names}
    if ensemble and len(names) > 1:
        per[ENSEMBLE] = []
    if len(names) > 1:
        per[ORACLE] = []
    skipped = []
    for row, t in enumerate(targets):
        cand = np.nonzero(mask[row])[0]
        if len(cand) == 0:
            skipped.append(ids[t])
            continue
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
    return ProtocolResult(protocol, memory.name, [StrategyResult(n, o, kinds.get(n, "strategy"))
                                                  for n, o in per.items()], skipped)


def evaluate_memory(memory, protocols: Sequence[Protocol], strategies: Sequence[str] | None = None,
                    ensemble: bool = True, matrices: dict[str, np.ndarray] | None = None
                    ) -> list[ProtocolResult]:
    """``evaluate`` with the memory's own combination: when the config combines by a selector,
    the selector's ``evaluation_weights`` (nested for a learned one) give the per-target weights."""
    names = list(strategies or memory.strategies)
    memory.encode_all(names)
    matrices = matrices or score_matrices(memory, names)
    weights_for = None
    if memory.config.combine.method == "selector" and ensemble and len(names) > 1:
        built: dict[int, WeightsFn] = {}

        def weights_for(view, mats):   # one nested selector per camera (and one for clean)
            if id(view) not in built:
                built[id(view)] = memory.selector.evaluation_weights(view, mats, names)
            return built[id(view)]
    return evaluate(memory, protocols, names, ensemble=ensemble, matrices=matrices,
                    weights_for=weights_for)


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
