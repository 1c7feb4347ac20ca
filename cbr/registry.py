"""The registry: finds plugins by name through entry points, builds them from parameters.

Every plugin, built-in or third-party, registers under an entry-point group; the core names
none of them. visual-cbr's own are declared in its pyproject.toml, a third-party package adds
its own the same way::

    [project.entry-points."visual_cbr.strategies"]
    my-strategy = "my_package.module:MyStrategy"

Groups: ``visual_cbr.strategies`` (``Strategy``), ``visual_cbr.selectors`` (``SelectorFactory``),
``visual_cbr.reusers`` (``Reuser``); see cbr/protocols.py.

A plugin states each parameter's allowed values once, beside the parameter, as dataclass field
metadata (``ranged`` and ``choice`` below); ``build`` checks them and ``parameter_table`` prints
them (docs/configuration.md is generated from it). A plugin may also estimate the memory its
parameters need (``memory_estimate()``, bytes; ``MemoryEstimated`` in cbr/protocols.py): above
``memory_budget()`` it is refused.

>>> isinstance(available(STRATEGIES), dict)
True
>>> from dataclasses import dataclass
>>> @dataclass
... class Blur:
...     radius: int = ranged(3, 1, 64)
>>> build(Blur, {"radius": 0}, "strategy blur")
Traceback (most recent call last):
...
cbr.errors.ConfigError: strategy blur: parameter 'radius' = 0 is outside the allowed range [1, 64]
>>> blur = Blur(radius=5)                  # an instance built in Python: checked, kept as it is
>>> build(blur, None, "strategy blur") is blur
True
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
from importlib.metadata import EntryPoint, entry_points
from typing import Any, Mapping, Sequence

from cbr.errors import ConfigError
from cbr.protocols import Encoder, Reuser, Strategy, memory_estimate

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


def build(cls: Any, params: Mapping[str, Any] | None, where: str) -> Any:
    """``cls(**params)`` for a dataclass plugin, every key and YAML value type checked first.

    ``cls`` may also be a plugin instance built in Python: it is checked as one built here is
    (its dataclass fields against their allowed values, its memory estimate) and returned as it
    is; it brings its own parameters, so ``params`` must be empty."""
    if not isinstance(cls, type):
        if params:
            raise ConfigError(f"{where}: an instance brings its own parameters; "
                              f"pass none beside it (got {sorted(params)})")
        if dataclasses.is_dataclass(cls):
            check_params(cls, where)
            for f in dataclasses.fields(cls):
                if f.init and not f.metadata and _non_finite(getattr(cls, f.name)):
                    raise ConfigError(f"{where}: parameter {f.name!r} = {getattr(cls, f.name)!r} "
                                      "must be finite")
        _check_memory(cls, where)
        return cls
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
            if fields[key].metadata:
                check_value(where, key, params[key], fields[key].metadata)
            elif _non_finite(params[key]):
                raise ConfigError(f"{where}: parameter {key!r} = {params[key]!r} must be finite")
    try:
        obj = cls(**params)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{where}: {exc}") from None
    _check_memory(obj, where)
    return obj


def _check_memory(obj: Any, where: str) -> None:
    need = memory_estimate(obj)           # the optional MemoryEstimated hook
    if need is not None:
        budget = memory_budget()
        if need > budget:
            raise ConfigError(f"{where}: these parameters need about {need / 2**30:.1f} GiB of memory, "
                              f"more than the budget of {budget / 2**30:.1f} GiB "
                              f"(set {BUDGET_ENV} to raise it)")


# -- parameter metadata: allowed values stated once, beside the parameter -----------------------
BUDGET_ENV = "VCBR_MEMORY_BUDGET_MB"
DEFAULT_BUDGET_MB = 2048


def memory_budget() -> int:
    """Bytes a plugin's parameters may need: ``$VCBR_MEMORY_BUDGET_MB`` MiB, default 2048."""
    raw = os.environ.get(BUDGET_ENV, "")
    try:
        mb = float(raw) if raw else DEFAULT_BUDGET_MB
    except ValueError:
        raise ConfigError(f"{BUDGET_ENV}={raw!r} must be a number of MiB") from None
    if not math.isfinite(mb) or mb <= 0:
        raise ConfigError(f"{BUDGET_ENV}={raw!r} must be a positive number of MiB")
    return int(mb * 2**20)


def ranged(default: Any, lo: float, hi: float, length: tuple[int, int] | None = None) -> Any:
    """A numeric parameter (or a list of numbers, each checked; ``length`` bounds the list) whose
    values must lie in [lo, hi]. Integer bounds make list items integers; NaN and Inf never pass."""
    meta: dict[str, Any] = {"range": (lo, hi)}
    if length is not None:
        meta["length"] = length
    if isinstance(default, list):
        return dataclasses.field(default_factory=lambda: list(default), metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def choice(default: str, options: Sequence[str]) -> Any:
    """A string parameter that must be one of ``options``."""
    return dataclasses.field(default=default, metadata={"choices": tuple(options)})


def check_value(where: str, key: str, value: Any, metadata: Mapping[str, Any]) -> None:
    """Raise ConfigError unless ``value`` is allowed by a field's ``range``/``length``/``choices``."""
    name = f"{where}: parameter {key!r}"
    if "choices" in metadata and value not in metadata["choices"]:
        raise ConfigError(f"{name} must be one of {', '.join(metadata['choices'])}, not {value!r}")
    if "range" not in metadata:
        return
    lo, hi = metadata["range"]
    items = value if isinstance(value, (list, tuple)) else [value]
    if isinstance(value, (list, tuple)):
        n_lo, n_hi = metadata.get("length", (0, 64))
        if not n_lo <= len(value) <= n_hi:
            size = f"{n_lo}" if n_lo == n_hi else f"{n_lo} to {n_hi}"
            raise ConfigError(f"{name} = {value!r} must have {size} items")
    integral = isinstance(lo, int) and isinstance(hi, int)
    for v in items:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or \
                (integral and isinstance(v, float) and isinstance(value, (list, tuple))):
            kind = "integers" if integral else "numbers"
            raise ConfigError(f"{name} = {value!r} must hold {kind} in [{lo}, {hi}]")
        if not (math.isfinite(v) and lo <= v <= hi):
            raise ConfigError(f"{name} = {value!r} is outside the allowed range [{lo}, {hi}]")


def check_params(obj: Any, where: str | None = None) -> None:
    """Check every field of a dataclass plugin instance against its metadata (``__post_init__``
    calls it, so a plugin built in Python is checked like one built from a config)."""
    where = where or type(obj).__name__
    for f in dataclasses.fields(obj):
        if f.init and f.metadata:
            check_value(where, f.name, getattr(obj, f.name), f.metadata)


def allowed(f: dataclasses.Field) -> str:
    """The allowed values of a field, as the docs show them (``metadata["allowed"]``: in words,
    for a value no range or list of choices describes)."""
    if "allowed" in f.metadata:
        return str(f.metadata["allowed"])
    if "choices" in f.metadata:
        return " \\| ".join(f"`{c}`" for c in f.metadata["choices"])
    if "range" in f.metadata:
        lo, hi = f.metadata["range"]
        out = f"[{lo}, {hi}]"
        if "length" in f.metadata:
            n_lo, n_hi = f.metadata["length"]
            out = f"{n_lo if n_lo == n_hi else f'{n_lo}-{n_hi}'} items, each in {out}"
        return out
    return "see the plugin's page"


def parameter_table(cls: type) -> str:
    """A Markdown table of a dataclass plugin's parameters: name, default, allowed values."""
    defaults = cls()
    rows = ["| parameter | default | allowed |", "|---|---|---|"]
    for f in dataclasses.fields(cls):
        if f.init and f.repr:
            default = getattr(defaults, f.name)
            ok = "`true` \\| `false`" if isinstance(default, bool) else allowed(f)
            rows.append(f"| `{f.name}` | `{json.dumps(default)}` | {ok} |")
    return "\n".join(rows)


def make(group: str, name: str, params: Mapping[str, Any] | None, protocol: type) -> Any:
    """Build the plugin ``name`` of ``group`` from a parameter mapping (every key and type
    checked) and check that it implements ``protocol``."""
    what = f"{_WHAT.get(group, group)} {name}"
    obj = build(plugin(group, name), params, what)
    if not isinstance(obj, protocol):
        raise ConfigError(f"{what}: {type(obj).__name__} does not implement the "
                          f"{protocol.__name__} protocol (cbr/protocols.py)")
    return obj


def make_strategy(name: str | type | Strategy, params: Mapping[str, Any] | None = None) -> Strategy:
    """Build a strategy from its registered name and a parameter mapping, checking every key and
    type. ``name`` may also be a strategy class (built from ``params`` the same way, registered
    or not) or a strategy instance built in Python (checked as ``build`` checks one, and
    returned itself; no ``params``)."""
    if name is None or isinstance(name, (str, int, float)):   # a name (a YAML key may be a number)
        return make(STRATEGIES, name, params, Strategy)   # type: ignore[arg-type]
    what = f"strategy {getattr(name, 'name', '') or getattr(name, '__name__', '?')}"
    obj = build(name, params, what)
    if not isinstance(obj, Strategy):
        raise ConfigError(f"{what}: {type(obj).__name__} does not implement the Strategy "
                          "protocol (cbr/protocols.py)")
    return obj


def registered(obj: Any, group: str = STRATEGIES) -> bool:
    """Whether ``obj``'s class is the plugin registered under ``obj.name`` in ``group``: then a
    config (and a worker process, cbr/encoding.py) can rebuild it from its name and
    ``get_params()``; a plugin built in Python from an unregistered class can only run here."""
    ep = available(group).get(getattr(obj, "name", None))   # type: ignore[arg-type]
    if ep is None:
        return False
    try:
        return ep.load() is type(obj)
    except Exception:  # noqa: BLE001 - a broken entry point is not this plugin's
        return False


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


def _non_finite(value: Any, depth: int = 0) -> bool:
    """Whether a parameter value holds NaN or Inf anywhere (lists and mappings looked into)."""
    if isinstance(value, float):
        return not math.isfinite(value)
    if depth < 8 and isinstance(value, (list, tuple)):
        return any(_non_finite(v, depth + 1) for v in value)
    if depth < 8 and isinstance(value, dict):
        return any(_non_finite(v, depth + 1) for v in value.values())
    return False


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
