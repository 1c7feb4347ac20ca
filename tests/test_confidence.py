"""A retrieval's confidence (cbr/confidence.py): P(its label is right) in [0, 1], from an
isotonic fit of right-or-wrong on the label margin over the library's own cases, each left out;
monotone in the margin, None on a library too small for it."""

from __future__ import annotations

import numpy as np

from cbr import CaseMemory, Config
from cbr.confidence import Confidence, label_margin
from tests.conftest import TOY_CONFIG, toy_target, write_library


def test_the_label_margin_is_the_gap_to_the_best_other_label():
    assert label_margin(np.array([3.0, 2.5, 1.0]), ["a", "a", "b"]) == 2.0
    assert label_margin(np.array([3.0, 3.0]), ["a", "b"]) == 0.0
    assert label_margin(np.array([3.0, 1.0]), ["a", "a"]) == float("inf")


def test_the_fit_is_monotone_bounded_away_from_certainty_and_calibrated_in_the_large():
    rng = np.random.default_rng(0)
    m = rng.exponential(1.0, 400)
    right = rng.random(400) < 1 - np.exp(-2 * m)          # P(right | m) = 1 - exp(-2m)
    c = Confidence.fit(m, right, cases=400)
    grid = np.linspace(0, 5, 50)
    p = np.array([c(x) for x in grid])
    assert np.all(np.diff(p) >= -1e-12) and p.min() > 0 and p.max() < 1
    fresh = rng.exponential(1.0, 2000)
    truth = 1 - np.exp(-2 * fresh)
    assert abs(np.mean([c(x) for x in fresh]) - truth.mean()) < 0.05
    assert c(float("inf")) == p.max() and not c.stale(420) and c.stale(460)


def test_a_memory_says_how_likely_its_answer_is_and_a_small_one_does_not_guess(tmp_path):
    config = Config.from_dict(TOY_CONFIG)
    memory = CaseMemory.open(write_library(tmp_path / "lib", n_per_label=8), config=config,
                             show_progress=False)
    answers = [memory.retrieve(toy_target(label, seed), k=3) for label in ("dark", "bright")
               for seed in (70, 80, 90)]
    assert all(r.confidence is not None and 0 < r.confidence < 1 for r in answers)
    assert all(r.to_dict()["confidence"] == r.confidence for r in answers)
    model = memory.retriever.confidence_model()
    assert model is not None and model.n == 16 and model.cases == 16     # every case, left out
    by_margin = sorted(answers, key=lambda r: r.margin)
    assert [r.confidence for r in by_margin] == sorted(r.confidence for r in by_margin)
    small = CaseMemory.open(write_library(tmp_path / "small", n_per_label=4), config=config,
                            show_progress=False)
    assert small.retrieve(toy_target("dark"), k=1).confidence is None    # 8 cases: too few


def test_the_calibration_is_saved_so_the_next_command_does_not_pay_for_it(tmp_path):
    config = Config.from_dict(TOY_CONFIG)
    lib = write_library(tmp_path / "lib", n_per_label=8)
    first = CaseMemory.open(lib, config=config, show_progress=False)
    c1 = first.retrieve(toy_target("dark"), k=1).confidence
    saved = list((lib / ".vcbr-index").glob("confidence-*.json"))
    assert len(saved) == 1
    second = CaseMemory.open(lib, config=config, show_progress=False)
    calls = []
    inner = second.retriever.retrieve
    second.retriever.retrieve = lambda *a, **kw: calls.append(kw.get("confidence", True)) or inner(*a, **kw)
    assert second.retrieve(toy_target("dark"), k=1).confidence == c1
    assert calls == [True]                                   # the one retrieval asked, no calibration
    saved[0].write_text(saved[0].read_text().replace('"right": [', '"right": [false, '))   # damaged
    third = CaseMemory.open(lib, config=config, show_progress=False)
    assert third.retrieve(toy_target("dark"), k=1).confidence == c1      # made again, not trusted
