"""``vcbr bench``: speed figures printed as ratios measured in one run (the machines are shared).

1. Encoding one demonstration (the first bundled case, 300 x 180) with the fractal strategy at
   its default parameters against OpenCV SIFT ``detectAndCompute`` on the same two images; runs
   alternate so both see the same machine load, and the ratio of medians is reported.
2. Comparing one target with N encoded cases (default 1,000) per strategy: a synthetic library of
   N distinct demonstrations is rendered once into ~/.cache/visual-cbr (or $VCBR_BENCH_DIR),
   encoded through the normal cache, and each strategy's ``similarity`` is timed over several
   targets (median). Index build (``prepare``) time and index memory are printed too.
"""

from __future__ import annotations

import math
import os
import statistics
import time
from pathlib import Path

import cv2
import numpy as np

from cbr.case import to_grey, to_working_size
from cbr.config import Config

REPO = Path(__file__).resolve().parent.parent


def _bench_pair():
    from cbr.library import load_library

    lib = REPO / "cases" / "tabletop"
    _, cases = load_library(lib)
    return cases[0]


def _nbytes(obj, seen=None) -> int:
    seen = seen if seen is not None else set()
    if id(obj) in seen:
        return 0
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        return obj.nbytes
    if isinstance(obj, dict):
        return sum(_nbytes(v, seen) for v in obj.values())
    if isinstance(obj, (list, tuple)):
        return sum(_nbytes(v, seen) for v in obj)
    if hasattr(obj, "__dict__"):
        return sum(_nbytes(v, seen) for v in vars(obj).values())
    return 0


def encode_ratio(repeat: int) -> dict[str, float]:
    from strategies.fractal import FractalStrategy

    case = _bench_pair()
    si, sf = case.initial.image, case.final.image
    fractal = FractalStrategy()
    sift = cv2.SIFT_create()
    gi, gf = (to_grey(to_working_size(im, (300, 180))) for im in (si, sf))
    fractal.encode(case), sift.detectAndCompute(gi, None)  # warm up
    tf, ts = [], []
    for _ in range(repeat):
        t = time.perf_counter()
        fractal.encode_images(si, sf)
        tf.append(time.perf_counter() - t)
        t = time.perf_counter()
        sift.detectAndCompute(gi, None)
        sift.detectAndCompute(gf, None)
        ts.append(time.perf_counter() - t)
    f, s = statistics.median(tf), statistics.median(ts)
    return {"fractal_ms": 1000 * f, "sift_ms": 1000 * s, "ratio": f / s, "case": case.id}


def comparison_times(n_cases: int, repeat: int) -> dict[str, dict[str, float]]:
    from cbr.memory import CaseMemory
    from cbr.tabletop import KINDS, ORIENTATIONS, SKILLS, generate_library

    base = Path(os.environ.get("VCBR_BENCH_DIR", Path.home() / ".cache" / "visual-cbr"))
    participants = math.ceil(n_cases / (len(SKILLS) * len(KINDS) * len(ORIENTATIONS)))
    lib = base / f"bench-{participants}p"
    if not (lib / "cases.yaml").exists():
        print(f"rendering a {participants}-participant library into {lib} (once)")
        generate_library(lib, seed=99, participants=participants)
    from cbr.library import load_library
    from cbr.store import STORE_NAME, Store

    _, cases = load_library(lib)
    memory = CaseMemory(cases[:n_cases], Config.default(), Store(lib / STORE_NAME), lib, "bench")
    memory.encode_all()
    out = {}
    rng = np.random.default_rng(0)
    targets = rng.choice(n_cases, size=min(n_cases, max(3, repeat)), replace=False)
    for name, strategy in memory.strategies.items():
        reps = memory.representations(name)
        t = time.perf_counter()
        prepared = strategy.prepare(reps)
        build = time.perf_counter() - t
        strategy.similarity(reps[int(targets[0])], prepared)  # warm up
        times = []
        for i in targets:
            t = time.perf_counter()
            strategy.similarity(reps[int(i)], prepared)
            times.append(time.perf_counter() - t)
        out[name] = {"ms": 1000 * statistics.median(times), "prepare_s": build,
                     "index_mb": _nbytes(prepared) / 1e6}
    return out


TARGETS_MS = {"fractal": 50.0, "sift-matching": 2000.0, "sift-transformation": 1000.0}


def run_bench(n_cases: int = 1000, repeat: int = 5) -> int:
    r = encode_ratio(max(3, repeat * 2))
    print(f"encode one demonstration ({r['case']}, 300 x 180), median of {max(3, repeat * 2)} alternating runs")
    print(f"  fractal encode, default parameters   {r['fractal_ms']:8.1f} ms")
    print(f"  SIFT detectAndCompute, S_i + S_f      {r['sift_ms']:8.1f} ms")
    print(f"  ratio fractal / SIFT                  {r['ratio']:8.2f} x   (target <= 3 x)")
    times = comparison_times(n_cases, repeat)
    print(f"compare one target with {n_cases} encoded cases (median over targets)")
    for name, t in times.items():
        print(f"  {name:<22} {t['ms']:9.1f} ms  (target < {TARGETS_MS.get(name, float('nan')):.0f} ms;"
              f" index build {t['prepare_s']:.1f} s, {t['index_mb']:.0f} MB)")
    return 0
