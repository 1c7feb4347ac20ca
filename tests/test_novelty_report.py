"""The hold-one-label-out novelty report (cbr/bench/novelty.py) on hand-made score matrices."""

from __future__ import annotations

import numpy as np
import pytest

from cbr.bench.novelty import auroc, format_novelty, held_out_novelty, novelty_report
from cbr.config import CombineSpec


def _matrices(seed: int = 0, separation: float = 3.0):
    """Two labels of 6 cases each whose scores are high within a label, low across."""
    rng = np.random.default_rng(seed)
    labels = np.array(["a"] * 6 + ["b"] * 6, dtype=object)
    same = labels[:, None] == labels[None, :]
    good = np.where(same, separation, 0.0) + rng.normal(0, 1, (12, 12))
    noise = rng.normal(0, 1, (12, 12))
    return {"good": good, "noise": noise}, labels


def test_auroc_is_the_mann_whitney_probability():
    assert auroc(np.array([3.0, 2.0, 1.0, 0.0]), np.array([True, True, False, False])) == 1.0
    assert auroc(np.array([0.0, 1.0]), np.array([True, False])) == 0.0
    assert auroc(np.array([1.0, 1.0]), np.array([True, False])) == 0.5
    assert auroc(np.array([1.0]), np.array([True])) is None


def test_a_held_out_label_is_novel_to_a_separating_strategy_and_not_to_noise():
    matrices, labels = _matrices()
    p = held_out_novelty(matrices, labels, "a")
    assert set(p) == {"good", "noise"} and all(v.shape == (12,) for v in p.values())
    assert p["good"][:6].mean() < p["good"][6:].mean()
    assert ((p["good"] > 0) & (p["good"] <= 1)).all()
    report = novelty_report(matrices, labels, CombineSpec(method="weighted", normalise="rank"))
    assert report["pooled"]["good"] > 0.8
    assert abs(report["pooled"]["noise"] - 0.5) < 0.3
    trade = report["tradeoff"]
    small, large = trade["0.01"], trade["0.4"]
    assert small["novel"] == large["novel"] == 12 and small["known"] == 12
    assert large["novel_abstained"] >= small["novel_abstained"]
    assert large["known_abstained"] >= small["known_abstained"]
    text = format_novelty(report, "toy", markdown=True)
    assert "| pooled |" in text and "| alpha |" in text


@pytest.mark.parametrize("held", ["a", "b"])
def test_a_known_target_is_never_compared_with_itself(held):
    matrices, labels = _matrices(1)
    m = {"self": np.where(np.eye(12, dtype=bool), 1e9, matrices["good"])}
    p = held_out_novelty(m, labels, held)
    assert (p["self"][labels != held] < 1.0).any()   # a self score of 1e9 would make every known p 1
