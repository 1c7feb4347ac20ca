"""Confidence: how likely a retrieval's label is right, a probability in [0, 1].

One job: turn a retrieval's *label margin* (the combined score of the best case minus the best
combined score of a case with another label; 0 when those tie) into P(the label is right),
calibrated on the library itself. The calibration retrieves a fixed sample of the library's own
cases, each left out of its own candidates, records each one's margin and whether its label came
out right, and fits an isotonic regression of right on margin (scikit-learn: monotone, no shape
assumed). The combined scores are z-scores or weights that mean nothing on their own (a 7.58
says nothing to a user); the probability does, and it is measured on the cases a target will be
compared with.

Choices (docs/api.md): at most ``sample`` cases (default 100, the ones whose content digests
sort first, so the same library gives the same sample; saved beside the prepared indexes,
``.vcbr-index/confidence-<key>.json``, keyed by the config and the sample, with a SHA-256 of its
content checked on reading, so a command pays for it once), at least ``min_cases`` (default 10)
for a calibration at all: a smaller library answers ``confidence = None``. The fitted values are
kept away from 0 and 1 by one pseudo-count each way (a sample of 100 cannot show certainty). A
calibration is remade when the library has grown or shrunk by a tenth since.

>>> c = Confidence.fit(np.array([0.0, 0.1, 0.2, 1.0, 2.0, 3.0] * 3), np.array([0, 0, 1, 1, 1, 1] * 3, bool))
>>> round(c(0.0), 2), round(c(2.5), 2)
(0.05, 0.95)
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

log = logging.getLogger(__name__)
CONFIDENCE_FORMAT = "visual-cbr/confidence"


def label_margin(scores: np.ndarray, labels: Sequence[str]) -> float:
    """The best score minus the best score of a case whose label is not the best case's
    (``scores`` ordered best first, ``labels`` the same cases' labels); inf when every case
    carries one label."""
    if len(scores) == 0:
        return 0.0
    other = next((float(s) for s, lab in zip(scores, labels) if lab != labels[0]), None)
    return float("inf") if other is None else max(0.0, float(scores[0]) - other)


@dataclass
class Confidence:
    """An isotonic map from label margin to P(right), fitted on ``n`` of the library's cases."""

    margins: np.ndarray       # the fitted breakpoints, increasing
    probabilities: np.ndarray
    n: int
    cases: int = 0            # the library's size when it was fitted

    @classmethod
    def fit(cls, margins: np.ndarray, correct: np.ndarray, cases: int = 0) -> "Confidence":
        from sklearn.isotonic import IsotonicRegression

        m = np.asarray(margins, dtype=np.float64)
        finite = np.isfinite(m)
        top = float(m[finite].max()) + 1.0 if finite.any() else 1.0
        m = np.where(finite, m, top)                         # one label everywhere: the far end
        y = np.asarray(correct, dtype=np.float64)
        iso = IsotonicRegression(increasing=True, out_of_bounds="clip").fit(m, y)
        grid = np.unique(m)
        p = iso.predict(grid)
        n = len(m)
        p = (p * n + 1.0) / (n + 2.0)                        # one pseudo-count each way
        return cls(grid, p, n, cases)

    def __call__(self, margin: float) -> float:
        if not np.isfinite(margin):
            return float(self.probabilities[-1])
        return float(np.interp(margin, self.margins, self.probabilities))

    def stale(self, cases: int) -> bool:
        """Whether a library of ``cases`` cases has drifted a tenth from the one fitted on."""
        return abs(cases - self.cases) > 0.1 * max(self.cases, 1)


def _checksum(key: str, margins: list, right: list, cases: int) -> str:
    text = json.dumps([key, margins, right, cases], separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def load_samples(path: Path | None, key: str) -> tuple[np.ndarray, np.ndarray, int] | None:
    """The saved (margins, right, cases) of a calibration under ``key``, or None (missing,
    another key, damaged: then it is made again)."""
    if path is None or not path.is_file() or path.is_symlink() or path.stat().st_size > 1 << 20:
        return None
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        margins, right, cases = doc["margins"], doc["right"], int(doc["cases"])
        if doc.get("format") != CONFIDENCE_FORMAT or doc.get("key") != key or \
                doc.get("sha256") != _checksum(key, margins, right, cases):
            return None
        m = np.array([float("inf") if v is None else float(v) for v in margins])
        return m, np.array(right, dtype=bool), cases
    except (OSError, ValueError, KeyError, TypeError) as exc:
        log.info("the confidence calibration %s is not usable (%s); it is made again", path, exc)
        return None


def save_samples(path: Path | None, key: str, margins: np.ndarray, right: np.ndarray, cases: int) -> None:
    """Write a calibration's samples atomically (None for an infinite margin); best effort."""
    if path is None:
        return
    m = [None if not np.isfinite(v) else float(v) for v in margins]
    r = [bool(v) for v in right]
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump({"format": CONFIDENCE_FORMAT, "key": key, "cases": cases, "margins": m, "right": r,
                       "sha256": _checksum(key, m, r, cases)}, fh)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as exc:
        log.info("the confidence calibration is not saved (%s)", exc)
