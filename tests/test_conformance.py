"""One battery of checks over every registered strategy, in the spirit of scikit-learn's
``check_estimator``: the built-ins and ``test-histogram``, which tests/conftest.py registers
through the ``visual_cbr.strategies`` entry-point group exactly as a third-party package does
(a dist-info on sys.path), not through any table in the code.

Each check is what the core relies on: protocol members, parameters that round-trip, a
deterministic ``encode`` whose output has the declared layout and survives the store, finite
scores of the right shape, a case at least as similar to itself as to any other, incremental
indexing equal to a full one, a clear error for a bad parameter, diagnostics and figures of the
declared types, and a stored blob of another layout recomputed rather than used.
"""

from __future__ import annotations

import numpy as np
import pytest

from cbr import CaseMemory, Config
from cbr.errors import ConfigError
from cbr.protocols import Figure, Strategy, check_layout
from cbr.registry import STRATEGIES, available, make_strategy, params_hash
from cbr.segments import StrategyIndex
from cbr.store import Store, dumps_representation, loads_representation

NAMES = sorted(available(STRATEGIES))
# a cheap configuration per strategy where the defaults are slow; the checks hold for any
FAST = {"fractal": {"levels": 3, "min_block": 20}, "sift-transformation": {"blur_levels": 3}}


def test_the_battery_covers_built_ins_and_an_entry_point_plugin():
    assert {"fractal", "sift-matching", "sift-transformation", "test-histogram"} <= set(NAMES)


@pytest.fixture(scope="module")
def demos(tmp_path_factory):
    from cbr.datasets.tabletop import generate_library
    from cbr.library import load_library

    lib = generate_library(tmp_path_factory.mktemp("conformance") / "lib", participants=1,
                           orientations=1, skills=["box-closing", "pouring"], show_progress=False)
    return load_library(lib)[1]


def _strategy(name: str) -> Strategy:
    return make_strategy(name, FAST.get(name))


@pytest.mark.parametrize("name", NAMES)
def test_protocol_members_and_parameters_round_trip(name):
    s = _strategy(name)
    assert isinstance(s, Strategy) and s.name == name
    assert isinstance(s.decomposable, bool) and isinstance(s.score_params, tuple)
    params = s.get_params()
    assert set(s.score_params) <= set(params)
    again = make_strategy(name, params)
    assert again.get_params() == params and params_hash(again) == params_hash(s)


@pytest.mark.parametrize("name", NAMES)
def test_encode_is_deterministic_has_its_layout_and_survives_the_store(name, demos):
    s = _strategy(name)
    a, b = s.encode(demos[0]), s.encode(demos[0])
    assert check_layout(a, s.layout()) is None
    assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    back = loads_representation(dumps_representation(a))
    assert check_layout(back, s.layout()) is None
    assert all(np.array_equal(a[k], back[k]) for k in a)


@pytest.mark.parametrize("name", NAMES)
def test_scores_are_finite_one_per_case_and_a_case_is_closest_to_itself(name, demos):
    s = _strategy(name)
    reps = [s.encode(d) for d in demos]
    prepared = s.prepare(reps)
    for i, rep in enumerate(reps):
        scores = np.asarray(s.similarity(rep, prepared))
        assert scores.shape == (len(reps),) and np.isfinite(scores).all()
        assert scores[i] >= scores.max() - 1e-9


@pytest.mark.parametrize("name", NAMES)
def test_incremental_index_equals_a_full_one(name, demos):
    s = _strategy(name)
    reps = [s.encode(d) for d in demos]
    digests = [d.digest() for d in demos]
    fetch = lambda positions: [reps[i] for i in positions]  # noqa: E731
    index = StrategyIndex(s)
    index.update(digests[:-1], fetch)          # one case retained after the index was built
    grown = index.scores(reps[0], digests, fetch)
    full = np.asarray(s.similarity(reps[0], s.prepare(reps)), dtype=np.float64)
    np.testing.assert_allclose(grown, full, rtol=1e-9, atol=1e-12)
    assert len(index.segments) == (2 if s.decomposable else 1)


@pytest.mark.parametrize("name", NAMES)
def test_a_bad_parameter_is_one_clear_error(name):
    with pytest.raises(ConfigError, match=rf"strategy {name}: unknown parameter\(s\) \['no_such_knob'\]"):
        make_strategy(name, {"no_such_knob": 1})
    with pytest.raises(ConfigError, match=rf"strategy {name}: unknown parameter"):
        Config.from_dict({"strategies": {name: {"no_such_knob": 1}}})


@pytest.mark.parametrize("name", NAMES)
def test_diagnostics_and_figures_have_the_declared_types(name, demos):
    s = _strategy(name)
    t_rep, c_rep = s.encode(demos[0]), s.encode(demos[1])
    notes = s.diagnose(t_rep)
    assert isinstance(notes, list) and all(isinstance(n, str) for n in notes)
    figures = s.explain(t_rep, c_rep, demos[0], demos[1])
    for fig in figures:
        assert isinstance(fig, Figure) and fig.name.endswith(".png") and fig.caption
        assert fig.image.dtype == np.uint8 and fig.image.ndim == 3 and fig.image.shape[2] == 3
    assert len({f.name for f in figures}) == len(figures)


@pytest.mark.parametrize("name", NAMES)
def test_a_stored_blob_of_another_layout_is_recomputed(name, demos):
    config = Config.from_dict({"strategies": {name: FAST.get(name, {})}})
    store = Store(None)
    memory = CaseMemory(demos[:2], config, store)
    s = memory.strategies[name]
    case = demos[0]
    wrong = {"not-" + k: v for k, v in s.encode(case).items()}
    store.put_many(s, [(case.id, case.digest(), wrong)])
    rep = memory.representations(name)[0]
    assert check_layout(rep, s.layout()) is None
