"""cbr.estimator.CBRClassifier: the case memory as a scikit-learn classifier.

Cross-validated by participant (``cross_val_score`` + ``GroupKFold``) on a small generated
library; its answers checked against ``CaseMemory.retrieve``, its probabilities against the
rule of the module docstring; ``get_params``/``set_params``/``clone``; nothing written to disk.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from sklearn.base import clone
from sklearn.exceptions import NotFittedError
from sklearn.model_selection import GroupKFold, cross_val_score

from cbr.case import Demonstration
from cbr.datasets.tabletop import generate_library
from cbr.errors import InputError
from cbr.estimator import CBRClassifier
from cbr.library import load_library
from tests.conftest import TOY_CONFIG, scene, toy_target

# two cheap strategies, z-scored and summed: about 3 s to encode the 24 demonstrations
CHEAP = {"strategies": {"change-flow": {}, "sift-matching": {}},
         "combine": {"method": "weighted", "normalise": "zscore"}}


@pytest.fixture(scope="module")
def small_library(tmp_path_factory):
    """`vcbr generate tabletop DIR --participants 2 --orientations 1`: 24 demonstrations."""
    root = generate_library(tmp_path_factory.mktemp("estimator") / "lib", participants=2,
                            orientations=1, show_progress=False)
    _, cases = load_library(root)
    X = [(str(c.initial.path), str(c.final.path)) for c in cases]
    return root, X, [c.label for c in cases], [c.group for c in cases]


def test_cross_val_score_by_participant(small_library):
    root, X, y, groups = small_library
    before = sorted(p.name for p in root.iterdir())
    scores = cross_val_score(CBRClassifier(config=CHEAP), X, y, groups=groups, cv=GroupKFold(2),
                             error_score="raise")
    assert scores.shape == (2,)
    assert all(s > 0.5 for s in scores), scores          # chance is 0.25 (four skills)
    assert sorted(p.name for p in root.iterdir()) == before   # no cache, index or log written


def _toy(n: int = 3):
    """n 'dark' and n 'bright' demonstrations as arrays, with two groups."""
    X, y, g = [], [], []
    for label, (b0, b1) in {"dark": (140, 60), "bright": (60, 160)}.items():
        for i in range(n):
            X.append(Demonstration(scene(i, b0), scene(100 + i, b1, shift=20)))
            y.append(label)
            g.append(f"p{i % 2}")
    return X, y, g


def test_predict_is_the_retrievals_answer_and_probabilities_sum_to_one():
    X, y, g = _toy()
    clf = CBRClassifier(config=TOY_CONFIG).fit(X, y, groups=g)
    assert list(clf.classes_) == ["bright", "dark"]
    assert clf.memory_.root is None and len(clf.memory_) == 6
    assert {c.group for c in clf.memory_.cases} == {"p0", "p1"}
    targets = [toy_target("dark"), toy_target("bright", seed=5), toy_target("dark", seed=9)]
    pred = clf.predict(targets)
    assert list(pred) == [clf.memory_.retrieve(t).best.case.label for t in targets]
    assert list(pred) == ["dark", "bright", "dark"]
    proba = clf.predict_proba(targets)
    assert proba.shape == (3, 2) and np.allclose(proba.sum(axis=1), 1.0)
    assert (proba > 0).all() and (proba < 1).all()           # the Laplace floor: never certain
    assert list(clf.classes_[proba.argmax(axis=1)]) == list(pred)
    assert clf.temperature_ > 0 and clf.smoothing_ == pytest.approx(1 / (6 + 2))
    assert clf.score(targets, ["dark", "bright", "bright"]) == pytest.approx(2 / 3)


def test_a_fixed_temperature_is_a_softmax_of_the_mean_of_each_class_k_best_scores():
    X, y, _ = _toy(n=3)
    target = toy_target("dark")
    clf = CBRClassifier(config=TOY_CONFIG, k=2, temperature=0.5).fit(X, y)
    r = clf.memory_.retrieve(target, k=6)
    best = {lab: sorted((c.score for c in r.candidates if c.case.label == lab), reverse=True)[:2]
            for lab in ("bright", "dark")}
    s = np.array([np.mean(best["bright"]), np.mean(best["dark"])]) / 0.5
    expected = np.exp(s - s.max()) / np.exp(s - s.max()).sum()
    assert clf.smoothing_ == 0.0
    assert np.allclose(clf.predict_proba([target])[0], expected)
    # a hotter softmax is less sure of the same answer
    hot = clf.set_params(temperature=50.0).fit(X, y).predict_proba([target])[0]
    assert hot.max() < expected.max() and hot.argmax() == expected.argmax()


def test_params_clone_and_inputs(tmp_path):
    clf = CBRClassifier(config=TOY_CONFIG, k=3)
    assert clf.get_params() == {"config": TOY_CONFIG, "k": 3, "strategy": None, "temperature": "auto"}
    copy = clone(clf.set_params(k=2))
    assert copy.get_params()["k"] == 2 and not hasattr(copy, "memory_")
    with pytest.raises(NotFittedError):
        copy.predict([toy_target("dark")])
    X, y, _ = _toy(n=2)
    paths = []                         # (initial, final) pairs of image paths, labels as ints
    for i, d in enumerate(X):
        for key, src in (("i", d.initial), ("f", d.final)):
            cv2.imwrite(str(tmp_path / f"{i}{key}.png"), src.image)
        paths.append((str(tmp_path / f"{i}i.png"), str(tmp_path / f"{i}f.png")))
    ints = [0 if label == "dark" else 1 for label in y]
    fitted = CBRClassifier(config=TOY_CONFIG, strategy="test-histogram").fit(paths, ints)
    assert list(fitted.classes_) == [0, 1]
    assert fitted.predict([toy_target("bright")])[0] == 1
    assert sorted(p.suffix for p in tmp_path.iterdir()) == [".png"] * 8   # nothing else written
    for bad, why in [(dict(k=0), "k must be"), (dict(temperature=-1.0), "temperature"),
                     (dict(temperature=math.nan), "temperature"),
                     (dict(strategy="nope"), "not configured")]:
        with pytest.raises(InputError, match=why):
            CBRClassifier(config=TOY_CONFIG, **bad).fit(X, y)
    with pytest.raises(InputError, match="sample must be"):
        CBRClassifier(config=TOY_CONFIG).fit(["a.png", "b.png"], ["x", "y"])
    with pytest.raises(InputError, match="labels"):
        CBRClassifier(config=TOY_CONFIG).fit(X, y[:-1])


def test_the_temperature_is_fitted_on_at_most_max_calibration_cases(monkeypatch):
    import cbr.estimator

    X, y, _ = _toy(n=3)
    monkeypatch.setattr(cbr.estimator, "MAX_CALIBRATION", 2)
    clf = CBRClassifier(config=TOY_CONFIG).fit(X, y)
    assert clf.smoothing_ == pytest.approx(1 / (2 + 2))     # cases 0 and 3 of 6 retrieved
    assert clf.predict([toy_target("dark")])[0] == "dark"
