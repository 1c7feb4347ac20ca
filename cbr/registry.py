"""The strategy plugin interface and the registry that finds strategies by name.

A strategy is a small object with explicit parameters (scikit-learn style) that turns a
demonstration into a *representation* (a mapping of names to numpy arrays, stored without
pickle) and scores one target representation against many case representations at once.

Built-in strategies register here by name; a third-party package registers its own through the
entry-point group ``visual_cbr.strategies``::

    [project.entry-points."visual_cbr.strategies"]
    my-strategy = "my_package.module:MyStrategy"
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import io
import json
from importlib.metadata import entry_points
from typing import Any, ClassVar, Mapping, Protocol, Sequence, runtime_checkable

import numpy as np

from cbr.case import Demonstration, VCBRError

Representation = dict[str, np.ndarray]
ENTRY_POINT_GROUP = "visual_cbr.strategies"

BUILTINS: dict[str, str] = {
    "fractal": "strategies.fractal:FractalStrategy",
    "sift-matching": "strategies.sift_matching:SiftMatchingStrategy",
    "sift-transformation": "strategies.sift_transformation:SiftTransformationStrategy",
}


@runtime_checkable
class Strategy(Protocol):
    """What every retrieval strategy provides.

    ``similarity`` takes the object returned by ``prepare`` (an index over many case
    representations, built once and reused for every target) and returns one score per case,
    higher = more similar.
    """

    name: ClassVar[str]
    version: ClassVar[str]

    def get_params(self) -> dict[str, Any]: ...

    def encode(self, demonstration: Demonstration) -> Representation: ...

    def prepare(self, case_reprs: Sequence[Representation]) -> Any: ...

    def similarity(self, target_repr: Representation, prepared: Any) -> np.ndarray: ...


class StrategyBase:
    """Convenience base for dataclass strategies: parameters are the dataclass fields.

    ``prepare`` defaults to keeping the list; override it to build an index.
    """

    name: ClassVar[str] = ""
    version: ClassVar[str] = "1"
    #: parameters that only change how representations are compared, not what ``encode``
    #: produces: changing them keeps the cached representations
    score_params: ClassVar[tuple[str, ...]] = ()

    def get_params(self) -> dict[str, Any]:
        return dataclasses.asdict(self)  # type: ignore[call-overload]

    def prepare(self, case_reprs: Sequence[Representation]) -> Any:
        return list(case_reprs)


def params_hash(strategy: Strategy) -> str:
    """Hash of name, code version and the parameters that shape ``encode``'s output: the cache
    key part that a change invalidates (``score_params`` are left out)."""
    skip = set(getattr(strategy, "score_params", ()))
    params = {k: v for k, v in strategy.get_params().items() if k not in skip}
    blob = json.dumps({"name": strategy.name, "version": getattr(strategy, "version", "1"),
                       "params": params}, sort_keys=True, default=str)
    return hashlib.sha1(blob.encode()).hexdigest()[:16]


def dumps_representation(rep: Mapping[str, np.ndarray]) -> bytes:
    """Serialise a representation as an .npz archive (numeric arrays only, never pickle)."""
    buf = io.BytesIO()
    arrays = {}
    for key, arr in rep.items():
        a = np.asarray(arr)
        if a.dtype == object:
            raise VCBRError(f"representation field {key!r} is an object array; use numeric arrays")
        arrays[key] = a
    np.savez(buf, **arrays)
    return buf.getvalue()


def loads_representation(blob: bytes) -> Representation:
    """Inverse of ``dumps_representation``; refuses pickled content."""
    try:
        with np.load(io.BytesIO(blob), allow_pickle=False) as npz:
            return {k: npz[k] for k in npz.files}
    except (ValueError, OSError, EOFError) as exc:
        raise VCBRError(f"corrupt cached representation: {exc}") from None


def _load_target(spec: str) -> type:
    module, _, attr = spec.partition(":")
    return getattr(importlib.import_module(module), attr)


def available() -> dict[str, Any]:
    """Every known strategy: name -> import spec (built-in) or entry point (third-party)."""
    found: dict[str, Any] = dict(BUILTINS)
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        found.setdefault(ep.name, ep)
    return found


def strategy_class(name: str) -> type:
    known = available()
    if name not in known:
        raise VCBRError(f"unknown strategy {name!r}; valid: {', '.join(sorted(known))}")
    spec = known[name]
    return _load_target(spec) if isinstance(spec, str) else spec.load()


def make_strategy(name: str, params: Mapping[str, Any] | None = None) -> Strategy:
    """Build a strategy from its name and a parameter mapping, checking every key and type."""
    cls = strategy_class(name)
    params = dict(params or {})
    if dataclasses.is_dataclass(cls):
        fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
        unknown = set(params) - set(fields)
        if unknown:
            raise VCBRError(f"strategy {name}: unknown parameter(s) {sorted(unknown)}; "
                            f"valid: {', '.join(sorted(fields))}")
        defaults = cls()
        for key, value in params.items():
            if fields[key].type not in ("Any", Any):  # Any: the strategy checks it itself
                params[key] = _coerce(name, key, value, getattr(defaults, key))
    try:
        strategy = cls(**params)
    except (TypeError, ValueError) as exc:
        raise VCBRError(f"strategy {name}: {exc}") from None
    if not isinstance(strategy, Strategy):
        raise VCBRError(f"strategy {name}: {cls.__name__} does not implement the Strategy protocol")
    return strategy


def _coerce(strategy: str, key: str, value: Any, default: Any) -> Any:
    """Check a YAML value against the type of the parameter's default."""
    where = f"strategy {strategy}: parameter {key!r}"
    if default is None:
        return value
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise VCBRError(f"{where} must be true or false, not {value!r}")
    elif isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise VCBRError(f"{where} must be an integer, not {value!r}")
    elif isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise VCBRError(f"{where} must be a number, not {value!r}")
        value = float(value)
    elif isinstance(default, str):
        if not isinstance(value, str):
            raise VCBRError(f"{where} must be a string, not {value!r}")
    elif isinstance(default, (list, tuple)):
        if not isinstance(value, (list, tuple)):
            raise VCBRError(f"{where} must be a list, not {value!r}")
        value = type(default)(value)
    return value
