"""Every shipped configuration is loaded and run: each strategy config in configs/*.yaml retrieves
on a small rendered library, each protocol in configs/protocols/*.yaml selects the targets and
libraries it describes from the bundled manifests and evaluates them, and the configs that say
they are the default's variants are."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from cbr import CaseMemory, Config, Demonstration
from cbr.config import read_yaml, shipped
from cbr.evaluation.protocol import Protocol
from cbr.evaluation.runner import evaluate_memory
from cbr.library import load_library
from cbr.registry import STRATEGIES, available
from tests.conftest import TOY_CONFIG

REPO = Path(__file__).resolve().parent.parent
CONFIG_DIR = shipped("default.yaml").parent
NOT_STRATEGY_CONFIGS = {"bench.yaml"}          # the bench targets (docs/performance.md)
CONFIGS = sorted(p.name for p in CONFIG_DIR.glob("*.yaml") if p.name not in NOT_STRATEGY_CONFIGS)
PROTOCOLS = sorted(p.stem for p in (CONFIG_DIR / "protocols").glob("*.yaml"))
VARIANTS = ("equal.yaml", "rules.yaml", "learned-pick.yaml")   # "the default config's strategies"


def test_the_shipped_files_are_the_ones_this_test_knows():
    """A new config or protocol is picked up by the parametrisation below; this only guards
    against the glob finding nothing (e.g. a package without its data)."""
    assert {"default.yaml", "equal.yaml", "paper.yaml", "rules.yaml", "learned-pick.yaml",
            "staged.yaml"} <= set(CONFIGS)
    assert {"loo", "aggregate", "individual", "analogical", "camera"} <= set(PROTOCOLS)


@pytest.fixture(scope="module")
def rendered(tmp_path_factory) -> Path:
    """Six rendered demonstrations: one participant, two skills, three object sets, one
    orientation (about 2 s to render); the cache it fills is shared by the configs below."""
    from cbr.datasets.tabletop import generate_library

    return generate_library(tmp_path_factory.mktemp("shipped") / "lib", participants=1, orientations=1,
                            skills=["box-closing", "pouring"], show_progress=False)


@pytest.mark.parametrize("name", CONFIGS)
def test_each_shipped_config_loads_and_retrieves(rendered, name):
    config = Config.load(shipped(name))
    memory = CaseMemory.open(rendered, config=config, show_progress=False)
    assert set(memory.strategies) == set(config.strategies) <= set(available(STRATEGIES))
    target_case, others = memory.cases[0], [c.id for c in memory.cases[1:]]
    target = Demonstration.from_paths(rendered / f"{target_case.id}-initial.jpg",
                                      rendered / f"{target_case.id}-final.jpg")
    r = memory.retrieve(target, k=3, candidates=others)
    # a case of the library left out of its candidates is no novelty: never abstained on
    assert not r.abstained, r.abstain_reason
    assert r.label in {"box-closing", "pouring"}
    assert len(r.candidates) == 3 and {c.case.id for c in r.candidates} <= set(others)
    assert [c.rank for c in r.candidates] == [1, 2, 3]
    for c in r.candidates:
        assert set(c.scores) == set(config.strategies), c.scores    # 5 candidates: none shortlisted out
        assert math.isfinite(c.score) and all(math.isfinite(v) for v in c.scores.values())
    if config.pipeline is None:
        assert [c.score for c in r.candidates] == sorted((c.score for c in r.candidates), reverse=True)
    if config.combine.method == "selector":
        assert set(r.weights) == set(config.strategies)
        assert all(math.isfinite(w) and w >= 0 for w in r.weights.values()) and sum(r.weights.values()) > 0
        if config.selector.get("output") == "pick":
            assert sorted(r.weights.values())[-2:] == [0.0, 1.0]
    if config.reuse:
        plan = memory.reuse(r, target)
        assert plan.trajectory.shape[1] >= 2 and np.isfinite(plan.trajectory).all()
    memory.store.close()


@pytest.mark.parametrize("name", [n for n in CONFIGS
                                  if (Config.load(shipped(n)).selector or {}).get("kind") == "learned"])
def test_a_learned_selector_s_model_knows_exactly_the_config_s_strategies(name):
    config = Config.load(shipped(name))
    named = config.selector["model"]
    for path in [named] if isinstance(named, str) else named:
        model = json.loads((CONFIG_DIR / path).read_text())
        assert model["payload"]["strategies"] == list(config.strategies), path


@pytest.mark.parametrize("name", VARIANTS)
def test_the_default_s_variants_have_its_strategies_and_parameters(name):
    """equal, rules and learned-pick say they are the default config with another combination:
    the same strategies with the same parameters (so `vcbr evaluate --compare` sets only the
    combination beside the default's), and for the two selectors the same normalisation."""
    default, variant = Config.default(), Config.load(shipped(name))
    assert variant.strategies == default.strategies
    assert variant.reuse == default.reuse
    if variant.combine.method == "selector":
        assert variant.combine.normalise == default.combine.normalise
        assert variant.abstain == default.abstain
        if variant.selector.get("kind") == "rules":   # every rule weighs every strategy
            rules = variant.selector["rules"] + [variant.selector["default"]]
            assert all(set(rule["weights"]) == set(default.strategies) for rule in rules)
    if name == "learned-pick.yaml":
        assert variant.selector == {**default.selector, "output": "pick"}


def test_the_bench_targets_name_registered_strategies_and_every_default_one():
    targets = read_yaml(shipped("bench.yaml"), "bench targets")
    assert set(targets) == {"encode", "query_ms", "rss_mb"}
    assert targets["encode"]["strategy"] in available(STRATEGIES)
    assert targets["encode"]["max_ratio"] > 0 and targets["rss_mb"] > 0
    assert set(targets["query_ms"]) == set(Config.default().strategies)
    assert all(v > 0 for v in targets["query_ms"].values())


# -- protocols --------------------------------------------------------------------------------
def _library_of(protocol: str) -> Path:
    for prefix, library in (("robot-sim", "robot-sim"), ("families", "robot-families")):
        if protocol.startswith(prefix):
            return REPO / "cases" / library
    return REPO / "cases" / "tabletop"


@pytest.fixture(scope="module")
def manifests() -> dict[Path, list]:
    """The bundled libraries' cases (manifests read, images not decoded)."""
    return {lib: load_library(lib)[1] for lib in {_library_of(p) for p in PROTOCOLS}}


# What each protocol's description says it selects on its library: targets, and the fewest and
# most candidates a target has.
DESCRIBED = {
    "aggregate": (12, 48, 48),
    "individual": (54, 5, 5),
    "analogical": (161, 14, 15),
    "loo": (324, 323, 323),
    "camera": (324, 323, 323),
    "dev-p1-p6": (216, 215, 215),
    "loo-p7-p9": (108, 323, 323),
    "robot-sim-analogical": (None, 1, 24),
    "families-analogical": (72, 55, 55),
    "families-analogical-arm": (72, 55, 55),
    "families-loo": (144, 60, 60),
}


@pytest.mark.parametrize("name", PROTOCOLS)
def test_each_shipped_protocol_loads_and_selects_what_it_describes(manifests, name):
    protocol = Protocol.load(name)                    # by its built-in name
    assert protocol == Protocol.load(CONFIG_DIR / "protocols" / f"{name}.yaml")
    assert protocol.name == name and protocol.description
    assert set(protocol.paper_results) <= set(available(STRATEGIES))
    cases = manifests[_library_of(name)]
    targets = protocol.target_indices(cases)
    sizes = protocol.candidate_mask(cases, targets).sum(axis=1)
    assert len(targets) > 0 and sizes.min() > 0, "targets without a library"
    if protocol.paper_targets is not None:
        assert len(targets) == protocol.paper_targets
    if name in DESCRIBED:
        n, low, high = DESCRIBED[name]
        assert (n is None or len(targets) == n) and low <= sizes.min() and sizes.max() == high


@pytest.fixture(scope="module")
def toy_memories(manifests) -> dict[Path, CaseMemory]:
    """The bundled libraries' cases in memory (nothing written to cases/), with the test
    plugin's histogram strategy, cheap to encode."""
    toy = Config.from_dict(TOY_CONFIG)
    return {lib: CaseMemory.from_cases(cases, config=toy) for lib, cases in manifests.items()}


@pytest.mark.parametrize("name", PROTOCOLS)
def test_each_shipped_protocol_evaluates(toy_memories, name):
    """`vcbr evaluate --protocol NAME` on the bundled library it is for, with a cheap strategy:
    every target is evaluated (none skipped for want of candidates)."""
    protocol = Protocol.load(name)
    memory = toy_memories[_library_of(name)]
    if protocol.camera is not None:    # the camera model on every target costs: one participant's
        doc = yaml.safe_load((CONFIG_DIR / "protocols" / f"{name}.yaml").read_text())
        protocol = Protocol.from_dict({**doc, "targets": {"where": {"group": "p1"}}}, name)
    (result,) = evaluate_memory(memory, [protocol])
    outcomes = result.results[0].outcomes
    assert not result.skipped
    assert len(outcomes) == len(protocol.target_indices(memory.cases))
