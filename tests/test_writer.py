"""LibraryWriter: one locked transaction per change; retain, remove and relabel are written
with it; a failed retain leaves nothing behind; a memory follows the manifest."""

from __future__ import annotations

import errno
import os
import time
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from cbr import CaseMemory, Config
from cbr.case import Case, Demonstration, VCBRError
from cbr.library import MANIFEST
from cbr.retained import RETAINED, LibraryWriter, escape_id
from tests.conftest import TOY_CONFIG, scene

TOY = Config.from_dict(TOY_CONFIG)


def _doc(lib):
    return yaml.safe_load((lib / MANIFEST).read_text())


def test_remove_and_relabel_keep_every_other_entry_verbatim(toy_library):
    doc = _doc(toy_library)
    doc["description"] = "kept"
    doc["cases"][2]["group"] = 7          # an int group: kept as written, not rewritten as "7"
    (toy_library / MANIFEST).write_text(yaml.safe_dump(doc, sort_keys=False))
    writer = LibraryWriter(toy_library, "toy")
    assert writer.relabel("dark/001", "darker")["label"] == "darker"
    assert writer.remove("bright/000")["id"] == "bright/000"
    after = _doc(toy_library)
    assert after["description"] == "kept" and after["cases"][2]["group"] == 7
    assert [c["id"] for c in after["cases"]] == ["dark/000", "dark/001", "dark/002", "bright/001",
                                                 "bright/002"]
    assert after["cases"][1]["label"] == "darker"
    assert [c for c in after["cases"] if c["id"] != "dark/001"] == \
        [c for c in doc["cases"] if c["id"] not in ("dark/001", "bright/000")]
    with pytest.raises(VCBRError, match="no case with id"):
        writer.remove("nope")
    with pytest.raises(VCBRError, match="non-empty"):
        writer.relabel("dark/000", "")


def test_a_transaction_that_fails_changes_nothing(toy_library):
    before = (toy_library / MANIFEST).read_bytes()
    writer = LibraryWriter(toy_library, "toy")
    with pytest.raises(RuntimeError):
        with writer.transaction() as manifest:
            manifest.entries.clear()
            raise RuntimeError("midway")
    with pytest.raises(VCBRError, match="same id"):
        with writer.transaction() as manifest:
            manifest.entries.append(dict(manifest.entries[0]))
    with pytest.raises(VCBRError, match="not found"):
        with writer.transaction() as manifest:
            manifest.entries[0]["initial"] = "none.png"
    assert (toy_library / MANIFEST).read_bytes() == before


def test_a_failed_retain_leaves_no_orphan_files(toy_library, monkeypatch):
    memory = CaseMemory.open(toy_library, config=TOY)
    before = (toy_library / MANIFEST).read_bytes()
    bad = Case(scene(1, 100), scene(2, 100), id="new/1", label="x", metadata={"w": float("nan")})
    with pytest.raises(VCBRError, match="not a finite number"):
        memory.retain(bad)
    calls = []
    write_bytes = Path.write_bytes

    def disk_full_at_the_second_image(self, data):
        calls.append(self)
        if len(calls) == 2:
            raise OSError(errno.ENOSPC, "No space left on device")
        return write_bytes(self, data)
    monkeypatch.setattr("cbr.retained.Path.write_bytes", disk_full_at_the_second_image)
    with pytest.raises(OSError, match="No space left"):
        memory.retain(Case(scene(1, 100), scene(2, 100), id="new/2", label="x"))
    assert len(calls) == 2
    assert not (toy_library / RETAINED).exists() or not any((toy_library / RETAINED).iterdir())
    assert (toy_library / MANIFEST).read_bytes() == before
    assert len(memory) == 6


def test_numpy_metadata_is_stored_as_plain_values(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    memory.retain(Case(scene(1, 100), scene(2, 100), id="np/1", label="x",
                       metadata={"w": np.float64(0.5), "n": np.int64(3), "v": np.arange(2)}))
    entry = _doc(toy_library)["cases"][-1]
    assert entry["w"] == 0.5 and entry["n"] == 3 and entry["v"] == [0, 1]
    assert (toy_library / RETAINED / escape_id("np/1") / "initial.png").is_file()


def test_a_memory_follows_what_other_writers_did(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    memory.encode_all()
    other = CaseMemory.open(toy_library, config=TOY)
    other.retain(Case(scene(5, 250), scene(6, 10), id="odd/1", label="odd"))
    assert memory.refresh() and len(memory) == 7
    assert memory.refresh() is False                  # nothing new: one stat, no re-read
    LibraryWriter(toy_library, "toy").relabel("dark/000", "renamed")
    memory.retrieve(memory.cases[0])
    assert memory.case("dark/000").label == "renamed"
    assert memory.retriever.indexes["test-histogram"].segments   # a relabel keeps the index
    LibraryWriter(toy_library, "toy").remove("dark/001")
    r = memory.retrieve(memory.cases[0], k=7)
    assert len(memory) == 6 and "dark/001" not in {c.case.id for c in r.candidates}
    fresh = CaseMemory.from_cases(memory.cases, config=TOY)
    np.testing.assert_allclose(memory.scores(memory.cases[0])["test-histogram"],
                               fresh.scores(memory.cases[0])["test-histogram"])


def test_ids_that_differ_never_share_a_folder(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    ids = ["a/b", "a%2Fb", "a_b", "a-b", "a b", "..", ".", "é/1", "x" * 255, "x" * 256]
    for k, cid in enumerate(ids):
        memory.retain(Case(scene(k, 30 + 20 * k), scene(k + 50, 40), id=cid, label="x"))
    folders = {escape_id(cid) for cid in ids}
    assert len(folders) == len(ids) and all("/" not in f and f not in (".", "..") for f in folders)
    assert all(len(f) <= 120 for f in folders)
    reopened = CaseMemory.open(toy_library, config=TOY)
    for k, cid in enumerate(ids):
        case = reopened.case(cid)
        np.testing.assert_array_equal(case.initial.image, scene(k, 30 + 20 * k))
        assert case.initial.path.parent.name == escape_id(cid)


# -- nothing outside the library is deleted; orphans of interrupted retains are removed ----------
def _outside_victim(tmp_path):
    """A folder outside the library holding a case's images and a precious file."""
    out = tmp_path / "outside"
    (out / "victim").mkdir(parents=True)
    cv2.imwrite(str(out / "victim" / "initial.png"), scene(1, 100))
    cv2.imwrite(str(out / "victim" / "final.png"), scene(2, 100))
    (out / "victim" / "precious.txt").write_text("keep me")
    return out


def _tree(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


@pytest.mark.parametrize("how", ["retained/ a symlink", "the case's folder a symlink"])
def test_remove_deletes_nothing_outside_the_library(toy_library, tmp_path, how):
    out = _outside_victim(tmp_path)
    before = _tree(out)
    if how == "retained/ a symlink":
        (toy_library / RETAINED).symlink_to(out, target_is_directory=True)
        cid = "victim"
    else:
        (toy_library / RETAINED).mkdir()
        cid = "victim/2"
        (toy_library / RETAINED / escape_id(cid)).symlink_to(out / "victim", target_is_directory=True)
    doc = _doc(toy_library)
    doc["cases"].append({"id": cid, "label": "x", "initial": f"{RETAINED}/{escape_id(cid)}/initial.png",
                         "final": f"{RETAINED}/{escape_id(cid)}/final.png"})
    (toy_library / MANIFEST).write_text(yaml.safe_dump(doc, sort_keys=False))
    writer = LibraryWriter(toy_library, "toy")
    assert writer.remove(cid)["id"] == cid                 # the entry goes ...
    assert cid not in {e["id"] for e in _doc(toy_library)["cases"]}
    assert _tree(out) == before and (out / "victim" / "precious.txt").read_text() == "keep me"


def test_retain_refuses_a_retained_folder_leading_outside(toy_library, tmp_path, monkeypatch):
    monkeypatch.delenv("VCBR_ALLOW_OUTSIDE", raising=False)
    out = _outside_victim(tmp_path)
    before = _tree(out)
    (toy_library / RETAINED).symlink_to(out, target_is_directory=True)
    manifest = (toy_library / MANIFEST).read_bytes()
    with pytest.raises(VCBRError, match=r"retained/ leads out of the library folder"):
        LibraryWriter(toy_library, "toy").retain(Case(scene(1, 80), scene(2, 90), id="n/1", label="x"))
    assert _tree(out) == before and (toy_library / MANIFEST).read_bytes() == manifest


def _orphan(lib, name, files, age):
    """A folder under retained/ that no entry names, last changed ``age`` seconds ago."""
    folder = lib / RETAINED / name
    folder.mkdir(parents=True)
    for f in files:
        (folder / f).write_bytes(b"\x89PNG partial")
    os.utime(folder, (0, time.time() - age))
    return folder


def test_orphans_of_interrupted_retains_are_removed_at_the_next_write(toy_library, tmp_path):
    writer = LibraryWriter(toy_library, "toy")
    writer.retain(Case(scene(1, 80), scene(2, 90), id="kept/1", label="x"))
    old = _orphan(toy_library, "killed%2F1", ["initial.png", "final.png"], age=120)
    partial = _orphan(toy_library, "killed%2F2", ["initial.jpg"], age=120)
    empty = _orphan(toy_library, "killed%2F3", [], age=120)
    young = _orphan(toy_library, "in-progress", ["initial.png"], age=5)
    theirs = _orphan(toy_library, "someone-elses", ["initial.png", "notes.txt"], age=120)
    out = _outside_victim(tmp_path)
    before = _tree(out)
    (toy_library / RETAINED / "a-link").symlink_to(out / "victim", target_is_directory=True)
    writer.relabel("dark/000", "darker")                   # any write cleans
    assert not old.exists() and not partial.exists() and not empty.exists()
    assert young.exists() and theirs.exists() and (theirs / "notes.txt").exists()
    assert (toy_library / RETAINED / "a-link").is_symlink() and _tree(out) == before
    assert (toy_library / RETAINED / escape_id("kept/1") / "initial.png").is_file()
    memory = CaseMemory.open(toy_library, config=TOY)
    assert len(memory) == 7 and memory.case("kept/1").initial.image.shape == (180, 300, 3)


def _alias_folder(lib: Path, entry: dict) -> None:
    (lib / "alias").symlink_to(RETAINED, target_is_directory=True)
    for key in ("initial", "final"):
        entry[key] = entry[key].replace(f"{RETAINED}/", "alias/", 1)


def _alias_files(lib: Path, entry: dict) -> None:
    for key in ("initial", "final"):
        (lib / f"{key}-link.png").symlink_to(entry[key])
        entry[key] = f"{key}-link.png"


def _dotted(lib: Path, entry: dict) -> None:
    (lib / "sub").mkdir()
    for key in ("initial", "final"):
        entry[key] = f"sub/../{entry[key]}"


#: ways a manifest entry can name a retained case's files without its path starting "retained/"
ALIASES = {"through a symlink to retained/": _alias_folder,
           "through symlinked image files": _alias_files,
           "through sub/../retained/": _dotted}


@pytest.mark.parametrize("how", list(ALIASES))
def test_a_folder_an_entry_reaches_by_another_path_is_not_an_orphan(toy_library, how):
    writer = LibraryWriter(toy_library, "toy")
    writer.retain(Case(scene(1, 80), scene(2, 90), id="mine", label="x"))
    doc = _doc(toy_library)
    entry = next(e for e in doc["cases"] if e["id"] == "mine")
    ALIASES[how](toy_library, entry)
    (toy_library / MANIFEST).write_text(yaml.safe_dump(doc, sort_keys=False))
    assert CaseMemory.open(toy_library, config=TOY).case("mine").initial.image.shape == (180, 300, 3)
    folder = toy_library / RETAINED / "mine"
    os.utime(folder, (0, time.time() - 7200))
    writer.retain(Case(scene(3, 80), scene(4, 90), id="other", label="x"))   # cleans orphans
    assert (folder / "initial.png").is_file() and (folder / "final.png").is_file(), how
    memory = CaseMemory.open(toy_library, config=TOY)
    assert len(memory) == 8 and memory.case("mine").final.image.shape == (180, 300, 3)


def test_no_orphan_cleaning_through_a_symlinked_retained_folder(toy_library, tmp_path):
    _orphan(tmp_path, "elsewhere-killed", ["initial.png"], age=120)      # outside the library
    (toy_library / RETAINED).symlink_to(tmp_path / RETAINED, target_is_directory=True)
    LibraryWriter(toy_library, "toy").relabel("dark/000", "darker")
    assert (tmp_path / RETAINED / "elsewhere-killed" / "initial.png").exists()


@pytest.mark.parametrize("kind", ["a symlink to /dev/zero", "a FIFO"])
def test_retain_never_copies_a_special_file(toy_library, tmp_path, kind):
    src = tmp_path / "special.png"
    if kind == "a FIFO":
        os.mkfifo(src)
    else:
        src.symlink_to("/dev/zero")
    good = tmp_path / "good.png"
    cv2.imwrite(str(good), scene(3, 90))
    writer = LibraryWriter(toy_library, "toy")
    with pytest.raises(VCBRError, match="not a regular file"):
        writer.retain(Case(good, src, id="special/1", label="x"))
    assert not (toy_library / RETAINED / escape_id("special/1")).exists()
    assert "special/1" not in {e["id"] for e in _doc(toy_library)["cases"]}


def test_a_manifest_temp_file_left_by_a_killed_write_is_cleaned_by_the_next_write(toy_library):
    import os
    import time

    stale = toy_library / ".cases.abc123.yaml.tmp"
    stale.write_text("cases: [half")
    fresh = toy_library / ".cases.def456.yaml.tmp"
    fresh.write_text("cases: [another writer, now")
    old = time.time() - 3600
    os.utime(stale, (old, old))
    memory = CaseMemory.open(toy_library, config=TOY)
    memory.relabel("dark/000", label="dim")
    assert not stale.exists() and fresh.exists()          # only one older than a minute


#: metadata JSON and Python carry but UTF-8 (the manifest) cannot hold: refused as invalid text
SURROGATE_META = {"a value": {"a": "x\ud800"}, "a key": {"\ud800": 1}, "a value in a list": {"a": [1, "\udfff"]},
                  "a nested key": {"a": {"\udc80": 1}}}


@pytest.mark.parametrize("how", ["relabel", "retain", "vcbr relabel --metadata"])
@pytest.mark.parametrize("kind", list(SURROGATE_META))
def test_metadata_that_is_not_valid_text_is_refused_in_one_line(toy_library, tmp_path, capsys, kind, how):
    import json

    from cbr.cli import main

    meta = SURROGATE_META[kind]
    before = (toy_library / MANIFEST).read_bytes()
    if how == "vcbr relabel --metadata":
        cfg = tmp_path / "toy.yaml"
        cfg.write_text(yaml.safe_dump(TOY_CONFIG))
        code = main(["relabel", str(toy_library), "dark/000", "--metadata", json.dumps(meta),
                     "--config", str(cfg)])
        err = capsys.readouterr().err.strip()
        assert code == 2 and err.count("\n") == 0 and "not valid text" in err, (code, err)
    else:
        writer = LibraryWriter(toy_library, "toy")
        with pytest.raises(VCBRError, match="not valid text") as exc:
            if how == "relabel":
                writer.relabel("dark/000", metadata=meta)
            else:
                writer.retain(Case(scene(1, 80), scene(2, 90), id="s/1", label="x", metadata=meta))
        assert "\n" not in str(exc.value)
        str(exc.value).encode("utf-8")          # the error itself is printable text
    assert (toy_library / MANIFEST).read_bytes() == before


def test_the_manifest_text_is_the_whole_dump_and_a_write_dumps_only_new_entries(monkeypatch):
    import cbr.library as library

    entries = [{"id": f"c/{i}", "label": "é" if i % 2 else "x", "initial": f"c/{i}-i.png",
                "final": f"c/{i}-f.png", "group": i, "objects": ["a", "b"] if i % 3 else [],
                "metadata": {"note": "two\nlines", "n": 1.5, "flag": True, "none": None}}
               for i in range(12)]
    kw = dict(Dumper=library._Dumper, sort_keys=False, allow_unicode=True, default_flow_style=None,
              width=100)
    text = library.ManifestText()
    for description in (None, "a library\nof two lines"):
        doc = {"name": "lib"} | ({"description": description} if description else {})
        assert text("lib", entries, description) == yaml.dump(doc | {"cases": entries}, **kw)
        assert text("lib", [], description) == yaml.dump(doc | {"cases": []}, **kw)
        odd = entries[:2] + ["just text", 7] + entries[2:]          # entries a hand edit left
        assert text("lib", odd, description) == yaml.dump(doc | {"cases": odd}, **kw)
        assert text("lib", ["a", "b"], description) == yaml.dump(doc | {"cases": ["a", "b"]}, **kw)
    text("lib", entries)
    dumped = []
    monkeypatch.setattr(library, "_dump", lambda doc: dumped.append(doc) or yaml.dump(doc, **kw))
    relabelled = [dict(e) for e in entries] + [{"id": "new", "label": "y", "initial": "n.png",
                                               "final": "m.png"}]
    relabelled[3]["label"] = "z"
    assert text("lib", relabelled) == yaml.dump({"name": "lib", "cases": relabelled}, **kw)
    assert [d for d in dumped if isinstance(d, list)] == [[relabelled[3]], [relabelled[-1]]]


def test_a_writer_reads_the_manifest_again_only_when_another_wrote_it(toy_library, monkeypatch):
    import cbr.retained as retained

    reads = []
    real = retained.read_manifest
    monkeypatch.setattr(retained, "read_manifest", lambda root: reads.append(root) or real(root))
    mine, other = LibraryWriter(toy_library, "toy"), LibraryWriter(toy_library, "toy")
    mine.relabel("dark/000", "a")
    mine.relabel("dark/001", "b")                      # its own manifest: not read again
    assert len(reads) == 1
    other.relabel("dark/002", "c")
    mine.remove("bright/000")                          # another writer's manifest: read
    assert len(reads) == 3
    labels = {c["id"]: c["label"] for c in _doc(toy_library)["cases"]}
    assert labels["dark/000"] == "a" and labels["dark/001"] == "b" and labels["dark/002"] == "c"
    assert "bright/000" not in labels
    (toy_library / MANIFEST).write_text((toy_library / MANIFEST).read_text().replace("label: b", "label: d"))
    mine.relabel("dark/000", "e")                      # an edit by hand is seen too
    assert {c["id"]: c["label"] for c in _doc(toy_library)["cases"]}["dark/001"] == "d"


def test_a_memory_parses_again_only_the_entries_its_writes_changed(toy_library, monkeypatch):
    import cbr.library as library

    memory = CaseMemory.open(toy_library, config=TOY)
    memory.relabel("dark/000", "first")                # the first write parses every entry
    parsed = []
    real = library.case_from_entry
    monkeypatch.setattr(library, "case_from_entry",
                        lambda root, entry, *a, **k: parsed.append(entry["id"]) or real(root, entry, *a, **k))
    memory.relabel("dark/001", "second")
    memory.retain(Case(scene(3, 40), scene(4, 40), id="new/1", label="dark"))
    assert set(parsed) == {"dark/001", "new/1"}        # (each checked, then taken in)
    assert {c.id: c.label for c in memory.cases}["dark/001"] == "second"
    again = CaseMemory.open(toy_library, config=TOY)
    assert [(c.id, c.label) for c in again.cases] == [(c.id, c.label) for c in memory.cases]


def test_folders_the_manifest_names_are_kept_without_resolving_every_entry(toy_library, monkeypatch):
    from cbr.retained import ORPHAN_AGE

    writer = LibraryWriter(toy_library, "toy")
    writer.retain(Case(scene(3, 40), scene(4, 40), id="kept/1", label="dark"))
    old = time.time() - ORPHAN_AGE - 10
    for folder in (toy_library / RETAINED).iterdir():
        os.utime(folder, (old, old))
    resolved = []
    real = LibraryWriter._named_folders
    monkeypatch.setattr(LibraryWriter, "_named_folders",
                        lambda self, entries: resolved.append(1) or real(self, entries))
    writer.relabel("dark/000", "x")
    assert resolved == [] and (toy_library / RETAINED / escape_id("kept/1")).is_dir()
    orphan = toy_library / RETAINED / "orphan"
    orphan.mkdir()
    (orphan / "initial.png").write_bytes(b"x")
    os.utime(orphan, (old, old))
    writer.relabel("dark/000", "y")
    assert resolved == [1] and not orphan.exists()
    assert (toy_library / RETAINED / escape_id("kept/1")).is_dir()


def test_a_case_removed_and_retained_again_elsewhere_with_other_images_is_scored_anew(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    other = LibraryWriter(toy_library, "toy")
    dark, bright = (scene(8, 40), scene(9, 40)), (scene(8, 230), scene(9, 230))
    other.retain(Case(*dark, id="re/y", label="dark"))
    memory.refresh()
    assert memory.retrieve(Demonstration(*dark), k=1).candidates[0].case.id == "re/y"
    other.remove("re/y")
    other.retain(Case(*bright, id="re/y", label="dark"))     # the same id, entry and paths
    memory.refresh()
    scores = memory.scores(Demonstration(*bright))["test-histogram"]
    fresh = CaseMemory.from_cases(CaseMemory.open(toy_library, config=TOY).cases, config=TOY)
    np.testing.assert_allclose(scores, fresh.scores(Demonstration(*bright))["test-histogram"])
    assert scores[memory.index_of("re/y")] == pytest.approx(scores.max())


def test_a_value_changed_to_an_equal_one_of_another_type_is_taken_in(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    memory.relabel("dark/000", metadata={"x": 1, "l": [0]})
    memory.relabel("dark/000", metadata={"x": True, "l": [False]})
    meta = memory.case("dark/000").metadata
    assert meta["x"] is True and meta["l"][0] is False
    assert _doc(toy_library)["cases"][0]["x"] is True


def test_an_edit_that_keeps_the_manifest_s_size_inode_and_time_is_not_overwritten(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    memory.relabel("dark/000", "abcd")
    path = toy_library / MANIFEST
    st = path.stat()
    text = path.read_text().replace("label: abcd", "label: ABCD")
    with open(path, "r+", encoding="utf-8") as fh:           # in place: the same inode and size
        fh.write(text)
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))       # a file system of coarse times
    assert (path.stat().st_ino, path.stat().st_size, path.stat().st_mtime_ns) == \
        (st.st_ino, st.st_size, st.st_mtime_ns)
    memory.relabel("dark/001", "other")
    labels = {c["id"]: c["label"] for c in _doc(toy_library)["cases"]}
    assert labels["dark/000"] == "ABCD" and labels["dark/001"] == "other"


def test_an_id_another_memory_removed_can_be_retained_at_once(toy_library):
    first, second = CaseMemory.open(toy_library, config=TOY), CaseMemory.open(toy_library, config=TOY)
    first.remove("dark/000")
    second.retain(Case(scene(3, 40), scene(4, 40), id="dark/000", label="dark"))
    assert "dark/000" in {c["id"] for c in _doc(toy_library)["cases"]}
