"""The registry: finds plugins by name through entry points, builds them from parameters.

Every plugin, built-in or third-party, registers under an entry-point group; the core names
none of them. visual-cbr's own are declared in its pyproject.toml, a third-party package adds
its own the same way::

    [project.entry-points."visual_cbr.strategies"]
    my-strategy = "my_package.module:MyStrategy"

Groups: ``visual_cbr.strategies`` (``Strategy``), ``visual_cbr.selectors`` (``SelectorFactory``),
``visual_cbr.reusers`` (``Reuser``); see cbr/protocols.py.

>>> isinstance(available(STRATEGIES), dict)
True
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from importlib.metadata import EntryPoint, entry_points
from typing import Any, Mapping

from cbr.errors import ConfigError
from cbr.protocols import Encoder, Reuser, Strategy

STRATEGIES = "visual_cbr.strategies"
SELECTORS = "visual_cbr.selectors"
REUSERS = "visual_cbr.reusers"
_WHAT = {STRATEGIES: "strategy", SELECTORS: "selector kind", REUSERS: "reuse method"}


def available(group: str = STRATEGIES) -> dict[str, EntryPoint]:
    """Every registered plugin of a group: name -> entry point."""
    found: dict[str, EntryPoint] = {}
    for ep in entry_points(group=group):
        found.setdefault(ep.name, ep)
    return found


def plugin(group: str, name: Any) -> Any:
    """The object an entry point names (a class, usually)."""
    known = available(group)
    if not isinstance(name, str) or name not in known:
        valid = ", ".join(sorted(known)) or "none registered (is visual-cbr installed?)"
        raise ConfigError(f"unknown {_WHAT.get(group, group)} {name!r}; valid: {valid}")
    try:
        return known[name].load()
    except (ImportError, AttributeError) as exc:
        raise ConfigError(f"{_WHAT.get(group, group)} {name!r} cannot be loaded: {exc}") from None


def build(cls: type, params: Mapping[str, Any] | None, where: str) -> Any:
    """``cls(**params)`` for a dataclass plugin, every key and YAML value type checked first."""
    params = dict(params or {})
    if dataclasses.is_dataclass(cls):
        fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
        unknown = set(params) - set(fields)
        if unknown:
            raise ConfigError(f"{where}: unknown parameter(s) {sorted(unknown)}; "
                              f"valid: {', '.join(sorted(fields))}")
        defaults = cls()
        for key, value in params.items():
            if fields[key].type not in ("Any", Any):  # Any: the plugin checks it itself
                params[key] = _coerce(where, key, value, getattr(defaults, key))
    try:
        return cls(**params)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{where}: {exc}") from None


def make(group: str, name: str, params: Mapping[str, Any] | None, protocol: type) -> Any:
    """Build the plugin ``name`` of ``group`` from a parameter mapping (every key and type
    checked) and check that it implements ``protocol``."""
    what = f"{_WHAT.get(group, group)} {name}"
    obj = build(plugin(group, name), params, what)
    if not isinstance(obj, protocol):
        raise ConfigError(f"{what}: {type(obj).__name__} does not implement the "
                          f"{protocol.__name__} protocol (cbr/protocols.py)")
    return obj


def make_strategy(name: str, params: Mapping[str, Any] | None = None) -> Strategy:
    """Build a strategy from its name and a parameter mapping, checking every key and type."""
    return make(STRATEGIES, name, params, Strategy)


def make_reuser(name: str, params: Mapping[str, Any] | None = None) -> Reuser:
    return make(REUSERS, name, params, Reuser)


def params_hash(encoder: Encoder) -> str:
    """Hash of name, code version and the parameters that shape ``encode``'s output: the cache
    key part that a change invalidates (``score_params`` are left out)."""
    skip = set(getattr(encoder, "score_params", ()))
    params = {k: v for k, v in encoder.get_params().items() if k not in skip}
    blob = json.dumps({"name": encoder.name, "version": getattr(encoder, "version", "1"),
                       "params": params}, sort_keys=True, default=str)
    return hashlib.sha1(blob.encode()).hexdigest()[:16]


def _coerce(where: str, key: str, value: Any, default: Any) -> Any:
    """Check a YAML value against the type of the parameter's default."""
    where = f"{where}: parameter {key!r}"
    if default is None:
        return value
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ConfigError(f"{where} must be true or false, not {value!r}")
    elif isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where} must be an integer, not {value!r}")
    elif isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where} must be a number, not {value!r}")
        value = float(value)
    elif isinstance(default, str):
        if not isinstance(value, str):
            raise ConfigError(f"{where} must be a string, not {value!r}")
    elif isinstance(default, (list, tuple)):
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{where} must be a list, not {value!r}")
        value = type(default)(value)
    return value
