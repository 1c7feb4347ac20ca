"""What a retrieval answers: the k best cases (``Candidate``), best first, and what is needed to
explain, judge and revise the answer (``Retrieval``). Plain data; cbr/retriever.py makes them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

from cbr.case import Case, Demonstration
from cbr.errors import InputError
from cbr.protocols import Representation


@dataclass
class Candidate:
    """One retrieved case: its overall score and every strategy's own raw score."""

    case: Case
    score: float
    scores: dict[str, float]
    rank: int


@dataclass
class Retrieval:
    """The k best cases, best first, and what is needed to explain and revise the result."""

    target: Demonstration
    candidates: list[Candidate]
    strategy_best: dict[str, str]          # each strategy's own top-1 case id
    weights: dict[str, float]              # the weights fusion used for this target
    target_representations: dict[str, Representation] = field(repr=False, default_factory=dict)
    signals: dict[str, float] = field(default_factory=dict)
    diagnostics: list[str] = field(default_factory=list)   # strategies' notes on the target
    abstained: bool = False          # too far from every case (cbr/novelty.py): no label
    abstain_reason: str = ""
    novelty: dict[str, float] = field(default_factory=dict)  # per strategy, small = novel
    #: P(the label is right), calibrated on the library's own cases (cbr/confidence.py); None
    #: when the library is too small for it, for one strategy's ranking, or with a pipeline
    confidence: float | None = None
    margin: float = 0.0              # best score minus the best score of another label

    @property
    def best(self) -> Candidate:
        if not self.candidates:
            raise InputError("the retrieval is empty: the case memory holds no candidate")
        return self.candidates[0]

    @property
    def label(self) -> str | None:
        """The answer: the best case's label, or None when the memory abstained."""
        return None if self.abstained or not self.candidates else self.candidates[0].case.label

    def to_dict(self) -> dict[str, Any]:
        return {"label": self.label, "confidence": self.confidence, "abstained": self.abstained,
                "abstain_reason": self.abstain_reason, "novelty": self.novelty,
                "candidates": [{"rank": c.rank, "id": c.case.id, "label": c.case.label,
                                "score": c.score, "scores": c.scores} for c in self.candidates],
                "strategy_best": self.strategy_best, "weights": self.weights,
                "signals": self.signals, "diagnostics": self.diagnostics}


def check_request(target: Any, k: Any, candidates: Sequence[str] | None) -> None:
    """Refuse a retrieval request that is not a Demonstration, a positive ``k`` and a list of
    distinct case ids (or None), each with one clear line."""
    if not isinstance(target, Demonstration):
        raise InputError(f"a target must be a Demonstration, not {type(target).__name__}")
    if isinstance(k, bool) or not isinstance(k, int) or k < 1:
        raise InputError(f"k must be a positive integer, not {k!r}")
    if candidates is not None:
        if isinstance(candidates, str) or not all(isinstance(c, str) for c in candidates):
            raise InputError("candidates must be a list of case ids")
        if len(candidates) == 0:
            raise InputError("candidates is empty: give at least one case id (or None for all)")
        if len(set(candidates)) != len(candidates):
            raise InputError("candidates holds a case id twice")
