"""The reuse step: a retrieved case's action model brought into the target's frame.

``sift-similarity`` estimates the 2-D similarity transform (rotation, uniform scale, translation)
from the case's initial image to the target's with the shared SIFT layer (strategies/sift.py:
the same extraction and Lowe ratio test as the strategies, at the images' own resolution, since
trajectories are in their pixel frame) and RANSAC (``cv2.estimateAffinePartial2D``), and applies
it to the trajectory's x, y columns (the first two); other columns (height, gripper, ...) are
kept. A transform it cannot trust (too few inliers, a scale outside ``scale_range``) is not used:
the identity is, and ``Reuse.reason`` says why.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np

from cbr.case import Case, Demonstration
from cbr.protocols import Reuse
from strategies.sift import extract, make_sift, match_pair

IDENTITY = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


@dataclass
class SiftSimilarityReuse:
    """Similarity transform of the initial states by SIFT + RANSAC; every field a parameter."""

    nfeatures: int = 0               # 0: every SIFT feature
    ratio: float = 0.75              # Lowe's ratio test
    ransac_threshold: float = 5.0    # px
    min_inliers: int = 8
    scale_range: list = field(default_factory=lambda: [0.5, 2.0])

    def __post_init__(self) -> None:
        if not 0 < self.ratio <= 1:
            raise ValueError("parameter 'ratio' must be in (0, 1]")
        if self.min_inliers < 3:
            raise ValueError("parameter 'min_inliers' must be >= 3")
        if len(self.scale_range) != 2 or not 0 < self.scale_range[0] <= 1 <= self.scale_range[1]:
            raise ValueError("parameter 'scale_range' must be [low, high] with 0 < low <= 1 <= high")

    def get_params(self) -> dict[str, Any]:
        return {"nfeatures": self.nfeatures, "ratio": self.ratio,
                "ransac_threshold": self.ransac_threshold, "min_inliers": self.min_inliers,
                "scale_range": list(self.scale_range)}

    def transform(self, src: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray | None, int, str]:
        """(2 x 3 matrix mapping ``src`` pixels to ``dst`` pixels or None, inliers, reason)."""
        sift = make_sift(self.nfeatures, 3, 0.04, 10.0, 1.6)
        fa, fb = extract(sift, src, None), extract(sift, dst, None)
        qi, bj = match_pair(fa, fb, "ratio", self.ratio, self.ransac_threshold, self.min_inliers)
        if len(qi) < self.min_inliers:
            return None, 0, f"{len(qi)} SIFT correspondences, {self.min_inliers} needed"
        matrix, mask = cv2.estimateAffinePartial2D(fa.points[qi], fb.points[bj], method=cv2.RANSAC,
                                                   ransacReprojThreshold=self.ransac_threshold)
        inliers = int(mask.sum()) if mask is not None else 0
        if matrix is None or inliers < self.min_inliers:
            return None, inliers, f"{inliers} RANSAC inliers, {self.min_inliers} needed"
        scale = math.hypot(matrix[0, 0], matrix[1, 0])
        lo, hi = self.scale_range
        if not lo <= scale <= hi:
            return None, inliers, f"scale {scale:.2f} is outside [{lo}, {hi}]"
        return matrix.astype(np.float64), inliers, ""

    def reuse(self, case: Case, target: Demonstration) -> Reuse:
        assert case.trajectory is not None
        matrix, inliers, reason = self.transform(case.initial.image, target.initial.image)
        estimated = matrix is not None
        m = matrix if matrix is not None else IDENTITY
        traj = case.trajectory.copy()
        traj[:, :2] = traj[:, :2] @ m[:, :2].T + m[:, 2]
        return Reuse(traj, m, inliers, estimated, reason)
