"""Camera-robust preprocessing (cbr/strategies/photometric.py), the strategies' parameters that use
it, and the selector's camera signals (cbr/meta/signals.py)."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from cbr.case import Demonstration
from cbr.errors import ConfigError
from cbr.evaluation.camera import Camera, defocus, exposure
from cbr.meta.selectors import LearnedSelector
from cbr.meta.signals import SIGNALS, SignalExtractor
from cbr.strategies.fractal import FractalStrategy
from cbr.strategies.photometric import normalise, prefilter
from cbr.strategies.sift_matching import SiftMatchingStrategy
from tests.imaging import block_scene, laplacian_variance


def test_meanstd_undoes_gain_and_offset():
    ramp = np.add.outer(np.linspace(40, 160, 120), np.linspace(0, 60, 200))
    grey = np.clip(ramp + np.random.default_rng(0).normal(0, 8, ramp.shape), 0, 255).astype(np.uint8)
    darker = np.clip(grey.astype(np.float32) * 0.75 + 10, 0, 255).astype(np.uint8)
    a, b = normalise(grey, "meanstd"), normalise(darker, "meanstd")
    assert abs(float(a.mean()) - 128) < 1 and abs(float(a.std()) - 48) < 1
    assert np.abs(a.astype(int) - b).mean() < 1.5
    assert np.abs(grey.astype(int) - darker).mean() > 10
    for mode in ("equalise", "clahe"):
        assert normalise(grey, mode).dtype == np.uint8
    assert normalise(grey, "none") is grey


def test_prefilter_blurs_and_zero_is_identity():
    img = block_scene(3)
    assert prefilter(img, 0.0) is img
    assert laplacian_variance(prefilter(img, 1.0)) < 0.5 * laplacian_variance(img)


def test_sift_prefilter_and_normalise_are_parameters_that_change_the_features():
    img = block_scene(4)
    plain, filt = SiftMatchingStrategy(), SiftMatchingStrategy(prefilter=1.0, normalise="meanstd")
    assert plain.get_params()["prefilter"] == 0.0
    a, b = plain.features(img), filt.features(img)
    assert len(a) and len(b) and not (len(a) == len(b) and np.array_equal(a.points, b.points))
    with pytest.raises(ConfigError, match=r"^SiftMatchingStrategy: parameter 'prefilter' = -1\.0 is outside "
                                          r"the allowed range \[0\.0, 8\.0\]$"):
        SiftMatchingStrategy(prefilter=-1.0)
    with pytest.raises(ConfigError, match=r"parameter 'normalise' must be one of .*meanstd.*, not 'l2'"):
        SiftMatchingStrategy(normalise="l2")


def test_fractal_normalise_makes_codes_exposure_invariant():
    a, b = block_scene(5), np.roll(block_scene(5), 20, axis=1)
    f = FractalStrategy(levels=2, min_block=30, normalise="meanstd")
    dark = [a, exposure(b, 0.7, np.ones(3), 5.0)]   # the two states exposed differently
    r1, r2 = f.encode_images(a, b), f.encode_images(*dark)
    same = np.intersect1d(r1["L1/hash"], r2["L1/hash"]).size / r1["L1/hash"].size
    plain = FractalStrategy(levels=2, min_block=30)
    p1, p2 = plain.encode_images(a, b), plain.encode_images(*dark)
    base = np.intersect1d(p1["L1/hash"], p2["L1/hash"]).size / p1["L1/hash"].size
    assert same > base and same > 0.8


def test_camera_signals_detect_blur_and_exposure():
    img = block_scene(6)
    ex = SignalExtractor()
    clean = ex.camera_signals(Demonstration(img, img), (200, 120))
    blurred = ex.camera_signals(Demonstration(defocus(img, 1.3), defocus(img, 1.3)), (200, 120))
    bright = exposure(img, 1.6, np.ones(3), 40.0)
    lit = ex.camera_signals(Demonstration(bright, bright), (200, 120))
    assert blurred["sharpness"] < clean["sharpness"] - 0.5
    assert lit["brightness"] > clean["brightness"] + 0.1 and lit["clipping"] > clean["clipping"]
    assert {"sharpness", "brightness", "clipping"} <= set(SIGNALS)
    through = Camera(seed=1).demonstration(Demonstration(img, img), "k")
    assert ex.camera_signals(through, (200, 120))["sharpness"] < clean["sharpness"]


def test_change_signals_see_a_bump_and_an_exposure_change_between_the_states():
    """pose_change and exposure_change compare S_i with S_f: the same image twice is 0 for both,
    a camera turned 3 degrees for S_f or S_f exposed 1.4 times brighter raises only its own."""
    img = block_scene(6)
    h, w = img.shape[:2]
    turned = cv2.warpAffine(img, cv2.getRotationMatrix2D((w / 2, h / 2), 3.0, 1.0), (w, h),
                            borderMode=cv2.BORDER_REFLECT)
    bright = exposure(img, 1.4, np.ones(3), 0.0)
    ex = SignalExtractor()
    same = ex.camera_signals(Demonstration(img, img), (200, 120))
    bump = ex.camera_signals(Demonstration(img, turned), (200, 120))
    lit = ex.camera_signals(Demonstration(img, bright), (200, 120))
    assert same["pose_change"] < 0.5 and same["exposure_change"] < 0.01
    assert 2.0 < bump["pose_change"] < 4.5 and bump["exposure_change"] < 0.05
    assert lit["exposure_change"] > 0.2 and lit["pose_change"] < 0.5
    assert {"pose_change", "exposure_change"} <= set(SIGNALS)


def test_a_model_fitted_before_the_camera_signals_loads_with_zero_weight_on_them(tmp_path):
    from importlib.resources import files

    path = files("cbr.configs") / "models" / "tabletop-selector.json"
    doc = json.loads(path.read_text())
    assert "sharpness" not in doc["payload"]["features"]   # the shipped model predates them
    model = LearnedSelector.load(path)
    j = model.features.index("sharpness")
    assert np.all(model.coef[:, j] == 0) and model.scale[j] == 1
    signals = {f: 0.5 for f in model.features}
    w1 = model.weights_from_signals(signals)
    signals["sharpness"] = 9.0
    assert model.weights_from_signals(signals) == w1
