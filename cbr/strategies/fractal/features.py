"""Fractal codes as hashed features: one per chosen combination of a code's fields.

The fields of a code <<sx,sy>,<dx,dy>,k,c> are its source position S, destination position D,
transform K, quantised colour shift C and translation T = D - S; each combination in
``feature_subsets`` hashes (FNV-1a-style, vectorised) to one int64 feature per code, the
multisets that Tversky's ratio model compares.
"""

from __future__ import annotations

import itertools
from typing import Sequence

import numpy as np

FIELDS = ("S", "D", "K", "C", "T")  # source pos, destination pos, transform, colour shift, translation


_PRIME = np.uint64(0x100000001B3)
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
    if isinstance(spec, str) or not isinstance(spec, (list, tuple)) or not spec:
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

