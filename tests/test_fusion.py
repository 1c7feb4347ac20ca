"""Fusion: the combined score is the sum of each strategy's part, whatever the method."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.mark.parametrize("spec", [
    {"method": "weighted", "normalise": "rank", "weights": {"a": 2.0, "b": 0.0}},
    {"method": "weighted", "normalise": "zscore"},
    {"method": "selector", "normalise": "minmax"},
    {"method": "rrf", "rrf_k": 3.0, "weights": {"b": 0.5}},
    {"method": "single", "strategy": "b"},
])
def test_fuse_is_the_sum_of_the_contributions(spec):
    from cbr.config import CombineSpec
    from cbr.fusion import contributions, fuse

    rng = np.random.default_rng(3)
    scores = {n: rng.normal(size=7) for n in ("a", "b", "c")}
    combine = CombineSpec(**spec)
    parts = contributions(scores, combine)
    assert list(parts) == ["a", "b", "c"]
    assert np.array_equal(sum(parts.values()), fuse(scores, combine))
    override = {"a": 0.1, "b": 3.0, "c": 1.0}
    assert np.array_equal(sum(contributions(scores, combine, override).values()), fuse(scores, combine, override))
