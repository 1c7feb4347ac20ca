"""The conformance battery (cbr/testing/) over every registered strategy, and over broken ones.

Every registered strategy is checked, in the spirit of scikit-learn's ``check_estimator``: the
built-ins and ``test-histogram``, which tests/conftest.py registers through the
``visual_cbr.strategies`` entry-point group exactly as a third-party package does (a dist-info
on sys.path), not through any table in the code. One test per (strategy, check), with cheap
parameters where the defaults are slow, then ``check_strategy`` once per strategy with its
default parameters, as a plugin author runs it. Then deliberately broken strategies, each of
which ``check_strategy`` must refuse with a message naming the check that catches it.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import pytest

from cbr.case import Demonstration
from cbr.errors import ConfigError
from cbr.protocols import Field, Figure, StrategyBase
from cbr.registry import STRATEGIES, available, make_strategy, ranged, registered
from cbr.testing import CHECKS, ConformanceError, check_strategy, parametrize_checks, synthetic_cases
from tests.conftest import HistogramStrategy

NAMES = sorted(available(STRATEGIES))
# a cheap configuration per strategy where the defaults are slow; the checks hold for any
FAST = {"fractal": {"levels": 3, "min_block": 20}, "sift-transformation": {"blur_levels": 3}}
# what the battery finds and is not fixed yet: (strategy, check) -> why (an xfail, not strict).
# Empty: fractal's thread_safe failure (its block search rounded as two BLAS threads do on any
# thread but the first, cbr/strategies/fractal/search.py) is fixed.
KNOWN: dict[tuple[str, str], str] = {}

def test_the_battery_covers_built_ins_and_an_entry_point_plugin():
    assert {"fractal", "sift-matching", "sift-transformation", "test-histogram"} <= set(NAMES)
    assert [name for name, _ in parametrize_checks(make_strategy("test-histogram"))] == list(CHECKS)


def _per_check() -> list[Any]:
    out = []
    for name in NAMES:
        for check, run in parametrize_checks(make_strategy(name, FAST.get(name))):
            marks = [pytest.mark.xfail(reason=KNOWN[name, check], raises=ConformanceError)] \
                if (name, check) in KNOWN else []
            out.append(pytest.param(run, id=f"{name}-{check}", marks=marks))
    return out


@pytest.mark.parametrize("run", _per_check())
def test_check(run):
    run()


@pytest.mark.parametrize("name", NAMES)
def test_check_strategy_with_default_parameters(name):
    skip = [check for (strategy, check) in KNOWN if strategy == name]
    times = check_strategy(available(STRATEGIES)[name].load()(), skip=skip)
    assert list(times) == [c for c in CHECKS if c not in skip]


# -- broken strategies: each refused, by the check that names what is wrong ---------------------
DEMOS = synthetic_cases()


@dataclass
class Restless(HistogramStrategy):
    name: ClassVar[str] = "broken-restless"

    def encode(self, demonstration):
        rep = super().encode(demonstration)
        return {k: v + np.random.default_rng().uniform(0, 1e-6, v.shape) for k, v in rep.items()}


@dataclass
class WrongLayout(HistogramStrategy):
    name: ClassVar[str] = "broken-layout"

    def layout(self):
        return {"i": Field("float64", (self.bins + 1,)), "f": Field("float64", (self.bins,))}


@dataclass
class NaNScores(HistogramStrategy):
    name: ClassVar[str] = "broken-nan"

    def similarity(self, target_repr, prepared):
        scores = super().similarity(target_repr, prepared)
        scores[-1:] = np.nan
        return scores


@dataclass
class GainChangesEncode(HistogramStrategy):
    """A "score" parameter that scales the histograms encode gives."""

    name: ClassVar[str] = "broken-gain"
    score_params: ClassVar[tuple[str, ...]] = ("gain",)
    gain: float = ranged(1.0, 0.1, 10.0)

    def encode(self, demonstration):
        return {k: v * self.gain for k, v in super().encode(demonstration).items()}


@dataclass
class SharedScratch(HistogramStrategy):
    """Keeps the image being encoded on the instance: two threads at once see each other's."""

    name: ClassVar[str] = "broken-scratch"

    def encode(self, demonstration):
        self._scratch = demonstration
        time.sleep(0.02)
        return super().encode(self._scratch)


@dataclass
class MainThreadOnly(HistogramStrategy):
    name: ClassVar[str] = "broken-thread-bound"

    def encode(self, demonstration):
        rep = super().encode(demonstration)
        if threading.current_thread() is not threading.main_thread():
            rep["i"] = rep["i"][::-1].copy()
        return rep


@dataclass
class SelfTuning(HistogramStrategy):
    """Tunes its own parameter while encoding: its encodings agree with each other and with its
    get_params() after, not with the parameters it was built with (its cache key)."""

    name: ClassVar[str] = "broken-self-tuning"
    floor: float = ranged(0.0, 0.0, 1.0)

    def encode(self, demonstration):
        object.__setattr__(self, "floor", 0.01)
        return {k: v + self.floor for k, v in super().encode(demonstration).items()}


@dataclass
class SharedBuild(HistogramStrategy):
    """Builds its index in a list kept on the instance: two threads preparing at once fill one."""

    name: ClassVar[str] = "broken-shared-prepare"

    def prepare(self, case_reprs):
        self._building = []
        for rep in case_reprs:
            self._building.append(rep)
            time.sleep(0.005)
        return list(self._building)


class Opaque:
    """A prepared index that is neither arrays nor a listed dataclass."""

    def __init__(self, reps):
        self.reps = list(reps)


@dataclass
class UnsavedIndex(HistogramStrategy):
    name: ClassVar[str] = "broken-unsaved"

    def prepare(self, case_reprs):
        return Opaque(case_reprs)

    def similarity(self, target_repr, prepared):
        return super().similarity(target_repr, prepared.reps)


@dataclass
class EmptyAnswersOne(HistogramStrategy):
    name: ClassVar[str] = "broken-empty"

    def similarity(self, target_repr, prepared):
        return super().similarity(target_repr, prepared) if prepared else np.zeros(1)


@dataclass
class Distance(HistogramStrategy):
    """Higher = farther: the opposite of what a similarity must say."""

    name: ClassVar[str] = "broken-distance"

    def similarity(self, target_repr, prepared):
        return -super().similarity(target_repr, prepared)


@dataclass
class Normalised(HistogramStrategy):
    """Scores divided by the index's total: not decomposable, yet it says it is."""

    name: ClassVar[str] = "broken-decomposable"

    def similarity(self, target_repr, prepared):
        scores = super().similarity(target_repr, prepared)
        return scores / max(scores.sum(), 1e-12)


@dataclass
class BadFigure(HistogramStrategy):
    name: ClassVar[str] = "broken-figure"

    def explain(self, target_repr, case_repr, target, case):
        return [Figure("histogram.png", np.zeros((8, 8, 3), np.float32), "a float image")]


@dataclass
class NaNField(HistogramStrategy):
    """A representation the cache refuses (NaN): it would be recomputed at every read."""

    name: ClassVar[str] = "broken-nan-field"

    def encode(self, demonstration):
        rep = super().encode(demonstration)
        rep["f"][0] = np.nan
        return rep


@dataclass
class Doubling(HistogramStrategy):
    """``__post_init__`` changes a parameter: get_params does not rebuild it."""

    name: ClassVar[str] = "broken-params"
    bins: int = ranged(16, 2, 1 << 20)

    def __post_init__(self):
        self.bins *= 2


class AnyParameter(StrategyBase):
    """Not a dataclass, and takes any keyword: an unknown parameter goes unnoticed."""

    name = "broken-any-parameter"

    def __init__(self, **params: Any):
        self.params = params

    def get_params(self):
        return dict(self.params)

    def layout(self):
        return {"mean": Field("float64", (1,))}

    def encode(self, demonstration):
        return {"mean": np.array([float(demonstration.final.image.mean())])}

    def similarity(self, target_repr, prepared):
        return np.array([-abs(r["mean"][0] - target_repr["mean"][0]) for r in prepared])


class NoExplain:
    """No ``diagnose`` or ``explain``: not a Strategy."""

    name, version, score_params, decomposable = "broken-members", "1", (), True

    def get_params(self):
        return {}

    def layout(self):
        return {"mean": Field("float64", (1,))}

    def encode(self, demonstration):
        return {"mean": np.array([float(demonstration.final.image.mean())])}

    def prepare(self, case_reprs):
        return list(case_reprs)

    def similarity(self, target_repr, prepared):
        return np.array([-abs(r["mean"][0] - target_repr["mean"][0]) for r in prepared])


BROKEN = [
    (NoExplain(), "protocol", "members missing: diagnose, explain"),
    (Doubling(), "params_round_trip", "rebuilt from get_params"),
    (AnyParameter(), "bad_parameter", "'no_such_knob' is accepted"),
    (WrongLayout(), "encode_layout", "field 'i' has shape (16,), the layout says (17,)"),
    (Restless(), "encode_deterministic", "encoded twice: field 'f' differs"),
    (SelfTuning(), "instance_unchanged", "encode modified the instance: parameter 'floor' 0.0 -> 0.01"),
    (MainThreadOnly(), "thread_safe", "on another thread (alone"),
    (SharedScratch(), "thread_safe", "two threads encoding at once"),
    (SharedBuild(), "thread_safe", "two threads preparing at once"),
    (NaNField(), "store_round_trip", "holds NaN or Inf"),
    (GainChangesEncode(), "score_params_keep_encode", "score parameter 'gain'"),
    (NaNScores(), "scores_finite", "NaN or infinite"),
    (Distance(), "self_most_similar", "against itself"),
    (Normalised(), "incremental_equals_full", "grown by retained cases"),
    (UnsavedIndex(), "saved_index_round_trip", "cannot be saved"),
    (EmptyAnswersOne(), "empty_library", "gives shape (1,), not (0,)"),
    (BadFigure(), "diagnostics_and_figures", "BGR uint8"),
]


@pytest.mark.parametrize("strategy, check, detail", BROKEN, ids=[b[0].name for b in BROKEN])
def test_a_broken_strategy_fails_the_check_that_names_it(strategy, check, detail):
    with pytest.raises(ConformanceError) as caught:
        check_strategy(strategy, DEMOS)
    error = caught.value
    assert error.check == check, str(error)
    assert f"strategy {strategy.name!r} ({type(strategy).__name__}) fails check {check!r}" in str(error)
    assert detail in str(error)
    assert isinstance(error, AssertionError)


def test_every_check_is_shown_to_catch_something():
    # a blob of renamed fields always fails a declared layout (cbr/store.py checks it): that
    # check guards the core's path (the memory encodes again), no strategy can fail it alone
    assert {check for _, check, _ in BROKEN} == set(CHECKS) - {"stale_blob_recomputed"}


def test_plain_demonstrations_are_accepted_and_bad_arguments_refused():
    for run in (check_strategy, parametrize_checks):             # a class, not an instance
        with pytest.raises(TypeError, match=rf"^{run.__name__} takes a strategy instance, not the "
                           rf"class HistogramStrategy; call {run.__name__}\(HistogramStrategy\(\)\)$"):
            run(HistogramStrategy)
    demos = [Demonstration(c.initial, c.final) for c in DEMOS[:3]]
    assert check_strategy(HistogramStrategy(bins=8), demos)
    with pytest.raises(ValueError, match="at least two"):
        check_strategy(HistogramStrategy(), demos[:1])
    with pytest.raises(ValueError, match="no check 'no_such_check'"):
        check_strategy(HistogramStrategy(), skip=["no_such_check"])


def test_the_registry_takes_a_strategy_instance_or_class_from_python():
    mine = HistogramStrategy(bins=8)
    assert make_strategy(mine) is mine and registered(mine)          # checked, kept as it is
    assert make_strategy(HistogramStrategy, {"bins": 4}).get_params() == {"bins": 4}
    assert not registered(Restless())             # not an entry point: it can only run here
    with pytest.raises(ConfigError, match="an instance brings its own parameters"):
        make_strategy(mine, {"bins": 4})
    with pytest.raises(ConfigError, match=r"strategy test-histogram: parameter 'bins' = 1 is outside"):
        make_strategy(HistogramStrategy(bins=1))
    with pytest.raises(ConfigError, match="does not implement the Strategy protocol"):
        make_strategy(object())
    with pytest.raises(ConfigError, match="unknown strategy 1; valid:"):   # a YAML key
        make_strategy(1)
