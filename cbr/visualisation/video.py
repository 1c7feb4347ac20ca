"""Figures of a recording's keyframes and skill spans: the motion and presence curves over time,
the rests that cut it, each span shaded with its label, and each span's S_i and S_f beneath.

>>> import numpy as np
>>> from cbr.video import Keyframes
>>> img = np.zeros((24, 32, 3), np.uint8)
>>> k = Keyframes(2, 9, 12, 10.0, np.r_[np.zeros(3), np.ones(6), np.zeros(3)], np.zeros(12), 0.1,
...               "why", img, img)
>>> keyframes_figure(k)[:4] == b"\\x89PNG"
True
"""

from __future__ import annotations

import io
from pathlib import Path

import cv2
import numpy as np

from cbr.visualisation._optional import matplotlib_figure


def _curves(ax, motion: np.ndarray, presence: np.ndarray, fps: float) -> None:
    t = np.arange(len(motion)) / fps
    ax.plot(t, 100 * motion, color="tab:blue", lw=1.2, label="motion (% of view moved since the last frame)")
    ax.plot(t, 100 * presence, color="tab:orange", lw=1.2,
            label="demonstrator (% of view changed, reaching in from the edge)")
    ax.set_xlabel("seconds")
    ax.set_ylabel("% of the view")
    ax.set_xlim(0, max(t[-1], 1e-3))
    ax.set_ylim(0, 1.3 * max(1.0, 100 * float(max(motion.max(), presence.max()))))
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=2, fontsize=7, frameon=False)


def _rgb(img: np.ndarray) -> np.ndarray:
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB) if img.ndim == 3 else img


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, pil_kwargs={"compress_level": 1})
    return buf.getvalue()


def keyframes_figure(k) -> bytes:
    """PNG: the curves with S_i and S_f marked, and the two frames (``cbr.video.Keyframes``)."""
    fig = matplotlib_figure(figsize=(9, 5.2))
    grid = fig.add_gridspec(2, 2, height_ratios=[1, 1.3])
    ax = fig.add_subplot(grid[0, :])
    _curves(ax, k.motion, k.presence, k.fps)
    for idx, name in ((k.initial, "S_i"), (k.final, "S_f")):
        ax.axvline(idx / k.fps, color="black", ls="--", lw=1)
        ax.annotate(f"{name} (frame {idx})", (idx / k.fps, ax.get_ylim()[1] * 0.9), fontsize=8,
                    xytext=(3, 0), textcoords="offset points")
    for col, (img, name) in enumerate(((k.initial_image, f"S_i: frame {k.initial}"),
                                       (k.final_image, f"S_f: frame {k.final}"))):
        a = fig.add_subplot(grid[1, col])
        a.imshow(_rgb(img))
        a.set_title(name, fontsize=9)
        a.axis("off")
    fig.tight_layout()
    return _png(fig)


def timeline_figure(seg, limit: int = 4) -> bytes:
    """PNG: the timeline of a ``cbr.video.Segmentation`` (curves, cuts, labelled spans) and, for
    up to ``limit`` spans, their S_i and S_f."""
    shown = seg.spans[:limit]
    fig = matplotlib_figure(figsize=(10, 3.2 + 1.9 * max(1, len(shown))))
    grid = fig.add_gridspec(1 + max(1, len(shown)), 2, height_ratios=[1.6] + [1] * max(1, len(shown)))
    ax = fig.add_subplot(grid[0, :])
    _curves(ax, seg.motion, seg.presence, seg.fps)
    for a, b in seg.cuts:
        ax.axvspan(a / seg.fps, b / seg.fps, color="grey", alpha=0.15, lw=0)
    top = ax.get_ylim()[1]
    for n, span in enumerate(seg.spans, 1):
        x0, x1 = span.start / seg.fps, span.end / seg.fps
        ax.annotate("", (x1, top * 0.88), (x0, top * 0.88), arrowprops={"arrowstyle": "<->", "lw": 1})
        text = "abstained" if span.abstained else (span.label or "?")
        ax.text((x0 + x1) / 2, top * 0.91, f"{n}: {text}", ha="center", fontsize=8)
    ax.set_title(f"{Path(seg.source).name}: {len(seg.spans)} skills (grey: the still scenes that cut it)",
                 fontsize=9)
    for row, span in enumerate(shown, 1):
        for col, (img, idx, name) in enumerate(((span.initial_image, span.start, "S_i"),
                                                (span.final_image, span.end, "S_f"))):
            a = fig.add_subplot(grid[row, col])
            a.imshow(_rgb(img))
            a.set_title(f"skill {row} {name}: frame {idx} ({idx / seg.fps:.1f} s)", fontsize=8)
            a.axis("off")
    fig.tight_layout()
    return _png(fig)
