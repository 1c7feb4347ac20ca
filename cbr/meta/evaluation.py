"""Selector-driven ensembles inside ``vcbr evaluate``: per-target weights, nested for ``learned``."""

from __future__ import annotations

import logging
from typing import Callable, Sequence

import numpy as np

from cbr.errors import InputError
from cbr.evaluation import Protocol, score_matrices
from cbr.meta.learn import MIN_TRAINING, OutcomeTable, fit_selector
from cbr.meta.model import fitted_on, learned_features
from cbr.meta.ranking import ranking_signals
from cbr.meta.rules import RulesSelector
from cbr.meta.signals import SIGNALS, signal_matrix

log = logging.getLogger(__name__)


def training_rows(memory, protocol) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(targets, candidate mask (N, N), labels) of a protocol (a Protocol or a built-in name)."""
    p = Protocol.load(protocol) if isinstance(protocol, str) else protocol
    targets = p.target_indices(memory.cases)
    mask = np.zeros((len(memory.cases), len(memory.cases)), bool)
    mask[targets] = p.candidate_mask(memory.cases, targets)
    labels = np.array([str(c.attribute(p.label_field)) for c in memory.cases], dtype=object)
    return targets, mask, labels


def selector_weights_fn(memory, matrices: dict[str, np.ndarray], names: Sequence[str],
                        spec: dict | None = None) -> Callable:
    """weights_fn(protocol, target index, candidates) for ``cbr.evaluation.evaluate``.

    ``rules``: the rules on the target's signals. ``learned``: nested leave-one-out within the
    protocol being evaluated: for target t, a model is fitted on the outcomes of the protocol's
    other targets, each computed with t removed from its candidates (the config's model file is
    not used), then asked about t's signals.
    """
    spec = spec or memory.config.selector
    x = signal_matrix(memory)
    labels_all = np.array([c.label for c in memory.cases], dtype=object)

    def target_signals(protocol, t: int, cand: np.ndarray) -> dict[str, float]:
        lab = np.array([str(memory.cases[i].attribute(protocol.label_field)) for i in cand], dtype=object) \
            if protocol.label_field != "label" else labels_all[cand]
        out = dict(zip(SIGNALS, x[t]))
        out.update(ranking_signals({n: matrices[n][t, cand] for n in names}, lab))
        return out

    if spec["kind"] == "rules":
        rules = RulesSelector.from_spec(spec, list(names))
        return lambda protocol, t, cand: rules.weights_from_signals(target_signals(protocol, t, cand))
    output = spec.get("output", "weights")
    features = learned_features(list(names))
    tables: dict[str, OutcomeTable] = {}
    cache: dict[tuple[str, int], dict[str, float] | None] = {}
    warned: set[str] = set()

    def weights(protocol, t: int, cand: np.ndarray) -> dict[str, float] | None:
        if protocol.name not in tables:
            targets, mask, labels = training_rows(memory, protocol)
            tables[protocol.name] = OutcomeTable({n: matrices[n] for n in names}, labels, mask, targets)
        key = (protocol.name, t)
        if key not in cache:
            table = tables[protocol.name]
            rows, y = table.correct(exclude=t)
            if len(rows) < MIN_TRAINING:   # too few other targets to learn from: equal weights
                if protocol.name not in warned:
                    warned.add(protocol.name)
                    log.warning("%s: %d training outcomes (%d needed) for the nested selector; "
                                "the ensemble weights every strategy equally", protocol.name,
                                len(rows), MIN_TRAINING)
                cache[key] = None
                return None
            train = np.concatenate([x[rows], table.ranking(exclude=t)], axis=1)
            model = fit_selector(train, y, list(names), output)
            model.power = float(spec.get("power", 1.0))
            signals = target_signals(protocol, t, cand)
            cache[key] = model.weights_from_signals({f: signals[f] for f in features})
        return cache[key]

    return weights


def fit_from_library(memory, names: Sequence[str], protocol: str = "loo", feedback: bool = False,
                     output: str = "weights"):
    """Fit the learned selector on a library's outcomes (and, optionally, revise() feedback)."""
    if len(memory.cases) < 4:
        raise InputError(f"{memory.name} has {len(memory.cases)} case(s): too few to fit a selector (4 at least)")
    memory.encode_all(names)
    matrices = score_matrices(memory, names)
    targets, mask, labels = training_rows(memory, protocol)
    table = OutcomeTable(matrices, labels, mask, targets)
    rows, y = table.correct()
    x = np.concatenate([signal_matrix(memory)[rows], table.ranking()], axis=1)
    features = learned_features(list(names))
    used = 0
    if feedback:
        extra_x, extra_y = [], []
        for rec in memory.feedback():
            sig, ok = rec.get("signals") or {}, rec.get("strategy_correct") or {}
            if all(s in sig for s in features) and all(n in ok for n in names):
                extra_x.append([sig[s] for s in features])
                extra_y.append([ok[n] for n in names])
        if extra_x:
            x = np.vstack([x, np.array(extra_x)])
            y = np.vstack([y, np.array(extra_y, bool)])
            used = len(extra_x)
    return fit_selector(x, y, list(names), output,
                        meta={"library": memory.name, "protocol": protocol, "feedback_records": used,
                              "fitted_on": fitted_on(memory.name, memory.digests())})
