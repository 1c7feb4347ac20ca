"""What a demonstration's two pictures show, as masks: pure numpy / OpenCV functions.

- ``occupied``: the pixels unlike the table (its colour: the median of S_i), in either state.
- ``kinds``: inside the change, *departure* (a thing left: occupied before, table after),
  *arrival* (table before, occupied after) and *recolour* (occupied in both, changed).
- ``unseen_share``: how much of a region's colours the other state has nowhere (an inside
  revealed; a thing hidden), in CIELAB with lightness down-weighted (shading is not colour).
- ``rotation_gain``: how much better a rotation of S_i about a point of a thing explains S_f
  there than the best small shift (or no motion) does (a knob, a handle, a valve turned; not
  a drawer slid).

>>> import numpy as np
>>> na = np.zeros((4, 4), bool); nb = na.copy(); na[0] = True; nb[1] = True
>>> [int(m.sum()) for m in kinds(na | nb, na, nb)]
[4, 4, 0]
"""

from __future__ import annotations

import cv2
import numpy as np

from cbr.case import to_grey as _luminance
from cbr.strategies.change import far_from


def to_grey(img: np.ndarray) -> np.ndarray:
    """A float BGR state's luminance as float32 (cbr.case.to_grey of it clipped to bytes)."""
    return _luminance(img.clip(0, 255).astype(np.uint8)).astype(np.float32)


def occupied(img: np.ndarray, table: np.ndarray, threshold: float) -> np.ndarray:
    """Pixels whose blurred colour is more than ``threshold`` from the table's in some channel."""
    return np.abs(cv2.GaussianBlur(img, (5, 5), 0) - table).max(axis=2) > threshold


def unseen_share(lab: np.ndarray, mask: np.ndarray, colours: np.ndarray, delta: float) -> float:
    """The share of ``mask``'s pixels whose colour is more than ``delta`` from every colour of
    ``colours`` (the other state's palette)."""
    px = lab[mask]
    if len(px) == 0:
        return 0.0
    if len(px) > 4000:
        px = px[np.linspace(0, len(px) - 1, 4000).astype(int)]
    return float(far_from(px, colours, delta).mean())


def kinds(changed: np.ndarray, na: np.ndarray, nb: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(departure, arrival, recolour) masks inside ``changed``."""
    return changed & na & ~nb, changed & ~na & nb, changed & na & nb


def rotation_gain(ga: np.ndarray, gb: np.ndarray, thing: np.ndarray, changed: np.ndarray,
                  valid: np.ndarray, step: int = 20, pad: int = 4) -> float:
    """(error of the best shift of S_i up to half the thing's size, or of no motion - error of
    the best rotation about one of 9 points of ``thing``, by multiples of ``step`` degrees) /
    error of no motion, over the thing and its changed pixels; 0 when no rotation does better."""
    ys, xs = np.nonzero(thing | changed)
    if len(xs) < 10:
        return 0.0
    x0, x1 = max(xs.min() - pad, 0), min(xs.max() + pad + 1, ga.shape[1])
    y0, y1 = max(ys.min() - pad, 0), min(ys.max() + pad + 1, ga.shape[0])
    pa, pb = ga[y0:y1, x0:x1], gb[y0:y1, x0:x1]
    region = ((thing | changed) & valid)[y0:y1, x0:x1]
    if region.sum() < 10:
        return 0.0
    base = float(np.abs(pa - pb)[region].mean()) + 1e-6
    oy, ox = np.nonzero(thing[y0:y1, x0:x1])
    if len(ox) == 0:
        return 0.0
    ry, rx = np.nonzero(region)
    after = pb[ry, rx]

    def errors(moved: np.ndarray) -> np.ndarray:
        """Mean absolute error over ``region`` of each of K moved patches (K x n values)."""
        return np.abs(moved - after).mean(axis=1)

    # an integer shift with a replicated border is a window of the edge-padded patch (what
    # cv2.warpAffine gives for it, exactly); dx outer, dy inner, as the search always ran
    reach = max(3, int(0.5 * np.sqrt(len(ox))))          # shifts up to half the thing's size
    steps = np.arange(-reach, reach + 1, 3)
    dx, dy = np.repeat(steps, len(steps)), np.tile(steps, len(steps))
    padded = np.pad(pa, reach, mode="edge").ravel()
    at = ry * (pa.shape[1] + 2 * reach) + rx                       # region pixels, flat, unshifted
    offsets = (reach - dy) * (pa.shape[1] + 2 * reach) + (reach - dx)
    shifted = min(float(errors(padded[offsets[k:k + 16, None] + at]).min())
                  for k in range(0, len(offsets), 16))           # 16 shifts at a time: in cache
    qs = (0.2, 0.5, 0.8)
    pivots = {(float(np.quantile(ox, qx)), float(np.quantile(oy, qy))) for qx in qs for qy in qs}
    size = (pa.shape[1], pa.shape[0])
    turned = float(errors(np.stack([
        cv2.warpAffine(pa, cv2.getRotationMatrix2D(centre, angle, 1.0), size,
                       borderMode=cv2.BORDER_REPLICATE)[ry, rx]
        for centre in sorted(pivots) for angle in range(-180 + step, 180, step) if angle != 0])).min())
    return max(0.0, (min(base, shifted) - turned) / base)
