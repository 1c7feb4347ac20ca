"""The curves keyframes and spans are read from: motion between frames, and the demonstrator's
presence, each over the whole recording in a few vectorised numpy operations.

- **The threshold is the recording's own noise.** A pixel changed between two frames when its
  largest channel difference (after a light blur) exceeds ``NOISE_MULTIPLE`` times the median
  difference between consecutive frames of the whole recording (most pixels of most frames are
  static, so that median measures the sensor and codec noise, whatever the camera), and never
  less than ``MIN_LEVEL`` grey levels: a clean camera's median is 0 or 1 level, and blocks of
  codec error (MJPG) reach 5. ``MIN_LEVEL`` was chosen on the development recordings only
  (docs/video.md: 6 to 12 gave the same cuts there, 3 let codec blocks cut a wait in two). A binary opening (3 x 3) removes the isolated pixels
  noise leaves, so a frame *moved* when any changed blob remains.
- **Rests** are runs of at least ``MIN_REST`` frames in which nothing moved.
- **Light that changes** (a flickering lamp, a camera's automatic exposure, a cloud) changes
  every pixel at once; it is divided out before anything is compared (``steady``): each frame's
  gain against the first frame is the median over its pixels of their brightness ratio, so a
  demonstrator or an object covering or moving in less than half of the picture does not move
  it. A gain within ``STEADY_GAIN`` (1 %: at most 2.6 grey levels, a third of ``MIN_LEVEL``) is
  left alone, so a recording under steady light is read exactly as it is. A gain is all it
  takes out: light that changes in one part of the view (a shadow sweeping across) is motion.
- **Presence**: the demonstrator (a hand, an arm) comes from outside the view, so in any frame
  where it is visible, what differs from the opening still scene includes a region connected to
  the frame's edge. Objects the skill moved lie inside the view. ``presence[t]`` is the share of
  the frame covered by edge-connected change at frame ``t``.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

NOISE_MULTIPLE = 6.0
MIN_LEVEL = 8.0
MIN_REST = 3
STEADY_GAIN = 0.01              # an exposure within 1 % of the first frame's is left as it is
CHUNK = 128                     # frames differenced at once (bounds the working memory)


@dataclass(frozen=True)
class Rest:
    """Frames ``start``..``end`` (inclusive) in which nothing moved."""

    start: int
    end: int

    def __len__(self) -> int:
        return self.end - self.start + 1


@dataclass
class Motion:
    """What a recording's small frames say: the motion curve (share of the frame that moved
    since the previous frame; 0 at frame 0), the rests, the threshold used and the frames."""

    frames: np.ndarray          # T x h x w x 3 uint8, blurred
    threshold: float
    motion: np.ndarray          # T
    rests: list[Rest]

    def changed(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """The opened changed-pixel masks between ``a`` and ``b`` (... x h x w, bool)."""
        return opening(_difference(a, b) > self.threshold)

    def presence(self, reference: np.ndarray) -> np.ndarray:
        """Per frame, the share of the frame covered by change from ``reference`` connected to
        the frame's edge (the demonstrator)."""
        out = []
        for lo in range(0, len(self.frames), CHUNK):
            masks = self.changed(self.frames[lo:lo + CHUNK], reference[None])
            out.extend(edge_connected(m).mean() for m in masks)
        return np.array(out)

    def interior_change(self, a: int, b: int) -> float:
        """Share of the frame changed between frames ``a`` and ``b`` away from the edge (what the
        skill did to the objects, not the demonstrator)."""
        m = self.changed(self.frames[a], self.frames[b])
        return float((m & ~edge_connected(m)).mean())

    def still(self, rest: Rest) -> np.ndarray:
        """The mean of a rest's frames (the noise averaged out)."""
        return self.frames[rest.start:rest.end + 1].mean(axis=0).round().astype(np.uint8)


def steady(small: np.ndarray) -> np.ndarray:
    """``small`` (T x h x w x 3 uint8) with each frame's exposure divided out: its gain against the
    first frame, the median over the pixels of their ratio (so whatever covers or moves less than
    half of the picture does not move it). Frames within ``STEADY_GAIN`` of the first's gain are
    returned as they are."""
    ref = small[0].astype(np.float32).mean(axis=-1)
    lit = ref >= 16                      # dark pixels' ratios are noise
    if lit.sum() < 16:
        return small
    out = small.copy()
    for lo in range(0, len(small), CHUNK):
        chunk = small[lo:lo + CHUNK].astype(np.float32)
        gain = np.median(chunk.mean(axis=-1)[:, lit] / ref[lit], axis=1)
        moved = np.flatnonzero(np.abs(gain - 1) >= STEADY_GAIN)
        out[lo + moved] = np.clip(chunk[moved] / gain[moved, None, None, None], 0, 255).round().astype(np.uint8)
    return out


def analyse(small: np.ndarray) -> Motion:
    """The motion curve and rests of ``small`` (T x h x w x 3 uint8), its light steadied."""
    frames = np.stack([cv2.GaussianBlur(f, (0, 0), 1.0) for f in steady(small)])
    if len(frames) < 2:
        return Motion(frames, MIN_LEVEL, np.zeros(len(frames)), [])
    chunks = [frames[lo:lo + CHUNK + 1] for lo in range(0, len(frames) - 1, CHUNK)]
    diffs = [_difference(c[1:], c[:-1]) for c in chunks]
    noise = float(np.median(np.concatenate([d.ravel() for d in diffs])))
    threshold = max(NOISE_MULTIPLE * noise, MIN_LEVEL)
    moved = np.concatenate([opening(d > threshold).mean(axis=(1, 2)) for d in diffs])
    motion = np.r_[0.0, moved]
    return Motion(frames, threshold, motion, rests(motion > 0))


def _difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The largest channel difference per pixel, ``a`` and ``b`` broadcast (uint8 in, uint8 out)."""
    return np.abs(a.astype(np.int16) - b.astype(np.int16)).max(axis=-1).astype(np.uint8)


def rests(moving: np.ndarray, min_rest: int = MIN_REST) -> list[Rest]:
    """Runs of frames in which nothing moved (frame t moved when ``moving[t]``: it differs from
    frame t - 1), at least ``min_rest`` frames long."""
    out, start = [], 0
    for t in range(1, len(moving) + 1):
        if t == len(moving) or moving[t]:
            if t - start >= min_rest:
                out.append(Rest(start, t - 1))
            start = t
    return out


def opening(mask: np.ndarray) -> np.ndarray:
    """Binary opening by a 3 x 3 square over the last two axes, vectorised over the rest."""
    return _dilate(_erode(mask))


def dilate(mask: np.ndarray) -> np.ndarray:
    """Binary dilation by a 3 x 3 square over the last two axes."""
    return _dilate(mask)


def _shifts(padded: np.ndarray, h: int, w: int):
    return [padded[..., dy:dy + h, dx:dx + w] for dy in range(3) for dx in range(3)]


def _erode(mask: np.ndarray) -> np.ndarray:
    h, w = mask.shape[-2:]
    pad = np.pad(mask, [(0, 0)] * (mask.ndim - 2) + [(1, 1), (1, 1)], constant_values=False)
    return np.logical_and.reduce(_shifts(pad, h, w))


def _dilate(mask: np.ndarray) -> np.ndarray:
    h, w = mask.shape[-2:]
    pad = np.pad(mask, [(0, 0)] * (mask.ndim - 2) + [(1, 1), (1, 1)], constant_values=False)
    return np.logical_or.reduce(_shifts(pad, h, w))


def edge_connected(mask: np.ndarray) -> np.ndarray:
    """The pixels of ``mask`` (h x w) in a component that touches the frame's edge."""
    if not mask.any():
        return mask
    _, labels = cv2.connectedComponents(mask.astype(np.uint8), connectivity=8)
    edge = np.unique(np.r_[labels[0], labels[-1], labels[:, 0], labels[:, -1]])
    edge = edge[edge > 0]
    return np.isin(labels, edge)
