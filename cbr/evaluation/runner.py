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

import time
from dataclasses import replace
from typing import Callable, Mapping, Sequence

import numpy as np
from tqdm import tqdm

from cbr.errors import ConfigError, InputError
from cbr.evaluation.abstention import LeaveOneOutAbstention
from cbr.evaluation.metrics import (Outcome, ProtocolResult, StrategyResult, ordered_outcome,
                                    rank_outcome)
from cbr.evaluation.camera import Camera
from cbr.evaluation.protocol import Protocol, value
from cbr.pipeline import LIBRARY
from cbr.ranking import rank
from cbr.staged import FunctionScorer, run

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


def score_matrices(memory, names: Sequence[str],
                   timings: dict[str, np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """Every case as a target against every case, per strategy: (N, N) raw scores. With
    ``timings``, each strategy's seconds per target (row) are put there too."""
    out = {}
    for name in names:
        reps = memory.representations(name)
        if reps:                       # the index is built (or loaded) before any row is timed
            memory.similarity(name, reps[0])
        rows, seconds = [], []
        for r in tqdm(reps, desc=f"compare {name}", unit="target", disable=not memory.show_progress):
            t0 = time.perf_counter()
            rows.append(memory.similarity(name, r))
            seconds.append(time.perf_counter() - t0)
        out[name] = np.vstack(rows) if rows else np.zeros((0, 0))
        if timings is not None:
            timings[name] = np.array(seconds)
    return out


def _cost(names: Sequence[str], targets: Sequence[int], n_cases: int,
          timings: Mapping[str, np.ndarray] | None) -> dict | None:
    """The cost of retrieving each target by ``names`` scored against every case."""
    if not timings or not targets or any(n not in timings for n in names):
        return None
    ms = 1000.0 * sum(float(np.mean(timings[n][list(targets)])) for n in names)
    return {"ms": ms, "scored": {n: float(n_cases) for n in names}}


def evaluate(memory, protocols: Sequence[Protocol], strategies: Sequence[str] | None = None,
             ensemble: bool = True, matrices: dict[str, np.ndarray] | None = None,
             weights_fn: WeightsFn | None = None,
             timings: Mapping[str, np.ndarray] | None = None,
             weights_for: Callable[..., WeightsFn | None] | None = None) -> list[ProtocolResult]:
    """Evaluate each strategy (and the config's combination) under each protocol.

    ``weights_fn(protocol, target_index, candidate_indices) -> weights or None`` supplies
    per-target ensemble weights (the meta-selector); by default the config's combination is used.
    ``timings`` (from ``score_matrices``) give each column its cost (clean protocols).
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
                                         weights_for(memory, matrices), timings))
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
                  matrices: Mapping[str, np.ndarray], weights_fn: WeightsFn | None,
                  timings: Mapping[str, np.ndarray] | None = None) -> ProtocolResult:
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
    skipped, chance = [], []
    spec = getattr(memory.config, "abstain", None)
    abstention = LeaveOneOutAbstention(spec, matrices, names) if spec is not None else None
    for row, t in enumerate(targets):
        cand = np.nonzero(mask[row])[0]
        if len(cand) == 0:
            skipped.append(ids[t])
            continue
        chance.append(float(np.mean(labels[cand] == labels[t])))
        verdict = abstention.verdict(int(t), cand) if abstention is not None else None
        first = {n: len(per[n]) for n in per}
        sub = {n: matrices[n][t, cand] for n in names}
        for n in names:
            per[n].append(rank_outcome(sub[n], cand, labels, t, ids))
        if ENSEMBLE in per:
            weights = weights_fn(protocol, t, cand) if weights_fn else None
            ranked = rank(sub, cand, memory.config.combine, weights)   # as ``retrieve`` ranks
            outcome = ordered_outcome(ranked.positions, ranked.score, labels, t, ids)
            outcome.weights = ranked.weights
            per[ENSEMBLE].append(outcome)
        if ORACLE in per:  # right if any single strategy's top-1 is right: the bound of selection
            singles = [per[n][-1] for n in names]
            per[ORACLE].append(next((o for o in singles if o.correct), singles[0]))
        if verdict is not None and verdict.abstained:    # the memory answers no column for it
            for n in per:
                per[n][first[n]:] = [replace(o, abstained=True) for o in per[n][first[n]:]]
    kinds = {ENSEMBLE: "ensemble", ORACLE: "oracle"}
    done = [int(t) for t in targets if ids[t] not in skipped]
    costs = {n: _cost([n], done, len(cases), timings) for n in names}
    costs[ENSEMBLE] = _cost(names, done, len(cases), timings)
    return ProtocolResult(protocol, memory.name,
                          [StrategyResult(n, o, kinds.get(n, "strategy"), costs.get(n))
                           for n, o in per.items()], skipped,
                          float(np.mean(chance)) if chance else None)


def evaluate_memory(memory, protocols: Sequence[Protocol], strategies: Sequence[str] | None = None,
                    ensemble: bool = True, matrices: dict[str, np.ndarray] | None = None,
                    timings: dict[str, np.ndarray] | None = None) -> list[ProtocolResult]:
    """``evaluate`` with the memory's own combination: when the config combines by a selector,
    the selector's ``evaluation_weights`` (nested for a learned one) give the per-target weights;
    when it declares a pipeline, ``evaluate_staged`` runs it for every target."""
    if memory.config.pipeline is not None:
        if strategies and list(strategies) != list(memory.strategies):
            raise ConfigError(f"{memory.config.source or 'the config'} runs a pipeline: its "
                              "strategies cannot be evaluated apart from it")
        return evaluate_staged(memory, protocols)
    names = list(strategies or memory.strategies)
    memory.encode_all(names)
    if matrices is None:
        timings = {} if timings is None else timings
        matrices = score_matrices(memory, names, timings)
    weights_for = None
    if memory.config.combine.method == "selector" and ensemble and len(names) > 1:
        built: dict[int, WeightsFn] = {}

        def weights_for(view, mats):   # one nested selector per camera (and one for clean)
            if id(view) not in built:
                built[id(view)] = memory.selector.evaluation_weights(view, mats, names)
            return built[id(view)]
    return evaluate(memory, protocols, names, ensemble=ensemble, matrices=matrices,
                    timings=timings, weights_for=weights_for)


def evaluate_staged(memory, protocols: Sequence[Protocol]) -> list[ProtocolResult]:
    """A pipeline config (cbr/pipeline.py) under each protocol, run as ``retrieve`` runs it.

    Per protocol and target the pipeline ranks that target's own candidates (the protocol's
    library, the target never among them): its shortlist is computed for that target over
    those candidates, and the stages after it score the shortlisted cases only
    (``Retriever.similarity_at``). A strategy scored against every case (a stage over the
    ``library``) is computed once per target and reused across protocols, its time counted in
    each; it is also reported alone, as a column. The ``ensemble`` column is the pipeline,
    with its cost: wall time of the scoring per target and the cases each strategy scored.
    """
    if not memory.cases:
        raise InputError(f"the case memory {memory.name} is empty: nothing to evaluate")
    pipeline = memory.config.pipeline
    names = pipeline.strategies
    memory.encode_all(names)
    reps = {n: memory.representations(n) for n in names}
    for name in names:                       # indexes built (or loaded) before anything is timed
        memory.similarity(name, reps[name][0])
    full: dict[tuple[int, str], tuple[np.ndarray, float]] = {}

    def full_row(t: int, name: str) -> tuple[np.ndarray, float]:
        if (t, name) not in full:
            t0 = time.perf_counter()
            row = memory.similarity(name, reps[name][t])
            full[(t, name)] = (row, time.perf_counter() - t0)
        return full[(t, name)]

    cases, ids = memory.cases, [c.id for c in memory.cases]
    n = len(cases)
    results = []
    for protocol in protocols:
        labels = np.array([str(value(c, protocol.label_field)) for c in cases], dtype=object)
        targets = protocol.target_indices(cases)
        mask = protocol.candidate_mask(cases, targets)
        singles = [s for s in names if _scored_whole(pipeline, s)]
        per: dict[str, list[Outcome]] = {s: [] for s in singles}
        per[ENSEMBLE] = []
        spent: list[float] = []
        scored: dict[str, list[int]] = {s: [] for s in names}
        skipped = []
        for row, t in enumerate(tqdm(targets, desc=f"staged {protocol.name}", unit="target",
                                     disable=not memory.show_progress)):
            t = int(t)
            cand = np.nonzero(mask[row])[0]
            if len(cand) == 0:
                skipped.append(ids[t])
                continue
            reused = [0.0, 0.0]          # seconds inside full_row now, seconds it first took

            def full_fn(name: str, t: int = t) -> tuple[np.ndarray, int]:
                t0 = time.perf_counter()
                row_, seconds = full_row(t, name)
                reused[0] += time.perf_counter() - t0
                reused[1] += seconds
                return row_, n

            scorer = FunctionScorer(full_fn, lambda name, pos, t=t:
                                    memory.retriever.similarity_at(name, reps[name][t], pos))
            t0 = time.perf_counter()
            ranking = run(pipeline, cand, scorer)
            spent.append(time.perf_counter() - t0 - reused[0] + reused[1])
            for s in names:
                scored[s].append(ranking.cost.get(s, 0))
            per[ENSEMBLE].append(ordered_outcome(ranking.order, ranking.score, labels, t, ids))
            for s in singles:
                per[s].append(rank_outcome(full_row(t, s)[0][cand], cand, labels, t, ids))
        done = [int(t) for t in targets if ids[t] not in skipped]
        columns = []
        for s in singles:
            cost = {"ms": 1000.0 * float(np.mean([full_row(t, s)[1] for t in done])),
                    "scored": {s: float(n)}} if done else None
            columns.append(StrategyResult(s, per[s], "strategy", cost))
        cost = {"ms": 1000.0 * float(np.mean(spent)),
                "scored": {s: float(np.mean(v)) for s, v in scored.items()}} if spent else None
        columns.append(StrategyResult(ENSEMBLE, per[ENSEMBLE], "ensemble", cost))
        results.append(ProtocolResult(protocol, memory.name, columns, skipped))
    return results


def _scored_whole(pipeline, strategy: str) -> bool:
    """Whether some stage over the whole candidate set scores by ``strategy``."""
    return any(strategy in stage.strategies and LIBRARY in stage.inputs
               for stage in pipeline.stages.values())


def compare_combinations(memory, results: list[ProtocolResult], others: Mapping[str, object],
                         strategies: Sequence[str] | None = None,
                         matrices: dict[str, np.ndarray] | None = None,
                         timings: dict[str, np.ndarray] | None = None) -> list[ProtocolResult]:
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
        shared = same and matrices and other.config.pipeline is None
        extra = evaluate_memory(other, [pr.protocol for pr in results],
                                names if other.config.pipeline is None else None,
                                matrices=matrices if shared else None,
                                timings=timings if shared else None)
        for pr, ex in zip(results, extra):
            # over one strategy a combination is that strategy's ranking: no ensemble column
            column = next((r for r in ex.results if r.strategy == ENSEMBLE), ex.results[0])
            at = next((i for i, r in enumerate(pr.results) if r.kind == "oracle"), len(pr.results))
            pr.results.insert(at, StrategyResult(label, column.outcomes, "ensemble", column.cost))
    return results
