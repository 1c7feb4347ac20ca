"""The revise phase: whether a retrieval was right, as a feedback record (cbr/feedback.py).

``correctness`` checks what the caller says (the true label, or ``correct`` directly, not
contradicting each other); ``record`` is what the log keeps: each strategy's own top-1 and
whether it was right, and the selector's signals, which a learned selector trains on.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from cbr.case import Case, Demonstration
from cbr.errors import InputError
from cbr.retrieval import Retrieval


def correctness(retrieval: Retrieval, label: str | None, correct: bool | None,
                retain_as: str | None) -> bool:
    """Whether the retrieval was right, from ``label`` or ``correct``; every argument checked."""
    if label is None and correct is None:
        raise InputError("revise needs the true label or correct=True/False")
    if label is not None and (not isinstance(label, str) or not label):
        raise InputError("a label must be a non-empty string")
    best = retrieval.best.case
    if correct is None:
        correct = best.label == label
    elif label is not None and (best.label == label) != correct:
        raise InputError(f"correct={correct} contradicts label {label!r} "
                         f"(the retrieved case is {best.label!r})")
    if not isinstance(correct, (bool, np.bool_)):
        raise InputError(f"correct must be True or False, not {correct!r}")
    if retain_as is not None and label is None:
        raise InputError("retaining a revised target needs its label")
    return bool(correct)


def record(retrieval: Retrieval, label: str | None, label_of: Callable[[str], str | None],
           signals: dict[str, float]) -> dict[str, Any]:
    """The feedback record of a revised retrieval (``label_of``: a case id's label now)."""
    per_strategy = {} if label is None else \
        {n: label_of(cid) == label for n, cid in retrieval.strategy_best.items()}
    return {"strategy_best": retrieval.strategy_best, "strategy_correct": per_strategy,
            "signals": signals, "retrieved_label": retrieval.best.case.label}


def as_case(target: Demonstration, case_id: str, label: str) -> Case:
    """A revised target as the case it becomes (``revise(..., retain_as=...)``)."""
    return Case(target.initial, target.final, objects=list(target.objects),
                object_features=dict(target.object_features), parameters=dict(target.parameters),
                trajectory=target.trajectory, id=case_id, label=label)
