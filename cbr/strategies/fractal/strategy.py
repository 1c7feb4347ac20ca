"""The fractal strategy: its parameters, encoding a demonstration level by level, and the Tversky
ratio-model similarity over the index, with the explanation figure.

Encoding: the prepared (working-size, grey or BGR, normalised) S_f is registered onto S_i
(``register``: cbr/strategies/registration.py), each level's codes found (strategies.fractal.search)
and hashed into features (strategies.fractal.features). Similarity: per level,
f(X & Y) / (f(X & Y) + alpha f(X - Y) + beta f(Y - X)) against every case at once
(strategies.fractal.index and .query), summed (or max) over levels. docs/fractal.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar, Iterator, Sequence

import cv2
import numpy as np

from cbr.case import Case, Demonstration, to_grey, to_working_size
from cbr.protocols import Field, Figure, Layout, Representation, StrategyBase
from cbr.registry import check_params, choice, ranged
from cbr.strategies.figures import PALETTE, as_bgr, bar_rows, draw_arrows, side_by_side, stacked, tint
from cbr.strategies.fractal.features import code_features, feature_subsets
from cbr.strategies.fractal.index import CANDIDATE_CASES, Classes, FractalIndex, HashTable, build_from, sampled
from cbr.strategies.fractal.postings import Postings, part_bits
from cbr.strategies.fractal.query import TargetFeatures, frequent_part, rare_part, target_features
from cbr.strategies.fractal.search import TRANSFORM_SETS, derive_block_sizes, search_level
from cbr.strategies.photometric import NORMALISE
from cbr.strategies.photometric import normalise as normalise_image
from cbr.strategies.registration import register_translation


@dataclass
class FractalStrategy(StrategyBase):
    """The fractal strategy; every field is a YAML parameter (docs/fractal.md)."""

    name: ClassVar[str] = "fractal"
    version: ClassVar[str] = "2"   # 2: tie-break by squared distance, inside the one matrix product
    score_params: ClassVar[tuple[str, ...]] = ("alpha", "beta", "combine_levels", "dense_fraction",
                                               "salience", "sample", "dense_sample", "sample_min_cases",
                                               "shortlist", "shortlist_levels")
    prepared_types: ClassVar[tuple[type, ...]] = (FractalIndex, HashTable, Classes)   # saved beside the cache

    working_size: list = ranged([300, 180], 16, 4096, length=(2, 2))
    levels: int = ranged(7, 1, 12)
    block_sizes: list = ranged([], 2, 1024, length=(0, 12))
    min_block: int = ranged(6, 2, 1024)
    transforms: str = choice("dihedral", TRANSFORM_SETS)
    search: str = choice("grid", ("grid", "dense"))
    stride: int = ranged(0, 0, 1024)
    colour: str = choice("grey", ("grey", "channels"))
    shift_model: str = choice("mean", ("mean", "contraction"))
    contraction: float = ranged(0.75, 0.0, 1.0)
    shift_step: float = ranged(8.0, 0.01, 256.0)
    position_step: float = ranged(1.0, 0.01, 100.0)
    features: Any = "all"
    mutual: bool = False
    alpha: float = ranged(1.0, 0.0, 100.0)
    beta: float = ranged(1.0, 0.0, 100.0)
    combine_levels: str = choice("sum", ("sum", "max"))
    tie_weight: float = ranged(0.5, 0.0, 100.0)
    dense_fraction: float = ranged(0.1, 0.0, 1.0)
    salience: str = choice("count", ("count", "idf"))
    #: an index over more than ``sample_min_cases`` cases keeps this share of the rare features
    #: (consistent sampling by hash, ``build_index``; docs/scaling.md); a smaller one keeps all
    sample: float = ranged(0.0625, 0.001, 1.0)
    dense_sample: float = ranged(0.25, 0.001, 1.0)   # the same for the frequent features
    sample_min_cases: int = ranged(1000, 0, 10**9)
    #: above ``sample_min_cases`` and 10 x ``shortlist`` cases, the finest ``shortlist_levels``
    #: levels count their frequent features for the ``shortlist`` cases of highest lower bound
    #: only (0: off)
    shortlist: int = ranged(300, 0, 10**6)
    shortlist_levels: int = ranged(4, 0, 12)
    register: str = choice("none", ("none", "shake", "dominant"))
    max_shake: float = ranged(2.0, 0.0, 32.0)
    #: camera robustness (cbr/strategies/photometric.py, docs/camera.md): each image's intensities
    #: normalised (per channel) before blocks and colour shifts are coded
    normalise: str = choice("none", NORMALISE)

    def __post_init__(self) -> None:
        check_params(self)
        w, h = self.working_size
        too_big = [b for b in self.sizes() if b > min(w, h)]
        if too_big:
            raise ValueError(f"parameter 'block_sizes': block {too_big[0]} is larger than the "
                             f"working size {w} x {h}")
        if math.ceil(self.max_shake) + 2 > min(w, h) // 2:
            raise ValueError(f"parameter 'max_shake' = {self.max_shake} does not fit the working "
                             f"size {w} x {h} (at most {min(w, h) // 2 - 3})")
        self._subsets = feature_subsets(self.features)

    def memory_estimate(self) -> int:
        """Bytes of the largest level's search (``search_level``): the (N, K*M) float32 cost
        matrix and the (K*M, b*b*C) transformed candidates, for N source and M candidate blocks."""
        w, h = (int(v) for v in self.working_size)
        channels = 1 if self.colour == "grey" else 3
        k = len(TRANSFORM_SETS[self.transforms])
        worst = 0
        for b in self.sizes():
            n = (w // b) * (h // b)
            if self.search == "dense":
                step = self.stride or max(1, b // 2)
                m = ((w - b) // step + 1) * ((h - b) // step + 1)
            else:
                m = n
            worst = max(worst, 4 * (n * k * m + k * m * (b * b * channels + 4) + n * b * b * channels))
        return worst + 16 * w * h * channels

    # -- encoding ---------------------------------------------------------------------------
    def sampling(self, n_cases: int) -> bool:
        """Whether an index of ``n_cases`` cases samples its features."""
        return n_cases > self.sample_min_cases and min(self.sample, self.dense_sample) < 1.0

    def index_variant(self, n_cases: int) -> str:
        """``sampled`` above ``sample_min_cases`` (which features count depends on the whole
        index's frequencies, so a sampled index is prepared whole), else ``full``; with
        ``+shortlist`` where ``shortlisting``, whose shortlist is one index's, so that a memory
        never splits a shortlisted index into segments that would each pick their own."""
        base = "sampled" if self.sampling(n_cases) else "full"
        return base + "+shortlist" if self.shortlisting(n_cases) else base

    @property
    def decomposable(self) -> bool:
        """Scores against a set of cases equal the scores against its parts, so a memory may
        index retained cases separately; not so with idf salience (weights use every case)."""
        return self.salience == "count"

    def layout(self) -> Layout:
        channels = 1 if self.colour == "grey" else 3
        out: dict[str, Field] = {"block_sizes": Field("int32", (len(self.sizes()),))}
        for level in range(len(self.sizes())):
            out[f"L{level}/codes"] = Field("float32", (None, 6 + channels))
            out[f"L{level}/hash"] = Field("int64", (None,))
            out[f"L{level}/count"] = Field("int32", (None,))
        return out

    def sizes(self) -> list[int]:
        if self.block_sizes:
            return [int(b) for b in self.block_sizes]
        w, h = self.working_size
        return derive_block_sizes(int(w), int(h), self.levels, self.min_block)

    def prepare_image(self, img: np.ndarray) -> np.ndarray:
        """Working-size (C, H, W) float32 image: grey by luminance, or the three BGR channels."""
        img = to_working_size(img, tuple(self.working_size))
        if self.colour == "grey":
            return normalise_image(to_grey(img), self.normalise).astype(np.float32)[None]
        if img.ndim == 2:
            img = cv2.cvtColor(img, cv2.COLOR_GRAY2BGR)
        chans = [normalise_image(np.ascontiguousarray(img[:, :, c]), self.normalise) for c in range(3)]
        return np.stack(chans).astype(np.float32)

    def registered(self, initial: np.ndarray, final: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The two prepared (C, H, W) images, S_f registered (``register``) onto S_i as
        ``encode`` codes them."""
        a, b = self.prepare_image(initial), self.prepare_image(final)
        if self.register != "none":
            b = register_translation(a, b, self.register, self.max_shake)
        return a, b

    def encode_images(self, initial: np.ndarray, final: np.ndarray) -> Representation:
        a, b = self.registered(initial, final)
        gain = 1.0 if self.shift_model == "mean" else self.contraction
        transforms = TRANSFORM_SETS[self.transforms]
        rep: Representation = {"block_sizes": np.array(self.sizes(), dtype=np.int32)}
        for level, bsize in enumerate(self.sizes()):
            stride = (self.stride or max(1, bsize // 2)) if self.search == "dense" else 0
            codes = search_level(a, b, bsize, transforms, stride, gain, self.tie_weight)
            feats = [code_features(codes, bsize, self._subsets, self.shift_step, self.position_step)]
            if self.mutual:
                back = search_level(b, a, bsize, transforms, stride, gain, self.tie_weight)
                feats.append(code_features(back, bsize, self._subsets, self.shift_step,
                                           self.position_step))
            hashes, counts = np.unique(np.concatenate(feats), return_counts=True)
            rep[f"L{level}/codes"] = codes
            rep[f"L{level}/hash"] = hashes
            rep[f"L{level}/count"] = counts.astype(np.int32)
        return rep

    def encode(self, demonstration: Demonstration) -> Representation:
        return self.encode_images(demonstration.initial.image, demonstration.final.image)

    # -- similarity -------------------------------------------------------------------------
    def prepare(self, case_reprs: Sequence[Representation]) -> list[FractalIndex]:
        """One index per level. The cases are read once (so ``case_reprs`` may load them
        lazily), their postings gathered per level in parts spilled to disk past a budget
        (``_postings``), and the levels built one after the other, one part at a time.

        A sampled index (``sampling``) keeps, as each case is read, only the features the
        index may keep: those in the rare sample and those that may be frequent (in at least
        half ``dense_fraction`` of ``CANDIDATE_CASES`` evenly spaced cases read first), so the
        build holds a fraction of the features, not all of them (at 10,000 cases, gigabytes).
        ``build_from`` then decides exactly on what it got; a frequent feature missed by the
        first look (which a binomial bound makes vanishingly rare) is simply not kept, on both
        sides, like any feature outside the sample."""
        levels = len(self.sizes())
        large = self.sampling(len(case_reprs))
        candidates = self._frequent_candidates(case_reprs, levels) if large else None

        def keep(lv: int, h: np.ndarray) -> np.ndarray | None:
            return None if candidates is None else \
                sampled(h, self.sample) | (candidates[lv].lookup(h) >= 0)
        return [build_from(p, self.dense_fraction, self.salience, self.sample if large else 1.0,
                           self.dense_sample if large else 1.0)
                for p in self._postings(case_reprs, levels, keep)]

    def _postings(self, case_reprs: Sequence[Representation], levels: int, keep) -> Iterator[Postings]:
        """Each level's postings of the features ``keep(level, hashes)`` keeps (None: all),
        the cases read once, in parts spilled to disk past a budget (strategies.fractal.postings):
        a build holds one part and the finished levels, not every level's postings. Yields the
        levels one by one (each one's files deleted once it is built)."""
        gathered: list[Postings] = []
        try:
            for i, r in enumerate(case_reprs):
                for lv in range(levels):
                    h, c = r[f"L{lv}/hash"], r[f"L{lv}/count"]
                    mask = keep(lv, h)
                    if mask is not None:
                        h, c = h[mask], c[mask]
                    if i == 0:      # parts of about 4 M postings, from the first case's share
                        gathered.append(Postings(part_bits(len(h) * len(case_reprs), 1 << 22)))
                    gathered[lv].add(h, c)
            yield from gathered or [Postings(0) for _ in range(levels)]
        finally:
            for p in gathered:
                p.close()

    def prepare_like(self, case_reprs: Sequence[Representation],
                     base: list[FractalIndex]) -> list[FractalIndex]:
        """The index of ``case_reprs`` as a segment beside ``base`` (cbr/segments.py): each
        level keeps of each case the features ``base``'s classes keep (``Classes``: its frequent
        features as it sampled them, the rare sample by hash) and indexes all of those, and a
        target's features are counted the same way, so every case scores what it would as a row
        of ``base`` with the same classes: retaining into a sampled memory adds a segment, not a
        new index of every case. docs/scaling.md."""
        levels = len(self.sizes())
        if len(base) != levels:
            return self.prepare(case_reprs)
        classes = [Classes.of(b) for b in base]
        out = []
        for lv, p in enumerate(self._postings(case_reprs, levels, lambda lv, h: classes[lv].kept(h))):
            index = build_from(p, self.dense_fraction, self.salience)
            index.classes = classes[lv]
            out.append(index)
        return out

    def _frequent_candidates(self, case_reprs: Sequence[Representation], levels: int) -> list[HashTable]:
        """Per level, the features in at least half ``dense_fraction`` of an evenly spaced
        sample of ``CANDIDATE_CASES`` cases."""
        n = len(case_reprs)
        picks = range(0, n, max(1, n // CANDIDATE_CASES))
        seen: list[list[np.ndarray]] = [[] for _ in range(levels)]
        for i in picks:
            r = case_reprs[i]
            for lv in range(levels):
                seen[lv].append(r[f"L{lv}/hash"])
        floor = max(2, math.ceil(self.dense_fraction / 2 * len(picks)))
        out = []
        for lv in range(levels):
            h, df = np.unique(np.concatenate(seen[lv]), return_counts=True)
            out.append(HashTable.build(h[df >= floor]))
            seen[lv] = []
        return out

    def shortlisting(self, n_cases: int) -> bool:
        """Whether a query against ``n_cases`` cases counts the frequent features of the
        finest ``shortlist_levels`` levels on a shortlist only (``level_similarities``): above
        ``sample_min_cases`` and 10 x ``shortlist`` cases (gathering the shortlist's columns
        only pays when it is a small part of the index: at 2,500 cases it did not)."""
        return n_cases > max(self.sample_min_cases, 10 * self.shortlist) and self.shortlist > 0 \
            and self.shortlist_levels > 0

    def _ratio(self, inter: np.ndarray, fx: float, fy: np.ndarray) -> np.ndarray:
        denom = inter + self.alpha * (fx - inter) + self.beta * (fy - inter)
        return np.divide(inter, denom, out=np.zeros_like(inter), where=denom > 0)

    def _combine(self, per_level: np.ndarray) -> np.ndarray:
        return per_level.sum(axis=0) if self.combine_levels == "sum" else per_level.max(axis=0)

    def level_similarities(self, target: Representation, index: list[FractalIndex]) -> np.ndarray:
        """Tversky ratio-model similarity per level: (levels, n_cases).

        Above ``sample_min_cases`` and 10 x ``shortlist`` cases (``shortlisting``), the finest
        ``shortlist_levels`` levels first leave out their frequent features' share of f(X & Y)
        (the dense tier, most of a query's work at 10,000 cases), which gives every case a lower
        bound of its similarity (the ratio grows with f(X & Y)); the ``shortlist`` cases with
        the highest bound then get that share counted, so their similarity is exact, and every
        other case keeps its bound, which is at most the lowest shortlisted one's.
        docs/scaling.md measures how often the exact top case is on the shortlist."""
        n = len(index[0].sizes) if index else 0
        out = np.zeros((len(index), n))
        fine = range(len(index) - self.shortlist_levels, len(index)) if self.shortlisting(n) \
            else range(0)
        feats: dict[int, TargetFeatures] = {}
        inter = np.zeros((len(index), n))
        for level, idx in enumerate(index):
            h, c = target[f"L{level}/hash"], target[f"L{level}/count"]
            if len(h) == 0:
                continue
            t = feats[level] = target_features(idx, h, c)
            inter[level] = rare_part(idx, t)
            if level not in fine:
                inter[level] += frequent_part(idx, t)
            out[level] = self._ratio(inter[level], t.fx, idx.sizes)
        if len(fine) and n:
            bound = self._combine(out)
            cases = np.sort(np.argpartition(-bound, self.shortlist - 1)[:self.shortlist])
            for level in fine:
                if level in feats:
                    exact = inter[level][cases] + frequent_part(index[level], feats[level], cases)
                    out[level][cases] = self._ratio(exact, feats[level].fx, index[level].sizes[cases])
        return out

    def similarity(self, target_repr: Representation, prepared: list[FractalIndex]) -> np.ndarray:
        return self._combine(self.level_similarities(target_repr, prepared))

    # -- explanation ------------------------------------------------------------------------
    def level_overlap(self, target_repr: Representation, case_repr: Representation,
                      level: int) -> tuple[float, float, float, dict[str, np.ndarray]]:
        """At one level, from the two representations alone: f(X & Y), f(X) and f(Y) as feature
        counts (what the index computes for this pair when it neither samples nor weights by
        idf), and per side a (subsets, codes) array: the share of each of a code's features that
        the other side has (a feature shared min(n_X, n_Y) times gives each of its n occurrences
        on one side min / n), so each side's array sums to f(X & Y)."""
        b = self.sizes()[level]
        ht, ct = target_repr[f"L{level}/hash"], target_repr[f"L{level}/count"]
        hc, cc = case_repr[f"L{level}/hash"], case_repr[f"L{level}/count"]
        _, it, ic = np.intersect1d(ht, hc, assume_unique=True, return_indices=True)
        both = np.minimum(ct[it], cc[ic]).astype(np.float64)
        found: dict[str, np.ndarray] = {}
        for key, rep, h, c, idx in (("target", target_repr, ht, ct, it), ("case", case_repr, hc, cc, ic)):
            codes = rep[f"L{level}/codes"]
            got = np.zeros(len(h))
            got[idx] = both / c[idx]
            feats = code_features(codes, b, self._subsets, self.shift_step, self.position_step)
            share = np.zeros(len(feats))
            if len(h):
                pos = np.minimum(np.searchsorted(h, feats), len(h) - 1)
                share = np.where(h[pos] == feats, got[pos], 0.0)
            found[key] = share.reshape(len(self._subsets), len(codes))
        return float(both.sum()), float(ct.sum()), float(cc.sum()), found

    def _heat(self, found: list[np.ndarray]) -> np.ndarray:
        """Per pixel of the working size, the mean over levels of the share of its block's
        features the other side has."""
        w, h = (int(v) for v in self.working_size)
        heat = np.zeros((h, w))
        for lv, share in enumerate(found):
            b = self.sizes()[lv]
            ny, nx = h // b, w // b
            grid = share.mean(axis=0).reshape(ny, nx) if share.size else np.zeros((ny, nx))
            heat[: ny * b, : nx * b] += np.kron(grid, np.ones((b, b)))
        return heat / max(len(found), 1)

    def _overlaps(self, target_repr: Representation, case_repr: Representation):
        ov = [self.level_overlap(target_repr, case_repr, lv) for lv in range(len(self.sizes()))]
        ratios = np.array([self._ratio(np.array([i]), fx, np.array([fy]))[0] for i, fx, fy, _ in ov])
        return ov, ratios

    def explain_summary(self, target_repr: Representation, case_repr: Representation) -> str:
        """What of the target this case shares, in a phrase (for the sentence saying why)."""
        ov, _ = self._overlaps(target_repr, case_repr)
        inter, fx = sum(o[0] for o in ov), sum(o[1] for o in ov)
        names = ["+".join(c) for c in self._subsets]
        per = sum(o[3]["target"].sum(axis=1) for o in ov)
        codes = sum(o[3]["target"].shape[1] for o in ov)
        top = [k for k in np.argsort(-per) if names[k] != "S"][:3]
        kct = names.index("K+C+T") if "K+C+T" in names else None
        whole = "" if kct is None else \
            f"; {sum(int((o[3]['target'][kct] > 0).sum()) for o in ov)} whole codes (K+C+T) alike"
        return (f"the target's fractal codes find {100 * inter / max(fx, 1):.0f}% of their features in "
                f"it ({int(inter)} of {int(fx)} over {len(ov)} levels), mostly "
                + ", ".join(f"{names[k]} {100 * per[k] / max(codes, 1):.0f}%" for k in top) + whole)

    def explain(self, target_repr: Representation, case_repr: Representation,
                target: Demonstration, case: Case, level: int | None = None) -> list[Figure]:
        """What the score counted, at every level it sums (Fig. 3d, extended): per side, S_i
        tinted where its blocks' features (all 27 field combinations, all levels) are found
        on the other side, with arrows S_i -> S_f for the codes whose whole transformation
        (transform K, colour shift C, translation T) the other side also has, drawn again on
        S_f; under them each level's Tversky ratio (its part of the score) and which field
        combinations are shared. ``level``: draw that level's codes only (default: all)."""
        ov, ratios = self._overlaps(target_repr, case_repr)
        score = float(self._combine(ratios[:, None])[0])
        names = ["+".join(c) for c in self._subsets]
        kct = names.index("K+C+T") if "K+C+T" in names else None
        heats = {k: self._heat([o[3][k] for o in ov]) for k in ("target", "case")}
        top = max(float(h.max()) for h in heats.values())
        low = min(float(np.percentile(h, 5)) for h in heats.values())
        if level is None:     # the level of the largest part among those of readable blocks
            readable = [lv for lv, b in enumerate(self.sizes()) if b >= 20] or list(range(len(ov)))
            level = max(readable, key=lambda lv: ratios[lv])
        bsize = self.sizes()[level]
        rows, counts = [], {}
        for who, key, rep, demo in (("target", "target", target_repr, target),
                                    (f"case {case.id}", "case", case_repr, case)):
            other = "case" if key == "target" else "target"
            alike = [o[3][key][kct] > 0 for o in ov] if kct is not None else \
                [np.zeros(o[3][key].shape[1], bool) for o in ov]
            codes = rep[f"L{level}/codes"][alike[level]]
            src, dst = codes[:, 0:2] + bsize / 2, codes[:, 2:4] + bsize / 2
            cols = [PALETTE[1]] * len(codes)
            inter, f_self = sum(o[0] for o in ov), sum(o[1 if key == "target" else 2] for o in ov)
            tinted = tint(as_bgr(demo.initial.image, self.working_size), heats[key] - low, top - low)
            rows.append(side_by_side(
                draw_arrows(tinted, src, dst, cols,
                            f"{who} S_i: {100 * inter / max(f_self, 1):.0f}% of its features found in the {other}'s",
                            None, thickness=2),
                draw_arrows(as_bgr(demo.final.image, self.working_size), src, dst, cols,
                            f"{who} S_f: {len(codes)} codes alike at level {level} "
                            f"({sum(int(a.sum()) for a in alike)} at all levels)", None, thickness=2)))
            counts[f"{key}_codes"] = int(sum(len(rep[f"L{lv}/codes"]) for lv in range(len(ov))))
            counts[f"{key}_shared"] = int(sum(int(a.sum()) for a in alike))
            counts[f"{key}_drawn"] = int(len(codes))
        counts["shared_features"] = int(sum(o[0] for o in ov))
        counts["target_features"] = int(sum(o[1] for o in ov))
        width = rows[0].shape[1]
        levels = bar_rows(width, [(f"level {lv}, {self.sizes()[lv]} px", float(r),
                                   f"{r:.3f}: {int(o[0])} shared of {int(o[1])} / {int(o[2])}")
                                  for lv, (r, o) in enumerate(zip(ratios, ov))],
                          max(float(ratios.max(initial=0)), 1e-9),
                          f"score {score:.3f} = {self.combine_levels} over the levels of "
                          "f(X&Y) / (f(X&Y) + f(X-Y) + f(Y-X)), features counted")
        per = sum(o[3]["target"].sum(axis=1) for o in ov)
        n_codes = max(sum(o[3]["target"].shape[1] for o in ov), 1)
        order = [k for k in np.argsort(-per) if per[k] > 0][:8]
        fields = bar_rows(width, [(names[k], float(per[k] / n_codes),
                                   f"{100 * per[k] / n_codes:.0f}% of the target's codes"
                                   + (" (every grid alike)" if names[k] == "S" else "")) for k in order],
                          1.0, "shared, by field combination (S source, D destination, K transform, "
                               "C colour shift, T translation)", colour=(60, 170, 0))
        image = stacked(*rows, levels, fields)
        return [Figure(f"{self.name}.png", image,
                       f"Fractal codes of target and case {case.id}, at all {len(ov)} levels the score "
                       f"{self.combine_levels}s: S_i tinted green where a block's features are found on "
                       f"the other side (mean over levels, from {100 * low:.0f}% grey to {100 * top:.0f}% "
                       f"green); orange arrows S_i -> S_f: the codes at level {level} ({bsize} px) whose "
                       "whole transformation (transform, colour shift, translation) the other side also "
                       "has; the bars: each level's ratio (its part of the score) and the field "
                       "combinations shared. " + self.explain_summary(target_repr, case_repr) + ".",
                       counts)]
