"""Abstention as one conformal test over the voting strategies (cbr/novelty.py): its false
abstention rate stays under alpha whatever the number of strategies, a library too small for
alpha answers (and says why once), and an image no case resembles is still refused."""

from __future__ import annotations

import logging

import numpy as np
import pytest

from cbr import Case, CaseMemory, Config
from cbr.novelty import AbstainSpec, judge, min_cases


def _draws(rng: np.random.Generator, n: int, m: int) -> np.ndarray:
    """n demonstrations' best scores under m strategies that agree in part (shared factor)."""
    shared = rng.normal(size=(n, 1))
    return 0.5 + 0.1 * (0.6 * shared + 0.8 * rng.normal(size=(n, m)))


@pytest.mark.parametrize("m", [1, 6])
def test_targets_like_the_cases_are_abstained_on_at_most_alpha_whatever_the_strategy_count(m):
    rng = np.random.default_rng(m)
    alpha, n, trials, abstained = 0.05, 199, 600, 0
    for _ in range(trials):
        both = _draws(rng, n + 1, m)                  # the target is exchangeable with the cases
        cal = {f"s{j}": both[:n, j] for j in range(m)}
        verdict = judge({f"s{j}": both[n, j] for j in range(m)}, cal, AbstainSpec(alpha=alpha))
        abstained += verdict.abstained
    # the old rule (each strategy below its own k-th lowest, any one of them) gave about m * alpha
    assert abstained / trials <= alpha + 3 * np.sqrt(alpha * (1 - alpha) / trials)
    assert abstained > 0                               # and the test does abstain at its rate


def test_a_target_far_below_one_strategys_cases_is_abstained_on_and_the_reason_names_it():
    rng = np.random.default_rng(3)
    cal = {f"s{j}": col for j, col in enumerate(_draws(rng, 300, 4).T)}
    best = {"s0": 0.0, "s1": 0.5, "s2": 0.5, "s3": 0.5}      # only s0 sees that it is like nothing
    verdict = judge(best, cal, AbstainSpec(alpha=0.01))
    assert verdict.abstained and verdict.p is not None and verdict.p <= 0.01
    assert verdict.reason.startswith("too far from every case") and "s0: best score 0 is below" in verdict.reason
    assert "s1" not in verdict.reason


def test_a_library_too_small_for_alpha_answers_and_says_why():
    cal = {"a": np.linspace(0.3, 0.6, 12), "b": np.linspace(0.2, 0.9, 12)}
    verdict = judge({"a": 0.0, "b": 0.0}, cal, AbstainSpec(alpha=0.01))
    assert not verdict.abstained and verdict.p is None
    assert verdict.note == "abstention is off: its calibration rests on 12 cases, and a rate of 0.01 needs at least 99"
    assert judge({"a": 0.0, "b": 0.0}, cal, AbstainSpec(alpha=0.1)).abstained      # 1/13 <= 0.1
    floor = judge({"a": 0.0, "b": 0.0}, cal, AbstainSpec(alpha=0.01, min_similarity={"a": 0.1}))
    assert floor.abstained and "under min_similarity" in floor.reason       # raw floors still hold
    assert [min_cases(a) for a in (0.01, 0.05, 0.1, 0.15, 0.5)] == [99, 19, 9, 6, 1]


def _scene(x: int, y: int) -> np.ndarray:
    img = np.full((120, 160, 3), 200, np.uint8)
    img[y:y + 30, x:x + 30] = (40, 90, 160)
    return img


def test_a_small_memory_answers_every_target_and_warns_once(caplog):
    cases = [Case(_scene(10 + 9 * i, 20), _scene(20 + 9 * i, 70), id=f"c/{i}", label=f"l{i % 3}")
             for i in range(12)]
    memory = CaseMemory.from_cases(cases, Config.from_dict({"strategies": {"sift-matching": {}},
                                                            "abstain": {"alpha": 0.01}}))
    blank = np.full((120, 160, 3), 200, np.uint8)
    with caplog.at_level(logging.WARNING, logger="cbr.retriever"):
        answers = [memory.retrieve(Case(blank, blank, id="t", label="t"), k=1) for _ in range(3)]
    assert all(not r.abstained and r.label is not None for r in answers)
    notes = [r.getMessage() for r in caplog.records if "abstention is off" in r.getMessage()]
    assert len(notes) == 1 and "rests on 12 cases" in notes[0]


def test_evaluate_abstains_on_exactly_the_targets_a_memory_without_them_abstains_on(tmp_path):
    """`vcbr evaluate` judges each leave-one-out target as retrieve would from the library less
    that target: same verdicts, and coverage / accuracy on the answered from them."""
    from cbr.evaluation import Protocol
    from cbr.evaluation.runner import evaluate
    from tests.conftest import TOY_CONFIG, scene, write_library

    lib = write_library(tmp_path / "lib", n_per_label=6)
    config = Config.from_dict({**TOY_CONFIG, "abstain": {"alpha": 0.2}})
    memory = CaseMemory.open(lib, config=config, show_progress=False)
    odd = Case(scene(500, 250), scene(501, 5), id="odd/0", label="dark")      # like nothing here
    memory = CaseMemory.from_cases(list(memory.cases) + [odd], config)
    [result] = evaluate(memory, [Protocol.load("loo")], ensemble=False)
    [column] = result.results
    expected = {}
    for i, case in enumerate(memory.cases):
        rest = CaseMemory.from_cases([c for j, c in enumerate(memory.cases) if j != i], config)
        expected[case.id] = rest.retrieve(case, k=1).abstained
    assert {o.target: o.abstained for o in column.outcomes} == expected
    assert expected["odd/0"] and sum(expected.values()) < len(expected)      # the test can tell
    s = column.summary()
    answered = [o for o in column.outcomes if not o.abstained]
    assert s["coverage"] == len(answered) / len(column.outcomes)
    assert s["answered_accuracy"] == sum(o.correct for o in answered) / len(answered)
