"""The checks of what a strategy declares: its members and optional hooks (``protocol``), its
parameters (``params_round_trip``, ``bad_parameter``, ``score_params_keep_encode``) and what it
says about a comparison (``diagnostics_and_figures``)."""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping

import numpy as np
import yaml

from cbr.config import Config
from cbr.errors import ConfigError
from cbr.protocols import Field, Figure, MemoryEstimated, Strategy, TypedPrepared, VariantIndexed
from cbr.registry import params_hash, registered
from cbr.segments import prepared_key

from .compare import difference
from .subject import Failed, Subject, require

MEMBERS = ("name", "version", "score_params", "decomposable", "get_params", "layout", "encode",
           "prepare", "similarity", "diagnose", "explain")


def check_protocol(sub: Subject) -> None:
    s = sub.strategy
    missing = [m for m in MEMBERS if not hasattr(s, m)]
    require(not missing, f"members missing: {', '.join(missing)} (cbr/protocols.py Strategy)")
    require(isinstance(s, Strategy), "it does not implement the Strategy protocol")
    require(isinstance(s.name, str) and s.name, f"name must be a non-empty string, not {s.name!r}")
    require(isinstance(s.version, str), f"version must be a string, not {s.version!r}")
    require(isinstance(s.decomposable, bool), f"decomposable must be a bool, not {s.decomposable!r}")
    require(isinstance(s.score_params, tuple) and all(isinstance(p, str) for p in s.score_params),
            f"score_params must be a tuple of parameter names, not {s.score_params!r}")
    params = s.get_params()
    require(isinstance(params, dict) and all(isinstance(k, str) for k in params),
            f"get_params must give a dict keyed by parameter name, not {params!r}")
    unknown = sorted(set(s.score_params) - set(params))
    require(not unknown, f"score_params {unknown} are not parameters (get_params)")
    layout = s.layout()
    require(isinstance(layout, Mapping) and layout and
            all(isinstance(k, str) and isinstance(v, Field) for k, v in layout.items()),
            f"layout must map field names to cbr.protocols.Field, not {layout!r}")
    for field_name, spec in layout.items():
        try:
            np.dtype(spec.dtype)
        except TypeError:
            raise Failed(f"layout field {field_name!r}: {spec.dtype!r} is not a numpy dtype") from None
    require(dict(s.layout()) == dict(layout), "layout() changes between calls")
    saves, loads = hasattr(s, "save_prepared"), hasattr(s, "load_prepared")
    require(saves == loads, "save_prepared and load_prepared come together (PersistentPrepared): "
            f"it has only {'save_prepared' if saves else 'load_prepared'}")
    if hasattr(s, "prepared_types"):
        require(isinstance(s, TypedPrepared) and isinstance(s.prepared_types, tuple) and
                all(isinstance(t, type) and dataclasses.is_dataclass(t) for t in s.prepared_types),
                f"prepared_types must be a tuple of dataclasses, not {s.prepared_types!r}")
    if hasattr(s, "index_variant"):
        require(isinstance(s, VariantIndexed), "index_variant must be a method (VariantIndexed)")
        for n in (0, 1, len(sub.cases), 10**6):
            v = s.index_variant(n)
            require(isinstance(v, str), f"index_variant({n}) must be a string, not {v!r}")
    if hasattr(s, "memory_estimate"):
        require(isinstance(s, MemoryEstimated), "memory_estimate must be a method (MemoryEstimated)")
        need = s.memory_estimate()
        require(isinstance(need, (int, np.integer)) and not isinstance(need, bool) and need >= 0,
                f"memory_estimate() must be a number of bytes >= 0, not {need!r}")


def check_params_round_trip(sub: Subject) -> None:
    s = sub.strategy
    params = s.get_params()
    try:
        text = yaml.safe_dump(params)
    except yaml.YAMLError as exc:
        raise Failed(f"get_params() cannot be written in a YAML config: {exc}") from None
    again = sub.rebuild(yaml.safe_load(text) or {})
    require(again.get_params() == params,
            f"rebuilt from get_params() (as a config would), its parameters are "
            f"{again.get_params()!r}, not {params!r}")
    require(params_hash(again) == params_hash(s) and prepared_key(again) == prepared_key(s),
            "rebuilt from get_params(), it has another parameter hash (the cache key)")
    require(dict(again.layout()) == dict(s.layout()), "rebuilt from get_params(), it declares another layout")


def check_bad_parameter(sub: Subject) -> None:
    s = sub.strategy
    try:
        sub.rebuild({**s.get_params(), "no_such_knob": 1})
    except ConfigError as exc:
        require("no_such_knob" in str(exc), f"the error for an unknown parameter does not name it: {exc}")
    else:
        raise Failed("an unknown parameter 'no_such_knob' is accepted")
    if registered(s):
        try:
            Config.from_dict({"strategies": {s.name: {"no_such_knob": 1}}})
        except ConfigError as exc:
            require("no_such_knob" in str(exc), f"a config's error does not name the parameter: {exc}")
        else:
            raise Failed("a config with an unknown parameter 'no_such_knob' is accepted")


def alternatives(value: Any, metadata: Mapping[str, Any]) -> list[Any]:
    """Other values a parameter may take, from its field metadata or else its type."""
    if "choices" in metadata:
        return [c for c in metadata["choices"] if c != value]
    if isinstance(value, bool):
        return [not value]
    if isinstance(value, (list, tuple)):
        if not value:
            return []
        return [type(value)([v, *value[1:]]) for v in alternatives(value[0], metadata)]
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


def with_params(sub: Subject, changes: Mapping[str, Any]) -> Strategy | None:
    try:
        return sub.rebuild({**sub.strategy.get_params(), **changes})
    except (ConfigError, ValueError, TypeError):
        return None


def check_score_params_keep_encode(sub: Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    params = s.get_params()
    meta = ({f.name: f.metadata for f in dataclasses.fields(s)}   # type: ignore[arg-type]
            if dataclasses.is_dataclass(s) else {})
    changed: dict[str, tuple[Strategy, Any]] = {}
    for key in s.score_params:
        for value in alternatives(params[key], meta.get(key, {})):
            other = with_params(sub, {key: value})
            if other is not None and other.get_params()[key] != params[key]:
                changed[key] = (other, value)
                break
    if not changed:
        return

    def same(other: Strategy) -> str | None:
        if dict(other.layout()) != dict(s.layout()):
            return "the layout changes"
        return difference(reps[0], other.encode(cases[0]))

    together = with_params(sub, {k: v for k, (_, v) in changed.items()})
    if together is not None and same(together) is None:
        return           # all changed at once, and encode is the same: each keeps it too
    for key, (other, value) in changed.items():
        problem = same(other)
        require(problem is None, f"score parameter {key!r} = {value!r} (not {params[key]!r}) changes "
                f"what encode gives: {problem}; a score parameter may only change comparisons")
    if together is not None:
        raise Failed(f"score parameters {sorted(changed)} changed together change what encode "
                     f"gives: {same(together)}")


def check_diagnostics_and_figures(sub: Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    for i in (0, 1):
        notes = s.diagnose(reps[i])
        require(isinstance(notes, list) and all(isinstance(n, str) for n in notes),
                f"diagnose must give a list of strings, not {notes!r}")
    figures = s.explain(reps[0], reps[1], cases[0], cases[1])
    require(isinstance(figures, list), f"explain must give a list of Figure, not {type(figures).__name__}")
    for fig in figures:
        require(isinstance(fig, Figure), f"explain gives a {type(fig).__name__}, not a Figure")
        require(isinstance(fig.name, str) and fig.name.endswith(".png") and "/" not in fig.name,
                f"figure name {fig.name!r} must be a .png file name")
        require(isinstance(fig.caption, str) and fig.caption, f"figure {fig.name}: no caption")
        img = fig.image
        require(isinstance(img, np.ndarray) and img.dtype == np.uint8 and img.ndim == 3
                and img.shape[2] == 3 and img.size, f"figure {fig.name}: the image must be a BGR "
                f"uint8 H x W x 3 array, not {getattr(img, 'dtype', type(img))} {getattr(img, 'shape', '')}")
        require(isinstance(fig.counts, dict) and all(isinstance(k, str) and isinstance(v, (int, np.integer))
                                                     for k, v in fig.counts.items()),
                f"figure {fig.name}: counts must map names to integers, not {fig.counts!r}")
    names = [f.name for f in figures]
    require(len(set(names)) == len(names), f"figure names repeat: {names}")
