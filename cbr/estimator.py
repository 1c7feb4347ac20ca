"""A scikit-learn classifier over demonstrations: the case memory as an estimator.

One job: give the retrieve phase the ``fit`` / ``predict`` / ``predict_proba`` / ``score``
interface of scikit-learn, so that model selection tools (``cross_val_score``, ``GroupKFold``,
``GridSearchCV`` over ``k`` or the config) run over a library of demonstrations. ``fit`` builds
an in-memory ``CaseMemory.from_cases`` of the training demonstrations (nothing is written to
disk); ``predict`` answers each target with the label the retrieval ranks first.

Probabilities. Each class gets a score: the mean combined retrieval score of its ``k`` best
cases for the target (``k=1``: its nearest case; the local-mean rule of k-nearest-neighbour
classifiers, so every class is scored, not only those among the first k cases). The
probabilities are a softmax of the class scores at a temperature:

    p(c) = (1 - eps) * exp(s_c / T) / sum_c' exp(s_c' / T) + eps / n_classes

With ``temperature="auto"`` (the default) T is fitted at ``fit`` by leave-one-out over the
training cases (each retrieved against the others, the negative log-likelihood of its true
class minimised over T: temperature scaling; at most ``MAX_CALIBRATION`` of them, evenly
spaced), and ``eps = 1 / (m + 2)`` for the ``m`` training cases that took part (a Laplace-style floor: a small library never claims certainty). Given a
number, T is that number and eps is 0. The scale of combined scores depends on the config's
``combine`` method, which is why the fitted temperature is the default. The most probable class
is always the predicted one.

Abstention (a config's ``abstain:`` section) is not applied: an estimator predicts a class for
every target; ``CaseMemory.retrieve`` gives the abstaining answer.

>>> from cbr.estimator import CBRClassifier
>>> clf = CBRClassifier(config={"strategies": {"my-strategy": {}}}, k=1)
>>> sorted(clf.get_params())
['config', 'k', 'strategy', 'temperature']
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin

from cbr.case import Case, Demonstration
from cbr.config import Config
from cbr.errors import InputError
from cbr.memory import CaseMemory
from cbr.retrieval import Retrieval

__all__ = ["CBRClassifier", "as_demonstration"]

#: the fitted temperature is searched over this range, relative to the spread of class scores
_T_RANGE = (1e-3, 1e3)
#: at most this many training cases (evenly spaced) are retrieved to fit the temperature
MAX_CALIBRATION = 200


def as_demonstration(item: Any, where: str = "X") -> Demonstration:
    """One sample of ``X``: a ``Demonstration`` (a ``Case`` too) as it is, or an (initial,
    final) pair of image paths or arrays."""
    if isinstance(item, Demonstration):
        return item
    if isinstance(item, (str, bytes, Path)) or not hasattr(item, "__len__") or len(item) != 2:
        raise InputError(f"{where}: a sample must be a Demonstration or an (initial, final) pair "
                         f"of image paths, not {type(item).__name__}")
    initial, final = item
    if all(isinstance(p, (str, Path)) for p in (initial, final)):
        return Demonstration.from_paths(initial, final)
    if all(isinstance(p, np.ndarray) and p.ndim >= 2 for p in (initial, final)):
        return Demonstration(initial, final)
    raise InputError(f"{where}: an (initial, final) pair must hold two image paths or two "
                     "image arrays")


class CBRClassifier(ClassifierMixin, BaseEstimator):
    """Case-based classification of demonstrations (scikit-learn's estimator interface).

    Parameters
    ----------
    config : a ``Config``, a mapping as a YAML config holds, a config file's path, or None for
        the shipped default (what ``CaseMemory.from_cases`` accepts).
    k : how many of each class's best cases its score averages (1: its nearest case).
    strategy : rank by this configured strategy alone (``CaseMemory.retrieve(strategy=...)``).
    temperature : "auto" (fitted by leave-one-out at ``fit``) or a positive number.

    Attributes after ``fit``: ``classes_`` (sorted), ``memory_`` (the in-memory CaseMemory),
    ``temperature_`` and ``smoothing_`` (T and eps of the module docstring).
    """

    def __init__(self, config: Config | Mapping[str, Any] | str | Path | None = None, k: int = 1,
                 strategy: str | None = None, temperature: float | str = "auto"):
        self.config = config
        self.k = k
        self.strategy = strategy
        self.temperature = temperature

    # -- fit --------------------------------------------------------------------------------
    def fit(self, X: Sequence[Any], y: Sequence[Any], groups: Sequence[Any] | None = None) -> "CBRClassifier":
        """Retain every sample of ``X`` as a case labelled by ``y`` (grouped by ``groups``, e.g.
        participants) in a new in-memory memory; with ``temperature="auto"``, fit T."""
        self._check_params()
        demos = [as_demonstration(x, f"X[{i}]") for i, x in enumerate(X)]
        labels = list(y)
        if len(labels) != len(demos):
            raise InputError(f"X has {len(demos)} samples but y has {len(labels)} labels")
        if groups is not None and len(groups) != len(demos):
            raise InputError(f"X has {len(demos)} samples but groups has {len(groups)}")
        if not demos:
            raise InputError("fit needs at least one demonstration")
        self.classes_ = np.unique(np.asarray(labels))
        names = [str(c) for c in self.classes_]
        if len(set(names)) != len(names):
            raise InputError("y: two classes have the same text; give labels that differ as text")
        if not set(map(str, labels)) <= set(names):
            raise InputError("y: labels of mixed types; give labels of one type")
        cases = [Case(d.initial, d.final, objects=list(d.objects),
                      object_features=dict(d.object_features), parameters=dict(d.parameters),
                      trajectory=d.trajectory, id=f"fit-{i}", label=str(label),
                      group=None if groups is None else str(groups[i]))
                 for i, (d, label) in enumerate(zip(demos, labels))]
        self.memory_ = CaseMemory.from_cases(cases, config=self.config)
        if self.strategy is not None and self.strategy not in self.memory_.strategies:
            raise InputError(f"strategy {self.strategy!r} is not configured; configured: "
                             f"{', '.join(self.memory_.strategies)}")
        self.memory_.encode_all([self.strategy] if self.strategy else None)
        if self.temperature == "auto":
            self.temperature_, self.smoothing_ = self._fit_temperature()
        else:
            self.temperature_, self.smoothing_ = float(self.temperature), 0.0
        return self

    def _check_params(self) -> None:
        if isinstance(self.k, bool) or not isinstance(self.k, (int, np.integer)) or self.k < 1:
            raise InputError(f"k must be a positive integer, not {self.k!r}")
        t = self.temperature
        if t != "auto" and (isinstance(t, (bool, str)) or not isinstance(t, (int, float))
                            or not math.isfinite(t) or t <= 0):
            raise InputError(f"temperature must be 'auto' or a positive number, not {t!r}")

    def _fit_temperature(self) -> tuple[float, float]:
        """T minimising the leave-one-out negative log-likelihood of the true class, and eps."""
        from scipy.optimize import minimize_scalar

        cases = self.memory_.cases
        ids = [c.id for c in cases]
        rows, truth = [], []
        step = max(1, -(-len(cases) // MAX_CALIBRATION))     # ceil: at most MAX_CALIBRATION
        for i in range(0, len(cases), step):
            case, others = cases[i], ids[:i] + ids[i + 1:]
            if not others:
                continue
            retrieval = self.memory_.retrieve(case, k=len(others), candidates=others,
                                              strategy=self.strategy)
            scores = self._class_scores(retrieval)
            if case.label in scores and len(scores) > 1:   # a class never seen tells nothing
                rows.append(scores)
                truth.append(case.label)
        eps = min(0.5, 1.0 / (len(rows) + 2))
        if not rows:
            return 1.0, eps
        names = [str(c) for c in self.classes_]
        s = np.array([[r.get(n, -np.inf) for n in names] for r in rows])
        true = np.array([names.index(t) for t in truth])
        finite = s[np.isfinite(s)]
        spread = float(finite.std()) or float(np.abs(finite).max()) or 1.0

        def nll(log_t: float) -> float:
            p = _softmax(s, math.exp(log_t))
            return float(-np.log(p[np.arange(len(true)), true] + 1e-300).mean())

        lo, hi = (math.log(spread * b) for b in _T_RANGE)
        best = minimize_scalar(nll, bounds=(lo, hi), method="bounded", options={"xatol": 1e-3})
        return float(math.exp(best.x)), eps

    # -- predict ----------------------------------------------------------------------------
    def _class_scores(self, retrieval: Retrieval) -> dict[str, float]:
        """Each class's score: the mean combined score of its ``k`` best candidates."""
        best: dict[str, list[float]] = {}
        for c in retrieval.candidates:       # best first
            got = best.setdefault(c.case.label, [])
            if len(got) < self.k:
                got.append(float(c.score))
        return {label: float(np.mean(v)) for label, v in best.items()}

    def _scores(self, X: Sequence[Any]) -> tuple[np.ndarray, np.ndarray]:
        """Every sample's class scores, columns in ``classes_`` order (-inf: no case), and the
        rank of each class's best case (ties between class scores go to the better-ranked)."""
        if not hasattr(self, "memory_"):
            from sklearn.exceptions import NotFittedError

            raise NotFittedError("this CBRClassifier is not fitted yet: call fit first")
        names = [str(c) for c in self.classes_]
        scores = np.full((len(X), len(names)), -np.inf)
        first = np.full((len(X), len(names)), np.iinfo(np.int64).max)
        for i, x in enumerate(X):
            retrieval = self.memory_.retrieve(as_demonstration(x, f"X[{i}]"), k=len(self.memory_),
                                              strategy=self.strategy)
            got = self._class_scores(retrieval)
            for rank, name in enumerate(got):          # in the order of their best cases
                j = names.index(name)
                scores[i, j], first[i, j] = got[name], rank
        return scores, first

    def predict_proba(self, X: Sequence[Any]) -> np.ndarray:
        """Per sample, a probability per class in ``classes_`` order, summing to 1."""
        p = _softmax(self._scores(X)[0], self.temperature_)
        return (1.0 - self.smoothing_) * p + self.smoothing_ / len(self.classes_)

    def predict(self, X: Sequence[Any]) -> np.ndarray:
        """Per sample, the class whose best cases score highest (``k=1``: the label of the
        case the retrieval ranks first)."""
        scores, first = self._scores(X)
        top = scores == scores.max(axis=1, keepdims=True)
        return self.classes_[np.argmin(np.where(top, first, np.iinfo(np.int64).max), axis=1)]


def _softmax(scores: np.ndarray, temperature: float) -> np.ndarray:
    """Row-wise softmax of ``scores / temperature``; -inf (a class with no case) gives 0."""
    z = scores / temperature
    z = z - z.max(axis=1, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=1, keepdims=True)
