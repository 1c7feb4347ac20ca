"""Selector-driven ensembles inside ``vcbr evaluate``: per-target weights, nested for ``learned``."""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from meta.learn import OutcomeTable, fit_selector
from meta.selectors import RulesSelector
from meta.signals import SIGNALS, signal_matrix


def training_rows(memory, protocol) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(targets, candidate mask (N, N), labels) of a protocol (a Protocol or a built-in name)."""
    from cbr.evaluation import Protocol

    p = Protocol.load(protocol) if isinstance(protocol, str) else protocol
    targets = p.target_indices(memory.cases)
    mask = np.zeros((len(memory.cases), len(memory.cases)), bool)
    mask[targets] = p.candidate_mask(memory.cases, targets)
    labels = np.array([str(c.attribute(p.label_field)) for c in memory.cases], dtype=object)
    return targets, mask, labels


def selector_weights_fn(memory, matrices: dict[str, np.ndarray], names: Sequence[str]) -> Callable:
    """weights_fn(protocol, target index, candidates) for ``cbr.evaluation.evaluate``.

    ``rules``: the rules on the target's signals. ``learned``: nested leave-one-out within the
    protocol being evaluated: for target t, a model is fitted on the outcomes of the protocol's
    other targets, each computed with t removed from its candidates (the config's model file is
    not used), then asked about t's signals.
    """
    spec = memory.config.selector
    x = signal_matrix(memory)
    if spec["kind"] == "rules":
        rules = RulesSelector.from_spec(spec, list(names))
        return lambda protocol, t, cand: rules.weights_from_signals(dict(zip(SIGNALS, x[t])))
    output = spec.get("output", "weights")
    tables: dict[str, OutcomeTable] = {}
    cache: dict[tuple[str, int], dict[str, float]] = {}

    def weights(protocol, t: int, cand: np.ndarray) -> dict[str, float]:
        if protocol.name not in tables:
            targets, mask, labels = training_rows(memory, protocol)
            tables[protocol.name] = OutcomeTable({n: matrices[n] for n in names}, labels, mask, targets)
        key = (protocol.name, t)
        if key not in cache:
            rows, y = tables[protocol.name].correct(exclude=t)
            model = fit_selector(x[rows], y, list(names), output)
            model.power = float(spec.get("power", 1.0))
            cache[key] = model.weights_from_signals(dict(zip(SIGNALS, x[t])))
        return cache[key]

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
