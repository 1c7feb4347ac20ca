"""Explanations that explain: the fractal figure counts what its score counted, at every level;
the transformation and flow figures show S_f; every figure and the page say in a sentence why the
case ranked where it did, against the runner-up."""

from __future__ import annotations

import html

import numpy as np
import pytest

from cbr import CaseMemory, Demonstration
from cbr.datasets.tabletop import generate_library


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    root = tmp_path_factory.mktemp("why")
    lib = generate_library(root / "lib", participants=1, orientations=2, skills=["box-closing", "pouring"],
                           show_progress=False)
    other = generate_library(root / "other", seed=9, participants=1, orientations=1,
                             skills=["box-closing"], show_progress=False)
    memory = CaseMemory.open(lib)
    target = Demonstration.from_paths(other / "box-closing/p1/a-1-initial.jpg",
                                      other / "box-closing/p1/a-1-final.jpg")
    return memory, target, memory.retrieve(target, k=3)


def test_the_fractal_figure_counts_what_the_score_counted_at_every_level(setup):
    memory, target, retrieval = setup
    fractal = memory.strategies["fractal"]
    t_rep = retrieval.target_representations["fractal"]
    per_level = fractal.level_similarities(t_rep, memory.retriever.prepared("fractal"))
    top = int(np.argmax(per_level.sum(axis=0)))             # the case fractal ranks first
    case, c_rep = memory.cases[top], memory.representations("fractal")[top]
    _, ratios = fractal._overlaps(t_rep, c_rep)
    assert np.allclose(ratios, per_level[:, top])           # each level's part, as the score has it
    fig = fractal.explain(t_rep, c_rep, target, case)[0]
    assert fig.counts["target_shared"] > 0 and fig.counts["case_shared"] > 0
    assert 0 < fig.counts["shared_features"] <= fig.counts["target_features"]
    for lv in range(len(fractal.sizes())):                  # every level: the shares add up to f(X & Y)
        inter, _, _, found = fractal.level_overlap(t_rep, c_rep, lv)
        assert found["target"].sum() == pytest.approx(inter) and found["case"].sum() == pytest.approx(inter)
    assert f"at all {len(fractal.sizes())} levels" in fig.caption
    assert fig.image.shape[0] > 2 * 180                     # both sides, then the levels' bars


def test_transformation_and_flow_figures_show_s_f(setup):
    memory, target, retrieval = setup
    case = retrieval.best.case
    for name in ("sift-transformation", "change-flow"):
        strategy = memory.strategies[name]
        fig = strategy.explain(retrieval.target_representations[name], memory.encode(case, name), target, case)[0]
        assert "S_f" in fig.caption
        assert fig.image.shape[1] == 2 * 300 + 10 and fig.image.shape[0] > 2 * 180   # S_i | S_f, target and case


def test_every_figure_and_the_page_say_why_against_the_runner_up(setup, tmp_path):
    from cbr.visualisation.explain import explain_retrieval

    memory, target, retrieval = setup
    ex = explain_retrieval(memory, target, retrieval, tmp_path / "why")
    case, runner = retrieval.candidates[0].case, retrieval.candidates[1].case
    assert set(ex.strategy_figures) == set(memory.strategies)        # a figure for every strategy
    assert case.id in ex.why and runner.id in ex.why and "runner-up" in ex.why
    for name, figures in ex.strategy_figures.items():
        sentence = ex.why_by_strategy[name]
        assert sentence.startswith(f"{name} ranked {case.id} ") and " of " in sentence
        own_first = memory.cases[int(np.argmax(memory.similarity(name, retrieval.target_representations[name])))]
        assert (own_first.id if own_first.id != case.id else "runner-up") in sentence
        assert all(f.caption.startswith(sentence) for f in figures)
    assert ex.contributions.caption.startswith(ex.why)
    page = html.unescape((tmp_path / "why" / "index.html").read_text())
    assert ex.why in page and all(s in page for s in ex.why_by_strategy.values())


def test_a_case_not_first_is_compared_with_the_first(setup, tmp_path):
    from cbr.visualisation.explain import explain_retrieval

    memory, target, retrieval = setup
    last = memory.retrieve(target, k=len(memory)).candidates[-1].case
    ex = explain_retrieval(memory, target, retrieval, tmp_path / "last", case_id=last.id)
    assert f"ranked {len(memory)}th of {len(memory)} overall" in ex.why and retrieval.best.case.id in ex.why
    assert "the first" in ex.why
