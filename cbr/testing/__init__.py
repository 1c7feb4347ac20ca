"""The conformance battery of the strategy contract (cbr/protocols.py), for any strategy author.

``check_strategy(strategy)`` runs every check of ``CHECKS`` on a strategy *instance* and raises
``ConformanceError`` (an ``AssertionError``) at the first that fails, naming the check and the
strategy. It needs nothing but the installed package: unless given demonstrations it makes its
own (``synthetic_cases``: a few small in-memory images, three kinds of change). In a pytest
suite, ``parametrize_checks(strategy)`` gives one (check name, callable) per check, so that
each failure is a test of its own::

    import pytest
    from cbr.testing import check_strategy, parametrize_checks
    from my_package.strategies import MeanShift

    def test_mean_shift_conforms():
        check_strategy(MeanShift())

    @pytest.mark.parametrize("check", [pytest.param(run, id=name)
                                       for name, run in parametrize_checks(MeanShift())])
    def test_mean_shift(check):
        check()

Each check is something the core relies on (representations are compared bit for bit,
scores up to float32 rounding, ``SCORE_RTOL``):

- ``protocol``: the ``Strategy`` members with their types; the optional hooks consistent
  (``save_prepared`` with ``load_prepared``, ``prepared_types`` a tuple of dataclasses,
  ``index_variant`` a string, ``memory_estimate`` a non-negative integer).
- ``params_round_trip``: ``get_params`` written as YAML and read back rebuilds a strategy of the
  same parameters, parameter hash (the cache key) and layout.
- ``bad_parameter``: an unknown parameter is one ``ConfigError`` that names it.
- ``encode_layout``: every representation is numpy arrays of the declared ``layout``.
- ``encode_deterministic``: encoding again, or on a fresh instance of the same parameters (a
  worker process), gives the same arrays.
- ``instance_unchanged``: ``encode``, ``prepare``, ``similarity``, ``diagnose`` and ``explain``
  leave the instance's name, version and parameters (``get_params``, hence its parameter hash)
  as they were when the battery got it.
- ``store_round_trip``: a representation survives the representation cache (cbr/store.py):
  numeric, finite, the same arrays and layout.
- ``score_params_keep_encode``: changing a ``score_params`` parameter to another valid value
  leaves ``encode`` and ``layout`` unchanged (the cache keeps those representations).
- ``scores_finite``: ``similarity`` gives one finite score per prepared case, the same twice.
- ``self_most_similar``: a case is at least as similar to itself as to any other case.
- ``incremental_equals_full``: an index grown by retained cases, and one with a case removed
  (cbr/segments.py), scores as an index prepared whole.
- ``saved_index_round_trip``: a prepared index saved the way cbr/segments.py saves it
  (``save_prepared`` or the generic path with ``prepared_types``) loads back and scores the
  same.
- ``empty_library``: ``prepare([])`` is an index that ``similarity`` answers with no score.
- ``diagnostics_and_figures``: ``diagnose`` gives strings, ``explain`` ``Figure`` objects of
  uniquely named BGR uint8 images with captions.
- ``thread_safe``: encoding on another thread alone, then on two threads at once, scoring on
  two threads at once against one prepared index, and preparing on two threads at once give
  what serial calls on the calling thread give (the Strategy docstring says when the core calls
  a strategy concurrently).
- ``stale_blob_recomputed``: a cached blob of another layout is a miss (and, for a registered
  strategy, a memory encodes the case again instead of using it).

The package's modules, one job each: ``cases`` (the synthetic demonstrations), ``compare`` (how
representations and scores are compared), ``subject`` (what the checks share; the failure),
``checks_contract``, ``checks_encode``, ``checks_index`` and ``checks_instance`` (the checks,
by what they exercise) and ``battery`` (running them). What is named here is the public API.

>>> from dataclasses import dataclass
>>> import numpy as np
>>> from cbr.protocols import Field, StrategyBase
>>> @dataclass
... class Brightness(StrategyBase):
...     name = "brightness"
...     def layout(self):
...         return {"mean": Field("float64", (2,))}
...     def encode(self, d):
...         return {"mean": np.array([d.initial.image.mean(), d.final.image.mean()])}
...     def similarity(self, rep, prepared):
...         return np.array([-np.abs(r["mean"] - rep["mean"]).sum() for r in prepared])
>>> sorted(check_strategy(Brightness())) == sorted(CHECKS)
True
>>> @dataclass
... class Restless(Brightness):
...     name = "restless"
...     def encode(self, d):
...         return {"mean": np.random.default_rng().normal(size=2)}
>>> check_strategy(Restless())
Traceback (most recent call last):
...
cbr.testing.ConformanceError: strategy 'restless' (Restless) fails check 'encode_deterministic': \
demonstration 0 encoded twice: field 'mean' differs
"""

from .battery import (CHECKS, SCORE_ATOL, SCORE_RTOL, ConformanceError, check_strategy,
                      parametrize_checks)
from .cases import synthetic_cases

__all__ = ["CHECKS", "SCORE_ATOL", "SCORE_RTOL", "ConformanceError", "check_strategy",
           "parametrize_checks", "synthetic_cases"]
