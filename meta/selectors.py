"""Selectors: per target, which strategy to trust (``pick``) or how much (``weights``).

Configured under ``selector:`` in a config (docs/meta.md)::

    selector:
      kind: rules                    # or: learned
      output: weights                # or: pick (one strategy gets weight 1)
      rules:                         # first rule whose every condition holds wins
        - name: hand-in-view
          when: {border_change: [0.3, null]}      # [low, high], null = unbounded
          weights: {fractal: 1.0, sift-transformation: 0.5, sift-matching: 0.2}
      default: {weights: {fractal: 1.0, sift-matching: 1.0, sift-transformation: 1.0}}

    selector: {kind: learned, model: models/selector.json, output: weights}
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from cbr.config import finite_number
from cbr.errors import ConfigError
from meta.ranking import ranking_names
from meta.signals import SIGNALS

MODEL_FORMAT = "visual-cbr/learned-selector"
MAX_MODEL_BYTES = 1 << 22


def validate_selector_spec(spec: Mapping[str, Any], strategies: Sequence[str], source: str) -> None:
    where = f"{source}: selector"
    kind = spec.get("kind")
    if kind not in ("rules", "learned"):
        raise ConfigError(f"{where}.kind must be rules or learned, not {kind!r}")
    valid = {"kind", "output", "rules", "default"} if kind == "rules" else {"kind", "output", "model", "power"}
    unknown = set(spec) - valid
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {sorted(unknown)}; valid: {', '.join(sorted(valid))}")
    if spec.get("output", "weights") not in ("weights", "pick"):
        raise ConfigError(f"{where}.output must be weights or pick")
    if kind == "rules":
        rules = spec.get("rules") or []
        if not isinstance(rules, list):
            raise ConfigError(f"{where}.rules must be a list")
        for i, rule in enumerate(rules):
            _check_rule(rule, f"{where}.rules[{i}]", strategies, needs_when=True)
        _check_rule(spec.get("default") or {"weights": {s: 1.0 for s in strategies}},
                    f"{where}.default", strategies, needs_when=False)
    elif not isinstance(spec.get("model"), str):
        raise ConfigError(f"{where}.model must be the path of a model file (vcbr meta fit)")
    power = spec.get("power", 1.0)
    if not finite_number(power) or not 0 < power <= 64:
        raise ConfigError(f"{where}.power must be a number in (0, 64], not {power!r}")


def _check_rule(rule: Any, where: str, strategies: Sequence[str], needs_when: bool) -> None:
    if not isinstance(rule, dict):
        raise ConfigError(f"{where} must be a mapping")
    unknown = set(rule) - {"name", "when", "use", "weights"}
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {sorted(unknown)}; valid: name, use, weights, when")
    when = rule.get("when", {})
    if needs_when and not when:
        raise ConfigError(f"{where}: a rule needs 'when' conditions")
    valid = list(SIGNALS) + ranking_names(strategies)
    for sig, bounds in (when or {}).items():
        if sig not in valid:
            raise ConfigError(f"{where}.when: unknown signal {sig!r}; valid: {', '.join(valid)}")
        if not (isinstance(bounds, list) and len(bounds) == 2 and
                all(b is None or finite_number(b) for b in bounds)):
            raise ConfigError(f"{where}.when.{sig} must be [low, high] of finite numbers "
                              "(null for unbounded)")
    if ("use" in rule) == ("weights" in rule):
        raise ConfigError(f"{where}: give exactly one of 'use' (a strategy) or 'weights'")
    weights = {rule["use"]: 1.0} if "use" in rule else rule["weights"]
    if not isinstance(weights, dict) or not weights:
        raise ConfigError(f"{where}.weights must map strategy names to numbers")
    for n, w in weights.items():
        if not isinstance(n, str) or n not in strategies:
            raise ConfigError(f"{where}: strategy {n!r} is not configured; configured: {', '.join(strategies)}")
        if not finite_number(w) or w < 0:
            raise ConfigError(f"{where}.weights.{n} must be a finite number >= 0, not {w!r}")


@dataclass
class Rule:
    name: str
    when: dict[str, tuple[float | None, float | None]]
    weights: dict[str, float]

    def matches(self, signals: Mapping[str, float]) -> bool:
        for sig, (lo, hi) in self.when.items():
            v = signals[sig]
            if (lo is not None and v < lo) or (hi is not None and v > hi):
                return False
        return True


@dataclass
class RulesSelector:
    """Thresholds on signals; the first rule that holds gives the weights."""

    rules: list[Rule]
    default: Rule
    strategies: list[str]
    output: str = "weights"

    @classmethod
    def from_spec(cls, spec: Mapping[str, Any], strategies: Sequence[str]) -> "RulesSelector":
        def rule(d: Mapping[str, Any], name: str) -> Rule:
            w = {d["use"]: 1.0} if "use" in d else {k: float(v) for k, v in d["weights"].items()}
            w = {s: w.get(s, 0.0) for s in strategies}
            when = {k: (v[0], v[1]) for k, v in (d.get("when") or {}).items()}
            return Rule(str(d.get("name", name)), when, w)

        rules = [rule(r, f"rule {i + 1}") for i, r in enumerate(spec.get("rules") or [])]
        default = rule(spec.get("default") or {"weights": {s: 1.0 for s in strategies}}, "default")
        return cls(rules, default, list(strategies), spec.get("output", "weights"))

    def choose(self, signals: Mapping[str, float]) -> Rule:
        return next((r for r in self.rules if r.matches(signals)), self.default)

    def weights_from_signals(self, signals: Mapping[str, float]) -> dict[str, float]:
        return _output(self.choose(signals).weights, self.output)


def _output(weights: Mapping[str, float], output: str) -> dict[str, float]:
    if output == "pick":
        best = max(weights, key=lambda k: weights[k])
        return {k: 1.0 if k == best else 0.0 for k in weights}
    return dict(weights)


def learned_features(strategies: Sequence[str]) -> list[str]:
    """What the learned selector reads: the image signals, then each strategy's ranking signals."""
    return list(SIGNALS) + ranking_names(strategies)


@dataclass
class LearnedSelector:
    """Per strategy, a logistic model of P(its top-1 is right | the target's signals)."""

    strategies: list[str]
    mean: np.ndarray
    scale: np.ndarray
    coef: np.ndarray          # (strategies, features)
    intercept: np.ndarray     # (strategies,)
    output: str = "weights"
    meta: dict[str, Any] = field(default_factory=dict)
    power: float = 1.0        # weights = p ** power: 1 keeps the probabilities, large ~ pick

    @property
    def features(self) -> list[str]:
        return learned_features(self.strategies)

    def probabilities(self, x: np.ndarray) -> np.ndarray:
        """(n, strategies) probabilities for an (n, features) matrix."""
        z = ((np.atleast_2d(x) - self.mean) / self.scale) @ self.coef.T + self.intercept
        return 1.0 / (1.0 + np.exp(-z))

    def weights_from_signals(self, signals: Mapping[str, float]) -> dict[str, float]:
        p = self.probabilities(np.array([[signals[s] for s in self.features]]))[0] ** self.power
        return _output(dict(zip(self.strategies, p.tolist())), self.output)

    # -- the model file: JSON with a checksum, never pickle ------------------------------------
    def to_json(self) -> str:
        payload = {"format": MODEL_FORMAT, "version": 1, "features": self.features,
                   "strategies": self.strategies, "output": self.output,
                   "scaler": {"mean": self.mean.tolist(), "scale": self.scale.tolist()},
                   "models": {s: {"coef": self.coef[i].tolist(), "intercept": float(self.intercept[i])}
                              for i, s in enumerate(self.strategies)},
                   "meta": self.meta}
        body = json.dumps(payload, sort_keys=True)
        return json.dumps({"sha256": hashlib.sha256(body.encode()).hexdigest(), "payload": payload},
                          indent=1, sort_keys=True)

    def save(self, path: str | Path) -> None:
        Path(path).write_text(self.to_json(), encoding="utf-8")

    @classmethod
    def load(cls, path: str | Path, output: str | None = None) -> "LearnedSelector":
        path = Path(path)
        try:
            if path.stat().st_size > MAX_MODEL_BYTES:
                raise ConfigError(f"{path}: not a selector model file (larger than {MAX_MODEL_BYTES} bytes)")
            doc = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ConfigError(f"selector model not found: {path} (make one with vcbr meta fit)") from None
        except (OSError, UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
            reason = "nested too deeply" if isinstance(exc, RecursionError) else str(exc)
            raise ConfigError(f"{path}: not a selector model file (corrupt JSON: {reason})") from None
        try:
            payload = doc["payload"]
            body = json.dumps(payload, sort_keys=True)
            if hashlib.sha256(body.encode()).hexdigest() != doc["sha256"]:
                raise ConfigError(f"{path}: the model file is corrupted (checksum mismatch)")
            if payload["format"] != MODEL_FORMAT or payload["version"] != 1:
                raise ConfigError(f"{path}: not a visual-cbr selector model (format {payload.get('format')!r})")
            strategies = list(payload["strategies"])
            features = learned_features(strategies)
            if payload["features"] != features and not _older(payload["features"], features):
                raise ConfigError(f"{path}: the model was trained on other signals; fit it again")
            coef = np.array([payload["models"][s]["coef"] for s in strategies], dtype=np.float64)
            intercept = np.array([payload["models"][s]["intercept"] for s in strategies], dtype=np.float64)
            mean = np.array(payload["scaler"]["mean"], dtype=np.float64)
            scale = np.array(payload["scaler"]["scale"], dtype=np.float64)
            nf = len(payload["features"])
            if coef.shape != (len(strategies), nf) or mean.shape != (nf,) or scale.shape != (nf,) \
                    or intercept.shape != (len(strategies),):
                raise ConfigError(f"{path}: the model file has arrays of the wrong shape")
            if not all(np.isfinite(a).all() for a in (coef, intercept, mean, scale)) or \
                    (scale <= 0).any():
                raise ConfigError(f"{path}: the model file holds NaN, infinite or non-positive "
                                  "scale values; fit it again")
            if payload.get("output", "weights") not in ("weights", "pick"):
                raise ConfigError(f"{path}: output must be weights or pick")
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise ConfigError(f"{path}: the model file is incomplete or corrupted ({exc!r})"[:300]) from None
        if payload["features"] != features:   # fitted before some signals existed: they weigh 0
            at = [features.index(f) for f in payload["features"]]
            full = np.zeros((len(strategies), len(features)))
            full[:, at] = coef
            coef = full
            m, sc = np.zeros(len(features)), np.ones(len(features))
            m[at], sc[at] = np.array(payload["scaler"]["mean"], float), np.array(payload["scaler"]["scale"], float)
            mean, scale = m, sc
        return cls(strategies, mean, scale, coef, intercept, output or payload.get("output", "weights"),
                   dict(payload.get("meta") or {}))

    def describe(self) -> str:
        lines = [f"learned selector: {len(self.strategies)} strategies, {len(self.features)} signals, "
                 f"output {self.output}"]
        for k, v in self.meta.items():
            lines.append(f"  {k}: {v}")
        lines.append("  coefficients (standardised signals; positive = more likely right):")
        lines.append("    " + " " * 32 + "".join(f"{s[:12]:>13}" for s in self.strategies))
        for j, sig in enumerate(self.features):
            lines.append(f"    {sig:<32}" + "".join(f"{self.coef[i, j]:13.3f}" for i in range(len(self.strategies))))
        lines.append(f"    {'intercept':<32}" + "".join(f"{b:13.3f}" for b in self.intercept))
        return "\n".join(lines)


class BoundSelector:
    """A rules or learned selector as the memory uses it (``cbr.protocols.Selector``): signals
    of the target come through the memory's cache, ranking signals from the candidates' scores."""

    def __init__(self, inner: "RulesSelector | LearnedSelector", spec: Mapping[str, Any]):
        self.inner = inner
        self.spec = dict(spec)

    def signals(self, memory, target, scores: Mapping[str, np.ndarray],
                candidate_labels: np.ndarray) -> dict[str, float]:
        from meta.ranking import ranking_signals
        from meta.signals import signals_of

        signals = signals_of(memory, target)
        signals.update(ranking_signals(scores, candidate_labels))
        return signals

    def weights(self, memory, target, scores: Mapping[str, np.ndarray],
                candidate_labels: np.ndarray) -> tuple[dict[str, float], dict[str, float]]:
        """Weights for a target from its image signals and the strategies' rankings of the
        candidates (``scores`` over the candidates whose labels are ``candidate_labels``)."""
        signals = self.signals(memory, target, scores, candidate_labels)
        return self.inner.weights_from_signals(signals), signals

    def evaluation_weights(self, memory, matrices: Mapping[str, np.ndarray], names: Sequence[str]):
        from meta.evaluation import selector_weights_fn

        return selector_weights_fn(memory, dict(matrices), names, self.spec)


class Factory:
    """A ``SelectorFactory`` (cbr/protocols.py): checks a spec, builds the bound selector."""

    def __init__(self, make):
        self._make = make

    def validate(self, spec: Mapping[str, Any], strategies: Sequence[str], source: str) -> None:
        validate_selector_spec(spec, strategies, source)

    def build(self, spec: Mapping[str, Any], strategies: Sequence[str],
              base_dir: str | None) -> BoundSelector:
        return BoundSelector(self._make(spec, strategies, base_dir), spec)


#: ``selector.kind: rules`` and ``learned`` (entry points ``visual_cbr.selectors``); a learned
#: model's relative path is taken from the config's folder
RULES = Factory(lambda spec, strategies, base_dir: RulesSelector.from_spec(spec, strategies))
LEARNED = Factory(lambda spec, strategies, base_dir: load_learned(spec, strategies, base_dir))


def load_learned(spec: Mapping[str, Any], strategies: Sequence[str],
                 base_dir: str | Path | None) -> "LearnedSelector":
    model = Path(spec["model"])
    if not model.is_absolute() and base_dir is not None:
        model = Path(base_dir) / model
    inner = LearnedSelector.load(model, spec.get("output"))
    if inner.strategies != list(strategies):
        raise ConfigError(f"{model}: fitted for strategies {inner.strategies}, the config has "
                        f"{list(strategies)}; fit it with this config")
    inner.power = float(spec.get("power", 1.0))
    return inner


def _older(saved: Sequence[str], features: Sequence[str]) -> bool:
    """Whether a model's signals are the current ones minus some added since (in order)."""
    return len(saved) < len(features) and set(saved) <= set(features) and \
        [f for f in features if f in set(saved)] == list(saved)


def logit(p: float) -> float:
    p = min(max(p, 1e-3), 1 - 1e-3)
    return math.log(p / (1 - p))
