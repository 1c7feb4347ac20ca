"""cbr/files.py and its readers under hostile files: special files (FIFOs, devices, sockets,
folders, through symlinks too) refused before a byte is read and never a hang, reads bounded
even when a file's size lies, paths a manifest names kept inside the library (symlinks
resolved, the opt-in honoured), JSON refused beyond its size and depth before it is parsed.
Every case is a parameter, so that a failure names it; each answers a one-line error or a
correct result within a few seconds (``no_hang``)."""

from __future__ import annotations

import json
import logging
import os
import signal
import socket
from pathlib import Path

import numpy as np
import pytest
import yaml

from cbr.case import ImageSource, read_image
from cbr.config import read_yaml
from cbr.errors import ConfigError, InputError, StoreError, VCBRError
from cbr.feedback import FeedbackLog
from cbr.files import (ALLOW_OUTSIDE, json_depth, load_json, read_file, read_json, read_npz,
                       set_aside, sha256)
from cbr.library import load_library, read_manifest, read_trajectory
from cbr.novelty import Calibration
from cbr.meta.model import LearnedSelector
from tests.conftest import write_library


@pytest.fixture(autouse=True)
def no_hang():
    """Every test here ends within 20 s: a blocking open or read fails it instead of hanging."""
    def alarm(signum, frame):
        raise TimeoutError("hung for 20 s")
    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(20)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, old)


def _one_line(exc: BaseException) -> str:
    text = str(exc)
    assert text and "\n" not in text, f"not one line: {text!r}"
    return text


# -- special files -----------------------------------------------------------------------------
def make_special(kind: str, path: Path) -> socket.socket | None:
    """Put a special file of ``kind`` at ``path`` (a socket is returned, to be closed)."""
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "dev-zero symlink":
        path.symlink_to("/dev/zero")
    elif kind == "dev-null":
        path.symlink_to("/dev/null")
    elif kind == "folder":
        path.mkdir()
    elif kind == "socket":
        sock = socket.socket(socket.AF_UNIX)
        sock.bind(str(path))
        return sock
    elif kind == "symlink to a fifo":
        os.mkfifo(path.with_name(path.name + ".fifo"))
        path.symlink_to(path.with_name(path.name + ".fifo"))
    return None


SPECIAL = ["fifo", "dev-zero symlink", "dev-null", "folder", "socket", "symlink to a fifo"]


@pytest.mark.parametrize("kind", SPECIAL)
def test_read_file_refuses_special_files_before_reading(tmp_path, kind):
    path = tmp_path / "x.bin"
    sock = make_special(kind, path)
    try:
        with pytest.raises(StoreError, match=r"x\.bin: not a regular file \(a (FIFO|character "
                                             r"device|folder|socket)\)") as err:
            read_file(path, 1 << 20, "index file", StoreError)
        _one_line(err.value)
    finally:
        if sock is not None:
            sock.close()


def _reader_cases(lib: Path) -> dict[str, tuple[Path, object]]:
    """Per reader: the file it opens, and a call that reads it (the library ``lib`` prepared)."""
    model = lib / "m.json"
    listing_dir = lib / "cal"
    return {
        "image": (lib / "img.png", lambda: read_image(lib / "img.png")),
        "image of a case": (lib / "dark/000/initial.png",
                            lambda: load_library(lib, check_images=True)),
        "manifest": (lib / "cases.yaml", lambda: read_manifest(lib)),
        "trajectory": (lib / "t.csv", lambda: read_trajectory(lib / "t.csv")),
        "config": (lib / "c.yaml", lambda: read_yaml(lib / "c.yaml", "config file")),
        "selector model": (model, lambda: LearnedSelector.load(model)),
        "feedback log": (lib / "feedback.jsonl", lambda: FeedbackLog(lib / "feedback.jsonl").records()),
        "calibration": (listing_dir / "s-k.calibration.json",
                        lambda: Calibration("s", "k", listing_dir).scores(["a"], lambda i: 0.5)),
    }


#: the readers of a library's own files, which are read only inside it (/dev/zero is outside)
INSIDE_READERS = ("image of a case", "feedback log", "calibration")


@pytest.mark.parametrize("kind", ["fifo", "dev-zero symlink", "socket"])
@pytest.mark.parametrize("reader", ["image", "image of a case", "manifest", "trajectory", "config",
                                    "selector model", "feedback log", "calibration"])
def test_every_reader_refuses_a_special_file_in_time(tmp_path, reader, kind, caplog):
    lib = write_library(tmp_path / "lib")
    (lib / "cal").mkdir()
    path, call = _reader_cases(lib)[reader]
    path.unlink(missing_ok=True)
    sock = make_special(kind, path)
    try:
        if reader == "calibration":       # not precious: a warning, and computed again
            with caplog.at_level(logging.WARNING):
                assert call().tolist() == [0.5]
            assert "not a regular file" in caplog.text or (kind == "dev-zero symlink" and
                                                           "leaves the library folder" in caplog.text)
            return
        with pytest.raises(VCBRError) as err:
            call()
        text = _one_line(err.value)       # a library's file: outside the library, or not regular
        assert "not a regular file" in text or (reader in INSIDE_READERS and kind == "dev-zero symlink"
                                                and "leaves the library folder" in text)
    finally:
        if sock is not None:
            sock.close()


def test_a_file_whose_size_lies_is_still_bounded():
    assert os.stat("/proc/self/maps").st_size == 0           # the kernel says 0 bytes
    with pytest.raises(InputError, match="larger than 100 bytes"):
        read_file("/proc/self/maps", 100, "file")
    assert len(read_file("/proc/self/maps", 1 << 24)) > 100


@pytest.mark.parametrize("size, limit, ok", [(0, 0, True), (10, 10, True), (11, 10, False),
                                             (3 << 20, 3 << 20, True), ((3 << 20) + 1, 3 << 20, False)])
def test_size_limits_are_exact(tmp_path, size, limit, ok):
    path = tmp_path / "f"
    path.write_bytes(b"x" * size)
    if ok:
        assert read_file(path, limit) == b"x" * size
    else:
        with pytest.raises(InputError, match=f"is {size} bytes, more than {limit}"):
            read_file(path, limit)


# -- JSON within limits ------------------------------------------------------------------------
DEEP = {
    "[ x 100000": "[" * 100000,
    "[ x 100000 closed": "[" * 100000 + "]" * 100000,
    "{ x 50000": '{"a":' * 50000 + "1" + "}" * 50000,
    "mixed 40 deep": "[" + '{"a": [' * 20 + "1" + "]}" * 20 + "]",
    "33 deep": "[" * 33 + "]" * 33,
}
SHALLOW = {
    "brackets inside strings": ('["[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[", "\\"[[[[[["]',
                                ["[" * 40, '"[[[[[[']),
    "32 deep": ("[" * 32 + "]" * 32, None),
    "escaped backslash before a quote": ('["a\\\\", "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[["]',
                                         ["a\\", "[" * 35]),
}


@pytest.mark.parametrize("name", list(DEEP))
def test_deep_json_is_refused_before_parsing(name):
    with pytest.raises(InputError, match=r"^x: nested too deeply \(JSON of more than 32 levels\)$"):
        load_json(DEEP[name], 1 << 20, 32, "x")
    with pytest.raises(InputError, match="nested too deeply"):
        load_json(DEEP[name].encode(), 1 << 20, 32, "x")


@pytest.mark.parametrize("name", list(SHALLOW))
def test_shallow_json_with_brackets_in_strings_is_read(name):
    text, want = SHALLOW[name]
    got = load_json(text, 1 << 20, 32, "x")
    assert got == json.loads(text)
    if want is not None:
        assert got == want


@pytest.mark.parametrize("text, says", [
    ("{not json", r"not valid JSON"), ("", r"not valid JSON"), ("1" * 5000, r"not valid JSON"),
    ('"' + "a" * 200, r"not valid JSON"), ("[1, 2" + " " * 100, r"more than 100"),
    (b"\xff\xfe[1]", r"not valid JSON")])
def test_bad_json_is_one_clear_line(text, says):
    with pytest.raises(InputError, match=says) as err:
        load_json(text, 100 if "more than" in says else 1 << 20, 32, "x")
    _one_line(err.value)


def test_the_depth_scan_is_linear():
    import time
    text = ('{"k": "' + "\\\"[" * 200000 + '"}').encode()         # escapes and brackets in a string
    start = time.perf_counter()
    assert json_depth(text) == 1
    assert json_depth(b"[" * 1000000) == 1000000
    assert time.perf_counter() - start < 2.0


def test_read_json_names_the_file(tmp_path):
    (tmp_path / "l.json").write_text("[" * 1000)
    with pytest.raises(StoreError, match=r"listing \S+l\.json: nested too deeply"):
        read_json(tmp_path / "l.json", 1 << 20, 8, "listing", StoreError)


# -- npz files read into memory ---------------------------------------------------------------
def test_npz_is_read_into_memory_and_checked(tmp_path):
    path = tmp_path / "x.npz"
    np.savez(path, a=np.arange(6.0).reshape(2, 3), b=np.array([], np.int8))
    data = path.read_bytes()
    got = read_npz(path, len(data), len(data), sha256(data))
    assert got["a"].tolist() == [[0, 1, 2], [3, 4, 5]] and got["b"].shape == (0,)
    os.truncate(path, 10)                          # the file changes: the arrays do not
    assert got["a"][1, 2] == 5.0 and got["a"].flags.writeable
    with pytest.raises(StoreError, match="10 bytes, .* when it was saved"):
        read_npz(path, len(data), len(data), sha256(data))
    path.write_bytes(data[:-3] + b"xyz")
    with pytest.raises(StoreError, match="SHA-256 differs"):
        read_npz(path, len(data), len(data), sha256(data))


@pytest.mark.parametrize("damage", ["empty", "garbage", "truncated", "object array", "lying header"])
def test_a_damaged_npz_is_one_line(tmp_path, damage):
    path = tmp_path / "x.npz"
    np.savez(path, a=np.arange(1000.0))
    data = path.read_bytes()
    if damage == "empty":
        data = b""
    elif damage == "garbage":
        data = os.urandom(3000)
    elif damage == "truncated":
        data = data[:len(data) // 2]
    elif damage == "object array":
        np.savez(path, a=np.array([{"x": 1}], dtype=object))
        data = path.read_bytes()
    elif damage == "lying header":
        data = data.replace(b"(1000,)", b"(9000,)")
    path.write_bytes(data)
    with pytest.raises(StoreError, match=r"x\.npz: not a readable \.npz") as err:
        read_npz(path, 1 << 20)
    _one_line(err.value)


def test_set_aside_renames_a_symlink_not_its_target(tmp_path):
    target = tmp_path / "precious"
    target.write_text("keep")
    (tmp_path / "link").symlink_to(target)
    aside = set_aside(tmp_path / "link")
    assert aside is not None and aside.is_symlink() and target.read_text() == "keep"
    assert set_aside(tmp_path / "gone") is None


# -- a library's files stay inside it ----------------------------------------------------------
def _secret(tmp_path: Path) -> Path:
    secret = tmp_path / "outside" / "secret.png"
    secret.parent.mkdir(exist_ok=True)
    secret.write_bytes(b"SECRET")
    return secret


ESCAPES = ["image symlink", "folder symlink", "symlink chain", "trajectory symlink",
           "dotdot through a symlinked folder"]


def _escape(lib: Path, secret: Path, kind: str) -> None:
    doc = yaml.safe_load((lib / "cases.yaml").read_text())
    entry = doc["cases"][0]
    if kind == "image symlink":
        (lib / "leak.png").symlink_to(secret)
        entry["initial"] = "leak.png"
    elif kind == "folder symlink":
        (lib / "out").symlink_to(secret.parent, target_is_directory=True)
        entry["initial"] = "out/secret.png"
    elif kind == "symlink chain":
        (lib / "a.png").symlink_to(lib / "b.png")
        (lib / "b.png").symlink_to(secret)
        entry["final"] = "a.png"
    elif kind == "trajectory symlink":
        (lib / "t.csv").symlink_to(secret)
        entry["trajectory"] = "t.csv"
    elif kind == "dotdot through a symlinked folder":
        (lib / "deep").symlink_to(secret.parent, target_is_directory=True)
        (secret.parent / "sub").mkdir(exist_ok=True)
        entry["initial"] = "deep/sub/../secret.png"
    (lib / "cases.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))


@pytest.mark.parametrize("kind", ESCAPES)
def test_a_manifest_path_leaving_the_library_through_a_symlink_is_refused(tmp_path, kind, monkeypatch):
    monkeypatch.delenv(ALLOW_OUTSIDE, raising=False)
    lib = write_library(tmp_path / "lib")
    secret = _secret(tmp_path)
    _escape(lib, secret, kind)
    for check in (True, False):
        with pytest.raises(InputError, match=r"case dark/000: field '\w+': path '[^']+' leaves the "
                                             r"library folder through a symlink") as err:
            load_library(lib, check_images=check)
        assert "SECRET" not in _one_line(err.value)


def test_the_opt_in_allows_a_named_folder_outside(tmp_path, monkeypatch):
    lib = write_library(tmp_path / "lib")
    shared = tmp_path / "shared"
    (lib / "dark").rename(shared)
    (lib / "dark").symlink_to(shared, target_is_directory=True)
    monkeypatch.delenv(ALLOW_OUTSIDE, raising=False)
    with pytest.raises(InputError, match="leaves the library folder"):
        load_library(lib)
    monkeypatch.setenv(ALLOW_OUTSIDE, f"/nonexistent{os.pathsep}{shared}")
    _, cases = load_library(lib)
    assert len(cases) == 6 and cases[0].initial.image.shape == (180, 300, 3)


def test_a_symlink_swapped_in_after_loading_is_not_read(tmp_path, monkeypatch):
    monkeypatch.delenv(ALLOW_OUTSIDE, raising=False)
    lib = write_library(tmp_path / "lib")
    secret = _secret(tmp_path)
    _, cases = load_library(lib, check_images=False)
    src = cases[0].initial
    assert isinstance(src, ImageSource) and src.root is not None
    src.path.unlink()
    src.path.symlink_to(secret)                  # after the check at load: refused when read
    with pytest.raises(InputError, match="leaves the library folder"):
        _ = src.image
    with pytest.raises(InputError, match="leaves the library folder"):
        src.digest()
    with pytest.raises(InputError, match="leaves the library folder"):
        src.file_bytes()                     # what a server sends for a case's image
    assert cases[1].initial.file_bytes()[:4] == b"\x89PNG"


def test_symlinks_inside_the_library_are_fine(tmp_path, monkeypatch):
    monkeypatch.delenv(ALLOW_OUTSIDE, raising=False)
    lib = write_library(tmp_path / "lib")
    (lib / "alias").symlink_to(lib / "dark", target_is_directory=True)
    (lib / "same.png").symlink_to(lib / "bright/000/final.png")
    doc = yaml.safe_load((lib / "cases.yaml").read_text())
    doc["cases"][0]["initial"] = "alias/000/initial.png"
    doc["cases"][1]["final"] = "same.png"
    (lib / "cases.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    _, cases = load_library(lib)
    assert cases[1].final.path.name == "same.png" and cases[0].initial.image is not None
    lib_link = tmp_path / "lib-link"             # the library reached through a symlink
    lib_link.symlink_to(lib, target_is_directory=True)
    assert len(load_library(lib_link)[1]) == 6


def test_a_config_or_model_may_be_anywhere_but_must_be_a_regular_file(tmp_path):
    (tmp_path / "c.yaml").write_text("strategies: {test-histogram: {}}\n")
    link = tmp_path / "elsewhere.yaml"
    link.symlink_to(tmp_path / "c.yaml")
    assert read_yaml(link, "config file") == {"strategies": {"test-histogram": {}}}
    os.mkfifo(tmp_path / "m.json")
    with pytest.raises(ConfigError, match=r"m\.json: not a regular file \(a FIFO\)"):
        LearnedSelector.load(tmp_path / "m.json")


# -- the feedback log --------------------------------------------------------------------------
@pytest.mark.parametrize("bad", ["[" * 100000, '{"a":' * 100000, "x" * (2 << 20), "\x00\x01garbage",
                                 '{"created": 1, "torn'])
def test_a_bad_feedback_line_is_skipped_and_the_log_stays_usable(tmp_path, bad, caplog):
    log = FeedbackLog(tmp_path / "feedback.jsonl")
    assert log.add("h1", "a", True, "x", {}) == 1
    with open(tmp_path / "feedback.jsonl", "a") as fh:
        fh.write(bad + "\n")
    with caplog.at_level(logging.WARNING, logger="cbr.feedback"):
        assert [r["id"] for r in log.records()] == [1]
        assert log.add("h2", "b", False, "y", {}) == 2
        assert [r["target_hash"] for r in FeedbackLog(tmp_path / "feedback.jsonl").records()] == ["h1", "h2"]
    skipped_warned = "line(s) skipped" in caplog.text
    assert skipped_warned == (bad.startswith(("[", '{"a"')) or len(bad) > 1 << 20)


def test_a_feedback_record_too_deep_to_read_back_is_refused_before_it_is_written(tmp_path):
    log = FeedbackLog(tmp_path / "feedback.jsonl")
    deep: object = 1
    for _ in range(80):
        deep = [deep]
    with pytest.raises(InputError, match="nested at most 64 deep"):
        log.add("h", "a", True, "x", {"signals": deep})
    assert not (tmp_path / "feedback.jsonl").exists() or log.records() == []


FEEDBACK_OUT = ["a symlink to a file outside", "a symlink to a missing file outside",
                "a symlink to a folder outside, then a name in it"]


def _feedback_out(lib: Path, outside: Path, kind: str) -> Path:
    """Make the library's feedback.jsonl lead outside it; returns the outside file it names."""
    outside.mkdir(exist_ok=True)
    log = lib / "feedback.jsonl"
    log.unlink(missing_ok=True)
    if kind == "a symlink to a file outside":
        (outside / "victim.txt").write_text('{"id": 1, "secret": "SECRET-4711"}\n')
        log.symlink_to(outside / "victim.txt")
        return outside / "victim.txt"
    if kind == "a symlink to a missing file outside":
        log.symlink_to(outside / "created.jsonl")
        return outside / "created.jsonl"
    (lib / "logs").symlink_to(outside, target_is_directory=True)
    (lib / "logs" / "fb.jsonl").write_text('{"id": 1}\n')
    log.symlink_to("logs/fb.jsonl")
    return outside / "fb.jsonl"


@pytest.mark.parametrize("kind", FEEDBACK_OUT)
def test_a_feedback_log_leading_out_of_the_library_is_neither_read_nor_appended_to(tmp_path, kind):
    from cbr import CaseMemory, Config
    from tests.conftest import toy_target

    lib = write_library(tmp_path / "lib")
    memory = CaseMemory.open(lib, config=Config.from_dict({"strategies": {"test-histogram": {}}}))
    target = toy_target("dark")
    retrieval = memory.retrieve(target)
    victim = _feedback_out(lib, tmp_path / "outside", kind)     # swapped in under the memory
    before = victim.read_bytes() if victim.exists() else None
    with pytest.raises(StoreError, match="leaves the library folder") as read:
        memory.feedback()
    with pytest.raises(StoreError, match="leaves the library folder") as append:
        memory.revise(target, retrieval, label="dark")
    _one_line(read.value), _one_line(append.value)
    assert (victim.read_bytes() if victim.exists() else None) == before, kind


def test_a_feedback_log_symlinked_inside_the_library_is_used(tmp_path, monkeypatch):
    log = FeedbackLog(tmp_path / "lib" / "feedback.jsonl")
    (tmp_path / "lib" / "logs").mkdir(parents=True)
    (tmp_path / "lib" / "feedback.jsonl").symlink_to("logs/fb.jsonl")
    assert log.add("h1", "a", True, "x", {}) == 1 and log.add("h2", "a", True, "x", {}) == 2
    assert [r["id"] for r in FeedbackLog(tmp_path / "lib" / "logs" / "fb.jsonl").records()] == [1, 2]
    (tmp_path / "out").mkdir()
    (tmp_path / "lib" / "feedback.jsonl").unlink()
    (tmp_path / "lib" / "feedback.jsonl").symlink_to(tmp_path / "out" / "fb.jsonl")
    monkeypatch.setenv(ALLOW_OUTSIDE, str(tmp_path / "out"))   # the user's opt-in
    assert log.add("h3", "a", True, "x", {}) == 1 and (tmp_path / "out" / "fb.jsonl").is_file()


def test_info_answers_with_a_deep_feedback_line(tmp_path, capsys):
    from cbr.cli import main

    lib = write_library(tmp_path / "lib")
    (lib / "feedback.jsonl").write_text("[" * 100000 + "\n")
    assert main(["info", str(lib), "--config", _toy_config(tmp_path)]) == 0


def _toy_config(tmp_path: Path) -> str:
    path = tmp_path / "toy.yaml"
    path.write_text("strategies: {test-histogram: {}}\n")
    return str(path)

