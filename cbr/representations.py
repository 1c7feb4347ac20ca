"""RepresentationCache: every strategy's representations of a case set, held or in the store.

One job: a demonstration's representation under a strategy (or any ``Encoder``), encoded once
and cached by image content (cbr/store.py). Cases' representations are held in memory once
read, aligned with the case set (cbr/caseset.py) and remapped when it changes; an index build
reads them a chunk at a time instead (``lazy``). It is also the narrow ``SignalSource`` a
selector reads (cbr/protocols.py): the configured strategies and ``cached_encode``.

>>> import numpy as np
>>> from cbr.case import Case
>>> from cbr.caseset import CaseSet
>>> from cbr.store import Store
>>> from dataclasses import dataclass
>>> from cbr.protocols import Field, StrategyBase
>>> @dataclass
... class Mean(StrategyBase):
...     name = "mean"
...     def encode(self, d): return {"v": np.array([d.initial.image.mean()])}
...     def layout(self): return {"v": Field("float64", (1,))}
>>> img = np.full((8, 8, 3), 7, np.uint8)
>>> cases = CaseSet([Case(img, img, id="a", label="x")])
>>> cache = RepresentationCache({"mean": Mean()}, cases, Store(None), show_progress=False)
>>> cache.all("mean")[0]["v"].tolist()
[7.0]
"""

from __future__ import annotations

import logging
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable, Iterable, Iterator, Mapping, Sequence

from tqdm import tqdm

from cbr.case import Case, Demonstration
from cbr.caseset import CaseSet
from cbr.errors import ConfigError, InputError, UnreadableCase
from cbr.protocols import Encoder, Representation, Strategy
from cbr.store import Store

log = logging.getLogger(__name__)
TARGET_KEY = "@target"


class RepresentationCache:
    """Representations of ``cases`` under each of ``strategies``, through ``store``."""

    def __init__(self, strategies: Mapping[str, Strategy], cases: CaseSet, store: Store,
                 show_progress: bool = True):
        self.strategies = dict(strategies)
        self.cases = cases
        self.store = store
        self.show_progress = show_progress
        #: per strategy, the representation held for each case position (None: not read yet)
        self.held: dict[str, list[Representation | None]] = \
            {n: [None] * len(cases) for n in self.strategies}

    def strategy(self, name: str) -> Strategy:
        if name not in self.strategies:
            raise ConfigError(f"strategy {name!r} is not configured; configured: "
                              f"{', '.join(self.strategies)}")
        return self.strategies[name]

    # -- following the case set -------------------------------------------------------------
    def added(self) -> None:
        """The case set grew by one case (at its end)."""
        for reps in self.held.values():
            reps.append(None)

    def remap(self, mapping: Sequence[int | None] | None) -> None:
        """The case set changed (``CaseSet.replace``): keep what ``mapping`` says still holds."""
        if mapping is None:
            return
        self.held = {n: [reps[i] if i is not None else None for i in mapping]
                     for n, reps in self.held.items()}

    def put(self, name: str, position: int, rep: Representation) -> None:
        """A case's representation computed elsewhere (a retain): held and stored."""
        case = self.cases.cases[position]
        self.held[name][position] = rep
        self.store.put_many(self.strategies[name], [(case.id, case.digest(), rep)])

    def for_retain(self, case: Case) -> dict[str, Representation]:
        """A case-to-be's representations: those it was stored with as a target (the usual
        retrieve-revise-retain), the others encoded now."""
        key = (TARGET_KEY, case.digest())
        return {name: self.store.get_many(s, [key]).get(key) or s.encode(case)
                for name, s in self.strategies.items()}

    # -- reading ----------------------------------------------------------------------------
    def all(self, name: str) -> list[Representation]:
        """Every case's representation under one strategy, in case order."""
        return self.at(name, range(len(self.cases)))

    def at(self, name: str, positions: Iterable[int]) -> list[Representation]:
        """The representations of the cases at ``positions`` (held, stored or encoded now, and
        then held)."""
        strategy = self.strategy(name)
        reprs = self.held[name]
        positions = list(positions)
        missing = [i for i in positions if reprs[i] is None]
        if missing:
            found = self.cached_encode(strategy, [self.cases.cases[i] for i in missing])
            for i, rep in zip(missing, found):
                reprs[i] = rep
        if len(positions) == len(reprs):
            return reprs  # type: ignore[return-value]
        return [reprs[i] for i in positions]  # type: ignore[misc]

    def lazy(self, name: str, positions: Iterable[int]) -> "LazyRepresentations":
        return LazyRepresentations(self, name, positions)

    def encode(self, demonstration: Demonstration, name: str) -> Representation:
        """One demonstration's representation under a configured strategy, cached by content."""
        if self.cases.holds(demonstration):
            return self.at(name, [self.cases.index_of(demonstration.id)])[0]  # type: ignore[attr-defined]
        return self.cached_encode(self.strategy(name), [demonstration])[0]

    def encode_target(self, target: Demonstration, names: Sequence[str]) -> dict[str, Representation]:
        """The target's representation for each strategy; the encodings run side by side on
        threads (numpy and OpenCV release the GIL: a cold retrieval waits for the slowest one,
        not for their sum). Each strategy encodes on one thread at a time here."""
        return {n: rep for n, (rep, _) in self.encode_target_then(target, names).items()}

    def encode_target_then(self, target: Demonstration, names: Sequence[str],
                           then: Callable[[str, Representation], Any] | None = None
                           ) -> dict[str, tuple[Representation, Any]]:
        """``encode_target``, and ``then(name, representation)`` run on the thread that encoded
        it, right after (a retrieval scores each strategy there while the other thread encodes
        the next one, instead of scoring them all one after another at the end):
        name -> (representation, what ``then`` returned, or None)."""
        def one(name: str) -> tuple[Representation, Any]:
            rep = self.encode(target, name)
            return rep, (then(name, rep) if then is not None else None)

        if len(names) < 2 or (os.cpu_count() or 1) < 2:
            return {n: one(n) for n in names}
        target.load()
        with ThreadPoolExecutor(max_workers=min(len(names), os.cpu_count() or 1)) as pool:
            futures = {n: pool.submit(one, n) for n in names}
            return {n: futures[n].result() for n in names}

    def cached_encode(self, encoder: Encoder,
                      demonstrations: Sequence[Demonstration]) -> list[Representation]:
        """``encoder.encode`` of each demonstration through the store, for any ``Encoder``.

        A case of this set is stored under its id, any other demonstration as a target; both
        under the image content and the encoder's parameter hash. Misses are encoded with a
        progress bar and written in batches."""
        keys = [(d.id if isinstance(d, Case) and d.id in self.cases else TARGET_KEY, d.digest())
                for d in demonstrations]
        cached = self.store.get_many(encoder, keys)
        out: list[Representation | None] = [cached.get(k) for k in keys]
        todo = [i for i, r in enumerate(out) if r is None]
        log.info("%s: %d of %d representations cached, %d to encode", encoder.name,
                 len(out) - len(todo), len(out), len(todo))
        batch: list[tuple[str, str, Representation]] = []
        bar = tqdm(todo, desc=f"encode {encoder.name}", unit="demo", leave=True,
                   disable=not (self.show_progress and len(todo) > 1))
        for i in bar:
            try:
                out[i] = encoder.encode(demonstrations[i])
            except InputError as exc:
                if batch:                   # what was encoded before it is kept
                    self.store.put_many(encoder, batch)
                d = demonstrations[i]
                message = str(exc) if not isinstance(d, Case) or str(exc).startswith(f"case {d.id}:") \
                    else f"case {d.id}: {exc}"
                if keys[i][0] != TARGET_KEY:  # one of this set's cases: the memory sets it aside
                    raise UnreadableCase(d.id, message) from None  # type: ignore[attr-defined]
                if message != str(exc):
                    raise InputError(message) from None
                raise
            batch.append((keys[i][0], keys[i][1], out[i]))
            if len(batch) >= 50 or i == todo[-1]:
                self.store.put_many(encoder, batch)
                batch = []
        return out  # type: ignore[return-value]


class LazyRepresentations(Sequence):
    """One strategy's representations of some cases, for ``prepare``: those not held are read
    from the store a chunk at a time as they are iterated and not kept, so preparing an index
    over tens of thousands of cases holds one chunk of them (a strategy's ``prepare`` iterates
    once, or once per part it indexes: each pass reads the store again). Those the store lacks
    are encoded (and held) first, as ``RepresentationCache.at`` does."""

    chunk = 64   # the store's point look-ups serve up to this many keys without a table scan

    def __init__(self, cache: RepresentationCache, name: str, positions: Iterable[int]) -> None:
        self.cache, self.name = cache, name
        self.strategy = cache.strategy(name)
        self.positions = list(positions)
        held = cache.held[name]
        loose = [i for i in self.positions if held[i] is None]
        if len(loose) > self.chunk:   # fewer: ``_read`` encodes what it does not find
            stored = cache.store.stored_keys(self.strategy)
            absent = [i for i in loose if self._key(i) not in stored]
            if absent:
                cache.at(name, absent)

    def __len__(self) -> int:
        return len(self.positions)

    def _key(self, i: int) -> tuple[str, str]:
        return self.cache.cases.cases[i].id, self.cache.cases.digests()[i]

    def _read(self, positions: Sequence[int]) -> list[Representation]:
        held = self.cache.held[self.name]
        loose = [i for i in positions if held[i] is None]
        found = {}
        if loose:
            keys = {i: self._key(i) for i in loose}
            got = self.cache.store.get_many(self.strategy, list(keys.values()))
            found = {i: got[k] for i, k in keys.items() if k in got}
            if len(found) < len(loose):      # gone from the store since: encoded again, held
                again = [i for i in loose if i not in found]
                found.update(zip(again, self.cache.at(self.name, again)))
        return [held[i] if held[i] is not None else found[i] for i in positions]

    def __getitem__(self, i):  # type: ignore[override]
        if isinstance(i, slice):
            return self._read(self.positions[i])
        return self._read([self.positions[i]])[0]

    def __iter__(self) -> Iterator[Representation]:
        for lo in range(0, len(self.positions), self.chunk):
            yield from self._read(self.positions[lo:lo + self.chunk])
