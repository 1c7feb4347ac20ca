"""The change between two states, shared by the strategies that describe a change rather than
objects (change-flow, change-graph, change-look): both states at a working size with S_f brought into
S_i's camera (``registered_states``), the mask of the pixels that changed (``changed_region``),
and the demonstrator's body in S_f (``body_mask``), clutter by construction: a changed region
that reaches in from the picture's border in S_f only (S_i shows the scene before anyone
acts). Its colours are sampled where it crosses the border, and it is grown from there through
the changed pixels of those colours and through the shadow it casts (darker, same chroma); it
is dilated a little, and is unknown rather than change. Pure functions of images; no strategy
is named here.
"""

from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np

from cbr.case import Demonstration, to_grey, to_working_size
from cbr.strategies.registration import (apply_lines, colour_lines, match_colour, register_direct,
                                     register_similarity, register_translation)


def tolerant_difference(a: np.ndarray, b: np.ndarray, tolerance: int) -> np.ndarray:
    """Per pixel, how far each image's colour lies outside the range of the other's within
    ``tolerance`` px (the smaller of the two ways, the largest over channels); 0 px is the plain
    absolute difference. A residual misregistration or a blur difference of up to ``tolerance``
    px moves an edge within the other image's neighbourhood range and is not a change."""
    if tolerance <= 0:
        return np.abs(a - b).max(axis=2)
    kernel = np.ones((2 * tolerance + 1, 2 * tolerance + 1), np.uint8)

    def outside(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        lo, hi = cv2.erode(y, kernel), cv2.dilate(y, kernel)
        return np.maximum(np.maximum(lo - x, x - hi), 0)

    return np.minimum(outside(a, b), outside(b, a)).max(axis=2)


def blurred_difference(a: np.ndarray, b: np.ndarray, tolerance: int = 0) -> np.ndarray:
    """``tolerant_difference`` of the two images after a 5 x 5 Gaussian blur."""
    return tolerant_difference(cv2.GaussianBlur(a, (5, 5), 0), cv2.GaussianBlur(b, (5, 5), 0), tolerance)


def changed_region(a: np.ndarray, b: np.ndarray, threshold: float, min_region: int,
                   drop_border: bool, tolerance: int = 0) -> np.ndarray:
    """Boolean mask of the changed pixels between two registered float BGR images."""
    diff = blurred_difference(a, b, tolerance)
    mask = (diff > threshold).astype(np.uint8)
    mask[:3], mask[-3:], mask[:, :3], mask[:, -3:] = 0, 0, 0, 0     # registration border
    mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    return regions(mask > 0, min_region, drop_border)


def regions(mask: np.ndarray, min_region: int, drop_border: bool) -> np.ndarray:
    """The connected parts of ``mask`` of at least ``min_region`` px, with ``drop_border`` only
    those that stay more than 4 px from the picture's border."""
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    h, w = mask.shape
    x, y = stats[:, cv2.CC_STAT_LEFT], stats[:, cv2.CC_STAT_TOP]
    cw, ch = stats[:, cv2.CC_STAT_WIDTH], stats[:, cv2.CC_STAT_HEIGHT]
    keep = stats[:, cv2.CC_STAT_AREA] >= min_region
    if drop_border:
        keep &= ~((x <= 4) | (y <= 4) | (x + cw >= w - 4) | (y + ch >= h - 4))
    keep[0] = False
    return keep[labels]


def changed_pixels(a: np.ndarray, b: np.ndarray, threshold: float, tolerance: int = 0) -> int:
    """How many pixels differ by more than ``threshold`` (``blurred_difference``)."""
    return int((blurred_difference(a, b, tolerance) > threshold).sum())


def registered_states(demonstration: Demonstration, size: Sequence[int], register: str = "shake",
                      colour: str = "none", threshold: float = 30.0,
                      tolerance: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """S_i and S_f as float32 BGR at ``size`` (w, h), S_f brought into S_i's camera: shifted back
    by the camera shake, or (``register``: similarity / direct) warped by a fitted similarity when
    that leaves fewer pixels changed; with ``colour: match`` S_f's colours fitted onto S_i's.
    docs/change-flow.md describes each step."""
    size = (int(size[0]), int(size[1]))

    def as_float(img: np.ndarray) -> np.ndarray:
        img = to_working_size(img, size)
        img = cv2.cvtColor(img, cv2.COLOR_GRAY2BGR) if img.ndim == 2 else img
        return img.astype(np.float32)

    a, b = as_float(demonstration.initial.image), as_float(demonstration.final.image)
    shaken = register_translation(a.transpose(2, 0, 1), b.transpose(2, 0, 1), "shake")
    shaken = np.ascontiguousarray(shaken.transpose(1, 2, 0))
    lines = colour_lines(shaken, a) if colour == "match" else None
    candidates = [apply_lines(shaken, lines)]
    if register != "shake":
        h, w = demonstration.initial.image.shape[:2]
        recoloured = apply_lines(b, lines)           # the flow needs one exposure

        def grey(img: np.ndarray) -> np.ndarray:
            return to_grey(img.clip(0, 255).astype(np.uint8))

        pixel = (w / size[0], h / size[1])
        if register == "similarity":
            warped = register_similarity(a, recoloured, grey(a), grey(recoloured), pixel)
        else:       # the direct fit has its own gain and offset; colour is matched after it
            warped = register_direct(a, b, grey(a), grey(recoloured), pixel)
        if warped is not None:
            warped = np.ascontiguousarray(warped)
            candidates.append(match_colour(warped, a) if colour == "match" else warped)
    # keep the registration that explains more of the scene as unchanged: a fit that
    # locked onto the moved object leaves the static scene misaligned
    if len(candidates) == 1:
        return a, candidates[0]
    return a, min(candidates, key=lambda c: changed_pixels(a, c, threshold, tolerance))


# -- the demonstrator's body ----------------------------------------------------------------
#: CIELAB weights of a colour distance: lightness counts little (a shadow or a shade is not a
#: new colour)
LAB_WEIGHTS = np.array([0.3, 1.0, 1.0], np.float32)
K3, K5 = np.ones((3, 3), np.uint8), np.ones((5, 5), np.uint8)


def to_lab(img: np.ndarray) -> np.ndarray:
    return cv2.cvtColor(img.clip(0, 255).astype(np.uint8), cv2.COLOR_BGR2LAB).astype(np.float32)


def _touching_border(mask: np.ndarray, margin: int = 3) -> np.ndarray:
    """The connected parts of ``mask`` that come within ``margin`` px of the picture's border."""
    h, w = mask.shape
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    x, y = stats[:, cv2.CC_STAT_LEFT], stats[:, cv2.CC_STAT_TOP]
    cw, ch = stats[:, cv2.CC_STAT_WIDTH], stats[:, cv2.CC_STAT_HEIGHT]
    touch = (x <= margin) | (y <= margin) | (x + cw >= w - margin) | (y + ch >= h - margin)
    touch[0] = False
    return touch[labels]


def palette(lab: np.ndarray, mask: np.ndarray, k: int = 8, sample: int = 2000) -> np.ndarray:
    """Up to ``k`` CIELAB colours summing up the pixels of ``mask`` (k-means, seeded)."""
    px = lab[mask]
    if len(px) <= k:
        return px.astype(np.float32)
    if len(px) > sample:
        px = px[np.linspace(0, len(px) - 1, sample).astype(int)]
    cv2.setRNGSeed(0)
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 20, 0.5)
    _, _, centres = cv2.kmeans(np.ascontiguousarray(px), k, None, criteria, 1, cv2.KMEANS_PP_CENTERS)
    return centres


def far_from(lab_px: np.ndarray, colours: np.ndarray, delta: float) -> np.ndarray:
    """Per pixel (CIELAB rows), whether it is more than ``delta`` from every colour given."""
    if len(colours) == 0:
        return np.ones(len(lab_px), bool)
    d = np.linalg.norm((lab_px[:, None, :] - colours[None]) * LAB_WEIGHTS, axis=2)
    return d.min(axis=1) > delta


def body_mask(a: np.ndarray, b: np.ndarray, changed: np.ndarray, margin: int = 8,
              delta: float = 18.0) -> np.ndarray:
    """The demonstrator's body in S_f (see the module docstring); all False when no changed
    region reaches the border."""
    entering = _touching_border(cv2.morphologyEx(changed.astype(np.uint8), cv2.MORPH_CLOSE, K5) > 0)
    h, w = changed.shape
    rim = np.zeros((h, w), bool)
    rim[:margin], rim[-margin:], rim[:, :margin], rim[:, -margin:] = True, True, True, True
    lb = to_lab(b)
    sample = entering & rim & changed
    if sample.sum() < 8:
        return np.zeros((h, w), bool)
    colours = palette(lb, sample, k=6, sample=300)
    like = changed.copy()
    like[changed] = ~far_from(lb[changed], colours, delta)
    la = to_lab(a)
    shadow = (lb[..., 0] < la[..., 0] - 8) & (np.abs(lb[..., 1:] - la[..., 1:]).max(axis=2) < 8)
    grown = cv2.morphologyEx(((like | shadow) & changed).astype(np.uint8), cv2.MORPH_CLOSE, K3)
    return cv2.dilate(_touching_border(grown > 0).astype(np.uint8), K5) > 0


# -- masks kept in a representation, for its explanation figures -------------------------------
#: masks kept for the explanation figures: at this fraction of the working size, bits packed
MASK_SCALE = 4


def pack_mask(mask: np.ndarray) -> np.ndarray:
    """``mask`` at 1 / MASK_SCALE of its size, as packed bits (what an explanation draws)."""
    h, w = mask.shape
    small = cv2.resize(mask.astype(np.uint8), (w // MASK_SCALE, h // MASK_SCALE),
                       interpolation=cv2.INTER_AREA) > 0
    return np.packbits(small.ravel())


def unpack_mask(bits: np.ndarray, size) -> np.ndarray:
    """The mask of ``pack_mask`` back at the working ``size`` (w, h)."""
    w, h = int(size[0]), int(size[1])
    small = np.unpackbits(bits)[: (w // MASK_SCALE) * (h // MASK_SCALE)].reshape(h // MASK_SCALE, w // MASK_SCALE)
    return cv2.resize(small, (w, h), interpolation=cv2.INTER_NEAREST) > 0
