"""Bringing S_f into S_i's camera: colour and geometry. Pure OpenCV / numpy functions of two
images (docs/camera.md, "Registration beyond translation").

- ``register_translation(a, b, mode, max_shift)``: ``b`` shifted back by the camera shake
  (``shake_shift``: the phase-correlation peak near zero, the static background's) or by the
  dominant displacement (``dominant_shift``: whole-image phase correlation), sub-pixel; the
  fractal and change-flow strategies and the meta-selector's change signals use it.
- ``colour_lines(b, a)`` / ``match_colour(b, a)``: ``b``'s colours (registered to ``a``)
  mapped, per channel, by the straight line that gives its pixels ``a``'s mean and spread, over the pixels that agree with
  it (iteratively trimmed): most of a scene does not change between S_i and S_f, so the fit is
  the static scene's, and a camera's gain, offset and white balance between the two states are
  undone (up to clipping). A line that moves no grey level by ``min_change`` is not applied.
- ``flow_similarity(ga, gb, pixel)``: the similarity transform (rotation, uniform scale, shift)
  of the *camera* between two grey images, fitted in the camera's own pixels (a strategy's
  working size may stretch them): DIS optical flow from ``ga`` to ``gb`` sampled on a grid
  where the image has texture, and a RANSAC fit (``cv2.estimateAffinePartial2D``) whose largest
  consensus is the static scene; the moved object and an arm that entered are outliers. ``None``
  when the fit is unsupported (too few inliers), confined to a part of the image (the inliers'
  convex hull under ``min_spread`` of it: that is an object's motion, not the camera's) or
  implausible for a camera bump.
- ``camera_motion(model)``: how far such a transform is from a pure shift (degrees + 100 x
  abs(log scale)); the meta-selector's ``pose_change`` signal.
- ``register_similarity(a, b, ga, gb, pixel)``: ``b`` warped into ``a``'s frame by that transform, when it is
  more than a shift.
- ``direct_similarity(ga, gb, pixel)``: the same camera similarity fitted to the pixels themselves
  rather than to optical flow: robust Gauss-Newton (Tukey weights, coarse to fine on a Gaussian
  pyramid) of ``ga(x) ~ alpha gb(T x) + beta``, the gain and offset fitted jointly with the
  geometry. It needs no texture to sample and no flow that holds across an exposure change, so
  it holds on plain scenes where the flow fit is refused; the moved object and an arm are the
  outliers the weights drop. ``register_direct`` warps ``b`` by it. The last few fits are
  kept by the content of their inputs (``FITS``): change-graph and change-look register a
  demonstration the same way, one after the other or side by side on threads, and the second
  gets the first's fit (the same matrix) instead of fitting it again.
"""

from __future__ import annotations

import hashlib
import math
import threading
from collections import OrderedDict
from concurrent.futures import Future
from typing import Callable

import cv2
import numpy as np

#: a camera bump: at most this rotation (radians) and this log-scale
MAX_ROTATION, MAX_LOG_SCALE = math.radians(10.0), math.log(1.15)


def shake_shift(ga: np.ndarray, gb: np.ndarray, max_shift: float = 4.0) -> tuple[float, float]:
    """The camera shake (dx, dy) that maps ``ga`` onto ``gb``: the phase-correlation peak within
    ``max_shift`` px of zero.

    Whole-image phase correlation finds the *dominant* displacement, which on a plain table is the
    moved object, not the camera. Searching the correlation surface only near zero picks the
    static background's peak; a parabola through the peak and its neighbours gives sub-pixel
    precision.
    """
    window = cv2.createHanningWindow(ga.shape[::-1], cv2.CV_32F)
    fa = np.fft.rfft2((ga - ga.mean()) * window)
    fb = np.fft.rfft2((gb - gb.mean()) * window)
    cross = fb * np.conj(fa)
    cross /= np.maximum(np.abs(cross), 1e-9)
    corr = np.fft.fftshift(np.fft.irfft2(cross, s=ga.shape))
    cy, cx = ga.shape[0] // 2, ga.shape[1] // 2
    r = int(math.ceil(max_shift))
    win = corr[cy - r - 1:cy + r + 2, cx - r - 1:cx + r + 2]
    inner = win[1:-1, 1:-1]
    py, px = np.unravel_index(int(np.argmax(inner)), inner.shape)
    py, px = py + 1, px + 1

    def vertex(m1: float, c0: float, p1: float) -> float:
        d = m1 - 2 * c0 + p1
        return 0.0 if d >= 0 else 0.5 * (m1 - p1) / d

    dx = px - (r + 1) + vertex(win[py, px - 1], win[py, px], win[py, px + 1])
    dy = py - (r + 1) + vertex(win[py - 1, px], win[py, px], win[py + 1, px])
    return float(dx), float(dy)


def dominant_shift(ga: np.ndarray, gb: np.ndarray) -> tuple[float, float]:
    """Whole-image phase correlation: the displacement of whatever dominates the change."""
    window = cv2.createHanningWindow(ga.shape[::-1], cv2.CV_32F)
    (dx, dy), _ = cv2.phaseCorrelate(ga.astype(np.float32), gb.astype(np.float32), window)
    return float(dx), float(dy)


def register_translation(a: np.ndarray, b: np.ndarray, mode: str = "shake",
                         max_shift: float = 2.0) -> np.ndarray:
    """``b`` (C, H, W) shifted back by the camera shake (``shake``) or by the dominant
    displacement (``dominant``) between the two images."""
    ga, gb = a.mean(axis=0), b.mean(axis=0)
    dx, dy = shake_shift(ga, gb, max_shift) if mode == "shake" else dominant_shift(ga, gb)
    m = np.float32([[1, 0, -dx], [0, 1, -dy]])
    return np.stack([cv2.warpAffine(ch, m, ch.shape[::-1], flags=cv2.INTER_LINEAR,
                                    borderMode=cv2.BORDER_REPLICATE) for ch in b])


def colour_lines(b: np.ndarray, a: np.ndarray, min_change: float = 8.0,
                 iterations: int = 3) -> list[tuple[float, float]] | None:
    """Per channel, the line (gain, offset) that gives ``b``'s pixels (registered to ``a``)
    ``a``'s mean and standard deviation over the pixels that agree with the line so far
    (residual within 3 robust standard deviations, and at least 4 grey levels): the static scene, not the change. Moments,
    not least squares, so that a texture the registration left a pixel off does not flatten the
    line (least squares shrinks its slope towards 0). ``None`` when no line moves a grey level
    in [32, 224] by ``min_change`` or more (the same exposure)."""
    m = 6
    x = b[m:-m:2, m:-m:2].reshape(-1, b.shape[2]).astype(np.float64)
    y = a[m:-m:2, m:-m:2].reshape(-1, a.shape[2]).astype(np.float64)
    lines = []
    for c in range(b.shape[2]):
        keep = np.ones(len(x), bool)
        gain, offset = 1.0, 0.0
        for _ in range(iterations):
            if keep.sum() < 50 or float(x[keep, c].std()) < 1e-3:
                break
            xs, ys = x[keep, c], y[keep, c]
            gain = float(ys.std()) / max(float(xs.std()), 1e-3)
            offset = float(ys.mean()) - gain * float(xs.mean())
            r = y[:, c] - (gain * x[:, c] + offset)
            mad = float(np.median(np.abs(r[keep] - np.median(r[keep])))) * 1.4826
            keep = np.abs(r) <= max(3.0 * mad, 4.0)
        lines.append((gain, offset))
    moved = max(abs(g * v + o - v) for g, o in lines for v in (32.0, 224.0))
    return None if moved < min_change else lines


def apply_lines(img: np.ndarray, lines: list[tuple[float, float]] | None) -> np.ndarray:
    """``img`` (float32 H x W x C) with channel c mapped by ``lines[c]``, clipped to [0, 255]."""
    if lines is None:
        return img
    out = np.empty_like(img, dtype=np.float32)
    for c, (gain, offset) in enumerate(lines):
        out[..., c] = img[..., c] * np.float32(gain) + np.float32(offset)
    return np.clip(out, 0, 255)


def match_colour(b: np.ndarray, a: np.ndarray, min_change: float = 8.0) -> np.ndarray:
    """``b`` (registered to ``a``) mapped by ``colour_lines(b, a)``."""
    return apply_lines(b, colour_lines(b, a, min_change))


def flow_similarity(ga: np.ndarray, gb: np.ndarray, pixel: tuple[float, float] = (1.0, 1.0),
                    step: int = 3, min_inliers: int = 60, threshold: float = 1.0,
                    min_spread: float = 0.1) -> np.ndarray | None:
    """2 x 3 matrix T with gb(T x) ~ ga(x) for the static scene, or ``None``. ``pixel`` is the
    size of one of these images' pixels in camera pixels (x, y; camera width / working width,
    camera height / working height): the similarity is fitted in the camera's own pixels, where a
    bump is a rotation, a uniform scale and a shift."""
    margin = 6
    if min(ga.shape) <= 4 * margin:
        return None
    flow = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM).calc(ga, gb, None)
    gx = cv2.Sobel(ga, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(ga, cv2.CV_32F, 0, 1, ksize=3)
    grad = np.hypot(gx, gy)[::step, ::step]
    h, w = ga.shape
    yy, xx = np.mgrid[0:h:step, 0:w:step]
    keep = grad > max(np.percentile(grad, 80), 8.0)
    keep &= (xx >= margin) & (yy >= margin) & (xx < w - margin) & (yy < h - margin)
    if keep.sum() < min_inliers:
        return None
    src = np.stack([xx[keep], yy[keep]], axis=1).astype(np.float32)
    f = flow[::step, ::step][keep]
    dst = src + f
    d = np.array(pixel, np.float32)
    fitted, inliers = cv2.estimateAffinePartial2D(src * d, dst * d, method=cv2.RANSAC,
                                                  ransacReprojThreshold=threshold * float(d.mean()),
                                                  maxIters=2000, confidence=0.995, refineIters=10)
    model = None if fitted is None else fitted / d[:, None] * np.array([d[0], d[1], 1.0])[None, :]
    if model is None or int(inliers.sum()) < max(min_inliers, 0.2 * len(src)):
        return None
    hull = cv2.convexHull(src[inliers.ravel().astype(bool)])
    if cv2.contourArea(hull) < min_spread * h * w:             # one object's motion, not the camera's
        return None
    rotation = math.atan2(fitted[1, 0], fitted[0, 0])
    scale = math.hypot(fitted[0, 0], fitted[1, 0])
    if abs(rotation) > MAX_ROTATION or abs(math.log(max(scale, 1e-6))) > MAX_LOG_SCALE:
        return None
    return model


def camera_motion(model: np.ndarray, pixel: tuple[float, float] = (1.0, 1.0)) -> float:
    """How far a transform from ``flow_similarity`` is from a pure shift, in the camera's pixels:
    its rotation in degrees plus 100 x abs(log scale) (a 1 % zoom counts as 1 degree)."""
    d = np.asarray(pixel, np.float64)
    native = d[:, None] * model[:, :2] / d[None, :]
    rotation = abs(math.degrees(math.atan2(native[1, 0], native[0, 0])))
    return rotation + 100.0 * abs(math.log(max(math.hypot(native[0, 0], native[1, 0]), 1e-6)))


def compose(first: np.ndarray, then: np.ndarray) -> np.ndarray:
    """The 2 x 3 transform x -> first(then(x))."""
    return (np.vstack([first, [0, 0, 1]]) @ np.vstack([then, [0, 0, 1]]))[:2]


def register_similarity(a: np.ndarray, b: np.ndarray, ga: np.ndarray, gb: np.ndarray,
                        pixel: tuple[float, float] = (1.0, 1.0), passes: int = 2,
                        min_motion: float = 1.0) -> np.ndarray | None:
    """``b`` (H x W x C) warped into ``a``'s frame by ``flow_similarity`` of the greys, or
    ``None`` when there is no reliable transform or it is hardly more than a shift
    (``camera_motion`` under ``min_motion``: a shift is better estimated by phase correlation, and
    an unmoved camera should not be resampled). Each further pass fits the residual between
    ``ga`` and the warped ``gb`` (optical flow is most accurate on small displacements) and
    composes it with the transform so far."""
    h, w = a.shape[:2]
    flags = cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP

    def warp(img: np.ndarray, model: np.ndarray) -> np.ndarray:
        return cv2.warpAffine(img, model, (w, h), flags=flags, borderMode=cv2.BORDER_REPLICATE)

    model = flow_similarity(ga, gb, pixel)
    if model is None or camera_motion(model, pixel) < min_motion:
        return None
    for _ in range(passes - 1):
        residual = flow_similarity(ga, warp(gb, model), pixel, threshold=0.5)
        if residual is None:
            break
        model = compose(model, residual)
    return warp(b, model)


class RecentFits:
    """The results of the last ``size`` calls of a pure function of arrays, by the arrays'
    content (dtype, shape, bytes) and the other arguments; a call whose twin is running on
    another thread waits for it instead of computing it again. Results are shared: callers
    must not change them (a fit's matrix is used read-only)."""

    def __init__(self, size: int = 16) -> None:
        self.size = size
        self._lock = threading.Lock()
        self._done: OrderedDict[tuple, Future] = OrderedDict()

    @staticmethod
    def key(*args: object) -> tuple:
        def part(x: object) -> object:
            if isinstance(x, np.ndarray):
                x = np.ascontiguousarray(x)
                return (x.dtype.str, x.shape, hashlib.sha1(x.data).hexdigest())
            return x
        return tuple(part(a) for a in args)

    def __call__(self, fn: Callable[..., object], *args: object) -> object:
        key = (fn.__name__, *self.key(*args))
        with self._lock:
            future = self._done.get(key)
            mine = future is None
            if mine:
                future = self._done[key] = Future()
                while len(self._done) > self.size:
                    self._done.popitem(last=False)
            else:
                self._done.move_to_end(key)
        if not mine:
            return future.result()
        try:
            future.set_result(fn(*args))
        except BaseException as exc:
            with self._lock:
                self._done.pop(key, None)       # not kept: the next call tries again
            future.set_exception(exc)
            raise
        return future.result()


#: the last direct fits (``direct_similarity``), by the content of their inputs
FITS = RecentFits()


def direct_similarity(ga: np.ndarray, gb: np.ndarray, pixel: tuple[float, float] = (1.0, 1.0),
                      levels: int = 4, iterations: int = 30, blur: float = 2.0,
                      robust: float = 4.685) -> np.ndarray | None:
    """``fit_direct_similarity``, its result shared by calls with the same inputs (``FITS``);
    the matrix returned is read-only."""
    return FITS(fit_direct_similarity, ga, gb, tuple(float(v) for v in pixel), int(levels),
                int(iterations), float(blur), float(robust))


def fit_direct_similarity(ga: np.ndarray, gb: np.ndarray, pixel: tuple[float, float] = (1.0, 1.0),
                          levels: int = 4, iterations: int = 30, blur: float = 2.0,
                          robust: float = 4.685) -> np.ndarray | None:
    """2 x 3 matrix T with ``ga(x) ~ alpha * gb(T x) + beta`` over the pixels that agree (the
    static scene), or ``None`` when the fit left the range of a camera bump (rotation, scale, the
    image centre moved by over 15 % of the longer side) or the gain left [0.5, 2] (a fit that
    flattened ``gb`` instead of aligning it; the images come colour-matched, so it is near 1).
    ``pixel`` as in ``flow_similarity``: the similarity's rotation and uniform scale are those
    of the camera's own pixels.

    Gauss-Newton on (a, b, tx, ty, alpha, beta), with u = [[a, -b], [b, a]] x + t in camera
    pixels, on both images blurred by ``blur`` px and on ``levels`` pyramid levels, coarse to
    fine (a shift of 2^(levels-1) px is one pixel at the top), at most ``iterations`` steps per
    level. Each step weighs a pixel's residual r by Tukey's biweight (1 - (r / c)^2)^2 with c =
    ``robust`` robust standard deviations (1.4826 x the median absolute deviation), three times
    wider for the first five steps at the top level, where the start may be far."""
    d = np.asarray(pixel, np.float64)
    if min(ga.shape) < 2 ** (levels + 2):
        return None
    p = np.array([1.0, 0.0, 0.0, 0.0, 1.0, 0.0])     # a, b, tx, ty (camera px), alpha, beta
    pyr_a = [cv2.GaussianBlur(ga.astype(np.float32), (0, 0), blur)]
    pyr_b = [cv2.GaussianBlur(gb.astype(np.float32), (0, 0), blur)]
    for _ in range(levels - 1):
        pyr_a.append(cv2.pyrDown(pyr_a[-1]))
        pyr_b.append(cv2.pyrDown(pyr_b[-1]))
    for level in range(levels - 1, -1, -1):
        a, b = pyr_a[level].astype(np.float64), pyr_b[level]
        s = 2.0 ** level
        h, w = a.shape
        yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
        x, y = xx * s * d[0], yy * s * d[1]            # these pixels in camera pixels
        margin = (xx >= 2) & (yy >= 2) & (xx < w - 2) & (yy < h - 2)
        gx = cv2.Sobel(b, cv2.CV_32F, 1, 0, ksize=3) / 8.0
        gy = cv2.Sobel(b, cv2.CV_32F, 0, 1, ksize=3) / 8.0
        for step in range(iterations):
            mx = ((p[0] * x - p[1] * y + p[2]) / (d[0] * s)).astype(np.float32)
            my = ((p[1] * x + p[0] * y + p[3]) / (d[1] * s)).astype(np.float32)
            inside = margin & (mx >= 0) & (my >= 0) & (mx <= w - 1) & (my <= h - 1)
            if inside.sum() < 64:
                return None

            def sample(img: np.ndarray) -> np.ndarray:
                return cv2.remap(img, mx, my, cv2.INTER_LINEAR,
                                 borderMode=cv2.BORDER_REPLICATE)[inside].astype(np.float64)

            bw, gu, gv = sample(b), sample(gx) / (d[0] * s), sample(gy) / (d[1] * s)
            xi, yi = x[inside], y[inside]
            r = p[4] * bw + p[5] - a[inside]
            gu, gv = p[4] * gu, p[4] * gv
            jac = np.empty((len(r), 6))
            jac[:, 0], jac[:, 1] = gu * xi + gv * yi, gv * xi - gu * yi
            jac[:, 2], jac[:, 3], jac[:, 4], jac[:, 5] = gu, gv, bw, 1.0
            sigma = 1.4826 * float(np.median(np.abs(r - np.median(r)))) + 1e-3
            c = robust * sigma * (3.0 if level == levels - 1 and step < 5 else 1.0)
            u = r / c
            weight = np.where(np.abs(u) < 1.0, (1.0 - u * u) ** 2, 0.0)
            jw = jac * weight[:, None]
            try:
                delta = -np.linalg.solve(jw.T @ jac + 1e-6 * np.eye(6), jw.T @ r)
            except np.linalg.LinAlgError:
                return None
            p += delta
            if max(100.0 * abs(delta[0]), 100.0 * abs(delta[1]), abs(delta[2]), abs(delta[3])) < 1e-3 * s:
                break
    if not np.isfinite(p).all():
        return None
    rotation, scale = math.atan2(p[1], p[0]), math.hypot(p[0], p[1])
    extent = max(ga.shape[1] * d[0], ga.shape[0] * d[1])
    cx, cy = ga.shape[1] * d[0] / 2.0, ga.shape[0] * d[1] / 2.0
    centre_moved = math.hypot(p[0] * cx - p[1] * cy + p[2] - cx, p[1] * cx + p[0] * cy + p[3] - cy)
    if (abs(rotation) > MAX_ROTATION or abs(math.log(max(scale, 1e-6))) > MAX_LOG_SCALE
            or centre_moved > 0.15 * extent or not 0.5 <= p[4] <= 2.0):
        return None
    native = np.array([[p[0], -p[1], p[2]], [p[1], p[0], p[3]], [0.0, 0.0, 1.0]])
    to_camera = np.diag([d[0], d[1], 1.0])
    model = (np.linalg.inv(to_camera) @ native @ to_camera)[:2]
    model.setflags(write=False)
    return model


def register_direct(a: np.ndarray, b: np.ndarray, ga: np.ndarray, gb: np.ndarray,
                    pixel: tuple[float, float] = (1.0, 1.0), min_motion: float = 1.0,
                    max_shift: float = 2.0) -> np.ndarray | None:
    """``b`` (H x W x C) warped into ``a``'s frame by ``direct_similarity`` of the greys, or
    ``None`` when there is no fit, or when it is hardly more than a shift (``camera_motion``
    under ``min_motion``) that is small enough for a phase-correlation shake fit (the centre
    moves at most ``max_shift`` px): an unmoved camera should not be resampled."""
    model = direct_similarity(ga, gb, pixel)
    if model is None:
        return None
    h, w = a.shape[:2]
    centre = np.array([w / 2.0, h / 2.0])
    moved = float(np.hypot(*(model[:, :2] @ centre + model[:, 2] - centre)))
    if camera_motion(model, pixel) < min_motion and moved <= max_shift:
        return None
    return cv2.warpAffine(b, model, (w, h), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                          borderMode=cv2.BORDER_REPLICATE)
