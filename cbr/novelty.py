"""Abstention: a target too far from every case is answered "abstained", not with a label.

For each voting strategy the target's best raw score over the candidates is compared with a
*calibration* of that strategy on the library itself: every case's own nearest-other-case score
(its best score against the rest of the library, itself left out). If the target's best score is
below the k-th lowest of those n scores, the strategy finds it novel, with

    k = max(1, floor(alpha / m * (n + 1)))

(m voting strategies). The memory abstains when any voting strategy finds the target novel, or
when a strategy's best score is under its ``min_similarity`` (a raw floor per strategy, off by
default). ``alpha`` is a rate chosen beforehand, not a threshold fitted to data: if a target is
exchangeable with the library's cases, P(one strategy finds it novel) <= k / (n + 1), so the
false-abstention rate is at most max(alpha, m / (n + 1)) (the union bound over the strategies;
a library of six cases cannot do better than 1 / 7 per strategy). docs/serve.md reports the rate
measured on demonstrations the calibration never saw, and on blank, noise and unrelated images.

The calibration costs one scoring per case and strategy once, for at most ``calibration_cases``
of them (default 1,000): beyond that, the cases whose content digests sort first, a sample fixed
by content and as exchangeable with a target as the whole library, so the bound holds with n
the sample's size; it keeps a memory of 10,000 cases from scoring every case against every
other when it opens (O(n^2)). It is saved beside the prepared
index (``.vcbr-index/<strategy>-<key>.calibration.json``, keyed like the index and by content
digest, with a SHA-256 of its content checked on reading: a damaged or edited file is recomputed,
never trusted). A retained case gets its own entry with one more scoring; the other cases' entries are
not raised by it (their nearest case may now be the new one), which can only make abstaining
slightly rarer; a removed case's entry is dropped.

>>> threshold(np.array([0.2, 0.5, 0.4, 0.9]), alpha=0.05, voters=1)
(0.2, 1)
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np

from cbr.errors import StoreError
from cbr.files import read_json

log = logging.getLogger(__name__)
CALIBRATION_FORMAT = "visual-cbr/calibration"
MAX_CALIBRATION_BYTES = 256 << 20


@dataclass(frozen=True)
class AbstainSpec:
    """The ``abstain:`` section of a config (docs/configuration.md)."""

    alpha: float = 0.01
    strategies: tuple[str, ...] = ()              # voting strategies; empty: every configured one
    min_similarity: dict[str, float] = field(default_factory=dict)
    calibration_cases: int = 1000     # at most this many cases are calibrated (a fixed sample)


@dataclass
class Verdict:
    """Whether to abstain, why, and per strategy how typical the target's best score is
    (``novelty``: (1 + #calibration scores <= it) / (n + 1), small = novel)."""

    abstained: bool
    reason: str
    novelty: dict[str, float]


def threshold(calibration: np.ndarray, alpha: float, voters: int) -> tuple[float, int]:
    """The k-th lowest calibration score and k (see the module docstring)."""
    c = np.sort(np.asarray(calibration, dtype=np.float64))
    k = max(1, int(math.floor(alpha / max(1, voters) * (len(c) + 1))))
    k = min(k, len(c))
    return float(c[k - 1]), k


def judge(best: Mapping[str, float], calibration: Mapping[str, np.ndarray],
          spec: AbstainSpec) -> Verdict:
    """The verdict for a target whose best raw score per voting strategy is ``best``."""
    reasons: list[str] = []
    novelty: dict[str, float] = {}
    voters = [n for n in best if n in calibration and len(calibration[n])]
    for name in best:
        s = best[name]
        floor = spec.min_similarity.get(name)
        if floor is not None and not s >= floor:
            reasons.append(f"{name}: best score {s:.3g} is under min_similarity {floor:g}")
    for name in voters:
        cal, s = np.asarray(calibration[name], dtype=np.float64), float(best[name])
        novelty[name] = float((1 + np.count_nonzero(cal <= s)) / (len(cal) + 1))
        thr, k = threshold(cal, spec.alpha, len(voters))
        if s < thr:
            which = "the lowest" if k == 1 else f"the {_ordinal(k)} lowest"
            reasons.append(f"{name}: best score {s:.3g} is below {thr:.3g}, {which} of the "
                           f"{len(cal)} cases' own nearest-case scores")
    if reasons:
        return Verdict(True, "too far from every case: " + "; ".join(reasons), novelty)
    return Verdict(False, "", novelty)


def _ordinal(k: int) -> str:
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


class Calibration:
    """Per strategy, each case's nearest-other-case score, by content digest."""

    def __init__(self, name: str, key: str, folder: Path | None):
        self.name = name
        self.key = key
        safe = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name)
        self.path = folder / f"{safe}-{key}.calibration.json" if folder is not None else None
        self.by_digest: dict[str, float] = {}
        self.variant = ""
        self._chosen: tuple[tuple[int, int, int], list[int]] | None = None
        self._loaded = False
        self._dirty = False

    def put(self, digest: str, score: float) -> None:
        """A case's score computed ahead (before it joins the memory); saved with the next."""
        if not self._loaded:
            self._load()
        if digest not in self.by_digest:
            self.by_digest[digest] = float(score)
            self._dirty = True

    def alias(self, digest: str, other: str) -> None:
        """The case whose content digest was ``digest`` is now stored as ``other`` (its image
        files, written, hash otherwise than its arrays did)."""
        if not self._loaded:
            self._load()
        if digest in self.by_digest and other not in self.by_digest:
            self.by_digest[other] = self.by_digest[digest]
            self._dirty = True

    def _load(self) -> None:
        self._loaded = True
        if self.path is None or not os.path.lexists(self.path):
            return
        try:   # a regular file, bounded, its JSON nesting checked first (cbr/files.py)
            doc = read_json(self.path, MAX_CALIBRATION_BYTES, 8, "calibration", StoreError,
                            inside=self.path.parent.parent)     # the library folder
            if doc.get("format") == CALIBRATION_FORMAT and doc.get("key") == self.key:
                scores = {str(d): float(s) for d, s in doc["scores"].items()}
                if not all(math.isfinite(v) for v in scores.values()):
                    raise ValueError("a score is NaN or infinite")
                variant = str(doc.get("variant", ""))
                if doc.get("sha256") != _checksum(self.key, variant, scores):
                    raise ValueError("its SHA-256 does not match its scores (damaged or edited)")
                self.by_digest, self.variant = scores, variant
        except (StoreError, ValueError, KeyError, TypeError, AttributeError) as exc:
            log.warning("%s: the abstention calibration %s is not usable (%s); it is computed "
                        "again", self.name, self.path, exc)

    def scores(self, digests: Sequence[str], nearest: Callable[[int], float],
               progress: Callable[[int], None] | None = None, limit: int | None = None,
               variant: str = "") -> np.ndarray:
        """The calibration scores of every case, or of the ``limit`` cases whose digests sort
        first; missing ones computed by ``nearest(position)`` (the best score of that case
        against all the others) and saved. Scores made under another ``index_variant`` of the
        strategy are dropped first."""
        if not self._loaded:
            self._load()
        if variant != self.variant:
            self.by_digest, self.variant = {}, variant
        if limit is not None and limit < len(digests):
            key = (hash(tuple(digests)), len(digests), limit)   # sorting 10,000 costs 4 ms
            if self._chosen is None or self._chosen[0] != key:
                self._chosen = (key, sorted(range(len(digests)), key=digests.__getitem__)[:limit])
            chosen = self._chosen[1]
            digests = [digests[i] for i in chosen]
        else:
            chosen = list(range(len(digests)))
        missing = [j for j, d in enumerate(digests) if d not in self.by_digest]
        if progress is not None and missing:
            progress(len(missing))
        for j in missing:
            self.by_digest[digests[j]] = float(nearest(chosen[j]))
        if missing or self._dirty:
            self._dirty = False
            self._save()
        return np.array([self.by_digest[d] for d in digests], dtype=np.float64)

    def _save(self) -> None:
        if self.path is None:
            return
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=f".{self.path.name}.", suffix=".tmp")
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                json.dump({"format": CALIBRATION_FORMAT, "key": self.key, "variant": self.variant,
                           "sha256": _checksum(self.key, self.variant, self.by_digest),
                           "scores": self.by_digest}, fh)
            os.chmod(tmp, 0o644)
            os.replace(tmp, self.path)
        except OSError as exc:
            log.info("%s: the abstention calibration is not saved (%s)", self.name, exc)


def _checksum(key: str, variant: str, scores: Mapping[str, float]) -> str:
    """SHA-256 of a calibration's content, written with it and checked on reading: a flipped
    digit would otherwise change which retrievals abstain, silently."""
    text = json.dumps([key, variant, sorted(scores.items())], separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
