"""Fractal strategy: the transformation S_i -> S_f as fractal codes, compared by Tversky's ratio model.

Encoding (paper section 4.1; McGreggor & Goel): at each abstraction level the source image is
cut into a grid of b x b blocks; for every block s the other image is searched for the block d
and the dihedral transform k that minimise the photometric error ||k(s) + c - d||^2, with c the
mean colour shift. Each best match is a code <<sx,sy>,<dx,dy>,k,c>. The search is a
nearest-neighbour problem over mean-removed block vectors:

    ||k(s)' - d'||^2 = ||s'||^2 + ||d'||^2 - 2 k(s)' . d'

so one level is one matrix product (every source block against all 8 transforms of every
candidate block, the tie-break and colour terms folded in as extra columns) followed by one
argmin, with a tiny squared-distance term that makes the nearest of equally good blocks win.

Features: every code yields one hashed feature per chosen combination of its fields (source
position S, destination position D, transform K, quantised colour shift C, translation T = D - S).
Two demonstrations compare by Tversky's ratio model on the feature multisets,
f(X & Y) / (f(X & Y) + alpha f(X - Y) + beta f(Y - X)), per level, summed (or max) over levels.
Batch similarity is an inverted index over the hashed features (sorted arrays, searchsorted,
bincount): no Python loop over cases or features.

See docs/fractal.md for each choice where the paper is silent.
"""

from __future__ import annotations

import itertools
import math
import threading
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, ClassVar, Iterator, Sequence

import cv2
import numpy as np

from cbr.case import Case, Demonstration, to_grey, to_working_size
from cbr.protocols import Field, Figure, Layout, Representation, StrategyBase
from cbr.registry import check_params, choice, ranged
from strategies.figures import as_bgr, draw_arrows, side_by_side
from strategies.photometric import NORMALISE
from strategies.photometric import normalise as normalise_image

# Dihedral transforms of a square block, in the order the paper lists its six, then the two
# diagonal reflections. Ties between transforms go to the lower index (identity first).
TRANSFORM_NAMES = ("identity", "rot90", "rot180", "rot270", "flip-h", "flip-v", "transpose",
                   "anti-transpose")
TRANSFORM_SETS = {"paper": (0, 1, 2, 3, 4, 5), "dihedral": tuple(range(8))}
INVERSE = (0, 3, 2, 1, 4, 5, 6, 7)  # rot90 <-> rot270; the reflections are their own inverse
FIELDS = ("S", "D", "K", "C", "T")  # source pos, destination pos, transform, colour shift, translation


def dihedral(blocks: np.ndarray, k: int) -> np.ndarray:
    """Apply dihedral transform ``k`` to the last two (square) axes of ``blocks``.

    rot90 etc. are clockwise, as in the paper; flip-h mirrors left-right, flip-v top-bottom.
    """
    if k == 0:
        return blocks
    if k == 1:
        return np.rot90(blocks, -1, axes=(-2, -1))
    if k == 2:
        return np.rot90(blocks, 2, axes=(-2, -1))
    if k == 3:
        return np.rot90(blocks, 1, axes=(-2, -1))
    if k == 4:
        return blocks[..., ::-1]
    if k == 5:
        return blocks[..., ::-1, :]
    if k == 6:
        return np.swapaxes(blocks, -2, -1)
    if k == 7:
        return np.rot90(np.swapaxes(blocks, -2, -1), 2, axes=(-2, -1))
    raise ValueError(f"unknown transform index {k}")


def derive_block_sizes(width: int, height: int, levels: int, min_block: int) -> list[int]:
    """Block size of each abstraction level, coarsest first.

    Preferred: divisors of gcd(width, height) between ``min_block`` and min(width, height) / 3
    (the coarsest grid has at least 3 blocks across), so every grid tiles the image exactly; for
    300 x 180 these are exactly 60, 30, 20, 15, 12, 10, 6 (7 levels, the paper's count). If the
    divisors are too few, sizes are spaced geometrically between the same bounds and the grid
    drops the right/bottom remainder.
    """
    top = max(min_block, min(width, height) // 3)
    g = math.gcd(width, height)
    divisors = [d for d in range(min_block, top + 1) if g % d == 0]
    if len(divisors) >= levels:
        picks = np.unique(np.round(np.geomspace(1, len(divisors), levels)).astype(int) - 1)
        if len(picks) == levels:
            return sorted((divisors[i] for i in picks), reverse=True)
        return sorted(divisors[-levels:], reverse=True) if levels <= len(divisors) else divisors
    sizes = np.unique(np.round(np.geomspace(min_block, top, levels)).astype(int))
    return sorted(sizes.tolist(), reverse=True)


def _grid_blocks(img: np.ndarray, b: int) -> tuple[np.ndarray, np.ndarray]:
    """Cut a (C, H, W) image into grid blocks: (N, C, b, b) and their top-left (x, y)."""
    c, h, w = img.shape
    ny, nx = h // b, w // b
    blocks = img[:, : ny * b, : nx * b].reshape(c, ny, b, nx, b).transpose(1, 3, 0, 2, 4)
    ys, xs = np.mgrid[0:ny, 0:nx]
    pos = np.stack([xs.ravel() * b, ys.ravel() * b], axis=1)
    return blocks.reshape(ny * nx, c, b, b), pos


def _dense_blocks(img: np.ndarray, b: int, stride: int) -> tuple[np.ndarray, np.ndarray]:
    """All b x b windows of a (C, H, W) image at ``stride``: (M, C, b, b) and their (x, y)."""
    win = np.lib.stride_tricks.sliding_window_view(img, (b, b), axis=(1, 2))[:, ::stride, ::stride]
    c, ny, nx = win.shape[:3]
    blocks = np.ascontiguousarray(win.transpose(1, 2, 0, 3, 4)).reshape(ny * nx, c, b, b)
    ys, xs = np.mgrid[0:ny, 0:nx]
    return blocks, np.stack([xs.ravel() * stride, ys.ravel() * stride], axis=1)


_blas = threading.Lock()
_blas_users = 0
_blas_limiter: Any = None
_blas_controller: Any = None      # found once per process (a scan of the loaded libraries)


@contextmanager
def one_blas_thread() -> Iterator[None]:
    """BLAS on one thread while any search runs: OpenBLAS rounds a float32 product
    differently with another thread count, so without this the codes (errors, and a near tie
    between blocks) would depend on the machine's cores and on OMP/OPENBLAS_NUM_THREADS, and a
    worker process or cluster node would not encode byte for byte what one process does."""
    global _blas_users, _blas_limiter, _blas_controller
    with _blas:
        if _blas_controller is None:
            from threadpoolctl import ThreadpoolController

            _blas_controller = ThreadpoolController()
        if _blas_users == 0:
            _blas_limiter = _blas_controller.limit(limits=1, user_api="blas")
        _blas_users += 1
    try:
        yield
    finally:
        with _blas:
            _blas_users -= 1
            if _blas_users == 0:
                _blas_limiter.restore_original_limits()
                _blas_limiter = None


def search_level(src: np.ndarray, dst: np.ndarray, b: int, transforms: Sequence[int],
                 dense_stride: int = 0, shift_gain: float = 1.0,
                 tie_weight: float = 0.5) -> np.ndarray:
    """Fractal codes of one level: for every grid block of ``src`` the best block of ``dst``.

    ``src``/``dst`` are (C, H, W) float32. Returns an (N, 6 + C) float32 array with columns
    sx, sy, dx, dy, k, error, c_0..c_{C-1} (positions in pixels, error = sum of squared residuals).
    ``shift_gain`` is the colour-shift contraction gamma: c = gamma * (mean(d) - mean(k(s))).
    """
    src, dst = np.asarray(src, np.float32), np.asarray(dst, np.float32)
    s_blocks, s_pos = _grid_blocks(src, b)
    if dense_stride > 0:
        d_blocks, d_pos = _dense_blocks(dst, b, dense_stride)
    else:
        d_blocks, d_pos = _grid_blocks(dst, b)
    n, c = s_blocks.shape[:2]
    m = d_blocks.shape[0]
    s_mean = s_blocks.mean(axis=(2, 3), dtype=np.float32)               # (N, C)
    d_mean = d_blocks.mean(axis=(2, 3), dtype=np.float32)               # (M, C)
    s_c = (s_blocks - s_mean[:, :, None, None]).reshape(n, -1)
    d_c = d_blocks - d_mean[:, :, None, None]
    dim = s_c.shape[1]
    # k(s) . d == s . k^-1(d): transform the candidates, so that one contiguous argmin over
    # (N, K*M) finds transform and block at once; columns are transform-major, so exact ties
    # go to the lower transform index (identity first).
    # Every term of the cost is a dot product of a source row and a candidate row, so one matrix
    # product computes all of it (row constants, which do not move the argmin, are left out):
    #   -2 s'.d' + |d'|^2                      photometric error of mean-removed blocks
    #   + lam |p_s - p_d|^2                    tie-break: the nearest of equal blocks wins
    #   + q |mu_s - mu_d|^2                    colour left over by a contracted shift
    # lam makes the tie-break at most tie_weight squared grey levels per value at the image
    # diagonal; q = b^2 (1 - gamma)^2.
    sp, dp = s_pos.astype(np.float32), d_pos.astype(np.float32)
    lam = np.float32(tie_weight * dim / (src.shape[2] ** 2 + src.shape[1] ** 2))
    q = np.float32((b * b) * (1.0 - shift_gain) ** 2)
    d_norm = np.einsum("ij,ij->i", d_c.reshape(m, -1), d_c.reshape(m, -1))
    const = d_norm + lam * np.einsum("ij,ij->i", dp, dp) + q * np.einsum("ij,ij->i", d_mean, d_mean)
    s_aug = np.concatenate([s_c, np.ones((n, 1), np.float32), sp, s_mean], axis=1)
    d_tail = np.concatenate([const[:, None], -2 * lam * dp, -2 * q * d_mean], axis=1)
    d_aug = np.concatenate([np.concatenate([-2 * dihedral(d_c, INVERSE[k]).reshape(m, -1), d_tail], axis=1)
                            for k in transforms])
    with one_blas_thread():                    # the same bits on any machine (see there)
        cost = s_aug @ d_aug.T                                            # (N, K*M)
    best = cost.argmin(axis=1)
    rows = np.arange(n)
    kk, j = np.divmod(best, m)
    k = np.asarray(transforms)[kk]
    tie = lam * np.einsum("ij,ij->i", sp - dp[j], sp - dp[j])
    row_const = np.einsum("ij,ij->i", s_c, s_c) + lam * np.einsum("ij,ij->i", sp, sp) + \
        q * np.einsum("ij,ij->i", s_mean, s_mean)
    err = cost[rows, best] + row_const - tie
    shift = shift_gain * (d_mean[j] - s_mean)                            # (N, C)
    out = np.empty((n, 6 + c), dtype=np.float32)
    out[:, 0:2] = s_pos
    out[:, 2:4] = d_pos[j]
    out[:, 4] = k
    out[:, 5] = np.maximum(err, 0.0)
    out[:, 6:] = shift
    return out


def shake_shift(ga: np.ndarray, gb: np.ndarray, max_shift: float = 4.0) -> tuple[float, float]:
    """The camera shake (dx, dy) that maps ``ga`` onto ``gb``: the phase-correlation peak within
    ``max_shift`` px of zero.

    Whole-image phase correlation finds the *dominant* displacement, which on a plain table is the
    moved object, not the camera. Searching the correlation surface only near zero picks the
    static background's peak; a parabola through the peak and its neighbours gives sub-pixel
    precision.
    """
    window = cv2.createHanningWindow(ga.shape[::-1], cv2.CV_32F)
    fa = np.fft.rfft2((ga - ga.mean()) * window)
    fb = np.fft.rfft2((gb - gb.mean()) * window)
    cross = fb * np.conj(fa)
    cross /= np.maximum(np.abs(cross), 1e-9)
    corr = np.fft.fftshift(np.fft.irfft2(cross, s=ga.shape))
    cy, cx = ga.shape[0] // 2, ga.shape[1] // 2
    r = int(math.ceil(max_shift))
    win = corr[cy - r - 1:cy + r + 2, cx - r - 1:cx + r + 2]
    inner = win[1:-1, 1:-1]
    py, px = np.unravel_index(int(np.argmax(inner)), inner.shape)
    py, px = py + 1, px + 1

    def vertex(m1: float, c0: float, p1: float) -> float:
        d = m1 - 2 * c0 + p1
        return 0.0 if d >= 0 else 0.5 * (m1 - p1) / d

    dx = px - (r + 1) + vertex(win[py, px - 1], win[py, px], win[py, px + 1])
    dy = py - (r + 1) + vertex(win[py - 1, px], win[py, px], win[py + 1, px])
    return float(dx), float(dy)


def dominant_shift(ga: np.ndarray, gb: np.ndarray) -> tuple[float, float]:
    """Whole-image phase correlation: the displacement of whatever dominates the change."""
    window = cv2.createHanningWindow(ga.shape[::-1], cv2.CV_32F)
    (dx, dy), _ = cv2.phaseCorrelate(ga.astype(np.float32), gb.astype(np.float32), window)
    return float(dx), float(dy)


def register_translation(a: np.ndarray, b: np.ndarray, mode: str = "shake",
                         max_shift: float = 2.0) -> np.ndarray:
    """``b`` (C, H, W) shifted back by the camera shake (``shake``) or by the dominant
    displacement (``dominant``) between the two images."""
    ga, gb = a.mean(axis=0), b.mean(axis=0)
    dx, dy = shake_shift(ga, gb, max_shift) if mode == "shake" else dominant_shift(ga, gb)
    m = np.float32([[1, 0, -dx], [0, 1, -dy]])
    return np.stack([cv2.warpAffine(ch, m, ch.shape[::-1], flags=cv2.INTER_LINEAR,
                                    borderMode=cv2.BORDER_REPLICATE) for ch in b])


_PRIME = np.uint64(0x100000001B3)
_SAMPLE_MIX = np.uint64(0xBF58476D1CE4E5B9)   # splitmix64's multiplier
_OFFSET = np.uint64(0xCBF29CE484222325)


def _mix(h: np.ndarray, v: np.ndarray) -> np.ndarray:
    """FNV-1a-style mixing of int64 values into uint64 hashes (wrapping arithmetic)."""
    with np.errstate(over="ignore"):
        return (h ^ v.astype(np.int64).view(np.uint64)) * _PRIME


def feature_subsets(spec: str | Sequence[str]) -> list[tuple[str, ...]]:
    """The field combinations that become features.

    ``"all"``: every non-empty subset of S, D, K, C, T except those holding S, D and T together
    (T = D - S adds nothing to S and D): 27 features per code.
    Or a list such as ``["K", "T", "K+C+T"]``.
    """
    if spec == "all":
        subsets = []
        for r in range(1, len(FIELDS) + 1):
            for combo in itertools.combinations(FIELDS, r):
                if {"S", "D", "T"} <= set(combo):
                    continue
                subsets.append(combo)
        return subsets
    if isinstance(spec, str):
        raise ValueError(f"parameter 'features' must be 'all' or a list like ['K', 'K+C+T'], not {spec!r}")
    out = []
    for item in spec:
        parts = tuple(p.strip().upper() for p in str(item).split("+"))
        bad = [p for p in parts if p not in FIELDS]
        if bad or not parts:
            raise ValueError(f"parameter 'features': {item!r} must combine fields of "
                             f"{', '.join(FIELDS)} with '+'")
        out.append(tuple(f for f in FIELDS if f in parts))
    return out


def code_features(codes: np.ndarray, b: int, subsets: list[tuple[str, ...]],
                  shift_step: float, position_step: float) -> np.ndarray:
    """Hashed features (uint64 viewed as int64) of an (N, 6 + C) code array, N * len(subsets)."""
    if len(codes) == 0:
        return np.empty(0, dtype=np.int64)
    cell = b * position_step
    sx, sy, dx, dy = (np.round(codes[:, i] / cell).astype(np.int64) for i in range(4))
    k = codes[:, 4].astype(np.int64)
    qc = np.round(codes[:, 6:] / shift_step).astype(np.int64)
    c = np.zeros(len(codes), dtype=np.int64)
    for ch in range(qc.shape[1]):  # pack per-channel shifts into one value
        c = c * 1021 + qc[:, ch]
    values = {"S": (sx, sy), "D": (dx, dy), "K": (k,), "C": (c,), "T": (dx - sx, dy - sy)}
    out = []
    for tag, combo in enumerate(subsets):
        h = np.full(len(codes), _OFFSET, dtype=np.uint64)
        h = _mix(h, np.full(len(codes), tag + 1, dtype=np.int64))
        for name in combo:
            for v in values[name]:
                h = _mix(h, v)
        out.append(h)
    return np.concatenate(out).view(np.int64)


_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
IGNORED = -2   # ``FractalIndex.dense_row`` of a frequent feature the index's sample left out
CANDIDATE_CASES = 500   # cases a sampled index looks at first for features that may be frequent


def sampled(hashes: np.ndarray, sample: float) -> np.ndarray:
    """Whether each feature hash is in the consistent sample of share ``sample``: decided by the
    hash alone (so two demonstrations keep or drop a feature they share together: the ratio
    model compares them on one feature set), by bits that the index's hash table
    does not use for its slots (the top bits of h * _GOLDEN), so kept features do not crowd them.
    """
    if sample >= 1.0:
        return np.ones(len(hashes), bool)
    h = hashes.view(np.uint64)
    with np.errstate(over="ignore"):
        mixed = (h ^ (h >> np.uint64(31))) * _SAMPLE_MIX
    return (mixed >> np.uint64(11)) < np.uint64(int(sample * (1 << 53)))


@dataclass
class HashTable:
    """Open-addressing (linear probing) map from int64 feature hashes to vocabulary ids.

    A vectorised replacement for ``searchsorted`` over millions of hashes: a lookup is one or
    two random reads per query instead of ~23 binary-search steps.
    """

    keys: np.ndarray
    values: np.ndarray   # int32 vocabulary id, -1 = empty slot
    shift: np.uint64
    max_probe: int

    @classmethod
    def build(cls, hashes: np.ndarray, load: float = 0.7) -> "HashTable":
        """A table of the next power of two holding ``hashes`` at no more than ``load``."""
        bits = max(4, int(np.ceil(np.log2(max(1.0, len(hashes) / load)))))
        size = 1 << bits
        keys = np.zeros(size, dtype=np.int64)
        values = np.full(size, -1, dtype=np.int32)
        shift = np.uint64(64 - bits)
        pending = np.arange(len(hashes))
        slots = cls._slot(hashes, shift)
        probe = 0
        while len(pending):
            s = slots[pending]
            free = values[s] < 0
            values[s[free]] = pending[free]          # among rivals for a slot, one write wins
            won = np.zeros(len(pending), bool)
            won[free] = values[s[free]] == pending[free]
            keys[s[won]] = hashes[pending[won]]
            pending = pending[~won]
            slots[pending] = (slots[pending] + 1) & (size - 1)
            probe += 1
        return cls(keys, values, shift, probe)

    @staticmethod
    def _slot(h: np.ndarray, shift: np.uint64) -> np.ndarray:
        with np.errstate(over="ignore"):
            return ((h.view(np.uint64) * _GOLDEN) >> shift).astype(np.int64)

    def lookup(self, queries: np.ndarray) -> np.ndarray:
        """Vocabulary id of each query, -1 where absent."""
        out = np.full(len(queries), -1, dtype=np.int64)
        active = np.arange(len(queries))
        slots = self._slot(queries, self.shift)
        mask = len(self.keys) - 1
        for _ in range(self.max_probe + 1):
            if not len(active):
                break
            s = slots[active]
            v = self.values[s]
            hit = (v >= 0) & (self.keys[s] == queries[active])
            out[active[hit]] = v[hit]
            go_on = (v >= 0) & ~hit
            active = active[go_on]
            slots[active] = (s[go_on] + 1) & mask
        return out


@dataclass
class FractalIndex:
    """One level's features over all cases, in two tiers.

    Frequent features (in at least ``dense_fraction`` of the cases: static background codes,
    common transforms and shifts) are a dense (features x cases) count matrix, so their share of
    the intersection is one gather, minimum and column sum: uint8 for the rows whose counts fit
    (nearly all), uint16 for the few that do not (``heavy``, numbered after them); the rest is
    an inverted index (entries sorted by vocabulary id) that a target touches only where it has
    a feature.
    """

    vocab: HashTable         # feature hash -> vocabulary id
    dense_row: np.ndarray    # per vocabulary id: its dense row (``dense``, then ``heavy``), or -1
    dense: np.ndarray        # (frequent features, cases) uint8 counts, of rows up to 255
    heavy: np.ndarray        # (frequent features, cases) uint16 counts, of rows above 255
    starts: np.ndarray       # per vocabulary id: first entry in the rare arrays (len V + 1)
    rare_cases: np.ndarray   # case of each rare entry
    rare_counts: np.ndarray  # count of each rare entry
    sizes: np.ndarray        # f(Y) of each case: its feature count, weighted by salience
    weights: np.ndarray | None = None   # salience per vocabulary id (None: every feature 1)
    unknown_weight: float = 1.0         # salience of a feature no case has
    sample: float = 1.0      # share of the rare features kept (``sampled``), for unknown ones
    frequent: HashTable | None = None    # a sampled index: its frequent features -> position
    frequent_ids: np.ndarray | None = None   # ... in ``frequent_ids``, their vocabulary ids


def build_index(hashes: Sequence[np.ndarray], counts: Sequence[np.ndarray],
                dense_fraction: float, salience: str = "count", sample: float = 1.0,
                dense_sample: float = 1.0, part_size: int = 1 << 22) -> FractalIndex:
    """``salience``: ``count`` (f = number of features, the paper) or ``idf`` (each feature weighted
    by ln((1 + N) / (1 + df)) + 1, df = cases that have it: features every case shares, such as
    static background, weigh least).

    ``sample`` < 1 keeps that share of the rare features (``sampled``: by hash, the same ones
    for every demonstration), ``dense_sample`` that share of the frequent ones (a frequent
    feature left out stays in the vocabulary, marked ``IGNORED``, so that a target's copy of
    it is left out too); f(Y) then counts the kept features only, and ``intersections`` counts
    the target's the same way, so the ratio model compares the two demonstrations on one
    feature set.

    The postings are sorted in parts of about ``part_size`` (by the top bits of the hash), so the
    sort's scratch memory is that of one part, not of the whole level; case numbers are kept in
    the narrowest integer type that holds them.
    """
    n = len(hashes)
    lengths = np.fromiter((len(h) for h in hashes), np.int64, n)
    allh = np.concatenate(hashes) if n else np.empty(0, np.int64)
    allc = np.concatenate(counts).astype(np.int32) if n else np.empty(0, np.int32)
    case_type = np.uint16 if n <= 1 << 16 else np.int32
    owner = np.repeat(np.arange(n, dtype=case_type), lengths)
    threshold = max(2, math.ceil(dense_fraction * n))
    bits = min(16, max(0, int(math.ceil(math.log2(max(1, len(allh)) / part_size)))))
    part = (allh.view(np.uint64) >> np.uint64(64 - bits)).astype(np.uint16) if bits else \
        np.zeros(len(allh), np.uint16)
    members = np.argsort(part, kind="stable") if bits else np.arange(len(allh))
    edges = np.searchsorted(part[members], np.arange((1 << bits) + 1)) if bits else [0, len(allh)]
    del part
    vocab, dfs, ignores, rare_cases, rare_counts, rare_len, blocks = [], [], [], [], [], [], []
    sizes, plain_sizes = np.zeros(n), np.zeros(n)
    for p in range(len(edges) - 1):
        take = members[edges[p]:edges[p + 1]]
        order = take[np.argsort(allh[take])]     # one part's postings, grouped by feature
        h, o, c = allh[order], owner[order], allc[order]
        del order, take
        first = np.ones(len(h), bool)
        first[1:] = h[1:] != h[:-1]
        ids = np.cumsum(first, dtype=np.int64) - 1              # feature of each posting, in part
        df = np.diff(np.append(np.flatnonzero(first), len(h)))
        fh = h[first]
        ignored = np.zeros(len(fh), bool)
        if sample < 1.0 or dense_sample < 1.0:
            freq = df >= threshold
            keep = np.where(freq, sampled(fh, dense_sample), sampled(fh, sample))
            listed = keep | freq           # a frequent feature left out stays listed, as ignored
            kept = keep[ids]
            o, c = o[kept], c[kept]
            ids = (np.cumsum(listed) - 1)[ids[kept]]
            fh, df, ignored = fh[listed], df[listed], ~keep[listed]
        plain_sizes += np.bincount(o, weights=c, minlength=n)
        frequent = (df >= threshold) & ~ignored
        dense_rows = np.cumsum(frequent) - 1
        block = np.zeros((int(frequent.sum()), n), dtype=np.uint16)
        sel = frequent[ids]
        block[dense_rows[ids[sel]], o[sel]] = np.minimum(c[sel], 65535)
        blocks.append(block)
        rare_cases.append(o[~sel])
        rare_counts.append(np.minimum(c[~sel], 65535).astype(np.uint16))
        rare_len.append(np.where(frequent | ignored, 0, df))
        if salience == "idf":
            sizes += np.bincount(o, weights=c * (np.log((1.0 + n) / (1.0 + df)) + 1.0)[ids],
                                 minlength=n)
        vocab.append(fh)
        dfs.append(df)
        ignores.append(ignored)
    del allh, members
    vocab = np.concatenate(vocab) if vocab else np.empty(0, np.int64)
    df = np.concatenate(dfs) if dfs else np.empty(0, np.int64)
    ignored = np.concatenate(ignores) if ignores else np.empty(0, bool)
    frequent = (df >= threshold) & ~ignored
    dense_row = np.full(len(vocab), -1, dtype=np.int32)
    dense_row[frequent] = np.arange(int(frequent.sum()), dtype=np.int32)
    dense_row[ignored] = IGNORED
    dense = np.concatenate(blocks) if blocks else np.zeros((0, n), np.uint16)
    del blocks
    big = dense.max(axis=1) > 255 if len(dense) else np.zeros(0, bool)
    renumber = np.empty(len(dense), np.int32)
    renumber[~big] = np.arange(int((~big).sum()), dtype=np.int32)
    renumber[big] = int((~big).sum()) + np.arange(int(big.sum()), dtype=np.int32)
    dense_row[frequent] = renumber[dense_row[frequent]]
    heavy, dense = dense[big], dense[~big].astype(np.uint8)
    starts = np.zeros(len(vocab) + 1, dtype=np.int64)
    np.cumsum(np.concatenate(rare_len) if rare_len else [], out=starts[1:])
    starts = starts.astype(np.int32 if starts[-1] < 2 ** 31 else np.int64)
    rare_c = np.concatenate(rare_cases) if rare_cases else np.empty(0, case_type)
    rare_k = np.concatenate(rare_counts) if rare_counts else np.empty(0, np.uint16)
    table = HashTable.build(vocab)
    listed = np.flatnonzero(dense_row != -1).astype(np.int32) if sample < 1.0 else None
    # a sparse table (load 1/4): most of a target's lookups are misses, which probe to a gap
    frequent_table = HashTable.build(vocab[listed], load=0.25) if listed is not None else None
    if salience == "idf":
        weights = np.log((1.0 + n) / (1.0 + df)) + 1.0
        return FractalIndex(table, dense_row, dense, heavy, starts, rare_c, rare_k, sizes, weights,
                            float(np.log(1.0 + n) + 1.0), sample, frequent_table, listed)
    return FractalIndex(table, dense_row, dense, heavy, starts, rare_c, rare_k, plain_sizes, None,
                        1.0, sample, frequent_table, listed)


def dense_sums(dense: np.ndarray, rows: np.ndarray, counts: np.ndarray, step: int = 32,
               cases: np.ndarray | None = None) -> np.ndarray:
    """sum over ``rows`` of min(dense[row], count) per case (column), exactly, for a uint8 or
    uint16 ``dense`` (a count above its largest value is that value: no cell holds more):
    ``step`` rows at a time, so a chunk stays in cache between its gather, minimum and sum, and
    summed in uint16 (a chunk's sum is at most the sum of its counts, checked, else in int32),
    which is faster than widening every cell. At 10,000 cases a target hits thousands of dense
    rows. ``cases``: only those columns (sorted), one sum each."""
    out = np.zeros(dense.shape[1] if cases is None else len(cases), np.int64)
    if not len(rows) or not len(out):
        return out
    top = np.iinfo(dense.dtype).max
    c = np.minimum(counts, top).astype(dense.dtype)
    acc = np.uint16 if int(c.max()) * step <= 65535 else np.int32
    for lo in range(0, len(rows), step):
        block = dense[rows[lo:lo + step]] if cases is None else \
            dense[np.ix_(rows[lo:lo + step], cases)]
        np.minimum(block, c[lo:lo + step, None], out=block)
        out += np.add.reduce(block, axis=0, dtype=acc)
    return out


def feature_ids(index: FractalIndex, hashes: np.ndarray) -> np.ndarray:
    """Vocabulary id of each hash, -1 where the index does not list it. In a sampled index a
    hash outside the rare sample can only be listed as a frequent feature, so it is looked up
    in the small table of those (which stays in cache) and only the sample in the large one."""
    if index.frequent is None or index.frequent_ids is None:
        return index.vocab.lookup(hashes)
    rare = sampled(hashes, index.sample)
    pos = np.full(len(hashes), -1, dtype=np.int64)
    pos[rare] = index.vocab.lookup(hashes[rare])
    found = index.frequent.lookup(hashes[~rare])
    pos[~rare] = np.where(found >= 0, index.frequent_ids[np.maximum(found, 0)], -1)
    return pos


@dataclass
class TargetFeatures:
    """A target's features at one level as an index sees them: the vocabulary ids and counts
    of those it lists (ignored ones left out), and f(X), the target's salience-weighted count
    over the index's feature set (known features, and unknown ones in its sample)."""

    ids: np.ndarray
    counts: np.ndarray
    fx: float


def target_features(index: FractalIndex, hashes: np.ndarray, counts: np.ndarray) -> TargetFeatures:
    pos = feature_ids(index, hashes)
    known = pos >= 0
    ids, tc = pos[known], counts[known].astype(np.int64)
    live = index.dense_row[ids] != IGNORED
    ids, tc = ids[live], tc[live]
    unknown = ~known if index.sample >= 1.0 else ~known & sampled(hashes, index.sample)
    w = index.weights
    fx = float(tc.sum() + counts[unknown].sum()) if w is None else \
        float((tc * w[ids]).sum() + counts[unknown].sum() * index.unknown_weight)
    return TargetFeatures(ids, tc, fx)


def frequent_part(index: FractalIndex, t: TargetFeatures, cases: np.ndarray | None = None) -> np.ndarray:
    """The frequent features' share of f(X & Y): per case, or per one of ``cases`` (sorted)."""
    out = np.zeros(len(index.sizes) if cases is None else len(cases))
    rows = index.dense_row[t.ids]
    dense = rows >= 0
    if not dense.any():
        return out
    w, light = index.weights, len(index.dense)
    for matrix, sel, first in ((index.dense, dense & (rows < light), 0),
                               (index.heavy, rows >= light, light)):
        if not sel.any():
            continue
        if w is None:
            out += dense_sums(matrix, rows[sel] - first, t.counts[sel], cases=cases)
        else:
            block = matrix[rows[sel] - first] if cases is None else \
                matrix[np.ix_(rows[sel] - first, cases)]
            block = block.astype(np.float32)                                   # (k, cases)
            np.minimum(block, t.counts[sel][:, None].astype(np.float32), out=block)
            out += w[t.ids[sel]].astype(np.float32) @ block
    return out


def rare_part(index: FractalIndex, t: TargetFeatures) -> np.ndarray:
    """The rare features' share of f(X & Y), per case: the postings of the target's rare
    features."""
    n = len(index.sizes)
    rare = index.dense_row[t.ids] < 0
    ids, tc = t.ids[rare], t.counts[rare]
    lo, hi = index.starts[ids].astype(np.int64), index.starts[ids + 1].astype(np.int64)
    lengths = hi - lo
    total = int(lengths.sum())
    if not total:
        return np.zeros(n)
    ends = np.cumsum(lengths)
    entries = np.repeat(lo - (ends - lengths), lengths) + np.arange(total)
    contrib = np.minimum(index.rare_counts[entries].astype(np.int64),
                         np.repeat(tc, lengths)).astype(np.float64)
    if index.weights is not None:
        contrib *= np.repeat(index.weights[ids], lengths)
    return np.bincount(index.rare_cases[entries], weights=contrib, minlength=n)


def intersections(index: FractalIndex, hashes: np.ndarray,
                  counts: np.ndarray) -> tuple[np.ndarray, float]:
    """f(X & Y) for every case Y (sum over features of min(count in X, count in Y), weighted by
    salience), and f(X) of the target."""
    if len(hashes) == 0:
        return np.zeros(len(index.sizes)), 0.0
    t = target_features(index, hashes, counts)
    return frequent_part(index, t) + rare_part(index, t), t.fx


@dataclass
class FractalStrategy(StrategyBase):
    """The fractal strategy; every field is a YAML parameter (docs/fractal.md)."""

    name: ClassVar[str] = "fractal"
    version: ClassVar[str] = "2"   # 2: tie-break by squared distance, inside the one matrix product
    score_params: ClassVar[tuple[str, ...]] = ("alpha", "beta", "combine_levels", "dense_fraction",
                                               "salience", "sample", "dense_sample", "sample_min_cases",
                                               "shortlist", "shortlist_levels")
    prepared_types: ClassVar[tuple[type, ...]] = (FractalIndex, HashTable)   # saved beside the cache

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
    #: camera robustness (strategies/photometric.py, docs/camera.md): each image's intensities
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
        lazily) and the levels built one after the other, each level's features dropped once
        its index is built, so only one level's postings are sorted at a time.

        A sampled index (``sampling``) keeps, as each case is read, only the features the
        index may keep: those in the rare sample and those that may be frequent (in at least
        half ``dense_fraction`` of ``CANDIDATE_CASES`` evenly spaced cases read first), so the
        build holds a fraction of the features, not all of them (at 10,000 cases, gigabytes).
        ``build_index`` then decides exactly on what it got; a frequent feature missed by the
        first look (which a binomial bound makes vanishingly rare) is simply not kept, on both
        sides, like any feature outside the sample."""
        levels = len(self.sizes())
        large = self.sampling(len(case_reprs))
        candidates = self._frequent_candidates(case_reprs, levels) if large else None
        hashes: list[list[np.ndarray]] = [[] for _ in range(levels)]
        counts: list[list[np.ndarray]] = [[] for _ in range(levels)]
        for r in case_reprs:
            for lv in range(levels):
                h, c = r[f"L{lv}/hash"], r[f"L{lv}/count"]
                if candidates is not None:
                    keep = sampled(h, self.sample) | (candidates[lv].lookup(h) >= 0)
                    h, c = h[keep], c[keep]
                hashes[lv].append(h)
                counts[lv].append(c)
        out = []
        for lv in range(levels):
            out.append(build_index(hashes[lv], counts[lv], self.dense_fraction, self.salience,
                                   self.sample if large else 1.0,
                                   self.dense_sample if large else 1.0))
            hashes[lv] = counts[lv] = []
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
    def changed_codes(self, rep: Representation, demonstration: Demonstration, level: int,
                      threshold: float = 12.0) -> tuple[np.ndarray, np.ndarray]:
        """(codes, their K+C+T feature hashes) of the changed region at ``level``: the grid blocks
        whose mean absolute difference between S_i and S_f (prepared and registered as ``encode``
        does) exceeds ``threshold`` grey levels."""
        b = self.sizes()[level]
        a, f = self.registered(demonstration.initial.image, demonstration.final.image)
        diff = np.abs(a - f).mean(axis=0)
        ny, nx = diff.shape[0] // b, diff.shape[1] // b
        block_diff = diff[: ny * b, : nx * b].reshape(ny, b, nx, b).mean(axis=(1, 3)).ravel()
        codes = rep[f"L{level}/codes"][block_diff > threshold]      # codes are in grid order
        return codes, code_features(codes, b, [("K", "C", "T")], self.shift_step, self.position_step)

    def explain(self, target_repr: Representation, case_repr: Representation,
                target: Demonstration, case: Case, level: int | None = None) -> list[Figure]:
        """The codes of the changed region that target and case share: per side, arrows from the
        source block of S_i to its block of S_f for every block that changed between the states;
        those whose transformation (transform K, colour shift C, translation T) the other side's
        changed region also has are drawn thick in orange, the rest thin in grey (Fig. 3d)."""
        level = min(1, len(self.sizes()) - 1) if level is None else level   # 30 px: readable
        b = self.sizes()[level]
        t_codes, t_feat = self.changed_codes(target_repr, target, level)
        c_codes, c_feat = self.changed_codes(case_repr, case, level)
        shared = {"target": np.isin(t_feat, c_feat), "case": np.isin(c_feat, t_feat)}
        panels, counts = [], {}
        for who, codes, demo, key in (("target", t_codes, target, "target"),
                                      (f"case {case.id}", c_codes, case, "case")):
            img = as_bgr(demo.initial.image, self.working_size)
            mask = shared[key]
            order = np.argsort(mask, kind="stable")             # shared arrows drawn last, on top
            src, dst = codes[order, 0:2] + b / 2, codes[order, 2:4] + b / 2
            plain = draw_arrows(img, src[~mask[order]], dst[~mask[order]],
                                [(170, 170, 170)] * int((~mask).sum()), None)
            panel = draw_arrows(plain, src[mask[order]], dst[mask[order]],
                                [(0, 120, 255)] * int(mask.sum()),
                                f"{who}: {int(mask.sum())} of {len(codes)} changing codes shared",
                                None if len(codes) else "no block changed", thickness=2)
            panels.append(panel)
            counts[f"{key}_codes"] = int(len(codes))
            counts[f"{key}_shared"] = int(mask.sum())
        return [Figure(f"{self.name}.png", side_by_side(*panels),
                       f"Fractal codes of the changed region at level {level} ({b} px blocks): "
                       "arrows from a source block of S_i to its best block of S_f; thick orange: "
                       "the other side has a code of the same transformation (transform, colour "
                       "shift and translation), thin grey: it has not.", counts)]

