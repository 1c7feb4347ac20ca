"""CaseMemory: retain, reopen, retrieve, cache invalidation, crash safety, revise and reuse."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import cv2
import numpy as np
import pytest

from cbr import CaseMemory, Config, Demonstration
from cbr.case import Case, VCBRError
from cbr.errors import ConfigError, StoreError
from cbr.library import load_library
from cbr.store import STORE_NAME
from tests.conftest import TOY_CONFIG, HistogramStrategy, scene, write_library
from tests.conftest import toy_target as _target

REPO = Path(__file__).resolve().parent.parent
TOY = Config.from_dict(TOY_CONFIG)


def test_retrieve_ranks_same_skill_first(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    for label in ("dark", "bright"):
        r = memory.retrieve(_target(label), k=3)
        assert [c.case.label for c in r.candidates] == [label] * 3
        assert [c.rank for c in r.candidates] == [1, 2, 3]
        scores = [c.score for c in r.candidates]
        assert scores == sorted(scores, reverse=True)
        assert set(r.candidates[0].scores) == {"test-histogram"}
        assert "test-histogram" in r.target_representations


def test_retrieve_rejects_bad_input(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    with pytest.raises(VCBRError, match="positive integer"):
        memory.retrieve(_target("dark"), k=0)
    with pytest.raises(VCBRError, match="must be a Demonstration"):
        memory.retrieve("si.png")  # type: ignore[arg-type]
    with pytest.raises(VCBRError, match="no case with id"):
        memory.retrieve(_target("dark"), candidates=["nope"])


def test_retain_reopen_retrieve(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    new = Case(scene(5, 250), scene(6, 10), id="odd/001", label="odd", group="p9",
               trajectory=np.array([[10.0, 20.0, 0.0], [30.0, 40.0, 1.0]]))
    stored = memory.retain(new)
    assert stored.initial.path is not None and stored.initial.path.is_file()
    with pytest.raises(VCBRError, match="duplicate"):
        memory.retain(new)
    reopened = CaseMemory.open(toy_library, config=TOY)
    assert len(reopened) == 7
    got = reopened.case("odd/001")
    assert got.label == "odd" and got.group == "p9"
    np.testing.assert_allclose(got.trajectory, new.trajectory, atol=1e-4)
    best = reopened.retrieve(Demonstration(scene(8, 250), scene(9, 10))).best
    assert best.case.id == "odd/001"


def test_cache_is_reused_and_invalidated(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    memory.encode_all()
    assert memory.store.count("test-histogram") == 6
    # same parameters, same images: nothing is encoded again
    again = CaseMemory.open(toy_library, config=TOY)
    calls = []
    strat = again.strategies["test-histogram"]
    original = strat.encode
    strat.encode = lambda d: calls.append(1) or original(d)  # type: ignore[method-assign]
    again.encode_all()
    assert calls == []
    # a changed parameter: a new cache entry per case
    other = CaseMemory.open(toy_library, config=Config.from_dict(
        {"strategies": {"test-histogram": {"bins": 8}}}))
    other.encode_all()
    assert memory.store.count("test-histogram") == 12
    assert len(other.representations("test-histogram")[0]["i"]) == 8
    # a changed image: that case alone is encoded again, and the new content is what is served
    path = toy_library / "dark" / "000" / "initial.png"
    cv2.imwrite(str(path), np.full((180, 300, 3), 255, np.uint8))
    changed = CaseMemory.open(toy_library, config=TOY)
    changed.encode_all()
    assert changed.store.count("test-histogram") == 13
    assert changed.representations("test-histogram")[0]["i"][-1] == pytest.approx(1.0)


def test_target_images_of_another_size(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    small = Demonstration(cv2.resize(scene(3, 140), (150, 90)), cv2.resize(scene(4, 60), (120, 120)))
    assert memory.retrieve(small).best.case.label == "dark"


def test_in_memory_and_save(tmp_path, toy_library):
    _, cases = load_library(toy_library)
    memory = CaseMemory.from_cases(cases, config=TOY)
    memory.retain(Case(scene(1, 200), scene(2, 200), id="array/1", label="flat"))
    saved = memory.save(tmp_path / "copy")
    assert len(saved) == 7 and (tmp_path / "copy" / STORE_NAME).exists()
    assert len(CaseMemory.open(tmp_path / "copy", config=TOY)) == 7


def test_revise_records_feedback_and_retains(toy_library):
    memory = CaseMemory.open(toy_library, config=TOY)
    target = _target("dark")
    r = memory.retrieve(target)
    assert memory.revise(target, r, label="dark") is True
    assert memory.revise(target, r, correct=False) is False
    with pytest.raises(VCBRError, match="contradicts"):
        memory.revise(target, r, label="dark", correct=False)
    with pytest.raises(VCBRError, match="true label"):
        memory.revise(target, r)
    memory.revise(target, r, label="dark", retain_as="dark/new")
    fb = CaseMemory.open(toy_library, config=TOY).feedback()
    assert [f["correct"] for f in fb] == [True, False, True]
    assert fb[0]["strategy_correct"] == {"test-histogram": True}
    assert "dark/new" in {c.id for c in CaseMemory.open(toy_library, config=TOY).cases}


def test_reuse_maps_the_action_model_into_the_target_frame(tmp_path):
    rng = np.random.default_rng(3)
    base = cv2.GaussianBlur((rng.random((240, 320, 3)) * 255).astype(np.uint8), (5, 5), 0)
    shifted = np.zeros_like(base)
    shifted[:, 30:] = base[:, :-30]   # the target's scene is the case's moved 30 px right
    traj = np.array([[100.0, 50.0, 0.2], [150.0, 80.0, 0.1]])
    case = Case(base, base, id="c", label="x", trajectory=traj)
    with pytest.raises(VCBRError, match="no 'reuse' section"):
        CaseMemory.from_cases([case], config=TOY).reuse(CaseMemory.from_cases([case], config=TOY)
                                                       .retrieve(Demonstration(base, base)), base)
    config = Config.from_dict({**TOY_CONFIG, "reuse": {"method": "sift-similarity"}})
    memory = CaseMemory.from_cases([case], config=config)
    target = Demonstration(shifted, shifted)
    out = memory.reuse(memory.retrieve(target), target)
    assert out.estimated and out.inliers >= 10
    np.testing.assert_allclose(out.trajectory[:, 0], traj[:, 0] + 30, atol=1.0)
    np.testing.assert_allclose(out.trajectory[:, 1:], traj[:, 1:], atol=1.0)
    nothing = CaseMemory.from_cases([Case(base, base, id="n", label="x")], config=config)
    with pytest.raises(VCBRError, match="no action model"):
        nothing.reuse(nothing.retrieve(target), target)


CHILD = textwrap.dedent("""
    import os, sys, time
    sys.path.insert(0, {repo!r})
    import tests.conftest as c
    from cbr import CaseMemory, Config
    from cbr.case import Case
    import cbr.library as lib
    real_replace = os.replace
    def slow_replace(a, b):
        print("replacing", flush=True)
        time.sleep(30)
        real_replace(a, b)
    memory = CaseMemory.open(sys.argv[1], config=Config.from_dict(c.TOY_CONFIG))
    for i in range(10):
        if i == 2:
            lib.os.replace = slow_replace
        memory.retain(Case(c.scene(i, 100), c.scene(i + 50, 150), id=f"new/{{i}}", label="new"))
        print("retained", f"new/{{i}}", flush=True)
""")


def test_retain_killed_midway_leaves_an_openable_memory(toy_library, tmp_path):
    script = tmp_path / "child.py"
    script.write_text(CHILD.format(repo=str(REPO)))
    proc = subprocess.Popen([sys.executable, str(script), str(toy_library)],
                            stdout=subprocess.PIPE, text=True)
    retained = []
    assert proc.stdout is not None
    for line in proc.stdout:
        if line.startswith("retained"):
            retained.append(line.split()[1])
        if line.startswith("replacing"):
            os.kill(proc.pid, signal.SIGKILL)
            break
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    assert retained == ["new/0", "new/1"]
    memory = CaseMemory.open(toy_library, config=TOY)
    ids = {c.id for c in memory.cases}
    assert {"new/0", "new/1"} <= ids and "new/2" not in ids and len(ids) == 8
    memory.retain(Case(scene(1, 100), scene(2, 150), id="new/2", label="new"))
    assert len(CaseMemory.open(toy_library, config=TOY)) == 9


def test_score_only_parameters_keep_the_cache():
    from cbr.registry import params_hash
    from cbr.strategies.fractal import FractalStrategy

    assert params_hash(FractalStrategy(alpha=0.5, combine_levels="max")) == params_hash(FractalStrategy())
    assert params_hash(FractalStrategy(levels=3)) != params_hash(FractalStrategy())


def test_retained_cases_are_indexed_incrementally_with_identical_scores(tmp_path):
    from cbr.datasets.tabletop import generate_library

    lib = generate_library(tmp_path / "lib", participants=1, orientations=1,
                           skills=["box-closing", "pouring"], show_progress=False)
    extra = generate_library(tmp_path / "extra", seed=3, participants=1, orientations=1,
                             skills=["box-closing", "pouring"], show_progress=False)
    config = Config.from_dict({"strategies": {"fractal": {"levels": 3, "min_block": 20},
                                              "sift-matching": {}, "sift-transformation": {"blur_levels": 2}}})
    memory = CaseMemory.open(lib, config=config)
    target = Demonstration.from_paths(extra / "pouring/p1/a-1-initial.jpg", extra / "pouring/p1/a-1-final.jpg")
    memory.retrieve(target)                                   # builds the index over 6 cases
    base = memory.retriever.indexes["fractal"].segments[0]
    for case in load_library(extra)[1][:2]:
        memory.retain(Case(case.initial, case.final, id=f"new/{case.id}", label=case.label))
        got = memory.scores(target)
        fresh = CaseMemory.from_cases(memory.cases, config=config).scores(target)
        for name in got:
            np.testing.assert_allclose(got[name], fresh[name], rtol=1e-9)
    assert memory.retriever.indexes["fractal"].segments[0] is base and len(memory.retriever.indexes["fractal"].segments) == 2
    idf = CaseMemory.open(lib, config=Config.from_dict({"strategies": {"fractal": {"levels": 2, "min_block": 30,
                                                                                   "salience": "idf"}}}))
    idf.retrieve(target)
    idf.retain(Case(target.initial, target.final, id="t", label="pouring"))
    idf.retrieve(target)
    assert len(idf.retriever.indexes["fractal"].segments) == 1                 # idf weights need every case: rebuilt


def test_strategy_instances_built_in_python_are_used_as_they_are(tmp_path):
    from cbr.encoding import encode_missing

    mine = HistogramStrategy(bins=8)
    memory = CaseMemory.open(write_library(tmp_path / "lib"), config={"strategies": [mine]})
    assert memory.strategies["test-histogram"] is mine
    assert memory.retrieve(_target("dark"), k=1).best.case.label == "dark"
    assert memory.config.strategies == {"test-histogram": {"bins": 8}}      # described by its params
    with pytest.raises(ConfigError, match="the instance is named 'test-histogram'"):
        Config.from_dict({"strategies": {"other": mine}})
    with pytest.raises(ConfigError, match="parameter 'bins'"):
        Config.from_dict({"strategies": [HistogramStrategy(bins=1)]})   # checked as a YAML one is

    with pytest.raises(ConfigError, match="HistogramStrategy is a class; pass an instance"):
        Config.from_dict({"strategies": {"test-histogram": HistogramStrategy}})

    class Impostor(HistogramStrategy):        # a registered strategy's name: it would spoil its cache
        pass

    with pytest.raises(ConfigError, match="is not the strategy registered as 'test-histogram'"):
        Config.from_dict({"strategies": [Impostor()]})

    @dataclass
    class Unregistered(HistogramStrategy):
        name: ClassVar[str] = "mine"

    local = CaseMemory.open(tmp_path / "lib", config={"strategies": [Unregistered()]})
    with pytest.raises(ConfigError, match="a worker process cannot build it"):
        encode_missing(local, workers=2)
    assert encode_missing(local).summary()                           # in this process it encodes


def test_a_case_that_cannot_be_decoded_is_set_aside_not_a_wedge(tmp_path):
    lib = write_library(tmp_path / "lib")
    memory = CaseMemory.open(lib, config=TOY)
    bad = lib / "dark" / "001" / "final.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\n" + b"not an image" * 10)      # damaged after the open
    assert memory.retrieve(_target("dark"), k=1).best.case.label == "dark"
    assert list(memory.skipped) == ["dark/001"] and "dark/001" not in memory
    assert len(memory) == 5 and memory.retrieve(_target("bright")).best.case.label == "bright"
    reopened = CaseMemory.open(lib, config=TOY)                        # and at open
    assert list(reopened.skipped) == ["dark/001"] and len(reopened) == 5
    assert reopened.retrieve(_target("dark")).best.case.label == "dark"
    cv2.imwrite(str(bad), scene(7, 60))                                # mended: it comes back
    memory.retain(Case(scene(1, 90), scene(2, 90), id="new/1", label="dark"))  # when the manifest
    assert reopened.retrieve(_target("dark")).best.case.label == "dark"       # is read again
    assert reopened.skipped == {} and len(reopened) == 7 and "dark/001" in reopened


def test_a_cache_or_index_folder_symlinked_out_of_the_library_is_refused(tmp_path):
    lib = write_library(tmp_path / "lib")
    CaseMemory.open(lib, config=TOY).prepare_all()
    (lib / ".vcbr-index").rename(tmp_path / "index-outside")
    (lib / ".vcbr-index").symlink_to(tmp_path / "index-outside")
    with pytest.raises(StoreError, match="symlink leading out of the library"):
        CaseMemory.open(lib, config=TOY)
