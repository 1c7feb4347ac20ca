"""The checks of the instance itself: its calls leave it as it was built (``instance_unchanged``),
and it may be called from several threads at once (``thread_safe``), as the Strategy docstring
(cbr/protocols.py) says the core does."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable, TypeVar

from cbr.protocols import Strategy

from .compare import close, difference
from .subject import Failed, Subject, identity, require

T = TypeVar("T")


def _changes(before: dict[str, Any], after: dict[str, Any]) -> str:
    """What differs between two ``identity`` snapshots, in words."""
    out = [f"{what} {before[what]!r} -> {after[what]!r}" for what in ("name", "version")
           if before[what] != after[what]]
    old, new = before["params"], after["params"]
    for key in sorted(set(old) | set(new), key=str):
        if key not in new or key not in old or repr(old[key]) != repr(new[key]):
            out.append(f"parameter {key!r} {old.get(key, '(none)')!r} -> {new.get(key, '(none)')!r}")
    return ", ".join(out) or f"the parameter hash {before['key']} -> {after['key']}"


def _unchanged(strategy: Strategy, before: dict[str, Any], by: str) -> None:
    after = identity(strategy)
    if after["key"] != before["key"]:
        raise Failed(f"{by} modified the instance: {_changes(before, after)}; a strategy's calls "
                     "must not modify it (its parameters are fixed once built)")


def check_instance_unchanged(sub: Subject) -> None:
    cases, reps = sub.cases, sub.reps
    before = sub.baseline if sub.baseline is not None else identity(sub.strategy)
    # the calls one by one on a fresh instance of the same parameters, to name the one at fault
    fresh = sub.rebuild(before["params"])
    start = identity(fresh)
    rep = fresh.encode(cases[0])
    _unchanged(fresh, start, "encode")
    index = fresh.prepare(reps)
    _unchanged(fresh, start, "prepare")
    fresh.similarity(rep, index)
    _unchanged(fresh, start, "similarity")
    fresh.diagnose(rep)
    fresh.explain(rep, reps[1], cases[0], cases[1])
    _unchanged(fresh, start, "diagnose or explain")
    # and the instance under check, after every call the checks before this one made
    _unchanged(sub.strategy, before, "a call of the checks before this one (encode, prepare, ...)")


def in_two_threads(work: Callable[[list[int]], T], n: int) -> list[T]:
    """``work(order)`` on two threads started together, one forward, one backward."""
    barrier = threading.Barrier(2)

    def run(order: list[int]) -> T:
        barrier.wait(timeout=60)
        return work(order)

    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = [pool.submit(run, list(range(n))), pool.submit(run, list(range(n))[::-1])]
        return [f.result() for f in futures]


def check_thread_safe(sub: Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    n = min(len(cases), 4)
    with ThreadPoolExecutor(max_workers=1) as pool:      # another thread, alone: no race yet
        alone = pool.submit(lambda: [s.encode(cases[i]) for i in range(n)]).result()
    for i in range(n):
        problem = difference(reps[i], alone[i])
        require(problem is None, f"demonstration {i} encoded on another thread (alone, nothing "
                f"running beside it) differs from an encode on the calling thread: {problem}; "
                "encode must not depend on the thread it runs on")
    for t, got in enumerate(in_two_threads(lambda order: {i: s.encode(cases[i]) for i in order}, n)):
        for i in range(n):
            problem = difference(reps[i], got[i])
            require(problem is None, f"two threads encoding at once: demonstration {i} on thread {t} "
                    f"differs from a serial encode: {problem}")
    prepared = sub.prepared
    serial = [sub.scores(r, prepared) for r in reps]
    for t, got in enumerate(in_two_threads(lambda order: {i: sub.scores(reps[i], prepared)
                                                          for i in order}, len(reps))):
        for i in range(len(reps)):
            require(close(serial[i], got[i]), f"two threads scoring at once against one prepared "
                    f"index: case {i} on thread {t} scores {got[i]}, serially {serial[i]}")
    # each index scored by two targets: a score per case, so any case indexed otherwise shows
    for t, index in enumerate(in_two_threads(lambda order: s.prepare(reps), len(reps))):
        for i in sorted({0, len(reps) - 1}):
            got = sub.scores(reps[i], index)
            require(close(serial[i], got), f"two threads preparing at once: case {i} against the "
                    f"index prepared on thread {t} scores {got}, against one prepared serially "
                    f"{serial[i]}")
