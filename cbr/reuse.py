"""The reuse phase: a retrieved case's action model brought into the target's frame.

``reuse`` asks the configured reuse step (a ``Reuser``, cbr/protocols.py) for the candidate at
``rank``; when the step cannot trust its transform for it (or the case has no action model),
the next candidates are tried in order; when none can be trusted, the first action model is
used unmapped (the identity). ``Reuse.reason`` says which case was used and why the ones before
it were not.
"""

from __future__ import annotations

from cbr.case import Demonstration
from cbr.errors import InputError
from cbr.protocols import Reuse, Reuser
from cbr.retrieval import Retrieval


def reuse(reuser: Reuser, retrieval: Retrieval, target: Demonstration, rank: int = 1) -> Reuse:
    """The action model of the best trustworthy candidate from ``rank`` on, in the target's frame."""
    if not 1 <= rank <= len(retrieval.candidates):
        raise InputError(f"rank {rank} is not in the retrieval (1..{len(retrieval.candidates)})")
    refused: list[str] = []
    fallback: Reuse | None = None
    for cand in retrieval.candidates[rank - 1:]:
        case = cand.case
        if case.trajectory is None:
            refused.append(f"case {case.id} has no action model")
            continue
        out = reuser.reuse(case, target)
        out.case_id = case.id
        if out.estimated:
            if refused:
                out.reason = f"{'; '.join(refused)}; used case {case.id} (rank {cand.rank})"
            return out
        refused.append(f"case {case.id}: {out.reason}")
        fallback = fallback or out
    if fallback is None:
        raise InputError(f"no action model (trajectory) to reuse: {'; '.join(refused)}")
    fallback.reason = (f"no transform could be trusted ({'; '.join(refused)}); the action "
                       f"model of case {fallback.case_id} is used unmapped (identity)")
    return fallback
