"""`vcbr bench --cases N --json FILE`: how query time, index size and memory grow with the memory.

A library of N distinct synthetic demonstrations is rendered once into ~/.cache/visual-cbr (or
$VCBR_BENCH_DIR) and encoded through the normal representation cache (only what is missing,
on every core, in a child process). Then, strategy after strategy of the config, a child process
prepares the index from representations read lazily from the cache (never all of them at once,
``RepresentationCache.lazy``) and saves it as a memory saves its index
(cbr/segments.py); the measuring process loads each saved index memory-mapped, as a memory
opened later or a server does, and compares one target at a time with all N cases. Every index
stays loaded until the end, so the resident figure is that of all of them together, without the
scratch memory of building them (a service loads its saved index; it does not build it at
start).

Figures per strategy: ``query_ms_p50`` / ``query_ms_p95`` over the targets (``similarity``
against all N cases; targets are cases of the library, so their own row is one of the N),
``index_build_s`` and ``build_rss_mb`` (the child's ``prepare`` and its peak resident set),
``index_mb`` (the index's arrays, all memory-mapped from the saved file: only the pages a query
touches become resident) and ``disk_mb`` (arrays in a file of the index's own, ``np.memmap``:
0 for a loaded index); ``encode_ms`` per demonstration per strategy (median over a few); ``rss_mb``: the
measuring process's peak resident set (``ru_maxrss``: pages of mapped files it touched count).
Then the N cases are served by a real ``vcbr serve`` process (cbr/bench/served.py): ``serve``
(retrieve p50/p95 with one client, retrievals a second with four) and ``retain_ms_p50`` (a new
case into the N-case memory, over HTTP, indexes saved).
"""

from __future__ import annotations

import json
import math
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from cbr.config import Config
from cbr.datasets.tabletop import KINDS, ORIENTATIONS, SKILLS, generate_library
from cbr.library import load_library
from cbr.memory import CaseMemory
from cbr.segments import Segment, StrategyIndex
from cbr.store import STORE_NAME, Store

def _nbytes(obj: Any, seen: set | None = None) -> tuple[int, int]:
    """(bytes of the index's arrays, bytes of arrays in a file of the index's own, ``np.memmap``)
    of a prepared index."""
    seen = seen if seen is not None else set()
    if id(obj) in seen:
        return 0, 0
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        return (0, obj.nbytes) if isinstance(obj, np.memmap) else (obj.nbytes, 0)
    if isinstance(obj, dict):
        parts = [_nbytes(v, seen) for v in obj.values()]
    elif isinstance(obj, (list, tuple)):
        parts = [_nbytes(v, seen) for v in obj]
    elif hasattr(obj, "__dict__"):
        parts = [_nbytes(v, seen) for k, v in vars(obj).items() if not k.startswith("_")]
    else:
        return 0, 0
    return sum(p[0] for p in parts), sum(p[1] for p in parts)


def bench_library(n_cases: int) -> Path:
    """A rendered library of at least ``n_cases`` distinct demonstrations, cached on disk: the
    smallest one already there that is large enough (so 1,000, 3,000 and 10,000 cases can be
    the first cases of one library, encoded once), else a new one."""
    base = Path(os.environ.get("VCBR_BENCH_DIR", Path.home() / ".cache" / "visual-cbr"))
    per = len(SKILLS) * len(KINDS) * len(ORIENTATIONS)
    found = sorted((int(p.name[6:-1]), p) for p in base.glob("bench-*p")
                   if p.name[6:-1].isdigit() and (p / "cases.yaml").exists())
    for participants, lib in found:
        if participants * per >= n_cases:
            return lib
    participants = max(1, math.ceil(n_cases / per))
    lib = base / f"bench-{participants}p"
    print(f"rendering a {participants}-participant library into {lib} (once)", file=sys.stderr)
    generate_library(lib, seed=99, participants=participants)
    return lib


def library_cases(n_cases: int) -> tuple[Path, list]:
    lib = bench_library(n_cases)
    _, cases = load_library(lib)
    if len(cases) < n_cases:
        raise RuntimeError(f"{lib} holds {len(cases)} cases, fewer than {n_cases}")
    return lib, cases[:n_cases]


def _memory(n_cases: int, config: Config | None) -> tuple[Path, CaseMemory]:
    lib, cases = library_cases(n_cases)
    return lib, CaseMemory(cases, config or Config.default(), Store(lib / STORE_NAME), lib, "bench",
                           show_progress=False)


def encode_missing(n_cases: int, config_path: str | None = None, workers: int | None = None) -> str:
    """Encode the library's missing representations into its cache (``vcbr encode``'s path, on
    ``workers`` processes, default one per core, not ``--workers``' most); returns its one-line summary."""
    from cbr.encoding import encode_missing as encode, max_workers

    _, memory = _memory(n_cases, _config(config_path))
    report = encode(memory, workers=workers or min(max_workers(), os.cpu_count() or 1), show_progress=True)
    return report.summary()


def encode_times(memory: CaseMemory, repeat: int = 5) -> dict[str, float]:
    """Median ms to encode one demonstration, per strategy (a few of the library's cases)."""
    out = {}
    for name, strategy in memory.strategies.items():
        times = []
        for case in memory.cases[:repeat]:
            t = time.perf_counter()
            strategy.encode(case)
            times.append(time.perf_counter() - t)
        out[name] = round(1000 * statistics.median(times), 1)
    return out


def build_saved(n_cases: int, config_path: str | None, name: str, folder: str) -> dict[str, float]:
    """Prepare one strategy's index over the first ``n_cases`` cases from representations read
    lazily, and save it in ``folder`` as a memory saves its index; run in a child process by
    ``measure``. Returns the seconds ``prepare`` took and this process's peak resident MB."""
    _, memory = _memory(n_cases, _config(config_path))
    strategy = memory.strategies[name]
    reps = memory.cache.lazy(name, range(len(memory.cases)))
    t = time.perf_counter()
    prepared = strategy.prepare(reps)
    build = time.perf_counter() - t
    index = StrategyIndex(strategy, folder)
    index.segments = [Segment(list(memory.digests()), prepared, np.ones(len(memory.cases), bool))]
    index.save()
    return {"index_build_s": round(build, 1), "build_rss_mb": _own_peak_mb()}


def _own_peak_mb() -> float:
    """This process's peak resident MB since it started: Linux's VmHWM (``ru_maxrss`` keeps,
    across the exec that started a child, the peak of the parent it was forked from)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return round(int(line.split()[1]) / 1024, 1)
    except OSError:
        pass
    return _peak_mb(resource.RUSAGE_SELF)


def _config(path: str | None) -> Config | None:
    return Config.load(path) if path else None


def _peak_mb(who: int) -> float:
    return round(resource.getrusage(who).ru_maxrss / 1024, 1)


def _in_child(call: str, *args: Any) -> Any:
    """``cbr.bench.growth.<call>(*args)`` in a child process; its JSON result (None: it failed)."""
    code = ("import json, sys; from cbr.bench import growth; "
            f"print(json.dumps(growth.{call}(*json.loads(sys.argv[1]))))")
    run = subprocess.run([sys.executable, "-c", code, json.dumps(args)], stdout=subprocess.PIPE,
                         text=True)
    if run.returncode != 0:
        return None
    return json.loads(run.stdout.strip().splitlines()[-1])


def measure(n_cases: int, targets: int = 20, config_path: str | None = None,
            serve: bool = True) -> dict[str, Any]:
    """The figures of this module's docstring, as a JSON-ready dict; with ``serve``, also
    ``retain_ms_p50`` and ``serve`` (cbr/bench/served.py: a real ``vcbr serve`` of the N cases)."""
    lib, memory = _memory(n_cases, _config(config_path))
    rng = np.random.default_rng(0)
    picks = sorted(rng.choice(n_cases, size=min(n_cases, targets + 1), replace=False).tolist())
    result: dict[str, Any] = {"cases": n_cases, "library": str(lib), "targets": len(picks) - 1,
                              "cpus": os.cpu_count(), "strategies": {}}
    result["encode_ms"] = encode_times(memory)
    kept = {}
    with tempfile.TemporaryDirectory(prefix=".bench-index-", dir=lib) as folder:
        for name, strategy in memory.strategies.items():
            built = _in_child("build_saved", n_cases, config_path, name, folder)
            index = StrategyIndex(strategy, folder)
            if built is None or not index.load():
                raise RuntimeError(f"bench: {name}: the index was not built and saved")
            prepared = kept[name] = index.segments[0].prepared
            target_reps = memory.cache.lazy(name, picks)[:]
            strategy.similarity(target_reps[0], prepared)       # warm-up: first-touch costs
            times = []
            for rep in target_reps[1:]:
                t = time.perf_counter()
                strategy.similarity(rep, prepared)
                times.append(1000 * (time.perf_counter() - t))
            in_memory, on_disk = _nbytes(prepared)
            result["strategies"][name] = {
                "query_ms_p50": round(float(np.percentile(times, 50)), 3),
                "query_ms_p95": round(float(np.percentile(times, 95)), 3),
                **built, "index_mb": round(in_memory / 1e6, 1), "disk_mb": round(on_disk / 1e6, 1)}
            print(f"{name}: built in {built['index_build_s']:.1f} s (child peak "
                  f"{built['build_rss_mb']:.0f} MB), {in_memory / 1e6:.0f} MB mapped "
                  f"(+{on_disk / 1e6:.0f} MB own file); query p50 "
                  f"{result['strategies'][name]['query_ms_p50']} ms", file=sys.stderr)
        result["rss_mb"] = _peak_mb(resource.RUSAGE_SELF)
        del kept, prepared, index
        if serve:
            from cbr.bench.served import measure as measure_served

            served = measure_served(lib, n_cases, Path(folder), config_path)
            result["retain_ms_p50"] = served.pop("retain_ms_p50")
            result["serve"] = served
            print(f"served: retrieve p50 {served['retrieve_ms_p50']} ms, p95 "
                  f"{served['retrieve_ms_p95']} ms, {served['rps']} retrievals/s with "
                  f"{served['clients']} clients; retain p50 {result['retain_ms_p50']} ms",
                  file=sys.stderr)
    result["load_average"] = [round(v, 2) for v in os.getloadavg()]
    return result


def encode_missing_in_child(n_cases: int, config_path: str | None = None) -> bool:
    """``encode_missing`` in a child process, so that encoding's memory is not the measuring
    process's; True when it succeeded."""
    summary = _in_child("encode_missing", n_cases, config_path)
    if summary is not None:
        print(summary, file=sys.stderr)
    return summary is not None


def growth_table(paths: Sequence[str]) -> str:
    """Markdown: the figures of several ``--json`` files side by side, and per figure the
    exponent b of a least-squares fit figure ~ a N^b (1: linear in the memory's size)."""
    runs = sorted((json.loads(Path(p).read_text()) for p in paths), key=lambda r: r["cases"])
    names = list(runs[0]["strategies"])
    head = "| figure | " + " | ".join(f"{r['cases']:,} cases" for r in runs) + " | growth N^b |"
    lines = [head, "|---" * (len(runs) + 2) + "|"]
    n = np.log([r["cases"] for r in runs])

    def row(label: str, values: list[float]) -> None:
        ok = len(runs) > 1 and all(v > 0 for v in values)
        b = f"{np.polyfit(n, np.log(values), 1)[0]:.2f}" if ok else "-"
        lines.append(f"| {label} | " + " | ".join(f"{v:g}" for v in values) + f" | {b} |")

    row("peak resident MB (whole process)", [r["rss_mb"] for r in runs])
    for name in names:
        for key, label in (("query_ms_p50", "query p50 ms"), ("query_ms_p95", "query p95 ms"),
                           ("index_mb", "index MB (mapped)"), ("index_build_s", "index build s"),
                           ("build_rss_mb", "index build peak MB (child process)")):
            if all(key in r["strategies"][name] for r in runs):
                row(f"{name}: {label}", [r["strategies"][name][key] for r in runs])
    for name in runs[0].get("encode_ms", {}):
        if all(name in r.get("encode_ms", {}) for r in runs):
            row(f"{name}: encode ms a demonstration", [r["encode_ms"][name] for r in runs])
    return "\n".join(lines)


if __name__ == "__main__":   # python -m cbr.bench.growth out-1000.json out-3000.json ...
    print(growth_table(sys.argv[1:]))
