"""Image helpers shared by test modules (a test module imports helpers from here, never from
another test module)."""

from __future__ import annotations

import cv2
import numpy as np


def block_scene(seed: int = 0) -> np.ndarray:
    """A grey 200 x 120 image with twelve coloured blocks placed by ``seed``: sharp edges and
    corners for SIFT, blur and exposure to act on."""
    rng = np.random.default_rng(seed)
    img = np.full((120, 200, 3), 120, np.uint8)
    for _ in range(12):
        x, y = rng.integers(10, 180), rng.integers(10, 100)
        cv2.rectangle(img, (int(x), int(y)), (int(x) + 15, int(y) + 12), rng.integers(0, 255, 3).tolist(), -1)
    return img


def laplacian_variance(img: np.ndarray) -> float:
    """Sharpness: the variance of the Laplacian of the grey image (lower is blurrier)."""
    return float(cv2.Laplacian(cv2.cvtColor(img, cv2.COLOR_BGR2GRAY), cv2.CV_64F).var())
