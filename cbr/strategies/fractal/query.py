"""Scoring a target's features against a fractal index: f(X & Y) for every case Y at once.

The target's hashes are looked up in the index's vocabulary; the frequent features' share of the
intersection is a gather, minimum and column sum over the dense matrix, the rare features' share
a bincount over their postings: no Python loop over cases or features.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cbr.strategies.fractal.index import IGNORED, FractalIndex, sampled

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
    """The target's features as ``index`` sees them; a segment indexed with another index's
    classes (``FractalIndex.classes``) first keeps those the classes keep, so f(X) is the
    same against it as against that index."""
    if index.classes is not None:
        keep = index.classes.kept(hashes)
        hashes, counts = hashes[keep], counts[keep]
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

