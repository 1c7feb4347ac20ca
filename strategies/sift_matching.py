"""SIFT feature matching (paper section 4.2): retrieve the case that shares the most features.

The score of a case is |(U_i & C_i) | (U_f & C_f)|: the target's initial-state features matched
in the case's initial image plus its final-state features matched in the case's final image,
under the matcher mode of strategies/sift.py. ``score: normalised`` divides that count by
sqrt(|U| |C|) (U, C all features of target and case), since a raw count favours busy images.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Sequence

import numpy as np

from cbr.case import Case, Demonstration
from cbr.protocols import Field, Figure, Layout, Representation, StrategyBase
from cbr.registry import check_params, choice, ranged
from strategies.figures import as_bgr, draw_matches
from strategies.photometric import NORMALISE
from strategies.sift import (MODES, SiftFeatures, extract, make_sift, match_pair,
                             match_segments, verify)

STATES = ("initial", "final")


@dataclass
class SiftIndex:
    """All cases' descriptors of one state, concatenated (non-empty images only)."""

    descriptors: np.ndarray   # (M, 128) uint8
    points: np.ndarray        # (M, 2)
    starts: np.ndarray        # segment start of each non-empty case
    owners: np.ndarray        # case index of each segment
    counts: np.ndarray        # features per case (all cases)


@dataclass
class SiftParamsMixin:
    working_size: list = ranged([300, 180], 16, 4096, length=(2, 2))
    nfeatures: int = ranged(400, 0, 100000)
    n_octave_layers: int = ranged(3, 1, 8)
    contrast_threshold: float = ranged(0.04, 0.0, 1.0)
    edge_threshold: float = ranged(10.0, 1.0, 1000.0)
    sigma: float = ranged(1.6, 0.1, 10.0)
    matcher: str = choice("ratio", MODES)
    ratio: float = ranged(0.8, 0.01, 1.0)
    ransac_threshold: float = ranged(8.0, 0.1, 1000.0)
    min_verify: int = ranged(4, 2, 1000)
    #: camera robustness (strategies/photometric.py, docs/camera.md): intensity normalisation and
    #: a Gaussian pre-filter (sigma px at the working size) before SIFT, library and target alike
    normalise: str = choice("none", NORMALISE)
    prefilter: float = ranged(0.0, 0.0, 8.0)

    def _sift(self):
        return make_sift(self.nfeatures, self.n_octave_layers, self.contrast_threshold,
                         self.edge_threshold, self.sigma)

    def memory_estimate(self) -> int:
        """Bytes of OpenCV's SIFT scale space of one image: the image doubled, then per octave
        n_octave_layers + 3 Gaussian and + 2 difference images of float32 (4/3 over octaves)."""
        w, h = (int(v) for v in self.working_size)
        return int(4 * (2 * w) * (2 * h) * (2 * self.n_octave_layers + 5) * 4 / 3)

    def features(self, img: np.ndarray, blur: int = 1) -> SiftFeatures:
        return extract(self._sift(), img, self.working_size, blur, self.normalise, self.prefilter)

    def match(self, a: SiftFeatures, b: SiftFeatures) -> tuple[np.ndarray, np.ndarray]:
        return match_pair(a, b, self.matcher, self.ratio, self.ransac_threshold, self.min_verify)


@dataclass
class SiftMatchingStrategy(SiftParamsMixin, StrategyBase):
    """SIFT feature matching; every field is a YAML parameter (docs/sift.md)."""

    name: ClassVar[str] = "sift-matching"
    version: ClassVar[str] = "1"
    score_params: ClassVar[tuple[str, ...]] = ("matcher", "ratio", "ransac_threshold", "min_verify",
                                               "score")
    prepared_types: ClassVar[tuple[type, ...]] = (SiftIndex,)   # saved beside the cache
    score: str = choice("normalised", ("count", "normalised"))

    def __post_init__(self) -> None:
        check_params(self)

    def layout(self) -> Layout:
        return {f"{state}/{part}": spec for state in STATES for part, spec in
                (("points", Field("float32", (None, 2))), ("descriptors", Field("uint8", (None, 128))))}

    def encode(self, demonstration: Demonstration) -> Representation:
        rep: Representation = {}
        for state, src in zip(STATES, (demonstration.initial, demonstration.final)):
            f = self.features(src.image)
            rep[f"{state}/points"] = f.points
            rep[f"{state}/descriptors"] = f.descriptors
        return rep

    @staticmethod
    def state_features(rep: Representation, state: str) -> SiftFeatures:
        return SiftFeatures(rep[f"{state}/points"], rep[f"{state}/descriptors"])

    def prepare(self, case_reprs: Sequence[Representation]) -> dict[str, SiftIndex]:
        index = {}
        for state in STATES:
            descs = [r[f"{state}/descriptors"] for r in case_reprs]
            pts = [r[f"{state}/points"] for r in case_reprs]
            counts = np.array([len(d) for d in descs], dtype=np.int64)
            owners = np.nonzero(counts)[0]
            starts = np.concatenate([[0], np.cumsum(counts[owners])[:-1]]).astype(np.int64)
            index[state] = SiftIndex(
                np.concatenate(descs) if descs else np.zeros((0, 128), np.uint8),
                np.concatenate(pts) if pts else np.zeros((0, 2), np.float32),
                starts if len(owners) else np.zeros(0, np.int64), owners, counts)
        return index

    def match_counts(self, target: Representation, index: dict[str, SiftIndex],
                     mode: str | None = None) -> dict[str, np.ndarray]:
        """Matched-feature count of every case, per state, under ``mode`` (default: matcher)."""
        mode = mode or self.matcher
        out = {}
        for state in STATES:
            idx = index[state]
            n_cases = len(idx.counts)
            counts = np.zeros(n_cases)
            q = self.state_features(target, state)
            if len(q) and len(idx.owners):
                m = match_segments(q.descriptors, idx.descriptors, idx.starts, self.ratio)
                keep = np.ones(len(m.query), bool) if mode == "paper" else m.ratio_ok
                qi, bj, seg = m.query[keep], m.base[keep], m.segment[keep]
                if mode == "verified":
                    inlier = np.zeros(len(qi), bool)
                    order = np.argsort(seg, kind="stable")
                    bounds = np.searchsorted(seg[order], np.arange(len(idx.owners) + 1))
                    for s in np.nonzero(np.diff(bounds) >= max(2, self.min_verify))[0]:
                        sel = order[bounds[s]:bounds[s + 1]]
                        inlier[sel] = verify(q.points[qi[sel]], idx.points[bj[sel]],
                                             self.ransac_threshold, self.min_verify)
                    seg = seg[inlier]
                counts = np.bincount(idx.owners[seg], minlength=n_cases).astype(np.float64)
            out[state] = counts
        return out

    def similarity(self, target_repr: Representation, prepared: dict[str, SiftIndex]) -> np.ndarray:
        counts = self.match_counts(target_repr, prepared)
        total = counts["initial"] + counts["final"]
        if self.score == "count":
            return total
        n_target = sum(len(target_repr[f"{s}/points"]) for s in STATES)
        n_case = prepared["initial"].counts + prepared["final"].counts
        denom = np.sqrt(float(n_target) * n_case)
        return np.divide(total, denom, out=np.zeros_like(total), where=denom > 0)

    def diagnose(self, rep: Representation) -> list[str]:
        notes = []
        for state in STATES:
            if len(rep[f"{state}/points"]) == 0:
                notes.append(f"sift-matching: the {state} image has no SIFT features; "
                             f"it can match nothing")
        return notes

    def explain(self, target_repr: Representation, case_repr: Representation,
                target: Demonstration, case: Case) -> list[Figure]:
        """Per state, the target's image beside the case's with the matched features joined
        (the paper's Fig. 3e)."""
        out = []
        for state, tsrc, csrc in (("initial", target.initial, case.initial),
                                  ("final", target.final, case.final)):
            ft, fc = self.state_features(target_repr, state), self.state_features(case_repr, state)
            qi, bj = self.match(ft, fc)
            note = None
            if len(ft) == 0 or len(fc) == 0:
                note = f"no SIFT features in the {'target' if len(ft) == 0 else 'case'} {state} image"
            img = draw_matches(as_bgr(tsrc.image, self.working_size), as_bgr(csrc.image, self.working_size),
                               ft.points[qi], fc.points[bj],
                               f"{self.name} ({self.matcher}), {state}: {len(qi)} matched features "
                               f"(target {len(ft)}, case {len(fc)})", note)
            out.append(Figure(f"{self.name}-{state}.png", img,
                              f"Target {state} state (left) and case {case.id} (right): "
                              f"{len(qi)} shared features.", {"matches": int(len(qi))}))
        return out
