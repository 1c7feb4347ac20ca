"""Protocols, metrics, JSON output, the report, and the generator's determinism."""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cbr import Config
from cbr.case import VCBRError
from cbr.evaluation import (Outcome, Protocol, StrategyResult, rank_outcome,
                            wilson)
from cbr.evaluation.metrics import protocol_rows
from cbr.library import load_library
from cbr.datasets.tabletop import generate_library

REPO = Path(__file__).resolve().parent.parent
BUNDLED = REPO / "cases" / "tabletop"


@pytest.fixture(scope="module")
def bundled_cases():
    return load_library(BUNDLED, check_images=False)[1]


@pytest.mark.parametrize("name, targets, sizes", [
    ("aggregate", 12, {48}), ("individual", 54, {5}), ("analogical", 161, {14, 15}), ("loo", 324, {323})])
def test_paper_protocols_give_the_papers_counts_on_the_bundled_library(bundled_cases, name, targets, sizes):
    p = Protocol.load(name)
    t = p.target_indices(bundled_cases)
    mask = p.candidate_mask(bundled_cases, t)
    assert len(t) == targets
    assert set(mask.sum(axis=1).tolist()) == sizes
    assert not mask[np.arange(len(t)), t].any()          # never the target itself


def test_same_and_differ_constraints_hold(bundled_cases):
    p = Protocol.load("analogical")
    t = p.target_indices(bundled_cases)
    mask = p.candidate_mask(bundled_cases, t)
    for row, ti in enumerate(t):
        target = bundled_cases[ti]
        for j in np.nonzero(mask[row])[0]:
            c = bundled_cases[j]
            assert c.group == target.group and c.objects != target.objects
            assert c.label in ("box-closing", "pouring") and c.metadata["complete"]
    same_label = Protocol("x", same=("label",), differ=("group",))
    t = same_label.target_indices(bundled_cases)
    m = same_label.candidate_mask(bundled_cases, t)
    labels = np.array([c.label for c in bundled_cases])
    groups = np.array([c.group for c in bundled_cases])
    rows, cols = np.nonzero(m)
    assert np.all(labels[t[rows]] == labels[cols]) and np.all(groups[t[rows]] != groups[cols])


def test_protocol_errors(tmp_path):
    with pytest.raises(VCBRError, match="protocol not found"):
        Protocol.load(tmp_path / "none.yaml")
    with pytest.raises(VCBRError, match=r"unknown key\(s\) \['target'\]"):
        Protocol.from_dict({"target": {}})
    with pytest.raises(VCBRError, match=r"library: unknown key\(s\) \['same_as'\]"):
        Protocol.from_dict({"library": {"same_as": ["group"]}})


def test_metrics_on_hand_made_retrievals():
    outcomes = [Outcome("a", "x", True, 1, "box", "box"), Outcome("b", "y", False, 2, "box", "pour"),
                Outcome("c", "z", False, 4, "pour", "box"), Outcome("d", "w", True, 1, "pour", "pour")]
    s = StrategyResult("s", outcomes).summary()
    assert s["accuracy"] == 0.5 and s["correct"] == 2 and s["targets"] == 4
    assert s["top3"] == 0.75
    assert s["mrr"] == pytest.approx((1 + 0.5 + 0.25 + 1) / 4)
    assert s["per_label"] == {"box": {"accuracy": 0.5, "correct": 1, "targets": 2},
                              "pour": {"accuracy": 0.5, "correct": 1, "targets": 2}}
    assert s["confusion"] == {"box": {"box": 1, "pour": 1}, "pour": {"box": 1, "pour": 1}}
    lo, hi = wilson(2, 4)
    assert lo == pytest.approx(0.15003, abs=1e-4) and hi == pytest.approx(0.84997, abs=1e-4)
    assert wilson(0, 0) is None                                # no targets: no interval, "n/a"
    empty = StrategyResult("s", []).summary()
    assert empty["accuracy"] is None and empty["wilson95"] is None and empty["top3"] is None


def test_rank_outcome_breaks_ties_by_library_order():
    labels = np.array(["a", "b", "a", "b"], dtype=object)
    ids = ["t", "c1", "c2", "c3"]
    o = rank_outcome(np.array([0.5, 0.5, 0.1]), np.array([1, 2, 3]), labels, 0, ids)
    assert (o.retrieved, o.correct, o.first_correct_rank) == ("c1", False, 2)


def _digest(root: Path) -> str:
    h = hashlib.sha1()
    for p in sorted(root.rglob("*")):
        if p.is_file():
            h.update(p.relative_to(root).as_posix().encode())
            h.update(p.read_bytes())
    return h.hexdigest()


def test_generator_is_deterministic_and_validates(tmp_path):
    kw = dict(participants=1, orientations=2, skills=["box-closing", "block-sorting"], show_progress=False)
    a = generate_library(tmp_path / "a", seed=5, **kw)
    b = generate_library(tmp_path / "b", seed=5, **kw)
    c = generate_library(tmp_path / "c", seed=6, **kw)
    assert _digest(a) == _digest(b) != _digest(c)
    name, cases = load_library(a)
    assert name == "tabletop" and len(cases) == 12
    assert {c.label for c in cases} == {"box-closing", "block-sorting"}
    assert all(c.initial.image.shape == (180, 300, 3) and c.trajectory.shape[1] == 4 for c in cases)
    with pytest.raises(VCBRError, match="already holds"):
        generate_library(a, **kw)
    with pytest.raises(VCBRError, match="unknown skill"):
        generate_library(tmp_path / "d", skills=["juggling"])


def test_evaluate_cli_json(tmp_path):
    """The JSON of a custom protocol (tests/test_report.py runs the CLI's --report)."""
    lib = generate_library(tmp_path / "lib", participants=2, orientations=2,
                           skills=["box-closing", "pouring"], show_progress=False)
    out = subprocess.run([sys.executable, "-m", "cbr.cli", "evaluate", str(lib), "--label-field", "label",
                          "--differ", "group", "--json", str(tmp_path / "r.json")],
                         capture_output=True, text=True, cwd=REPO)
    assert out.returncode == 0, out.stderr
    assert "custom" in out.stdout and "ensemble" in out.stdout
    top = json.loads((tmp_path / "r.json").read_text())
    assert set(top) == {"provenance", "config", "results", "protocols"} and top["config"] == "default"
    assert {r["protocol"] for r in top["results"]} == {"custom"}   # one row per protocol and column
    assert all("coverage" in r and "answered_accuracy" in r for r in top["results"])
    docs = protocol_rows(top)
    assert isinstance(docs, list) and len(docs) == 1           # one per protocol
    doc = docs[0]
    assert set(doc) >= {"library", "protocol", "results", "retrievals"}
    assert doc["protocol"]["library"]["differ"] == ["group"]
    strategies = {r["strategy"] for r in doc["results"]}
    assert strategies == {*Config.default().strategies, "ensemble", "oracle"}
    for r in doc["results"]:
        assert set(r) >= {"strategy", "accuracy", "correct", "targets", "top3", "mrr", "per_label", "confusion"}
        assert r["targets"] == 24 and 0 <= r["accuracy"] <= 1
        assert r["correct"] == sum(x["correct"] for x in doc["retrievals"] if x["strategy"] == r["strategy"])
    ids = {c.id: c for c in load_library(lib)[1]}
    for x in doc["retrievals"]:
        assert ids[x["target"]].group != ids[x["retrieved"]].group
        assert x["correct"] == (ids[x["target"]].label == ids[x["retrieved"]].label)


def test_generate_cli_writes_a_contact_sheet(tmp_path):
    import cv2

    out = subprocess.run([sys.executable, "-m", "cbr.cli", "generate", "tabletop", str(tmp_path / "lib"),
                          "--participants", "1", "--orientations", "1", "--skills", "pouring",
                          "--sheet", str(tmp_path / "sheet.png")], capture_output=True, text=True, cwd=REPO)
    assert out.returncode == 0, out.stderr
    sheet = cv2.imread(str(tmp_path / "sheet.png"))
    assert sheet.shape[1] == 120 + 300 + 4 + 300 and sheet.shape[0] > 3 * 180   # 3 object sets


def test_agreement_table_counts_targets_by_how_many_strategies_were_right():
    from cbr.evaluation import ProtocolResult, format_table

    def o(t, ok):
        return Outcome(t, "x", ok, 1 if ok else 2, "l", "l" if ok else "m")

    flags = {"a": [1, 1, 0, 0], "b": [1, 0, 1, 0], "ensemble": [1, 1, 0, 1], "oracle": [1, 1, 1, 0]}
    kinds = {"ensemble": "ensemble", "oracle": "oracle"}
    pr = ProtocolResult(Protocol("p"), "lib", [StrategyResult(n, [o(f"t{i}", bool(v)) for i, v in enumerate(f)],
                                                             kinds.get(n, "strategy")) for n, f in flags.items()])
    text = format_table([pr], markdown=True, tables=["agreement"])
    assert text.splitlines()[2:] == ["| protocol | single strategies right | targets | ensemble right |",
                                     "|---|---|---|---|", "| p | 2 of 2 | 1 | 1 |", "| p | 1 of 2 | 2 | 1 |",
                                     "| p | 0 of 2 | 1 | 1 |"]
    plain = format_table([pr], tables=["agreement"]).splitlines()
    assert plain[1].split() == ["protocol", "single", "strategies", "right", "targets", "ensemble", "right"]
    assert plain[3].split() == ["p", "1", "of", "2", "2", "1"]
    top1 = format_table([pr], markdown=True, tables=["top1"])
    assert "| p | 4 | 50.0% [15-85] | 50.0% [15-85] | 75.0% [30-95] | 75.0% [30-95] |" in top1
    with pytest.raises(VCBRError, match="unknown table 'top5'"):
        format_table([pr], tables=["top5"])


def test_compare_adds_another_configs_combination_as_a_column(tmp_path):
    from cbr import CaseMemory
    from cbr.evaluation import evaluate_memory
    from cbr.evaluation.runner import compare_combinations, score_matrices

    lib = generate_library(tmp_path / "lib", participants=1, orientations=1, skills=["box-closing", "pouring"],
                           show_progress=False)
    memory = CaseMemory.open(lib)
    memory.show_progress = False
    equal = CaseMemory.open(lib, config=REPO / "configs" / "equal.yaml")
    equal.show_progress = False
    protocols = [Protocol.load("loo")]
    matrices = score_matrices(memory, list(memory.strategies))
    results = evaluate_memory(memory, protocols, matrices=matrices)
    compare_combinations(memory, results, {"equal": equal}, matrices=matrices)
    columns = [(r.strategy, r.kind) for r in results[0].results]
    assert columns == [*((name, "strategy") for name in memory.strategies), ("ensemble", "ensemble"),
                       ("equal", "ensemble"), ("oracle", "oracle")]
    alone = evaluate_memory(equal, protocols)[0]
    mine = next(r for r in results[0].results if r.strategy == "equal").outcomes
    theirs = next(r for r in alone.results if r.strategy == "ensemble").outcomes
    assert [(o.target, o.retrieved, o.score) for o in mine] == [(o.target, o.retrieved, o.score) for o in theirs]
    assert all(o.weights == {name: 1.0 for name in memory.strategies} for o in mine)


def test_chance_is_the_mean_share_of_candidates_with_the_targets_label(tmp_path):
    import yaml

    from cbr import CaseMemory
    from cbr.evaluation import evaluate_memory, format_table

    lib = generate_library(tmp_path / "lib", participants=2, orientations=1, show_progress=False)
    cfg = tmp_path / "toy.yaml"
    cfg.write_text(yaml.safe_dump({"strategies": {"test-histogram": {}}}))
    memory = CaseMemory.open(lib, config=cfg)
    memory.show_progress = False
    protocol = Protocol.load("loo")
    result = evaluate_memory(memory, [protocol])[0]
    cases = memory.cases
    targets = protocol.target_indices(cases)
    mask = protocol.candidate_mask(cases, targets)
    shares = [np.mean([cases[j].label == cases[t].label for j in np.nonzero(row)[0]])
              for row, t in zip(mask, targets)]
    assert result.chance == pytest.approx(np.mean(shares))
    assert result.to_dict()["chance"] == result.chance
    text = format_table([result], markdown=True, tables=["chance"])
    assert f"| loo | {len(targets)} | {100 * np.mean(shares):.1f}% |" in text


def test_compare_with_a_one_strategy_config_adds_that_strategys_ranking(tmp_path):
    from cbr import CaseMemory
    from cbr.evaluation import evaluate_memory
    from cbr.evaluation.runner import compare_combinations

    lib = generate_library(tmp_path / "lib", participants=1, orientations=1, skills=["box-closing", "pouring"],
                           show_progress=False)
    one = {"strategies": {"sift-matching": {}}}
    memory = CaseMemory.open(lib, config=one)
    other = CaseMemory.open(lib, config={**one, "combine": {"method": "rrf"}})
    results = evaluate_memory(memory, [Protocol.load("loo")])
    compare_combinations(memory, results, {"rrf": other})
    columns = {r.strategy: r for r in results[0].results}
    assert list(columns) == ["sift-matching", "rrf"]          # it was an internal error (StopIteration)
    assert [o.retrieved for o in columns["rrf"].outcomes] == [o.retrieved for o in columns["sift-matching"].outcomes]
