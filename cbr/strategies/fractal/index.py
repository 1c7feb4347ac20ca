"""The fractal index of one level over all cases: built once, scored by strategies.fractal.query.

Features in at least ``dense_fraction`` of the cases are a dense (features x cases) count
matrix, the rest an inverted index (postings sorted by vocabulary id); an open-addressing hash
table maps feature hashes to vocabulary ids. Above ``sample_min_cases`` an index keeps a
consistent sample of the features (``sampled``: decided by the hash alone, so two
demonstrations keep or drop a feature they share together); docs/scaling.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from cbr.strategies.fractal.postings import Postings, part_bits

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_SAMPLE_MIX = np.uint64(0xBF58476D1CE4E5B9)   # splitmix64's multiplier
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
    #: a segment indexed with another index's feature classes (``Classes``): a target's features
    #: count only where those classes keep them (``query.target_features``)
    classes: "Classes | None" = None


@dataclass
class Classes:
    """A sampled index's feature classes, for a segment indexed beside it (``kept``): a
    feature listed as frequent counts when the index kept it (``ignored`` false), any other
    when it is in the rare sample, decided by its hash alone."""

    frequent: HashTable      # the index's frequent features (kept or left out) -> position
    ignored: np.ndarray      # per position: left out by the frequent sample
    sample: float            # the rare features' share

    @classmethod
    def of(cls, index: "FractalIndex") -> "Classes":
        """The classes of a sampled index (the classes a segment beside it was built with, for
        one itself beside another)."""
        if index.classes is not None:
            return index.classes
        if index.frequent is None or index.frequent_ids is None:      # not sampled: all count
            return cls(HashTable.build(np.empty(0, np.int64)), np.zeros(0, bool), 1.0)
        return cls(index.frequent, index.dense_row[index.frequent_ids] == IGNORED, index.sample)

    def kept(self, hashes: np.ndarray) -> np.ndarray:
        """Whether each feature hash counts under these classes."""
        if not len(self.ignored):
            return sampled(hashes, self.sample)
        pos = self.frequent.lookup(hashes)
        return np.where(pos >= 0, ~self.ignored[np.maximum(pos, 0)], sampled(hashes, self.sample))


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
    total = sum(len(h) for h in hashes)
    postings = Postings(part_bits(total, part_size), budget=1 << 62)   # given in memory: kept there
    for h, c in zip(hashes, counts):
        postings.add(h, c)
    return build_from(postings, dense_fraction, salience, sample, dense_sample)


def build_from(postings: Postings, dense_fraction: float, salience: str = "count",
               sample: float = 1.0, dense_sample: float = 1.0) -> FractalIndex:
    """``build_index`` of the postings gathered case by case (``Postings``: in parts by hash
    range, spilled to disk past its budget), one part in memory at a time."""
    n = postings.cases
    case_type = np.uint16 if n <= 1 << 16 else np.int32
    threshold = max(2, math.ceil(dense_fraction * n))
    vocab, dfs, ignores, rare_cases, rare_counts, rare_len, blocks = [], [], [], [], [], [], []
    sizes, plain_sizes = np.zeros(n), np.zeros(n)
    for h, c, o in postings.parts():
        order = np.argsort(h)                  # one part's postings, grouped by feature
        h, o, c = h[order], o[order].astype(case_type), c[order]
        del order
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

