"""The objects CaseMemory orchestrates, each on its own: the feedback log, the folder names of
retained cases and the library writer (a strategy's index segments: tests/test_index.py)."""

from __future__ import annotations

import re
import urllib.parse

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cbr.case import Case
from cbr.errors import InputError
from cbr.feedback import FeedbackLog
from cbr.library import load_library, write_manifest
from cbr.retained import LibraryWriter, escape_id
from tests.conftest import scene


def test_feedback_log_appends_survives_a_torn_line_and_keeps_ids(tmp_path):
    log = FeedbackLog(tmp_path / "feedback.jsonl")
    assert log.records() == []
    assert log.add("h1", "a", True, "x", {"signals": {"s": np.float64(0.5)}}) == 1
    with open(tmp_path / "feedback.jsonl", "a") as fh:
        fh.write('{"created": 1, "torn')                    # a crash in the middle of a write
    assert log.add("h2", "b", False, "y", {}) == 2
    records = log.records()
    assert [r["target_hash"] for r in records] == ["h1", "h2"]
    assert records[0]["signals"] == {"s": 0.5} and records[1]["correct"] is False
    assert FeedbackLog(tmp_path / "feedback.jsonl").records() == records


@settings(max_examples=300, deadline=None)
@given(st.text(min_size=1, max_size=200), st.text(min_size=1, max_size=200))
def test_escaped_ids_are_safe_folder_names_and_never_collide(a, b):
    ea, eb = escape_id(a), escape_id(b)
    assert re.fullmatch(r"[A-Za-z0-9_%~-]+", ea) and ea not in (".", "..") and len(ea) <= 120
    if a != b:
        assert ea != eb
    if "~" not in ea:                                  # short ids: the escape is reversible
        assert urllib.parse.unquote(ea) == a


def test_escape_keeps_the_ids_that_shared_a_folder_apart():
    ids = ["x/y", "x_y", ".", "..", "x y", "X/Y"]
    assert len({escape_id(i) for i in ids}) == len(ids)


def test_library_writer_refuses_a_duplicate_on_disk_and_leaves_no_orphan(tmp_path):
    write_manifest(tmp_path, "lib", [])
    writer = LibraryWriter(tmp_path, "lib")
    stored = writer.retain(Case(scene(1, 80), scene(2, 160), id="a/1", label="up"))
    assert stored.initial.path.parent.name == "a%2F1"
    other = LibraryWriter(tmp_path, "lib")                # another process's writer
    with pytest.raises(InputError, match="duplicate"):
        other.retain(Case(scene(3, 80), scene(4, 160), id="a/1", label="up"))
    other.retain(Case(scene(3, 80), scene(4, 160), id="a/2", label="up"))
    assert [c.id for c in load_library(tmp_path)[1]] == ["a/1", "a/2"]
    assert sorted(p.name for p in (tmp_path / "retained").iterdir()) == ["a%2F1", "a%2F2"]


def test_an_image_files_digest_does_not_depend_on_whether_it_was_decoded_first(tmp_path):
    from cbr.case import ImageSource

    path = tmp_path / "x.png"
    cv2.imwrite(str(path), np.arange(64 * 48 * 3, dtype=np.uint8).reshape(48, 64, 3))
    decoded_first = ImageSource(path)
    decoded_first.image                                  # decoded before the digest is asked
    assert decoded_first.digest() == ImageSource(path).digest()


@pytest.mark.parametrize("field, value, says", [
    ("id", "a\nb", r"field 'id' must be printable text: 'a\\nb' holds '\\n'"),
    ("id", "a\x00b", r"holds '\\x00'"),
    ("id", "retained/a\x1b[31mb", r"holds '\\x1b'"),
    ("id", "x" * 257, r"field 'id' is 257 characters long, 256 at most"),
    ("label", "pour\r", r"field 'label' must be printable text"),
    ("label", "y" * 129, r"field 'label' is 129 characters long, 128 at most"),
    ("group", "p1\t", r"field 'group' must be printable text"),
])
def test_ids_labels_and_groups_are_bounded_printable_text(field, value, says):
    img = np.zeros((8, 8, 3), np.uint8)
    fields = {"id": "ok/1", "label": "pouring", "group": "p1", field: value}
    with pytest.raises(InputError, match=says):
        Case(img, img, **fields)
    Case(img, img, id="é/ü 1", label="pour water", group="p 1")     # printable non-ASCII is fine
