"""A manifest entry that does not load, written under a running memory (an edit by hand, another
tool): it is left out and reported (``skipped``), the other cases go on, writes still work and
say the truth, and the entry can be taken out by its id. Opening strictly still refuses it with
one line naming case and field."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from cbr import CaseMemory, Config
from cbr.case import Case, VCBRError
from cbr.errors import InputError
from tests.conftest import PLUGIN_DIR, REPO, TOY_CONFIG, scene, write_library
from tests.conftest import toy_target as _target

TOY = Config.from_dict(TOY_CONFIG)


def _deep(n: int) -> list:
    out: list = []
    inner = out
    for _ in range(n):
        inner.append([])
        inner = inner[0]
    return out


def _symlink_out(lib: Path, entry: dict) -> dict:
    (lib / "leak.png").symlink_to("/etc/passwd")
    return dict(entry, id="bad/1", initial="leak.png")


def _fifo(lib: Path, entry: dict) -> dict:
    os.mkfifo(lib / "pipe.png")
    return dict(entry, id="bad/1", final="pipe.png")


#: kind -> (make the bad entry from a good one, the key it is reported under, what the reason says)
BAD = {
    "an image symlinked out of the library": (_symlink_out, "bad/1", "symlink"),
    "a FIFO as an image": (_fifo, "bad/1", "not a regular file"),
    "an ANSI escape in the label": (lambda lib, e: dict(e, id="bad/1", label="a\x1b[31mb"), "bad/1", "printable"),
    "an ANSI escape in an object": (lambda lib, e: dict(e, id="bad/1", objects=["a\x1b[2Jb"]), "bad/1", "printable"),
    "an id of spaces": (lambda lib, e: dict(e, id="   "), "   ", "blank"),
    "metadata nested 300 deep": (lambda lib, e: dict(e, id="bad/1", extra=_deep(300)), "bad/1", "nested"),
    "a missing image file": (lambda lib, e: dict(e, id="bad/1", initial="nope.png"), "bad/1", "not found"),
    "a label that is not text": (lambda lib, e: dict(e, id="bad/1", label=["x"]), "bad/1", "label"),
    "an id of 100,000 characters": (lambda lib, e: dict(e, id="x" * 100_000), "#7", "id"),
    "an entry that is not a mapping": (lambda lib, e: "just text", "#7", "mapping"),
    "a duplicate id": (lambda lib, e: dict(e), "#7", "duplicate"),
}


def _edit(lib: Path, change) -> None:
    doc = yaml.safe_load((lib / "cases.yaml").read_text())
    doc["cases"].append(change(lib, dict(doc["cases"][0])))
    tmp = lib / "cases.yaml.edit"
    tmp.write_text(yaml.safe_dump(doc, sort_keys=False, allow_unicode=False, width=10**9))
    tmp.replace(lib / "cases.yaml")


@pytest.mark.parametrize("kind", list(BAD))
def test_a_bad_entry_edited_under_a_running_memory_is_reported_not_a_wedge(tmp_path, kind):
    make, key, says = BAD[kind]
    lib = write_library(tmp_path / "lib")
    memory = CaseMemory.open(lib, config=TOY)
    assert memory.retrieve(_target("dark")).best.case.label == "dark"
    _edit(lib, make)
    assert memory.retrieve(_target("dark")).best.case.label == "dark"   # not a wedge
    assert len(memory) == 6 and list(memory.skipped) == [key], memory.skipped
    assert says in memory.skipped[key] and "\n" not in memory.skipped[key]
    # a write answers the truth: done, and nothing written before a refusal
    memory.retain(Case(scene(1, 140), scene(2, 60), id="new/1", label="dark"))
    assert "new/1" in memory and len(memory) == 7 and list(memory.skipped) == [key]
    with pytest.raises(InputError, match=says if kind != "a duplicate id" else "duplicate"):
        CaseMemory.open(lib, config=TOY)                           # strict: one line, refused
    lenient = CaseMemory.open(lib, config=TOY, strict=False)
    assert len(lenient) == 7 and list(lenient.skipped) == [key]


@pytest.mark.parametrize("kind", [k for k, v in BAD.items() if not v[1].startswith("#")])
def test_a_refused_entry_is_removed_by_its_id_from_the_cli(tmp_path, kind):
    make, key, _ = BAD[kind]
    lib = write_library(tmp_path / "lib")
    _edit(lib, make)
    cfg = tmp_path / "toy.yaml"
    cfg.write_text(yaml.safe_dump(TOY_CONFIG))
    env = {"PYTHONPATH": f"{REPO}:{PLUGIN_DIR}", "PATH": "/usr/bin:/bin"}
    run = subprocess.run([sys.executable, "-m", "cbr.cli", "-q", "remove", str(lib), key, "--config", str(cfg)],
                         capture_output=True, text=True, timeout=120, env=env, cwd=REPO)
    assert run.returncode == 0, run.stderr
    assert f"removed the refused entry {key}" in run.stdout
    reopened = CaseMemory.open(lib, config=TOY)                    # strict open works again
    assert len(reopened) == 6 and reopened.skipped == {}
    if kind == "an image symlinked out of the library":
        assert Path("/etc/passwd").exists()                       # nothing outside deleted


def _huge_int(good: str) -> str:
    """The manifest with an integer of 100 000 digits in its first entry (PyYAML's int() of it
    raises ValueError: more than 4300 digits)."""
    return good.replace("\n  label:", "\n  orientation: " + "9" * 100_000 + "\n  label:", 1)


#: manifests that do not parse at all -> made from the good manifest's text
UNPARSED = {"an unclosed bracket": lambda good: "cases: [unclosed\n",
            "an integer of 100,000 digits in an entry": _huge_int}


@pytest.mark.parametrize("kind", list(UNPARSED))
def test_a_manifest_that_stops_parsing_keeps_the_cases_until_it_is_mended(tmp_path, kind):
    lib = write_library(tmp_path / "lib")
    memory = CaseMemory.open(lib, config=TOY)
    good = (lib / "cases.yaml").read_text()
    bad = UNPARSED[kind](good)
    assert bad != good
    (lib / "cases.yaml").write_text(bad)
    assert memory.retrieve(_target("bright")).best.case.label == "bright"
    assert len(memory) == 6 and list(memory.skipped) == ["manifest"]
    assert "not valid YAML" in memory.skipped["manifest"] and len(memory.skipped["manifest"]) < 1000
    with pytest.raises(InputError, match="not valid YAML"):
        memory.retain(Case(scene(1, 140), scene(2, 60), id="new/1", label="dark"))
    with pytest.raises(InputError, match="not valid YAML"):
        CaseMemory.open(lib, config=TOY)
    assert (lib / "cases.yaml").read_text() == bad   # nothing written over it
    (lib / "cases.yaml").write_text(good)
    assert memory.retrieve(_target("bright")).best.case.label == "bright"
    assert memory.skipped == {} and len(memory) == 6


# -- a case set aside (its image does not decode): removable and relabelled by its id ------------
def _undecodable(lib: Path, entry: dict) -> dict:
    (lib / "broken.png").write_bytes(b"\x89PNG\r\n\x1a\n" + b"\x00" * 200)
    return dict(entry, id="aside/1", initial="broken.png")


def _cli_run(lib: Path, tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    cfg = tmp_path / "toy.yaml"
    cfg.write_text(yaml.safe_dump(TOY_CONFIG))
    env = {"PYTHONPATH": f"{REPO}:{PLUGIN_DIR}", "PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-m", "cbr.cli", "-q", *args[:1], str(lib), *args[1:],
                           "--config", str(cfg)], capture_output=True, text=True, timeout=120, env=env,
                          cwd=REPO)


@pytest.mark.parametrize("when", ["at open", "under a running memory"])
@pytest.mark.parametrize("how", ["remove", "relabel", "vcbr remove", "vcbr relabel"])
def test_a_case_set_aside_is_removed_or_relabelled_by_its_id(tmp_path, how, when):
    lib = write_library(tmp_path / "lib")
    memory = CaseMemory.open(lib, config=TOY) if when != "at open" else None
    if memory is not None:
        assert memory.retrieve(_target("dark")).best.case.label == "dark"
    _edit(lib, _undecodable)
    if memory is None:
        memory = CaseMemory.open(lib, config=TOY)
    assert memory.retrieve(_target("dark")).best.case.label == "dark"
    assert list(memory.skipped) == ["aside/1"] and len(memory) == 6, memory.skipped
    if how == "remove":
        removed = memory.remove("aside/1")
        assert removed is not None and removed.id == "aside/1" and memory.skipped == {}
    elif how == "relabel":
        case = memory.relabel("aside/1", label="relabelled", metadata={"note": "fixed later"})
        assert case.label == "relabelled" and case.metadata["note"] == "fixed later"
        assert list(memory.skipped) == ["aside/1"] and len(memory) == 6     # still aside
    else:
        extra = ["--label", "relabelled"] if how == "vcbr relabel" else []
        run = _cli_run(lib, tmp_path, how.split()[1], "aside/1", *extra)
        assert run.returncode == 0, run.stderr
        assert ("removed aside/1" if how == "vcbr remove" else "relabelled aside/1") in run.stdout
    entries = {e["id"]: e for e in yaml.safe_load((lib / "cases.yaml").read_text())["cases"]}
    if "remove" in how:
        assert "aside/1" not in entries and len(entries) == 6
    else:
        assert entries["aside/1"]["label"] == "relabelled" and len(entries) == 7
    memory.refresh()
    assert memory.retrieve(_target("bright")).best.case.label == "bright" and len(memory) == 6
    assert list(memory.skipped) == ([] if "remove" in how else ["aside/1"]), memory.skipped


def test_a_case_set_aside_and_then_removed_by_hand_is_no_longer_reported(tmp_path):
    lib = write_library(tmp_path / "lib")
    memory = CaseMemory.open(lib, config=TOY)
    good = (lib / "cases.yaml").read_text()
    _edit(lib, _undecodable)
    assert memory.retrieve(_target("dark")).best.case.label == "dark"
    assert list(memory.skipped) == ["aside/1"]
    (lib / "cases.yaml.edit").write_text(good)             # another process takes it out
    (lib / "cases.yaml.edit").replace(lib / "cases.yaml")
    assert memory.retrieve(_target("dark")).best.case.label == "dark"
    assert memory.skipped == {} and len(memory) == 6
    _edit(lib, _undecodable)                              # and back: set aside again
    assert memory.retrieve(_target("dark")).best.case.label == "dark"
    assert list(memory.skipped) == ["aside/1"]


def _move_away(lib: Path) -> None:
    (lib / "cases.yaml").rename(lib / "cases.yaml.away")


def _truncate(lib: Path) -> None:
    (lib / "cases.yaml").rename(lib / "cases.yaml.away")
    (lib / "cases.yaml").write_text("")


def _fifo_manifest(lib: Path) -> None:
    (lib / "cases.yaml").rename(lib / "cases.yaml.away")
    os.mkfifo(lib / "cases.yaml")


@pytest.mark.parametrize("gone", [_move_away, _truncate, _fifo_manifest], ids=["missing", "empty", "a FIFO"])
def test_a_write_while_the_manifest_is_gone_writes_nothing_and_loses_no_case(tmp_path, gone):
    """A write must not start a new manifest from nothing: the orphan cleaner would then take
    every retained case's folder as an orphan."""
    lib = write_library(tmp_path / "lib")
    memory = CaseMemory.open(lib, config=TOY)
    memory.retain(Case(scene(1, 140), scene(2, 60), id="kept/1", label="dark"))
    folder = next((lib / "retained").iterdir())
    os.utime(folder, (1, 1))                                      # old enough to look orphaned
    gone(lib)
    with pytest.raises(VCBRError, match="missing|is empty|not a regular file"):
        memory.retain(Case(scene(3, 140), scene(4, 60), id="new/1", label="dark"))
    assert folder.is_dir() and any(folder.iterdir())
    assert len(memory) == 7 and memory.retrieve(_target("dark")).best.case.label == "dark"
    (lib / "cases.yaml").unlink(missing_ok=True)
    (lib / "cases.yaml.away").rename(lib / "cases.yaml")
    assert len(CaseMemory.open(lib, config=TOY)) == 7


@pytest.mark.parametrize("bad_id", ["h/8\x1b", 12345, ["a"]], ids=["escape", "an int", "a list"])
def test_an_entry_without_a_usable_id_is_removed_by_the_position_it_is_reported_under(tmp_path, bad_id):
    lib = write_library(tmp_path / "lib")
    memory = CaseMemory.open(lib, config=TOY)
    _edit(lib, lambda lib, e: dict(e, id=bad_id))
    assert memory.retrieve(_target("dark")).best.case.label == "dark"
    assert list(memory.skipped) == ["#7"]
    assert memory.remove("#7") is None
    assert memory.skipped == {} and len(memory) == 6
    assert len(yaml.safe_load((lib / "cases.yaml").read_text())["cases"]) == 6
    with pytest.raises(InputError, match="no case with id '#7'"):
        memory.remove("#7")                                       # gone: not the next entry
