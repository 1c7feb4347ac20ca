"""What the approximations for large memories cost in accuracy (docs/scaling.md), by
leave-one-out on a library:

    python -m cbr.bench.approx sampling LIBRARY[:M] [N] [RATES...]   fractal feature sampling (r or r/d)
    python -m cbr.bench.approx shortlist LIBRARY [N]              SIFT shortlists vs exact search

``sampling`` encodes N cases of the library once (fractal, default config parameters; the
representations are the same at every rate) and indexes them at each rate with the sampling
forced on (``sample_min_cases`` 0); it prints top-1 leave-one-out accuracy, index size and query
time per rate. ``shortlist`` forces the SIFT
shortlists on (``ann_min_cases`` / ``shortlist_min_cases`` 0) and prints, per setting, how often
the top-1 case equals exact search's and both accuracies.
"""

from __future__ import annotations

import sys
import time
from typing import Any, Sequence

import numpy as np

from cbr.config import Config
from cbr.library import load_library
from cbr.memory import CaseMemory
from cbr.registry import make_strategy
from cbr.store import STORE_NAME, Store


def _cases(library: str, n: int | None) -> tuple[list, np.ndarray]:
    """N cases drawn (seed 0) from the library, or from its first M cases with LIBRARY:M."""
    library, _, first = library.partition(":")
    _, cases = load_library(library)
    cases = cases[:int(first)] if first else cases
    if n and n < len(cases):
        cases = [cases[i] for i in np.random.default_rng(0).permutation(len(cases))[:n]]
    return cases, np.array([c.label for c in cases])


def _loo(strategy: Any, reps: Sequence, labels: np.ndarray) -> tuple[list[int], float]:
    prepared = strategy.prepare(reps)
    best, t = [], time.perf_counter()
    for i, rep in enumerate(reps):
        s = np.array(strategy.similarity(rep, prepared), dtype=float)
        s[i] = -np.inf
        best.append(int(np.argmax(s)))
    return best, 1000 * (time.perf_counter() - t) / max(1, len(reps))


def sampling(library: str, n: int | None = 400,
             rates: Sequence[str] = ("1", "0.25", "0.125", "0.0625")) -> None:
    """Each rate is ``r`` (the rare features' share) or ``r/d`` (and the frequent ones')."""
    from cbr.bench.growth import _nbytes

    cases, labels = _cases(library, n)
    root = library.partition(":")[0]
    memory = CaseMemory(cases, Config.default(), Store(f"{root}/{STORE_NAME}"), root, "x")
    reps = memory.representations("fractal")
    params = Config.default().strategies["fractal"]
    print(f"{len(cases)} cases of {library}")
    for rate in rates:
        rare, _, dense = str(rate).partition("/")
        st = make_strategy("fractal", dict(params, sample=float(rare), dense_sample=float(dense or 1),
                                           sample_min_cases=0))
        best, ms = _loo(st, reps, labels)
        mb = _nbytes(st.prepare(reps))[0] / 1e6
        print(f"sample {rate}: leave-one-out top-1 {100 * np.mean(labels[best] == labels):.1f} %, "
              f"index {mb:.0f} MB, query {ms:.1f} ms")


def shortlist(library: str, n: int | None = None) -> None:
    cases, labels = _cases(library, n)
    root = library.partition(":")[0]
    lib_cases = CaseMemory(cases, Config.default(), Store(f"{root}/{STORE_NAME}"), root, "x")
    settings = {"sift-matching": [dict(shortlist=100, ann_neighbours=k, ann_probe=p)
                                  for k, p in ((4, 4), (8, 4), (8, 8), (16, 8))],
                "sift-transformation": [dict(shortlist=s) for s in (30, 60, 100)]}
    floor = {"sift-matching": "ann_min_cases", "sift-transformation": "shortlist_min_cases"}
    for name, variants in settings.items():
        reps = lib_cases.representations(name)
        exact, _ = _loo(make_strategy(name, {"shortlist": 0}), reps, labels)
        print(f"{name}: exact top-1 {100 * np.mean(labels[exact] == labels):.1f} % ({len(reps)} targets)")
        for v in variants:
            best, ms = _loo(make_strategy(name, dict(v, **{floor[name]: 0})), reps, labels)
            agree = np.mean(np.array(best) == np.array(exact))
            print(f"  {v}: agreement {100 * agree:.1f} %, top-1 {100 * np.mean(labels[best] == labels):.1f} %, "
                  f"{ms:.1f} ms a query")


if __name__ == "__main__":
    what, lib, *rest = sys.argv[1:]
    if what == "sampling":
        sampling(lib, int(rest[0]) if rest else 400, rest[1:] or ("1", "0.25", "0.125", "0.0625"))
    elif what == "shortlist":
        shortlist(lib, int(rest[0]) if rest else None)
    else:
        raise SystemExit(__doc__)
