"""The representation cache is disposable: damage is set aside with one warning and rebuilt,
blobs are bounded before they are inflated, a read-only library is queried without writing."""

from __future__ import annotations

import io
import json
import logging
import os
import sqlite3
import stat
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

from cbr import CaseMemory, Config, Demonstration
from cbr.case import VCBRError
from cbr.cli import main
from cbr.store import STORE_NAME, Store, cache_files, dumps_representation, loads_representation
from tests.conftest import PLUGIN_DIR, TOY_CONFIG, scene
from tests.hostile import lying_header, overwrite_pages, zip_bomb

TOY = Config.from_dict(TOY_CONFIG)
REPO = Path(__file__).resolve().parent.parent


def _target() -> Demonstration:
    return Demonstration(scene(71, 140), scene(72, 60, shift=20))


def _filled(lib: Path) -> tuple[list[str], bytes]:
    """Fill the cache and write one feedback record; returns the retrieval's ids and the log."""
    memory = CaseMemory.open(lib, config=TOY, show_progress=False)
    r = memory.retrieve(_target(), k=3)
    memory.revise(_target(), r, label="dark")
    memory.store.close()
    return [c.case.id for c in r.candidates], (lib / "feedback.jsonl").read_bytes()


@pytest.mark.parametrize("damage", ["pages", "header", "schema"])
def test_a_damaged_cache_is_set_aside_with_one_warning_and_rebuilt(toy_library, caplog, damage):
    expected, feedback = _filled(toy_library)
    cache = toy_library / STORE_NAME
    if damage == "pages":
        overwrite_pages(cache)
    elif damage == "header":
        cache.write_bytes(b"\x13" * 100 + cache.read_bytes()[100:])
    else:
        db = sqlite3.connect(cache)
        with db:
            db.execute("UPDATE meta SET value = '0'")
        db.close()
    with caplog.at_level(logging.WARNING, logger="cbr.store"):
        memory = CaseMemory.open(toy_library, config=TOY, show_progress=False)
        got = [c.case.id for c in memory.retrieve(_target(), k=3).candidates]
    assert got == expected
    warnings = [r for r in caplog.records if r.levelno == logging.WARNING]
    assert len(warnings) == 1 and "set aside" in warnings[0].getMessage()
    aside = list(toy_library.glob(STORE_NAME + ".damaged-*"))
    assert len(aside) >= 1 and not aside[0].name.endswith(("-wal", "-shm"))
    # rebuilt and written again (the cases' representations are encoded again when an index
    # needs them: a saved index in .vcbr-index answers without them)
    assert memory.store.count("test-histogram") >= 1
    assert Store(cache).verify() == []
    assert (toy_library / "feedback.jsonl").read_bytes() == feedback


def test_blobs_are_bounded_before_they_are_inflated():
    for blob in (zip_bomb(), lying_header()):
        start = time.perf_counter()
        with pytest.raises(VCBRError, match="declares"):
            loads_representation(blob)
        assert time.perf_counter() - start < 2.0             # refused without inflating
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:   # a real 300 MB inflation
        zf.writestr("a.npy", bytes(300 << 20))
    with pytest.raises(VCBRError, match="too much data"):
        loads_representation(buf.getvalue())
    with pytest.raises(VCBRError, match="NaN"):
        loads_representation(dumps_representation({"a": np.array([1.0, np.nan])}))
    rep = {"a": np.arange(4, dtype=np.int32), "b/c": np.ones((2, 3), np.float32)}
    back = loads_representation(dumps_representation(rep))
    assert set(back) == set(rep) and all(np.array_equal(back[k], rep[k]) for k in rep)


def test_verify_and_clear(toy_library, capsys):
    _filled(toy_library)
    assert main(["cache", "verify", str(toy_library)]) == 0
    assert "cache ok" in capsys.readouterr().out
    db = sqlite3.connect(toy_library / STORE_NAME)
    with db:
        db.execute("UPDATE representations SET blob = X'00112233' WHERE rowid = 1")
    db.close()
    assert main(["cache", "verify", str(toy_library)]) == 1
    assert "1 of 7 stored representations do not decode" in capsys.readouterr().out
    (toy_library / (STORE_NAME + ".damaged-x")).write_bytes(b"old")
    assert len(cache_files(toy_library / STORE_NAME)) == 2
    assert main(["cache", "clear", str(toy_library)]) == 0
    assert cache_files(toy_library / STORE_NAME) == []
    assert (toy_library / "feedback.jsonl").is_file() and (toy_library / "cases.yaml").is_file()


def _listing(root: Path) -> dict[str, tuple[int, int]]:
    return {str(p.relative_to(root)): (p.stat().st_mtime_ns, p.stat().st_size)
            for p in root.rglob("*")}


def test_a_library_opened_read_only_is_queried_without_writing_anything(toy_library):
    expected, _ = _filled(toy_library)
    before = _listing(toy_library)
    memory = CaseMemory.open(toy_library, config=TOY, read_only=True, show_progress=False)
    assert memory.read_only
    got = [c.case.id for c in memory.retrieve(_target(), k=3).candidates]
    other = Demonstration(scene(5, 250), scene(6, 10))     # not cached: encoded in memory
    memory.retrieve(other)
    assert memory.store.count() == 7 and len(memory.store._overlay) == 1   # 6 cases, a target
    assert got == expected
    with pytest.raises(VCBRError, match="read-only"):
        memory.retain(memory.cases[0].__class__(scene(1, 1), scene(2, 2), id="x", label="x"))
    with pytest.raises(VCBRError, match="read-only"):
        memory.revise(_target(), memory.retrieve(_target()), label="dark")
    memory.store.close()
    assert _listing(toy_library) == before


# Run in a process of its own, which first gives up the capabilities that let root write to
# (or read) a file whatever its mode bits say, so that a chmod-ed folder is as unwritable to it
# as to any other user (CI runs as root); for another user it drops nothing. Then it opens the
# library with read_only left to the folder's permission (os.access), retrieves, and tries a
# retain, which must be refused.
UNPRIVILEGED = r"""
import ctypes, json, os, sys
CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH = 1, 2

class Header(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint32), ("pid", ctypes.c_int)]

class Data(ctypes.Structure):
    _fields_ = [("effective", ctypes.c_uint32), ("permitted", ctypes.c_uint32),
                ("inheritable", ctypes.c_uint32)]

libc = ctypes.CDLL(None, use_errno=True)
header, data = Header(0x20080522, 0), (Data * 2)()     # _LINUX_CAPABILITY_VERSION_3
if libc.capget(ctypes.byref(header), data) != 0:
    sys.exit(f"capget: {os.strerror(ctypes.get_errno())}")
keep = ~((1 << CAP_DAC_OVERRIDE) | (1 << CAP_DAC_READ_SEARCH)) & 0xFFFFFFFF
data[0].effective &= keep; data[0].permitted &= keep; data[0].inheritable &= keep
if libc.capset(ctypes.byref(header), data) != 0:
    sys.exit(f"capset: {os.strerror(ctypes.get_errno())}")
lib = sys.argv[1]
if os.access(lib, os.W_OK):
    sys.exit(f"{lib} is still writable to this process: the test would prove nothing")

import tests.conftest as c
from cbr import CaseMemory, Config, Demonstration
from cbr.case import Case, VCBRError

toy = Config.from_dict(c.TOY_CONFIG)
target = Demonstration(c.scene(71, 140), c.scene(72, 60, shift=20))
memory = CaseMemory.open(lib, config=toy, show_progress=False)
ids = [x.case.id for x in memory.retrieve(target, k=3).candidates]
try:
    memory.retain(Case(target.initial, target.final, id="new/1", label="dark"))
    refused = ""
except VCBRError as exc:
    refused = str(exc)
memory.store.close()
print(json.dumps({"read_only": memory.read_only, "ids": ids, "retain": refused}))
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="drops Linux capabilities")
def test_a_folder_without_write_permission_is_opened_read_only(toy_library):
    """The folder really is unwritable to the process that opens it, root or not: nothing is
    faked, so this covers the os.access check, the read-only store and the refused retain."""
    expected, _ = _filled(toy_library)
    before = _listing(toy_library)
    mode = toy_library.stat().st_mode
    os.chmod(toy_library, stat.S_IRUSR | stat.S_IXUSR)
    try:
        out = subprocess.run([sys.executable, "-c", UNPRIVILEGED, str(toy_library)], capture_output=True,
                             text=True, timeout=120, cwd=REPO,
                             env={**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), str(PLUGIN_DIR)])})
    finally:
        os.chmod(toy_library, mode)
    assert out.returncode == 0, out.stderr[-3000:]
    got = json.loads(out.stdout)
    assert got["read_only"] is True
    assert got["ids"] == expected
    assert "read-only" in got["retain"]
    assert _listing(toy_library) == before


def test_read_only_is_automatic_when_the_folder_is_not_writable(toy_library, monkeypatch):
    """The permission check faked, both ways: an explicit ``read_only`` wins over it."""
    _filled(toy_library)
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, m: False if Path(p) == toy_library and m == os.W_OK
                        else real(p, m))
    assert CaseMemory.open(toy_library, config=TOY, show_progress=False).read_only
    assert not CaseMemory.open(toy_library, config=TOY, show_progress=False, read_only=False).read_only


def test_a_damaged_cache_in_a_read_only_library_is_left_alone(toy_library, caplog):
    expected, _ = _filled(toy_library)
    (toy_library / STORE_NAME).write_bytes(b"junk" * 1000)
    before = _listing(toy_library)
    with caplog.at_level(logging.WARNING, logger="cbr.store"):
        memory = CaseMemory.open(toy_library, config=TOY, read_only=True, show_progress=False)
        assert [c.case.id for c in memory.retrieve(_target(), k=3).candidates] == expected
    assert "left as it is" in caplog.text
    assert _listing(toy_library) == before


def test_a_damaged_cache_that_cannot_be_renamed_is_skipped_not_fatal(toy_library, monkeypatch, caplog):
    expected, feedback = _filled(toy_library)
    (toy_library / STORE_NAME).write_bytes(b"junk" * 1000)
    real = os.replace

    def refuse(src, dst):
        if ".damaged-" in str(dst):
            raise PermissionError(13, "Permission denied")
        return real(src, dst)
    monkeypatch.setattr(os, "replace", refuse)
    with caplog.at_level(logging.WARNING, logger="cbr.store"):
        memory = CaseMemory.open(toy_library, config=TOY, show_progress=False)
        assert [c.case.id for c in memory.retrieve(_target(), k=3).candidates] == expected
    assert "cannot be set aside" in caplog.text
    assert (toy_library / STORE_NAME).read_bytes() == b"junk" * 1000
    assert (toy_library / "feedback.jsonl").read_bytes() == feedback


@pytest.mark.parametrize("swap", ["blob", "blob and digest"])
def test_blobs_swapped_between_cases_are_a_miss_and_verify_says_so(toy_library, capsys, caplog, swap):
    import shutil

    from cbr.segments import INDEX_DIR

    _filled(toy_library)
    db = sqlite3.connect(toy_library / STORE_NAME)
    cols = ["blob"] if swap == "blob" else ["blob", "digest"]
    rows = {cid: db.execute(f"SELECT {', '.join(cols)} FROM representations WHERE case_id = ?",
                            (cid,)).fetchone() for cid in ("dark/000", "bright/000")}
    with db:
        for a, b in (("dark/000", "bright/000"), ("bright/000", "dark/000")):
            db.execute(f"UPDATE representations SET {', '.join(c + ' = ?' for c in cols)} "
                       "WHERE case_id = ?", (*rows[b], a))
    db.close()
    assert main(["cache", "verify", str(toy_library)]) == 1
    assert "2 of 7 stored representations do not match their key" in capsys.readouterr().out
    shutil.rmtree(toy_library / INDEX_DIR)            # the index is prepared from the cache again
    with caplog.at_level(logging.WARNING, logger="cbr.store"):
        memory = CaseMemory.open(toy_library, config=TOY, show_progress=False)
        own = memory.case("dark/000")
        r = memory.retrieve(Demonstration(own.initial, own.final), k=1)
    assert r.best.case.id == "dark/000" and r.best.case.label == "dark"
    assert "do not match their case" in caplog.text
    memory.store.close()
    assert main(["cache", "verify", str(toy_library)]) == 0      # recomputed and stored again
