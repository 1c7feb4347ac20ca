"""What the approximations for large memories cost in accuracy (docs/scaling.md), by
leave-one-out on a library:

    python -m cbr.bench.approx sampling LIBRARY[:M] [N] [RATES...]   fractal feature sampling (r or r/d)
    python -m cbr.bench.approx shortlist LIBRARY [N]              SIFT shortlists vs exact search
    python -m cbr.bench.approx fine LIBRARY[:M] [T]               fractal's fine-level shortlist
    python -m cbr.bench.approx cap LIBRARY[:M] [CAPS...]          SIFT matching's query cap vs none

``sampling`` encodes N cases of the library once (fractal, default config parameters; the
representations are the same at every rate) and indexes them at each rate with the sampling
forced on (``sample_min_cases`` 0); it prints top-1 leave-one-out accuracy, index size and query
time per rate. ``shortlist`` forces the SIFT
shortlists on (``ann_min_cases`` / ``shortlist_min_cases`` 0) and prints, per setting, how often
the top-1 case equals exact search's and both accuracies. ``fine`` indexes M cases with the
default config's fractal parameters (so above ``sample_min_cases`` the index is the sampled one
a memory of that size has) and compares, for T targets drawn from them (seed 0, each left out
of its own ranking), the top-1 case with the fine-level shortlist on (the default) and off
(``shortlist: 0``), and their query times. ``cap`` compares SIFT matching's leave-one-out
top-1 case at each ``query_cap`` with no cap (``query_cap: 0``), at the default config's other
parameters (so above ``ann_min_cases`` with the shortlist), and the query times.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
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
    memory = CaseMemory(cases, Config.default(), Store(f"{root}/{STORE_NAME}"), Path(root), "x")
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
    lib_cases = CaseMemory(cases, Config.default(), Store(f"{root}/{STORE_NAME}"), Path(root), "x")
    settings = {"sift-matching": [dict(shortlist=s, ann_neighbours=k, ann_probe=p)
                                  for s, k, p in ((100, 8, 4), (125, 8, 4), (150, 4, 4),
                                                  (150, 8, 4), (150, 8, 8), (200, 8, 4))],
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


def fine(library: str, targets: int = 100) -> None:

    cases, labels = _cases(library, None)
    root = library.partition(":")[0]
    memory = CaseMemory(cases, Config.default(), Store(f"{root}/{STORE_NAME}"), Path(root), "x",
                        show_progress=False)
    params = Config.default().strategies["fractal"]
    on, off = make_strategy("fractal", params), make_strategy("fractal", dict(params, shortlist=0))
    prepared = on.prepare(memory.cache.lazy("fractal", range(len(cases))))
    picks = sorted(np.random.default_rng(0).choice(len(cases), min(targets, len(cases)), replace=False))
    same, same_label, times = 0, 0, {"on": [], "off": []}
    for i, rep in zip(picks, memory.cache.lazy("fractal", picks)):
        best = {}
        for key, st in (("on", on), ("off", off)):
            t = time.perf_counter()
            s = np.array(st.similarity(rep, prepared), dtype=float)
            times[key].append(1000 * (time.perf_counter() - t))
            s[i] = -np.inf
            best[key] = int(np.argmax(s))
        same += best["on"] == best["off"]
        same_label += labels[best["on"]] == labels[best["off"]]
    print(f"{len(cases)} cases of {library} (shortlisting: {on.shortlisting(len(cases))}), "
          f"{len(picks)} targets: top-1 agreement {100 * same / len(picks):.1f} %, same label "
          f"{100 * same_label / len(picks):.1f} %; query p50 {np.median(times['on']):.1f} ms "
          f"(shortlist {on.shortlist} on the finest {on.shortlist_levels} levels) against "
          f"{np.median(times['off']):.1f} ms")


def cap(library: str, caps: Sequence[int] = (150, 200, 256)) -> None:
    cases, labels = _cases(library, None)
    root = library.partition(":")[0]
    memory = CaseMemory(cases, Config.default(), Store(f"{root}/{STORE_NAME}"), Path(root), "x",
                        show_progress=False)
    params = Config.default().strategies["sift-matching"]
    reps = memory.cache.lazy("sift-matching", range(len(cases)))
    hit = np.array([max(len(r["initial/descriptors"]), len(r["final/descriptors"])) for r in reps])
    exact, ms0 = _loo(make_strategy("sift-matching", dict(params, query_cap=0)), reps, labels)
    print(f"{len(cases)} cases of {library}: no cap top-1 {100 * np.mean(labels[exact] == labels):.1f} %, "
          f"{ms0:.1f} ms a query")
    for c in caps:
        best, ms = _loo(make_strategy("sift-matching", dict(params, query_cap=int(c))), reps, labels)
        same = np.array(best) == np.array(exact)
        capped = hit > c
        print(f"  query_cap {c}: {int(capped.sum())} targets capped; top-1 agreement "
              f"{100 * same.mean():.1f} % (of the capped {100 * same[capped].mean() if capped.any() else 100:.1f} %), "
              f"top-1 {100 * np.mean(labels[best] == labels):.1f} %, {ms:.1f} ms a query")


if __name__ == "__main__":
    what, lib, *rest = sys.argv[1:]
    if what == "sampling":
        sampling(lib, int(rest[0]) if rest else 400, rest[1:] or ("1", "0.25", "0.125", "0.0625"))
    elif what == "shortlist":
        shortlist(lib, int(rest[0]) if rest else None)
    elif what == "fine":
        fine(lib, int(rest[0]) if rest else 100)
    elif what == "cap":
        cap(lib, [int(v) for v in rest] or (150, 200, 256))
    else:
        raise SystemExit(__doc__)
