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

Here: the selectors as a memory uses them (``BoundSelector``) and their entry points (``RULES``,
``LEARNED``, group ``visual_cbr.selectors``). The rules and the spec check are in meta.rules,
the learned model in meta.model (both re-exported here); the dependencies point one way:
selectors -> evaluation -> learn -> model -> rules -> ranking, signals.
"""

from __future__ import annotations

import logging
from typing import Any, Mapping, Sequence

import numpy as np

from cbr.protocols import SignalSource
from cbr.meta.model import LearnedSelector, learned_features, load_learned, logit, same_library, shared_cases
from cbr.meta.ranking import ranking_signals
from cbr.meta.rules import Rule, RulesSelector, output_weights, validate_selector_spec
from cbr.meta.signals import signals_of

log = logging.getLogger(__name__)

__all__ = ["BoundSelector", "Factory", "LEARNED", "LearnedSelector", "RULES", "Rule", "RulesSelector",
           "learned_features", "load_learned", "logit", "output_weights", "validate_selector_spec"]


class BoundSelector:
    """A rules or learned selector as the memory uses it (``cbr.protocols.Selector``): signals
    of the target come through the ``SignalSource`` it is handed (a memory's representation
    cache), ranking signals from the candidates' scores."""

    def __init__(self, inner: "RulesSelector | LearnedSelector | list[LearnedSelector]",
                 spec: Mapping[str, Any]):
        self.models = inner if isinstance(inner, list) else [inner]
        self.inner = self.models[0]
        self.spec = dict(spec)
        self._unfitted: str = ""       # why no model fits the library (said at first use)

    def signals(self, source: SignalSource, target, scores: Mapping[str, np.ndarray],
                candidate_labels: np.ndarray) -> dict[str, float]:
        signals = signals_of(source, target)
        signals.update(ranking_signals(scores, candidate_labels))
        return signals

    def weights(self, source: SignalSource, target, scores: Mapping[str, np.ndarray],
                candidate_labels: np.ndarray) -> tuple[dict[str, float], dict[str, float]]:
        """Weights for a target from its image signals and the strategies' rankings of the
        candidates (``scores`` over the candidates whose labels are ``candidate_labels``)."""
        signals = self.signals(source, target, scores, candidate_labels)
        if self._unfitted:
            log.warning("%s", self._unfitted)
            self._unfitted = ""
        return self.inner.weights_from_signals(signals), signals

    def attach(self, library: str, digests: Sequence[str]) -> None:
        """Told which library it serves (``cbr.protocols.Selector.attach``: its folder or name,
        its cases' content digests): of the configured models, the one fitted on it is used. A
        model fitted on another library is not trusted there (its signals, ranking margins and
        image statistics, mean other things), so without one the memory uses the shipped rules
        (configs/rules.yaml; equal weights when those name other strategies) and says, at its
        first retrieval, how to fit one. `vcbr evaluate` trains its own, nested, either way."""
        learned = [m for m in self.models if isinstance(m, LearnedSelector)]
        if not learned:
            return
        seen = []
        for m in learned:
            record = m.meta.get("fitted_on")
            if not record or same_library(record, digests):
                self.inner = m
                return
            shared = shared_cases(record, digests)
            seen.append(f"{record.get('library')} ({record.get('cases')} cases, "
                        f"{shared[0] if shared else 0} of them in this library)")
        self.inner = _fallback(learned[0].strategies, learned[0].output)
        self._unfitted = (f"no selector model was fitted on {library} ({len(digests)} cases): the "
                          f"configured one(s) on {'; '.join(seen)}; the rules selector is used "
                          f"instead. `vcbr meta fit {library} -o model.json` fits one (name it under "
                          "selector.model)")

    def evaluation_weights(self, memory, matrices: Mapping[str, np.ndarray], names: Sequence[str]):
        from cbr.meta.evaluation import selector_weights_fn

        return selector_weights_fn(memory, dict(matrices), names, self.spec)


def _fallback(strategies: Sequence[str], output: str) -> RulesSelector:
    """The shipped rules for these strategies, else equal weights."""
    from cbr.config import read_yaml, shipped

    spec = (read_yaml(shipped("rules.yaml"), "config file") or {}).get("selector") or {}
    named = {s for r in spec.get("rules") or [] for s in (r.get("weights") or {})}
    if not named or not named <= set(strategies):
        spec = {"kind": "rules"}
    return RulesSelector.from_spec({**spec, "output": output}, strategies)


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
