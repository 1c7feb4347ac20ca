"""Prepared indexes saved beside the cache: identical scores after a reload, tombstones for
removed cases, damaged files rebuilt; case maintenance (remove, relabel) and other processes'
writes picked up."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import rankdata

from cbr import CaseMemory, Config, Demonstration
from cbr.case import Case, VCBRError
from cbr.datasets.tabletop import generate_library
from cbr.fusion import ranks
from cbr.library import load_library
from cbr.segments import INDEX_DIR, dump_tree, load_tree, map_npz
from tests.conftest import TOY_CONFIG, scene, write_library

REPO = Path(__file__).resolve().parent.parent
SMALL = Config.from_dict({"strategies": {"fractal": {"levels": 3, "min_block": 20},
                                         "sift-matching": {}, "sift-transformation": {"blur_levels": 2}}})
TOY = Config.from_dict(TOY_CONFIG)


@pytest.fixture(scope="module")
def libs(tmp_path_factory):
    """A rendered library whose representations are cached (copied for each test), and other
    demonstrations to use as targets and new cases."""
    root = tmp_path_factory.mktemp("index")
    template = generate_library(root / "template", participants=1, orientations=1,
                                skills=["box-closing", "pouring"], show_progress=False)
    CaseMemory.open(template, config=SMALL, show_progress=False).encode_all()
    extra = generate_library(root / "extra", seed=3, participants=1, orientations=1,
                             skills=["box-closing", "pouring"], show_progress=False)
    return root, extra


def _fresh_lib(root: Path, name: str) -> Path:
    """A copy of the template library: cases and cached representations, no saved index."""
    shutil.copytree(root / "template", root / name)
    assert not (root / name / INDEX_DIR).exists()
    return root / name


def _target(extra: Path, skill: str = "pouring") -> Demonstration:
    return Demonstration.from_paths(extra / f"{skill}/p1/a-1-initial.jpg", extra / f"{skill}/p1/a-1-final.jpg")


@dataclass
class Leaf:
    a: np.ndarray
    n: int


@dataclass
class Other:
    a: np.ndarray


def test_tree_round_trip_and_refusals(tmp_path):
    obj = {"levels": [Leaf(np.arange(5, dtype=np.int32), 3), Leaf(np.zeros((2, 2)), 0)],
           "shift": np.uint64(2 ** 63 + 5), "w": None, "t": (1.5, float("inf"))}
    arrays = dump_tree(obj, (Leaf,))
    np.savez(tmp_path / "x.npz", **arrays)
    back = load_tree(map_npz(tmp_path / "x.npz"), (Leaf,))
    assert isinstance(back["levels"][0], Leaf) and back["levels"][0].n == 3
    assert back["levels"][0].a.dtype == np.int32 and back["levels"][0].a.tolist() == [0, 1, 2, 3, 4]
    assert back["shift"] == np.uint64(2 ** 63 + 5) and isinstance(back["shift"], np.uint64)
    assert back["t"] == (1.5, float("inf")) and back["w"] is None
    back["levels"][0].a[0] = 9                      # private mapping: writable, file unchanged
    assert map_npz(tmp_path / "x.npz")[next(iter(arrays))][0] == 0
    with pytest.raises(TypeError, match="prepared_types"):
        dump_tree([Other(np.zeros(1))], (Leaf,))
    with pytest.raises(TypeError, match="object array"):
        dump_tree({"x": np.array([object()])})
    with pytest.raises(ValueError, match="prepared_types"):
        load_tree(arrays, ())                        # a type the strategy did not list


def test_ranks_match_scipy():
    rng = np.random.default_rng(1)
    for _ in range(300):
        x = rng.integers(0, 4, int(rng.integers(1, 20))).astype(float)
        assert np.array_equal(ranks(x), rankdata(-x, method="average"))


def test_saved_index_gives_identical_scores_without_loading_representations(libs):
    root, extra = libs
    lib = _fresh_lib(root, "saved")
    target = _target(extra)
    first = CaseMemory.open(lib, config=SMALL)
    want = first.scores(target)
    files = sorted(p.name for p in (lib / INDEX_DIR).iterdir())
    assert len([f for f in files if f.endswith(".npz")]) == 3 and len([f for f in files if f.endswith(".json")]) == 3
    warm = CaseMemory.open(lib, config=SMALL)
    got = warm.scores(target)
    for name in SMALL.strategies:
        assert warm.retriever.indexes[name].loaded_from_disk
        np.testing.assert_array_equal(got[name], want[name])
        assert all(r is None for r in warm.cache.held[name])     # no case representation was read
    # another parameter set gets its own index; the first one stays
    other = Config.from_dict({"strategies": {"sift-matching": {"ratio": 0.7}}})
    CaseMemory.open(lib, config=other).scores(target)
    assert len(list((lib / INDEX_DIR).glob("sift-matching-*.json"))) == 2


def test_retain_and_remove_update_the_index_and_scores_stay_exact(libs):
    root, extra = libs
    lib = _fresh_lib(root, "maintain")
    target = _target(extra)
    memory = CaseMemory.open(lib, config=SMALL)
    memory.scores(target)
    base = memory.retriever.indexes["fractal"].segments[0]
    new = load_library(extra)[1][:2]
    for case in new:
        memory.retain(Case(case.initial, case.final, id=f"new/{case.id}", label=case.label))
    assert (lib / "retained" / "new%2Fbox-closing%2Fp1%2Fa-1" / "initial.jpg").is_file()
    memory.scores(target)                             # the two new cases: a tail segment
    removed = memory.remove("new/box-closing/p1/a-1")
    assert removed.label == "box-closing" and len(memory) == 7
    assert not (lib / "retained" / "new%2Fbox-closing%2Fp1%2Fa-1").exists()
    memory.remove(memory.cases[1].id)                 # a case of the first segment: a tombstone
    got = memory.scores(target)
    segs = memory.retriever.indexes["fractal"].segments
    assert segs[0] is base and [(s.rows, s.n_alive) for s in segs] == [(6, 5), (2, 1)]
    fresh = CaseMemory.from_cases(memory.cases, config=SMALL).scores(target)
    for name in got:
        np.testing.assert_allclose(got[name], fresh[name], rtol=1e-12)
    # reopened: the tombstones were saved with the listing
    again = CaseMemory.open(lib, config=SMALL)
    assert [c.id for c in again.cases] == [c.id for c in memory.cases]
    reloaded = again.scores(target)
    assert again.retriever.indexes["fractal"].loaded_from_disk
    for name in got:
        np.testing.assert_allclose(reloaded[name], fresh[name], rtol=1e-12)
    with pytest.raises(VCBRError, match="no case with id"):
        memory.remove("nope")


def test_damaged_index_files_are_rebuilt(libs):
    root, extra = libs
    lib = _fresh_lib(root, "damaged")
    target = _target(extra)
    want = CaseMemory.open(lib, config=SMALL).scores(target)
    for f in (lib / INDEX_DIR).glob("fractal-*.npz"):
        f.write_bytes(f.read_bytes()[:1000])           # truncated
    for f in (lib / INDEX_DIR).glob("sift-matching-*.json"):
        f.write_text("{not json")
    for f in (lib / INDEX_DIR).glob("sift-transformation-*.json"):
        doc = json.loads(f.read_text())
        doc["segments"][0]["digests"] = doc["segments"][0]["digests"][:-1]   # of other cases
        f.write_text(json.dumps(doc))
    memory = CaseMemory.open(lib, config=SMALL)
    got = memory.scores(target)
    for name in want:
        np.testing.assert_array_equal(got[name], want[name])
    assert not any(memory.retriever.indexes[n].loaded_from_disk for n in ("fractal", "sift-matching"))
    np.testing.assert_array_equal(CaseMemory.open(lib, config=SMALL).scores(target)["fractal"], want["fractal"])


def test_relabel_and_other_processes_writes_are_picked_up(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    other = CaseMemory.open(toy_library, config=TOY)
    target = Demonstration(scene(77, 140), scene(78, 60, shift=20))
    assert memory.retrieve(target).best.case.label == "dark"
    changed = other.relabel("dark/000", label="darker", metadata={"note": "checked", "skill": None})
    assert changed.label == "darker" and changed.metadata == {"note": "checked"}
    other.retain(Case(scene(5, 250), scene(6, 10), id="odd/1", label="odd"))
    other.remove("bright/002")
    assert memory.stale() and memory.refresh() and not memory.stale()
    assert [c.id for c in memory.cases] == [c.id for c in other.cases] and len(memory) == 6
    assert memory.case("dark/000").label == "darker"
    best = memory.retrieve(Demonstration(scene(8, 250), scene(9, 10))).best
    assert best.case.id == "odd/1"
    with pytest.raises(VCBRError, match="reserved"):
        memory.relabel("dark/000", metadata={"label": "x"})
    with pytest.raises(VCBRError, match="non-empty"):
        memory.relabel("dark/000", label=" ")
    entry = next(e for e in __import__("yaml").safe_load((toy_library / "cases.yaml").read_text())["cases"]
                 if e["id"] == "dark/000")
    assert entry["label"] == "darker" and entry["note"] == "checked" and "skill" not in entry


def _cli(*args) -> subprocess.CompletedProcess:
    from tests.conftest import PLUGIN_DIR

    env = {"PYTHONPATH": f"{REPO}:{PLUGIN_DIR}", "PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-m", "cbr.cli", *map(str, args)], capture_output=True,
                          text=True, cwd=REPO, env=env)


def test_cli_remove_and_relabel(toy_library, tmp_path):
    cfg = tmp_path / "toy.json"
    cfg.write_text(json.dumps(TOY_CONFIG))    # JSON is YAML
    out = _cli("relabel", toy_library, "dark/001", "--label", "dim", "--metadata", '{"checked": true}',
               "--config", cfg)
    assert out.returncode == 0, out.stderr
    out = _cli("remove", toy_library, "bright/000", "--config", cfg)
    assert out.returncode == 0 and "5 cases" in out.stdout, out.stderr
    _, cases = load_library(toy_library)
    assert [c.id for c in cases if c.label == "dim"] == ["dark/001"] and len(cases) == 5
    for args in (("remove", toy_library, "bright/000"), ("relabel", toy_library, "dark/001"),
                 ("relabel", toy_library, "dark/001", "--metadata", "[1]")):
        bad = _cli(*args, "--config", cfg)
        assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1, bad.stderr


def test_retains_one_at_a_time_keep_few_segments_and_the_first_until_the_library_doubles(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    target = Demonstration(scene(77, 140), scene(78, 60, shift=20))
    memory.scores(target)
    index = memory.retriever.indexes["test-histogram"]
    base = index.segments[0]
    prepared_rows = []
    original = index.strategy.prepare
    index.strategy.prepare = lambda reps: prepared_rows.append(len(reps)) or original(reps)  # type: ignore[method-assign]
    for i in range(5):
        memory.retain(Case(scene(200 + i, 90), scene(300 + i, 200), id=f"more/{i}", label="more"))
        got = memory.scores(target)["test-histogram"]
        fresh = CaseMemory.from_cases(memory.cases, config=TOY).scores(target)["test-histogram"]
        np.testing.assert_allclose(got, fresh, rtol=1e-12)
        assert index.segments[0] is base                       # 6 cases: never prepared again
        assert len(index.segments) <= 1 + int(np.log2(len(memory))) + 1
    # sizes after 5 single retains: a binary counter, 4 + 1, each merge prepared once
    assert [s.rows for s in index.segments] == [6, 4, 1]
    assert prepared_rows == [1, 2, 1, 4, 1]
    for i in range(5, 7):
        memory.retain(Case(scene(200 + i, 90), scene(300 + i, 200), id=f"more/{i}", label="more"))
        memory.scores(target)
    assert [s.rows for s in index.segments] == [6, 4, 2, 1]
    memory.retain(Case(scene(210, 90), scene(310, 200), id="more/8", label="more"))
    memory.scores(target)
    # a write merges at most ``merge_inline`` (8) cases; the merge into the first one, which
    # they outgrew, is left to ``compact`` (a server's background merge)
    assert [s.rows for s in index.segments] == [6, 8] and prepared_rows[-1] == 8
    assert memory.compact() and not memory.compact()
    got = memory.scores(target)["test-histogram"]
    assert [s.rows for s in index.segments] == [14] and prepared_rows[-1] == 14
    np.testing.assert_allclose(got, CaseMemory.from_cases(memory.cases, config=TOY).scores(target)["test-histogram"])


def test_prepare_case_does_the_retains_encoding_and_calibration_ahead(toy_library):
    config = Config.from_dict({**TOY_CONFIG, "abstain": {"alpha": 0.2}})
    memory = CaseMemory.open(toy_library, config=config)
    memory.prepare_all()
    new = Case(scene(5, 250), scene(6, 10), id="odd/1", label="odd")
    memory.prepare_case(new)
    expected = float(np.max(memory.similarity("test-histogram", memory.encode(new, "test-histogram"))))
    strategy = memory.strategies["test-histogram"]
    calls = {"encode": 0, "similarity": 0}
    enc, sim = strategy.encode, strategy.similarity
    strategy.encode = lambda d: calls.__setitem__("encode", calls["encode"] + 1) or enc(d)  # type: ignore[method-assign]
    strategy.similarity = lambda r, p: calls.__setitem__("similarity", calls["similarity"] + 1) or sim(r, p)  # type: ignore[method-assign]
    memory.retain(new)
    calibration = memory.calibration("test-histogram")
    assert calls == {"encode": 0, "similarity": 0}        # nothing left to do after the write
    assert len(calibration) == 7 and expected in calibration.tolist()
    saved = json.loads(next((toy_library / INDEX_DIR).glob("*.calibration.json")).read_text())
    assert saved["scores"][memory.case("odd/1").digest()] == expected   # under the stored files' digest


def test_calibration_scores_a_fixed_sample_of_a_large_memory(toy_library):
    config = Config.from_dict({**TOY_CONFIG, "abstain": {"alpha": 0.2, "calibration_cases": 3}})
    memory = CaseMemory.open(toy_library, config=config)
    strategy = memory.strategies["test-histogram"]
    calls = []
    sim = strategy.similarity
    strategy.similarity = lambda r, p: calls.append(1) or sim(r, p)  # type: ignore[method-assign]
    calibration = memory.calibration("test-histogram")
    assert len(calibration) == 3 and len(calls) == 3          # three cases scored, not all six
    # the three whose content digests sort first, each its best score against the others
    digests = memory.digests()
    for i in sorted(range(len(digests)), key=digests.__getitem__)[:3]:
        s = memory.similarity("test-histogram", memory.encode(memory.cases[i], "test-histogram"))
        s[i] = -np.inf
        assert float(s.max()) in calibration.tolist()
    before = len(calls)
    assert memory.calibration("test-histogram").tolist() == calibration.tolist()
    assert len(calls) == before                                # saved: not scored again
    whole = CaseMemory.open(toy_library, config=Config.from_dict({**TOY_CONFIG, "abstain": {"alpha": 0.2}}))
    assert len(whole.calibration("test-histogram")) == len(memory.cases)
    with pytest.raises(VCBRError, match="calibration_cases"):
        Config.from_dict({**TOY_CONFIG, "abstain": {"calibration_cases": 0}})


def test_calibration_scores_of_another_index_variant_are_made_again(tmp_path):
    from cbr.novelty import Calibration

    calls = []
    nearest = lambda i: calls.append(i) or float(i)            # noqa: E731
    first = Calibration("s", "k", tmp_path)
    assert first.scores(["a", "b"], nearest, variant="full").tolist() == [0.0, 1.0]
    again = Calibration("s", "k", tmp_path)                    # from the saved file
    again.scores(["a", "b"], nearest, variant="full")
    assert calls == [0, 1]                                     # same variant: nothing scored
    again.scores(["a", "b"], nearest, variant="sampled")
    assert calls == [0, 1, 0, 1]                               # another: every case again


def _flip_a_digit(doc: dict) -> None:
    key = next(iter(doc["scores"]))
    text = repr(doc["scores"][key])
    i = next(j for j, ch in enumerate(text) if ch.isdigit() and ch != "0")
    doc["scores"][key] = float(text[:i] + str((int(text[i]) + 1) % 10) + text[i + 1:])


CALIBRATION_EDITS = {
    "a digit flipped": _flip_a_digit,
    "a score set to 1e308": lambda doc: doc["scores"].update({next(iter(doc["scores"])): 1e308}),
    "a score removed": lambda doc: doc["scores"].pop(next(iter(doc["scores"]))),
    "its checksum removed": lambda doc: doc.pop("sha256"),
    "scores swapped between two cases": lambda doc: doc.update(scores=dict(zip(
        doc["scores"], [*list(doc["scores"].values())[1::-1], *list(doc["scores"].values())[2:]]))),
}


@pytest.mark.parametrize("edit", list(CALIBRATION_EDITS))
def test_a_damaged_calibration_file_is_computed_again_never_trusted(tmp_path, edit):
    from cbr.novelty import Calibration

    nearest = lambda i: 0.1 * (i + 1) + 1 / 3                   # noqa: E731
    digests = ["a", "b", "c"]
    made = Calibration("s", "k", tmp_path).scores(digests, nearest).tolist()
    path = tmp_path / "s-k.calibration.json"
    doc = json.loads(path.read_text())
    assert doc["sha256"]
    CALIBRATION_EDITS[edit](doc)
    path.write_text(json.dumps(doc))
    calls = []
    again = Calibration("s", "k", tmp_path).scores(digests, lambda i: calls.append(i) or nearest(i))
    assert again.tolist() == made and calls == [0, 1, 2]        # recomputed, every case
    assert Calibration("s", "k", tmp_path).scores(digests, lambda i: 1 / 0).tolist() == made   # and saved


# -- saved files damaged, swapped or special: set aside and rebuilt, never a crash or a hang ---
def _saved(lib: Path, kind: str) -> Path:
    ext = ".npz" if kind == "npz" else ".json"
    return next(p for p in (lib / INDEX_DIR).glob(f"test-histogram-*{ext}")
                if not p.name.endswith(".calibration.json"))


def _special(path: Path, kind: str) -> None:
    path.unlink()
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    else:
        path.symlink_to("/dev/zero")


def _flip(path: Path, at: float) -> None:
    data = bytearray(path.read_bytes())
    data[int(len(data) * at)] ^= 0x01
    path.write_bytes(bytes(data))


def _edit_listing(lib: Path, edit) -> None:
    path = _saved(lib, "json")
    doc = json.loads(path.read_text())
    edit(doc)
    path.write_text(json.dumps(doc))


def _swap_in_another_librarys(lib: Path) -> None:
    other = write_library(lib.parent / "other", n_per_label=4)
    CaseMemory.open(other, config=TOY).scores(Demonstration(scene(1, 100), scene(2, 100)))
    shutil.copyfile(_saved(other, "npz"), _saved(lib, "npz"))


def _moved_out(path: Path) -> None:
    """``path`` moved outside the library, a symlink to it (an intact copy) left in its place."""
    outside = path.parent.parent.parent / "outside"
    outside.mkdir(exist_ok=True)
    shutil.move(path, outside / path.name)
    path.symlink_to(outside / path.name)


INDEX_DAMAGE = {
    "npz truncated": lambda lib: os.truncate(_saved(lib, "npz"), 200),
    "npz one byte flipped in its arrays": lambda lib: _flip(_saved(lib, "npz"), 0.5),
    "npz zeroed in place": lambda lib: _saved(lib, "npz").write_bytes(bytes(_saved(lib, "npz").stat().st_size)),
    "npz swapped with another library's": _swap_in_another_librarys,
    "npz a symlink to /dev/zero": lambda lib: _special(_saved(lib, "npz"), "dev-zero"),
    "npz a FIFO": lambda lib: _special(_saved(lib, "npz"), "fifo"),
    "npz a folder": lambda lib: _special(_saved(lib, "npz"), "folder"),
    "npz a symlink to its intact copy outside the library": lambda lib: _moved_out(_saved(lib, "npz")),
    "listing a symlink to its intact copy outside the library": lambda lib: _moved_out(_saved(lib, "json")),
    "listing [ x 100000": lambda lib: _saved(lib, "json").write_text("[" * 100000),
    "listing not JSON": lambda lib: _saved(lib, "json").write_text("{not json"),
    "listing a FIFO": lambda lib: _special(_saved(lib, "json"), "fifo"),
    "listing a symlink to /dev/zero": lambda lib: _special(_saved(lib, "json"), "dev-zero"),
    "listing a digest altered": lambda lib: _edit_listing(lib, lambda d: d["segments"][0].update(sha256="0" * 64)),
    "listing a size of 2^50": lambda lib: _edit_listing(lib, lambda d: d["segments"][0].update(size=1 << 50)),
    "listing a segment of text": lambda lib: _edit_listing(lib, lambda d: d.update(segments=["x"])),
    "listing of version 1 (no digests)": lambda lib: _edit_listing(lib, lambda d: (
        d.update(version=1), d["segments"][0].pop("sha256"))),
}


@pytest.mark.parametrize("damage", list(INDEX_DAMAGE))
def test_a_damaged_saved_index_is_set_aside_and_rebuilt(toy_library, damage, caplog):
    target = Demonstration(scene(77, 140), scene(78, 60, shift=20))
    want = CaseMemory.open(toy_library, config=TOY).scores(target)["test-histogram"]
    INDEX_DAMAGE[damage](toy_library)
    old = signal.signal(signal.SIGALRM, lambda *_: (_ for _ in ()).throw(TimeoutError("hung")))
    signal.alarm(30)
    try:
        memory = CaseMemory.open(toy_library, config=TOY)
        np.testing.assert_array_equal(memory.scores(target)["test-histogram"], want)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    assert not memory.retriever.indexes["test-histogram"].loaded_from_disk
    aside = list((toy_library / INDEX_DIR).glob("*.damaged-*"))
    assert len(aside) == (0 if "version 1" in damage else 1), aside
    again = CaseMemory.open(toy_library, config=TOY)   # the rebuilt index is saved and sound
    np.testing.assert_array_equal(again.scores(target)["test-histogram"], want)
    assert again.retriever.indexes["test-histogram"].loaded_from_disk


TRUNCATED_UNDER_A_READER = """
import os, sys
from pathlib import Path
import numpy as np
from cbr import CaseMemory, Config
from tests.conftest import TOY_CONFIG, toy_target
lib, how = Path(sys.argv[1]), sys.argv[2]
cfg = Config.from_dict(TOY_CONFIG)
before = CaseMemory.open(lib, config=cfg, show_progress=False)
want = {k: before.scores(toy_target(k))["test-histogram"] for k in ("dark", "bright")}
memory = CaseMemory.open(lib, config=cfg, show_progress=False)
assert np.array_equal(memory.scores(toy_target("dark"))["test-histogram"], want["dark"])
assert memory.retriever.indexes["test-histogram"].loaded_from_disk
for f in (lib / ".vcbr-index").glob("*.npz"):
    if how == "truncated":
        os.truncate(f, 100)
    else:
        with open(f, "r+b") as fh:
            fh.write(bytes(f.stat().st_size))
assert np.array_equal(memory.scores(toy_target("bright"))["test-histogram"], want["bright"])
print("survived")
"""


@pytest.mark.parametrize("how", ["truncated", "overwritten in place"])
def test_a_saved_index_changed_under_a_running_process_never_crashes_it(toy_library, how):
    from tests.conftest import PLUGIN_DIR

    out = subprocess.run([sys.executable, "-c", TRUNCATED_UNDER_A_READER, str(toy_library), how],
                         capture_output=True, text=True, cwd=REPO, timeout=120,
                         env={**os.environ, "PYTHONPATH": f"{REPO}{os.pathsep}{PLUGIN_DIR}"})
    assert out.returncode == 0 and "survived" in out.stdout, (out.returncode, out.stderr[-2000:])
