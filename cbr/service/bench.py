"""``vcbr bench --serve``: how fast the service is warm, and how it holds a mixed load.

1. A copy of the library (the bundled one by default; the original is never changed; its saved
   index is hard-linked, its cache copied) is indexed once if it has no saved index yet.
2. Cold start: a fresh ``vcbr retrieve`` process on the copy (wall time, and CPU time, which
   the shared machine's load does not inflate as much), and a fresh ``vcbr serve`` until
   ``/health`` answers.
3. The load run (``run_load``): C clients each send R retrievals while W writers each retain N
   cases, all at once, through the Python client; every answer is checked for its fields, every
   retained case must be listed afterwards and be in the manifest. Latency percentiles per kind
   and requests per second over the run.

Targets and retained cases are demonstrations rendered with another seed than the library's.
"""

from __future__ import annotations

import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import httpx

from cbr.service.client import Client, ServiceError

RETRIEVAL_KEYS = {"retrieval_id", "label", "abstained", "abstain_reason", "candidates", "novelty"}


@dataclass
class LoadResult:
    latencies: dict[str, list[float]] = field(default_factory=lambda: {"retrieve": [], "retain": []})
    errors: list[str] = field(default_factory=list)
    retained: list[str] = field(default_factory=list)
    elapsed: float = 0.0

    @property
    def requests(self) -> int:
        return sum(len(v) for v in self.latencies.values()) + len(self.errors)

    def percentile(self, kind: str, q: float) -> float:
        values = sorted(self.latencies[kind])
        if not values:
            return float("nan")
        return values[min(len(values) - 1, max(0, int(round(q / 100 * (len(values) - 1)))))]

    @property
    def throughput(self) -> float:
        return self.requests / self.elapsed if self.elapsed > 0 else float("nan")


def _check_retrieval(doc: Any, k: int) -> str | None:
    if not isinstance(doc, dict) or not RETRIEVAL_KEYS <= set(doc):
        return f"a retrieval without {sorted(RETRIEVAL_KEYS - set(doc or {}))}"
    cands = doc["candidates"]
    if not isinstance(cands, list) or not 1 <= len(cands) <= k:
        return f"{len(cands)} candidates for k={k}"
    if [c["rank"] for c in cands] != list(range(1, len(cands) + 1)):
        return "candidates out of rank order"
    if any(a["score"] < b["score"] for a, b in zip(cands, cands[1:])):
        return "candidates not best first"
    if (doc["label"] is None) != bool(doc["abstained"]):
        return "a label with abstained, or none without"
    return None


def run_load(url: str, targets: Sequence[tuple[Any, Any]], cases: Sequence[tuple[Any, Any, str]],
             clients: int = 4, retrieves: int = 50, writers: int = 2, retains: int = 20,
             token: str | None = None, k: int = 3, prefix: str = "load") -> LoadResult:
    """C clients x R retrievals and W writers x N retains at once against the service at
    ``url``; targets and cases are cycled through. Retained ids: ``<prefix>/<writer>/<i>``."""
    result = LoadResult()
    lock = threading.Lock()
    start = threading.Barrier(clients + writers)

    def record(kind: str, seconds: float) -> None:
        with lock:
            result.latencies[kind].append(seconds)

    def fail(message: str) -> None:
        with lock:
            result.errors.append(message)

    def reader(c: int) -> None:
        with Client(url, token=token) as client:
            start.wait()
            for i in range(retrieves):
                si, sf = targets[(c * retrieves + i) % len(targets)]
                t = time.perf_counter()
                try:
                    doc = client.retrieve(si, sf, k=k)
                except (ServiceError, OSError, httpx.HTTPError) as exc:
                    fail(f"retrieve: {type(exc).__name__}: {exc}")
                    continue
                record("retrieve", time.perf_counter() - t)
                problem = _check_retrieval(doc, k)
                if problem:
                    fail(f"retrieve: {problem}")

    def writer(w: int) -> None:
        with Client(url, token=token) as client:
            start.wait()
            for i in range(retains):
                si, sf, label = cases[(w * retains + i) % len(cases)]
                cid = f"{prefix}/{w}/{i}"
                t = time.perf_counter()
                try:
                    doc = client.add_case(si, sf, label=label, id=cid)
                except (ServiceError, OSError, httpx.HTTPError) as exc:
                    fail(f"retain {cid}: {type(exc).__name__}: {exc}")
                    continue
                record("retain", time.perf_counter() - t)
                if doc.get("id") != cid or doc.get("label") != label:
                    fail(f"retain {cid}: answered {doc.get('id')!r} {doc.get('label')!r}")
                else:
                    with lock:
                        result.retained.append(cid)

    threads = [threading.Thread(target=reader, args=(c,)) for c in range(clients)] + \
        [threading.Thread(target=writer, args=(w,)) for w in range(writers)]
    t0 = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    result.elapsed = time.perf_counter() - t0
    return result


# -- the benchmark command ----------------------------------------------------------------------
def _copy_library(src: Path, dest: Path) -> Path:
    def link_or_copy(a: str, b: str) -> None:
        if "/.vcbr-index/" in a:
            try:
                os.link(a, b)       # never written in place: a hard link is a safe copy
                return
            except OSError:
                pass
        shutil.copy2(a, b)

    shutil.copytree(src, dest, copy_function=link_or_copy)
    return dest


def _vcbr(*args: str, **kw: Any) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "cbr.cli", *args], **kw)


def _timed(*args: str) -> tuple[float, float, subprocess.CompletedProcess]:
    """(wall s, CPU s of the child, result) of one vcbr command."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "cbr.cli", *args], capture_output=True, text=True)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, out


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def default_library() -> Path:
    here = Path(__file__).resolve().parents[2] / "cases" / "tabletop"
    return here if (here / "cases.yaml").is_file() else Path("cases/tabletop")


def run_serve_bench(library: str | Path | None = None, config: str | Path | None = None,
                    clients: int = 4, retrieves: int = 50, writers: int = 2, retains: int = 20,
                    markdown: bool = False, repeat_cold: int = 3) -> int:
    from cbr.datasets.tabletop import generate_library
    from cbr.library import load_library
    from cbr.segments import INDEX_DIR

    src = Path(library) if library else default_library()
    if not (src / "cases.yaml").is_file():
        print(f"vcbr bench --serve: no library at {src} (give --library)", file=sys.stderr)
        return 2
    cfg = [] if config is None else ["--config", str(config)]
    work = Path(tempfile.mkdtemp(prefix="vcbr-bench-serve-"))
    try:
        lib = _copy_library(src, work / "lib")
        n0 = len(load_library(lib, check_images=False)[1])
        held = generate_library(work / "heldout", seed=20240, participants=1, show_progress=False)
        demos = load_library(held)[1]
        targets = [(c.initial.path, c.final.path) for c in demos]
        cases = [(c.initial.path, c.final.path, c.label) for c in demos]
        had_index = (lib / INDEX_DIR).is_dir()
        # one untimed retrieval builds whatever is missing (representations, index, calibration)
        wall, _, out = _timed("-q", "retrieve", str(lib), "--initial", str(targets[-1][0]),
                              "--final", str(targets[-1][1]), *cfg)
        if out.returncode:
            print(out.stderr, file=sys.stderr)
            return 1
        print(f"warm-up retrieval ({'index saved before' if had_index else 'index built'}): {wall:.1f} s",
              file=sys.stderr)
        colds = []
        for i in range(repeat_cold):
            si, sf = targets[i % len(targets)]
            colds.append(_timed("-q", "retrieve", str(lib), "--initial", str(si), "--final", str(sf),
                                "-k", "3", *cfg))
            if colds[-1][2].returncode:
                print(colds[-1][2].stderr, file=sys.stderr)
                return 1
        port = _free_port()
        url = f"http://127.0.0.1:{port}"
        log = (work / "server.log").open("w")
        t = time.perf_counter()
        proc = _vcbr("serve", str(lib), "--port", str(port), *cfg, stdout=subprocess.DEVNULL, stderr=log)
        try:
            while True:
                if proc.poll() is not None:
                    print((work / "server.log").read_text(), file=sys.stderr)
                    return 1
                try:
                    if httpx.get(f"{url}/health", timeout=2).status_code == 200:
                        break
                except httpx.HTTPError:
                    pass
                time.sleep(0.02)
            start_s = time.perf_counter() - t
            with Client(url) as client:                 # one warm retrieval before the load
                t = time.perf_counter()
                client.retrieve(*targets[0], k=3)
                first_s = time.perf_counter() - t
            result = run_load(url, targets, cases, clients, retrieves, writers, retains, prefix="bench")
            with Client(url) as client:
                listed = {c["id"] for c in client.all_cases()}
        finally:
            proc.terminate()
            proc.wait(timeout=30)
        on_disk = {c.id for c in load_library(lib, check_images=False)[1]}
        kept = len(set(result.retained) & listed & on_disk)
        _report(src, config, n0, colds, start_s, first_s, result, kept, clients, retrieves, writers,
                retains, len(on_disk), markdown)
        ok = not result.errors and kept == writers * retains and len(on_disk) == n0 + writers * retains
        return 0 if ok else 1
    finally:
        shutil.rmtree(work, ignore_errors=True)


def _report(src, config, n0, colds, start_s, first_s, r: LoadResult, kept, clients, retrieves,
            writers, retains, n_after, markdown) -> None:
    cold_wall = statistics.median(c[0] for c in colds)
    cold_cpu = statistics.median(c[1] for c in colds)
    rows = [
        ("library", f"{src} ({n0} cases), config {config or 'default'}"),
        ("cold `vcbr retrieve` (new target, index saved)", f"{cold_wall:.2f} s wall, {cold_cpu:.2f} s CPU "
                                                            f"(median of {len(colds)})"),
        ("`vcbr serve` start until /health answers", f"{start_s:.2f} s"),
        ("first retrieval on the started server", f"{1000 * first_s:.0f} ms"),
        ("load", f"{clients} clients x {retrieves} retrievals + {writers} writers x {retains} retains, at once"),
        ("requests / errors", f"{r.requests} / {len(r.errors)}"),
        ("retrieve p50 / p95", f"{1000 * r.percentile('retrieve', 50):.0f} / {1000 * r.percentile('retrieve', 95):.0f} ms"),
        ("retain p50 / p95", f"{1000 * r.percentile('retain', 50):.0f} / {1000 * r.percentile('retain', 95):.0f} ms"),
        ("throughput", f"{r.throughput:.1f} requests/s over {r.elapsed:.1f} s"),
        ("cases kept", f"{kept} of {writers * retains} retained (listed and in the manifest); "
                       f"{n_after} cases after"),
    ]
    if markdown:
        print("| figure | value |\n|---|---|")
        for k, v in rows:
            print(f"| {k} | {v} |")
    else:
        for k, v in rows:
            print(f"{k:<48} {v}")
    for e in r.errors[:10]:
        print(f"error: {e}", file=sys.stderr)
