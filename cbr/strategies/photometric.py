"""Image preprocessing that makes strategies hold through another camera (docs/camera.md):
photometric normalisation and a pre-filter against defocus, noise and compression. Pure
OpenCV / numpy functions of an image and parameters.

- ``normalise(grey, mode)``: ``none``; ``meanstd`` (mean 128, standard deviation 48: undoes a
  camera's gain and offset exactly, up to clipping); ``equalise`` (histogram equalisation);
  ``clahe`` (contrast-limited adaptive equalisation, 8 x 8 tiles, clip 2).
- ``prefilter(img, sigma)``: a Gaussian blur of ``sigma`` px applied to every image, library and
  target alike, so that a slightly defocused, noisy or JPEG-compressed target and a clean case
  are compared at the same, coarser scale.
"""

from __future__ import annotations

import cv2
import numpy as np

NORMALISE = ("none", "meanstd", "equalise", "clahe")
MEAN, STD = 128.0, 48.0


def normalise(grey: np.ndarray, mode: str) -> np.ndarray:
    """A uint8 (or float) grey image with its intensities normalised by ``mode``; same dtype."""
    if mode == "none":
        return grey
    if mode not in NORMALISE:
        raise ValueError(f"normalise must be one of {', '.join(NORMALISE)}, not {mode!r}")
    u8 = grey if grey.dtype == np.uint8 else np.clip(np.rint(grey), 0, 255).astype(np.uint8)
    if mode == "meanstd":
        x = grey.astype(np.float32)
        out = (x - x.mean()) * np.float32(STD / max(float(x.std()), 1e-3)) + np.float32(MEAN)
        out = np.clip(out, 0, 255)
        return np.rint(out).astype(np.uint8) if grey.dtype == np.uint8 else out.astype(grey.dtype)
    if mode == "equalise":
        out = cv2.equalizeHist(u8)
    else:
        out = cv2.createCLAHE(clipLimit=2.0, tileGridSize=(8, 8)).apply(u8)
    return out if grey.dtype == np.uint8 else out.astype(grey.dtype)


def prefilter(img: np.ndarray, sigma: float) -> np.ndarray:
    """Gaussian blur of ``sigma`` px (none at 0)."""
    if sigma <= 0:
        return img
    return cv2.GaussianBlur(img, (0, 0), float(sigma))
