"""Retriever: the retrieve phase over a case set, from each strategy's prepared index.

One job: score a target against the cases and rank them. It keeps, per strategy, the prepared
index (cbr/segments.py, saved in ``.vcbr-index/``) and the abstention calibration
(cbr/novelty.py), reads representations from the cache (cbr/representations.py) and positions
and digests from the case set (cbr/caseset.py), asks the config's selector for per-target
weights (handing it the cache, the narrow ``SignalSource``), ranks by cbr/ranking.py (flat) or
runs the config's pipeline (cbr/staged.py), and judges abstention. It calls nothing above it.
"""

from __future__ import annotations

import hashlib
import json
import logging
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np
from tqdm import tqdm

from cbr.case import Demonstration
from cbr.confidence import Confidence, label_margin, load_samples, save_samples
from cbr.caseset import CaseSet
from cbr.config import CombineSpec, Config
from cbr.errors import InputError
from cbr.novelty import Calibration, judge
from cbr.protocols import Representation, Selector, index_variant
from cbr.ranking import order, rank
from cbr.representations import RepresentationCache
from cbr.retrieval import Candidate, Retrieval
from cbr.segments import StrategyIndex
from cbr.staged import FunctionScorer
from cbr.staged import run as run_pipeline

log = logging.getLogger(__name__)
#: the confidence calibration retrieves at most this many of the library's cases, and needs this many
CONFIDENCE_SAMPLE = 100
CONFIDENCE_MIN_CASES = 10


class Retriever:
    """Scores and ranks targets against ``cases`` with the config's strategies."""

    def __init__(self, config: Config, cases: CaseSet, reps: RepresentationCache,
                 folder: Path | None = None, selector: Selector | None = None,
                 show_progress: bool = True):
        self.config, self.cases, self.reps = config, cases, reps
        self.strategies = reps.strategies
        self.show_progress = show_progress
        self._selector = selector
        self.folder = folder
        self.indexes = {n: StrategyIndex(s, folder) for n, s in self.strategies.items()}
        self.calibrations = {n: Calibration(n, idx.key, folder) for n, idx in self.indexes.items()}
        self._noted = ""            # the abstention note last logged (cbr/novelty.py)
        self._confidence: Confidence | None = None       # fitted on first use (cbr/confidence.py)

    @property
    def selector(self) -> Selector | None:
        """The selector handed over, else the config's (built on first use)."""
        if self._selector is None and self.config.selector:
            self._selector = self.config.build_selector()
            attach = getattr(self._selector, "attach", None)     # optional (cbr/protocols.py)
            if attach is not None:   # the library's folder (as a command takes it), else its name
                where = str(self.folder.parent) if self.folder is not None else self.cases.name
                attach(where, self.cases.digests())
        return self._selector

    # -- scores -----------------------------------------------------------------------------
    def _fetch(self, name: str):
        return lambda positions: self.reps.lazy(name, positions)

    def prepared(self, name: str) -> Any:
        """The strategy's index over all case representations, as one object."""
        self.reps.strategy(name)
        return self.indexes[name].prepared(self.cases.digests(), self._fetch(name))

    def prepare_all(self, names: Iterable[str] | None = None) -> None:
        """Bring every strategy's index and abstention calibration up to the current cases."""
        for name in names or self.strategies:
            self.reps.strategy(name)
            self.indexes[name].update(self.cases.digests(), self._fetch(name))
            if self.config.abstain is not None:
                self.calibration(name)

    def compact(self, names: Iterable[str] | None = None) -> bool:
        """The segment merges and rebuilds that writes left for later (cbr/segments.py
        ``compact``), saved; whether anything changed. Scores do not change, except where a
        first segment is prepared again with its classes (a sampled index)."""
        changed = False
        for name in names or self.strategies:
            self.reps.strategy(name)
            changed |= self.indexes[name].compact(self.cases.digests(), self._fetch(name))
        return changed

    def similarity(self, name: str, representation: Representation) -> np.ndarray:
        """One strategy's scores of a representation against every case, in case order."""
        self.reps.strategy(name)
        return self.indexes[name].scores(representation, self.cases.digests(), self._fetch(name))

    def similarity_at(self, name: str, representation: Representation,
                      positions: Sequence[int] | np.ndarray) -> tuple[np.ndarray, int]:
        """One strategy's scores against the cases at ``positions`` only, in that order, and how
        many cases were scored to get them. A ``decomposable`` strategy prepares just those
        cases' representations; any other is scored against every case."""
        strategy = self.reps.strategy(name)
        pos = np.asarray(positions, dtype=np.int64)
        if not strategy.decomposable or len(pos) == len(self.cases):
            return self.similarity(name, representation)[pos], len(self.cases)
        at = np.argsort(pos, kind="stable")
        prepared = strategy.prepare(self.reps.at(name, pos[at].tolist()))
        s = np.asarray(strategy.similarity(representation, prepared), dtype=np.float64)
        if s.shape != (len(pos),) or not np.isfinite(s).all():
            raise InputError(f"strategy {name}: scores of shape {s.shape} for {len(pos)} cases, "
                             "or NaN/infinite ones; its representations may be damaged")
        out = np.empty(len(pos))
        out[at] = s
        return out, len(pos)

    def scores(self, reps: Mapping[str, Representation]) -> dict[str, np.ndarray]:
        """Each strategy's raw scores of a target's representations against every case."""
        return {name: self.similarity(name, rep) for name, rep in reps.items()}

    # -- abstention -------------------------------------------------------------------------
    def calibration(self, name: str) -> np.ndarray:
        """The cases' best scores against the other cases under one strategy (cbr/novelty.py;
        at most ``abstain.calibration_cases`` of them); computed once per case, saved."""
        bar = None

        def progress(n: int) -> None:
            nonlocal bar
            bar = tqdm(total=n, desc=f"calibrate {name}", unit="case", leave=True,
                       disable=not (self.show_progress and n > 1))

        def nearest(i: int) -> float:
            s = self.similarity(name, self.reps.lazy(name, [i])[0]).copy()
            s[i] = -np.inf
            if bar is not None:
                bar.update(1)
            return float(s.max()) if len(s) > 1 else float("nan")

        limit = self.config.abstain.calibration_cases if self.config.abstain is not None else None
        variant = index_variant(self.strategies[name], len(self.cases))
        out = self.calibrations[name].scores(self.cases.digests(), nearest, progress, limit, variant)
        if bar is not None:
            bar.close()
        return out[np.isfinite(out)]

    def calibrate(self, demonstration: Demonstration) -> None:
        """A demonstration's representations (cached as a target's) and, with abstention on,
        its calibration score ahead of its retain (its best score now, each strategy scored on
        the thread that encoded it)."""
        score = self.similarity if self.config.abstain is not None and len(self.cases) else None
        done = self.reps.encode_target_then(demonstration, list(self.strategies), score)
        if score is not None:
            for name, (_, s) in done.items():
                self.calibrations[name].put(demonstration.digest(), float(np.max(s)))

    def judge(self, retrieval: Retrieval, best: dict[str, float], names: Sequence[str]) -> Retrieval:
        """Set the abstention verdict from each strategy's best score (config ``abstain``)."""
        spec = self.config.abstain
        if spec is not None and best:
            voters = [n for n in (spec.strategies or names) if n in best]
            verdict = judge({n: best[n] for n in voters},
                            {n: self.calibration(n) for n in voters}, spec)
            retrieval.abstained, retrieval.abstain_reason = verdict.abstained, verdict.reason
            retrieval.novelty = verdict.novelty
            if verdict.note and verdict.note != self._noted:
                self._noted = verdict.note        # said once per memory, not per retrieval
                log.warning("%s; raise abstain.alpha, or grow the library, to abstain (cbr/novelty.py)",
                            verdict.note)
        return retrieval

    # -- ranking ----------------------------------------------------------------------------
    def weights_for(self, target: Demonstration, scores: Mapping[str, np.ndarray],
                    candidates: np.ndarray) -> tuple[dict[str, float] | None, dict[str, float]]:
        """Per-target strategy weights from the selector (None: the config's weights), given
        every strategy's scores over the candidates (case positions ``candidates``)."""
        if self.config.combine.method != "selector" or self.selector is None:
            return None, {}
        labels = np.array([self.cases.cases[i].label for i in candidates], dtype=object)
        return self.selector.weights(self.reps, target, scores, labels)

    def retrieve(self, target: Demonstration, k: int, idx: np.ndarray,
                 strategy: str | None = None, confidence: bool = True) -> Retrieval:
        """The k best of the cases at ``idx`` for a target (checked by the caller): by one
        ``strategy``'s raw scores, by the config's pipeline, or fused; with ``confidence``,
        P(its label is right) from the library's own calibration (cbr/confidence.py)."""
        if strategy is None and self.config.pipeline is not None:
            return self._staged(target, k, idx)
        names = [strategy] if strategy is not None else list(self.strategies)
        done = self.reps.encode_target_then(target, names, self.similarity)
        reps = {n: rep for n, (rep, _) in done.items()}
        sub = {n: s[idx] for n, (_, s) in done.items()}
        if strategy is not None:
            weights, signals = {strategy: 1.0}, {}
            ranked = rank(sub, idx, CombineSpec("single", strategy))
        else:
            weights, signals = self.weights_for(target, sub, idx)
            ranked = rank(sub, idx, self.config.combine, weights)
        cases = self.cases.cases
        cands = [Candidate(cases[p], float(ranked.score[r]),
                           {n: float(s[j]) for n, s in sub.items()}, r + 1)
                 for r, (p, j) in enumerate(zip(ranked.positions[:k].tolist(), ranked.at[:k].tolist()))]
        best = {n: cases[idx[order(s, idx)[0]]].id for n, s in sub.items() if len(s)}
        notes = [note for n in names for note in self.strategies[n].diagnose(reps[n])]
        retrieval = Retrieval(target, cands, best, weights or dict(self.config.combine.weights),
                              reps, signals, notes)
        retrieval.margin = label_margin(ranked.score, [cases[p].label for p in ranked.positions.tolist()])
        if confidence and strategy is None and (model := self.confidence_model()) is not None:
            retrieval.confidence = model(retrieval.margin)
        # every voting strategy votes, alike scores too: a blank target scores 0 against every
        # case, and that is what makes it novel; a strategy silent for some targets (one that reads
        # the action model, for an image pair) is left out of abstain.strategies instead
        return self.judge(retrieval, {n: float(np.max(s)) for n, s in sub.items() if len(s)}, names)

    def confidence_model(self) -> Confidence | None:
        """The label-margin calibration of the fused ranking, fitted on (at most
        ``CONFIDENCE_SAMPLE`` of) the library's own cases, each left out of its candidates;
        None below ``CONFIDENCE_MIN_CASES`` cases or with a pipeline."""
        n = len(self.cases)
        if n < CONFIDENCE_MIN_CASES or self.config.pipeline is not None:
            return None
        if self._confidence is None or self._confidence.stale(n):
            digests = self.cases.digests()
            sample = sorted(range(n), key=digests.__getitem__)[:CONFIDENCE_SAMPLE]
            from cbr.provenance import config_digest

            cases = self.cases.cases
            key = hashlib.sha256(json.dumps([config_digest(self.config), n] + [
                (digests[p], cases[p].label) for p in sample]).encode()).hexdigest()[:16]
            path = self.folder / f"confidence-{key}.json" if self.folder is not None else None
            saved = load_samples(path, key)
            if saved is None:
                margins, right = [], []
                for p in sample:
                    idx = np.delete(np.arange(n), p)
                    r = self.retrieve(cases[p], 1, idx, confidence=False)
                    margins.append(r.margin)
                    right.append(r.candidates[0].case.label == cases[p].label)
                saved = (np.array(margins), np.array(right, bool), n)
                save_samples(path, key, *saved)
            self._confidence = Confidence.fit(*saved)
        return self._confidence

    def _staged(self, target: Demonstration, k: int, idx: np.ndarray) -> Retrieval:
        """``retrieve`` by the config's pipeline (cbr/pipeline.py, run by cbr/staged.py)."""
        pipeline = self.config.pipeline
        assert pipeline is not None
        names = pipeline.strategies
        reps = self.reps.encode_target(target, names)
        scorer = FunctionScorer(lambda n: (self.similarity(n, reps[n]), len(self.cases)),
                                lambda n, pos: self.similarity_at(n, reps[n], pos))
        ranking = run_pipeline(pipeline, idx, scorer)
        cases = self.cases.cases
        cands = [Candidate(cases[p], float(ranking.score[r]),
                           {n: s[p] for n, s in ranking.scores.items() if p in s}, r + 1)
                 for r, p in enumerate(ranking.order[:k].tolist())]
        best = {}
        for n, s in ranking.scores.items():
            if s:
                pos = np.fromiter(s, dtype=np.int64, count=len(s))
                best[n] = cases[int(pos[order(np.fromiter(s.values(), float, len(s)), pos)[0]])].id
        notes = [note for n in names for note in self.strategies[n].diagnose(reps[n])]
        retrieval = Retrieval(target, cands, best, dict(ranking.weights), reps, {}, notes)
        return self.judge(retrieval, {n: max(s.values()) for n, s in ranking.scores.items() if s},
                          names)
