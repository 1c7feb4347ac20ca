"""Staged retrieval (cbr/pipeline.py, cbr/staged.py): the graph's checks, its order, shortlist
semantics, the equality with unstaged retrieval when the shortlist keeps everything, the config
round trip, and the staged evaluation's honesty (each target's own shortlist, LOO kept)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cbr import CaseMemory, Config
from cbr.config import shipped
from cbr.errors import ConfigError
from cbr.evaluation import Protocol
from cbr.evaluation.runner import ENSEMBLE, evaluate_memory
from cbr.fusion import fuse
from cbr.pipeline import Pipeline
from cbr.staged import FixedScorer, run
from tests.conftest import write_library

THREE = {"fractal": {"register": "dominant"}, "sift-matching": {}, "sift-transformation": {}}
NAMES = list(THREE)


def staged_doc(k: int, method: str = "rrf", normalise: str = "rank", weights=None) -> dict:
    combine = {"name": "answer", "kind": "combine", "inputs": ["mac", "fac"], "method": method,
               "normalise": normalise}
    if weights:
        combine["weights"] = weights
    return {"strategies": THREE, "pipeline": [
        {"name": "mac", "kind": "shortlist", "strategy": "fractal", "k": k},
        {"name": "fac", "kind": "rerank", "input": "mac",
         "strategies": ["sift-matching", "sift-transformation"]},
        combine]}


# -- the graph's checks: each error names the stage ---------------------------------------------
@pytest.mark.parametrize("stages, message", [
    ([{"name": "a", "kind": "rerank", "input": "b", "strategies": ["sift-matching"]},
      {"name": "b", "kind": "rerank", "input": "a", "strategies": ["fractal"]}],
     r"pipeline stage '(a|b)': its inputs form a cycle \((a -> b -> a|b -> a -> b)\)"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal"},
      {"name": "fac", "kind": "rerank", "input": "shortlist", "strategies": ["sift-matching"]}],
     r"pipeline stage 'fac': input 'shortlist' is not a stage; stages: mac, fac"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal"},
      {"name": "one", "kind": "rerank", "input": "mac", "strategies": ["sift-matching"]},
      {"name": "two", "kind": "rerank", "input": "mac", "strategies": ["sift-transformation"]}],
     r"pipeline: stages 'one', 'two' are all outputs"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal"},
      {"name": "fac", "kind": "rerank", "input": "mac", "strategies": ["colour-histogram"]}],
     r"pipeline stage 'fac': strategy 'colour-histogram' is not configured; configured: fractal"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "sift"}],
     r"pipeline stage 'mac': strategy 'sift' is not configured"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal", "k": 0}],
     r"pipeline stage 'mac': parameter 'k' = 0 is outside the allowed range \[1, 1000000\]"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal", "k": 2.5}],
     r"pipeline stage 'mac': parameter 'k' must be an integer"),
    ([{"name": "mac", "kind": "funnel", "strategy": "fractal"}],
     r"pipeline stage 'mac': kind 'funnel' is unknown; valid: shortlist, rerank, combine"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal", "top": 3}],
     r"pipeline stage 'mac': unknown parameter\(s\) \['top'\]"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal"},
      {"name": "mac", "kind": "rerank", "input": "mac", "strategies": ["sift-matching"]}],
     r"pipeline stage 'mac': two stages have this name"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal"},
      {"name": "all", "kind": "rerank", "input": "library", "strategies": ["sift-matching"]},
      {"name": "out", "kind": "combine", "inputs": ["mac", "all"]}],
     r"pipeline stage 'out': its inputs hold different candidates"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal"},
      {"name": "out", "kind": "combine", "inputs": ["mac"], "weights": {"sift-matching": 1}}],
     r"pipeline stage 'out': weights: 'sift-matching' is not scored by its inputs"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal"},
      {"name": "out", "kind": "combine", "inputs": ["mac"], "method": "selector"}],
     r"pipeline stage 'out': parameter 'method' must be one of rrf, weighted, single"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal"},
      {"name": "fac", "kind": "rerank", "input": "mac",
       "strategies": ["sift-matching", "sift-transformation"]}],
     r"pipeline stage 'fac': the output reranks by 2 strategies.*end with a combine stage"),
    ([{"name": "library", "kind": "shortlist", "strategy": "fractal"}],
     r"pipeline stage 'library': 'library' is the source of every candidate"),
    ([], r"pipeline must be a list of stages"),
])
def test_a_bad_graph_is_one_error_naming_the_stage(stages, message):
    with pytest.raises(ConfigError, match=message):
        Config.from_dict({"strategies": THREE, "pipeline": stages})


def test_a_pipeline_leaves_no_room_for_a_second_combination():
    doc = staged_doc(10)
    with pytest.raises(ConfigError, match="with a pipeline, scores are combined by its combine "
                                          "stage; remove 'combine'"):
        Config.from_dict(doc | {"combine": {"method": "rrf"}})


def test_stages_run_in_topological_order_whatever_their_declaration_order():
    stages = [{"name": "answer", "kind": "combine", "inputs": ["fac", "mac2"]},
              {"name": "fac", "kind": "rerank", "input": "mac2", "strategies": ["sift-matching"]},
              {"name": "mac2", "kind": "shortlist", "input": "mac", "strategy": "sift-transformation",
               "k": 5},
              {"name": "mac", "kind": "shortlist", "strategy": "fractal", "k": 50}]
    p = Pipeline.parse(stages, NAMES)
    assert p.order == ["mac", "mac2", "fac", "answer"]
    assert p.output == "answer"
    for u, v in p.graph.edges:           # every stage after the stages it reads
        if u != "library":
            assert p.order.index(u) < p.order.index(v)
    assert p.scope == {"mac": "mac", "mac2": "mac2", "fac": "mac2", "answer": "mac2"}
    assert p.held["answer"] == ("fractal", "sift-matching", "sift-transformation")


# -- shortlist semantics ------------------------------------------------------------------------
def two_stage(k: int) -> Pipeline:
    return Pipeline.parse([{"name": "mac", "kind": "shortlist", "strategy": "a", "k": k},
                           {"name": "fac", "kind": "rerank", "input": "mac", "strategies": ["b"]},
                           {"name": "out", "kind": "combine", "inputs": ["mac", "fac"],
                            "method": "weighted", "weights": {"a": 0.0, "b": 1.0}}], ["a", "b"])


@given(st.integers(1, 12), st.integers(0, 2**31 - 1))
@settings(max_examples=60, deadline=None)
def test_a_case_the_shortlist_drops_ranks_below_every_case_it_keeps(k, seed):
    rng = np.random.default_rng(seed)
    n = 12
    a, b = rng.normal(size=n), rng.normal(size=n)
    b[rng.integers(n)] = 100.0           # a case b loves that a may well drop
    cands = np.sort(rng.choice(n, size=rng.integers(1, n + 1), replace=False))
    r = run(two_stage(k), cands, FixedScorer({"a": a, "b": b}))
    assert sorted(r.order.tolist()) == cands.tolist()            # every candidate, once
    kept = cands[np.lexsort((cands, -a[cands]))][:k]
    assert set(r.order[:len(kept)].tolist()) == set(kept.tolist())
    assert r.reached == len(kept)
    rest = [p for p in r.order[len(kept):].tolist()]
    assert rest == sorted(rest, key=lambda p: (-a[p], p))      # dropped: in the shortlist's order
    assert r.cost == {"a": n, "b": len(kept)}                   # b scored the shortlist only
    assert set(r.scores["b"]) == set(kept.tolist())


def test_the_rerank_scores_only_the_shortlist():
    asked = []

    class Spy(FixedScorer):
        def subset(self, name, positions):
            asked.append((name, positions.tolist()))
            return super().subset(name, positions)

    a = np.array([5.0, 4.0, 3.0, 2.0, 1.0])
    b = np.array([0.0, 1.0, 2.0, 3.0, 9.0])
    r = run(two_stage(2), np.arange(5), Spy({"a": a, "b": b}))
    assert asked == [("b", [0, 1])]
    assert r.order.tolist() == [1, 0, 2, 3, 4]        # 4 is b's best, but fractal dropped it


# -- staged equals unstaged when the shortlist keeps every case ---------------------------------
@given(st.integers(2, 9), st.sampled_from(["rrf", "weighted"]),
       st.sampled_from(["rank", "minmax", "zscore"]), st.integers(0, 2**31 - 1),
       st.integers(0, 4))
@settings(max_examples=80, deadline=None)
def test_a_shortlist_as_long_as_the_library_changes_nothing(n, method, normalise, seed, slack):
    rng = np.random.default_rng(seed)
    rows = {s: np.round(rng.normal(size=n), 1) for s in "abc"}   # rounding: ties happen
    weights = {s: float(w) for s, w in zip("abc", rng.integers(0, 3, size=3))}
    if not any(weights.values()):
        weights["a"] = 1.0
    p = Pipeline.parse([{"name": "mac", "kind": "shortlist", "strategy": "a", "k": n + slack},
                        {"name": "fac", "kind": "rerank", "input": "mac", "strategies": ["b", "c"]},
                        {"name": "out", "kind": "combine", "inputs": ["mac", "fac"],
                         "method": method, "normalise": normalise, "weights": weights}],
                       ["a", "b", "c"])
    r = run(p, np.arange(n), FixedScorer(rows))
    from cbr.config import CombineSpec

    fused = fuse(rows, CombineSpec(method, None, weights, normalise, 10.0))
    assert r.order.tolist() == np.lexsort((np.arange(n), -fused)).tolist()
    assert np.allclose(r.score, fused[r.order])


def test_with_a_short_shortlist_the_answer_can_change():
    """The property above is not vacuous: a shortlist shorter than the library changes it."""
    a = np.array([3.0, 2.0, 1.0])
    b = np.array([0.0, 0.0, 5.0])
    assert run(two_stage(3), np.arange(3), FixedScorer({"a": a, "b": b})).order[0] == 2
    assert run(two_stage(2), np.arange(3), FixedScorer({"a": a, "b": b})).order[0] != 2


@pytest.fixture(scope="module")
def small_library(tmp_path_factory):
    return write_library(tmp_path_factory.mktemp("staged") / "lib", n_per_label=4)


@pytest.mark.parametrize("method, normalise", [("rrf", "rank"), ("weighted", "rank"),
                                               ("weighted", "minmax")])
def test_staged_retrieval_equals_unstaged_when_k_covers_the_library(small_library, method,
                                                                    normalise):
    from tests.conftest import toy_target as _target

    staged = CaseMemory.open(small_library, Config.from_dict(staged_doc(8, method, normalise)))
    plain = CaseMemory.open(small_library, Config.from_dict(
        {"strategies": THREE, "combine": {"method": method, "normalise": normalise}}))
    for label, seed in (("dark", 77), ("bright", 78), ("dark", 5)):
        target = _target(label, seed)
        a, b = staged.retrieve(target, k=8), plain.retrieve(target, k=8)
        assert [c.case.id for c in a.candidates] == [c.case.id for c in b.candidates]
        assert np.allclose([c.score for c in a.candidates], [c.score for c in b.candidates])
        for ca, cb in zip(a.candidates, b.candidates):
            assert ca.scores == pytest.approx(cb.scores)
        assert a.strategy_best == b.strategy_best
        # restricted to some candidates, too
        ids = [c.id for c in staged.cases][1:6]
        a, b = staged.retrieve(target, k=5, candidates=ids), plain.retrieve(target, k=5, candidates=ids)
        assert [c.case.id for c in a.candidates] == [c.case.id for c in b.candidates]


def test_subset_scores_are_the_full_scores_at_those_cases(small_library):
    memory = CaseMemory.open(small_library, Config.from_dict({"strategies": THREE}))
    target = memory.cases[0]
    for name in NAMES:
        rep = memory.encode(target, name)
        full = memory.similarity(name, rep)
        pos = np.array([6, 1, 3])
        sub, scored = memory.retriever.similarity_at(name, rep, pos)
        assert np.allclose(sub, full[pos]) and scored == 3
    idf = CaseMemory.open(small_library, Config.from_dict(
        {"strategies": {"fractal": {"salience": "idf"}}}))
    rep = idf.encode(target, "fractal")
    sub, scored = idf.retriever.similarity_at("fractal", rep, np.array([2, 5]))
    assert scored == len(idf.cases)        # not decomposable: scored against every case, said so
    assert np.allclose(sub, idf.similarity("fractal", rep)[[2, 5]])


def test_a_staged_retrieval_keeps_the_shortlist_and_reports_what_it_scored(small_library):
    from tests.conftest import toy_target as _target

    memory = CaseMemory.open(small_library, Config.from_dict(staged_doc(3)))
    r = memory.retrieve(_target("bright"), k=8)
    assert len(r.candidates) == 8
    top = r.candidates[:3]
    assert all(set(c.scores) == set(NAMES) for c in top)         # reranked: every strategy
    assert all(set(c.scores) == {"fractal"} for c in r.candidates[3:])   # dropped: fractal only
    assert [c.scores["fractal"] for c in r.candidates[3:]] == \
        sorted((c.scores["fractal"] for c in r.candidates[3:]), reverse=True)
    assert min(c.scores["fractal"] for c in top) >= max(c.scores["fractal"] for c in r.candidates[3:])
    assert set(r.weights) == set(NAMES)


# -- config round trip --------------------------------------------------------------------------
@pytest.mark.parametrize("doc", [staged_doc(100), staged_doc(7, "weighted", "minmax",
                                                              {"fractal": 0.5})])
def test_a_staged_config_round_trips(doc):
    config = Config.from_dict(doc)
    back = Config.from_dict(config.to_dict())
    assert back == config
    assert back.pipeline.order == config.pipeline.order
    assert back.to_dict() == config.to_dict()


def test_the_shipped_staged_config_loads_and_round_trips():
    config = Config.load(shipped("staged.yaml"))
    assert config.pipeline is not None
    assert Config.from_dict(config.to_dict()) == Config.from_dict(
        {k: v for k, v in config.to_dict().items()})
    assert config.pipeline.strategies == list(config.strategies)


# -- the staged evaluation ----------------------------------------------------------------------
def test_the_staged_evaluation_is_leave_one_out_with_each_targets_own_shortlist(small_library):
    memory = CaseMemory.open(small_library, Config.from_dict(staged_doc(3)), show_progress=False)
    loo = Protocol.load("loo")
    [result] = evaluate_memory(memory, [loo])
    by = {r.strategy: r for r in result.results}
    assert set(by) == {"fractal", ENSEMBLE}
    staged = by[ENSEMBLE]
    n = len(memory.cases)
    assert len(staged.outcomes) == n
    for case, outcome in zip(memory.cases, staged.outcomes):
        assert outcome.retrieved != case.id                      # never the target itself
        others = [c.id for c in memory.cases if c.id != case.id]
        r = memory.retrieve(case, k=1, candidates=others)          # the same as retrieve
        assert r.best.case.id == outcome.retrieved
    assert staged.cost["scored"] == {"fractal": n, "sift-matching": 3, "sift-transformation": 3}
    assert staged.cost["ms"] > 0


def test_a_masked_rerank_scores_against_every_case_and_says_so():
    p = Pipeline.parse([{"name": "mac", "kind": "shortlist", "strategy": "a", "k": 2},
                        {"name": "fac", "kind": "rerank", "input": "mac", "strategies": ["b"],
                         "subset": "mask"}], ["a", "b"])
    a, b = np.array([5.0, 4.0, 3.0, 2.0]), np.array([0.0, 1.0, 2.0, 3.0])
    r = run(p, np.arange(4), FixedScorer({"a": a, "b": b}))
    assert r.order.tolist() == [1, 0, 2, 3] and r.cost == {"a": 4, "b": 4}
    with pytest.raises(ConfigError, match="stage 'fac': parameter 'subset' must be one of prepare, mask"):
        Pipeline.parse([{"name": "mac", "kind": "shortlist", "strategy": "a"},
                        {"name": "fac", "kind": "rerank", "input": "mac", "strategies": ["b"],
                         "subset": "all"}], ["a", "b"])


@pytest.mark.parametrize("stages, message", [
    ([{"name": "mac", "kind": ["shortlist"]}], r"stage 'mac': kind \['shortlist'\] is unknown"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal"},
      {"name": "fac", "kind": "rerank", "input": "mac", "strategies": [["x"]]}],
     r"stage 'fac': strategy \['x'\] is not configured"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal"},
      {"name": "out", "kind": "combine", "inputs": ["mac"], "weights": [1, 2]}],
     r"stage 'out': weights must map strategy names to numbers"),
    ([{"name": "mac", "kind": "shortlist", "strategy": "fractal"},
      {"name": "out", "kind": "combine", "inputs": [{"a": 1}]}],
     r"stage 'out': needs inputs"),
    ([{"name": ["mac"], "kind": "shortlist"}], r"pipeline\[0\]: every stage needs a 'name'"),
    ([{"name": f"s{i}", "kind": "shortlist", "strategy": "fractal"} for i in range(65)],
     r"pipeline has 65 stages; 64 at most"),
])
def test_hostile_stage_values_are_refused_in_one_line(stages, message):
    with pytest.raises(ConfigError, match=message):
        Config.from_dict({"strategies": THREE, "pipeline": stages})
