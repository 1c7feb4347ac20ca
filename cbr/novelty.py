"""Abstention: a target too far from every case is answered "abstained", not with a label.

For each voting strategy the target's best raw score over the candidates is compared with a
*calibration* of that strategy on the library itself: every case's own nearest-other-case score
(its best score against the rest of the library, itself left out). The strategies' verdicts are
combined into *one* conformal test, so that m strategies do not multiply the error rate:

- per strategy, a score is put on the scale of the calibration's own spread,
  u = (score - lower quartile) / (interquartile range);
- a demonstration's statistic is its lowest u over the voting strategies (the strategy that
  finds it least typical decides, so a blank image that only one strategy sees through still
  counts), computed alike for the target and for each of the n calibration cases;
- the target's p-value is p = (1 + #{cases whose statistic <= the target's}) / (n + 1), and the
  memory abstains when p <= ``alpha``, or when a strategy's best score is under its
  ``min_similarity`` (a raw floor per strategy, off by default).

``alpha`` is a rate chosen beforehand, not a threshold fitted to data: if a target is
exchangeable with the library's cases, P(abstain) <= alpha, whatever the number of strategies.
The smallest p the test can give is 1 / (n + 1), so it rests on at least ceil(1 / alpha) - 1
cases (99 at the default 0.01): **a smaller library never abstains by its calibration** (only its
``min_similarity`` floors apply), and says so once in the log and in every verdict's ``note``;
raise ``alpha`` to abstain on a small library (with 12 cases the rate can be no lower than 1/13).
docs/serve.md reports the rate measured on demonstrations the calibration never saw, and on
blank, noise and unrelated images.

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

>>> cal = {"a": np.array([0.2, 0.5, 0.4, 0.9] * 30), "b": np.linspace(1, 2, 120)}
>>> judge({"a": 0.0, "b": 1.5}, cal, AbstainSpec(alpha=0.01)).abstained
True
>>> judge({"a": 0.45, "b": 1.5}, cal, AbstainSpec(alpha=0.01)).abstained
False
>>> judge({"a": 0.0, "b": 1.5}, {n: c[:12] for n, c in cal.items()}, AbstainSpec(alpha=0.01)).note
'abstention is off: its calibration rests on 12 cases, and a rate of 0.01 needs at least 99'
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
    (``novelty``: (1 + #calibration scores <= it) / (n + 1), small = novel). ``p`` is the combined
    test's p-value (None when it could not run) and ``note`` says when and why it could not."""

    abstained: bool
    reason: str
    novelty: dict[str, float]
    p: float | None = None
    note: str = ""


def min_cases(alpha: float) -> int:
    """The fewest calibration cases with which a test at rate ``alpha`` can abstain at all."""
    return max(1, math.ceil(1.0 / alpha - 1e-9) - 1) if alpha > 0 else 0


def _spread(cal: np.ndarray) -> tuple[float, float]:
    """The lower quartile and interquartile range of a strategy's calibration scores (the range
    falls back to the standard deviation, then 1, when the scores are mostly tied)."""
    q1, q3 = np.quantile(cal, [0.25, 0.75])
    scale = float(q3 - q1)
    if not scale > 1e-12:
        scale = float(np.std(cal)) if np.std(cal) > 1e-12 else 1.0
    return float(q1), scale


def judge(best: Mapping[str, float], calibration: Mapping[str, np.ndarray],
          spec: AbstainSpec) -> Verdict:
    """The verdict for a target whose best raw score per voting strategy is ``best``; the
    strategies' calibration arrays hold the same cases in the same order."""
    reasons: list[str] = []
    novelty: dict[str, float] = {}
    for name in best:
        s = best[name]
        floor = spec.min_similarity.get(name)
        if floor is not None and not s >= floor:
            reasons.append(f"{name}: best score {s:.3g} is under min_similarity {floor:g}")
    voters = [n for n in best if n in calibration and len(calibration[n])]
    cals = {n: np.asarray(calibration[n], dtype=np.float64) for n in voters}
    for name in voters:
        novelty[name] = float((1 + np.count_nonzero(cals[name] <= float(best[name]))) / (len(cals[name]) + 1))
    p, note = None, ""
    sizes = {len(c) for c in cals.values()}
    if voters and len(sizes) == 1:
        n = sizes.pop()
        if n < min_cases(spec.alpha):
            note = (f"abstention is off: its calibration rests on {n} cases, and a rate of "
                    f"{spec.alpha:g} needs at least {min_cases(spec.alpha)}")
        else:
            spread = {m: _spread(cals[m]) for m in voters}
            u_cases = np.min([(cals[m] - spread[m][0]) / spread[m][1] for m in voters], axis=0)
            u_target = min((float(best[m]) - spread[m][0]) / spread[m][1] for m in voters)
            p = float((1 + np.count_nonzero(u_cases <= u_target)) / (n + 1))
            if p <= spec.alpha:
                reasons.append(f"p = {p:.2g} <= alpha {spec.alpha:g} over {n} cases")
                reasons.extend(_evidence(best, cals, voters))
    elif voters:
        note = "abstention is off: the strategies' calibrations do not hold the same cases"
    if reasons:
        return Verdict(True, "too far from every case: " + "; ".join(reasons), novelty, p, note)
    return Verdict(False, "", novelty, p, note)


def _evidence(best: Mapping[str, float], cals: Mapping[str, np.ndarray], voters: Sequence[str]) -> list[str]:
    """Per strategy whose best score is below all of the library's own, that fact; else the
    strategy that found the target least typical."""
    below = [f"{m}: best score {float(best[m]):.3g} is below {float(cals[m].min()):.3g}, the lowest "
             f"of the {len(cals[m])} cases' own nearest-case scores" for m in voters
             if float(best[m]) < float(cals[m].min())]
    if below:
        return below
    m = min(voters, key=lambda v: (np.count_nonzero(cals[v] <= float(best[v])), v))
    return [f"{m}: best score {float(best[m]):.3g} is at or below {np.count_nonzero(cals[m] <= float(best[m]))} "
            f"of the {len(cals[m])} cases' own nearest-case scores"]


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
