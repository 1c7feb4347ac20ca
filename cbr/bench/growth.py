"""`vcbr bench --cases N --json FILE`: how query time, index size and memory grow with the memory.

One process, as a retrieval service would be: a library of N distinct synthetic demonstrations
is rendered once into ~/.cache/visual-cbr (or $VCBR_BENCH_DIR) and encoded through the normal
representation cache (only what is missing is encoded); then, strategy after strategy of the
config, the index is prepared from representations read lazily from the cache (never all of
them at once), and one target at a time is compared with all N cases. Every index stays in
memory until the end, so the resident figure is that of all of them together.

Figures per strategy: ``query_ms_p50`` / ``query_ms_p95`` over the targets (``similarity``
against all N cases; targets are cases of the library, so their own row is one of the N),
``index_build_s`` (``prepare``), ``index_mb`` (arrays in memory) and ``disk_mb`` (arrays the
index keeps memory-mapped on disk); ``encode_ms`` per demonstration per strategy (median over a
few); ``rss_mb``: the process's peak resident set (``ru_maxrss``), encoding excluded when the
representations were already cached (encoding runs in a child process, see ``run_growth``).
"""

from __future__ import annotations

import json
import math
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Iterator, Sequence

import numpy as np

from cbr.config import Config
from cbr.datasets.tabletop import KINDS, ORIENTATIONS, SKILLS, generate_library
from cbr.library import load_library
from cbr.memory import CaseMemory
from cbr.protocols import Representation
from cbr.store import STORE_NAME, Store

CHUNK = 64   # the store's point look-ups serve up to this many keys without a table scan


class LazyRepresentations(Sequence):
    """One strategy's representations of a memory's cases, read from the store on demand (in
    chunks when iterated), none of them kept."""

    def __init__(self, memory: CaseMemory, name: str) -> None:
        self.memory, self.strategy = memory, memory.strategies[name]
        self.keys = [(c.id, c.digest()) for c in memory.cases]

    def __len__(self) -> int:
        return len(self.keys)

    def _get(self, keys: list[tuple[str, str]]) -> list[Representation]:
        found = self.memory.store.get_many(self.strategy, keys)
        missing = [k for k in keys if k not in found]
        if missing:
            raise RuntimeError(f"{self.strategy.name}: {len(missing)} representations are not "
                               f"cached (first: {missing[0][0]})")
        return [found[k] for k in keys]

    def __getitem__(self, i):  # type: ignore[override]
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        return self._get([self.keys[i]])[0]

    def __iter__(self) -> Iterator[Representation]:
        for lo in range(0, len(self.keys), CHUNK):
            yield from self._get(self.keys[lo:lo + CHUNK])


def _nbytes(obj: Any, seen: set | None = None) -> tuple[int, int]:
    """(bytes in memory, bytes memory-mapped from disk) of the arrays in a prepared index."""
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


def encode_missing(n_cases: int, config: Config | None = None) -> dict[str, int]:
    """Encode the library's missing representations into its cache, in chunks; returns how
    many were encoded per strategy."""
    lib, cases = library_cases(n_cases)
    memory = CaseMemory(cases, config or Config.default(), Store(lib / STORE_NAME), lib, "bench")
    done = {}
    for name, strategy in memory.strategies.items():
        have = memory.store.stored_keys(strategy)
        todo = [c for c in cases if (c.id, c.digest()) not in have]
        print(f"{name}: {len(cases) - len(todo)} of {len(cases)} cached, {len(todo)} to encode",
              file=sys.stderr)
        from tqdm import tqdm

        with tqdm(total=len(todo), desc=f"encode {name}", unit="demo",
                  disable=not todo) as bar:
            memory.show_progress = False
            for lo in range(0, len(todo), CHUNK):
                chunk = todo[lo:lo + CHUNK]
                memory.cached_encode(strategy, chunk)
                for case in chunk:
                    case.initial.release()
                    case.final.release()
                bar.update(len(chunk))
        done[name] = len(todo)
    return done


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


def measure(n_cases: int, targets: int = 20, config: Config | None = None) -> dict[str, Any]:
    """The figures of this module's docstring, as a JSON-ready dict."""
    lib, cases = library_cases(n_cases)
    memory = CaseMemory(cases, config or Config.default(), Store(lib / STORE_NAME), lib, "bench")
    rng = np.random.default_rng(0)
    picks = sorted(rng.choice(n_cases, size=min(n_cases, targets + 1), replace=False).tolist())
    result: dict[str, Any] = {"cases": n_cases, "library": str(lib), "targets": len(picks) - 1,
                              "cpus": os.cpu_count(), "strategies": {}}
    kept = {}
    for name, strategy in memory.strategies.items():
        reps = LazyRepresentations(memory, name)
        t = time.perf_counter()
        prepared = strategy.prepare(reps)
        build = time.perf_counter() - t
        kept[name] = prepared
        target_reps = reps._get([reps.keys[i] for i in picks])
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
            "index_build_s": round(build, 1), "index_mb": round(in_memory / 1e6, 1),
            "disk_mb": round(on_disk / 1e6, 1)}
        print(f"{name}: built in {build:.1f} s, {in_memory / 1e6:.0f} MB "
              f"(+{on_disk / 1e6:.0f} MB on disk); query p50 "
              f"{result['strategies'][name]['query_ms_p50']} ms", file=sys.stderr)
    result["encode_ms"] = encode_times(memory)
    result["rss_mb"] = round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)
    result["load_average"] = [round(v, 2) for v in os.getloadavg()]
    return result


def encode_missing_in_child(n_cases: int, config_path: str | None = None) -> bool:
    """``encode_missing`` in a child process, so that encoding's memory is not the measuring
    process's; True when it succeeded."""
    cmd = [sys.executable, "-c", "import sys; from cbr.bench.growth import encode_missing; "
           "from cbr.config import Config; "
           "encode_missing(int(sys.argv[1]), Config.load(sys.argv[2]) if sys.argv[2] else None)",
           str(n_cases), config_path or ""]
    return subprocess.run(cmd).returncode == 0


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
                           ("index_mb", "index MB in memory"), ("disk_mb", "index MB on disk"),
                           ("index_build_s", "index build s")):
            row(f"{name}: {label}", [r["strategies"][name][key] for r in runs])
    return "\n".join(lines)


if __name__ == "__main__":   # python -m cbr.bench.growth out-1000.json out-3000.json ...
    print(growth_table(sys.argv[1:]))
