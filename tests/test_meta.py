"""Meta-selector: signals on images built to have the property, rules, learned model, no leakage."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from cbr import CaseMemory, Config, Demonstration
from cbr.case import VCBRError
from cbr.meta.learn import OutcomeTable, best_two, fit_selector
from cbr.meta.selectors import LearnedSelector, RulesSelector, validate_selector_spec
from cbr.meta.signals import SIGNALS, SignalExtractor
from tests.conftest import TOY_CONFIG, scene

STRATS = ["fractal", "sift-matching", "sift-transformation"]


def table_scene(seed: int, busy: bool) -> np.ndarray:
    rng = np.random.default_rng(seed)
    img = np.full((180, 300, 3), 150, np.uint8)
    img = cv2.add(img, rng.integers(0, 6, img.shape, dtype=np.uint8))
    if busy:
        for _ in range(80):
            c = (int(rng.integers(0, 300)), int(rng.integers(0, 180)))
            cv2.circle(img, c, int(rng.integers(3, 9)), tuple(int(v) for v in rng.integers(0, 255, 3)), -1)
    return img


def with_box(img: np.ndarray, x: int, y: int) -> np.ndarray:
    out = img.copy()
    cv2.rectangle(out, (x, y), (x + 40, y + 30), (40, 60, 200), -1)
    cv2.putText(out, "AB", (x + 5, y + 22), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (255, 255, 255), 2)
    return out


def with_arm(img: np.ndarray) -> np.ndarray:
    out = img.copy()
    cv2.rectangle(out, (120, 100), (150, 180), (60, 90, 140), -1)      # arm from the bottom edge
    cv2.ellipse(out, (135, 100), (22, 16), 0, 0, 360, (60, 90, 140), -1)
    return out


def test_feature_count_signals():
    s = SignalExtractor()
    busy = s.compute(Demonstration(table_scene(1, True), table_scene(1, True)))
    flat = s.compute(Demonstration(table_scene(2, False), table_scene(2, False)))
    assert busy["features_initial"] > flat["features_initial"] + 2
    assert busy["ratio_share"] > 0.8 and busy["collapse"] < 0.2


def test_clean_versus_cluttered_final_state():
    s = SignalExtractor()
    base = table_scene(3, False)
    start = with_box(base, 40, 40)
    clean = s.compute(Demonstration(start, with_box(base, 200, 80)))
    cluttered = s.compute(Demonstration(start, with_arm(with_box(base, 200, 80))))
    still = s.compute(Demonstration(start, start))
    assert still["change_area"] == 0.0
    assert clean["border_change"] == 0.0 and clean["change_area"] > 0.02
    assert cluttered["border_change"] > 0.3
    assert cluttered["change_blobs"] > clean["change_blobs"] or cluttered["outside_change"] > clean["outside_change"]


def test_collapse_signal_on_a_final_state_with_one_feature():
    s = SignalExtractor()
    final = np.full((180, 300, 3), 150, np.uint8)
    cv2.circle(final, (150, 90), 10, (255, 255, 255), -1)
    sig = s.compute(Demonstration(table_scene(4, True), final))
    assert sig["collapse"] > 0.8


RULES = {"kind": "rules", "output": "weights",
         "rules": [{"name": "clutter", "when": {"border_change": [0.3, None]}, "use": "fractal"},
                   {"name": "rich", "when": {"features_initial": [4.0, None], "ratio_share": [0.5, 1.0]},
                    "weights": {"sift-matching": 1.0, "sift-transformation": 0.5}}],
         "default": {"weights": {"fractal": 1.0, "sift-matching": 1.0, "sift-transformation": 1.0}}}


def _signals(**kw):
    base = {s: 0.0 for s in SIGNALS}
    base.update(kw)
    return base


def test_rules_selector_follows_its_thresholds():
    validate_selector_spec(RULES, STRATS, "test")
    sel = RulesSelector.from_spec(RULES, STRATS)
    assert sel.choose(_signals(border_change=0.31)).name == "clutter"
    assert sel.choose(_signals(border_change=0.29, features_initial=4.5, ratio_share=0.6)).name == "rich"
    assert sel.choose(_signals(features_initial=4.5, ratio_share=0.4)).name == "default"
    assert sel.weights_from_signals(_signals(border_change=0.5)) == {"fractal": 1.0, "sift-matching": 0.0,
                                                                      "sift-transformation": 0.0}
    pick = RulesSelector.from_spec({**RULES, "output": "pick"}, STRATS)
    assert pick.weights_from_signals(_signals(features_initial=5, ratio_share=0.9)) == \
        {"fractal": 0.0, "sift-matching": 1.0, "sift-transformation": 0.0}


@pytest.mark.parametrize("spec, message", [
    ({"kind": "vote"}, "kind must be rules or learned"),
    ({**RULES, "rules": [{"when": {"clutterness": [0, 1]}, "use": "fractal"}]}, "unknown signal 'clutterness'"),
    ({**RULES, "rules": [{"when": {"collapse": [0.5]}, "use": "fractal"}]}, r"must be \[low, high\]"),
    ({**RULES, "rules": [{"when": {"collapse": [0.5, None]}, "use": "sift"}]}, "strategy 'sift' is not configured"),
    ({"kind": "learned"}, "model must be the path"),
])
def test_selector_spec_errors(spec, message):
    with pytest.raises(VCBRError, match=message):
        validate_selector_spec(spec, STRATS, "test")


def test_best_two_and_nested_outcomes_never_see_the_target():
    rng = np.random.default_rng(0)
    n = 12
    labels = np.array(["a", "b"] * (n // 2), dtype=object)
    mask = ~np.eye(n, dtype=bool)
    m = rng.random((n, n))
    m[:, 0] = 5.0                                   # case 0 is everybody's best candidate
    b1, b2 = best_two(m, mask)
    assert b1[1] == 0 and b1[0] != 0 and np.all(b2 != b1)
    rows = np.arange(n)
    table = OutcomeTable({"s": m}, labels, mask, rows)
    used, y = table.correct(exclude=0)
    assert 0 not in used and len(used) == n - 1
    expect = [labels[b2[u]] == labels[u] if b1[u] == 0 else labels[b1[u]] == labels[u] for u in used]
    assert y[:, 0].tolist() == expect
    # changing the target's own row and column (its outcome, its role as a candidate) changes nothing
    m2 = m.copy()
    m2[0, :] = rng.random(n)
    m2[:, 0] = -5.0
    used2, y2 = OutcomeTable({"s": m2}, labels, mask, rows).correct(exclude=0)
    assert np.array_equal(used, used2) and np.array_equal(y, y2)
    # but without nesting it would have: the leak this guards against
    assert not np.array_equal(table.correct()[1][1:], OutcomeTable({"s": m2}, labels, mask, rows).correct()[1][1:])


def _model():
    from cbr.meta.selectors import learned_features

    rng = np.random.default_rng(1)
    x = rng.random((40, len(learned_features(STRATS))))
    y = np.stack([x[:, 0] > 0.5, x[:, 1] > 0.3, np.ones(40, bool)], axis=1)
    return fit_selector(x, y, STRATS), x


def test_learned_selector_learns_and_round_trips(tmp_path):
    model, x = _model()
    p = model.probabilities(x)
    assert p[x[:, 0] > 0.5, 0].mean() > p[x[:, 0] <= 0.5, 0].mean() + 0.2
    assert np.all(p[:, 2] > 0.99)                      # always right: a constant model
    path = tmp_path / "m.json"
    model.save(path)
    back = LearnedSelector.load(path)
    assert np.allclose(back.probabilities(x), p) and back.strategies == STRATS
    assert "coefficients" in back.describe()


def test_corrupted_model_files_are_rejected(tmp_path):
    model, _ = _model()
    path = tmp_path / "m.json"
    model.save(path)
    doc = json.loads(path.read_text())
    doc["payload"]["models"]["fractal"]["intercept"] += 1.0
    path.write_text(json.dumps(doc))
    with pytest.raises(VCBRError, match="corrupted \\(checksum mismatch\\)"):
        LearnedSelector.load(path)
    path.write_text(model.to_json()[:200])
    with pytest.raises(VCBRError, match="corrupt JSON"):
        LearnedSelector.load(path)
    path.write_bytes(b"\x80\x04\x95 pickle")
    with pytest.raises(VCBRError, match="not a selector model file"):
        LearnedSelector.load(path)
    with pytest.raises(VCBRError, match="selector model not found"):
        LearnedSelector.load(tmp_path / "none.json")


def test_revise_feedback_becomes_training_data(toy_library):
    from cbr.meta.evaluation import fit_from_library

    # the selector decides what a feedback record keeps for training: its signals
    memory = CaseMemory.open(toy_library, config=Config.from_dict(
        {**TOY_CONFIG, "selector": {"kind": "rules", "default": {"weights": {"test-histogram": 1.0}}}}))
    for seed, (b0, b1) in ((7, (140, 60)), (8, (60, 160))):
        target = Demonstration(scene(seed, b0), scene(seed + 1, b1, shift=20))
        memory.revise(target, memory.retrieve(target), label="dark" if b0 > b1 else "bright")
    records = memory.feedback()
    assert all(set(r["signals"]) == set(SIGNALS) | {f"test-histogram:{k}" for k in ("purity", "margin", "gap")}
               for r in records)
    assert fit_from_library(memory, ["test-histogram"], feedback=True).meta["feedback_records"] == 2
    assert fit_from_library(memory, ["test-histogram"]).meta["feedback_records"] == 0


def test_selector_weights_reach_retrieval(toy_library, tmp_path):
    spec = {"kind": "rules", "rules": [{"when": {"change_area": [0.0, None]}, "use": "test-histogram"}]}
    config = Config.from_dict({"strategies": {"test-histogram": {}}, "combine": {"method": "selector"},
                               "selector": spec})
    memory = CaseMemory.open(toy_library, config=config)
    r = memory.retrieve(Demonstration(scene(1, 140), scene(2, 60, shift=20)))
    assert r.weights == {"test-histogram": 1.0} and set(SIGNALS) <= set(r.signals)
    assert 0.0 <= r.signals["test-histogram:purity"] <= 1.0


def test_ranking_signals_and_their_nested_recomputation():
    from cbr.meta.ranking import RankingTable, ranking_signals

    labels = np.array(["a", "a", "b", "b", "a", "b", "a", "b"], dtype=object)
    scores = np.array([0.0, 9.0, 8.0, 1.0, 7.0, 2.0, 6.0, 3.0])
    sig = ranking_signals({"s": scores}, labels)
    # top 5 by score: cases 1 (a), 2 (b), 4 (a), 6 (a), 7 (b): 3 of 5 share the top-1's label
    assert sig["s:purity"] == pytest.approx(0.6)
    assert sig["s:margin"] == pytest.approx(1.0 / scores.std(), rel=1e-6)
    # the table over several rows gives the same, and excluding a candidate equals dropping it
    m = np.vstack([scores, scores[::-1]])
    mask = np.ones_like(m, bool)
    table = RankingTable(m, mask, labels)
    assert np.allclose(table.features()[0], [sig["s:purity"], sig["s:margin"], sig["s:gap"]])
    keep = np.arange(8) != 1
    dropped = ranking_signals({"s": scores[keep]}, labels[keep])
    assert np.allclose(table.features(exclude=1)[0], [dropped["s:purity"], dropped["s:margin"], dropped["s:gap"]])


def test_signals_reuse_the_cached_sift_features_with_identical_results(tmp_path):
    from cbr.datasets.tabletop import generate_library
    from cbr.meta.signals import _extractor_for, signal_matrix

    lib = generate_library(tmp_path / "lib", participants=1, orientations=1, skills=["pouring"],
                           show_progress=False)
    memory = CaseMemory.open(lib, config=Config.from_dict({"strategies": {"sift-matching": {}}}))
    assert _extractor_for(memory, None).feature_source is not None
    reused = signal_matrix(memory)
    plain = np.array([[SignalExtractor().compute(c)[s] for s in SIGNALS] for c in memory.cases])
    np.testing.assert_allclose(reused, plain)
    other = CaseMemory.open(lib, config=Config.from_dict({"strategies": {"sift-matching": {"nfeatures": 50}}}))
    assert _extractor_for(other, None).feature_source is None


def test_nested_selector_with_too_few_training_targets_weights_equally(toy_library, caplog):
    from cbr.evaluation import Protocol, evaluate, score_matrices
    from cbr.meta.evaluation import selector_weights_fn

    config = Config.from_dict({"strategies": {"test-histogram": {}}})
    memory = CaseMemory.open(toy_library, config=config)
    names = list(memory.strategies)
    matrices = score_matrices(memory, names)
    few = Protocol("few", targets_where={"id": ["dark/000", "bright/000", "dark/001"]})
    fn = selector_weights_fn(memory, matrices, names, {"kind": "learned", "model": "unused.json"})
    assert fn(few, 0, np.arange(1, 6)) is None            # 2 other targets to learn from: none
    assert "training outcomes" in caplog.text and "equally" in caplog.text
    result = evaluate(memory, [few], names, matrices=matrices, weights_fn=fn)[0]
    assert result.results[0].summary()["targets"] == 3
