"""YAML configuration: which strategies run with which parameters, how scores combine, which
selector and reuse step the memory is handed.

Every key is checked: an unknown key, plugin or parameter is an error that lists the valid
choices. ``yaml.safe_load`` only. See docs/configuration.md for every key. The shipped configs
(``default``, the ensembles, the evaluation protocols, the selector model) are package data of
the ``configs`` package, read through ``importlib.resources``, so an installed wheel finds them.

>>> Config.default().combine.method in ("single", "weighted", "rrf", "selector")
True
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from importlib.resources import files
from pathlib import Path
from typing import Any, Mapping

import yaml

from cbr.errors import ConfigError
from cbr.files import read_file
from cbr.novelty import AbstainSpec
from cbr.pipeline import Pipeline
from cbr.protocols import Reuser, Strategy
from cbr.registry import (SELECTORS, STRATEGIES, available, make_reuser, make_strategy, plugin,
                          registered)

COMBINE_METHODS = ("single", "weighted", "rrf", "selector")
NORMALISATIONS = ("minmax", "rank", "zscore")
MAX_CONFIG_BYTES = 1 << 20


def shipped(*parts: str) -> Path:
    """A file shipped in the ``configs`` package (e.g. ``shipped("protocols", "loo.yaml")``)."""
    return Path(str(files("cbr.configs").joinpath(*parts)))


def read_yaml(path: Path, what: str) -> Any:
    """``yaml.safe_load`` of a file, with one-line errors naming it."""
    if not os.path.exists(path) or os.path.isdir(path):
        raise ConfigError(f"{what} not found: {path}")
    if path.is_file() and path.stat().st_size > MAX_CONFIG_BYTES:
        raise ConfigError(f"{path}: a {what} of {path.stat().st_size} bytes is too large "
                          f"({MAX_CONFIG_BYTES} at most)")
    try:   # a regular file only, read bounded (a FIFO or a device is refused: cbr/files.py)
        return yaml.safe_load(read_file(path, MAX_CONFIG_BYTES, what, ConfigError).decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML: {str(exc).splitlines()[0]}") from None
    except RecursionError:
        raise ConfigError(f"{path}: nested too deeply to be a {what}") from None
    except ValueError as exc:      # PyYAML's int() of a number of more than 4300 digits
        raise ConfigError(f"{path}: not valid YAML: {str(exc).splitlines()[0][:120]}") from None


def finite_number(value: Any) -> bool:
    """An int or float (not a bool) that is neither NaN nor infinite."""
    return not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value)


def _check_keys(where: str, got: Mapping[str, Any], valid: set[str]) -> None:
    unknown = set(got) - valid
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {sorted(unknown)}; valid: {', '.join(sorted(valid))}")


@dataclass(frozen=True)
class CombineSpec:
    """How per-strategy scores become one score per candidate.

    - ``single``: the one strategy named by ``strategy`` decides.
    - ``weighted``: scores normalised over the candidates (``normalise``) then weighted-summed.
    - ``rrf``: reciprocal-rank fusion, sum of w / (rrf_k + rank).
    - ``selector``: the meta-selector gives per-target weights (see docs/meta.md).
    """

    method: str = "weighted"
    strategy: str | None = None
    weights: dict[str, float] = field(default_factory=dict)
    normalise: str = "minmax"
    rrf_k: float = 10.0


@dataclass(frozen=True)
class Config:
    """A parsed configuration. ``Config.load(path)``, ``Config.from_dict(doc)``, ``Config.default()``."""

    strategies: dict[str, dict[str, Any]]
    combine: CombineSpec = CombineSpec()
    selector: dict[str, Any] = field(default_factory=dict)
    reuse: dict[str, Any] = field(default_factory=dict)
    source: str | None = None      # the file it was read from; relative paths start there
    abstain: AbstainSpec | None = None   # when to answer "abstained" (cbr/novelty.py); None: never
    pipeline: Pipeline | None = None     # staged retrieval (cbr/pipeline.py); None: one stage
    #: strategies handed over as instances built in Python (``build`` returns them themselves)
    instances: dict[str, Strategy] = field(default_factory=dict, compare=False, repr=False)

    @classmethod
    def default(cls) -> "Config":
        """``configs/default.yaml`` as shipped with the package."""
        return cls.load(shipped("default.yaml"))

    @property
    def base_dir(self) -> str | None:
        return str(Path(self.source).parent) if self.source else None

    @classmethod
    def load(cls, path: str | Path) -> "Config":
        path = Path(path)
        return cls.from_dict(read_yaml(path, "config file"), source=str(path))

    @classmethod
    def from_dict(cls, doc: Any, source: str | None = None) -> "Config":
        where = source or "config"
        if not isinstance(doc, dict):
            raise ConfigError(f"{where}: a config must be a mapping")
        _check_keys(where, doc, {"strategies", "combine", "selector", "reuse", "abstain", "pipeline"})
        strategies, instances = _instances(doc.get("strategies"), where)
        if not isinstance(strategies, dict) or not strategies:
            raise ConfigError(f"{where}: 'strategies' must map at least one strategy name to its "
                              f"parameters; valid names: {', '.join(sorted(available(STRATEGIES)))}")
        parsed: dict[str, dict[str, Any]] = {}
        for name, params in strategies.items():
            params = {} if params is None else params
            if not isinstance(params, dict):
                raise ConfigError(f"{where}: strategies.{name}: parameters must be a mapping")
            try:   # validates the name (or the instance) and every parameter
                make_strategy(instances[name]) if name in instances else make_strategy(name, params)
            except ConfigError as exc:
                raise ConfigError(f"{where}: {exc}") from None
            parsed[name] = dict(params)
        pipeline = None
        if doc.get("pipeline") is not None:
            pipeline = Pipeline.parse(doc["pipeline"], list(parsed), where)
            for key in ("combine", "selector"):
                if doc.get(key):
                    raise ConfigError(f"{where}: with a pipeline, scores are combined by its "
                                      f"combine stage; remove '{key}' (docs/configuration.md)")
        combine = _parse_combine(where, doc.get("combine") or {}, list(parsed))
        selector = doc.get("selector") or {}
        if not isinstance(selector, dict):
            raise ConfigError(f"{where}: 'selector' must be a mapping")
        if combine.method == "selector" and not selector:
            raise ConfigError(f"{where}: combine.method 'selector' needs a 'selector' section")
        if selector:
            plugin(SELECTORS, selector.get("kind")).validate(selector, list(parsed), where)
        reuse = doc.get("reuse") or {}
        if not isinstance(reuse, dict):
            raise ConfigError(f"{where}: 'reuse' must be a mapping with 'method' and its parameters")
        if reuse:
            make_reuser(reuse.get("method"), {k: v for k, v in reuse.items() if k != "method"})
        abstain = _parse_abstain(where, doc.get("abstain"), list(parsed))
        return cls(strategies=parsed, combine=combine, selector=dict(selector), reuse=dict(reuse),
                   source=source, abstain=abstain, pipeline=pipeline, instances=instances)

    def to_dict(self) -> dict[str, Any]:
        """A mapping ``from_dict`` reads back into an equal config (every default spelled out)."""
        doc: dict[str, Any] = {"strategies": {n: dict(p) for n, p in self.strategies.items()}}
        if self.pipeline is not None:
            doc["pipeline"] = self.pipeline.to_list()
        else:
            c = self.combine
            doc["combine"] = {"method": c.method, "weights": dict(c.weights),
                              "normalise": c.normalise, "rrf_k": c.rrf_k}
            if c.strategy is not None:
                doc["combine"]["strategy"] = c.strategy
        if self.selector:
            doc["selector"] = dict(self.selector)
        if self.reuse:
            doc["reuse"] = dict(self.reuse)
        if self.abstain is not None:
            doc["abstain"] = {"alpha": self.abstain.alpha, "strategies": list(self.abstain.strategies),
                              "min_similarity": dict(self.abstain.min_similarity),
                              "calibration_cases": self.abstain.calibration_cases}
        return doc

    def build(self) -> dict[str, Strategy]:
        """The strategy objects, in config order: fresh ones built from their names and
        parameters, and those handed over as instances themselves."""
        return {name: self.instances[name] if name in self.instances else make_strategy(name, params)
                for name, params in self.strategies.items()}

    def build_selector(self) -> Any:
        """The configured selector (``SelectorFactory.build``), or None."""
        if not self.selector:
            return None
        return plugin(SELECTORS, self.selector["kind"]).build(self.selector, list(self.strategies),
                                                              self.base_dir)

    def build_reuser(self) -> Reuser | None:
        """The configured reuse step, or None."""
        if not self.reuse:
            return None
        return make_reuser(self.reuse["method"], {k: v for k, v in self.reuse.items() if k != "method"})


def _instances(strategies: Any, where: str) -> tuple[Any, dict[str, Strategy]]:
    """``strategies`` as names and parameters, and the instances among them: a config built in
    Python may list strategy instances (``[FractalStrategy(levels=3), Mine()]``) or map names
    to them; each is named by its ``name`` and described by its ``get_params()`` (tests:
    tests/test_memory.py)."""
    if isinstance(strategies, (list, tuple)) and strategies and \
            not any(isinstance(obj, (str, dict, int, float)) or obj is None for obj in strategies):
        named = {}
        for obj in strategies:
            if isinstance(obj, (str, dict, type)) or not hasattr(obj, "get_params"):
                what = f"the class {obj.__name__}" if isinstance(obj, type) else type(obj).__name__
                raise ConfigError(f"{where}: a list of strategies holds strategy instances, not "
                                  f"{what}; map names to parameters instead")
            if getattr(obj, "name", None) in named:
                raise ConfigError(f"{where}: two strategies are named {obj.name!r}")
            named[getattr(obj, "name", None)] = obj
        strategies = named
    if not isinstance(strategies, dict):
        return strategies, {}
    instances = {n: s for n, s in strategies.items() if not isinstance(s, dict) and s is not None}
    for name, obj in instances.items():
        if isinstance(obj, type):
            raise ConfigError(f"{where}: strategies.{name}: {obj.__name__} is a class; pass an "
                              f"instance, {obj.__name__}(...)")
        if not hasattr(obj, "get_params"):
            raise ConfigError(f"{where}: strategies.{name}: parameters must be a mapping")
        if getattr(obj, "name", None) != name:
            raise ConfigError(f"{where}: strategies.{name}: the instance is named "
                              f"{getattr(obj, 'name', None)!r}; the cache keys it by that name")
        if name in available(STRATEGIES) and not registered(obj):
            raise ConfigError(f"{where}: strategies.{name}: {type(obj).__name__} is not the "
                              f"strategy registered as {name!r} but has its name, so it would "
                              "share (and spoil) that strategy's cache; give it a name of its own")
    return {n: (s.get_params() if n in instances else s) for n, s in strategies.items()}, instances


def _parse_abstain(source: str, doc: Any, names: list[str]) -> AbstainSpec | None:
    """``abstain: {alpha: 0.01, strategies: [...], min_similarity: {name: floor}}``; absent or
    ``false``: never abstain."""
    if doc is None or doc is False:
        return None
    if doc is True:
        doc = {}
    if not isinstance(doc, dict):
        raise ConfigError(f"{source}: 'abstain' must be a mapping (alpha, strategies, min_similarity)")
    _check_keys(f"{source}: abstain", doc, {"alpha", "strategies", "min_similarity", "calibration_cases"})
    alpha = doc.get("alpha", 0.01)
    if isinstance(alpha, bool) or not isinstance(alpha, (int, float)) or not 0 < alpha < 1:
        raise ConfigError(f"{source}: abstain.alpha must be a number between 0 and 1, not {alpha!r}")
    voters = doc.get("strategies") or []
    if not isinstance(voters, list) or not all(isinstance(v, str) for v in voters):
        raise ConfigError(f"{source}: abstain.strategies must be a list of strategy names")
    floors = doc.get("min_similarity") or {}
    if not isinstance(floors, dict):
        raise ConfigError(f"{source}: abstain.min_similarity must map strategy names to numbers")
    for key in list(voters) + list(floors):
        if key not in names:
            raise ConfigError(f"{source}: abstain: strategy {key!r} is not configured; "
                              f"configured: {', '.join(names)}")
    for key, v in floors.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ConfigError(f"{source}: abstain.min_similarity.{key} must be a number")
    limit = doc.get("calibration_cases", 1000)
    if isinstance(limit, bool) or not isinstance(limit, int) or limit < 1:
        raise ConfigError(f"{source}: abstain.calibration_cases must be a whole number of at least "
                          f"1, not {limit!r}")
    return AbstainSpec(float(alpha), tuple(voters), {k: float(v) for k, v in floors.items()}, limit)


def _parse_combine(source: str, doc: Any, names: list[str]) -> CombineSpec:
    if not isinstance(doc, dict):
        raise ConfigError(f"{source}: 'combine' must be a mapping")
    _check_keys(f"{source}: combine", doc, {"method", "strategy", "weights", "normalise", "rrf_k"})
    method = doc.get("method", "weighted" if len(names) > 1 else "single")
    if method not in COMBINE_METHODS:
        raise ConfigError(f"{source}: combine.method {method!r} is unknown; valid: {', '.join(COMBINE_METHODS)}")
    strategy = doc.get("strategy")
    if method == "single":
        strategy = strategy or names[0]
        if strategy not in names:
            raise ConfigError(f"{source}: combine.strategy {strategy!r} is not configured; "
                            f"configured: {', '.join(names)}")
    weights = doc.get("weights") or {}
    if not isinstance(weights, dict):
        raise ConfigError(f"{source}: combine.weights must map strategy names to numbers")
    for key, w in weights.items():
        if key not in names:
            raise ConfigError(f"{source}: combine.weights: {key!r} is not configured; "
                            f"configured: {', '.join(names)}")
        if not finite_number(w) or w < 0:
            raise ConfigError(f"{source}: combine.weights.{key} must be a finite number >= 0, not {w!r}")
    if weights and method in ("weighted", "rrf") and len(weights) == len(names) and \
            not any(weights.values()):
        raise ConfigError(f"{source}: combine.weights are all 0: every candidate would tie")
    normalise = doc.get("normalise", "minmax")
    if normalise not in NORMALISATIONS:
        raise ConfigError(f"{source}: combine.normalise {normalise!r} is unknown; "
                        f"valid: {', '.join(NORMALISATIONS)}")
    rrf_k = doc.get("rrf_k", 10.0)
    if not finite_number(rrf_k) or rrf_k <= 0:
        raise ConfigError(f"{source}: combine.rrf_k must be a finite number > 0, not {rrf_k!r}")
    return CombineSpec(method, strategy, {k: float(v) for k, v in weights.items()}, normalise,
                       float(rrf_k))
