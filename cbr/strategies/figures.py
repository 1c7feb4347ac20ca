"""Pure OpenCV drawing functions from arrays to arrays, for the strategies' explanation figures.

Each strategy draws its own figures next to the code whose internals they show; these are the
pieces they share: a BGR copy at the working size, matched points joined (``cv2.drawMatches``),
arrows (``cv2.arrowedLine``), a title banner, a paragraph wrapped over several lines (the
sentence saying why a case ranked where it did), a notice over an empty panel, a tint by a
per-pixel share, rows of labelled bars, panels side by side and stacked.

>>> img = as_bgr(np.zeros((90, 150), np.uint8), (300, 180))
>>> img.shape
(180, 300, 3)
>>> banner(img, "short").shape[0], banner(img, "a title far too long for one line " * 2).shape[0]
(202, 218)
"""

from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np

from cbr.case import to_working_size

PALETTE = [(180, 119, 31), (14, 127, 255), (44, 160, 44), (40, 39, 214), (189, 103, 148),
           (75, 86, 140), (194, 119, 227), (127, 127, 127)]
FONT = cv2.FONT_HERSHEY_SIMPLEX


def text(img: np.ndarray, s: str, org: tuple[int, int], scale: float = 0.45, colour=(30, 30, 30),
         thick: int = 1, anchor: str = "left") -> None:
    """``cv2.putText`` anchored left, centre or right of ``org``."""
    (w, _), _ = cv2.getTextSize(s, FONT, scale, thick)
    x, y = org
    if anchor == "centre":
        x -= w // 2
    elif anchor == "right":
        x -= w
    cv2.putText(img, s, (int(x), int(y)), FONT, scale, colour, thick, cv2.LINE_AA)


def as_bgr(img: np.ndarray, size: Sequence[int]) -> np.ndarray:
    """A BGR copy of ``img`` at ``size`` (width, height)."""
    img = to_working_size(img, (int(size[0]), int(size[1])))
    return cv2.cvtColor(img, cv2.COLOR_GRAY2BGR) if img.ndim == 2 else img.copy()


def banner(img: np.ndarray, title: str) -> np.ndarray:
    """``img`` under a white strip carrying ``title``: on one line when it fits (shrunk down to
    0.36 of the font if need be), else on two lines split at a space, so no title is cut."""
    room = img.shape[1] - 12
    scale = 0.45
    width = cv2.getTextSize(title, FONT, scale, 1)[0][0]
    lines = [title]
    if width > room:
        scale = max(0.36, 0.45 * room / width)
        if cv2.getTextSize(title, FONT, scale, 1)[0][0] > room and " " in title:
            spaces = [i for i, ch in enumerate(title) if ch == " "]
            cut = min(spaces, key=lambda i: abs(i - len(title) / 2))
            lines = [title[:cut], title[cut + 1:]]
            widest = max(cv2.getTextSize(t, FONT, 0.45, 1)[0][0] for t in lines)
            scale = max(0.3, min(0.45, 0.45 * room / widest))
    strip = 6 + 16 * len(lines)
    out = np.full((img.shape[0] + strip, img.shape[1], 3), 255, np.uint8)
    out[strip:] = img
    for k, line in enumerate(lines):
        text(out, line, (6, 16 + 16 * k), scale)
    return out


def wrap(s: str, width: int, scale: float = 0.42) -> list[str]:
    """``s`` split at spaces into lines no wider than ``width`` px (a longer word stays whole)."""
    lines: list[str] = []
    for word in s.split():
        trial = f"{lines[-1]} {word}" if lines else word
        if lines and cv2.getTextSize(trial, FONT, scale, 1)[0][0] <= width:
            lines[-1] = trial
        else:
            lines.append(word)
    return lines


def paragraph(img: np.ndarray, s: str, scale: float = 0.42, colour=(90, 40, 0), above: bool = True) -> np.ndarray:
    """``img`` with ``s`` wrapped on a white strip above (or below) it; nothing is cut."""
    lines = wrap(s, img.shape[1] - 12, scale)
    step = int(round(34 * scale))
    strip = np.full((8 + step * len(lines), img.shape[1], 3), 255, np.uint8)
    for k, line in enumerate(lines):
        text(strip, line, (6, 4 + step * (k + 1) - 3), scale, colour)
    return np.vstack([strip, img] if above else [img, strip])


def tint(img: np.ndarray, share: np.ndarray, top: float, colour=(60, 170, 0)) -> np.ndarray:
    """``img`` greyed, then blended towards ``colour`` by ``share / top`` (per pixel, in [0, 1]
    after clipping): where a block's features are found on the other side."""
    grey = cv2.cvtColor(cv2.cvtColor(img, cv2.COLOR_BGR2GRAY), cv2.COLOR_GRAY2BGR).astype(np.float32)
    a = (0.75 * np.clip(share / max(top, 1e-9), 0, 1))[..., None]
    return ((1 - a) * (0.6 * grey + 90) + a * np.array(colour, np.float32)).clip(0, 255).astype(np.uint8)


def bar_rows(width: int, rows: Sequence[tuple[str, float, str]], top: float, title: str,
             colour=(180, 119, 31)) -> np.ndarray:
    """A white strip of ``width`` px: ``title``, then per row a label, a bar of ``value / top``
    of the room left and a note after it."""
    h = 26 + 17 * len(rows)
    out = np.full((h, width, 3), 255, np.uint8)
    text(out, title, (6, 16), 0.42)
    label_w = max([cv2.getTextSize(r[0], FONT, 0.38, 1)[0][0] for r in rows] + [0]) + 12
    room = max(20, (width - label_w - 6) // 3)
    for k, (label, value, note) in enumerate(rows):
        y = 26 + 17 * k
        text(out, label, (6, y + 11), 0.38)
        end = label_w + int(round(room * min(1.0, max(0.0, value / max(top, 1e-12)))))
        cv2.rectangle(out, (label_w, y + 2), (max(end, label_w + 1), y + 13), colour, -1)
        text(out, note, (label_w + room + 6, y + 11), 0.36, (60, 60, 60))
    return out


def stacked(*panels: np.ndarray, gap: int = 6) -> np.ndarray:
    """Panels one above the other, padded to the widest with white on the right."""
    w = max(p.shape[1] for p in panels)
    out = []
    for k, p in enumerate(panels):
        if k:
            out.append(np.full((gap, w, 3), 255, np.uint8))
        out.append(np.hstack([p, np.full((p.shape[0], w - p.shape[1], 3), 255, np.uint8)]))
    return np.vstack(out)


def notice(img: np.ndarray, s: str) -> None:
    """Write ``s`` across the middle of ``img`` (an empty panel says why it is empty)."""
    cv2.rectangle(img, (0, img.shape[0] // 2 - 16), (img.shape[1], img.shape[0] // 2 + 10),
                  (255, 255, 255), -1)
    text(img, s, (img.shape[1] // 2, img.shape[0] // 2), 0.5, (0, 0, 200), anchor="centre")


def draw_matches(a: np.ndarray, b: np.ndarray, pa: np.ndarray, pb: np.ndarray, title: str,
                 empty_note: str | None = None) -> np.ndarray:
    """Two images side by side, matched points ``pa[i] <-> pb[i]`` joined (``cv2.drawMatches``)."""
    ka = [cv2.KeyPoint(float(x), float(y), 6) for x, y in pa]
    kb = [cv2.KeyPoint(float(x), float(y), 6) for x, y in pb]
    matches = [cv2.DMatch(i, i, 0.0) for i in range(len(ka))]
    canvas = cv2.drawMatches(a, ka, b, kb, matches, None, matchColor=(-1, -1, -1, -1),
                             flags=cv2.DrawMatchesFlags_NOT_DRAW_SINGLE_POINTS)
    if empty_note:
        notice(canvas, empty_note)
    return banner(canvas, title)


def draw_arrows(img: np.ndarray, src: np.ndarray, dst: np.ndarray, colours: Sequence[tuple],
                title: str | None, empty_note: str | None = None, thickness: int = 1) -> np.ndarray:
    """Arrows ``src[i] -> dst[i]`` over ``img``; a dot where a point stays put; under a title
    banner unless ``title`` is None."""
    canvas = img.copy()
    for p, q, c in zip(src, dst, colours):
        p1 = (int(round(p[0])), int(round(p[1])))
        p2 = (int(round(q[0])), int(round(q[1])))
        if p1 == p2:
            cv2.circle(canvas, p1, 2, c, -1, cv2.LINE_AA)
        else:
            cv2.arrowedLine(canvas, p1, p2, c, thickness, cv2.LINE_AA, tipLength=0.15)
    if empty_note:
        notice(canvas, empty_note)
    return canvas if title is None else banner(canvas, title)


def side_by_side(*panels: np.ndarray, gap: int = 10) -> np.ndarray:
    """Panels in a row, padded to the tallest with white above (so images under titles of one
    and of two lines stay level)."""
    h = max(p.shape[0] for p in panels)
    padded = [np.vstack([np.full((h - p.shape[0], p.shape[1], 3), 255, np.uint8), p]) for p in panels]
    out = [padded[0]]
    for p in padded[1:]:
        out += [np.full((h, gap, 3), 255, np.uint8), p]
    return np.hstack(out)
