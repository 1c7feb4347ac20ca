"""Fusion (cbr/fusion.py) on inputs small enough to work out by hand: each method's combined
score and each strategy's part of it are checked against values computed here, independently
of the code, and the order they give is the one the weights call for."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cbr.config import CombineSpec
from cbr.errors import ConfigError
from cbr.fusion import contributions, fuse, normalise, ranks

# Four candidates. a ranks them 0 > 2 = 3 > 1, b ranks them 1 > 3 > 2 > 0, c cannot tell them apart.
SCORES = {"a": np.array([3.0, 1.0, 2.0, 2.0]),
          "b": np.array([10.0, 40.0, 20.0, 30.0]),
          "c": np.array([0.5, 0.5, 0.5, 0.5])}
R2, R5 = math.sqrt(2.0), math.sqrt(5.0)
# Worked out by hand from the definitions in docs/configuration.md, "combine":
NORMALISED = {
    "minmax": {"a": [1, 0, 0.5, 0.5], "b": [0, 1, 1 / 3, 2 / 3], "c": [0, 0, 0, 0]},
    # rank: ranks a = 1, 4, 2.5, 2.5 and b = 4, 1, 3, 2; 1 - (rank - 1) / 3; c all tie at 2.5
    "rank": {"a": [1, 0, 0.5, 0.5], "b": [0, 1, 1 / 3, 2 / 3], "c": [0.5, 0.5, 0.5, 0.5]},
    # zscore: a has mean 2 and std 1/sqrt(2); b has mean 25 and std 5 sqrt(5); c has std 0
    "zscore": {"a": [R2, -R2, 0, 0], "b": [-3 / R5, 3 / R5, -1 / R5, 1 / R5], "c": [0, 0, 0, 0]},
}


@pytest.mark.parametrize("method", sorted(NORMALISED))
def test_each_normalisation_gives_the_values_worked_out_by_hand(method):
    for name, expected in NORMALISED[method].items():
        np.testing.assert_allclose(normalise(SCORES[name], method), expected, atol=1e-12)


def test_ranks_put_the_best_first_and_ties_share_their_mean_rank():
    assert ranks(SCORES["a"]).tolist() == [1.0, 4.0, 2.5, 2.5]
    assert ranks(SCORES["b"]).tolist() == [4.0, 1.0, 3.0, 2.0]
    assert ranks(SCORES["c"]).tolist() == [2.5] * 4
    assert normalise(np.array([7.0]), "rank").tolist() == [1.0]   # one candidate: the best


CASES = [
    # (combine spec, override weights, expected parts per strategy, expected total)
    ({"method": "weighted", "normalise": "minmax"}, None,
     {"a": [1, 0, 0.5, 0.5], "b": [0, 1, 1 / 3, 2 / 3], "c": [0, 0, 0, 0]},
     [1, 1, 5 / 6, 7 / 6]),
    ({"method": "weighted", "normalise": "rank", "weights": {"a": 2.0, "b": 0.0}}, None,
     {"a": [2, 0, 1, 1], "b": [0, 0, 0, 0], "c": [0.5, 0.5, 0.5, 0.5]},
     [2.5, 0.5, 1.5, 1.5]),
    ({"method": "weighted", "normalise": "zscore", "weights": {"b": 2.0}}, None,
     {"a": [R2, -R2, 0, 0], "b": [-6 / R5, 6 / R5, -2 / R5, 2 / R5], "c": [0, 0, 0, 0]},
     [R2 - 6 / R5, 6 / R5 - R2, -2 / R5, 2 / R5]),
    # rrf, k = 3: w / (3 + rank)
    ({"method": "rrf", "rrf_k": 3.0, "weights": {"b": 0.5}}, None,
     {"a": [1 / 4, 1 / 7, 2 / 11, 2 / 11], "b": [1 / 14, 1 / 8, 1 / 12, 1 / 10], "c": [2 / 11] * 4},
     [1 / 4 + 1 / 14 + 2 / 11, 1 / 7 + 1 / 8 + 2 / 11, 4 / 11 + 1 / 12, 4 / 11 + 1 / 10]),
    # the selector's per-target weights replace the spec's (here minmax-normalised scores)
    ({"method": "selector", "normalise": "minmax", "weights": {"a": 5.0}}, {"a": 0.1, "b": 3.0, "c": 1.0},
     {"a": [0.1, 0, 0.05, 0.05], "b": [0, 3, 1, 2], "c": [0, 0, 0, 0]},
     [0.1, 3, 1.05, 2.05]),
    # single: the named strategy's raw scores, whatever the other weights say
    ({"method": "single", "strategy": "b"}, None,
     {"a": [0, 0, 0, 0], "b": [10, 40, 20, 30], "c": [0, 0, 0, 0]},
     [10, 40, 20, 30]),
]


@pytest.mark.parametrize("spec, override, parts, total", CASES,
                         ids=[f"{c[0]['method']}-{c[0].get('normalise', '')}" for c in CASES])
def test_fused_scores_and_parts_are_the_weighted_combination_worked_out_by_hand(spec, override, parts, total):
    combine = CombineSpec(**spec)
    got = contributions(SCORES, combine, override)
    assert list(got) == ["a", "b", "c"]                 # shown in the configured order
    for name, expected in parts.items():
        np.testing.assert_allclose(got[name], expected, atol=1e-12, err_msg=name)
    np.testing.assert_allclose(fuse(SCORES, combine, override), total, atol=1e-12)


def test_the_weights_decide_the_order():
    """a alone prefers candidate 0, b alone candidate 1: the heavier strategy's favourite wins;
    with equal weights on rank-normalised scores the two favourites tie and candidate 3, second
    for both, beats them."""
    two = {n: SCORES[n] for n in ("a", "b")}

    def best(weights, normalise="rank"):
        return int(np.argmax(fuse(two, CombineSpec("weighted", weights=weights, normalise=normalise))))

    assert best({"a": 3.0, "b": 1.0}) == 0
    assert best({"a": 1.0, "b": 3.0}) == 1
    assert best({"a": 1.0, "b": 0.0}) == 0 and best({"a": 0.0, "b": 1.0}) == 1
    equal = fuse(two, CombineSpec("weighted", normalise="rank"))
    np.testing.assert_allclose(equal, [1.0, 1.0, 5 / 6, 7 / 6], atol=1e-12)
    assert int(np.argmax(equal)) == 3
    rrf = fuse(two, CombineSpec("rrf", rrf_k=1.0, weights={"a": 1.0, "b": 2.0}))
    assert np.argsort(-rrf).tolist() == [1, 3, 0, 2]      # 1/5 + 2/2 > 1/3.5 + 2/3 > 1/2 + 2/5 > 1/3.5 + 2/4


def test_normalising_makes_fusion_blind_to_each_strategy_s_scale():
    """A strategy's scores multiplied by 1000 and shifted (a match count beside a distance)
    fuse to the same values under every normalisation: only their order and spread count."""
    scaled = dict(SCORES, b=SCORES["b"] * 1000.0 + 7.0)
    for method in ("minmax", "rank", "zscore"):
        spec = CombineSpec("weighted", normalise=method, weights={"a": 0.7, "b": 1.3})
        np.testing.assert_allclose(fuse(scaled, spec), fuse(SCORES, spec), atol=1e-12)
    raw = CombineSpec("single", strategy="b")
    assert fuse(scaled, raw).tolist() == (SCORES["b"] * 1000.0 + 7.0).tolist()


@pytest.mark.parametrize("weight", [-1.0, float("nan"), float("inf")])
def test_a_weight_that_is_negative_or_not_finite_is_refused(weight):
    with pytest.raises(ConfigError, match=r"the weight of b is .*finite and >= 0"):
        fuse(SCORES, CombineSpec("weighted", weights={"b": weight}))
    with pytest.raises(ConfigError, match=r"the weight of a is"):
        fuse(SCORES, CombineSpec("selector"), {"a": weight})
