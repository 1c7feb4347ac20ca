"""The checks of what ``encode`` gives: arrays of the declared layout (``encode_layout``), the same
every time and on every instance of the same parameters (``encode_deterministic``), kept by the
representation cache (``store_round_trip``), which tells a blob of another layout apart
(``stale_blob_recomputed``)."""

from __future__ import annotations

from typing import Mapping

import numpy as np

from cbr.config import Config
from cbr.errors import StoreError
from cbr.memory import CaseMemory
from cbr.protocols import check_layout
from cbr.registry import registered
from cbr.store import Store, dumps_representation, loads_representation

from .compare import difference
from .subject import Failed, Subject, require


def check_encode_layout(sub: Subject) -> None:
    layout = sub.strategy.layout()
    for i, rep in enumerate(sub.reps):
        require(isinstance(rep, Mapping), f"encode of demonstration {i} gives a {type(rep).__name__}, "
                "not a mapping of names to arrays")
        bad = [k for k, v in rep.items() if not isinstance(v, np.ndarray)]
        require(not bad, f"demonstration {i}: field {bad[:1]} is not a numpy array")
        problem = check_layout(rep, layout)
        require(problem is None, f"demonstration {i}: {problem}")


def check_encode_deterministic(sub: Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    for i in sorted({0, len(cases) - 1}):
        problem = difference(reps[i], s.encode(cases[i]))
        require(problem is None, f"demonstration {i} encoded twice: {problem}")
    fresh = sub.rebuild(s.get_params())
    problem = difference(reps[0], fresh.encode(cases[0]))
    require(problem is None, f"a fresh instance of the same parameters (a worker process) encodes "
            f"demonstration 0 otherwise: {problem}")


def check_store_round_trip(sub: Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    layout = s.layout()
    for i, rep in enumerate(reps):
        try:
            back = loads_representation(dumps_representation(rep))
        except StoreError as exc:
            raise Failed(f"demonstration {i}: the representation cache refuses it ({exc})") from None
        problem = difference(rep, back) or check_layout(back, layout)
        require(problem is None, f"demonstration {i} read back from the cache: {problem}")
    store = Store(None)
    try:
        store.put_many(s, [(c.id, c.digest(), r) for c, r in zip(cases, reps)])
        got = store.get_many(s, [(c.id, c.digest()) for c in cases])
    finally:
        store.close()
    for i, c in enumerate(cases):
        rep = got.get((c.id, c.digest()))
        require(rep is not None, f"demonstration {i}: the cache does not give back what was stored")
        problem = difference(reps[i], rep)
        require(problem is None, f"demonstration {i} stored and read: {problem}")


def check_stale_blob_recomputed(sub: Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    case = cases[0]
    key = (case.id, case.digest())
    wrong = {"not-" + k: v for k, v in reps[0].items()}
    store = Store(None)
    try:
        store.put_many(s, [(key[0], key[1], wrong)])
        require(key not in store.get_many(s, [key]), "a cached blob of another layout is used: "
                "its declared layout does not tell it apart")
        if not registered(s):
            return
        memory = CaseMemory.from_cases(cases[:2], Config.from_dict({"strategies": {s.name: s.get_params()}}))
        mine = memory.strategies[s.name]
        memory.store.put_many(mine, [(key[0], key[1], wrong), (cases[1].id, cases[1].digest(), reps[1])])
        rep = memory.representations(s.name)[0]
        problem = check_layout(rep, s.layout()) or difference(reps[0], rep)
        require(problem is None, f"a memory reading a cached blob of another layout gives {problem}")
    finally:
        store.close()
