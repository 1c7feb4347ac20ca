"""`vcbr encode LIB --workers N` and `--scheduler ADDRESS` (cbr/encoding.py): workers compute,
one writer stores, and what is stored is byte for byte what one process stores; a run killed
half-way is resumed, a rerun with nothing missing encodes nothing; bad options are one line.

The library is a small rendered one (12 demonstrations) encoded by the default config's real
strategies; the single-process reference is `vcbr encode LIB` as a real process.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import time
from contextlib import closing
from dataclasses import replace
from pathlib import Path

import pytest

from cbr.config import Config
from cbr.errors import ConfigError
from cbr.store import STORE_NAME
from tests.conftest import PLUGIN_DIR

S = len(Config.default().strategies)   # representations per demonstration under the default config

REPO = Path(__file__).resolve().parent.parent
ENV = {"PYTHONPATH": f"{REPO}:{PLUGIN_DIR}", "PATH": "/usr/bin:/bin"}
SUMMARY = re.compile(r"encoded (\d+) of (\d+) demonstrations \((\d+) representations\)")


def vcbr(*args, env: dict | None = None, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "cbr.cli", *map(str, args)], capture_output=True,
                          text=True, cwd=REPO, env=env or ENV, timeout=timeout)


def blobs(lib: Path) -> dict[tuple[str, str, str, str], bytes]:
    """Every stored representation: (case, strategy, parameter hash, content hash) -> blob."""
    with closing(sqlite3.connect(f"file:{lib / STORE_NAME}?mode=ro", uri=True)) as db:
        return {tuple(r[:4]): r[4] for r in db.execute(
            "SELECT case_id, strategy, params_hash, content_hash, blob FROM representations")}


def created(lib: Path) -> dict[tuple[str, str], float]:
    with closing(sqlite3.connect(f"file:{lib / STORE_NAME}?mode=ro", uri=True)) as db:
        return {(c, s): t for c, s, t in db.execute("SELECT case_id, strategy, created FROM representations")}


def fresh_copy(template: Path, dst: Path) -> Path:
    """The rendered library without its cache or indexes."""
    shutil.copytree(template, dst, ignore=shutil.ignore_patterns(".vcbr*"))
    return dst


@pytest.fixture(scope="module")
def rendered(tmp_path_factory) -> Path:
    from cbr.datasets.tabletop import generate_library

    return generate_library(tmp_path_factory.mktemp("render") / "lib", participants=1,
                            orientations=1, show_progress=False)


@pytest.fixture(scope="module")
def reference(rendered, tmp_path_factory) -> tuple[Path, dict]:
    """The library encoded by one process, and its stored blobs."""
    lib = fresh_copy(rendered, tmp_path_factory.mktemp("reference") / "lib")
    out = vcbr("encode", lib)
    assert out.returncode == 0, out.stderr[-2000:]
    assert f"encoded 12 of 12 demonstrations ({12 * S} representations) in this process" in out.stdout
    stored = blobs(lib)
    assert len(stored) == 12 * S and len({k[1] for k in stored}) == S
    return lib, stored


def test_workers_store_byte_for_byte_what_one_process_stores(rendered, reference, tmp_path):
    lib = fresh_copy(rendered, tmp_path / "lib")
    out = vcbr("encode", lib, "--workers", "2")
    assert out.returncode == 0, out.stderr[-2000:]
    assert f"encoded 12 of 12 demonstrations ({12 * S} representations) on 2 local processes" in out.stdout
    assert "12 cases encoded and indexed" in out.stdout
    assert blobs(lib) == reference[1]


def test_a_rerun_with_nothing_missing_encodes_nothing_and_says_so(reference, tmp_path):
    lib = tmp_path / "lib"
    shutil.copytree(reference[0], lib)
    before = created(lib)
    out = vcbr("encode", lib, "--workers", "2")
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.startswith("nothing to encode: the representations of all 12 cases")
    assert created(lib) == before                      # not one row written again
    assert blobs(lib) == reference[1]


def _wait_for_rows(lib: Path, proc: subprocess.Popen, deadline: float) -> None:
    """Until the store of ``lib`` holds a representation (the first batch is stored)."""
    store = lib / STORE_NAME
    while time.monotonic() < deadline and proc.poll() is None:
        if store.exists():
            try:
                if blobs(lib):
                    return
            except sqlite3.Error:
                pass           # the writer is creating the file
        time.sleep(0.01)
    raise AssertionError(f"no batch stored before the run ended or the deadline (exit {proc.poll()})")


@pytest.mark.slow
def test_killed_half_way_a_rerun_encodes_only_what_is_missing(rendered, reference, tmp_path):
    lib = fresh_copy(rendered, tmp_path / "lib")
    proc = subprocess.Popen([sys.executable, "-m", "cbr.cli", "encode", str(lib), "--workers", "1"],
                            cwd=REPO, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        _wait_for_rows(lib, proc, time.monotonic() + 240)
        os.killpg(proc.pid, signal.SIGKILL)              # the writer and its worker, at once
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    kept = blobs(lib)
    assert 0 < len(kept) < 12 * S, len(kept)                 # killed half-way, batches kept
    assert all(reference[1][k] == v for k, v in kept.items())
    incomplete = 12 - sum(1 for c in {k[0] for k in kept} if sum(k[0] == c for k in kept) == S)
    out = vcbr("encode", lib, "--workers", "2")
    assert out.returncode == 0, out.stderr[-2000:]
    m = SUMMARY.search(out.stdout)
    assert m, out.stdout
    assert (int(m[1]), int(m[3])) == (incomplete, 12 * S - len(kept))   # only what was missing
    assert blobs(lib) == reference[1]


def test_limit_stops_after_k_demonstrations_and_a_rerun_goes_on(rendered, reference, tmp_path):
    from cbr import CaseMemory
    from cbr.encoding import encode_missing

    lib = fresh_copy(rendered, tmp_path / "lib")
    memory = CaseMemory.open(lib, show_progress=False)
    report = encode_missing(memory, workers=2, limit=5)
    assert (report.demonstrations, report.missing) == (5, 7)
    assert report.encoded == {n: 5 for n in memory.strategies}
    assert "7 still missing: run it again to go on" in report.summary()
    first = blobs(lib)
    assert len(first) == 5 * S and all(reference[1][k] == v for k, v in first.items())
    memory.store.close()
    out = vcbr("encode", lib)                            # in one process this time
    assert f"encoded 7 of 12 demonstrations ({7 * S} representations) in this process" in out.stdout
    assert blobs(lib) == reference[1]


def test_a_worker_needs_only_the_job_not_the_library_files(rendered, reference, tmp_path):
    """The images travel as bytes: jobs made, the library moved away, the encodings equal."""
    from cbr import CaseMemory
    from cbr.encoding import StrategySpec, encode_job, make_job
    from cbr.registry import params_hash
    from cbr.store import dumps_representation

    lib = fresh_copy(rendered, tmp_path / "lib")
    memory = CaseMemory.open(lib, show_progress=False)
    specs = [StrategySpec(n, dict(memory.config.strategies[n]), params_hash(s))
             for n, s in memory.strategies.items()]
    cases = memory.cases[:2]
    jobs = [make_job(c, specs) for c in cases]
    assert all(isinstance(j.initial, bytes) and j.initial == c.initial.path.read_bytes()
               for j, c in zip(jobs, cases))
    memory.store.close()
    lib.rename(tmp_path / "gone")
    for job, case in zip(jobs, cases):
        case_id, digest, out = encode_job(job)
        assert (case_id, digest) == (case.id, case.digest())
        for name, rep in out.items():
            key = (case.id, name, params_hash(memory.strategies[name]), case.digest())
            assert dumps_representation(rep) == reference[1][key]
    other = replace(jobs[0], specs=(StrategySpec(specs[0].name, specs[0].params, "0" * 16),))
    with pytest.raises(ConfigError, match="install the same visual-cbr"):   # another version's
        encode_job(other)


def _free_port() -> int:
    with closing(socket.socket()) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_bad_options_are_one_line_and_an_unreachable_scheduler_fails_in_time(reference, tmp_path):
    lib = tmp_path / "lib"
    shutil.copytree(reference[0], lib)
    nowhere = f"tcp://127.0.0.1:{_free_port()}"
    cases = {
        ("--workers", "0"): "--workers must be an integer from 1",
        ("--workers", "-2"): "--workers must be an integer from 1",
        ("--workers", "100000"): "--workers must be an integer from 1",
        ("--workers", "2", "--scheduler", nowhere): "not allowed with",
        ("--limit", "0"): "--limit must be a positive integer",
        ("--scheduler", "nonsense"): "cannot reach a Dask scheduler",
        ("--scheduler", nowhere, "--connect-timeout", "0"): "--connect-timeout must be",
        ("--scheduler", nowhere, "--connect-timeout", "2"): f"--scheduler {nowhere}: cannot reach",
    }
    before = created(lib)
    for args, message in cases.items():
        start = time.monotonic()
        out = vcbr("encode", lib, *args, timeout=60)
        lines = out.stderr.strip().splitlines()
        assert out.returncode == 2, (args, out.stderr)
        assert len(lines) == 1 and "error" in lines[0] and message in lines[0], (args, out.stderr)
        assert time.monotonic() - start < 30, args
    assert created(lib) == before


def test_without_the_cluster_extra_scheduler_is_one_line_naming_it(reference, tmp_path):
    """A ``distributed`` that cannot be imported (a shadowing package raising ImportError, as
    an absent one does) gives the hint, before the library is opened."""
    shadow = tmp_path / "shadow" / "distributed"
    shadow.mkdir(parents=True)
    (shadow / "__init__.py").write_text("raise ImportError('No module named distributed')\n")
    env = {**ENV, "PYTHONPATH": f"{shadow.parent}:{ENV['PYTHONPATH']}"}
    out = vcbr("encode", tmp_path / "no-such-library", "--scheduler", "tcp://127.0.0.1:8786", env=env)
    assert out.returncode == 2
    assert out.stderr.strip() == "vcbr: error: --scheduler needs the cluster extra " \
                                 "(dask.distributed): pip install 'visual-cbr[cluster]'"


def _built() -> int:
    """On a worker: how many strategies this worker process has built (cbr/encoding.py)."""
    from cbr import encoding

    return len(encoding._BUILT)


@pytest.mark.slow
def test_a_dask_local_cluster_stores_byte_for_byte_what_one_process_stores(rendered, reference, tmp_path):
    import logging

    from distributed import Client, LocalCluster

    lib = fresh_copy(rendered, tmp_path / "lib")
    with LocalCluster(processes=True, n_workers=2, threads_per_worker=1, dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, \
            Client(cluster, set_as_default=False) as client:
        out = vcbr("encode", lib, "--scheduler", cluster.scheduler_address)
        assert out.returncode == 0, out.stderr[-3000:]
        assert f"on the Dask cluster at {cluster.scheduler_address} (2 workers, 2 threads)" in out.stdout
        assert "Traceback" not in out.stderr
        built = client.run(_built)                 # the strategies were built on the workers
        assert len(built) == 2 and sum(built.values()) >= 3, built
        assert blobs(lib) == reference[1]
        again = vcbr("encode", lib, "--scheduler", cluster.scheduler_address)
        assert again.returncode == 0 and again.stdout.startswith("nothing to encode")


def test_a_scheduler_without_workers_is_one_line_in_time(rendered, tmp_path):
    import logging

    from distributed import LocalCluster

    lib = fresh_copy(rendered, tmp_path / "lib")
    with LocalCluster(processes=True, n_workers=0, dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster:
        start = time.monotonic()
        out = vcbr("encode", lib, "--scheduler", cluster.scheduler_address, "--connect-timeout", "2")
    assert out.returncode == 2, out.stderr[-2000:]
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "no worker joined within 2 s" in lines[0], out.stderr
    assert time.monotonic() - start < 120     # the 2 s wait, and the command's start-up
    assert not blobs(lib)
