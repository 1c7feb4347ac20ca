"""CaseMemory: the object agent code uses to run the CBR cycle (retain, retrieve, reuse, revise).

A facade: it checks what it is given and hands the work to three objects with one job each,
none of which calls back into it: the case set kept in step with the manifest
(cbr/caseset.py, ``memory.caseset``), the representation cache (cbr/representations.py,
``memory.cache``) and the retriever over the prepared indexes (cbr/retriever.py,
``memory.retriever``); reuse and revise are cbr/reuse.py and cbr/revise.py, the writes go
through the library's writer (cbr/retained.py) and the feedback log (cbr/feedback.py).

>>> memory = CaseMemory.open("my-library")                       # doctest: +SKIP
>>> retrieval = memory.retrieve(Demonstration.from_paths("si.jpg", "sf.jpg"), k=3)  # doctest: +SKIP
>>> retrieval.best.case.label                                        # doctest: +SKIP
'close-box'
"""

from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from cbr.case import Case, Demonstration, read_image
from cbr.caseset import CaseSet
from cbr.config import Config
from cbr.errors import ConfigError, InputError, StoreError, UnreadableCase
from cbr.feedback import FEEDBACK_NAME, FeedbackLog
from cbr.files import within
from cbr.library import MANIFEST, load_library, write_manifest
from cbr.protocols import Encoder, Representation, Reuse, Reuser, Selector, Strategy
from cbr.representations import TARGET_KEY, LazyRepresentations, RepresentationCache
from cbr.retrieval import Candidate, Retrieval, check_request
from cbr.retriever import Retriever
from cbr.reuse import reuse as reuse_candidates
from cbr.revise import as_case, correctness, record
from cbr.segments import INDEX_DIR
from cbr.store import STORE_NAME, Store

log = logging.getLogger(__name__)
__all__ = ["CaseMemory", "Candidate", "Retrieval", "LazyRepresentations", "TARGET_KEY"]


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
        self.store, self.root, self.name = store, root, name
        self.show_progress, self.read_only = show_progress, read_only
        self.caseset = CaseSet(cases, root, name)
        self.writer = self.caseset.writer
        self.feedback_log = feedback or FeedbackLog(
            root / FEEDBACK_NAME if root is not None else None,
            self.writer.locked if self.writer is not None else None)
        self.cache = RepresentationCache(self.strategies, self.caseset, store, show_progress)
        self.retriever = Retriever(config, self.caseset, self.cache,
                                   root / INDEX_DIR if root is not None else None, selector,
                                   show_progress)
        self._selector, self._reuser = selector, reuser   # as handed over (``save`` hands them on)

    @classmethod
    def open(cls, library_dir: str | Path, config: Config | Mapping[str, Any] | str | Path | None = None,
             show_progress: bool = True, read_only: bool | None = None,
             strict: bool = True) -> "CaseMemory":
        """A library folder's memory. ``read_only`` None: read-only when the folder is not
        writable by this process. ``strict``: a manifest entry that does not load refuses the
        library (an ``InputError`` naming case and field); False leaves it out and reports it
        in ``skipped`` (what a running memory does with an entry edited under it)."""
        root = Path(library_dir)
        config = _config(config)
        # every image is checked at open (its header and a decode): a case whose image does not
        # decode is set aside at once (``skipped``, one warning), not a failure at the first encode
        _inside_library(root)
        refused: dict[str, str] = {}
        bad: dict[str, tuple[Case, str]] = {}
        try:
            name, cases = load_library(root, check_images=strict,
                                       refused=None if strict else refused)
        except InputError:
            if not strict:
                raise                          # the manifest itself does not parse
            name, cases = load_library(root, check_images=False)
            cases, bad = _decodable(cases)
        if not strict:
            cases, bad = _decodable(cases)
        if read_only is None:
            read_only = not os.access(root, os.W_OK)
        memory = cls(cases, config, Store(root / STORE_NAME, read_only=read_only), root, name,
                     show_progress, read_only=read_only)
        memory.caseset.set_aside(bad)
        memory.caseset.refused = refused
        for key, why in memory.caseset.refused.items():
            log.warning("%s: manifest entry %s is left out: %s", name, key, why)
        return memory

    @classmethod
    def from_cases(cls, cases: Iterable[Case], config: Config | Mapping[str, Any] | str | Path | None = None,
                   show_progress: bool = False) -> "CaseMemory":
        return cls(list(cases), _config(config), Store(None), None, "memory", show_progress)

    # -- the cases --------------------------------------------------------------------------
    @property
    def cases(self) -> list[Case]:
        """The cases in library order (read-only: change them through retain/remove/relabel)."""
        return self.caseset.cases

    def __len__(self) -> int:
        return len(self.caseset)

    def __contains__(self, case_id: object) -> bool:
        return case_id in self.caseset

    def case(self, case_id: str) -> Case:
        return self.caseset.case(case_id)

    def index_of(self, case_id: str) -> int:
        return self.caseset.index_of(case_id)

    def digests(self) -> list[str]:
        """Every case's content digest, in case order (what the indexes are keyed by)."""
        return self.caseset.digests()

    def stale(self) -> bool:
        """Whether the manifest on disk changed since this memory last read or wrote it."""
        return self.caseset.stale()

    @property
    def skipped(self) -> dict[str, str]:
        """The cases set aside because they cannot be encoded, and the manifest entries refused
        because they do not load (an edit under a running memory): id -> why. They stay in the
        manifest; a case whose entry is changed to name other files is tried again, and
        ``remove`` (and ``relabel``) take either out by its id."""
        return {**{cid: why for cid, (_, why) in self.caseset.skipped.items()},
                **self.caseset.refused}

    def _skipping(self, run):
        """``run()``, setting aside each case it finds that cannot be encoded, and again."""
        while True:
            try:
                return run()
            except UnreadableCase as exc:
                if exc.case_id not in self.caseset:
                    raise
                log.warning("%s: case %s is set aside: %s", self.name, exc.case_id, exc)
                self.cache.remap(self.caseset.skip(exc.case_id, str(exc)))

    def refresh(self) -> bool:
        """Pick up what other processes wrote (new cases join, removed ones leave, relabelled
        ones change); one ``stat`` when nothing changed. Returns whether anything was re-read."""
        mapping = self.caseset.refresh()
        self.cache.remap(mapping)
        return mapping is not None

    # -- plugins handed over by the config ---------------------------------------------------
    @property
    def selector(self) -> Selector | None:
        return self.retriever.selector

    @property
    def reuser(self) -> Reuser | None:
        if self._reuser is None and self.config.reuse:
            self._reuser = self.config.build_reuser()
        return self._reuser

    # -- representations and scores (the cache's and the retriever's) -----------------------
    def encode_all(self, strategies: Iterable[str] | None = None) -> None:
        """Make sure every case has every representation, from the store or freshly encoded."""
        for name in strategies or self.strategies:
            self._skipping(lambda: self.cache.all(name))

    def representations(self, name: str) -> list[Representation]:
        """All cases' representations for one strategy, aligned with ``self.cases``."""
        return self.cache.all(name)

    def encode(self, demonstration: Demonstration, name: str) -> Representation:
        """One demonstration's representation, cached by image content."""
        return self.cache.encode(demonstration, name)

    def cached_encode(self, encoder: Encoder,
                      demonstrations: Sequence[Demonstration]) -> list[Representation]:
        """``encoder.encode`` of each demonstration through the store, for any ``Encoder``."""
        return self.cache.cached_encode(encoder, demonstrations)

    def prepare_all(self, strategies: Iterable[str] | None = None) -> None:
        """Bring every strategy's index (loaded from ``.vcbr-index/`` or prepared, then saved) and
        its abstention calibration up to the current cases, so that retrievals change nothing."""
        self._skipping(lambda: self.retriever.prepare_all(strategies))

    def similarity(self, name: str, representation: Representation) -> np.ndarray:
        """One strategy's scores of a representation against every case, in case order."""
        return self.retriever.similarity(name, representation)

    def compact(self) -> bool:
        """Merge the index segments that writes left (a large merge is not done inside a
        write: cbr/segments.py); a server runs it in the background. Whether anything changed."""
        return bool(self._skipping(self.retriever.compact))

    def calibration(self, name: str) -> np.ndarray:
        """The cases' best scores against the other cases under one strategy (cbr/novelty.py)."""
        return self.retriever.calibration(name)

    def scores(self, target: Demonstration,
               reps: Mapping[str, Representation] | None = None) -> dict[str, np.ndarray]:
        """Every strategy's raw similarity of the target to every case (higher = closer)."""
        return self.retriever.scores(reps or {n: self.encode(target, n) for n in self.strategies})

    def prepare_case(self, demonstration: Demonstration) -> None:
        """Do ahead what retaining ``demonstration`` will need, without changing the cases: its
        representations (cached as a target's) and, with abstention on, its calibration score.
        A server does this under its shared lock, so the exclusive part of a retain stays short."""
        self.retriever.calibrate(demonstration)

    # -- retrieve ---------------------------------------------------------------------------
    def retrieve(self, target: Demonstration, k: int = 1,
                 candidates: Sequence[str] | None = None, strategy: str | None = None) -> Retrieval:
        """The k best cases for a target, best first.

        ``candidates`` restricts the search to those case ids (the evaluation's protocols use it).
        ``strategy`` ranks by that one strategy's raw scores alone (only it encodes the target).
        With an ``abstain`` section in the config, a target too far from every case comes back
        with ``abstained`` set and the reason (cbr/novelty.py); the candidates are still listed.
        """
        check_request(target, k, candidates)
        if strategy is not None:
            self.cache.strategy(strategy)
        self.refresh()

        def run() -> Retrieval:
            if not len(self.caseset):
                raise InputError(f"the case memory {self.name} is empty: retain a case first")
            idx = np.arange(len(self.caseset)) if candidates is None else \
                np.array([self.index_of(c) for c in candidates], dtype=np.int64)
            return self.retriever.retrieve(target, k, idx, strategy)
        return self._skipping(run)

    # -- retain and the other writes --------------------------------------------------------
    def retain(self, case: Case) -> Case:
        """Add a case, persist it and cache its representations: its files are written under
        ``retained/<id>/`` and the manifest replaced atomically under the library's lock
        (cbr/retained.py; a crash leaves every case retained before). Returns it as stored."""
        if not isinstance(case, Case):
            raise InputError(f"retain needs a Case, not {type(case).__name__}")
        self._writable("retain")
        self.refresh()                  # an id another process removed is free again
        if case.id in self.caseset:
            raise InputError(f"case {case.id}: field 'id' is a duplicate")
        case.load()  # fail before anything is written
        before = case.digest()
        reps = self.cache.for_retain(case)
        self.cache.remap(self.caseset.retain(case))
        i = self.caseset.index_of(case.id)
        stored = self.cases[i]
        for name, rep in reps.items():
            self.cache.put(name, i, rep)
            self.retriever.calibrations[name].alias(before, stored.digest())   # prepare_case's
        return stored

    def _writable(self, what: str) -> None:
        if self.read_only:
            raise StoreError(f"{self.root} is opened read-only: cannot {what}")

    def remove(self, case_id: str) -> Case | None:
        """Remove a case from the manifest under the library's lock, its files under
        ``retained/`` deleted; its index rows become tombstones. A case set aside (``skipped``:
        its images do not decode) is removed the same way. Returns the removed case (a case set
        aside too), or None when ``case_id`` named a manifest entry that was refused
        (``skipped``: it did not load), not a case."""
        self._writable("remove")
        self.refresh()
        held = case_id in self.caseset or case_id in self.caseset.skipped
        case = self.caseset.held(case_id) if held else None
        self.cache.remap(self.caseset.remove(case_id))
        return case

    def relabel(self, case_id: str, label: str | None = None,
                metadata: Mapping[str, Any] | None = None) -> Case:
        """Change a case's label and/or metadata (``metadata`` is merged: a key set to None is
        removed), through the library's lock as ``remove`` does. Its representations and index
        rows stay (the images did not change). A case set aside is relabelled too (and stays
        aside). Returns the case as stored."""
        self._writable("relabel")
        self.refresh()
        self.caseset.held(case_id)
        if label is None and metadata is None:
            raise InputError("relabel needs a label or metadata")
        self.cache.remap(self.caseset.relabel(case_id, label, metadata))
        return self.caseset.held(case_id)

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

    # -- reuse and revise -------------------------------------------------------------------
    def reuse(self, retrieval: Retrieval, target: Demonstration, rank: int = 1) -> Reuse:
        """The retrieved case's action model mapped into the target's frame by the configured
        reuse step (``reuse:`` in the config), the next candidates tried when its transform
        cannot be trusted (cbr/reuse.py); ``Reuse.case_id`` names the case used."""
        if not 1 <= rank <= len(retrieval.candidates):
            raise InputError(f"rank {rank} is not in the retrieval (1..{len(retrieval.candidates)})")
        if self.reuser is None:
            raise ConfigError(f"{self.config.source or 'the config'} has no 'reuse' section: no "
                              "reuse step is configured")
        return reuse_candidates(self.reuser, retrieval, target, rank)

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
        ok = correctness(retrieval, label, correct, retain_as)
        new_case = None
        if retain_as is not None:   # every check before the feedback record is written
            new_case = as_case(target, retain_as, label)   # type: ignore[arg-type]
            self.refresh()
            if retain_as in self.caseset:
                raise InputError(f"case {retain_as}: field 'id' is a duplicate")
            new_case.load()
        signals = retrieval.signals
        if not signals and self.selector is not None:  # keep what a learned selector trains on
            labels = np.array([c.label for c in self.cases], dtype=object)
            signals = self.selector.signals(self.cache, target, self.scores(target), labels)
        entry = record(retrieval, label, lambda cid: self.case(cid).label, signals)
        self.feedback_log.add(target.digest(), retrieval.best.case.id, ok, label, entry)
        if new_case is not None:
            self.retain(new_case)
        return ok

    def feedback(self) -> list[dict[str, Any]]:
        return self.feedback_log.records()


def _inside_library(root: Path) -> None:
    """Refuse a library whose cache, index folder or feedback log is a symlink leading out of
    it: what the memory writes there would land outside the library."""
    real = os.path.realpath(root)
    for name in (STORE_NAME, INDEX_DIR, FEEDBACK_NAME):
        path = root / name
        if path.is_symlink():
            target = os.path.realpath(path)
            if not within(target, real):       # the library, or a $VCBR_ALLOW_OUTSIDE folder
                raise StoreError(f"{path} is a symlink leading out of the library ({target}); "
                                 "what the memory writes there would land outside it")


def _decodable(cases: list[Case]) -> tuple[list[Case], dict[str, tuple[Case, str]]]:
    """The cases whose two images decode, and the others with why."""
    good, bad = [], {}
    for case in cases:
        try:
            for key, src in (("initial", case.initial), ("final", case.final)):
                try:
                    read_image(src.path, src.root)
                except InputError as exc:
                    raise InputError(f"case {case.id}: field '{key}': {exc}") from None
            good.append(case)
        except InputError as exc:
            log.warning("case %s is set aside: %s", case.id, exc)
            bad[case.id] = (case, str(exc))
    return good, bad


def _config(config: Config | Mapping[str, Any] | str | Path | None) -> Config:
    """A config: the shipped default, a parsed one, a mapping as a YAML file holds (which may
    list strategy instances built in Python: ``{"strategies": [Mine()]}``), or a file's path."""
    if config is None:
        return Config.default()
    if isinstance(config, Config):
        return config
    if isinstance(config, Mapping):
        return Config.from_dict(dict(config))
    return Config.load(config)
