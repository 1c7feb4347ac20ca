"""SIFT feature transformation (paper section 4.3): compare how features move from S_i to S_f.

Each demonstration's S_i features are matched to its own S_f features (the matcher of
cbr/strategies/sift.py); a match is a transformation <<sx, sy>, theta, l>: start position, angle
and length of the displacement. Two transformations differ by

    diff = w_loc * |start_u - start_c| + w_ang * angle(theta_u, theta_c) + w_len * |l_u - l_c|

with start positions divided by the image width and height, the angle wrapped to [0, pi] and
divided by pi, and lengths divided by the image diagonal, so each term lies in [0, 1] (the
location term in [0, sqrt 2]). For every target transformation the closest case transformation
counts; their sum is the distance at one blur level. Levels: normalised box filter whose kernel
doubles per level (1, 2, 4, ... px). ``combine_levels: min`` takes a case's smallest distance at
any level (the paper's pseudo-code), ``sum`` adds the levels. Similarity = 1 / (1 + distance / n),
n the target's mean transformation count over its non-empty levels: a positive constant per
target, so the ranking is exactly the distance ranking.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, Sequence

import numpy as np

from cbr.case import Case, Demonstration
from cbr.protocols import Field, Figure, Layout, Representation, StrategyBase
from cbr.registry import check_params, choice, ranged
from cbr.strategies.figures import as_bgr, draw_arrows, side_by_side, stacked
from cbr.strategies.sift import SiftParamsMixin, nearest_collapse

_CHUNK = 1 << 22


def transformations(src: np.ndarray, dst: np.ndarray, width: float, height: float) -> np.ndarray:
    """(m, 4) float32 rows <sx/W, sy/H, theta, l/diagonal> of matched point pairs."""
    d = dst.astype(np.float64) - src.astype(np.float64)
    out = np.empty((len(src), 4), dtype=np.float32)
    out[:, 0] = src[:, 0] / width
    out[:, 1] = src[:, 1] / height
    out[:, 2] = np.arctan2(d[:, 1], d[:, 0])
    out[:, 3] = np.hypot(d[:, 0], d[:, 1]) / math.hypot(width, height)
    return out


HIST_BINS = (4, 3, 8, 3)   # start x, start y, angle, length: the shortlist's coarse histogram


def histograms(t: np.ndarray, owner: np.ndarray, n_cases: int) -> np.ndarray:
    """Per case, the unit-length histogram (n_cases, 288) of its transformations <x, y, theta,
    l> over a coarse grid: 4 x 3 start cells, 8 directions, 3 lengths (up to a third of the
    diagonal, then beyond)."""
    bx, by, ba, bl = HIST_BINS
    ix = np.clip((t[:, 0] * bx).astype(np.int64), 0, bx - 1)
    iy = np.clip((t[:, 1] * by).astype(np.int64), 0, by - 1)
    ia = np.clip(((t[:, 2] + math.pi) / (2 * math.pi) * ba).astype(np.int64), 0, ba - 1)
    il = np.clip((t[:, 3] * 3 * bl).astype(np.int64), 0, bl - 1)
    size = bx * by * ba * bl
    flat = owner.astype(np.int64) * size + ((ix * by + iy) * ba + ia) * bl + il
    h = np.bincount(flat, minlength=n_cases * size).astype(np.float32).reshape(n_cases, size)
    norm = np.linalg.norm(h, axis=1, keepdims=True)
    return np.divide(h, norm, out=h, where=norm > 0)


@dataclass
class TransformationIndex:
    transforms: np.ndarray   # (M, 4) all non-empty cases' transformations of one level
    starts: np.ndarray       # segment start per non-empty case
    owners: np.ndarray       # case index per segment
    n_cases: int
    hist: np.ndarray | None = None   # (n_cases, 288) histograms when the shortlist is in use

    def restricted(self, cases: np.ndarray) -> "TransformationIndex":
        """The index of ``cases`` (sorted case indices) only, case numbers kept."""
        segment_of = np.full(self.n_cases, -1, np.int64)
        segment_of[self.owners] = np.arange(len(self.owners))
        seg = segment_of[cases]
        seg = seg[seg >= 0]
        ends = np.append(self.starts[1:], len(self.transforms))
        lo, lengths = self.starts[seg], (ends - self.starts)[seg]
        local = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.int64)
        rows = np.repeat(lo - local, lengths) + np.arange(int(lengths.sum()))
        return TransformationIndex(self.transforms[rows], local, self.owners[seg], self.n_cases)


@dataclass
class SiftTransformationStrategy(SiftParamsMixin, StrategyBase):
    """SIFT feature transformations; every field is a YAML parameter (docs/sift.md)."""

    name: ClassVar[str] = "sift-transformation"
    version: ClassVar[str] = "1"
    score_params: ClassVar[tuple[str, ...]] = ("w_loc", "w_ang", "w_len", "combine_levels",
                                               "shortlist", "shortlist_min_cases")
    prepared_types: ClassVar[tuple[type, ...]] = (TransformationIndex,)   # saved beside the cache
    blur_levels: int = ranged(7, 1, 10)
    w_loc: float = ranged(1.0, 0.0, 1000.0)
    w_ang: float = ranged(1.0, 0.0, 1000.0)
    w_len: float = ranged(1.0, 0.0, 1000.0)
    combine_levels: str = choice("min", ("min", "sum"))
    shortlist: int = ranged(500, 0, 100000)
    shortlist_min_cases: int = ranged(2000, 0, 10**9)

    def __post_init__(self) -> None:
        check_params(self)

    def uses_shortlist(self, n_cases: int) -> bool:
        return self.shortlist > 0 and n_cases > max(self.shortlist, self.shortlist_min_cases)

    @property
    def max_diff(self) -> float:
        """The largest possible diff: the cost of a target transformation with no partner."""
        return self.w_loc * math.sqrt(2.0) + self.w_ang + self.w_len

    def layout(self) -> Layout:
        out: dict[str, Field] = {"collapse": Field("int32", (2,))}
        for level in range(self.blur_levels):
            out[f"L{level}/t"] = Field("float32", (None, 4))
            out[f"L{level}/src"] = Field("float32", (None, 2))
            out[f"L{level}/dst"] = Field("float32", (None, 2))
            out[f"L{level}/features"] = Field("int32", (2,))
        return out

    def encode(self, demonstration: Demonstration) -> Representation:
        w, h = (float(v) for v in self.working_size)
        rep: Representation = {}
        for level in range(self.blur_levels):
            blur = 2 ** level
            fi = self.features(demonstration.initial.image, blur)
            ff = self.features(demonstration.final.image, blur)
            qi, bj = self.match(fi, ff)
            rep[f"L{level}/t"] = transformations(fi.points[qi], ff.points[bj], w, h)
            rep[f"L{level}/src"] = fi.points[qi]
            rep[f"L{level}/dst"] = ff.points[bj]
            rep[f"L{level}/features"] = np.array([len(fi), len(ff)], dtype=np.int32)
            if level == 0:
                rep["collapse"] = np.array(nearest_collapse(fi, ff), dtype=np.int32)
        return rep

    def prepare(self, case_reprs: Sequence[Representation]) -> list[TransformationIndex]:
        per_level: list[list[np.ndarray]] = [[] for _ in range(self.blur_levels)]
        for r in case_reprs:          # one pass: ``case_reprs`` may load the cases lazily
            for level in range(self.blur_levels):
                per_level[level].append(r[f"L{level}/t"])
        out = []
        for level in range(self.blur_levels):
            ts = per_level[level]
            counts = np.array([len(t) for t in ts], dtype=np.int64)
            owners = np.nonzero(counts)[0]
            starts = np.concatenate([[0], np.cumsum(counts[owners])[:-1]]).astype(np.int64)
            allt = np.concatenate(ts) if ts else np.zeros((0, 4), np.float32)
            hist = (histograms(allt, np.repeat(np.arange(len(ts)), counts), len(ts))
                    if self.uses_shortlist(len(ts)) else None)
            out.append(TransformationIndex(allt, starts if len(owners) else starts[:0], owners,
                                           len(case_reprs), hist))
        return out

    def shortlisted(self, target: Representation, index: list[TransformationIndex]) -> np.ndarray | None:
        """Sorted indices of the ``shortlist`` cases whose transformation histograms are most
        like the target's (cosine, summed over levels), or None (no shortlist: every case)."""
        if not index or index[0].hist is None:
            return None
        n_cases = index[0].n_cases
        proxy = np.zeros(n_cases, np.float32)
        for level, idx in enumerate(index):
            tu = target[f"L{level}/t"]
            if len(tu) and idx.hist is not None:
                proxy += idx.hist @ histograms(tu, np.zeros(len(tu), np.int64), 1)[0]
        k = min(self.shortlist, n_cases)
        return np.sort(np.argpartition(-proxy, k - 1)[:k])

    def level_distances(self, target: Representation,
                        index: list[TransformationIndex]) -> np.ndarray:
        """Distance of the target to every case at every level: (levels, n_cases); NaN where
        the target has no transformation at that level."""
        n_cases = index[0].n_cases if index else 0
        out = np.full((self.blur_levels, n_cases), np.nan)
        for level, idx in enumerate(index):
            tu = target[f"L{level}/t"]
            if len(tu) == 0:
                continue
            # a case without transformations: every target transformation costs max_diff
            dist = np.full(n_cases, self.max_diff * len(tu))
            if len(idx.owners):
                dist[idx.owners] = self._segment_sums(tu, idx)
            out[level] = dist
        return out

    def _segment_sums(self, tu: np.ndarray, idx: TransformationIndex) -> np.ndarray:
        ends = np.append(idx.starts[1:], len(idx.transforms))
        per_chunk = max(1, _CHUNK // len(tu))
        sums = np.empty(len(idx.starts))
        ux, uy, ua, ul = (tu[:, i][:, None] for i in range(4))
        s0 = 0
        while s0 < len(idx.starts):
            s1 = s0 + 1
            while s1 < len(idx.starts) and ends[s1] - idx.starts[s0] <= per_chunk:
                s1 += 1
            lo, hi = int(idx.starts[s0]), int(ends[s1 - 1])
            tc = idx.transforms[lo:hi]
            loc = np.hypot(ux - tc[:, 0], uy - tc[:, 1])
            ang = np.abs(ua - tc[:, 2])
            np.minimum(ang, np.float32(2 * math.pi) - ang, out=ang)
            diff = loc
            diff *= np.float32(self.w_loc)
            diff += np.float32(self.w_ang / math.pi) * ang
            diff += np.float32(self.w_len) * np.abs(ul - tc[:, 3])
            mins = np.minimum.reduceat(diff, idx.starts[s0:s1] - lo, axis=1)  # (n, segments)
            sums[s0:s1] = mins.sum(axis=0)
            s0 = s1
        return sums

    def similarity(self, target_repr: Representation,
                   prepared: list[TransformationIndex]) -> np.ndarray:
        """1 / (1 + distance / n) per case; with the shortlist in use, cases off the shortlist
        score 0 (below every shortlisted case)."""
        chosen = self.shortlisted(target_repr, prepared)
        if chosen is not None:
            full = self.similarity(target_repr, [idx.restricted(chosen) for idx in prepared])
            out = np.zeros(len(full))
            out[chosen] = full[chosen]
            return out
        per_level = self.level_distances(target_repr, prepared)
        n_cases = per_level.shape[1]
        valid = ~np.isnan(per_level[:, 0]) if n_cases else np.zeros(self.blur_levels, bool)
        if not valid.any():  # no transformation at any level: nothing to compare, all equal
            return np.zeros(n_cases)
        d = per_level[valid]
        distance = d.min(axis=0) if self.combine_levels == "min" else d.sum(axis=0)
        n_ref = np.mean([len(target_repr[f"L{lv}/t"]) for lv in np.nonzero(valid)[0]])
        return 1.0 / (1.0 + distance / n_ref)

    def diagnose(self, rep: Representation) -> list[str]:
        notes = []
        n_i, n_f = (int(v) for v in rep["L0/features"])
        if n_i == 0 or n_f == 0:
            notes.append(f"sift-transformation: {'S_i' if n_i == 0 else 'S_f'} has no SIFT "
                         "features; no transformation can be built")
        queries, hit = (int(v) for v in rep["collapse"])
        if queries >= 4 and hit <= max(2, queries // 8):  # most S_i features share few targets
            notes.append(f"sift-transformation: all {queries} S_i features map onto {hit} S_f "
                         "feature(s); the transformations do not reflect the skill")
        empty = [lv for lv in range(self.blur_levels) if len(rep[f"L{lv}/t"]) == 0]
        if len(empty) == self.blur_levels:
            notes.append("sift-transformation: no transformation at any blur level; every case "
                         "scores the same")
        return notes

    def _nearest(self, tu: np.ndarray, tc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per target transformation, the diff to the closest case transformation and which it
        is (the terms ``_segment_sums`` adds); max_diff and -1 with no case transformation."""
        if len(tc) == 0:
            return np.full(len(tu), self.max_diff), np.full(len(tu), -1)
        loc = np.hypot(tu[:, :1] - tc[:, 0], tu[:, 1:2] - tc[:, 1])
        ang = np.abs(tu[:, 2:3] - tc[:, 2])
        ang = np.minimum(ang, 2 * math.pi - ang)
        diff = self.w_loc * loc + self.w_ang / math.pi * ang + self.w_len * np.abs(tu[:, 3:4] - tc[:, 3])
        return diff.min(axis=1), diff.argmin(axis=1)

    def _deciding_level(self, target_repr: Representation, case_repr: Representation) -> tuple[int, float]:
        """The level whose distance the score took (``combine_levels: min``; level 0 for sum)
        and the pair's distance, as ``similarity`` computes them."""
        d = self.level_distances(target_repr, self.prepare([case_repr]))[:, 0]
        valid = ~np.isnan(d)
        if not valid.any():
            return 0, float("nan")
        if self.combine_levels == "min":
            lv = int(np.nanargmin(d))
            return lv, float(d[lv])
        return 0, float(d[valid].sum())

    def explain_summary(self, target_repr: Representation, case_repr: Representation) -> str:
        """What of the target this case matches, in a phrase (for the sentence saying why)."""
        level, dist = self._deciding_level(target_repr, case_repr)
        tu, tc = target_repr[f"L{level}/t"], case_repr[f"L{level}/t"]
        if not len(tu):
            return "the target has no feature transformation to compare"
        diff, _ = self._nearest(tu, tc)
        return (f"the target's {len(tu)} feature transformation{'s' if len(tu) != 1 else ''} S_i -> S_f "
                f"(blur level {level}) find{'s' if len(tu) == 1 else ''} one in its {len(tc)} at a mean difference of {diff.mean():.3f}, "
                f"{int((diff < 0.1).sum())} closer than 0.1")

    def explain(self, target_repr: Representation, case_repr: Representation,
                target: Demonstration, case: Case, level: int | None = None) -> list[Figure]:
        """Per demonstration, S_i and S_f with its feature transformations drawn as arrows from
        their S_i to their S_f positions (the paper's Fig. 3b/c), target above, case below, at
        the blur level the score took (``level`` to choose another). The target's arrows are
        coloured by how close the nearest case transformation is (green near, red far); the
        case's that are some target transformation's nearest in blue, the others grey."""
        chosen, dist = self._deciding_level(target_repr, case_repr)
        level = chosen if level is None else level
        tu, tc = target_repr[f"L{level}/t"], case_repr[f"L{level}/t"]
        diff, nearest = self._nearest(tu, tc)
        ramp = np.clip(diff / 0.4, 0, 1)
        colours = {"target": [(40, int(170 * (1 - r)), int(220 * r)) for r in ramp],
                   "case": [(180, 119, 31) if k in set(nearest.tolist()) else (160, 160, 160)
                            for k in range(len(tc))]}
        rows, counts = [], {}
        for who, key, rep, demo in (("target", "target", target_repr, target),
                                    (f"case {case.id}", "case", case_repr, case)):
            src, dst = rep[f"L{level}/src"], rep[f"L{level}/dst"]
            n_i, n_f = (int(v) for v in rep[f"L{level}/features"])
            note = None if len(src) else (f"no SIFT features in S_{'i' if n_i == 0 else 'f'}"
                                          if min(n_i, n_f) == 0 else "no transformation survived matching")
            rows.append(side_by_side(*(
                draw_arrows(as_bgr(img, self.working_size), src, dst, colours[key],
                            f"{who} {state}: {len(src)} transformations", note)
                for state, img in (("S_i", demo.initial.image), ("S_f", demo.final.image)))))
            counts[f"{key}_arrows"] = int(len(src))
        counts["level"] = int(level)
        close = int((diff < 0.1).sum())
        return [Figure(f"{self.name}.png", stacked(*rows),
                       f"Feature transformations S_i -> S_f at blur level {level} (kernel {2 ** level} px"
                       f"{', the level the score took' if level == chosen else ''}), target above, case "
                       f"{case.id} below, each on S_i and on S_f; target arrows green to red by the "
                       "difference to their nearest case transformation (location, angle, length), "
                       "case arrows blue when some target transformation's nearest; "
                       f"{close} of {len(tu)} closer than 0.1; distance {dist:.3g}. "
                       + self.explain_summary(target_repr, case_repr) + ".", counts)]
