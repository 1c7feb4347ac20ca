"""Speed figures printed as ratios measured in one run (the machines are shared), each beside
its target from configs/bench.yaml and whether it was met.

1. Encoding one demonstration with the target's strategy at its default parameters against
   OpenCV SIFT ``detectAndCompute`` on the same two images at that strategy's working size;
   runs alternate so both see the same machine load, and the ratio of medians is reported.
2. Comparing one target with N encoded cases (default 1,000) per strategy of the default
   config, and the peak memory of the process holding every index: cbr/bench/growth.py (a
   synthetic library of N distinct demonstrations rendered once into ~/.cache/visual-cbr or
   $VCBR_BENCH_DIR, encoded through the normal cache, indexes prepared from representations
   read lazily). ``--json FILE`` writes those figures.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from cbr.case import to_grey, to_working_size
from cbr.config import Config, read_yaml, shipped
from cbr.bench.growth import bench_library, encode_missing_in_child, measure
from cbr.library import load_library
from cbr.registry import make_strategy


#: how a unit reads in a sentence
UNIT_WORDS = {"x": "times", "ms": "ms", "MB": "MB"}


@dataclass
class Check:
    """One measured figure against its target (an upper bound): ``what`` says in words what was
    measured, ``sentence`` the figure, the target and whether it was met."""

    what: str
    value: float
    target: float
    unit: str

    @property
    def met(self) -> bool:
        return self.value <= self.target

    @property
    def verdict(self) -> str:
        return "met" if self.met else "NOT met"

    def measured(self) -> str:
        return f"{self.value:.2f} {UNIT_WORDS.get(self.unit, self.unit)}"

    def bound(self) -> str:
        return f"at most {self.target:g} {UNIT_WORDS.get(self.unit, self.unit)}"

    def sentence(self) -> str:
        """E.g. 'fractal, one target compared with 1000 cases: 39.50 ms; target at most 100 ms:
        met'."""
        return f"{self.what}: {self.measured()}; target {self.bound()}: {self.verdict}"


def encode_ratio(strategy_name: str, repeat: int, lib: Path) -> dict[str, Any]:
    _, cases = load_library(lib)
    case = cases[0]
    strategy = make_strategy(strategy_name)
    si, sf = case.initial.image, case.final.image
    size = tuple(int(v) for v in getattr(strategy, "working_size", si.shape[1::-1]))
    sift = cv2.SIFT_create()
    gi, gf = (to_grey(to_working_size(im, size)) for im in (si, sf))
    strategy.encode(case), sift.detectAndCompute(gi, None)  # warm up
    tf, ts = [], []
    for _ in range(repeat):
        t = time.perf_counter()
        strategy.encode(case)
        tf.append(time.perf_counter() - t)
        t = time.perf_counter()
        sift.detectAndCompute(gi, None)
        sift.detectAndCompute(gf, None)
        ts.append(time.perf_counter() - t)
    f, s = statistics.median(tf), statistics.median(ts)
    return {"strategy_ms": 1000 * f, "sift_ms": 1000 * s, "ratio": f / s, "case": case.id,
            "size": size, "runs": repeat}


def run_bench(n_cases: int = 1000, repeat: int = 5, markdown: bool = False,
              check: bool = False, targets: dict[str, Any] | None = None,
              json_path: str | None = None, config_path: str | None = None, serve: bool = True) -> int:
    """Print the figures and their targets (default: configs/bench.yaml); with ``check``, 1 when
    a target is missed; with ``json_path``, also write cbr/bench/growth.py's figures there, and
    with ``serve`` as well those of the N cases served by ``vcbr serve`` (cbr/bench/served.py)."""
    targets = targets or read_yaml(shipped("bench.yaml"), "bench targets")
    figures = measure_speed(n_cases, repeat, targets["encode"]["strategy"], config_path,
                            serve=serve and json_path is not None)
    if figures is None:
        print("bench: encoding the library failed", file=sys.stderr)
        return 1
    if json_path:
        Path(json_path).write_text(json.dumps(figures["growth"], indent=2) + "\n")
    return judge(figures, targets, markdown, check)


def measure_speed(n_cases: int, repeat: int, encode_strategy: str, config_path: str | None = None,
                  serve: bool = False) -> dict[str, Any] | None:
    """The figures ``run_bench`` judges: the encoding ratio of ``encode_strategy`` and
    cbr/bench/growth.py's figures of ``n_cases`` cases; None when the library cannot be encoded."""
    lib = bench_library(n_cases)
    if not encode_missing_in_child(n_cases, config_path):
        return None
    enc = encode_ratio(encode_strategy, max(3, repeat * 2), lib)
    growth = measure(n_cases, targets=max(20, 4 * repeat), config_path=config_path, serve=serve)
    growth["config"] = config_path or "default"
    return {"cases": n_cases, "encode": enc, "growth": growth}


def judge(figures: dict[str, Any], targets: dict[str, Any], markdown: bool = False,
          check: bool = False) -> int:
    """Print ``measure_speed``'s figures against ``targets``; with ``check``, 1 when one is missed."""
    n_cases, enc, growth = figures["cases"], figures["encode"], figures["growth"]
    checks = [Check(f"encoding one demonstration with {targets['encode']['strategy']}, as a multiple "
                    "of the time OpenCV SIFT detectAndCompute takes on its two images",
                    enc["ratio"], float(targets["encode"]["max_ratio"]), "x")]
    times = {name: {"ms": s["query_ms_p50"], "prepare_s": s["index_build_s"],
                    "index_mb": s["index_mb"] + s["disk_mb"]}
             for name, s in growth["strategies"].items()}
    for name, t in times.items():
        if name in targets["query_ms"]:
            checks.append(Check(f"{name}, one target compared with {n_cases} cases (median)", t["ms"],
                                float(targets["query_ms"][name]), "ms"))
    checks.append(Check(f"peak memory of the process holding every index of {n_cases} cases",
                        growth["rss_mb"], float(targets["rss_mb"]), "MB"))
    w, h = enc["size"]
    item, indent = ("- ", "- ") if markdown else ("", "  ")   # Markdown: a list, then the table
    print(f"{item}encoding one demonstration ({enc['case']}, {w} x {h}), median of {enc['runs']} alternating "
          f"runs: {targets['encode']['strategy']} {enc['strategy_ms']:.1f} ms, OpenCV SIFT on its two "
          f"images {enc['sift_ms']:.1f} ms")
    for name, t in times.items():
        print(f"{indent}{name}: its index of {n_cases} cases built in {t['prepare_s']:.1f} s, "
              f"{t['index_mb']:.0f} MB")
    met = sum(c.met for c in checks)
    summary = (f"{met} of {len(checks)} targets met (the project's own speed targets, "
               "configs/bench.yaml; `vcbr bench --check` exits 1 when one is not met)")
    if markdown:
        print(f"- {summary}")
        print("\n| what was measured | measured | target | met |\n|---|---|---|---|")
        for c in checks:
            print(f"| {c.what} | {c.measured()} | {c.bound()} | {'yes' if c.met else '**no**'} |")
    else:
        print("against the targets:")
        for c in checks:
            print(f"  {c.sentence()}")
        print(summary)
    return 1 if check and not all(c.met for c in checks) else 0
