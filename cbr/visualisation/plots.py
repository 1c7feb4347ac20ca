"""Plots drawn with OpenCV (no plotting dependency): bar charts and confusion matrices as BGR images."""

from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np

PALETTE = [(180, 119, 31), (14, 127, 255), (44, 160, 44), (40, 39, 214), (189, 103, 148),
           (75, 86, 140), (194, 119, 227), (127, 127, 127)]
FONT = cv2.FONT_HERSHEY_SIMPLEX


def text(img: np.ndarray, s: str, org: tuple[int, int], scale: float = 0.45, colour=(30, 30, 30),
         thick: int = 1, anchor: str = "left") -> None:
    (w, h), _ = cv2.getTextSize(s, FONT, scale, thick)
    x, y = org
    if anchor == "centre":
        x -= w // 2
    elif anchor == "right":
        x -= w
    cv2.putText(img, s, (int(x), int(y)), FONT, scale, colour, thick, cv2.LINE_AA)


def bar_chart(title: str, groups: Sequence[str], series: Sequence[str], values: np.ndarray,
              intervals: np.ndarray | None = None, vmax: float = 1.0, percent: bool = True,
              width: int = 900, height: int = 420) -> np.ndarray:
    """Grouped bars: ``values[g, s]``; optional ``intervals[g, s] = (lo, hi)`` error bars."""
    values = np.asarray(values, dtype=float)
    img = np.full((height, width, 3), 255, np.uint8)
    left, right, top, bottom = 60, 20, 40, 80
    text(img, title, (width // 2, 24), 0.6, anchor="centre", thick=1)
    ph, pw = height - top - bottom, width - left - right
    for k in range(6):
        y = top + ph - int(ph * k / 5)
        cv2.line(img, (left, y), (width - right, y), (225, 225, 225), 1)
        v = vmax * k / 5
        text(img, f"{100 * v:.0f}%" if percent else f"{v:.2g}", (left - 6, y + 4), 0.4, anchor="right")
    ng, ns = max(1, len(groups)), max(1, len(series))
    gw = pw / ng
    bw = gw * 0.8 / ns
    for g, gname in enumerate(groups):
        x0 = left + g * gw + gw * 0.1
        for s in range(len(series)):
            v = float(np.clip(values[g, s] / vmax if vmax else 0, 0, 1))
            x1, x2 = int(x0 + s * bw), int(x0 + (s + 1) * bw - 2)
            y = top + ph - int(ph * v)
            cv2.rectangle(img, (x1, y), (x2, top + ph), PALETTE[s % len(PALETTE)], -1)
            if intervals is not None:
                lo, hi = (float(np.clip(u / vmax, 0, 1)) for u in intervals[g, s])
                xc = (x1 + x2) // 2
                cv2.line(img, (xc, top + ph - int(ph * lo)), (xc, top + ph - int(ph * hi)), (40, 40, 40), 1)
            label = f"{100 * values[g, s]:.0f}" if percent else f"{values[g, s]:.2g}"
            text(img, label, ((x1 + x2) // 2, y - 4), 0.35, anchor="centre")
        text(img, gname, (int(left + g * gw + gw / 2), top + ph + 18), 0.45, anchor="centre")
    x = left
    for s, sname in enumerate(series):  # legend
        cv2.rectangle(img, (x, height - 30), (x + 14, height - 16), PALETTE[s % len(PALETTE)], -1)
        text(img, sname, (x + 18, height - 18), 0.42)
        x += 30 + cv2.getTextSize(sname, FONT, 0.42, 1)[0][0]
    return img


def confusion_image(title: str, labels: Sequence[str], matrix: np.ndarray, cell: int = 64) -> np.ndarray:
    """Rows: true label; columns: retrieved label; cells shaded by row share, with counts."""
    n = len(labels)
    pad_l, pad_t = 130, 60
    img = np.full((pad_t + n * cell + 20, pad_l + n * cell + 20, 3), 255, np.uint8)
    text(img, title, (img.shape[1] // 2, 20), 0.5, anchor="centre")
    text(img, "retrieved", (pad_l + n * cell // 2, 42), 0.4, anchor="centre", colour=(90, 90, 90))
    rows = matrix.sum(axis=1, keepdims=True)
    share = np.divide(matrix, rows, out=np.zeros_like(matrix, dtype=float), where=rows > 0)
    for i in range(n):
        text(img, labels[i][:16], (pad_l - 6, pad_t + i * cell + cell // 2 + 4), 0.4, anchor="right")
        for j in range(n):
            v = share[i, j]
            base = np.array((60, 160, 60) if i == j else (60, 60, 200), float)
            colour = tuple(int(c) for c in 255 - v * (255 - base))
            p1 = (pad_l + j * cell, pad_t + i * cell)
            cv2.rectangle(img, p1, (p1[0] + cell - 2, p1[1] + cell - 2), colour, -1)
            text(img, str(int(matrix[i, j])), (p1[0] + cell // 2, p1[1] + cell // 2 + 5), 0.5,
                 anchor="centre", colour=(255, 255, 255) if v > 0.6 else (30, 30, 30))
    for j in range(n):
        text(img, labels[j][:8], (pad_l + j * cell + cell // 2, pad_t + n * cell + 14), 0.33, anchor="centre")
    return img
