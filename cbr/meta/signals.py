"""Per-demonstration signals for the meta-selector, each with what it is meant to detect.

| signal | what it measures | meant to detect |
|---|---|---|
| `features_initial`, `features_final` | log(1 + SIFT keypoints) in S_i, S_f | too few features for SIFT (paper: feature transformation fails) |
| `ratio_share` | share of S_i features whose S_i -> S_f match passes Lowe's ratio test and the cross-check | poor correspondence between the states |
| `collapse` | 1 - (distinct S_f features hit) / (S_i features), plain nearest neighbours | the paper's failure: every initial feature maps onto one final feature |
| `inlier_share` | RANSAC similarity-transform inliers among the ratio matches | how much of the scene is static and well matched |
| `change_area` | share of pixels that changed between the registered states | magnitude of visual change |
| `change_blobs` | log(1 + connected changed regions) | fragmented change: clutter |
| `border_change` | share of changed pixels in regions touching the image border | a hand or arm left in view (it enters from an edge) |
| `outside_change` | share of changed pixels outside the two largest regions | foreground blobs besides the main change |
| `sharpness` | log(1 + variance of the Laplacian), mean of S_i and S_f | defocus, blur (docs/camera.md) |
| `brightness` | mean grey level / 255, mean of S_i and S_f | under- or over-exposure |
| `clipping` | share of pixels at 0-2 or 253-255 grey levels, mean of S_i and S_f | clipped exposure |
| `pose_change` | the camera's rotation (degrees) plus 100 x abs(log scale) between S_i and S_f (cbr/strategies/registration.py; 0 without a reliable fit) | the camera bumped between the states |
| `exposure_change` | abs(log ratio) of the two states' mean grey levels plus that of their standard deviations | the exposure changed between the states |
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

import cv2
import numpy as np

from cbr.case import Demonstration, to_grey, to_working_size
from cbr.protocols import Field, Layout, Representation, SignalSource
from cbr.strategies.registration import camera_motion, flow_similarity, register_translation
from cbr.strategies.sift import (SiftSettings, extract, match_pair, nearest_collapse, state_features,
                             stored_state_settings, verify)

SIGNALS = ("features_initial", "features_final", "ratio_share", "collapse", "inlier_share",
           "change_area", "change_blobs", "border_change", "outside_change",
           "sharpness", "brightness", "clipping", "pose_change", "exposure_change")


@dataclass
class SignalExtractor:
    """Computes the signals of one demonstration: an ``Encoder`` (cbr/protocols.py), so the
    memory caches them by image content like a strategy's representation."""

    name: ClassVar[str] = "meta-signals"
    version: ClassVar[str] = "4"   # 2: change after camera-shake registration only; 3: camera signals; 4: pose and exposure change
    score_params: ClassVar[tuple[str, ...]] = ()
    working_size: list = field(default_factory=lambda: [300, 180])
    nfeatures: int = 400
    ratio: float = 0.8
    diff_threshold: int = 20
    min_region: int = 20
    #: optional (demonstration -> (S_i features, S_f features)) to reuse features extracted
    #: elsewhere with the same settings; not a parameter (it cannot change the result)
    feature_source: Any = field(default=None, repr=False, compare=False)

    def get_params(self) -> dict[str, Any]:
        return {"working_size": list(self.working_size), "nfeatures": self.nfeatures,
                "ratio": self.ratio, "diff_threshold": self.diff_threshold,
                "min_region": self.min_region}

    def sift_settings(self) -> SiftSettings:
        """The settings of the SIFT features the signals are computed from."""
        return SiftSettings((int(self.working_size[0]), int(self.working_size[1])), self.nfeatures)

    def layout(self) -> Layout:
        return {"values": Field("float64", (len(SIGNALS),))}

    def encode(self, demonstration: Demonstration) -> Representation:
        signals = self.compute(demonstration)          # once: not once per signal
        return {"values": np.array([signals[s] for s in SIGNALS], dtype=np.float64)}

    def compute(self, demonstration: Demonstration) -> dict[str, float]:
        size = (int(self.working_size[0]), int(self.working_size[1]))
        if self.feature_source is not None:
            fi, ff = self.feature_source(demonstration)
        else:
            sift = self.sift_settings().sift()         # OpenCV's defaults (cbr/strategies/sift.py)
            fi = extract(sift, demonstration.initial.image, size)
            ff = extract(sift, demonstration.final.image, size)
        qi, bj = match_pair(fi, ff, "ratio", self.ratio, 8.0, 4)
        queries, hit = nearest_collapse(fi, ff)
        inliers = verify(fi.points[qi], ff.points[bj], 3.0, 4).sum() if len(qi) else 0
        out = {"features_initial": float(np.log1p(len(fi))), "features_final": float(np.log1p(len(ff))),
               "ratio_share": len(qi) / len(fi) if len(fi) else 0.0,
               "collapse": 1.0 - hit / queries if queries else 1.0,
               "inlier_share": float(inliers) / len(qi) if len(qi) else 0.0}
        out.update(self.change_signals(demonstration, size))
        out.update(self.camera_signals(demonstration, size))
        return out

    @staticmethod
    def camera_signals(demonstration: Demonstration, size: tuple[int, int]) -> dict[str, float]:
        """Sharpness, brightness and clipping of the two states at the working size, and how much
        the camera's pose and exposure changed between them."""
        sharp, bright, clip, grey = [], [], [], []
        for src in (demonstration.initial, demonstration.final):
            g = to_grey(to_working_size(src.image, size))
            sharp.append(float(np.log1p(cv2.Laplacian(g, cv2.CV_32F).var())))
            bright.append(float(g.mean()) / 255.0)
            clip.append(float(((g <= 2) | (g >= 253)).mean()))
            grey.append(g)
        h, w = demonstration.initial.image.shape[:2]
        pixel = (w / size[0], h / size[1])
        model = flow_similarity(grey[0], grey[1], pixel)
        pose = 0.0 if model is None else camera_motion(model, pixel)
        mean = [float(g.mean()) + 1.0 for g in grey]
        std = [float(g.std()) + 1.0 for g in grey]
        return {"sharpness": float(np.mean(sharp)), "brightness": float(np.mean(bright)),
                "clipping": float(np.mean(clip)), "pose_change": float(pose),
                "exposure_change": abs(float(np.log(mean[1] / mean[0]))) + abs(float(np.log(std[1] / std[0])))}

    def change_signals(self, demonstration: Demonstration, size: tuple[int, int]) -> dict[str, float]:
        a = to_grey(to_working_size(demonstration.initial.image, size)).astype(np.float32)
        b = to_grey(to_working_size(demonstration.final.image, size)).astype(np.float32)
        b = register_translation(a[None], b[None], "shake")[0]
        diff = cv2.absdiff(cv2.GaussianBlur(a, (5, 5), 0), cv2.GaussianBlur(b, (5, 5), 0))
        mask = (diff > self.diff_threshold).astype(np.uint8)
        mask[:3], mask[-3:], mask[:, :3], mask[:, -3:] = 0, 0, 0, 0  # registration border
        mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
        n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
        areas = stats[1:, cv2.CC_STAT_AREA]
        keep = np.nonzero(areas >= self.min_region)[0]
        total = float(areas[keep].sum())
        if total == 0:
            return {"change_area": 0.0, "change_blobs": 0.0, "border_change": 0.0, "outside_change": 0.0}
        x, y = stats[1:, cv2.CC_STAT_LEFT][keep], stats[1:, cv2.CC_STAT_TOP][keep]
        w, h = stats[1:, cv2.CC_STAT_WIDTH][keep], stats[1:, cv2.CC_STAT_HEIGHT][keep]
        edge = (x <= 4) | (y <= 4) | (x + w >= size[0] - 4) | (y + h >= size[1] - 4)
        kept = areas[keep]
        top2 = np.sort(kept)[::-1][:2].sum()
        return {"change_area": total / (size[0] * size[1]), "change_blobs": float(np.log1p(len(keep))),
                "border_change": float(kept[edge].sum()) / total, "outside_change": float(total - top2) / total}


def _extractor_for(source: SignalSource, extractor: SignalExtractor | None) -> SignalExtractor:
    """The signal extractor, fed the SIFT features a configured strategy already cached when it
    stores them with the extractor's settings (cbr/strategies/sift.py: same features, extracted
    once)."""
    extractor = extractor or SignalExtractor()
    wanted = extractor.sift_settings()
    for name, strategy in source.strategies.items():
        if stored_state_settings(strategy) == wanted:
            def features(demonstration: Demonstration, name: str = name):
                rep = source.encode(demonstration, name)
                return state_features(rep, "initial"), state_features(rep, "final")

            extractor.feature_source = features
            break
    return extractor


def signals_of(source: SignalSource, demonstration: Demonstration,
               extractor: SignalExtractor | None = None) -> dict[str, float]:
    """A demonstration's signals through a ``SignalSource`` (cached by image content)."""
    rep = source.cached_encode(_extractor_for(source, extractor), [demonstration])[0]
    return dict(zip(SIGNALS, rep["values"].tolist()))


def signal_matrix(memory, extractor: SignalExtractor | None = None) -> np.ndarray:
    """(cases, signals) for every case of a memory, computed once and cached."""
    reps = memory.cached_encode(_extractor_for(memory, extractor), memory.cases)
    return np.array([r["values"] for r in reps]).reshape(len(memory.cases), len(SIGNALS))
