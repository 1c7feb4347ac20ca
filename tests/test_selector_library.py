"""A learned selector model says what it was fitted on, and a memory of another library does
not trust it: it warns once, says how to fit one, and falls back to the shipped rules
(issue 27: a small library's pouring target was answered block-sorting by a model fitted on
robot-sim)."""

from __future__ import annotations

import hashlib
import logging

import numpy as np

from cbr import Case, CaseMemory, Config
from cbr.library import load_library
from cbr.meta.model import LearnedSelector, fitted_on, same_library
from cbr.meta.rules import RulesSelector
from tests.conftest import REPO


def test_the_fingerprint_is_of_the_images_and_survives_retains_and_removals():
    digests = [hashlib.sha1(str(i).encode()).hexdigest() for i in range(300)]
    record = fitted_on("lib", digests)
    assert record["cases"] == 300 and len(record["digests"]) == 300
    assert same_library(record, digests) and same_library(record, digests[100:] + ["f" * 40])
    assert not same_library(record, digests[:100]) and not same_library(record, [hashlib.sha1(str(i).encode()).hexdigest() for i in range(300, 600)])
    assert same_library({"library": "old"}, ["anything"])              # a model that recorded nothing


def test_the_shipped_models_record_the_library_they_were_fitted_on():
    for model, lib in (("robot-sim-dev-selector.json", "robot-sim"), ("tabletop-dev-selector.json", "tabletop")):
        m = LearnedSelector.load(REPO / "cbr" / "configs" / "models" / model)
        digests = [c.digest() for c in load_library(REPO / "cases" / lib)[1]]
        assert m.meta["fitted_on"]["library"] == lib and same_library(m.meta["fitted_on"], digests)


def _scene(x: int, shade: int) -> np.ndarray:
    img = np.full((120, 160, 3), 200, np.uint8)
    img[30:70, x:x + 40] = (shade, 90, 160)
    return img


def test_the_model_fitted_on_the_library_is_chosen_and_another_library_gets_the_rules(caplog):
    config = Config.default()
    for lib in ("robot-sim", "tabletop"):               # each bundled library: its own model
        selector = config.build_selector()
        selector.attach(lib, [c.digest() for c in load_library(REPO / "cases" / lib)[1]])
        assert isinstance(selector.inner, LearnedSelector) and selector.inner.meta["library"] == lib
    cases = [Case(_scene(10 + 5 * i, 20 * i), _scene(60, 20 * i), id=f"mine/{i}", label=f"l{i % 2}")
             for i in range(6)]
    memory = CaseMemory.from_cases(cases, config)
    with caplog.at_level(logging.WARNING, logger="cbr.meta.selectors"):
        assert memory.selector is memory.selector           # built once, attached once
        assert not [r for r in caplog.records if "selector" in r.getMessage()]   # said at first use
        memory.retrieve(cases[0], k=1)
        memory.retrieve(cases[1], k=1)
    said = [r.getMessage() for r in caplog.records if "no selector model was fitted on" in r.getMessage()]
    assert len(said) == 1 and "robot-sim (216 cases, 0 of them in this library)" in said[0]
    assert "vcbr meta fit memory -o model.json" in said[0]
    inner = memory.selector.inner
    assert isinstance(inner, RulesSelector) and inner.strategies == list(config.strategies)
    assert [r.name for r in inner.rules][:1] == ["hand-or-clutter-in-view"]     # configs/rules.yaml's


def test_a_library_with_the_same_ids_but_other_images_is_another_library():
    config = Config.default()
    ids = [c.id for c in load_library(REPO / "cases" / "robot-sim")[1]]
    selector = config.build_selector()
    selector.attach("copy", [hashlib.sha1(i.encode()).hexdigest() for i in ids])   # same names, other content
    assert isinstance(selector.inner, RulesSelector)
