"""Running the checks: ``CHECKS`` in their order, ``check_strategy`` (all of them, raising at the
first that fails) and ``parametrize_checks`` (one callable per check, for one test each); a
failure is a ``ConformanceError`` naming the check and the strategy."""

from __future__ import annotations

import time
from typing import Callable, Iterable, Sequence

from cbr.case import Demonstration
from cbr.protocols import Strategy

from . import checks_contract as contract
from . import checks_encode as encode
from . import checks_index as index
from . import checks_instance as instance
from .compare import SCORE_ATOL, SCORE_RTOL
from .subject import ConformanceError, Failed, Subject

__all__ = ["CHECKS", "SCORE_ATOL", "SCORE_RTOL", "ConformanceError", "check_strategy",
           "parametrize_checks"]

#: the function of each check, by name
_RUN: dict[str, Callable[[Subject], None]] = {
    "protocol": contract.check_protocol,
    "params_round_trip": contract.check_params_round_trip,
    "bad_parameter": contract.check_bad_parameter,
    "encode_layout": encode.check_encode_layout,
    "encode_deterministic": encode.check_encode_deterministic,
    "instance_unchanged": instance.check_instance_unchanged,
    "store_round_trip": encode.check_store_round_trip,
    "score_params_keep_encode": contract.check_score_params_keep_encode,
    "scores_finite": index.check_scores_finite,
    "self_most_similar": index.check_self_most_similar,
    "incremental_equals_full": index.check_incremental_equals_full,
    "saved_index_round_trip": index.check_saved_index_round_trip,
    "empty_library": index.check_empty_library,
    "diagnostics_and_figures": contract.check_diagnostics_and_figures,
    "thread_safe": instance.check_thread_safe,
    "stale_blob_recomputed": encode.check_stale_blob_recomputed,
}

#: the checks, in the order ``check_strategy`` runs them
CHECKS: tuple[str, ...] = tuple(_RUN)


def _run(sub: Subject, name: str) -> float:
    start = time.perf_counter()
    try:
        _RUN[name](sub)
    except Failed as exc:
        raise ConformanceError(name, sub.label, str(exc)) from None
    except ConformanceError:
        raise
    except Exception as exc:  # noqa: BLE001 - whatever the strategy raised is the failure
        raise ConformanceError(name, sub.label, f"raised {type(exc).__name__}: {exc}") from exc
    return time.perf_counter() - start


def check_strategy(strategy: Strategy, demonstrations: Sequence[Demonstration] | None = None,
                   skip: Iterable[str] = ()) -> dict[str, float]:
    """Run every check of ``CHECKS`` (but those in ``skip``) on ``strategy``, an instance; raise
    ``ConformanceError`` naming the first that fails and the strategy. ``demonstrations``: two or
    more to check with (``synthetic_cases()`` when None; a plain ``Demonstration`` becomes a case
    of label ``demo``). Returns the seconds each check took. A class instead of an instance, like
    any bad argument, is a ``TypeError`` or ``ValueError``, not a failed check."""
    skip = set(skip)
    unknown = sorted(skip - set(CHECKS))
    if unknown:
        raise ValueError(f"check_strategy: no check {unknown[0]!r}; the checks: {', '.join(CHECKS)}")
    sub = Subject(strategy, demonstrations)
    return {name: _run(sub, name) for name in CHECKS if name not in skip}


def parametrize_checks(strategy: Strategy, demonstrations: Sequence[Demonstration] | None = None
                       ) -> list[tuple[str, Callable[[], None]]]:
    """(check name, callable) for every check, in order, for one test per check (e.g.
    ``pytest.mark.parametrize``). The callables share the strategy's encodings, made at the
    first that needs them; each raises ``ConformanceError`` when its check fails."""
    sub = Subject(strategy, demonstrations, caller="parametrize_checks")

    def runner(name: str) -> Callable[[], None]:
        def run() -> None:
            _run(sub, name)
        run.__name__ = f"check_{name}"
        return run

    return [(name, runner(name)) for name in CHECKS]
