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
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np
from tqdm import tqdm

from cbr.case import Case, Demonstration
from cbr.config import Config
from cbr.errors import ConfigError, InputError, StoreError
from cbr.feedback import FEEDBACK_NAME, FeedbackLog
from cbr.fusion import fuse
from cbr.library import MANIFEST, load_library, parse_cases, write_manifest
from cbr.protocols import Encoder, Representation, Reuse, Reuser, Selector, Strategy
from cbr.retained import LibraryWriter
from cbr.segments import StrategyIndex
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

    @property
    def best(self) -> Candidate:
        if not self.candidates:
            raise InputError("the retrieval is empty: the case memory holds no candidate")
        return self.candidates[0]

    def to_dict(self) -> dict[str, Any]:
        return {"candidates": [{"rank": c.rank, "id": c.case.id, "label": c.case.label,
                                "score": c.score, "scores": c.scores} for c in self.candidates],
                "strategy_best": self.strategy_best, "weights": self.weights,
                "signals": self.signals, "diagnostics": self.diagnostics}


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
        self._manifest_stat = self._stat_manifest()
        self._selector = selector
        self._reuser = reuser
        self.cases: list[Case] = []
        self._index: dict[str, int] = {}
        self._reprs: dict[str, list[Representation | None]] = {n: [] for n in self.strategies}
        self._indexes = {n: StrategyIndex(s) for n, s in self.strategies.items()}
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
        stat = _stat(root / MANIFEST)
        name, cases = load_library(root)
        if read_only is None:
            read_only = not os.access(root, os.W_OK)
        memory = cls(cases, config, Store(root / STORE_NAME, read_only=read_only), root, name,
                     show_progress, read_only=read_only)
        memory._manifest_stat = stat
        return memory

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
        return len(self.cases) - 1

    def __len__(self) -> int:
        return len(self.cases)

    # -- following the manifest on disk -----------------------------------------------------
    def _stat_manifest(self) -> tuple[int, int, int] | None:
        return _stat(self.root / MANIFEST) if self.root is not None else None

    def refresh(self) -> bool:
        """Take in the cases other processes retained (or removed, relabelled) since this
        memory last read its manifest; True when anything changed. One ``stat`` when nothing did."""
        if self.root is None:
            return False
        stat = self._stat_manifest()
        if stat == self._manifest_stat:
            return False
        _, disk = load_library(self.root, check_images=False)
        self._take(disk, stat)
        return True

    def _take(self, disk: list[Case], stat: tuple[int, int, int] | None) -> None:
        """Make ``disk`` (the manifest's cases, read when it had ``stat``) this memory's cases,
        keeping every representation whose case kept its files."""
        self._manifest_stat = stat
        same = [a.id == b.id and _same_files(a, b) for a, b in zip(self.cases, disk)]
        if len(disk) >= len(self.cases) and all(same):
            for i, case in enumerate(disk[:len(self.cases)]):   # labels, metadata as on disk now
                if not _same_entry(self.cases[i], case):
                    self.cases[i] = case
            for case in disk[len(self.cases):]:
                self._add(case)
            return
        old = {c.id: (i, c) for i, c in enumerate(self.cases)}
        old_reprs = self._reprs
        self.cases, self._index = [], {}
        self._reprs = {n: [] for n in self.strategies}
        for case in disk:
            i = self._add(case)
            if case.id in old and _same_files(old[case.id][1], case):
                for n in self.strategies:
                    self._reprs[n][i] = old_reprs[n][old[case.id][0]]
        for index in self._indexes.values():
            index.invalidate()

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
        strategy = self._strategy(name)
        reprs = self._reprs[name]
        missing = [i for i, r in enumerate(reprs) if r is None]
        if missing:
            found = self.cached_encode(strategy, [self.cases[i] for i in missing])
            for i, rep in zip(missing, found):
                reprs[i] = rep
        return reprs  # type: ignore[return-value]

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
            out[i] = encoder.encode(demonstrations[i])
            batch.append((keys[i][0], keys[i][1], out[i]))
            if len(batch) >= 50 or i == todo[-1]:
                self.store.put_many(encoder, batch)
                batch = []
        return out  # type: ignore[return-value]

    def prepared(self, name: str) -> Any:
        """The strategy's index over all case representations, as one object."""
        return self._indexes[name].prepared(self.representations(name))

    def similarity(self, name: str, representation: Representation) -> np.ndarray:
        """One strategy's scores of a representation against every case, in case order."""
        self._strategy(name)
        return self._indexes[name].scores(representation, self.representations(name))

    def encode(self, demonstration: Demonstration, name: str) -> Representation:
        """One demonstration's representation, cached by image content."""
        if isinstance(demonstration, Case) and demonstration.id in self._index \
                and self.cases[self._index[demonstration.id]] is demonstration:
            return self.representations(name)[self._index[demonstration.id]]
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
                 candidates: Sequence[str] | None = None) -> Retrieval:
        """The k best cases for a target, best first.

        ``candidates`` restricts the search to those case ids (the evaluation's protocols use it).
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
        self.refresh()
        if not self.cases:
            raise InputError(f"the case memory {self.name} is empty: retain a case first")
        reps = {n: self.encode(target, n) for n in self.strategies}
        raw = self.scores(target, reps)
        idx = np.arange(len(self.cases)) if candidates is None else \
            np.array([self.index_of(c) for c in candidates], dtype=np.int64)
        sub = {name: s[idx] for name, s in raw.items()}
        weights, signals = self.weights_for(target, sub, idx)
        combined = fuse(sub, self.config.combine, weights)
        order = np.lexsort((idx, -combined))[:k]  # ties: library order
        cands = [Candidate(self.cases[idx[j]], float(combined[j]),
                           {n: float(s[j]) for n, s in sub.items()}, r + 1)
                 for r, j in enumerate(order)]
        best = {n: self.cases[idx[int(np.argmax(s))]].id for n, s in sub.items() if len(s)}
        notes = [note for n, s in self.strategies.items() for note in s.diagnose(reps[n])]
        return Retrieval(target, cands, best, weights or dict(self.config.combine.weights), reps,
                         signals, notes)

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
        reps = {name: s.encode(case) for name, s in self.strategies.items()}
        if self.writer is not None:
            self.writer.retain(case)
            st, entries = self.writer.written                   # the manifest just written
            assert self.root is not None
            self._take(parse_cases(self.root, entries, check_images=False),
                       (st.st_ino, st.st_mtime_ns, st.st_size))
            i = self._index[case.id]
        else:
            i = self._add(case)
        stored = self.cases[i]
        for name, rep in reps.items():
            self._reprs[name][i] = rep
            self.store.put_many(self.strategies[name], [(stored.id, stored.digest(), rep)])
        return stored

    def _writable(self, what: str) -> None:
        if self.read_only:
            raise StoreError(f"{self.root} is opened read-only: cannot {what}")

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


def _stat(path: Path) -> tuple[int, int, int] | None:
    """What changes when a manifest is replaced: inode, modification time, size."""
    try:
        st = path.stat()
    except OSError:
        return None
    return st.st_ino, st.st_mtime_ns, st.st_size


def _same_files(a: Case, b: Case) -> bool:
    return (a.initial.path, a.final.path) == (b.initial.path, b.final.path)


def _same_entry(a: Case, b: Case) -> bool:
    return _same_files(a, b) and (a.label, a.group, a.objects, a.object_features, a.parameters,
                                  a.metadata) == (b.label, b.group, b.objects, b.object_features,
                                                  b.parameters, b.metadata)


def _config(config: Config | str | Path | None) -> Config:
    if config is None:
        return Config.default()
    if isinstance(config, Config):
        return config
    return Config.load(config)
