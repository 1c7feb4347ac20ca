"""The shared SIFT layer: extraction at a working size, and one matcher for every SIFT strategy.

Also shared: OpenCV's SIFT defaults as named constants (``N_OCTAVE_LAYERS``,
``CONTRAST_THRESHOLD``, ``EDGE_THRESHOLD``, ``SIGMA``), ``SiftSettings`` (what decides the features
an image gives), ``SiftParamsMixin`` (the SIFT strategies' common parameters), and the layout of
a representation that holds each state's features (``STATES``, ``state_features``), through
which the meta-selector reuses features a strategy cached (``stored_state_settings``).

Matcher modes (each a subset of the one before, by construction):

- ``paper``: brute-force nearest neighbours with a cross-check (i and j are each other's nearest
  neighbour), OpenCV's ``BFMatcher(NORM_L2, crossCheck=True)``. Plain nearest neighbours would
  "match" every query feature whatever the other image shows, so the paper's counts only make
  sense with the cross-check.
- ``ratio``: the cross-checked matches that also pass Lowe's ratio test d1 < ratio * d2, d2 the
  second-nearest neighbour in the same image.
- ``verified``: the ratio matches that are RANSAC inliers of a 2-D similarity transform
  (``cv2.estimateAffinePartial2D``); fewer than ``min_verify`` ratio matches verify none.

``match_segments`` runs the cross-check and ratio test of one query set against many images at
once (a chunked distance matrix and ``np.minimum.reduceat`` per image), so scoring a target
against thousands of cached cases is a few matrix products, not a loop over pairs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, Mapping, Sequence

import cv2
import numpy as np

from cbr.case import to_grey, to_working_size
from cbr.registry import choice, ranged
from cbr.strategies.photometric import NORMALISE
from cbr.strategies.photometric import normalise as normalise_image
from cbr.strategies.photometric import prefilter as prefilter_image

MODES = ("paper", "ratio", "verified")
#: OpenCV's SIFT defaults (``cv2.SIFT_create``): the SIFT strategies' parameter defaults, and the
#: settings of the reuse step and of the meta-selector's signals
N_OCTAVE_LAYERS, CONTRAST_THRESHOLD, EDGE_THRESHOLD, SIGMA = 3, 0.04, 10.0, 1.6
STATES = ("initial", "final")   # a demonstration's two images, in representation keys
_CHUNK = 1 << 19  # distance-matrix entries per chunk: 2 MB of float32 stay in cache between the
                  # product and the reductions (at 300 queries 1 << 23, 32 MB, took 1.8 x as long)


@dataclass(frozen=True)
class SiftFeatures:
    points: np.ndarray       # (n, 2) float32, x y in working-size pixels
    descriptors: np.ndarray  # (n, 128) uint8 (OpenCV's SIFT values are integral 0..255)

    def __len__(self) -> int:
        return len(self.points)


def make_sift(nfeatures: int, n_octave_layers: int, contrast_threshold: float,
              edge_threshold: float, sigma: float) -> cv2.SIFT:
    return cv2.SIFT_create(nfeatures=nfeatures, nOctaveLayers=n_octave_layers,
                           contrastThreshold=contrast_threshold, edgeThreshold=edge_threshold,
                           sigma=sigma)


def extract(sift: cv2.SIFT, img: np.ndarray, working_size: Sequence[int] | None,
            blur: int = 1, normalise: str = "none", prefilter: float = 0.0) -> SiftFeatures:
    """SIFT keypoints and descriptors of an image brought to ``working_size`` (w, h; None: its
    own size), grey.

    ``normalise`` and ``prefilter`` (cbr/strategies/photometric.py) then normalise its intensities
    and blur it by a Gaussian of that sigma; ``blur`` > 1 then applies a normalised box filter of
    that kernel size (cv2.blur).
    """
    if working_size is not None:
        img = to_working_size(img, (int(working_size[0]), int(working_size[1])))
    grey = prefilter_image(normalise_image(to_grey(img), normalise), prefilter)
    if blur > 1:
        grey = cv2.blur(grey, (blur, blur))
    kps, desc = sift.detectAndCompute(grey, None)
    if desc is None or not kps:
        return SiftFeatures(np.zeros((0, 2), np.float32), np.zeros((0, 128), np.uint8))
    pts = np.array([kp.pt for kp in kps], dtype=np.float32)
    return SiftFeatures(pts, np.clip(np.rint(desc), 0, 255).astype(np.uint8))


@dataclass(frozen=True)
class SiftSettings:
    """What decides the features ``extract`` finds in an image: equal settings, equal features."""

    working_size: tuple[int, int]
    nfeatures: int
    n_octave_layers: int = N_OCTAVE_LAYERS
    contrast_threshold: float = CONTRAST_THRESHOLD
    edge_threshold: float = EDGE_THRESHOLD
    sigma: float = SIGMA
    normalise: str = "none"
    prefilter: float = 0.0

    def sift(self) -> cv2.SIFT:
        return make_sift(self.nfeatures, self.n_octave_layers, self.contrast_threshold,
                         self.edge_threshold, self.sigma)

    def features(self, img: np.ndarray, blur: int = 1) -> SiftFeatures:
        return extract(self.sift(), img, self.working_size, blur, self.normalise, self.prefilter)


def state_features(rep: Mapping[str, np.ndarray], state: str) -> SiftFeatures:
    """The features of one state (``STATES``) that a representation holds under
    ``<state>/points`` and ``<state>/descriptors``."""
    return SiftFeatures(rep[f"{state}/points"], rep[f"{state}/descriptors"])


@dataclass
class SiftParamsMixin:
    """The parameters every SIFT strategy shares (docs/sift.md): extraction, matcher, camera
    robustness; and the extraction and matching they imply."""

    #: whether ``encode`` stores each state's features extracted by ``sift_settings()`` at blur
    #: 1 in the ``state_features`` layout, so that another encoder may read them from the cache
    stores_state_features: ClassVar[bool] = False

    working_size: list = ranged([300, 180], 16, 4096, length=(2, 2))
    nfeatures: int = ranged(400, 0, 100000)
    n_octave_layers: int = ranged(N_OCTAVE_LAYERS, 1, 8)
    contrast_threshold: float = ranged(CONTRAST_THRESHOLD, 0.0, 1.0)
    edge_threshold: float = ranged(EDGE_THRESHOLD, 1.0, 1000.0)
    sigma: float = ranged(SIGMA, 0.1, 10.0)
    matcher: str = choice("ratio", MODES)
    ratio: float = ranged(0.8, 0.01, 1.0)
    ransac_threshold: float = ranged(8.0, 0.1, 1000.0)
    min_verify: int = ranged(4, 2, 1000)
    #: camera robustness (cbr/strategies/photometric.py, docs/camera.md): intensity normalisation and
    #: a Gaussian pre-filter (sigma px at the working size) before SIFT, library and target alike
    normalise: str = choice("none", NORMALISE)
    prefilter: float = ranged(0.0, 0.0, 8.0)

    def sift_settings(self) -> SiftSettings:
        return SiftSettings((int(self.working_size[0]), int(self.working_size[1])), self.nfeatures,
                            self.n_octave_layers, self.contrast_threshold, self.edge_threshold,
                            self.sigma, self.normalise, self.prefilter)

    def memory_estimate(self) -> int:
        """Bytes of OpenCV's SIFT scale space of one image: the image doubled, then per octave
        n_octave_layers + 3 Gaussian and + 2 difference images of float32 (4/3 over octaves)."""
        w, h = (int(v) for v in self.working_size)
        return int(4 * (2 * w) * (2 * h) * (2 * self.n_octave_layers + 5) * 4 / 3)

    def features(self, img: np.ndarray, blur: int = 1) -> SiftFeatures:
        return self.sift_settings().features(img, blur)

    def match(self, a: SiftFeatures, b: SiftFeatures) -> tuple[np.ndarray, np.ndarray]:
        return match_pair(a, b, self.matcher, self.ratio, self.ransac_threshold, self.min_verify)


def stored_state_settings(encoder: Any) -> SiftSettings | None:
    """The settings of the state features that ``encoder``'s representations hold
    (``state_features`` reads them), or None if they hold none."""
    if isinstance(encoder, SiftParamsMixin) and encoder.stores_state_features:
        return encoder.sift_settings()
    return None


@dataclass
class SegmentMatches:
    """Cross-checked matches of a query set against many images (segments)."""

    query: np.ndarray     # query feature index of each match
    base: np.ndarray      # global base feature index of each match
    segment: np.ndarray   # which image (segment) each match falls in
    ratio_ok: np.ndarray  # bool: passes Lowe's ratio test


def match_segments(query: np.ndarray, base: np.ndarray, starts: np.ndarray,
                   ratio: float) -> SegmentMatches:
    """Cross-checked nearest-neighbour matches of ``query`` against each segment of ``base``.

    ``base`` is the concatenation of several images' descriptors; segment s spans
    ``starts[s]:starts[s+1]`` (the last to the end); every segment must be non-empty.
    """
    empty = SegmentMatches(*(np.zeros(0, np.int64),) * 3, np.zeros(0, bool))
    if len(query) == 0 or len(base) == 0:
        return empty
    # squared distances straight from one product: [b, |b|^2, 1] . [-2q, 1, |q|^2]; every term
    # is an integer below 2^24 for uint8 descriptors, so float32 holds them exactly
    q = query.astype(np.float32)
    qa = np.empty((len(q), 130), np.float32)
    qa[:, :128] = -2.0 * q
    qa[:, 128] = 1.0
    qa[:, 129] = np.einsum("ij,ij->i", q, q)
    ends = np.append(starts[1:], len(base))
    per_chunk = max(1, _CHUNK // max(len(q), 130))     # the distances and the (m, 130) base
    out_q, out_b, out_s, out_r = [], [], [], []
    s0 = 0
    while s0 < len(starts):
        s1 = s0 + 1  # take whole segments until the chunk is full
        while s1 < len(starts) and ends[s1] - starts[s0] <= per_chunk:
            s1 += 1
        lo, hi = int(starts[s0]), int(ends[s1 - 1])
        b = np.empty((hi - lo, 130), np.float32)
        b[:, :128] = base[lo:hi]
        b[:, 128] = np.einsum("ij,ij->i", b[:, :128], b[:, :128])
        b[:, 129] = 1.0
        d = b @ qa.T                                       # (m, n): columns are queries
        local_starts = starts[s0:s1] - lo
        seg_of = np.repeat(np.arange(s0, s1), ends[s0:s1] - starts[s0:s1])
        nearest_q = d.argmin(axis=1)                        # for each base feature
        seg_min = np.minimum.reduceat(d, local_starts, axis=0)   # (segments, n)
        rows = np.arange(hi - lo)
        dj = d[rows, nearest_q]
        mutual = dj <= seg_min[seg_of - s0, nearest_q]
        j = np.nonzero(mutual)[0]
        i = nearest_q[j]
        d[j, i] = np.inf                                   # drop the best: what is left is 2nd
        second = np.minimum.reduceat(d, local_starts, axis=0)[seg_of[j] - s0, i]
        out_q.append(i)
        out_b.append(j + lo)
        out_s.append(seg_of[j])
        out_r.append(dj[j] < (ratio * ratio) * second)
        s0 = s1
    return SegmentMatches(np.concatenate(out_q), np.concatenate(out_b), np.concatenate(out_s),
                          np.concatenate(out_r))


def verify(pa: np.ndarray, pb: np.ndarray, threshold: float, min_verify: int) -> np.ndarray:
    """Inlier mask of correspondences pa -> pb under a RANSAC 2-D similarity transform."""
    if len(pa) < max(2, min_verify):
        return np.zeros(len(pa), bool)
    _, mask = cv2.estimateAffinePartial2D(pa.astype(np.float32), pb.astype(np.float32),
                                          method=cv2.RANSAC, ransacReprojThreshold=threshold,
                                          maxIters=500, confidence=0.99)
    return np.zeros(len(pa), bool) if mask is None else mask.ravel().astype(bool)


def match_pair(a: SiftFeatures, b: SiftFeatures, mode: str, ratio: float,
               ransac_threshold: float, min_verify: int) -> tuple[np.ndarray, np.ndarray]:
    """Matches (indices into a, indices into b) between two images under ``mode``."""
    if len(a) == 0 or len(b) == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    m = match_segments(a.descriptors, b.descriptors, np.array([0]), ratio)
    qi, bj = m.query, m.base
    if mode == "paper":
        return qi, bj
    qi, bj = qi[m.ratio_ok], bj[m.ratio_ok]
    if mode == "verified":
        keep = verify(a.points[qi], b.points[bj], ransac_threshold, min_verify)
        qi, bj = qi[keep], bj[keep]
    return qi, bj


def nearest_collapse(a: SiftFeatures, b: SiftFeatures) -> tuple[int, int]:
    """Plain nearest neighbours a -> b: (queries, distinct b features hit).

    The paper's failure case: every initial feature maps onto the one or few final features.
    """
    if len(a) == 0 or len(b) == 0:
        return len(a), 0
    fa, fb = a.descriptors.astype(np.float32), b.descriptors.astype(np.float32)
    d = np.einsum("ij,ij->i", fb, fb)[None, :] - 2.0 * fa @ fb.T
    return len(a), int(len(np.unique(d.argmin(axis=1))))

