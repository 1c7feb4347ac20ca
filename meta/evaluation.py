"""Selector-driven ensembles inside ``vcbr evaluate``: per-target weights, nested for ``learned``."""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from meta.learn import OutcomeTable, fit_selector
from meta.selectors import RulesSelector, build_selector
from meta.signals import SIGNALS, signal_matrix


def training_rows(memory, protocol_name: str = "loo") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(targets, candidate mask (N, N), labels) of the protocol that trains the learned selector."""
    from cbr.evaluation import Protocol

    p = Protocol.load(protocol_name)
    targets = p.target_indices(memory.cases)
    mask = np.zeros((len(memory.cases), len(memory.cases)), bool)
    mask[targets] = p.candidate_mask(memory.cases, targets)
    labels = np.array([str(c.attribute(p.label_field)) for c in memory.cases], dtype=object)
    return targets, mask, labels


def selector_weights_fn(memory, matrices: dict[str, np.ndarray],
                        names: Sequence[str]) -> Callable[[int, np.ndarray], dict[str, float]]:
    """weights_fn(target index, candidates) for ``cbr.evaluation.evaluate``.

    ``rules``: the rules on the target's signals. ``learned``: nested leave-one-out; the model
    file of the config is not used, a model is fitted per target without it.
    """
    spec = memory.config.selector
    x = signal_matrix(memory)
    if spec["kind"] == "rules":
        rules = RulesSelector.from_spec(spec, list(names))
        return lambda t, cand: rules.weights_from_signals(dict(zip(SIGNALS, x[t])))
    targets, mask, labels = training_rows(memory)
    table = OutcomeTable({n: matrices[n] for n in names}, labels, mask, targets)
    output = spec.get("output", "weights")
    cache: dict[int, dict[str, float]] = {}

    def weights(t: int, cand: np.ndarray) -> dict[str, float]:
        if t not in cache:
            rows, y = table.correct(exclude=t)
            model = fit_selector(x[rows], y, list(names), output)
            cache[t] = model.weights_from_signals(dict(zip(SIGNALS, x[t])))
        return cache[t]

    return weights


def fit_from_library(memory, names: Sequence[str], protocol: str = "loo", feedback: bool = False,
                     output: str = "weights"):
    """Fit the learned selector on a library's outcomes (and, optionally, revise() feedback)."""
    from cbr.evaluation import score_matrices

    memory.encode_all(names)
    matrices = score_matrices(memory, names)
    targets, mask, labels = training_rows(memory, protocol)
    rows, y = OutcomeTable(matrices, labels, mask, targets).correct()
    x = signal_matrix(memory)[rows]
    used = 0
    if feedback:
        extra_x, extra_y = [], []
        for rec in memory.feedback():
            sig, ok = rec.get("signals") or {}, rec.get("strategy_correct") or {}
            if all(s in sig for s in SIGNALS) and all(n in ok for n in names):
                extra_x.append([sig[s] for s in SIGNALS])
                extra_y.append([ok[n] for n in names])
        if extra_x:
            x = np.vstack([x, np.array(extra_x)])
            y = np.vstack([y, np.array(extra_y, bool)])
            used = len(extra_x)
    return fit_selector(x, y, list(names), output,
                        meta={"library": memory.name, "protocol": protocol, "feedback_records": used})
