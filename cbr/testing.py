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
- ``thread_safe``: encoding on another thread alone, then on two threads at once, and scoring
  on two threads at once against one prepared index give what serial calls on the calling
  thread give (the Strategy docstring says when the core calls a strategy concurrently).
- ``stale_blob_recomputed``: a cached blob of another layout is a miss (and, for a registered
  strategy, a memory encodes the case again instead of using it).

>>> from dataclasses import dataclass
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

from __future__ import annotations

import dataclasses
import math
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

import cv2
import numpy as np
import yaml

from cbr.case import Case, Demonstration
from cbr.config import Config
from cbr.errors import ConfigError, StoreError
from cbr.memory import CaseMemory
from cbr.protocols import (Field, Figure, MemoryEstimated, Representation, Strategy, TypedPrepared,
                           VariantIndexed, check_layout)
from cbr.registry import build, params_hash, registered
from cbr.segments import INDEX_DIR, StrategyIndex, _load_arrays, _save_arrays, map_npz, prepared_key
from cbr.store import Store, dumps_representation, loads_representation

__all__ = ["CHECKS", "ConformanceError", "check_strategy", "parametrize_checks", "synthetic_cases"]

#: the checks, in the order ``check_strategy`` runs them
CHECKS: tuple[str, ...] = (
    "protocol", "params_round_trip", "bad_parameter", "encode_layout", "encode_deterministic",
    "store_round_trip", "score_params_keep_encode", "scores_finite", "self_most_similar",
    "incremental_equals_full", "saved_index_round_trip", "empty_library",
    "diagnostics_and_figures", "thread_safe", "stale_blob_recomputed")

MEMBERS = ("name", "version", "score_params", "decomposable", "get_params", "layout", "encode",
           "prepare", "similarity", "diagnose", "explain")
SKILLS = ("slide", "vanish", "tint")     # what changes between S_i and S_f
#: scores that must be equal are compared up to float32 rounding; representations bit for bit
SCORE_RTOL, SCORE_ATOL = 1e-6, 1e-9


class ConformanceError(AssertionError):
    """A check of the strategy contract failed: ``check`` names it, ``strategy`` the strategy."""

    def __init__(self, check: str, strategy: str, detail: str):
        super().__init__(f"strategy {strategy} fails check {check!r}: {detail}")
        self.check = check
        self.strategy = strategy
        self.detail = detail


class _Failed(Exception):
    """Raised inside a check with what is wrong."""


def _require(ok: Any, detail: str) -> None:
    if not ok:
        raise _Failed(detail)


# -- synthetic demonstrations ----------------------------------------------------------------
def _scene(rng: np.random.Generator, h: int, w: int) -> np.ndarray:
    """A textured BGR scene: a gradient, mild noise and a dozen random shapes (corners and blobs
    for feature detectors, blocks of varied content for block matching)."""
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    tilt = rng.uniform(-1, 1, 3)
    base = 110 + 50 * tilt[None, None, :] * (x / w - 0.5)[..., None] + 30 * (y / h - 0.5)[..., None]
    img = np.clip(base + rng.normal(0, 5, (h, w, 3)), 0, 255).astype(np.uint8)
    for _ in range(12):
        colour = tuple(int(c) for c in rng.integers(0, 256, 3))
        cx, cy = int(rng.integers(0, w)), int(rng.integers(0, h))
        r = int(rng.integers(4, max(5, min(h, w) // 8)))
        if rng.random() < 0.5:
            cv2.circle(img, (cx, cy), r, colour, -1)
        else:
            cv2.rectangle(img, (cx - r, cy - r), (cx + r, cy + r // 2), colour, -1)
    return img


def synthetic_cases(per_skill: int = 2, seed: int = 0, size: tuple[int, int] = (180, 300)) -> list[Case]:
    """``per_skill`` cases of each of three skills on textured scenes of ``size`` (h, w), all in
    memory: ``slide`` moves an object right, ``vanish`` takes it away, ``tint`` changes its
    colour. Each case has its own scene and object; the same arguments give the same images.

    >>> cases = synthetic_cases(per_skill=1)
    >>> [c.label for c in cases], cases[0].initial.image.shape
    (['slide', 'vanish', 'tint'], (180, 300, 3))
    """
    if per_skill < 1:
        raise ValueError("synthetic_cases: per_skill must be at least 1")
    h, w = size
    cases = []
    for i in range(per_skill):
        for k, skill in enumerate(SKILLS):
            rng = np.random.default_rng([seed, i, k])
            scene = _scene(rng, h, w)
            initial, final = scene.copy(), scene.copy()
            ow, oh = int(rng.integers(w // 8, w // 5)), int(rng.integers(h // 6, h // 4))
            x0, y0 = int(rng.integers(w // 10, w // 2 - ow)), int(rng.integers(h // 8, h - oh - h // 8))
            colour = (40, 60, 220) if k != 2 else (220, 120, 30)
            cv2.rectangle(initial, (x0, y0), (x0 + ow, y0 + oh), colour, -1)
            cv2.circle(initial, (x0 + ow // 2, y0 + oh // 2), max(2, oh // 4), (240, 240, 240), -1)
            if skill == "slide":
                dx = w // 4
                cv2.rectangle(final, (x0 + dx, y0), (x0 + dx + ow, y0 + oh), colour, -1)
                cv2.circle(final, (x0 + dx + ow // 2, y0 + oh // 2), max(2, oh // 4), (240, 240, 240), -1)
            elif skill == "tint":
                cv2.rectangle(final, (x0, y0), (x0 + ow, y0 + oh), (60, 200, 60), -1)
                cv2.circle(final, (x0 + ow // 2, y0 + oh // 2), max(2, oh // 4), (240, 240, 240), -1)
            cases.append(Case(initial, final, objects=["object"], id=f"{skill}/{i:03d}", label=skill,
                              group=f"g{i}"))
    return cases


def _as_cases(demonstrations: Sequence[Demonstration]) -> list[Case]:
    demos = list(demonstrations)
    if len(demos) < 2:
        raise ValueError("check_strategy needs at least two demonstrations")
    out = []
    for i, d in enumerate(demos):
        if not isinstance(d, Demonstration):
            raise TypeError(f"check_strategy: demonstration {i} is a {type(d).__name__}, not a "
                            "Demonstration")
        if not isinstance(d, Case):
            d = Case(d.initial, d.final, list(d.objects), dict(d.object_features),
                     dict(d.parameters), d.trajectory, id=f"demo-{i:03d}", label="demo")
        out.append(d.load())      # decoded before any thread reads it, as the core does
    ids = [c.id for c in out]
    if len(set(ids)) != len(ids):
        raise ValueError("check_strategy: the demonstrations' case ids must be distinct")
    return out


# -- comparing representations and scores ----------------------------------------------------
def _difference(a: Mapping[str, np.ndarray], b: Mapping[str, np.ndarray]) -> str | None:
    """What differs between two representations (fields, dtypes, values), or None."""
    if set(a) != set(b):
        return f"fields {sorted(a)} vs {sorted(b)}"
    for key in sorted(a):
        x, y = np.asarray(a[key]), np.asarray(b[key])
        if x.dtype != y.dtype or x.shape != y.shape:
            return f"field {key!r} is {x.dtype}{list(x.shape)} vs {y.dtype}{list(y.shape)}"
        same = np.array_equal(x, y, equal_nan=True) if x.dtype.kind in "fc" else np.array_equal(x, y)
        if not same:
            return f"field {key!r} differs"
    return None


def _close(a: np.ndarray, b: np.ndarray) -> bool:
    """Scores equal up to float32 rounding (a product over another number of rows may round
    otherwise): relative 1e-6, absolute 1e-9."""
    return a.shape == b.shape and bool(np.allclose(a, b, rtol=SCORE_RTOL, atol=SCORE_ATOL,
                                                   equal_nan=True))


# -- the subject of the checks: a strategy, its demonstrations, their representations ---------
class _Subject:
    def __init__(self, strategy: Strategy, demonstrations: Sequence[Demonstration] | None):
        self.strategy = strategy
        # given ones are checked (and decoded) now: a bad argument is no failed check
        self._cases: list[Case] | None = None if demonstrations is None else _as_cases(demonstrations)
        self._reps: list[Representation] | None = None
        self._prepared: tuple[Any] | None = None
        self._lock = threading.Lock()
        name = getattr(strategy, "name", None)
        self.label = f"{name!r} ({type(strategy).__name__})"

    @property
    def where(self) -> str:
        return f"strategy {self.strategy.name}"

    @property
    def cases(self) -> list[Case]:
        with self._lock:
            if self._cases is None:
                self._cases = synthetic_cases()
            return self._cases

    @property
    def reps(self) -> list[Representation]:
        """Every case encoded once, serially (the reference the other checks compare with)."""
        cases = self.cases
        with self._lock:
            if self._reps is None:
                self._reps = [self.strategy.encode(c) for c in cases]
            return self._reps

    @property
    def prepared(self) -> Any:
        """``prepare`` over every case, once (the checks share it: ``similarity`` must not
        change it)."""
        reps = self.reps
        with self._lock:
            if self._prepared is None:
                self._prepared = (self.strategy.prepare(reps),)
            return self._prepared[0]

    def rebuild(self, params: Mapping[str, Any]) -> Strategy:
        return build(type(self.strategy), params, self.where)

    def scores(self, rep: Representation, prepared: Any) -> np.ndarray:
        return np.asarray(self.strategy.similarity(rep, prepared), dtype=np.float64)


# -- the checks --------------------------------------------------------------------------------
def _check_protocol(sub: _Subject) -> None:
    s = sub.strategy
    missing = [m for m in MEMBERS if not hasattr(s, m)]
    _require(not missing, f"members missing: {', '.join(missing)} (cbr/protocols.py Strategy)")
    _require(isinstance(s, Strategy), "it does not implement the Strategy protocol")
    _require(isinstance(s.name, str) and s.name, f"name must be a non-empty string, not {s.name!r}")
    _require(isinstance(s.version, str), f"version must be a string, not {s.version!r}")
    _require(isinstance(s.decomposable, bool), f"decomposable must be a bool, not {s.decomposable!r}")
    _require(isinstance(s.score_params, tuple) and all(isinstance(p, str) for p in s.score_params),
             f"score_params must be a tuple of parameter names, not {s.score_params!r}")
    params = s.get_params()
    _require(isinstance(params, dict) and all(isinstance(k, str) for k in params),
             f"get_params must give a dict keyed by parameter name, not {params!r}")
    unknown = sorted(set(s.score_params) - set(params))
    _require(not unknown, f"score_params {unknown} are not parameters (get_params)")
    layout = s.layout()
    _require(isinstance(layout, Mapping) and layout and
             all(isinstance(k, str) and isinstance(v, Field) for k, v in layout.items()),
             f"layout must map field names to cbr.protocols.Field, not {layout!r}")
    for field_name, spec in layout.items():
        try:
            np.dtype(spec.dtype)
        except TypeError:
            raise _Failed(f"layout field {field_name!r}: {spec.dtype!r} is not a numpy dtype") from None
    _require(dict(s.layout()) == dict(layout), "layout() changes between calls")
    saves, loads = hasattr(s, "save_prepared"), hasattr(s, "load_prepared")
    _require(saves == loads, "save_prepared and load_prepared come together (PersistentPrepared): "
             f"it has only {'save_prepared' if saves else 'load_prepared'}")
    if hasattr(s, "prepared_types"):
        _require(isinstance(s, TypedPrepared) and isinstance(s.prepared_types, tuple) and
                 all(isinstance(t, type) and dataclasses.is_dataclass(t) for t in s.prepared_types),
                 f"prepared_types must be a tuple of dataclasses, not {s.prepared_types!r}")
    if hasattr(s, "index_variant"):
        _require(isinstance(s, VariantIndexed), "index_variant must be a method (VariantIndexed)")
        for n in (0, 1, len(sub.cases), 10**6):
            v = s.index_variant(n)
            _require(isinstance(v, str), f"index_variant({n}) must be a string, not {v!r}")
    if hasattr(s, "memory_estimate"):
        _require(isinstance(s, MemoryEstimated), "memory_estimate must be a method (MemoryEstimated)")
        need = s.memory_estimate()
        _require(isinstance(need, (int, np.integer)) and not isinstance(need, bool) and need >= 0,
                 f"memory_estimate() must be a number of bytes >= 0, not {need!r}")


def _check_params_round_trip(sub: _Subject) -> None:
    s = sub.strategy
    params = s.get_params()
    try:
        text = yaml.safe_dump(params)
    except yaml.YAMLError as exc:
        raise _Failed(f"get_params() cannot be written in a YAML config: {exc}") from None
    again = sub.rebuild(yaml.safe_load(text) or {})
    _require(again.get_params() == params,
             f"rebuilt from get_params() (as a config would), its parameters are "
             f"{again.get_params()!r}, not {params!r}")
    _require(params_hash(again) == params_hash(s) and prepared_key(again) == prepared_key(s),
             "rebuilt from get_params(), it has another parameter hash (the cache key)")
    _require(dict(again.layout()) == dict(s.layout()), "rebuilt from get_params(), it declares another layout")


def _check_bad_parameter(sub: _Subject) -> None:
    s = sub.strategy
    try:
        sub.rebuild({**s.get_params(), "no_such_knob": 1})
    except ConfigError as exc:
        _require("no_such_knob" in str(exc), f"the error for an unknown parameter does not name it: {exc}")
    else:
        raise _Failed("an unknown parameter 'no_such_knob' is accepted")
    if registered(s):
        try:
            Config.from_dict({"strategies": {s.name: {"no_such_knob": 1}}})
        except ConfigError as exc:
            _require("no_such_knob" in str(exc), f"a config's error does not name the parameter: {exc}")
        else:
            raise _Failed("a config with an unknown parameter 'no_such_knob' is accepted")


def _check_encode_layout(sub: _Subject) -> None:
    layout = sub.strategy.layout()
    for i, rep in enumerate(sub.reps):
        _require(isinstance(rep, Mapping), f"encode of demonstration {i} gives a {type(rep).__name__}, "
                 "not a mapping of names to arrays")
        bad = [k for k, v in rep.items() if not isinstance(v, np.ndarray)]
        _require(not bad, f"demonstration {i}: field {bad[:1]} is not a numpy array")
        problem = check_layout(rep, layout)
        _require(problem is None, f"demonstration {i}: {problem}")


def _check_encode_deterministic(sub: _Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    for i in sorted({0, len(cases) - 1}):
        problem = _difference(reps[i], s.encode(cases[i]))
        _require(problem is None, f"demonstration {i} encoded twice: {problem}")
    fresh = sub.rebuild(s.get_params())
    problem = _difference(reps[0], fresh.encode(cases[0]))
    _require(problem is None, f"a fresh instance of the same parameters (a worker process) encodes "
             f"demonstration 0 otherwise: {problem}")


def _in_two_threads(work: Callable[[list[int]], dict[int, Any]], n: int) -> list[dict[int, Any]]:
    """``work(order)`` on two threads started together, one forward, one backward."""
    barrier = threading.Barrier(2)

    def run(order: list[int]) -> dict[int, Any]:
        barrier.wait(timeout=60)
        return work(order)

    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = [pool.submit(run, list(range(n))), pool.submit(run, list(range(n))[::-1])]
        return [f.result() for f in futures]


def _check_thread_safe(sub: _Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    n = min(len(cases), 4)
    with ThreadPoolExecutor(max_workers=1) as pool:      # another thread, alone: no race yet
        alone = pool.submit(lambda: [s.encode(cases[i]) for i in range(n)]).result()
    for i in range(n):
        problem = _difference(reps[i], alone[i])
        _require(problem is None, f"demonstration {i} encoded on another thread (alone, nothing "
                 f"running beside it) differs from an encode on the calling thread: {problem}; "
                 "encode must not depend on the thread it runs on")
    for t, got in enumerate(_in_two_threads(lambda order: {i: s.encode(cases[i]) for i in order}, n)):
        for i in range(n):
            problem = _difference(reps[i], got[i])
            _require(problem is None, f"two threads encoding at once: demonstration {i} on thread {t} "
                     f"differs from a serial encode: {problem}")
    prepared = sub.prepared
    serial = [sub.scores(r, prepared) for r in reps]
    for t, got in enumerate(_in_two_threads(lambda order: {i: sub.scores(reps[i], prepared)
                                                           for i in order}, len(reps))):
        for i in range(len(reps)):
            _require(_close(serial[i], got[i]), f"two threads scoring at once against one prepared "
                     f"index: case {i} on thread {t} scores {got[i]}, serially {serial[i]}")


def _check_store_round_trip(sub: _Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    layout = s.layout()
    for i, rep in enumerate(reps):
        try:
            back = loads_representation(dumps_representation(rep))
        except StoreError as exc:
            raise _Failed(f"demonstration {i}: the representation cache refuses it ({exc})") from None
        problem = _difference(rep, back) or check_layout(back, layout)
        _require(problem is None, f"demonstration {i} read back from the cache: {problem}")
    store = Store(None)
    try:
        store.put_many(s, [(c.id, c.digest(), r) for c, r in zip(cases, reps)])
        got = store.get_many(s, [(c.id, c.digest()) for c in cases])
    finally:
        store.close()
    for i, c in enumerate(cases):
        rep = got.get((c.id, c.digest()))
        _require(rep is not None, f"demonstration {i}: the cache does not give back what was stored")
        problem = _difference(reps[i], rep)
        _require(problem is None, f"demonstration {i} stored and read: {problem}")


def _alternatives(value: Any, metadata: Mapping[str, Any]) -> list[Any]:
    """Other values a parameter may take, from its field metadata or else its type."""
    if "choices" in metadata:
        return [c for c in metadata["choices"] if c != value]
    if isinstance(value, bool):
        return [not value]
    if isinstance(value, (list, tuple)):
        if not value:
            return []
        return [type(value)([v, *value[1:]]) for v in _alternatives(value[0], metadata)]
    if not isinstance(value, (int, float)):
        return []
    lo, hi = metadata.get("range", (-math.inf, math.inf))
    if isinstance(value, int):
        options = [value + 1, value - 1, value * 2, lo, hi]
    else:
        options = [value * 1.5 if value else 0.5, value / 2, (value + hi) / 2, (lo + value) / 2, lo, hi]
    out: list[Any] = []
    for v in options:
        if isinstance(v, float) and not math.isfinite(v):
            continue
        v = int(v) if isinstance(value, int) else float(v)
        if lo <= v <= hi and v != value and v not in out:
            out.append(v)
    return out


def _with(sub: _Subject, changes: Mapping[str, Any]) -> Strategy | None:
    try:
        return sub.rebuild({**sub.strategy.get_params(), **changes})
    except (ConfigError, ValueError, TypeError):
        return None


def _check_score_params_keep_encode(sub: _Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    params = s.get_params()
    meta = ({f.name: f.metadata for f in dataclasses.fields(s)}   # type: ignore[arg-type]
            if dataclasses.is_dataclass(s) else {})
    changed: dict[str, tuple[Strategy, Any]] = {}
    for key in s.score_params:
        for value in _alternatives(params[key], meta.get(key, {})):
            other = _with(sub, {key: value})
            if other is not None and other.get_params()[key] != params[key]:
                changed[key] = (other, value)
                break
    if not changed:
        return

    def same(other: Strategy) -> str | None:
        if dict(other.layout()) != dict(s.layout()):
            return "the layout changes"
        return _difference(reps[0], other.encode(cases[0]))

    together = _with(sub, {k: v for k, (_, v) in changed.items()})
    if together is not None and same(together) is None:
        return           # all changed at once, and encode is the same: each keeps it too
    for key, (other, value) in changed.items():
        problem = same(other)
        _require(problem is None, f"score parameter {key!r} = {value!r} (not {params[key]!r}) changes "
                 f"what encode gives: {problem}; a score parameter may only change comparisons")
    if together is not None:
        raise _Failed(f"score parameters {sorted(changed)} changed together change what encode "
                      f"gives: {same(together)}")


def _check_scores_finite(sub: _Subject) -> None:
    reps, prepared = sub.reps, sub.prepared
    for i, rep in enumerate(reps):
        scores = sub.scores(rep, prepared)
        _require(scores.shape == (len(reps),),
                 f"case {i} against {len(reps)} cases gives scores of shape {scores.shape}")
        bad = int((~np.isfinite(scores)).sum())
        _require(not bad, f"case {i}: {bad} of {len(reps)} scores are NaN or infinite: {scores}")
        _require(_close(scores, sub.scores(rep, prepared)), f"case {i} scored twice differs")


def _check_self_most_similar(sub: _Subject) -> None:
    reps, prepared = sub.reps, sub.prepared
    for i, rep in enumerate(reps):
        scores = sub.scores(rep, prepared)
        best = float(scores.max())
        _require(scores[i] >= best - 1e-9 * max(1.0, abs(best)),
                 f"case {i} scores {scores[i]!r} against itself, {best!r} against case "
                 f"{int(scores.argmax())} (higher must mean more similar)")


def _check_incremental_equals_full(sub: _Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    digests = [c.digest() for c in cases]
    n = len(cases)
    index = StrategyIndex(s)
    fetch = lambda rows: [reps[i] for i in rows]  # noqa: E731
    for upto in sorted({max(1, n - 2), n - 1, n}):          # cases retained one after the other
        index.update(digests[:upto], fetch)
    full = sub.prepared
    for i in range(n):
        grown = index.scores(reps[i], digests, fetch)
        whole = sub.scores(reps[i], full)
        _require(_close(grown, whole), f"case {i}: scores over an index grown by retained cases "
                 f"{grown} differ from those over one prepared whole {whole}"
                 + (" (decomposable is true: is it?)" if s.decomposable else ""))
    keep = [i for i in range(n) if i != 1]                  # case 1 removed
    fetch_kept = lambda rows: [reps[keep[i]] for i in rows]  # noqa: E731
    shrunk = index.scores(reps[0], [digests[i] for i in keep], fetch_kept)
    whole = sub.scores(reps[0], s.prepare([reps[i] for i in keep]))
    _require(_close(shrunk, whole), f"with case 1 removed, the index's scores {shrunk} differ from "
             f"those of one prepared without it {whole}")


def _check_saved_index_round_trip(sub: _Subject) -> None:
    s, cases, reps, prepared = sub.strategy, sub.cases, sub.reps, sub.prepared
    before = [sub.scores(r, prepared) for r in reps]
    try:
        arrays = _save_arrays(s, prepared)
    except (TypeError, ValueError) as exc:
        raise _Failed(f"its prepared index cannot be saved ({exc}): list its dataclasses in "
                      "prepared_types, or implement save_prepared/load_prepared") from None
    bad = [k for k, v in arrays.items() if not isinstance(v, np.ndarray) or v.dtype.hasobject]
    _require(not bad, f"the saved index holds {bad[:1]}, not a numeric numpy array")
    with tempfile.TemporaryDirectory(prefix="vcbr-check-") as folder:
        path = Path(folder) / "index.npz"
        np.savez(path, **arrays)
        loaded = _load_arrays(s, map_npz(path))
        for i, rep in enumerate(reps):
            after = sub.scores(rep, loaded)
            _require(_close(before[i], after), f"case {i}: scores against the saved index loaded "
                     f"back {after} differ from those against it before {before[i]}")
        digests = [c.digest() for c in cases]
        StrategyIndex(s, folder).update(digests, lambda rows: [reps[i] for i in rows])

        def refuse(rows: Sequence[int]) -> list[Representation]:
            raise _Failed("a memory opened again prepares the index instead of loading it")

        again = StrategyIndex(s, folder)
        again.update(digests, refuse)
        _require(again.loaded_from_disk, "the index saved beside the cache is not loaded back")
        for i, rep in enumerate(reps):
            after = again.scores(rep, digests, refuse)
            _require(_close(before[i], after), f"case {i}: scores of the index loaded from "
                     f"{INDEX_DIR}/ {after} differ from those before {before[i]}")


def _check_empty_library(sub: _Subject) -> None:
    s, reps = sub.strategy, sub.reps
    prepared = s.prepare([])
    scores = sub.scores(reps[0], prepared)
    _require(scores.shape == (0,), f"against prepare([]) similarity gives shape {scores.shape}, not (0,)")


def _check_diagnostics_and_figures(sub: _Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    for i in (0, 1):
        notes = s.diagnose(reps[i])
        _require(isinstance(notes, list) and all(isinstance(n, str) for n in notes),
                 f"diagnose must give a list of strings, not {notes!r}")
    figures = s.explain(reps[0], reps[1], cases[0], cases[1])
    _require(isinstance(figures, list), f"explain must give a list of Figure, not {type(figures).__name__}")
    for fig in figures:
        _require(isinstance(fig, Figure), f"explain gives a {type(fig).__name__}, not a Figure")
        _require(isinstance(fig.name, str) and fig.name.endswith(".png") and "/" not in fig.name,
                 f"figure name {fig.name!r} must be a .png file name")
        _require(isinstance(fig.caption, str) and fig.caption, f"figure {fig.name}: no caption")
        img = fig.image
        _require(isinstance(img, np.ndarray) and img.dtype == np.uint8 and img.ndim == 3
                 and img.shape[2] == 3 and img.size, f"figure {fig.name}: the image must be a BGR "
                 f"uint8 H x W x 3 array, not {getattr(img, 'dtype', type(img))} {getattr(img, 'shape', '')}")
        _require(isinstance(fig.counts, dict) and all(isinstance(k, str) and isinstance(v, (int, np.integer))
                                                      for k, v in fig.counts.items()),
                 f"figure {fig.name}: counts must map names to integers, not {fig.counts!r}")
    names = [f.name for f in figures]
    _require(len(set(names)) == len(names), f"figure names repeat: {names}")


def _check_stale_blob_recomputed(sub: _Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    case = cases[0]
    key = (case.id, case.digest())
    wrong = {"not-" + k: v for k, v in reps[0].items()}
    store = Store(None)
    try:
        store.put_many(s, [(key[0], key[1], wrong)])
        _require(key not in store.get_many(s, [key]), "a cached blob of another layout is used: "
                 "its declared layout does not tell it apart")
        if not registered(s):
            return
        memory = CaseMemory.from_cases(cases[:2], Config.from_dict({"strategies": {s.name: s.get_params()}}))
        mine = memory.strategies[s.name]
        memory.store.put_many(mine, [(key[0], key[1], wrong), (cases[1].id, cases[1].digest(), reps[1])])
        rep = memory.representations(s.name)[0]
        problem = check_layout(rep, s.layout()) or _difference(reps[0], rep)
        _require(problem is None, f"a memory reading a cached blob of another layout gives {problem}")
    finally:
        store.close()


_RUN: dict[str, Callable[[_Subject], None]] = {name: globals()[f"_check_{name}"] for name in CHECKS}


# -- running them -------------------------------------------------------------------------------
def _run(sub: _Subject, name: str) -> float:
    start = time.perf_counter()
    try:
        _RUN[name](sub)
    except _Failed as exc:
        raise ConformanceError(name, sub.label, str(exc)) from None
    except ConformanceError:
        raise
    except Exception as exc:  # noqa: BLE001 - whatever the strategy raised is the failure
        raise ConformanceError(name, sub.label, f"raised {type(exc).__name__}: {exc}") from exc
    return time.perf_counter() - start


def check_strategy(strategy: Strategy, demonstrations: Sequence[Demonstration] | None = None,
                   skip: Iterable[str] = ()) -> dict[str, float]:
    """Run every check of ``CHECKS`` (but those in ``skip``) on ``strategy``, an instance; raise
    ``ConformanceError`` naming the first that fails and the strategy. ``demonstrations``: two or
    more to check with (``synthetic_cases()`` when None; a plain ``Demonstration`` becomes a case
    of label ``demo``). Returns the seconds each check took."""
    skip = set(skip)
    unknown = sorted(skip - set(CHECKS))
    if unknown:
        raise ValueError(f"check_strategy: no check {unknown[0]!r}; the checks: {', '.join(CHECKS)}")
    sub = _Subject(strategy, demonstrations)
    return {name: _run(sub, name) for name in CHECKS if name not in skip}


def parametrize_checks(strategy: Strategy, demonstrations: Sequence[Demonstration] | None = None
                       ) -> list[tuple[str, Callable[[], None]]]:
    """(check name, callable) for every check, in order, for one test per check (e.g.
    ``pytest.mark.parametrize``). The callables share the strategy's encodings, made at the
    first that needs them; each raises ``ConformanceError`` when its check fails."""
    sub = _Subject(strategy, demonstrations)

    def runner(name: str) -> Callable[[], None]:
        def run() -> None:
            _run(sub, name)
        run.__name__ = f"check_{name}"
        return run

    return [(name, runner(name)) for name in CHECKS]
