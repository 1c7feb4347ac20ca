"""The contact sheet of a generated library: one row per chosen demonstration, a label column
beside its initial and final state, a header naming the states. Pure image assembly (OpenCV);
each generator chooses the rows and their label lines."""

from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np

from cbr.case import Case

FONT = cv2.FONT_HERSHEY_SIMPLEX


def _text(img: np.ndarray, s: str, org: tuple[int, int], scale: float, colour=(30, 30, 30),
          centre: bool = False) -> None:
    x = org[0] - cv2.getTextSize(s, FONT, scale, 1)[0][0] // 2 if centre else org[0]
    cv2.putText(img, s, (x, org[1]), FONT, scale, colour, 1, cv2.LINE_AA)


def first_of_each(cases: Sequence[Case], skills: Sequence[str], kinds: Sequence[str], kind_field: str,
                  group: str, **metadata) -> list[Case]:
    """Per skill and object kind (the metadata field ``kind_field``), in that order, the first
    case of ``group`` whose metadata hold ``metadata``; combinations with none are left out."""
    out = []
    for skill in skills:
        for kind in kinds:
            pick = [c for c in cases if c.label == skill and c.group == group
                    and c.metadata.get(kind_field) == kind
                    and all(c.metadata.get(k) == v for k, v in metadata.items())]
            out.extend(pick[:1])
    return out


def contact_sheet(rows: Sequence[tuple[Case, Sequence[str]]], label_width: int) -> np.ndarray:
    """``rows``: (demonstration, label lines); the first line is the title, the others grey.
    Every state image must have one size (the generator's)."""
    if not rows:
        raise ValueError("a contact sheet needs at least one row")
    h, w = rows[0][0].initial.image.shape[:2]
    gap = 4
    out = []
    for case, lines in rows:
        label = np.full((h, label_width, 3), 255, np.uint8)
        top = h // 2 - 11 * (len(lines) - 1)
        for k, line in enumerate(lines):
            _text(label, line, (6, top + 22 * k), 0.45 if k == 0 else 0.42,
                  (30, 30, 30) if k == 0 else (90, 90, 90))
        row = np.hstack([label, case.initial.image, np.full((h, gap, 3), 255, np.uint8), case.final.image])
        out.append(np.vstack([row, np.full((gap, row.shape[1], 3), 255, np.uint8)]))
    head = np.full((24, out[0].shape[1], 3), 255, np.uint8)
    _text(head, "initial state S_i", (label_width + w // 2, 17), 0.5, centre=True)
    _text(head, "final state S_f", (label_width + gap + w + w // 2, 17), 0.5, centre=True)
    return np.vstack([head] + out)
