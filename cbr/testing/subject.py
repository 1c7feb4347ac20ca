"""What every check works on, and how a check fails.

``Subject``: the strategy instance under check, its demonstrations, their representations and
prepared index (each made once, on first need, and shared by the checks), and what the instance
was when the battery got it (``baseline``). ``Failed``, raised inside a check with what is wrong,
becomes the ``ConformanceError`` naming the check and the strategy.
"""

from __future__ import annotations

import copy
import threading
from typing import Any, Mapping, Sequence

import numpy as np

from cbr.case import Case, Demonstration
from cbr.protocols import Representation, Strategy
from cbr.registry import build
from cbr.segments import prepared_key

from .cases import as_cases, synthetic_cases


class ConformanceError(AssertionError):
    """A check of the strategy contract failed: ``check`` names it, ``strategy`` the strategy."""

    def __init__(self, check: str, strategy: str, detail: str):
        super().__init__(f"strategy {strategy} fails check {check!r}: {detail}")
        self.check = check
        self.strategy = strategy
        self.detail = detail


ConformanceError.__module__ = "cbr.testing"      # its public home, as tracebacks name it


class Failed(Exception):
    """Raised inside a check with what is wrong."""


def require(ok: Any, detail: str) -> None:
    if not ok:
        raise Failed(detail)


def identity(strategy: Strategy) -> dict[str, Any]:
    """What a strategy's calls must leave as it is: its name, version and parameters (a copy),
    and ``key``, the hash of them all (cbr/segments.py ``prepared_key``; it changes whenever the
    parameter hash, the cache key, does)."""
    return {"name": strategy.name, "version": getattr(strategy, "version", "1"),
            "params": copy.deepcopy(strategy.get_params()), "key": prepared_key(strategy)}


class Subject:
    """A strategy instance and what the checks share about it."""

    def __init__(self, strategy: Strategy, demonstrations: Sequence[Demonstration] | None,
                 caller: str = "check_strategy"):
        if isinstance(strategy, type):
            name = strategy.__name__
            raise TypeError(f"{caller} takes a strategy instance, not the class {name}; "
                            f"call {caller}({name}())")
        self.strategy = strategy
        # given ones are checked (and decoded) now: a bad argument is no failed check
        self._cases: list[Case] | None = None if demonstrations is None else as_cases(demonstrations)
        self._reps: list[Representation] | None = None
        self._prepared: tuple[Any] | None = None
        self._lock = threading.Lock()
        name = getattr(strategy, "name", None)
        self.label = f"{name!r} ({type(strategy).__name__})"
        try:                      # before any call of a check; the protocol check says what is wrong
            self.baseline: dict[str, Any] | None = identity(strategy)
        except Exception:  # noqa: BLE001
            self.baseline = None

    @property
    def where(self) -> str:
        return f"strategy {self.strategy.name}"

    @property
    def cases(self) -> list[Case]:
        with self._lock:
            if self._cases is None:
                self._cases = synthetic_cases()
            return self._cases

    @property
    def reps(self) -> list[Representation]:
        """Every case encoded once, serially (the reference the other checks compare with)."""
        cases = self.cases
        with self._lock:
            if self._reps is None:
                self._reps = [self.strategy.encode(c) for c in cases]
            return self._reps

    @property
    def prepared(self) -> Any:
        """``prepare`` over every case, once (the checks share it: ``similarity`` must not
        change it)."""
        reps = self.reps
        with self._lock:
            if self._prepared is None:
                self._prepared = (self.strategy.prepare(reps),)
            return self._prepared[0]

    def rebuild(self, params: Mapping[str, Any]) -> Strategy:
        return build(type(self.strategy), params, self.where)

    def scores(self, rep: Representation, prepared: Any) -> np.ndarray:
        return np.asarray(self.strategy.similarity(rep, prepared), dtype=np.float64)
