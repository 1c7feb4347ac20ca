"""CaseMemory: the object agent code uses to run the CBR cycle (retain, retrieve, reuse, revise).

>>> memory = CaseMemory.open("cases/tabletop")                       # doctest: +SKIP
>>> retrieval = memory.retrieve(Demonstration.from_paths("si.jpg", "sf.jpg"), k=3)  # doctest: +SKIP
>>> retrieval.best.case.label                                        # doctest: +SKIP
'box-closing'
"""

from __future__ import annotations

import re
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import cv2
import numpy as np

from cbr.case import Case, Demonstration, ImageSource, VCBRError, to_grey
from cbr.config import Config
from cbr.fusion import fuse
from cbr.library import MANIFEST, case_entry, load_library, write_manifest, write_trajectory
from cbr.progress import progress
from cbr.registry import Representation, Strategy, params_hash
from cbr.store import STORE_NAME, Store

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
            raise VCBRError("the retrieval is empty: the case memory holds no candidate")
        return self.candidates[0]

    def to_dict(self) -> dict[str, Any]:
        return {"candidates": [{"rank": c.rank, "id": c.case.id, "label": c.case.label,
                                "score": c.score, "scores": c.scores} for c in self.candidates],
                "strategy_best": self.strategy_best, "weights": self.weights,
                "signals": self.signals, "diagnostics": self.diagnostics}


@dataclass
class Reuse:
    """A retrieved action model brought into the target's frame."""

    trajectory: np.ndarray
    transform: np.ndarray      # 2 x 3 similarity transform, case initial image -> target initial
    inliers: int
    estimated: bool            # False: too few correspondences, the identity was used


class CaseMemory:
    """A case library, its strategies and their cached representations.

    Open one with ``CaseMemory.open(library_dir, config=...)`` (persistent: manifest plus the
    SQLite store beside it) or ``CaseMemory.from_cases(cases, config=...)`` (in memory).
    """

    def __init__(self, cases: Sequence[Case], config: Config, store: Store,
                 root: Path | None = None, name: str = "memory", show_progress: bool = True):
        self.config = config
        self.strategies: dict[str, Strategy] = config.build()
        self.store = store
        self.root = root
        self.name = name
        self.show_progress = show_progress
        self.cases: list[Case] = []
        self._index: dict[str, int] = {}
        self._reprs: dict[str, list[Representation | None]] = {n: [] for n in self.strategies}
        # per strategy, indexes over consecutive ranges of cases: (start, end, prepared); a retain
        # indexes only the new cases (a small second range) until that range outgrows 10 % of the first
        self._segments: dict[str, list[tuple[int, int, Any]]] = {}
        self._selector: Any = None
        for case in cases:
            self._add(case)

    # -- construction -----------------------------------------------------------------------
    @classmethod
    def open(cls, library_dir: str | Path, config: Config | str | Path | None = None,
             show_progress: bool = True) -> "CaseMemory":
        root = Path(library_dir)
        name, cases = load_library(root)
        return cls(cases, _config(config), Store(root / STORE_NAME), root, name, show_progress)

    @classmethod
    def from_cases(cls, cases: Iterable[Case], config: Config | str | Path | None = None,
                   show_progress: bool = False) -> "CaseMemory":
        return cls(list(cases), _config(config), Store(None), None, "memory", show_progress)

    def _add(self, case: Case) -> int:
        if case.id in self._index:
            raise VCBRError(f"case {case.id}: field 'id' is a duplicate")
        self._index[case.id] = len(self.cases)
        self.cases.append(case)
        for name in self.strategies:
            self._reprs[name].append(None)
        return len(self.cases) - 1

    def __len__(self) -> int:
        return len(self.cases)

    def case(self, case_id: str) -> Case:
        if case_id not in self._index:
            raise VCBRError(f"no case with id {case_id!r} in {self.name}")
        return self.cases[self._index[case_id]]

    def index_of(self, case_id: str) -> int:
        self.case(case_id)
        return self._index[case_id]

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

    def cached_encode(self, encoder: Any, demonstrations: Sequence[Demonstration]) -> list[Representation]:
        """``encoder.encode`` of each demonstration through the store, for any object with a
        name, parameters and ``encode`` (a strategy, the meta-selector's signal extractor).

        A case of this memory is stored under its id, any other demonstration as a target; both
        under the image content and the encoder's parameter hash. Misses are encoded with a
        progress bar and written in batches."""
        ph = params_hash(encoder)
        keys = [(d.id if isinstance(d, Case) and d.id in self._index else TARGET_KEY, d.digest())
                for d in demonstrations]
        cached = self.store.get_many(encoder.name, ph, keys)
        out: list[Representation | None] = [cached.get(k) for k in keys]
        todo = [i for i, r in enumerate(out) if r is None]
        batch: list[tuple[str, str, Representation]] = []
        for i in progress(todo, len(todo), f"encode {encoder.name}",
                          enabled=self.show_progress and len(todo) > 1):
            out[i] = encoder.encode(demonstrations[i])
            batch.append((keys[i][0], keys[i][1], out[i]))
            if len(batch) >= 50 or i == todo[-1]:
                self.store.put_many(encoder.name, ph, batch)
                batch = []
        return out  # type: ignore[return-value]

    def _index_segments(self, name: str) -> list[tuple[int, int, Any]]:
        strategy = self._strategy(name)
        reps = self.representations(name)
        n = len(reps)
        segments = self._segments.get(name)
        if segments and segments[-1][1] == n:
            return segments
        if segments and getattr(strategy, "decomposable", True):
            base = segments[0][1]
            if n - base <= max(32, base // 10):
                self._segments[name] = [segments[0], (base, n, strategy.prepare(reps[base:n]))]
                return self._segments[name]
        self._segments[name] = [(0, n, strategy.prepare(reps))]
        return self._segments[name]

    def prepared(self, name: str) -> Any:
        """The strategy's index over all case representations, as one object (merged if a
        retain left a second range)."""
        segments = self._index_segments(name)
        if len(segments) > 1:
            reps = self.representations(name)
            self._segments[name] = segments = [(0, len(reps), self._strategy(name).prepare(reps))]
        return segments[0][2]

    def similarity(self, name: str, representation: Representation) -> np.ndarray:
        """One strategy's scores of a representation against every case, in case order."""
        strategy = self._strategy(name)
        parts = [np.asarray(strategy.similarity(representation, prep), dtype=np.float64)
                 for start, end, prep in self._index_segments(name) if end > start]
        return np.concatenate(parts) if parts else np.zeros(0)

    def encode(self, demonstration: Demonstration, name: str) -> Representation:
        """One demonstration's representation, cached by image content."""
        if isinstance(demonstration, Case) and demonstration.id in self._index \
                and self.cases[self._index[demonstration.id]] is demonstration:
            return self.representations(name)[self._index[demonstration.id]]
        return self.cached_encode(self._strategy(name), [demonstration])[0]

    def _strategy(self, name: str) -> Strategy:
        if name not in self.strategies:
            raise VCBRError(f"strategy {name!r} is not configured; configured: "
                            f"{', '.join(self.strategies)}")
        return self.strategies[name]

    # -- retrieve ---------------------------------------------------------------------------
    def scores(self, target: Demonstration,
               reps: Mapping[str, Representation] | None = None) -> dict[str, np.ndarray]:
        """Every strategy's raw similarity of the target to every case (higher = closer)."""
        reps = reps or {n: self.encode(target, n) for n in self.strategies}
        return {name: self.similarity(name, reps[name]) for name in self.strategies}

    @property
    def selector(self) -> Any:
        if self._selector is None and self.config.selector:
            from meta.selectors import build_selector

            base = Path(self.config.source).parent if self.config.source != "<dict>" else None
            self._selector = build_selector(self.config.selector, list(self.strategies), self, base)
        return self._selector

    def retrieve(self, target: Demonstration, k: int = 1,
                 candidates: Sequence[str] | None = None) -> Retrieval:
        """The k best cases for a target, best first.

        ``candidates`` restricts the search to those case ids (the evaluation's protocols use it).
        """
        if not isinstance(target, Demonstration):
            raise VCBRError(f"a target must be a Demonstration, not {type(target).__name__}")
        if isinstance(k, bool) or not isinstance(k, int) or k < 1:
            raise VCBRError(f"k must be a positive integer, not {k!r}")
        if not self.cases:
            raise VCBRError(f"the case memory {self.name} is empty: retain a case first")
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
        notes = [note for n, s in self.strategies.items() if hasattr(s, "diagnose")
                 for note in s.diagnose(reps[n])]
        return Retrieval(target, cands, best, weights or dict(self.config.combine.weights), reps,
                         signals, notes)

    def weights_for(self, target: Demonstration, scores: dict[str, np.ndarray],
                    candidates: np.ndarray) -> tuple[dict[str, float] | None, dict[str, float]]:
        """Per-target strategy weights from the meta-selector (None: the config's weights), given
        every strategy's scores over the candidates (case indices ``candidates``)."""
        if self.config.combine.method != "selector" or self.selector is None:
            return None, {}
        labels = np.array([self.cases[i].label for i in candidates], dtype=object)
        return self.selector.weights(target, scores, labels)

    # -- retain -----------------------------------------------------------------------------
    def retain(self, case: Case) -> Case:
        """Add a case, persist it and cache its representations.

        On disk the images (and action model) are written under ``retained/<id>/`` first, then
        the manifest is replaced atomically, so a crash at any point leaves a library that opens
        with every case retained before. Returns the case as stored.
        """
        if not isinstance(case, Case):
            raise VCBRError(f"retain needs a Case, not {type(case).__name__}")
        if case.id in self._index:
            raise VCBRError(f"case {case.id}: field 'id' is a duplicate")
        case.load()  # fail before anything is written
        reps = {name: s.encode(case) for name, s in self.strategies.items()}
        stored = self._persist(case) if self.root is not None else case
        i = self._add(stored)
        for name, rep in reps.items():
            self._reprs[name][i] = rep
            self.store.put_many(name, params_hash(self.strategies[name]),
                                [(stored.id, stored.digest(), rep)])
        return stored

    def _persist(self, case: Case) -> Case:
        assert self.root is not None
        folder = self.root / "retained" / _safe(case.id)
        folder.mkdir(parents=True, exist_ok=True)
        paths = {}
        for key, src in (("initial", case.initial), ("final", case.final)):
            if src.path is not None and src.path.resolve().is_relative_to(self.root.resolve()):
                paths[key] = src.path
                continue
            ext = src.path.suffix.lower() if src.path is not None else ".png"
            dest = folder / f"{key}{ext}"
            if src.path is not None:
                shutil.copyfile(src.path, dest)
            elif not cv2.imwrite(str(dest), src.image):
                raise VCBRError(f"case {case.id}: cannot write {dest}")
            paths[key] = dest
        metadata = dict(case.metadata)
        if case.trajectory is not None:
            tpath = folder / "trajectory.csv"
            write_trajectory(tpath, case.trajectory)
            metadata["_trajectory_path"] = tpath.relative_to(self.root).as_posix()
        stored = Case(ImageSource(paths["initial"]), ImageSource(paths["final"]),
                      objects=list(case.objects), object_features=dict(case.object_features),
                      parameters=dict(case.parameters), trajectory=case.trajectory,
                      id=case.id, label=case.label, group=case.group, metadata=metadata)
        entries = [case_entry(c, self.root) for c in self.cases] + [case_entry(stored, self.root)]
        write_manifest(self.root, self.name, entries)
        return stored

    def save(self, library_dir: str | Path) -> "CaseMemory":
        """Write this memory's cases as a new library folder (images copied in) and open it."""
        root = Path(library_dir)
        if (root / MANIFEST).exists():
            raise VCBRError(f"{root} already holds a case library")
        write_manifest(root, self.name, [])
        memory = CaseMemory([], self.config, Store(root / STORE_NAME), root, self.name,
                            self.show_progress)
        for case in self.cases:
            memory.retain(case)
        return memory

    # -- reuse ------------------------------------------------------------------------------
    def reuse(self, retrieval: Retrieval, target: Demonstration, rank: int = 1) -> Reuse:
        """The retrieved case's action model mapped into the target's frame.

        The extension point of the reuse step: this minimal version estimates the 2-D similarity
        transform (rotation, uniform scale, translation) from the case's initial image to the
        target's with SIFT correspondences and RANSAC, and applies it to the trajectory's x, y
        columns (the first two). Other columns (height, gripper, ...) are kept.
        """
        if not 1 <= rank <= len(retrieval.candidates):
            raise VCBRError(f"rank {rank} is not in the retrieval (1..{len(retrieval.candidates)})")
        case = retrieval.candidates[rank - 1].case
        if case.trajectory is None:
            raise VCBRError(f"case {case.id} has no action model (trajectory) to reuse")
        matrix, inliers = similarity_transform(case.initial.image, target.initial.image)
        estimated = matrix is not None
        if matrix is None:
            matrix = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
        traj = case.trajectory.copy()
        traj[:, :2] = traj[:, :2] @ matrix[:, :2].T + matrix[:, 2]
        return Reuse(traj, matrix, inliers, estimated)

    # -- revise -----------------------------------------------------------------------------
    def revise(self, target: Demonstration, retrieval: Retrieval, label: str | None = None,
               correct: bool | None = None, retain_as: str | None = None) -> bool:
        """Record whether the retrieval was right; optionally retain the labelled target.

        Give the true ``label`` (correctness follows from the retrieved case's label) or
        ``correct`` directly. The record keeps each strategy's own top-1 and whether it was right
        (when the label is known), which the learned meta-selector trains on. With ``retain_as``
        (a new case id) and a label, the target joins the memory. Returns correctness.
        """
        if label is None and correct is None:
            raise VCBRError("revise needs the true label or correct=True/False")
        best = retrieval.best.case
        if correct is None:
            correct = best.label == label
        elif label is not None and (best.label == label) != correct:
            raise VCBRError(f"correct={correct} contradicts label {label!r} "
                            f"(the retrieved case is {best.label!r})")
        per_strategy = {}
        if label is not None:
            per_strategy = {n: self.case(cid).label == label
                            for n, cid in retrieval.strategy_best.items()}
        signals = retrieval.signals
        if not signals:  # the learned meta-selector trains on feedback: keep the target's signals
            from meta.ranking import ranking_signals
            from meta.signals import signals_of

            signals = signals_of(self, target)
            labels = np.array([c.label for c in self.cases], dtype=object)
            signals.update(ranking_signals(self.scores(target), labels))
        record = {"strategy_best": retrieval.strategy_best, "strategy_correct": per_strategy,
                  "signals": signals, "retrieved_label": best.label}
        self.store.add_feedback(target.digest(), best.id, bool(correct), label, record)
        if retain_as is not None:
            if label is None:
                raise VCBRError("retaining a revised target needs its label")
            self.retain(Case(target.initial, target.final, objects=list(target.objects),
                             object_features=dict(target.object_features),
                             parameters=dict(target.parameters), trajectory=target.trajectory,
                             id=retain_as, label=label))
        return bool(correct)

    def feedback(self) -> list[dict[str, Any]]:
        return self.store.feedback()


def _config(config: Config | str | Path | None) -> Config:
    if config is None:
        return Config.default()
    if isinstance(config, Config):
        return config
    return Config.load(config)


def _safe(case_id: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", case_id).strip("._") or "case"


def similarity_transform(src: np.ndarray, dst: np.ndarray,
                         min_inliers: int = 4) -> tuple[np.ndarray | None, int]:
    """2 x 3 similarity transform mapping ``src`` pixel coordinates to ``dst`` (SIFT + RANSAC)."""
    sift = cv2.SIFT_create()
    ka, da = sift.detectAndCompute(to_grey(src), None)
    kb, db = sift.detectAndCompute(to_grey(dst), None)
    if da is None or db is None or len(ka) < 2 or len(kb) < 2:
        return None, 0
    pairs = cv2.BFMatcher(cv2.NORM_L2).knnMatch(da, db, k=2)
    good = [p[0] for p in pairs if len(p) == 2 and p[0].distance < 0.75 * p[1].distance]
    if len(good) < min_inliers:
        return None, 0
    a = np.float32([ka[m.queryIdx].pt for m in good])
    b = np.float32([kb[m.trainIdx].pt for m in good])
    matrix, mask = cv2.estimateAffinePartial2D(a, b, method=cv2.RANSAC, ransacReprojThreshold=5.0)
    inliers = int(mask.sum()) if mask is not None else 0
    if matrix is None or inliers < min_inliers:
        return None, inliers
    return matrix.astype(np.float64), inliers
