"""The reuse step: a retrieved case's action model brought into the target's frame.

``sift-similarity`` estimates the 2-D similarity transform (rotation, uniform scale, translation)
from the case's initial image to the target's with the shared SIFT layer (cbr/strategies/sift.py:
the same extraction and Lowe ratio test as the strategies, at the images' own resolution up to
``max_side`` px, since trajectories are in their pixel frame) and RANSAC
(``cv2.estimateAffinePartial2D``), and applies it to the trajectory's x, y columns (the first
two); other columns (height, gripper, ...) are kept. A transform it cannot trust is not used:
too few correspondences or inliers, a scale outside ``scale_range``, a reflection, or one that
moves the part of the action model inside the case's image out of the target's image. Then
``Reuse.estimated`` is false and ``Reuse.reason`` says why; ``CaseMemory.reuse`` tries the next
candidate, and uses the identity when none can be trusted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np

from cbr.case import Case, Demonstration
from cbr.protocols import Reuse
from cbr.registry import check_params, ranged
from cbr.strategies.sift import (CONTRAST_THRESHOLD, EDGE_THRESHOLD, N_OCTAVE_LAYERS, SIGMA, extract,
                             make_sift, match_pair)

IDENTITY = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
TOLERANCE = 2.0   # px a mapped point may fall outside the target image


@dataclass
class SiftSimilarityReuse:
    """Similarity transform of the initial states by SIFT + RANSAC; every field a parameter."""

    nfeatures: int = ranged(0, 0, 100000)             # 0: every SIFT feature
    ratio: float = ranged(0.75, 0.01, 1.0)            # Lowe's ratio test
    ransac_threshold: float = ranged(5.0, 0.1, 1000.0)  # px
    min_inliers: int = ranged(8, 3, 10000)
    scale_range: list = ranged([0.5, 2.0], 0.01, 100.0, length=(2, 2))
    max_side: int = ranged(1024, 64, 4096)            # larger images are shrunk for SIFT

    def __post_init__(self) -> None:
        check_params(self)
        if not self.scale_range[0] <= 1 <= self.scale_range[1]:
            raise ValueError("parameter 'scale_range' must be [low, high] with low <= 1 <= high")

    def get_params(self) -> dict[str, Any]:
        return {"nfeatures": self.nfeatures, "ratio": self.ratio,
                "ransac_threshold": self.ransac_threshold, "min_inliers": self.min_inliers,
                "scale_range": list(self.scale_range), "max_side": self.max_side}

    def memory_estimate(self) -> int:
        """Bytes of OpenCV's SIFT scale space of a ``max_side`` square image (see sift-matching)."""
        return int(4 * (2 * self.max_side) ** 2 * 11 * 4 / 3)

    def _features(self, img: np.ndarray):
        """SIFT features in the image's own pixel frame, extracted at most ``max_side`` px wide."""
        shrink = min(1.0, self.max_side / max(img.shape[:2]))
        size = None if shrink == 1.0 else (max(1, round(img.shape[1] * shrink)),
                                           max(1, round(img.shape[0] * shrink)))
        sift = make_sift(self.nfeatures, N_OCTAVE_LAYERS, CONTRAST_THRESHOLD, EDGE_THRESHOLD, SIGMA)
        f = extract(sift, img, size)
        if shrink != 1.0:
            back = np.array([img.shape[1] / size[0], img.shape[0] / size[1]], np.float32)
            f = type(f)(f.points * back, f.descriptors)
        return f

    def transform(self, src: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray | None, int, str]:
        """(2 x 3 matrix mapping ``src`` pixels to ``dst`` pixels or None, inliers, reason)."""
        fa, fb = self._features(src), self._features(dst)
        qi, bj = match_pair(fa, fb, "ratio", self.ratio, self.ransac_threshold, self.min_inliers)
        if len(qi) < self.min_inliers:
            return None, 0, f"{len(qi)} SIFT correspondences, {self.min_inliers} needed"
        matrix, mask = cv2.estimateAffinePartial2D(fa.points[qi], fb.points[bj], method=cv2.RANSAC,
                                                   ransacReprojThreshold=self.ransac_threshold)
        inliers = int(mask.sum()) if mask is not None else 0
        if matrix is None or inliers < self.min_inliers:
            return None, inliers, f"{inliers} RANSAC inliers, {self.min_inliers} needed"
        if not np.isfinite(matrix).all():
            return None, inliers, "the transform is not finite"
        if np.linalg.det(matrix[:, :2]) <= 0:
            return None, inliers, "the transform is a reflection"
        scale = math.hypot(matrix[0, 0], matrix[1, 0])
        lo, hi = self.scale_range
        if not lo <= scale <= hi:
            return None, inliers, f"scale {scale:.2f} is outside [{lo}, {hi}]"
        return matrix.astype(np.float64), inliers, ""

    def reuse(self, case: Case, target: Demonstration) -> Reuse:
        assert case.trajectory is not None
        src, dst = case.initial.image, target.initial.image
        matrix, inliers, reason = self.transform(src, dst)
        traj = case.trajectory.copy()
        if matrix is not None:
            mapped = traj[:, :2] @ matrix[:, :2].T + matrix[:, 2]
            inside = within(traj[:, :2], src.shape, 0.0)
            if not within(mapped[inside], dst.shape, TOLERANCE).all():
                matrix, reason = None, "the transform moves the action model out of the target image"
        m = matrix if matrix is not None else IDENTITY
        traj[:, :2] = traj[:, :2] @ m[:, :2].T + m[:, 2]
        return Reuse(traj, m, inliers, matrix is not None, reason)


def within(points: np.ndarray, shape: tuple[int, ...], tolerance: float) -> np.ndarray:
    """Which (x, y) points lie in an image of ``shape`` (h, w, ...), ``tolerance`` px around it."""
    h, w = shape[:2]
    return ((points[:, 0] >= -tolerance) & (points[:, 0] <= w - 1 + tolerance) &
            (points[:, 1] >= -tolerance) & (points[:, 1] <= h - 1 + tolerance))
