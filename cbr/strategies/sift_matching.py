"""SIFT feature matching (paper section 4.2): retrieve the case that shares the most features.

The score of a case is |(U_i & C_i) | (U_f & C_f)|: the target's initial-state features matched
in the case's initial image plus its final-state features matched in the case's final image,
under the matcher mode of cbr/strategies/sift.py. ``score: normalised`` divides that count by
sqrt(|U| |C|) (U, C all features of target and case), since a raw count favours busy images.

Exact scoring compares the target's descriptors with every case's: linear in the library. With
``shortlist: S`` and a library of more than ``max(S, ann_min_cases)`` cases, ``prepare`` also
builds an approximate nearest-neighbour index of each state's descriptors (faiss IVF-PQ fast
scan, the ``[scale]`` extra); a query's descriptors each vote for the cases owning their
``ann_neighbours`` approximate neighbours, the S cases with most votes are scored exactly as
above, and every other case scores 0 (below any shortlisted case with a match).
With the shortlist in use a target's query is bounded too: of a state with more than
``query_cap`` features only the ``query_cap`` most distinctive are matched (those whose nearest
other feature of the same image is farthest, the likeliest to pass the ratio test), and the
normalised score divides by the features matched; a memory scanned exactly (the bundled
libraries) matches every feature. docs/scaling.md measures the agreement of both with exact
search.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, Iterable, Sequence

import logging
import math
import os

import numpy as np

from cbr.case import Case, Demonstration
from cbr.errors import ConfigError
from cbr.protocols import Field, Figure, Layout, Representation, StrategyBase
from cbr.registry import check_params, choice, ranged
from cbr.strategies.figures import as_bgr, draw_matches
from cbr.strategies.sift import (STATES, SiftFeatures, SiftParamsMixin, match_segments, state_features,
                             verify)

log = logging.getLogger(__name__)


@dataclass
class SiftIndex:
    """All cases' descriptors of one state, concatenated (non-empty images only)."""

    descriptors: np.ndarray   # (M, 128) uint8
    points: np.ndarray        # (M, 2)
    starts: np.ndarray        # segment start of each non-empty case
    owners: np.ndarray        # case index of each segment
    counts: np.ndarray        # features per case (all cases)
    ann: np.ndarray | None = None   # serialised faiss index of ``descriptors`` (uint8), or None

    def searcher(self):
        """The deserialised faiss index (made once per loaded index)."""
        found = self.__dict__.get("_searcher")
        if found is None:
            import faiss

            found = faiss.deserialize_index(np.ascontiguousarray(self.ann))
            self.__dict__["_searcher"] = found
        return found

    def gather(self, cases: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Descriptors, points, segment starts and case of each segment of ``cases`` (sorted
        case indices): the exact matcher's input restricted to them (only their rows are read,
        so a memory-mapped index touches no other page)."""
        segment_of = np.full(len(self.counts), -1, np.int64)
        segment_of[self.owners] = np.arange(len(self.owners))
        seg = segment_of[cases]
        seg = seg[seg >= 0]
        lo, lengths = self.starts[seg], self.counts[self.owners[seg]]
        local = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.int64)
        rows = np.repeat(lo - local, lengths) + np.arange(int(lengths.sum()))
        return self.descriptors[rows], self.points[rows], local, self.owners[seg]


class DescriptorFile:
    """Descriptors streamed to an unnamed temporary file, then memory-mapped read-only: the
    index's exact rows cost disk, not resident memory, and a query reads the pages of its
    shortlisted cases only. Every ``sample_every``-th row is also kept in memory for training."""

    def __init__(self, sample_every: int = 16) -> None:
        import tempfile

        self.file = tempfile.TemporaryFile(prefix="vcbr-sift-")
        self.rows, self.every, self.sample = 0, sample_every, []

    def append(self, d: np.ndarray) -> None:
        first = (-self.rows) % self.every
        self.sample.append(d[first::self.every])
        self.file.write(np.ascontiguousarray(d, np.uint8).tobytes())
        self.rows += len(d)

    def chunks(self, rows: int = 1 << 18):
        """The descriptors in order, read (not mapped) ``rows`` at a time."""
        for lo in range(0, self.rows, rows):
            m = min(rows, self.rows - lo)
            data = os.pread(self.file.fileno(), m * 128, lo * 128)
            yield np.frombuffer(data, np.uint8).reshape(m, 128)

    def mapped(self) -> np.ndarray:
        self.file.flush()
        if self.rows == 0:
            return np.zeros((0, 128), np.uint8)
        return np.memmap(self.file, dtype=np.uint8, mode="r", shape=(self.rows, 128))


def build_ann(sample: np.ndarray, chunks: Iterable[np.ndarray], n: int, lists: int,
              code_bytes: int) -> np.ndarray:
    """A faiss IVF-PQ fast-scan index of ``n`` descriptors given in ``chunks``, serialised to
    uint8.

    ``lists`` inverted lists (0: about 2 sqrt(n), at most 1024, at most n / 64 and at most the
    sample over 39, faiss's minimum of training points a centroid), trained on up
    to 40 evenly spaced points of ``sample`` a list (at least 640: the 16 centroids of a
    4-bit sub-quantiser); a product quantiser of ``code_bytes`` bytes
    a vector, as 2 x ``code_bytes`` sub-quantisers of 4 bits: faiss's fast scan keeps their
    distance tables in SIMD registers, which scanned a list about 3 times faster than 8-bit
    codes of the same size with as good a shortlist (docs/scaling.md). The training seed is
    fixed, so the same descriptors give the same index.
    """
    import faiss

    if lists == 0:
        lists = min(1024, int(2 ** round(math.log2(max(1.0, 2 * math.sqrt(n))))))
    lists = max(1, min(lists, n // 64 or 1, len(sample) // 39 or 1))   # 39 points a centroid
    index = faiss.IndexIVFPQFastScan(faiss.IndexFlatL2(128), 128, lists, 2 * code_bytes, 4)
    index.cp.seed = index.pq.cp.seed = 2015
    index.cp.niter = index.pq.cp.niter = 10
    step = max(1, len(sample) // max(40 * lists, 640))   # faiss asks for 39 points a centroid
    index.train(np.ascontiguousarray(sample[::step], dtype=np.float32))
    for chunk in chunks:
        index.add(np.ascontiguousarray(chunk, dtype=np.float32))
    return faiss.serialize_index(index)


def one_thread_search(searcher: Any, queries: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """``searcher.search`` on one OpenMP thread: a target's few hundred descriptors are too few
    to share out, and on a loaded machine OpenMP's waiting threads made a query take seconds
    (p95 2.3 s at 3,000 cases, load 7 on 2 cores); a server runs queries side by side anyway."""
    import faiss

    before = faiss.omp_get_max_threads()
    faiss.omp_set_num_threads(1)
    try:
        return searcher.search(queries, k)
    finally:
        faiss.omp_set_num_threads(before)


def distinctive(descriptors: np.ndarray, n: int) -> np.ndarray:
    """Sorted indices of the ``n`` descriptors whose nearest other descriptor of the same image
    is farthest (ties: the first), exact squared distances from one float32 product (uint8
    descriptors: every term an integer below 2^24)."""
    q = descriptors.astype(np.float32)
    sq = np.einsum("ij,ij->i", q, q)
    d = sq[:, None] + sq[None, :] - 2.0 * (q @ q.T)
    np.fill_diagonal(d, np.inf)
    nearest = d.min(axis=1)
    return np.sort(np.argsort(-nearest, kind="stable")[:n])


def have_faiss() -> bool:
    try:
        import faiss  # noqa: F401
    except ImportError:
        return False
    return True


@dataclass
class SiftMatchingStrategy(SiftParamsMixin, StrategyBase):
    """SIFT feature matching; every field is a YAML parameter (docs/sift.md)."""

    name: ClassVar[str] = "sift-matching"
    version: ClassVar[str] = "1"
    score_params: ClassVar[tuple[str, ...]] = ("matcher", "ratio", "ransac_threshold", "min_verify",
                                               "score", "shortlist", "ann_min_cases", "ann_neighbours",
                                               "ann_lists", "ann_probe", "ann_code_bytes", "query_cap")
    prepared_types: ClassVar[tuple[type, ...]] = (SiftIndex,)   # saved beside the cache
    stores_state_features: ClassVar[bool] = True   # its representation: each state's features
    score: str = choice("normalised", ("count", "normalised"))
    shortlist: int = ranged(150, 0, 100000)
    ann_min_cases: int = ranged(500, 0, 10**9)
    ann_neighbours: int = ranged(8, 1, 256)
    ann_lists: int = ranged(0, 0, 1 << 20)
    ann_probe: int = ranged(4, 1, 1 << 20)
    ann_code_bytes: int = ranged(16, 1, 64)
    #: with the shortlist, a target's state with more features matches its ``query_cap`` most
    #: distinctive ones (0: all)
    query_cap: int = ranged(200, 0, 100000)

    def __post_init__(self) -> None:
        check_params(self)
        if 64 % self.ann_code_bytes:
            raise ConfigError(f"{self.name}: parameter 'ann_code_bytes' must divide 64 (its 2 x "
                              f"ann_code_bytes sub-quantisers split the descriptor evenly), not "
                              f"{self.ann_code_bytes}")

    def uses_ann(self, n_cases: int) -> bool:
        """Whether ``prepare`` over ``n_cases`` builds the shortlist index (faiss installed)."""
        if self.shortlist == 0 or n_cases <= max(self.shortlist, self.ann_min_cases):
            return False
        if not have_faiss():
            log.warning("sift-matching: %d cases, but faiss is not installed (pip install "
                        "'visual-cbr[scale]'): every case is compared exactly", n_cases)
            return False
        return True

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
        return state_features(rep, state)

    def capped(self, target: Representation) -> Representation:
        """The target with each state's features cut to the ``query_cap`` most distinctive
        (``distinctive``); the same representation when no state has more."""
        if not self.query_cap or all(len(target[f"{s}/descriptors"]) <= self.query_cap for s in STATES):
            return target
        out = dict(target)
        for state in STATES:
            d = target[f"{state}/descriptors"]
            if len(d) > self.query_cap:
                keep = distinctive(d, self.query_cap)
                out[f"{state}/descriptors"], out[f"{state}/points"] = d[keep], target[f"{state}/points"][keep]
        return out

    def prepare(self, case_reprs: Sequence[Representation]) -> dict[str, SiftIndex]:
        """Per state, every case's descriptors concatenated; with the shortlist in use, also the
        approximate index, and the descriptors on disk (``DescriptorFile``). Each case is read
        once per state, so ``case_reprs`` may load them lazily."""
        use_ann, index = self.uses_ann(len(case_reprs)), {}
        for state in STATES:
            sink: Any = DescriptorFile() if use_ann else []
            pts, counts = [], np.zeros(len(case_reprs), dtype=np.int64)
            for i, r in enumerate(case_reprs):
                d = r[f"{state}/descriptors"]
                counts[i] = len(d)
                sink.append(d)
                pts.append(r[f"{state}/points"])
            owners = np.nonzero(counts)[0]
            starts = np.concatenate([[0], np.cumsum(counts[owners])[:-1]]).astype(np.int64)
            ann = None
            if use_ann and sink.rows >= 1024:    # fewer descriptors: the exact scan is cheap
                train = (np.concatenate(sink.sample) if sink.rows >= 16 * 10240
                         else np.concatenate(list(sink.chunks())))
                ann = build_ann(train, sink.chunks(), sink.rows, self.ann_lists, self.ann_code_bytes)
            descriptors = sink.mapped() if use_ann else (
                np.concatenate(sink) if sink else np.zeros((0, 128), np.uint8))
            index[state] = SiftIndex(
                descriptors, np.concatenate(pts) if pts else np.zeros((0, 2), np.float32),
                starts if len(owners) else np.zeros(0, np.int64), owners, counts, ann)
        return index

    def shortlisted(self, target: Representation, index: dict[str, SiftIndex]) -> np.ndarray | None:
        """Sorted indices of the cases to score exactly, or None for all of them: the
        ``shortlist`` cases whose descriptors are most often among the approximate
        ``ann_neighbours`` nearest of the target's descriptors (each target descriptor votes
        once per case), both states together; with ``score: normalised`` the votes are divided
        by sqrt(the case's feature count), as the score is (docs/scaling.md)."""
        if any(index[s].ann is None for s in STATES):
            return None
        n_cases = len(index[STATES[0]].counts)
        votes = np.zeros(n_cases)
        for state in STATES:
            idx, q = index[state], self.state_features(target, state).descriptors
            if not len(q) or not len(idx.owners):
                continue
            searcher = idx.searcher()
            searcher.nprobe = self.ann_probe
            _, nearest = one_thread_search(searcher, np.ascontiguousarray(q, dtype=np.float32),
                                           self.ann_neighbours)
            found = nearest >= 0
            seg = np.searchsorted(idx.starts, nearest[found], side="right") - 1
            pairs = np.unique(np.nonzero(found)[0] * n_cases + idx.owners[seg])
            votes += np.bincount(pairs % n_cases, minlength=n_cases)
        if self.score == "normalised":       # as the score is: a busy case collects more votes
            votes /= np.sqrt(np.maximum(index["initial"].counts + index["final"].counts, 1))
        k = min(self.shortlist, n_cases)
        top = np.argpartition(-votes, k - 1)[:k]
        return np.sort(top[votes[top] > 0])

    def match_counts(self, target: Representation, index: dict[str, SiftIndex],
                     mode: str | None = None) -> dict[str, np.ndarray]:
        """Matched-feature count of every case, per state, under ``mode`` (default: matcher)."""
        mode = mode or self.matcher
        chosen = self.shortlisted(target, index)
        out = {}
        for state in STATES:
            idx = index[state]
            n_cases = len(idx.counts)
            counts = np.zeros(n_cases)
            q = self.state_features(target, state)
            if chosen is None:
                descriptors, points, starts, owners = idx.descriptors, idx.points, idx.starts, idx.owners
            else:
                descriptors, points, starts, owners = idx.gather(chosen)
            if len(q) and len(owners):
                m = match_segments(q.descriptors, descriptors, starts, self.ratio)
                keep = np.ones(len(m.query), bool) if mode == "paper" else m.ratio_ok
                qi, bj, seg = m.query[keep], m.base[keep], m.segment[keep]
                if mode == "verified":
                    inlier = np.zeros(len(qi), bool)
                    order = np.argsort(seg, kind="stable")
                    bounds = np.searchsorted(seg[order], np.arange(len(owners) + 1))
                    for s in np.nonzero(np.diff(bounds) >= max(2, self.min_verify))[0]:
                        sel = order[bounds[s]:bounds[s + 1]]
                        inlier[sel] = verify(q.points[qi[sel]], points[bj[sel]],
                                             self.ransac_threshold, self.min_verify)
                    seg = seg[inlier]
                counts = np.bincount(owners[seg], minlength=n_cases).astype(np.float64)
            out[state] = counts
        return out

    def similarity(self, target_repr: Representation, prepared: dict[str, SiftIndex]) -> np.ndarray:
        if all(prepared[s].ann is not None for s in STATES):      # with the shortlist only
            target_repr = self.capped(target_repr)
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

    def explain_summary(self, target_repr: Representation, case_repr: Representation) -> str:
        """What of the target this case matches, in a phrase (for the sentence saying why)."""
        n = {state: len(self.match(self.state_features(target_repr, state),
                                   self.state_features(case_repr, state))[0]) for state in STATES}
        return (f"{n['initial'] + n['final']} SIFT features matched ({n['initial']} in S_i, "
                f"{n['final']} in S_f)")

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
