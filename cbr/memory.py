"""CaseMemory: the object agent code uses to run the CBR cycle (retain, retrieve, reuse, revise).

It orchestrates; the work is done by the objects it is handed or builds from the config: the
strategies and their per-strategy indexes (cbr/segments.py), the representation cache
(cbr/store.py), the writer of retained cases (cbr/retained.py), the feedback log
(cbr/feedback.py), and the selector and reuse step named by the config (cbr/protocols.py).

>>> memory = CaseMemory.open("my-library")                       # doctest: +SKIP
>>> retrieval = memory.retrieve(Demonstration.from_paths("si.jpg", "sf.jpg"), k=3)  # doctest: +SKIP
>>> retrieval.best.case.label                                        # doctest: +SKIP
'close-box'
"""

from __future__ import annotations

import logging
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Iterator, Mapping, Sequence

import numpy as np
from tqdm import tqdm

from cbr.case import Case, Demonstration
from cbr.config import Config
from cbr.errors import ConfigError, InputError, StoreError
from cbr.feedback import FEEDBACK_NAME, FeedbackLog
from cbr.fusion import fuse
from cbr.library import MANIFEST, load_library, parse_cases, write_manifest
from cbr.novelty import Calibration, judge
from cbr.protocols import Encoder, Representation, Reuse, Reuser, Selector, Strategy
from cbr.retained import LibraryWriter
from cbr.segments import INDEX_DIR, StrategyIndex
from cbr.staged import FunctionScorer
from cbr.staged import run as run_pipeline
from cbr.store import STORE_NAME, Store

log = logging.getLogger(__name__)
TARGET_KEY = "@target"


@dataclass
class Candidate:
    """One retrieved case: its overall score and every strategy's own raw score."""

    case: Case
    score: float
    scores: dict[str, float]
    rank: int


@dataclass
class Retrieval:
    """The k best cases, best first, and what is needed to explain and revise the result."""

    target: Demonstration
    candidates: list[Candidate]
    strategy_best: dict[str, str]          # each strategy's own top-1 case id
    weights: dict[str, float]              # the weights fusion used for this target
    target_representations: dict[str, Representation] = field(repr=False, default_factory=dict)
    signals: dict[str, float] = field(default_factory=dict)
    diagnostics: list[str] = field(default_factory=list)   # strategies' notes on the target
    abstained: bool = False          # too far from every case (cbr/novelty.py): no label
    abstain_reason: str = ""
    novelty: dict[str, float] = field(default_factory=dict)  # per strategy, small = novel

    @property
    def best(self) -> Candidate:
        if not self.candidates:
            raise InputError("the retrieval is empty: the case memory holds no candidate")
        return self.candidates[0]

    @property
    def label(self) -> str | None:
        """The answer: the best case's label, or None when the memory abstained."""
        return None if self.abstained or not self.candidates else self.candidates[0].case.label

    def to_dict(self) -> dict[str, Any]:
        return {"label": self.label, "abstained": self.abstained,
                "abstain_reason": self.abstain_reason, "novelty": self.novelty,
                "candidates": [{"rank": c.rank, "id": c.case.id, "label": c.case.label,
                                "score": c.score, "scores": c.scores} for c in self.candidates],
                "strategy_best": self.strategy_best, "weights": self.weights,
                "signals": self.signals, "diagnostics": self.diagnostics}


class LazyRepresentations(Sequence):
    """One strategy's representations of some of a memory's cases, for ``prepare``: those not
    held by the memory are read from the store a chunk at a time as they are iterated and not
    kept, so preparing an index over tens of thousands of cases holds one chunk of them (a
    strategy's ``prepare`` iterates once, or once per part it indexes: each pass reads the store
    again). Those the store lacks are encoded (and kept) first, as
    ``CaseMemory.representations`` does."""

    chunk = 64   # the store's point look-ups serve up to this many keys without a table scan

    def __init__(self, memory: "CaseMemory", name: str, positions: Iterable[int]) -> None:
        self.memory, self.name = memory, name
        self.strategy = memory._strategy(name)
        self.positions = list(positions)
        held = memory._reprs[name]
        loose = [i for i in self.positions if held[i] is None]
        if len(loose) > self.chunk:   # fewer: ``_read`` encodes what it does not find
            stored = memory.store.stored_keys(self.strategy)
            absent = [i for i in loose if self._key(i) not in stored]
            if absent:
                memory._reps_at(name, absent)

    def __len__(self) -> int:
        return len(self.positions)

    def _key(self, i: int) -> tuple[str, str]:
        return self.memory.cases[i].id, self.memory.digests()[i]

    def _read(self, positions: Sequence[int]) -> list[Representation]:
        held = self.memory._reprs[self.name]
        loose = [i for i in positions if held[i] is None]
        found = {}
        if loose:
            keys = {i: self._key(i) for i in loose}
            got = self.memory.store.get_many(self.strategy, list(keys.values()))
            found = {i: got[k] for i, k in keys.items() if k in got}
            if len(found) < len(loose):      # gone from the store since: encoded again, kept
                again = [i for i in loose if i not in found]
                found.update(zip(again, self.memory._reps_at(self.name, again)))
        return [held[i] if held[i] is not None else found[i] for i in positions]

    def __getitem__(self, i):  # type: ignore[override]
        if isinstance(i, slice):
            return self._read(self.positions[i])
        return self._read([self.positions[i]])[0]

    def __iter__(self) -> Iterator[Representation]:
        for lo in range(0, len(self.positions), self.chunk):
            yield from self._read(self.positions[lo:lo + self.chunk])


class CaseMemory:
    """A case library, its strategies and their cached representations.

    Open one with ``CaseMemory.open(library_dir, config=...)`` (persistent: manifest, cache and
    feedback log beside it) or ``CaseMemory.from_cases(cases, config=...)`` (in memory). The
    selector and reuse step default to the config's; pass them to use others.

    A persistent memory follows its manifest: ``retrieve`` and ``retain`` first take in what
    other processes wrote since (``refresh``). A read-only one (``read_only=True``, or a library
    folder this process cannot write) retrieves from its cache without writing anything and
    refuses ``retain`` and ``revise``.
    """

    def __init__(self, cases: Sequence[Case], config: Config, store: Store,
                 root: Path | None = None, name: str = "memory", show_progress: bool = True,
                 selector: Selector | None = None, reuser: Reuser | None = None,
                 feedback: FeedbackLog | None = None, read_only: bool = False):
        self.config = config
        self.strategies: dict[str, Strategy] = config.build()
        self.store = store
        self.root = root
        self.name = name
        self.show_progress = show_progress
        self.read_only = read_only
        self.writer = LibraryWriter(root, name) if root is not None else None
        self.feedback_log = feedback or FeedbackLog(
            root / FEEDBACK_NAME if root is not None else None,
            self.writer.locked if self.writer is not None else None)
        self._selector = selector
        self._reuser = reuser
        self.cases: list[Case] = []
        self._index: dict[str, int] = {}
        self._reprs: dict[str, list[Representation | None]] = {n: [] for n in self.strategies}
        folder = root / INDEX_DIR if root is not None else None
        self._indexes = {n: StrategyIndex(s, folder) for n, s in self.strategies.items()}
        self._calibration = {n: Calibration(n, idx.key, folder) for n, idx in self._indexes.items()}
        self._version = 0                      # bumped whenever the cases change
        self._digest_cache: tuple[int, list[str]] | None = None
        self._manifest_sig = _signature(root / MANIFEST) if root is not None else None
        for case in cases:
            self._add(case)

    # -- construction -----------------------------------------------------------------------
    @classmethod
    def open(cls, library_dir: str | Path, config: Config | str | Path | None = None,
             show_progress: bool = True, read_only: bool | None = None) -> "CaseMemory":
        """A library folder's memory. ``read_only`` None: read-only when the folder is not
        writable by this process."""
        root = Path(library_dir)
        config = _config(config)
        # every image is checked at open (its header and a decode), so a damaged one is one clear
        # error at once, not a failure at the first encode
        name, cases = load_library(root)
        if read_only is None:
            read_only = not os.access(root, os.W_OK)
        return cls(cases, config, Store(root / STORE_NAME, read_only=read_only), root, name,
                   show_progress, read_only=read_only)

    @classmethod
    def from_cases(cls, cases: Iterable[Case], config: Config | str | Path | None = None,
                   show_progress: bool = False) -> "CaseMemory":
        return cls(list(cases), _config(config), Store(None), None, "memory", show_progress)

    def _add(self, case: Case) -> int:
        if case.id in self._index:
            raise InputError(f"case {case.id}: field 'id' is a duplicate")
        self._index[case.id] = len(self.cases)
        self.cases.append(case)
        for name in self.strategies:
            self._reprs[name].append(None)
        self._version += 1
        return len(self.cases) - 1

    def digests(self) -> list[str]:
        """Every case's content digest, in case order (what the indexes are keyed by)."""
        cached = self._digest_cache
        if cached is None or cached[0] != self._version:
            cached = (self._version, [c.digest() for c in self.cases])
            self._digest_cache = cached
        return cached[1]

    def _reconcile(self, fresh: Sequence[Case]) -> None:
        """Make this memory's cases ``fresh`` (the library on disk, in its order): cases that are
        unchanged keep their object and cached representations; changed ones are replaced."""
        old = {c.id: i for i, c in enumerate(self.cases)}
        cases: list[Case] = []
        reprs: dict[str, list[Representation | None]] = {n: [] for n in self.strategies}
        for case in fresh:
            i = old.get(case.id)
            mine = self.cases[i] if i is not None else None
            keep_reps = False
            if mine is not None and _same_files(mine, case):
                keep_reps = True
                if _same_entry(mine, case):
                    case = mine
            cases.append(case)
            for name in self.strategies:
                reprs[name].append(self._reprs[name][i] if keep_reps and i is not None else None)
        self.cases = cases
        self._index = {c.id: i for i, c in enumerate(cases)}
        self._reprs = reprs
        self._version += 1

    def stale(self) -> bool:
        """Whether the manifest on disk changed since this memory last read or wrote it."""
        return self.root is not None and _signature(self.root / MANIFEST) != self._manifest_sig

    def refresh(self) -> bool:
        """Pick up what other processes wrote: if the manifest changed on disk since this memory
        last read or wrote it, re-read it and reconcile (new cases join, removed ones leave,
        relabelled ones change). Cheap when nothing changed (one ``stat``). Returns whether
        anything was re-read."""
        if self.root is None:
            return False
        sig = _signature(self.root / MANIFEST)
        if sig == self._manifest_sig:
            return False
        _, cases = load_library(self.root, check_images=False)
        self._reconcile(cases)
        self._manifest_sig = sig
        return True

    def __len__(self) -> int:
        return len(self.cases)

    def case(self, case_id: str) -> Case:
        if case_id not in self._index:
            raise InputError(f"no case with id {case_id!r} in {self.name}")
        return self.cases[self._index[case_id]]

    def index_of(self, case_id: str) -> int:
        self.case(case_id)
        return self._index[case_id]

    # -- plugins handed over by the config ---------------------------------------------------
    @property
    def selector(self) -> Selector | None:
        if self._selector is None and self.config.selector:
            self._selector = self.config.build_selector()
        return self._selector

    @property
    def reuser(self) -> Reuser | None:
        if self._reuser is None and self.config.reuse:
            self._reuser = self.config.build_reuser()
        return self._reuser

    # -- representations --------------------------------------------------------------------
    def encode_all(self, strategies: Iterable[str] | None = None) -> None:
        """Make sure every case has every representation, from the store or freshly encoded."""
        for name in strategies or self.strategies:
            self.representations(name)

    def representations(self, name: str) -> list[Representation]:
        """All cases' representations for one strategy, aligned with ``self.cases``."""
        return self._reps_at(name, range(len(self.cases)))

    def _reps_at(self, name: str, positions: Iterable[int]) -> list[Representation]:
        """The representations of the cases at ``positions`` (from the store or encoded); the
        others are not loaded."""
        strategy = self._strategy(name)
        reprs = self._reprs[name]
        positions = list(positions)
        missing = [i for i in positions if reprs[i] is None]
        if missing:
            found = self.cached_encode(strategy, [self.cases[i] for i in missing])
            for i, rep in zip(missing, found):
                reprs[i] = rep
        if len(positions) == len(reprs):
            return reprs  # type: ignore[return-value]
        return [reprs[i] for i in positions]  # type: ignore[misc]

    def cached_encode(self, encoder: Encoder,
                      demonstrations: Sequence[Demonstration]) -> list[Representation]:
        """``encoder.encode`` of each demonstration through the store, for any ``Encoder``.

        A case of this memory is stored under its id, any other demonstration as a target; both
        under the image content and the encoder's parameter hash. Misses are encoded with a
        progress bar and written in batches."""
        keys = [(d.id if isinstance(d, Case) and d.id in self._index else TARGET_KEY, d.digest())
                for d in demonstrations]
        cached = self.store.get_many(encoder, keys)
        out: list[Representation | None] = [cached.get(k) for k in keys]
        todo = [i for i, r in enumerate(out) if r is None]
        log.info("%s: %d of %d representations cached, %d to encode", encoder.name,
                 len(out) - len(todo), len(out), len(todo))
        batch: list[tuple[str, str, Representation]] = []
        bar = tqdm(todo, desc=f"encode {encoder.name}", unit="demo", leave=True,
                   disable=not (self.show_progress and len(todo) > 1))
        for i in bar:
            try:
                out[i] = encoder.encode(demonstrations[i])
            except InputError as exc:
                d = demonstrations[i]
                if isinstance(d, Case) and not str(exc).startswith(f"case {d.id}:"):
                    raise InputError(f"case {d.id}: {exc}") from None
                raise
            batch.append((keys[i][0], keys[i][1], out[i]))
            if len(batch) >= 50 or i == todo[-1]:
                self.store.put_many(encoder, batch)
                batch = []
        return out  # type: ignore[return-value]

    def _fetch(self, name: str):
        return lambda positions: LazyRepresentations(self, name, positions)

    def prepared(self, name: str) -> Any:
        """The strategy's index over all case representations, as one object."""
        self._strategy(name)
        return self._indexes[name].prepared(self.digests(), self._fetch(name))

    def prepare_all(self, strategies: Iterable[str] | None = None) -> None:
        """Bring every strategy's index (loaded from ``.vcbr-index/`` or prepared, then saved) and
        its abstention calibration up to the current cases, so that retrievals change nothing."""
        for name in strategies or self.strategies:
            self._strategy(name)
            self._indexes[name].update(self.digests(), self._fetch(name))
            if self.config.abstain is not None:
                self.calibration(name)

    def similarity(self, name: str, representation: Representation) -> np.ndarray:
        """One strategy's scores of a representation against every case, in case order."""
        self._strategy(name)
        return self._indexes[name].scores(representation, self.digests(), self._fetch(name))

    def calibration(self, name: str) -> np.ndarray:
        """The cases' best scores against the other cases under one strategy (cbr/novelty.py;
        at most ``abstain.calibration_cases`` of them); computed once per case, saved beside
        the index."""
        def nearest(i: int) -> float:
            s = self.similarity(name, LazyRepresentations(self, name, [i])[0]).copy()
            s[i] = -np.inf
            return float(s.max()) if len(s) > 1 else float("nan")

        bar = None

        def progress(n: int) -> None:
            nonlocal bar
            bar = tqdm(total=n, desc=f"calibrate {name}", unit="case", leave=True,
                       disable=not (self.show_progress and n > 1))

        def counted(i: int) -> float:
            value = nearest(i)
            if bar is not None:
                bar.update(1)
            return value

        limit = self.config.abstain.calibration_cases if self.config.abstain is not None else None
        variant = getattr(self.strategies[name], "index_variant", lambda n: "")(len(self.cases))
        out = self._calibration[name].scores(self.digests(), counted, progress, limit, variant)
        if bar is not None:
            bar.close()
        return out[np.isfinite(out)]

    def prepare_case(self, demonstration: Demonstration) -> None:
        """Do ahead what retaining ``demonstration`` will need, without changing the cases: its
        representations (cached as a target's) and, with abstention on, its calibration score
        (its best score against the cases now). A server does this under its shared lock, so
        the exclusive part of a retain stays short."""
        reps = self._encode_target(demonstration, list(self.strategies))
        if self.config.abstain is not None and self.cases:
            digest = demonstration.digest()
            for name, rep in reps.items():
                self._calibration[name].put(digest, float(np.max(self.similarity(name, rep))))

    def encode(self, demonstration: Demonstration, name: str) -> Representation:
        """One demonstration's representation, cached by image content."""
        if isinstance(demonstration, Case) and demonstration.id in self._index \
                and self.cases[self._index[demonstration.id]] is demonstration:
            return self._reps_at(name, [self._index[demonstration.id]])[0]
        return self.cached_encode(self._strategy(name), [demonstration])[0]

    def _strategy(self, name: str) -> Strategy:
        if name not in self.strategies:
            raise ConfigError(f"strategy {name!r} is not configured; configured: "
                              f"{', '.join(self.strategies)}")
        return self.strategies[name]

    # -- retrieve ---------------------------------------------------------------------------
    def scores(self, target: Demonstration,
               reps: Mapping[str, Representation] | None = None) -> dict[str, np.ndarray]:
        """Every strategy's raw similarity of the target to every case (higher = closer)."""
        reps = reps or {n: self.encode(target, n) for n in self.strategies}
        return {name: self.similarity(name, reps[name]) for name in self.strategies}

    def retrieve(self, target: Demonstration, k: int = 1,
                 candidates: Sequence[str] | None = None, strategy: str | None = None) -> Retrieval:
        """The k best cases for a target, best first.

        ``candidates`` restricts the search to those case ids (the evaluation's protocols use it).
        ``strategy`` ranks by that one strategy's raw scores alone (only it encodes the target).
        With an ``abstain`` section in the config, a target too far from every case comes back
        with ``abstained`` set and the reason (cbr/novelty.py); the candidates are still listed.
        """
        if not isinstance(target, Demonstration):
            raise InputError(f"a target must be a Demonstration, not {type(target).__name__}")
        if isinstance(k, bool) or not isinstance(k, int) or k < 1:
            raise InputError(f"k must be a positive integer, not {k!r}")
        if candidates is not None:
            if isinstance(candidates, str) or not all(isinstance(c, str) for c in candidates):
                raise InputError("candidates must be a list of case ids")
            if len(candidates) == 0:
                raise InputError("candidates is empty: give at least one case id (or None for all)")
            if len(set(candidates)) != len(candidates):
                raise InputError("candidates holds a case id twice")
        if strategy is not None:
            self._strategy(strategy)
        self.refresh()
        if not self.cases:
            raise InputError(f"the case memory {self.name} is empty: retain a case first")
        idx = np.arange(len(self.cases)) if candidates is None else \
            np.array([self.index_of(c) for c in candidates], dtype=np.int64)
        if strategy is None and self.config.pipeline is not None:
            return self._retrieve_staged(target, k, idx)
        names = [strategy] if strategy is not None else list(self.strategies)
        reps = self._encode_target(target, names)
        raw = {n: self.similarity(n, reps[n]) for n in names}
        sub = {name: s[idx] for name, s in raw.items()}
        if strategy is not None:
            weights, signals = {strategy: 1.0}, {}
            combined = np.asarray(sub[strategy], dtype=np.float64)
        else:
            weights, signals = self.weights_for(target, sub, idx)
            combined = fuse(sub, self.config.combine, weights)
        order = np.lexsort((idx, -combined))[:k]  # ties: library order
        cands = [Candidate(self.cases[idx[j]], float(combined[j]),
                           {n: float(s[j]) for n, s in sub.items()}, r + 1)
                 for r, j in enumerate(order)]
        best = {n: self.cases[idx[int(np.argmax(s))]].id for n, s in sub.items() if len(s)}
        notes = [note for n in names for note in self.strategies[n].diagnose(reps[n])]
        retrieval = Retrieval(target, cands, best, weights or dict(self.config.combine.weights),
                              reps, signals, notes)
        return self._judge(retrieval, {n: float(np.max(s)) for n, s in sub.items() if len(s)}, names)

    def _judge(self, retrieval: Retrieval, best: dict[str, float], names: Sequence[str]) -> Retrieval:
        """Set the abstention verdict from each strategy's best score (config ``abstain``)."""
        spec = self.config.abstain
        if spec is not None and best:
            voters = [n for n in (spec.strategies or names) if n in best]
            verdict = judge({n: best[n] for n in voters},
                            {n: self.calibration(n) for n in voters}, spec)
            retrieval.abstained, retrieval.abstain_reason = verdict.abstained, verdict.reason
            retrieval.novelty = verdict.novelty
        return retrieval

    def similarity_at(self, name: str, representation: Representation,
                      positions: Sequence[int] | np.ndarray) -> tuple[np.ndarray, int]:
        """One strategy's scores of a representation against the cases at ``positions`` only,
        in that order, and how many cases were scored to get them. A ``decomposable`` strategy
        prepares just those cases' representations (the scores ``similarity`` gives at those
        positions, for a fraction of the comparisons); any other is scored against every case."""
        strategy = self._strategy(name)
        pos = np.asarray(positions, dtype=np.int64)
        if not strategy.decomposable or len(pos) == len(self.cases):
            return self.similarity(name, representation)[pos], len(self.cases)
        order = np.argsort(pos, kind="stable")
        prepared = strategy.prepare(self._reps_at(name, pos[order].tolist()))
        s = np.asarray(strategy.similarity(representation, prepared), dtype=np.float64)
        if s.shape != (len(pos),) or not np.isfinite(s).all():
            raise InputError(f"strategy {name}: scores of shape {s.shape} for {len(pos)} cases, "
                             "or NaN/infinite ones; its representations may be damaged")
        out = np.empty(len(pos))
        out[order] = s
        return out, len(pos)

    def _retrieve_staged(self, target: Demonstration, k: int, idx: np.ndarray) -> Retrieval:
        """``retrieve`` by the config's pipeline (cbr/pipeline.py, run by cbr/staged.py)."""
        pipeline = self.config.pipeline
        assert pipeline is not None
        names = pipeline.strategies
        reps = self._encode_target(target, names)
        scorer = FunctionScorer(
            lambda n: (self.similarity(n, reps[n]), len(self.cases)),
            lambda n, pos: self.similarity_at(n, reps[n], pos))
        ranking = run_pipeline(pipeline, idx, scorer)
        cands = [Candidate(self.cases[p], float(ranking.score[r]),
                           {n: s[p] for n, s in ranking.scores.items() if p in s}, r + 1)
                 for r, p in enumerate(ranking.order[:k].tolist())]
        best = {n: self.cases[max(s, key=lambda p: (s[p], -p))].id
                for n, s in ranking.scores.items() if s}
        notes = [note for n in names for note in self.strategies[n].diagnose(reps[n])]
        retrieval = Retrieval(target, cands, best, dict(ranking.weights), reps, {}, notes)
        return self._judge(retrieval, {n: max(s.values()) for n, s in ranking.scores.items() if s},
                           names)

    def _encode_target(self, target: Demonstration, names: Sequence[str]) -> dict[str, Representation]:
        """The target's representation for each strategy; the encodings run side by side (numpy
        and OpenCV release the GIL: a cold command-line retrieval waits for the slowest one, not
        for their sum)."""
        if len(names) < 2 or (os.cpu_count() or 1) < 2:
            return {n: self.encode(target, n) for n in names}
        target.load()
        with ThreadPoolExecutor(max_workers=min(len(names), os.cpu_count() or 1)) as pool:
            futures = {n: pool.submit(self.encode, target, n) for n in names}
            return {n: futures[n].result() for n in names}

    def weights_for(self, target: Demonstration, scores: dict[str, np.ndarray],
                    candidates: np.ndarray) -> tuple[dict[str, float] | None, dict[str, float]]:
        """Per-target strategy weights from the selector (None: the config's weights), given
        every strategy's scores over the candidates (case indices ``candidates``)."""
        if self.config.combine.method != "selector" or self.selector is None:
            return None, {}
        labels = np.array([self.cases[i].label for i in candidates], dtype=object)
        return self.selector.weights(self, target, scores, labels)

    # -- retain -----------------------------------------------------------------------------
    def retain(self, case: Case) -> Case:
        """Add a case, persist it and cache its representations.

        On disk the images (and action model) are written under ``retained/<id>/`` and the
        manifest is replaced atomically, under the library's lock (cbr/retained.py), so a crash
        at any point leaves a library that opens with every case retained before, and cases
        other processes retained meanwhile join this memory too. Returns the case as stored.
        """
        if not isinstance(case, Case):
            raise InputError(f"retain needs a Case, not {type(case).__name__}")
        self._writable("retain")
        if case.id in self._index:
            raise InputError(f"case {case.id}: field 'id' is a duplicate")
        case.load()  # fail before anything is written
        # a target retrieved before (the usual revise-then-retain) is not encoded again
        before = case.digest()
        key = (TARGET_KEY, before)
        reps = {name: self.store.get_many(s, [key]).get(key) or s.encode(case)
                for name, s in self.strategies.items()}
        if self.writer is not None:
            with self.writer.lock:          # reentrant: the manifest as written, before anyone else
                self.writer.retain(case)
                st, entries = self.writer.written                # the manifest just written
            assert self.root is not None
            self._reconcile(parse_cases(self.root, entries, check_images=False))
            self._manifest_sig = (st.st_ino, st.st_size, st.st_mtime_ns)
            i = self._index[case.id]
            stored = self.cases[i]
        else:
            stored = case
            i = self._add(stored)
        for name, rep in reps.items():
            self._reprs[name][i] = rep
            self.store.put_many(self.strategies[name], [(stored.id, stored.digest(), rep)])
            self._calibration[name].alias(before, stored.digest())   # a score prepare_case made
        return stored

    def _writable(self, what: str) -> None:
        if self.read_only:
            raise StoreError(f"{self.root} is opened read-only: cannot {what}")

    def remove(self, case_id: str) -> Case:
        """Remove a case: from the manifest under the library's lock (re-read, changed, replaced
        atomically), its files under ``retained/`` deleted; its index rows become tombstones
        (cbr/segments.py). Returns the removed case."""
        self._writable("remove")
        self.refresh()
        case = self.case(case_id)
        if self.writer is not None:
            with self.writer.lock:
                self.writer.remove(case_id)
                st, entries = self.writer.written
            assert self.root is not None
            self._reconcile(parse_cases(self.root, entries, check_images=False))
            self._manifest_sig = (st.st_ino, st.st_size, st.st_mtime_ns)
            return case
        self._reconcile([c for c in self.cases if c.id != case_id])
        return case

    def relabel(self, case_id: str, label: str | None = None,
                metadata: Mapping[str, Any] | None = None) -> Case:
        """Change a case's label and/or metadata (``metadata`` is merged: a key set to None is
        removed), through the library's lock as ``remove`` does. Its representations and index
        rows stay (the images did not change). Returns the case as stored."""
        self._writable("relabel")
        self.refresh()
        self.case(case_id)
        if label is None and metadata is None:
            raise InputError("relabel needs a label or metadata")
        if self.writer is not None:
            with self.writer.lock:
                self.writer.relabel(case_id, label, metadata)
                st, entries = self.writer.written
            assert self.root is not None
            self._reconcile(parse_cases(self.root, entries, check_images=False))
            self._manifest_sig = (st.st_ino, st.st_size, st.st_mtime_ns)
            return self.case(case_id)
        from cbr.retained import relabelled

        new = relabelled(self.case(case_id), label, metadata)
        self._reconcile([new if c.id == case_id else c for c in self.cases])
        return new

    def save(self, library_dir: str | Path) -> "CaseMemory":
        """Write this memory's cases as a new library folder (images copied in) and open it."""
        root = Path(library_dir)
        if (root / MANIFEST).exists():
            raise InputError(f"{root} already holds a case library")
        write_manifest(root, self.name, [])
        memory = CaseMemory([], self.config, Store(root / STORE_NAME), root, self.name,
                            self.show_progress, self._selector, self._reuser)
        for case in self.cases:
            memory.retain(case)
        return memory

    # -- reuse ------------------------------------------------------------------------------
    def reuse(self, retrieval: Retrieval, target: Demonstration, rank: int = 1) -> Reuse:
        """The retrieved case's action model mapped into the target's frame by the configured
        reuse step (``reuse:`` in the config; docs/configuration.md).

        When the step cannot trust its transform for the case at ``rank`` (or that case has no
        action model), the next candidates are tried in order; when none can be trusted, the
        first action model is used unmapped (the identity). ``Reuse.reason`` says which case was
        used and why the ones before it were not; ``Reuse.case_id`` names the case."""
        if not 1 <= rank <= len(retrieval.candidates):
            raise InputError(f"rank {rank} is not in the retrieval (1..{len(retrieval.candidates)})")
        if self.reuser is None:
            raise ConfigError(f"{self.config.source or 'the config'} has no 'reuse' section: no "
                              "reuse step is configured")
        refused: list[str] = []
        fallback: Reuse | None = None
        for cand in retrieval.candidates[rank - 1:]:
            case = cand.case
            if case.trajectory is None:
                refused.append(f"case {case.id} has no action model")
                continue
            out = self.reuser.reuse(case, target)
            out.case_id = case.id
            if out.estimated:
                if refused:
                    out.reason = f"{'; '.join(refused)}; used case {case.id} (rank {cand.rank})"
                return out
            refused.append(f"case {case.id}: {out.reason}")
            fallback = fallback or out
        if fallback is None:
            raise InputError(f"no action model (trajectory) to reuse: {'; '.join(refused)}")
        fallback.reason = (f"no transform could be trusted ({'; '.join(refused)}); the action "
                           f"model of case {fallback.case_id} is used unmapped (identity)")
        return fallback

    # -- revise -----------------------------------------------------------------------------
    def revise(self, target: Demonstration, retrieval: Retrieval, label: str | None = None,
               correct: bool | None = None, retain_as: str | None = None) -> bool:
        """Record whether the retrieval was right; optionally retain the labelled target.

        Give the true ``label`` (correctness follows from the retrieved case's label) or
        ``correct`` directly. The record keeps each strategy's own top-1 and whether it was right
        (when the label is known), and the selector's signals, which a learned selector trains
        on. With ``retain_as`` (a new case id) and a label, the target joins the memory.
        Returns correctness.
        """
        self._writable("revise")
        if label is None and correct is None:
            raise InputError("revise needs the true label or correct=True/False")
        if label is not None and (not isinstance(label, str) or not label):
            raise InputError("a label must be a non-empty string")
        best = retrieval.best.case
        if correct is None:
            correct = best.label == label
        elif label is not None and (best.label == label) != correct:
            raise InputError(f"correct={correct} contradicts label {label!r} "
                             f"(the retrieved case is {best.label!r})")
        if correct is not None and not isinstance(correct, (bool, np.bool_)):
            raise InputError(f"correct must be True or False, not {correct!r}")
        if retain_as is not None and label is None:
            raise InputError("retaining a revised target needs its label")
        new_case = None
        if retain_as is not None:   # every check before the feedback record is written
            new_case = Case(target.initial, target.final, objects=list(target.objects),
                            object_features=dict(target.object_features),
                            parameters=dict(target.parameters), trajectory=target.trajectory,
                            id=retain_as, label=label)
            self.refresh()
            if retain_as in self._index:
                raise InputError(f"case {retain_as}: field 'id' is a duplicate")
            new_case.load()
        per_strategy = {}
        if label is not None:
            per_strategy = {n: self.case(cid).label == label
                            for n, cid in retrieval.strategy_best.items()}
        signals = retrieval.signals
        if not signals and self.selector is not None:  # keep what a learned selector trains on
            labels = np.array([c.label for c in self.cases], dtype=object)
            signals = self.selector.signals(self, target, self.scores(target), labels)
        record = {"strategy_best": retrieval.strategy_best, "strategy_correct": per_strategy,
                  "signals": signals, "retrieved_label": best.label}
        self.feedback_log.add(target.digest(), best.id, bool(correct), label, record)
        if new_case is not None:
            self.retain(new_case)
        return bool(correct)

    def feedback(self) -> list[dict[str, Any]]:
        return self.feedback_log.records()


def _signature(path: Path) -> tuple[int, int, int] | None:
    """What changes when a file is replaced or written: inode, size, modification time."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_ino, st.st_size, st.st_mtime_ns)


def _same_files(a: Case, b: Case) -> bool:
    def same(x, y) -> bool:
        if x.path is None or y.path is None:
            return x is y
        return x.path == y.path or x.path.resolve() == y.path.resolve()
    return same(a.initial, b.initial) and same(a.final, b.final)


def _same_entry(a: Case, b: Case) -> bool:
    return (a.label, a.group, list(a.objects), a.object_features, a.parameters, a.metadata) == \
        (b.label, b.group, list(b.objects), b.object_features, b.parameters, b.metadata)


def _config(config: Config | str | Path | None) -> Config:
    if config is None:
        return Config.default()
    if isinstance(config, Config):
        return config
    return Config.load(config)
