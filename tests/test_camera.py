"""The camera model (cbr/evaluation/camera.py) and the camera protocol: deterministic per seed,
each kind changes what it says and only that, targets perturbed while the library stays clean,
the target's own original never a candidate."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from cbr import CaseMemory, Config
from cbr.case import Case
from cbr.errors import ConfigError
from cbr.evaluation import Protocol, evaluate, evaluate_memory, score_matrices
from cbr.evaluation.camera import DEFAULT_KINDS, KINDS, SUFFIX, Camera, jpeg
from cbr.evaluation.runner import CameraView
from tests.conftest import TOY_CONFIG
from tests.imaging import block_scene as scene
from tests.imaging import laplacian_variance


def test_deterministic_per_seed_and_different_across_seeds_keys_and_states():
    img = scene()
    a = Camera(seed=5).apply(img, "case/1", 0)
    assert np.array_equal(a, Camera(seed=5).apply(img, "case/1", 0))
    assert not np.array_equal(a, Camera(seed=6).apply(img, "case/1", 0))
    assert not np.array_equal(a, Camera(seed=5).apply(img, "case/2", 0))
    assert not np.array_equal(a, Camera(seed=5).apply(img, "case/1", 1))
    assert a.shape == img.shape and a.dtype == np.uint8
    assert np.array_equal(img, scene())          # the input is not modified


def test_strength_zero_is_the_identity_but_for_jpeg_rounding():
    img = scene()
    cam = Camera(kinds=tuple(k for k in KINDS if k != "jpeg"), strength=0.0)
    assert np.array_equal(cam.apply(img, "k"), img)


def test_each_kind_changes_what_it_says():
    img = scene(1)
    grey = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY).astype(float)

    def one(kind, seed=3):
        return Camera(kinds=(kind,), seed=seed).apply(img, "k")

    # exposure: a per-pixel affine change of intensity, no geometry (order of grey levels kept)
    e = cv2.cvtColor(one("exposure"), cv2.COLOR_BGR2GRAY).astype(float)
    assert abs(e.mean() - grey.mean()) > 1 or abs(e.std() - grey.std()) > 1
    assert np.corrcoef(e.ravel(), grey.ravel())[0, 1] > 0.98
    # defocus: sharpness falls, mean brightness kept
    d = one("defocus")
    assert laplacian_variance(d) < 0.8 * laplacian_variance(img)
    assert abs(d.mean() - img.mean()) < 1
    # pose: the draw is a similarity; undoing it restores the image in the interior
    p = Camera(kinds=("pose",), seed=3).draw("k", 0)["pose"]
    m = cv2.getRotationMatrix2D((100, 60), p["angle"], p["scale"])
    m[:, 2] += p["shift"]
    back = cv2.warpAffine(one("pose"), cv2.invertAffineTransform(m), (200, 120))
    assert np.abs(back[20:-20, 20:-20].astype(int) - img[20:-20, 20:-20]).mean() < 6
    assert np.abs(one("pose").astype(int) - img).mean() > 3
    # perspective: geometry moves, histogram nearly kept
    q = one("perspective")
    assert np.abs(q.astype(int) - img).mean() > 1 and abs(q.mean() - img.mean()) < 3
    # noise: zero-mean, sigma 3 at strength 1
    n = one("noise").astype(float) - img
    assert abs(n.mean()) < 0.3 and 2.5 < n.std() < 3.5
    # jpeg: the quality-60 round trip
    assert np.array_equal(one("jpeg"), jpeg(img, 60))


def test_switching_a_kind_off_leaves_the_others_draws_alone():
    all_kinds = Camera(seed=9).draw("k", 1)
    fewer = Camera(kinds=("pose", "noise"), seed=9).draw("k", 1)
    assert set(fewer) == {"pose", "noise"}
    for key in ("angle", "scale"):
        assert fewer["pose"][key] == all_kinds["pose"][key]
    assert np.array_equal(fewer["pose"]["shift"], all_kinds["pose"]["shift"])


def test_shared_states_use_one_camera_for_both_states():
    cam = Camera(seed=1, states="shared")
    assert cam.draw("k", 0)["pose"]["angle"] == cam.draw("k", 1)["pose"]["angle"]
    assert Camera(seed=1).draw("k", 0)["pose"]["angle"] != Camera(seed=1).draw("k", 1)["pose"]["angle"]


def test_strength_scales_the_deviation():
    weak, strong = Camera(strength=0.5, seed=2).draw("k", 0), Camera(strength=1.0, seed=2).draw("k", 0)
    assert np.isclose(strong["pose"]["angle"], 2 * weak["pose"]["angle"])
    assert np.isclose(strong["exposure"]["gain"] - 1, 2 * (weak["exposure"]["gain"] - 1))
    assert weak["jpeg"]["quality"] == 80 and strong["jpeg"]["quality"] == 60


def test_camera_and_protocol_errors():
    with pytest.raises(ConfigError, match="unknown kind"):
        Camera(kinds=("fog",))
    with pytest.raises(ConfigError, match="strength"):
        Camera(strength=-1)
    with pytest.raises(ConfigError, match="unknown key"):
        Protocol.from_dict({"name": "x", "camera": {"kind": ["pose"]}})
    p = Protocol.from_dict({"name": "x", "camera": {"kinds": ["pose"], "seed": 4}})
    assert p.camera == Camera(("pose",), 1.0, 4)
    assert Protocol.from_dict(p.to_dict()).camera == p.camera
    assert Protocol.load("camera").camera == Camera(DEFAULT_KINDS, 1.0, 2026)


@pytest.fixture(scope="module")
def toy_memory(tmp_path_factory):
    from cbr.datasets.tabletop import generate_library

    root = tmp_path_factory.mktemp("camera") / "lib"
    generate_library(root, participants=1, orientations=2, skills=["box-closing", "pouring"],
                     show_progress=False)
    return CaseMemory.open(root, config=Config.from_dict(TOY_CONFIG), show_progress=False)


def test_camera_protocol_perturbs_targets_only_and_excludes_their_originals(toy_memory):
    memory = toy_memory
    name = "test-histogram"
    clean = score_matrices(memory, [name])
    before = [c.initial.digest() for c in memory.cases]
    protocol = Protocol.load("loo").through(Camera(seed=11))
    targets = protocol.target_indices(memory.cases)
    view = CameraView(memory, protocol.camera, targets)
    mats = view.matrices([name], clean)
    # the library is untouched: the memory's cases and the columns are the clean ones
    assert [c.initial.digest() for c in memory.cases] == before
    assert all(c.id.endswith(SUFFIX) for c in view.cases)
    assert not any(c.id.endswith(SUFFIX) for c in memory.cases)
    # each target's row is its perturbed copy's scores against the clean cases
    copy = view.cases[0]
    assert isinstance(copy, Case) and copy.label == memory.cases[0].label
    assert not np.array_equal(copy.initial.image, memory.cases[0].initial.image)
    assert np.allclose(mats[name][0], memory.similarity(name, memory.encode(copy, name)))
    assert not np.allclose(mats[name][0], clean[name][0])
    # the target's original is never a candidate
    mask = protocol.candidate_mask(view.cases, targets)
    assert not mask[np.arange(len(targets)), targets].any() and mask.sum() == len(targets) * (len(targets) - 1)
    result = evaluate(memory, [protocol], [name], matrices=clean)[0]
    outcomes = result.results[0].outcomes
    assert len(outcomes) == len(targets)
    for outcome in outcomes:
        assert outcome.target.endswith(SUFFIX)
        assert outcome.retrieved != outcome.target.removesuffix(SUFFIX)
    assert result.protocol.name == "loo+camera:all"


def test_camera_evaluation_is_reproducible_and_clean_alongside(toy_memory):
    protocols = [Protocol.load("loo"), Protocol.load("loo").through(Camera(("defocus",), seed=3))]
    a = evaluate_memory(toy_memory, protocols)
    b = evaluate_memory(toy_memory, protocols)

    def outcomes(results):   # everything but the measured cost (wall time differs run to run)
        out = [r.to_dict() for r in results]
        for d in out:
            for s in d["results"]:
                s.pop("cost", None)
        return out
    assert outcomes(a) == outcomes(b)
    assert a[0].protocol.camera is None and a[1].protocol.camera.kinds == ("defocus",)
