"""`vcbr init`, `vcbr import` and `vcbr info --json` on real folders in tmp_path: an empty
library every command accepts, imports from a folder of LABEL/DEMO/ pairs and from a CSV file,
bad entries reported with their path while the rest comes in (or nothing, with --strict), a
re-run adding nothing, a failed batch leaving neither manifest entries nor files, and the
examples of docs/library-format.md run as written through the installed `vcbr`."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from cbr import intake
from cbr.cli import main
from cbr.memory import CaseMemory
from tests.conftest import TOY_CONFIG

REPO = Path(__file__).resolve().parent.parent
VCBR = Path(sys.executable).parent / "vcbr"


def image(path: Path, seed: int) -> Path:
    """A small distinct picture (a grey field with a bright square placed by ``seed``)."""
    img = np.full((48, 64, 3), 40 + seed % 50, np.uint8)
    x, y = 4 + (seed * 7) % 40, 4 + (seed * 5) % 24
    img[y:y + 16, x:x + 16] = (200, 120 + seed % 100, 30)
    path.parent.mkdir(parents=True, exist_ok=True)
    assert cv2.imwrite(str(path), img)
    return path


def demo_folder(root: Path, labels=("pour", "stack", "close"), per_label=2, ext=".jpg") -> Path:
    """``root/LABEL/demoN/initial`` + ``final`` for each label; the first has a trajectory."""
    n = 0
    for label in labels:
        for _ in range(per_label):
            d = root / label / f"demo{n}"
            image(d / f"initial{ext}", 2 * n)
            image(d / f"final{ext}", 2 * n + 1)
            n += 1
    (root / labels[0] / "demo0" / "trajectory.csv").write_text("x,y\n1,2\n3,4\n")
    return root


def run(*argv: str) -> int:
    return main(["-q", *argv])


def manifest(lib: Path) -> list[dict]:
    return yaml.safe_load((lib / "cases.yaml").read_text())["cases"]


# -- init ----------------------------------------------------------------------------------
def test_init_makes_an_empty_library_that_every_command_accepts(tmp_path, capsys):
    lib = tmp_path / "mine"
    assert run("init", str(lib)) == 0
    assert yaml.safe_load((lib / "cases.yaml").read_text()) == {"name": "mine", "cases": []}
    assert ".vcbr-cache.sqlite*" in (lib / ".gitignore").read_text()
    assert len(CaseMemory.open(lib, config=TOY_CONFIG, show_progress=False)) == 0
    assert run("info", str(lib), "--json") == 0
    assert json.loads(capsys.readouterr().out)["cases"] == 0
    assert run("validate", str(lib)) == 0
    src = demo_folder(tmp_path / "src", labels=("pour",), per_label=1)
    assert run("retain", str(lib), "--initial", str(src / "pour/demo0/initial.jpg"),
               "--final", str(src / "pour/demo0/final.jpg"), "--label", "pour") == 0
    assert [c["label"] for c in manifest(lib)] == ["pour"]


def test_init_refuses_a_library_or_a_folder_with_files(tmp_path, capsys):
    lib = tmp_path / "mine"
    assert run("init", str(lib)) == 0
    before = (lib / "cases.yaml").read_bytes()
    capsys.readouterr()
    assert run("init", str(lib)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "already holds a case library" in err
    assert (lib / "cases.yaml").read_bytes() == before
    other = tmp_path / "photos"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    assert run("init", str(other)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not empty" in err and "notes.txt" in err
    assert sorted(os.listdir(other)) == ["notes.txt"]
    (tmp_path / "file").write_text("")
    assert run("init", str(tmp_path / "file")) == 2
    empty = tmp_path / "empty"
    empty.mkdir()
    assert run("init", str(empty), "--name", "kitchen") == 0
    assert yaml.safe_load((empty / "cases.yaml").read_text())["name"] == "kitchen"


# -- import from a folder ------------------------------------------------------------------
def test_import_of_a_folder_through_the_installed_command(tmp_path):
    """The acceptance check's sequence, via the real entry point: init, import, info --json."""
    src = demo_folder(tmp_path / "src", labels=("pour", "stack", "close", "sort"), per_label=3)
    env = {**os.environ, "PATH": f"{VCBR.parent}:{os.environ.get('PATH', '')}"}
    for argv in (["init", "mine"], ["import", "mine", "--from", str(src)]):
        done = subprocess.run([str(VCBR), *argv], cwd=tmp_path, env=env, capture_output=True,
                              text=True, timeout=300)
        assert done.returncode == 0, done.stderr
    assert "imported 12 case(s)" in done.stdout and "holds 12 cases" in done.stdout
    info = subprocess.run([str(VCBR), "info", "mine", "--json"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300)
    assert info.returncode == 0, info.stderr
    doc = json.loads(info.stdout)
    assert doc["cases"] == 12 and doc["config"] == "default"
    assert doc["labels"] == {"close": 3, "pour": 3, "sort": 3, "stack": 3}
    assert {"visual_cbr", "opencv", "numpy", "config_digest"} <= set(doc["provenance"])
    assert doc["provenance"]["config_digest"]


def test_a_folder_import_copies_files_and_names_cases_label_slash_demo(tmp_path):
    src = demo_folder(tmp_path / "src")
    lib = tmp_path / "lib"
    run("init", str(lib))
    assert run("import", str(lib), "--from", str(src)) == 0
    entries = manifest(lib)
    assert [e["id"] for e in entries] == ["close/demo4", "close/demo5", "pour/demo0",
                                          "pour/demo1", "stack/demo2", "stack/demo3"]
    first = next(e for e in entries if e["id"] == "pour/demo0")
    assert first["label"] == "pour"
    assert first["initial"] == "retained/pour%2Fdemo0/initial.jpg"
    assert (lib / first["initial"]).read_bytes() == (src / "pour/demo0/initial.jpg").read_bytes()
    assert (lib / first["trajectory"]).read_text() == "x,y\n1,2\n3,4\n"
    assert "trajectory" not in next(e for e in entries if e["id"] == "pour/demo1")
    memory = CaseMemory.open(lib, config=TOY_CONFIG, show_progress=False)
    assert len(memory) == 6 and memory.case("pour/demo0").trajectory.shape == (2, 2)
    target = memory.case("stack/demo2")
    assert memory.retrieve(target, k=1).best.case.id == "stack/demo2"
    # the source may go: the library holds its own copies
    for p in sorted(src.rglob("*"), reverse=True):
        p.unlink() if p.is_file() else p.rmdir()
    assert run("validate", str(lib)) == 0


def test_running_the_same_import_again_adds_nothing(tmp_path, capsys):
    src = demo_folder(tmp_path / "src")
    lib = tmp_path / "lib"
    run("init", str(lib))
    assert run("import", str(lib), "--from", str(src)) == 0
    before = (lib / "cases.yaml").read_bytes()
    capsys.readouterr()
    assert run("import", str(lib), "--from", str(src)) == 0
    assert "imported 0 case(s)" in capsys.readouterr().out
    assert (lib / "cases.yaml").read_bytes() == before
    image(src / "pour" / "demo9" / "initial.png", 90)       # one new demonstration: only it
    image(src / "pour" / "demo9" / "final.png", 91)
    assert run("import", str(lib), "--from", str(src)) == 0
    out = capsys.readouterr().out
    assert "imported 1 case(s)" in out and "6 already there" in out
    assert len(manifest(lib)) == 7 and manifest(lib)[-1]["final"].endswith("/final.png")


def test_bad_entries_are_reported_with_their_path_and_the_rest_imported(tmp_path, capsys):
    src = demo_folder(tmp_path / "src")
    (src / "pour" / "demo0" / "final.jpg").unlink()                     # missing final
    (src / "stack" / "demo2" / "initial.jpg").write_bytes(b"not a picture")   # unreadable
    image(src / "close" / "demo4" / "initial.png", 70)                  # ambiguous initial
    (src / "stack" / "demo3" / "trajectory.csv").write_text("x,y\n1,nan\n")   # bad trajectory
    lib = tmp_path / "lib"
    run("init", str(lib))
    capsys.readouterr()
    assert run("import", str(lib), "--from", str(src)) == 1
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 4 and all(line.startswith("vcbr: bad entry ") for line in lines)
    said = {line.split(": ")[1].removeprefix("bad entry "): line for line in lines}
    assert set(said) == {str(src / p) for p in ("pour/demo0", "stack/demo2", "close/demo4",
                                                 "stack/demo3")}
    assert "final.(jpg|png) is missing" in said[str(src / "pour/demo0")]
    assert "cannot decode" in said[str(src / "stack/demo2")]
    assert "ambiguous" in said[str(src / "close/demo4")]
    assert "NaN" in said[str(src / "stack/demo3")]
    assert sorted(e["id"] for e in manifest(lib)) == ["close/demo5", "pour/demo1"]
    assert "4 bad entries left out" in out
    assert sorted(os.listdir(lib / "retained")) == ["close%2Fdemo5", "pour%2Fdemo1"]


def test_strict_and_dry_run_write_nothing(tmp_path, capsys):
    src = demo_folder(tmp_path / "src")
    (src / "pour" / "demo1" / "final.jpg").unlink()
    lib = tmp_path / "lib"
    run("init", str(lib))
    before = sorted(os.listdir(lib)), (lib / "cases.yaml").read_bytes()
    capsys.readouterr()
    assert run("import", str(lib), "--from", str(src), "--strict") == 2
    err = capsys.readouterr().err
    assert "pour/demo1" in err and err.strip().splitlines()[-1].startswith("vcbr: error: 1 bad entry")
    assert run("import", str(lib), "--from", str(src), "--dry-run") == 1
    assert "would import 5 case(s)" in capsys.readouterr().out
    assert (sorted(os.listdir(lib)), (lib / "cases.yaml").read_bytes()) == before


def test_an_id_held_with_other_images_is_reported_not_replaced(tmp_path, capsys):
    src = demo_folder(tmp_path / "src")
    lib = tmp_path / "lib"
    run("init", str(lib))
    run("import", str(lib), "--from", str(src))
    held = (lib / "retained" / "pour%2Fdemo0" / "final.jpg").read_bytes()
    image(src / "pour" / "demo0" / "final.jpg", 77)
    capsys.readouterr()
    assert run("import", str(lib), "--from", str(src)) == 1
    err = capsys.readouterr().err
    assert "pour/demo0" in err and "other images" in err and "not replaced" in err
    assert (lib / "retained" / "pour%2Fdemo0" / "final.jpg").read_bytes() == held
    assert len(manifest(lib)) == 6


def test_bad_sources_and_libraries_are_one_line_errors(tmp_path, capsys):
    lib = tmp_path / "lib"
    run("init", str(lib))
    (tmp_path / "empty").mkdir()
    (tmp_path / "x.txt").write_text("")
    (tmp_path / "nocols.csv").write_text("name,a,b\nx,y,z\n")
    cases = [["import", str(lib), "--from", str(tmp_path / "nowhere")],
             ["import", str(lib), "--from", str(tmp_path / "empty")],
             ["import", str(lib), "--from", str(tmp_path / "x.txt")],
             ["import", str(lib), "--from", str(tmp_path / "nocols.csv")],
             ["import", str(tmp_path / "empty"), "--from", str(demo_folder(tmp_path / "src"))]]
    for argv in cases:
        capsys.readouterr()
        assert run(*argv) == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("vcbr: error: "), (argv, err)
    assert "vcbr init" in err
    assert manifest(lib) == []


def test_a_failed_batch_leaves_the_manifest_and_no_files(tmp_path, monkeypatch):
    src = demo_folder(tmp_path / "src")
    lib = tmp_path / "lib"
    run("init", str(lib))
    monkeypatch.setattr(intake, "BATCH_CASES", 4)
    real_copy, calls = intake._copy, []

    def copy(root, item, created):
        calls.append(item.id)
        if len(calls) == 6:                   # the second batch, midway: a full disk
            raise OSError(28, "No space left on device")
        return real_copy(root, item, created)

    monkeypatch.setattr(intake, "_copy", copy)
    assert run("import", str(lib), "--from", str(src)) == 2
    first_batch = calls[:4]
    assert [e["id"] for e in manifest(lib)] == first_batch
    assert sorted(os.listdir(lib / "retained")) == sorted(f.replace("/", "%2F") for f in first_batch)
    monkeypatch.setattr(intake, "_copy", real_copy)
    assert run("import", str(lib), "--from", str(src)) == 0         # the re-run finishes it
    assert len(manifest(lib)) == 6 and len(os.listdir(lib / "retained")) == 6


def test_an_import_keeps_cases_retained_by_another_writer_meanwhile(tmp_path, monkeypatch):
    """Each batch re-reads the manifest under the lock: a case written between two batches
    (by `vcbr retain`, the service, another import) stays."""
    src = demo_folder(tmp_path / "src")
    other = demo_folder(tmp_path / "other", labels=("wipe",), per_label=1)
    lib = tmp_path / "lib"
    run("init", str(lib))
    monkeypatch.setattr(intake, "BATCH_CASES", 3)
    items, problems = intake.read_source(src)
    good = intake.check_items(items, problems)
    done = []

    def between(n):            # after each batch, outside the lock: a retain from elsewhere
        done.append(n)
        if len(done) == 1:
            assert main(["-q", "retain", str(lib), "--initial", str(other / "wipe/demo0/initial.jpg"),
                         "--final", str(other / "wipe/demo0/final.jpg"), "--label", "wipe",
                         "--id", "wipe/1", "--config", str(toy_config(tmp_path))]) == 0

    report = intake.import_items(lib, good, intake.Report(), between)
    assert done == [3, 3] and problems == {} and report.cases == 7
    ids = [e["id"] for e in manifest(lib)]
    assert ids[3] == "wipe/1" and len(ids) == 7 and sorted(report.imported) == sorted(i.id for i in good)


def toy_config(tmp_path: Path) -> Path:
    path = tmp_path / "toy.yaml"
    path.write_text(yaml.safe_dump(TOY_CONFIG))
    return path


# -- import from a CSV file ----------------------------------------------------------------
def test_a_csv_import_with_stable_ids_group_trajectory_and_metadata(tmp_path, capsys, monkeypatch):
    data = tmp_path / "data"
    for i in range(4):
        image(data / f"s{i}-a.jpg", 10 + 2 * i)
        image(data / f"s{i}-b.png", 11 + 2 * i)
    (data / "t0.csv").write_text("x,y,z\n0,0,0\n1,1,1\n")
    rows = ["pour,s0-a.jpg,s0-b.png,p1,t0.csv,evening",
            "pour,s1-a.jpg,s1-b.png,p2,,",
            "stack,s2-a.jpg,s2-b.png,,,morning",
            "stack,s3-a.jpg,s3-b.png,p1,,"]
    (data / "list.csv").write_text("label,initial,final,group,trajectory,light\n" + "\n".join(rows) + "\n")
    lib = tmp_path / "lib"
    run("init", str(lib))
    monkeypatch.chdir(lib)         # paths are relative to the CSV's folder, not the cwd
    assert run("import", str(lib), "--from", str(data / "list.csv")) == 0
    entries = manifest(lib)
    assert [e["label"] for e in entries] == ["pour", "pour", "stack", "stack"]
    assert all(re.fullmatch(r"(pour|stack)/[0-9a-f]{12}", e["id"]) for e in entries)
    assert entries[0]["group"] == "p1" and "group" not in entries[2]
    assert entries[0]["light"] == "evening" and "light" not in entries[1]
    assert (lib / entries[0]["trajectory"]).read_text().startswith("x,y,z")
    ids = [e["id"] for e in entries]
    # reordered, with a new row: the same ids for the same rows, only the new one imported
    image(data / "s4-a.jpg", 30)
    image(data / "s4-b.jpg", 31)
    (data / "list.csv").write_text("label,final,initial\n" + "\n".join(
        f"{r.split(',')[0]},{r.split(',')[2]},{r.split(',')[1]}" for r in reversed(rows)) +
        "\nsort,s4-b.jpg,s4-a.jpg\n")
    capsys.readouterr()
    assert run("import", str(lib), "--from", str(data / "list.csv")) == 0
    out = capsys.readouterr().out
    assert "imported 1 case(s)" in out and "4 already there" in out
    assert [e["id"] for e in manifest(lib)][:4] == ids and len(manifest(lib)) == 5


def test_csv_rows_that_are_bad_are_reported_by_line(tmp_path, capsys):
    data = tmp_path / "data"
    image(data / "a.jpg", 1)
    image(data / "b.jpg", 2)
    (data / "list.csv").write_text("\ufefflabel,initial,final,id\n"
                                   "pour,a.jpg,b.jpg,\n"          # line 2: good
                                   ",a.jpg,b.jpg,\n"              # line 3: empty label
                                   "pour,a.jpg,b.jpg,\n"          # line 4: the same case again
                                   "pour,a.jpg,gone.jpg,\n"       # line 5: missing final
                                   "pour,a.jpg\n"                 # line 6: short row
                                   "stack,a.jpg,b.jpg,my/id\n"    # line 7: good, its own id
                                   "stack,b.jpg,a.jpg,my/id\n")   # line 8: id repeated
    lib = tmp_path / "lib"
    run("init", str(lib))
    capsys.readouterr()
    assert run("import", str(lib), "--from", str(data / "list.csv")) == 1
    err = capsys.readouterr().err
    for line in (3, 4, 5, 6, 8):
        assert f"list.csv:{line}: " in err, (line, err)
    assert "list.csv:2:" not in err and "list.csv:7:" not in err
    assert "empty label" in err and "gone.jpg" in err and "repeats" in err
    assert len(manifest(lib)) == 2 and manifest(lib)[1]["id"] == "my/id"


# -- info --json ---------------------------------------------------------------------------
def test_info_json_counts_cases_labels_and_groups(tmp_path, capsys):
    src = demo_folder(tmp_path / "src")
    lib = tmp_path / "lib"
    run("init", str(lib))
    run("import", str(lib), "--from", str(src))
    capsys.readouterr()
    assert run("info", str(lib), "--json", "--config", str(toy_config(tmp_path))) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["cases"] == 6 and doc["labels"] == {"close": 2, "pour": 2, "stack": 2}
    assert doc["groups"] == {} and doc["cached"] == {"test-histogram": 0}
    assert doc["config"] == str(toy_config(tmp_path))
    assert doc["provenance"]["visual_cbr"] and doc["provenance"]["opencv"] == cv2.__version__


# -- the documented examples ---------------------------------------------------------------
def doc_blocks(language: str) -> list[str]:
    text = (REPO / "docs" / "library-format.md").read_text()
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


@pytest.mark.slow
def test_the_library_format_examples_run_as_written(tmp_path):
    env = {**os.environ, "PATH": f"{VCBR.parent}:/usr/bin:/bin"}
    for block in doc_blocks("sh"):
        done = subprocess.run(["bash", "-e", "-c", block], cwd=tmp_path, env=env,
                              capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr[-2000:]
    assert json.loads(subprocess.run([str(VCBR), "info", "mine", "--json"], cwd=tmp_path, env=env,
                                     capture_output=True, text=True).stdout)["cases"] == 5
    outputs = []
    for block in doc_blocks("python"):
        done = subprocess.run([sys.executable, "-c", block], cwd=tmp_path, env=env,
                              capture_output=True, text=True, timeout=900)
        assert done.returncode == 0, done.stderr[-2000:]
        outputs.append(done.stdout)
    assert outputs[0].startswith("5 ['close', 'pour', 'stack']\n")
    assert outputs[1] == "['final', 'id', 'initial', 'label']\n"


def test_the_image_suffix_may_be_in_any_letter_case(tmp_path):
    src = tmp_path / "src"
    image(src / "pour" / "a" / "initial.JPG", 1)
    image(src / "pour" / "a" / "final.Jpeg", 2)
    lib = tmp_path / "lib"
    run("init", str(lib))
    assert run("import", str(lib), "--from", str(src)) == 0
    entry = manifest(lib)[0]
    assert entry["initial"].endswith("/initial.jpg") and entry["final"].endswith("/final.jpeg")


def test_images_one_level_too_shallow_are_reported_and_stems_in_any_case_are_read(tmp_path, capsys):
    """Found by a blind probe: LABEL/initial.jpg vanished without a word, and FINAL.JPG was
    'missing' beside initial.JPG."""
    src = tmp_path / "src"
    image(src / "flat" / "initial.jpg", 1)
    image(src / "flat" / "final.jpg", 2)
    image(src / "upper" / "A" / "initial.JPG", 3)
    image(src / "upper" / "A" / "FINAL.JPG", 4)
    lib = tmp_path / "lib"
    run("init", str(lib))
    capsys.readouterr()
    assert run("import", str(lib), "--from", str(src)) == 1
    err = capsys.readouterr().err
    assert f"bad entry {src / 'flat'}: holds images directly" in err and "LABEL/DEMO/initial.jpg" in err
    assert [c["id"] for c in manifest(lib)] == ["upper/A"]


def test_an_import_whose_every_entry_fails_at_the_copy_is_exit_2_like_one_that_fails_early(tmp_path, capsys):
    src = demo_folder(tmp_path / "src", labels=("pour",), per_label=1)
    lib = tmp_path / "lib"
    run("init", str(lib))
    run("import", str(lib), "--from", str(src))
    image(src / "pour" / "demo0" / "final.jpg", 77)          # the one entry now holds other images
    capsys.readouterr()
    assert run("import", str(lib), "--from", str(src)) == 2   # nothing changed: bad input
    assert "not replaced" in capsys.readouterr().err and len(manifest(lib)) == 1
