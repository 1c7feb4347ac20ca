"""Charts drawn with matplotlib (the viz extra) on their own Agg canvas, returned as BGR images
so they are ``Figure``s like the strategies' own: accuracy with Wilson intervals, confusion
matrices (scikit-learn's ``ConfusionMatrixDisplay``), and what decided a retrieval (each
strategy's part of the overall score).
"""

from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np

from cbr.visualisation._optional import confusion_display, matplotlib_figure


def to_bgr(fig, dpi: int = 110, pad: float = 0.15) -> np.ndarray:
    """The figure as a BGR image, cropped to what was drawn plus ``pad`` inches of white.

    Drawn once on its Agg canvas and read from its pixel buffer: a PNG written with
    ``bbox_inches="tight"`` draws the figure twice and encodes and decodes it, three times the
    work for the same picture. The charts here lay themselves out (``layout="constrained"``),
    so nothing they draw falls outside the figure to be cut off."""
    fig.set_dpi(dpi)
    fig.set_facecolor("white")
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba())
    ink = np.nonzero((rgba[..., :3] < 250).any(axis=2))
    if len(ink[0]):
        p = int(round(pad * dpi))
        top, bottom = max(int(ink[0].min()) - p, 0), min(int(ink[0].max()) + p + 1, rgba.shape[0])
        left, right = max(int(ink[1].min()) - p, 0), min(int(ink[1].max()) + p + 1, rgba.shape[1])
        rgba = rgba[top:bottom, left:right]
    return cv2.cvtColor(np.ascontiguousarray(rgba), cv2.COLOR_RGBA2BGR)


def accuracy_chart(title: str, protocols: Sequence[str], names: Sequence[str], accuracy: np.ndarray,
                   intervals: np.ndarray) -> np.ndarray:
    """Grouped bars of top-1 accuracy, ``accuracy[p, s]`` in [0, 1], with Wilson error bars
    ``intervals[p, s] = (lo, hi)``; one group per protocol (its name may carry a count)."""
    acc = 100 * np.asarray(accuracy, dtype=float)
    ci = 100 * np.asarray(intervals, dtype=float)
    n_p, n_s = acc.shape
    fig = matplotlib_figure(figsize=(max(6.0, 1.0 + 0.32 * n_p * n_s + 0.5 * n_p), 4.2), layout="constrained")
    ax = fig.add_subplot()
    x = np.arange(n_p)
    width = 0.8 / n_s
    for j, name in enumerate(names):
        err = np.vstack([acc[:, j] - ci[:, j, 0], ci[:, j, 1] - acc[:, j]])
        bars = ax.bar(x + (j - (n_s - 1) / 2) * width, acc[:, j], width * 0.95, yerr=err, capsize=2,
                      label=name, color=f"C{j}", error_kw={"elinewidth": 0.8, "ecolor": "0.2"})
        ax.bar_label(bars, labels=[f"{v:.0f}" for v in acc[:, j]], label_type="center",
                     fontsize=7, color="white")
    ax.set_xticks(x, list(protocols))
    ax.set_ylim(0, 105)
    ax.set_ylabel("top-1 accuracy (%)")
    ax.yaxis.grid(True, alpha=0.3)
    ax.set_axisbelow(True)
    ax.set_title(title)
    fig.legend(ncol=min(n_s, 5), loc="outside lower center", frameon=False, fontsize=8)
    return to_bgr(fig)


def confusion_chart(title: str, labels: Sequence[str], matrix: np.ndarray) -> np.ndarray:
    """Rows: the target's label; columns: the retrieved case's label; counts in the cells."""
    n = len(labels)
    longest = max((len(s) for s in labels), default=1)
    fig = matplotlib_figure(figsize=(1.6 + 0.75 * n + 0.05 * longest, 1.3 + 0.7 * n + 0.04 * longest))
    ax = fig.add_subplot()
    display = confusion_display()(confusion_matrix=np.asarray(matrix, dtype=int),
                                  display_labels=list(labels))
    display.plot(ax=ax, cmap="Blues", colorbar=False, values_format="d")
    for t in ax.get_xticklabels():
        t.set_rotation(30)
        t.set_horizontalalignment("right")
        t.set_rotation_mode("anchor")
    ax.set_xlabel("retrieved case's label")
    ax.set_ylabel("target's label")
    ax.set_title(title, fontsize=10)
    return to_bgr(fig)


def contributions_chart(title: str, rows: Sequence[str], names: Sequence[str], parts: np.ndarray,
                        weights: Sequence[float], xlabel: str, highlight: int | None = None) -> np.ndarray:
    """One stacked horizontal bar per candidate (``rows``, best first): segment ``parts[r, s]``
    is strategy ``s``'s part of the candidate's overall score, whose value ends the bar.
    Negative parts (z-scores) stack left of zero. Row ``highlight`` is labelled in bold."""
    parts = np.asarray(parts, dtype=float).reshape(len(rows), len(names))
    pos, neg = np.clip(parts, 0, None), np.clip(parts, None, 0)
    left = np.where(parts >= 0, np.cumsum(pos, axis=1) - pos, np.cumsum(neg, axis=1) - neg)
    totals = parts.sum(axis=1)
    fig = matplotlib_figure(figsize=(8.0, 1.9 + 0.5 * len(rows)), layout="constrained")
    ax = fig.add_subplot()
    y = np.arange(len(rows))
    for j, name in enumerate(names):
        ax.barh(y, parts[:, j], left=left[:, j], height=0.6, color=f"C{j}",
                label=f"{name} (weight {weights[j]:.3g})")
    span = max(float(pos.sum(axis=1).max(initial=0)) - float(neg.sum(axis=1).min(initial=0)), 1e-9)
    for r, total in enumerate(totals):
        ax.text(float(pos[r].sum()) + 0.01 * span, r, f"{total:.3f}", va="center", fontsize=8)
    ax.set_xlim(min(0.0, float(neg.sum(axis=1).min(initial=0))) - 0.02 * span,
                float(pos.sum(axis=1).max(initial=0)) + 0.14 * span)
    ax.set_yticks(y, list(rows))
    if highlight is not None:
        ax.get_yticklabels()[highlight].set_fontweight("bold")
    ax.invert_yaxis()
    ax.axvline(0, color="0.3", linewidth=0.8)
    ax.xaxis.grid(True, alpha=0.3)
    ax.set_axisbelow(True)
    ax.set_xlabel(xlabel)
    ax.set_title(title, fontsize=10)
    fig.legend(ncol=min(len(names), 3), loc="outside lower center", frameon=False, fontsize=8)
    return to_bgr(fig)
