"""The N-case memory served as a robot uses it: a real ``vcbr serve`` process on loopback over a
library of the benchmark's first N cases, measured end to end over HTTP (upload, the target's
encoding, scoring, fusion, the answer), for ``vcbr bench --cases N --json``.

The served library is made beside the benchmark library, never changing it: the manifest of
its first N cases, their files hard-linked, the representations of those cases copied into a
cache of its own (one SQLite statement), the indexes ``growth.measure`` saved hard-linked into
its ``.vcbr-index/`` (a saved segment is never written in place). The service warms up as it
always does (indexes loaded, the abstention and confidence calibrations made and saved), then:

- ``retrieve_ms_p50`` / ``retrieve_ms_p95``: one client, one retrieval after another;
- ``rps``: 4 clients at once, retrievals answered per second over the run;
- ``retain_ms_p50``: one new labelled demonstration after another into the N-case memory
  (``POST /cases``: encoded, its files and the manifest written under the library's lock, each
  strategy's index given a segment and saved, as the service always does).

Targets and retained demonstrations are rendered with another seed than the library's, a new
one for every request: the service caches a target's encodings by content, so a target sent
twice would be scored without being encoded, and a retain of a demonstration just retrieved
would find its encodings made. The service's peak resident memory (``/metrics``) is reported
too.
"""

from __future__ import annotations

import os
import shutil
import socket
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import yaml

from cbr.library import MANIFEST
from cbr.segments import INDEX_DIR
from cbr.store import STORE_NAME, Store

FILE_FIELDS = ("initial", "final", "trajectory")


def served_library(lib: Path, n_cases: int, index_folder: Path, dest: Path) -> Path:
    """``dest``: a library of ``lib``'s first ``n_cases`` cases (files hard-linked), their
    representations copied into its own cache and the indexes of ``index_folder`` linked in."""
    doc = yaml.load((lib / MANIFEST).read_text(), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    entries = doc["cases"][:n_cases]
    dest.mkdir(parents=True)
    for entry in entries:
        for key in FILE_FIELDS:
            if isinstance(entry.get(key), str):
                target = dest / entry[key]
                target.parent.mkdir(parents=True, exist_ok=True)
                _link(lib / entry[key], target)
    (dest / MANIFEST).write_text(yaml.dump({**doc, "cases": entries}, sort_keys=False,
                                           Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper)))
    Store(dest / STORE_NAME).close()                 # the schema, as the project writes it
    db = sqlite3.connect(dest / STORE_NAME)
    try:
        db.execute("ATTACH DATABASE ? AS src", (str(lib / STORE_NAME),))
        db.execute("CREATE TEMP TABLE wanted (id TEXT PRIMARY KEY)")
        db.executemany("INSERT OR IGNORE INTO wanted VALUES (?)", [(str(e["id"]),) for e in entries])
        db.execute("INSERT OR IGNORE INTO main.representations SELECT r.* FROM src.representations r "
                   "JOIN wanted w ON r.case_id = w.id")
        db.commit()
        db.execute("DETACH DATABASE src")
    finally:
        db.close()
    (dest / INDEX_DIR).mkdir()
    for f in index_folder.iterdir():
        if f.is_file():
            _link(f, dest / INDEX_DIR / f.name)
    return dest


def _link(src: Path, dest: Path) -> None:
    try:
        os.link(src, dest)
    except OSError:
        shutil.copy2(src, dest)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Served:
    """``vcbr serve LIB`` on a free loopback port until ``stop``; ``warm_s`` until /health."""

    def __init__(self, library: Path, config: str | None, timeout: float = 3600):
        import httpx

        self.port = _free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.log = library.parent / "serve.log"
        args = [sys.executable, "-m", "cbr.cli", "-q", "serve", str(library), "--port", str(self.port),
                "--max-connections", "64", *(["--config", config] if config else [])]
        env = {k: v for k, v in os.environ.items() if k != "VCBR_TOKEN"}
        t = time.perf_counter()
        self.proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=self.log.open("w"), env=env)
        while True:
            if self.proc.poll() is not None:
                raise RuntimeError(f"vcbr serve exited with {self.proc.returncode}: "
                                   + self.log.read_text()[-2000:])
            try:
                if httpx.get(f"{self.url}/health", timeout=5).status_code == 200:
                    break
            except httpx.HTTPError:
                pass
            if time.perf_counter() - t > timeout:
                self.stop()
                raise RuntimeError(f"vcbr serve did not answer in {timeout:.0f} s")
            time.sleep(0.5)
        self.warm_s = time.perf_counter() - t

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=30)


def _files(si: Path, sf: Path) -> dict[str, tuple[str, bytes, str]]:
    return {"initial": (si.name, si.read_bytes(), "image/jpeg"),
            "final": (sf.name, sf.read_bytes(), "image/jpeg")}


def _retrieve(http: Any, pair: tuple[Path, Path]) -> float:
    t = time.perf_counter()
    r = http.post("/retrieve", files=_files(*pair), data={"k": "3"})
    if r.status_code != 200 or not r.json().get("candidates"):
        raise RuntimeError(f"retrieve answered {r.status_code}: {r.text[:300]}")
    return 1000 * (time.perf_counter() - t)


def measure_service(url: str, targets: Sequence[tuple[Path, Path]],
                    retains: Sequence[tuple[Path, Path, str]], repeat: int = 20,
                    clients: int = 4) -> dict[str, Any]:
    """The figures of the module docstring from the service at ``url``."""
    import httpx

    need = 1 + repeat + clients * (repeat // 2)
    if len(targets) < need:
        raise ValueError(f"{need} targets are needed (each request its own), not {len(targets)}")
    with httpx.Client(base_url=url, timeout=600) as http:
        _retrieve(http, targets[0])                                  # the first-request costs
        one = [_retrieve(http, targets[i]) for i in range(1, repeat + 1)]
    done, errors = [], []

    def client(c: int) -> None:
        with httpx.Client(base_url=url, timeout=600) as http:
            for i in range(repeat // 2):
                try:
                    done.append(_retrieve(http, targets[1 + repeat + c * (repeat // 2) + i]))
                except (RuntimeError, httpx.HTTPError) as exc:
                    errors.append(str(exc))

    threads = [threading.Thread(target=client, args=(c,)) for c in range(clients)]
    t = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    elapsed = time.perf_counter() - t
    if errors:
        raise RuntimeError(f"{len(errors)} of {len(errors) + len(done)} retrievals failed: {errors[0]}")
    kept = []
    with httpx.Client(base_url=url, timeout=600) as http:
        for i, (si, sf, label) in enumerate(retains):
            t = time.perf_counter()
            r = http.post("/cases", files=_files(si, sf),
                          data={"label": label, "id": f"bench-retain/{os.getpid()}-{i}"})
            if r.status_code != 201:
                raise RuntimeError(f"retain answered {r.status_code}: {r.text[:300]}")
            kept.append(1000 * (time.perf_counter() - t))
        peak = _peak_bytes(http.get("/metrics").text)
    return {"retrieve_ms_p50": round(float(np.percentile(one, 50)), 1),
            "retrieve_ms_p95": round(float(np.percentile(one, 95)), 1),
            "rps": round(len(done) / elapsed, 2), "clients": clients, "retrievals": len(one),
            "retain_ms": [round(v, 1) for v in kept],
            "retain_ms_p50": round(float(np.percentile(kept, 50)), 1) if kept else None,
            "rss_mb": round(peak / 2**20, 1) if peak else None}


def _peak_bytes(text: str) -> float | None:
    for line in text.splitlines():
        if line.startswith("vcbr_peak_resident_bytes "):
            return float(line.split()[1])
    return None


def measure(lib: Path, n_cases: int, index_folder: Path, config: str | None,
            retains: int = 5, repeat: int = 20) -> dict[str, Any]:
    """Serve the first ``n_cases`` of ``lib`` with the indexes in ``index_folder``; the figures."""
    from cbr.datasets.tabletop import generate_library
    from cbr.library import load_library

    work = Path(tempfile.mkdtemp(prefix=".bench-serve-", dir=lib))
    try:
        t = time.perf_counter()
        served = served_library(lib, n_cases, index_folder, work / "lib")
        copy_s = time.perf_counter() - t
        # every request its own demonstration (the service caches a target's encodings by
        # content, so a repeated target would be scored, not encoded); the retained ones were
        # never sent before either
        clients = 4
        need = 1 + repeat + clients * (repeat // 2) + retains
        per = 36                                      # a participant of generate_library
        held = load_library(generate_library(work / "heldout", seed=20240,
                                             participants=-(-(need + 1) // per),
                                             show_progress=False))[1]
        targets = [(c.initial.path, c.final.path) for c in held[:need - retains]]
        new = [(c.initial.path, c.final.path, c.label) for c in held[need - retains:need]]
        server = Served(served, config)
        try:
            out = measure_service(server.url, targets, new, repeat=repeat, clients=clients)
        finally:
            server.stop()
        out["warm_s"], out["copy_s"] = round(server.warm_s, 1), round(copy_s, 1)
        return out
    finally:
        shutil.rmtree(work, ignore_errors=True)
