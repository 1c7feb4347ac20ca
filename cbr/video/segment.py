"""A recording of several skills cut into spans, each with its own S_i and S_f, and each span
labelled by a retrieval the caller supplies (so this module needs no memory).

The cuts are rests (cbr/video/motion.py) of two kinds:

- a rest with the demonstrator **out of view** (nothing reaching in from the frame's edge
  differs from the opening scene): the demonstrator left between two skills;
- a rest with the demonstrator **in view but still** for at least ``PAUSE_SECONDS``: it waited
  between two skills without leaving. Shorter rests inside a skill (an object released and
  settling under a still hand) do not cut.

Between two consecutive cuts lies one span: S_i is the last frame of the cut before it, S_f the
first frame of the cut after it. Where the demonstrator is still in view at S_i (it waited) but
gone at S_f, what of it reaches in from the edge in S_i is replaced by S_f's pixels there (a
library's S_i never shows the demonstrator; its S_f may, so S_f is left as it is). Chosen on the
development sequences: on the 12 where the arm waits in view (34 spans) it took the label
accuracy from 68 % to 79 %; replacing S_f's too, or filling from the last scene without the
demonstrator, did worse (docs/video.md). A span in which nothing changed inside the view (the
demonstrator came and went) is dropped, unless the demonstrator is in view at one of its ends
(where it may hide what changed) and something changed between the stills around it in which
the demonstrator is out of view (it came, waited and left without changing anything: no
skill). ``PAUSE_SECONDS`` was chosen on the development seeds of
the simulated sequences only (docs/video.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import cv2
import numpy as np

from cbr.errors import InputError
from cbr.video.keyframes import ending_rest, open_recording, opening_rest
from cbr.video.motion import Motion, dilate, edge_connected
from cbr.video.reader import Recording

PAUSE_SECONDS = 1.0


@dataclass
class Span:
    """One skill of a recording: frames ``start`` (its S_i) to ``end`` (its S_f)."""

    start: int
    end: int
    present_at_start: bool
    present_at_end: bool
    change: float
    initial_image: np.ndarray = field(repr=False)
    final_image: np.ndarray = field(repr=False)
    trajectory: np.ndarray | None = field(default=None, repr=False)   # rows start..end
    label: str | None = None
    abstained: bool = False
    retrieval: Any = field(default=None, repr=False)

    def to_dict(self) -> dict:
        out = {"start": self.start, "end": self.end, "demonstrator_at_start": self.present_at_start,
               "demonstrator_at_end": self.present_at_end, "change": round(self.change, 4),
               "label": self.label, "abstained": self.abstained}
        if self.retrieval is not None:
            out["retrieval"] = self.retrieval.to_dict()
        return out


@dataclass
class Segmentation:
    """The spans of a recording with the curves they were cut from."""

    source: str
    n_frames: int
    fps: float
    motion: np.ndarray = field(repr=False)
    presence: np.ndarray = field(repr=False)
    cuts: list[tuple[int, int]]
    spans: list[Span]

    def label(self, retrieve: Callable[[np.ndarray, np.ndarray, np.ndarray | None], Any]) -> "Segmentation":
        """Label every span by ``retrieve(initial_image, final_image, trajectory)`` (a
        Retrieval: its ``label`` and ``abstained`` are read; the trajectory is the span's rows of
        the recording's action model, or None); returns self."""
        for span in self.spans:
            r = retrieve(span.initial_image, span.final_image, span.trajectory)
            span.retrieval, span.abstained = r, bool(r.abstained)
            span.label = None if r.abstained else r.label
        return self

    def to_dict(self) -> dict:
        return {"source": self.source, "n_frames": self.n_frames, "fps": self.fps,
                "cuts": [list(c) for c in self.cuts], "spans": [s.to_dict() for s in self.spans],
                "motion": [round(float(v), 4) for v in self.motion],
                "presence": [round(float(v), 4) for v in self.presence]}


def segment(source: str | Path | Recording, fps: float | None = None,
            pause_seconds: float = PAUSE_SECONDS, trajectory=None) -> Segmentation:
    """The spans of the recording at ``source``, each with its rows of ``trajectory`` (the
    action model logged while filming, one row per frame) when given; refused when it has none."""
    rec, motion, rows = open_recording(source, fps, trajectory)
    first, last = opening_rest(rec, motion), ending_rest(rec, motion)
    presence = motion.presence(motion.still(first))
    cuts = [r for r in motion.rests
            if r in (first, last) or presence[r.start] <= 0 or len(r) / rec.fps >= pause_seconds]
    away = [r for r in cuts if presence[r.start] <= 0]          # stills with the demonstrator gone
    picked = []
    for a, b in zip(cuts, cuts[1:]):
        change = motion.interior_change(a.end, b.start)
        hidden = (presence[a.end] > 0 or presence[b.start] > 0) and not _nothing_around(motion, away, a, b)
        if change > 0 or hidden:            # in view at an end, it may hide a change
            picked.append((a.end, b.start, change))
    if not picked:
        raise InputError(f"video {rec.source}: nothing changed between any two still scenes")
    images = rec.frames([i for s, e, _ in picked for i in (s, e)])
    spans = []
    for s, e, c in picked:
        initial = images[s]
        if presence[s] > 0 and presence[e] <= 0:
            initial = _without_demonstrator(motion, initial, images[e], s, e)
        spans.append(Span(s, e, bool(presence[s] > 0), bool(presence[e] > 0), c, initial, images[e],
                          None if rows is None else rows[s:e + 1]))
    return Segmentation(str(rec.source), len(rec), rec.fps, motion.motion, presence,
                        [(r.start, r.end) for r in cuts], spans)


def _nothing_around(motion: Motion, away: list, a, b) -> bool:
    """Whether nothing changed between the last still before rest ``a`` and the first after rest
    ``b`` in which the demonstrator is out of view (it came, waited, left: no skill)."""
    before = [r for r in away if r.end <= a.end]
    after = [r for r in away if r.start >= b.start]
    return bool(before and after) and motion.interior_change(before[-1].end, after[0].start) <= 0


def _without_demonstrator(motion: Motion, img: np.ndarray, final: np.ndarray, t: int, f: int) -> np.ndarray:
    """S_i (frame ``t``) with the demonstrator, still in view from the skill before, replaced by
    what S_f (frame ``f``, the demonstrator gone) shows there: the change reaching in from the
    edge between the two, 2 px wider. What it hid is unknown; this way it adds no change."""
    mask = dilate(dilate(edge_connected(motion.changed(motion.frames[t], motion.frames[f]))))
    full = cv2.resize(mask.astype(np.uint8), (img.shape[1], img.shape[0]), interpolation=cv2.INTER_NEAREST) > 0
    out = img.copy()
    out[full] = final[full]
    return out
