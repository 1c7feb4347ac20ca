"""Many writers, nothing lost: processes retaining into one library at once, one of them killed
midway, a memory opened before them all, and concurrent feedback."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from cbr import CaseMemory, Config, Demonstration
from cbr.case import Case
from cbr.library import MANIFEST, load_library
from cbr.retained import RETAINED, escape_id
from tests.conftest import PLUGIN_DIR, TOY_CONFIG, scene

REPO = Path(__file__).resolve().parent.parent
TOY = Config.from_dict(TOY_CONFIG)
ENV = {"PYTHONPATH": f"{REPO}:{PLUGIN_DIR}", "PATH": "/usr/bin:/bin"}

WORKER = textwrap.dedent("""
    import sys, time
    from pathlib import Path
    import tests.conftest as c
    from tests.test_concurrency import image_of
    from cbr import CaseMemory, Config
    from cbr.case import Case
    lib, worker, n, go = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), Path(sys.argv[4])
    memory = CaseMemory.open(lib, config=Config.from_dict(c.TOY_CONFIG), show_progress=False)
    while not go.exists():
        time.sleep(0.01)
    for i in range(n):
        cid = f"w{worker}/{i:02d}"
        memory.retain(Case(image_of(cid, 0), image_of(cid, 1), id=cid, label=f"w{worker}"))
        print("retained", cid, flush=True)
""")


def image_of(case_id: str, which: int) -> np.ndarray:
    """An image only this case has: noise seeded by its id."""
    seed = int.from_bytes(f"{case_id}/{which}".encode(), "little") % 2**63
    return np.random.default_rng(seed).integers(0, 256, (24, 40, 3), dtype=np.uint8)


def _workers(lib: Path, tmp: Path, counts: list[int]) -> tuple[list[subprocess.Popen], Path]:
    script = tmp / "worker.py"
    script.write_text(WORKER)
    go = tmp / "go"
    procs = [subprocess.Popen([sys.executable, str(script), str(lib), str(w), str(n), str(go)],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=REPO,
                              env=ENV) for w, n in enumerate(counts)]
    return procs, go


def _check_library(lib: Path, expected: set[str]) -> None:
    """Every expected case present once, with its own images; no orphan folder or temp file."""
    _, cases = load_library(lib)
    ids = [c.id for c in cases]
    assert len(ids) == len(set(ids))
    assert expected <= set(ids), sorted(expected - set(ids))[:10]
    for case in cases:
        if case.id.startswith(("w", "stale/")):
            np.testing.assert_array_equal(case.initial.image, image_of(case.id, 0), err_msg=case.id)
            np.testing.assert_array_equal(case.final.image, image_of(case.id, 1), err_msg=case.id)
    folders = {p.name for p in (lib / RETAINED).iterdir()}
    assert folders == {escape_id(i) for i in ids if i.startswith(("w", "stale/"))}
    assert not list(lib.glob(".cases.*.tmp"))


@pytest.mark.slow
def test_eight_writers_and_a_stale_memory_lose_nothing(toy_library, tmp_path):
    stale = CaseMemory.open(toy_library, config=TOY, show_progress=False)   # opened before them all
    procs, go = _workers(toy_library, tmp_path, [25] * 8)
    time.sleep(1.0)
    go.touch()
    for p in procs:
        out, err = p.communicate(timeout=600)
        assert p.returncode == 0, err[-2000:]
        assert out.count("retained") == 25
    written = {f"w{w}/{i:02d}" for w in range(8) for i in range(25)}
    # the stale memory sees the others' cases, and its own retain keeps them
    target = Demonstration(image_of("w5/07", 0), image_of("w5/07", 1))
    assert stale.retrieve(target).best.case.id == "w5/07"
    stale.retain(Case(image_of("stale/1", 0), image_of("stale/1", 1), id="stale/1", label="stale"))
    assert len(stale) == 6 + 200 + 1
    _check_library(toy_library, written | {"stale/1"})
    assert len(load_library(toy_library)[1]) == 6 + 200 + 1
    # and a fresh memory serves every case from the cache the writers filled
    fresh = CaseMemory.open(toy_library, config=TOY, show_progress=False)
    assert fresh.store.count("test-histogram") >= 207


def test_a_writer_killed_among_others_loses_only_what_it_had_not_finished(toy_library, tmp_path):
    procs, go = _workers(toy_library, tmp_path, [8, 8, 200])
    go.touch()
    victim = procs[2]
    done = []
    assert victim.stdout is not None
    for line in victim.stdout:
        done.append(line.split()[1])
        if len(done) == 3:
            os.kill(victim.pid, signal.SIGKILL)
            break
    victim.wait(timeout=60)
    for p in procs[:2]:
        out, err = p.communicate(timeout=300)
        assert p.returncode == 0, err[-2000:]
    # the killed writer held or was about to take the lock: the others finished regardless
    ids = {c.id for c in load_library(toy_library)[1]}
    expected = {f"w{w}/{i:02d}" for w in range(2) for i in range(8)} | set(done)
    assert expected <= ids
    mine = sorted(i for i in ids if i.startswith("w2/"))
    assert mine == [f"w2/{i:02d}" for i in range(len(mine))]     # a prefix: nothing in between lost
    # a folder the kill left without a manifest entry is overwritten by the next retain of its id
    nxt = f"w2/{len(mine):02d}"
    memory = CaseMemory.open(toy_library, config=TOY, show_progress=False)
    memory.retain(Case(image_of(nxt, 0), image_of(nxt, 1), id=nxt, label="w2"))
    _check_library(toy_library, expected | {nxt})


FEEDBACK = textwrap.dedent("""
    import sys, time
    from pathlib import Path
    import tests.conftest as c
    from tests.conftest import toy_target as _target
    from cbr import CaseMemory, Config
    lib, go = sys.argv[1], Path(sys.argv[2])
    memory = CaseMemory.open(lib, config=Config.from_dict(c.TOY_CONFIG), show_progress=False)
    target = _target("dark")
    retrieval = memory.retrieve(target)
    while not go.exists():
        time.sleep(0.01)
    for _ in range(10):
        memory.revise(target, retrieval, label="dark")
""")


def test_concurrent_feedback_records_keep_distinct_ids(toy_library, tmp_path):
    script = tmp_path / "fb.py"
    script.write_text(FEEDBACK)
    go = tmp_path / "go"
    procs = [subprocess.Popen([sys.executable, str(script), str(toy_library), str(go)], cwd=REPO,
                              env=ENV, stderr=subprocess.PIPE, text=True) for _ in range(4)]
    time.sleep(1.0)
    go.touch()
    for p in procs:
        _, err = p.communicate(timeout=300)
        assert p.returncode == 0, err[-2000:]
    records = CaseMemory.open(toy_library, config=TOY).feedback()
    assert sorted(r["id"] for r in records) == list(range(1, 41))
    assert (toy_library / MANIFEST).read_text().count("id:") == 6     # feedback never touches cases
