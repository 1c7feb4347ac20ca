"""The rules selector: a ``selector:`` spec checked, and thresholds on signals that pick weights.

``validate_selector_spec`` checks either kind of spec (rules or learned) against the configured
strategies and the known signals; ``RulesSelector`` gives the weights of the first rule whose
every condition holds (docs/meta.md); ``output_weights`` turns weights into a pick when asked,
for the learned selector too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from cbr.config import finite_number
from cbr.errors import ConfigError
from cbr.meta.ranking import ranking_names
from cbr.meta.signals import SIGNALS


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
    elif not (isinstance(spec.get("model"), str) or (isinstance(spec.get("model"), list) and spec["model"]
                                                        and all(isinstance(m, str) for m in spec["model"]))):
        raise ConfigError(f"{where}.model must be the path of a model file (vcbr meta fit), or a list "
                          "of them (the one fitted on the library is used)")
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
        return output_weights(self.choose(signals).weights, self.output)


def output_weights(weights: Mapping[str, float], output: str) -> dict[str, float]:
    if output == "pick":
        best = max(weights, key=lambda k: weights[k])
        return {k: 1.0 if k == best else 0.0 for k in weights}
    return dict(weights)
