"""A learned selector model says what it was fitted on, and a memory of another library does
not trust it: it warns once, says how to fit one, and falls back to the shipped rules
(issue 27: a small library's pouring target was answered block-sorting by a model fitted on
robot-sim)."""

from __future__ import annotations

import logging

import numpy as np

from cbr import Case, CaseMemory, Config
from cbr.library import load_library
from cbr.meta.model import LearnedSelector, fitted_on, same_library
from cbr.meta.rules import RulesSelector
from tests.conftest import REPO


def test_the_fingerprint_knows_its_library_through_retains_and_removals():
    ids = [f"skill/p{i}/a-{j}" for i in range(30) for j in range(10)]
    record = fitted_on("lib", ids)
    assert record["cases"] == 300 and len(record["id_hashes"]) == 300
    assert same_library(record, ids) and same_library(record, ids[100:] + ["new/1", "new/2"])
    assert not same_library(record, ids[:100]) and not same_library(record, [f"x/{i}" for i in range(300)])
    assert same_library({"library": "old"}, ["anything"])              # a model that recorded nothing


def test_the_shipped_models_record_the_library_they_were_fitted_on():
    for model, lib in (("robot-sim-dev-selector.json", "robot-sim"), ("tabletop-selector.json", "tabletop")):
        m = LearnedSelector.load(REPO / "cbr" / "configs" / "models" / model)
        ids = [c.id for c in load_library(REPO / "cases" / lib)[1]]
        assert m.meta["fitted_on"]["library"] == lib and same_library(m.meta["fitted_on"], ids)


def _scene(x: int, shade: int) -> np.ndarray:
    img = np.full((120, 160, 3), 200, np.uint8)
    img[30:70, x:x + 40] = (shade, 90, 160)
    return img


def test_a_memory_of_another_library_warns_once_and_uses_the_rules(caplog):
    config = Config.default()
    robot_sim = [c.id for c in load_library(REPO / "cases" / "robot-sim")[1]]
    selector = config.build_selector()
    selector.attach("robot-sim", robot_sim)                  # the library it was fitted on: kept
    assert isinstance(selector.inner, LearnedSelector)
    cases = [Case(_scene(10 + 5 * i, 20 * i), _scene(60, 20 * i), id=f"mine/{i}", label=f"l{i % 2}")
             for i in range(6)]
    memory = CaseMemory.from_cases(cases, config)
    with caplog.at_level(logging.WARNING, logger="cbr.meta.selectors"):
        assert memory.selector is memory.selector           # built once, attached once
        memory.retrieve(cases[0], k=1)
    said = [r.getMessage() for r in caplog.records if "selector model was fitted on" in r.getMessage()]
    assert len(said) == 1 and "robot-sim" in said[0] and "vcbr meta fit" in said[0]
    inner = memory.selector.inner
    assert isinstance(inner, RulesSelector) and inner.strategies == list(config.strategies)
    assert [r.name for r in inner.rules][:1] == ["hand-or-clutter-in-view"]     # configs/rules.yaml's
