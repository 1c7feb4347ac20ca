"""S_i and S_f of one demonstration from its recording, with the reasons, or a one-line refusal.

- **S_i** is the last frame of the still opening: the recording must begin with a rest (at
  least ``MIN_REST`` frames in which nothing moved, cbr/video/motion.py), and the frame just
  before the first motion is the scene before the demonstrator changed anything.
- **S_f** is the first frame of the still ending in which the demonstrator is gone: the
  recording must end with a rest, and in it nothing connected to the frame's edge may differ
  from the opening scene (the demonstrator came from outside the view and left).
- **Something changed**: S_f must differ from S_i inside the view.
- **The action model**, when the robot logged one while filming (``trajectory``: one row per
  frame, x, y in the frames' pixels, then whatever columns it logs, as a library's
  trajectories), is cut to the rows of S_i to S_f: the demonstration's own. A log of another
  length is refused: rows cannot be matched to frames without times.

Nothing here is tuned to a dataset: the thresholds are the recording's own noise (motion.py);
a rest is ``MIN_REST`` frames, the smallest run in which "nothing moves" can be seen twice.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cbr.errors import InputError
from cbr.video.motion import Motion, Rest, analyse
from cbr.video.reader import Recording, read_recording

MIN_FRAMES = 7


@dataclass
class Keyframes:
    """The chosen frames of a recording and why: indices, curves, a sentence."""

    initial: int
    final: int
    n_frames: int
    fps: float
    motion: np.ndarray = field(repr=False)
    presence: np.ndarray = field(repr=False)
    change: float
    reason: str
    initial_image: np.ndarray = field(repr=False)
    final_image: np.ndarray = field(repr=False)
    trajectory: np.ndarray | None = field(default=None, repr=False)   # rows initial..final

    def summary(self) -> dict:
        """The choice as JSON without the curves: the indices, their times, the change, the reason."""
        return {"initial": self.initial, "final": self.final, "n_frames": self.n_frames,
                "fps": self.fps, "initial_seconds": round(self.initial / self.fps, 3),
                "final_seconds": round(self.final / self.fps, 3), "change": round(self.change, 4),
                "reason": self.reason}

    def to_dict(self) -> dict:
        """The choice as JSON: ``summary`` and the curves."""
        return {**self.summary(), "motion": [round(float(v), 4) for v in self.motion],
                "presence": [round(float(v), 4) for v in self.presence]}


def per_frame(trajectory, rec: Recording) -> np.ndarray | None:
    """``trajectory`` (None, or an action model of one row per frame of ``rec``) as a float
    array; refused in one line when it is not one."""
    if trajectory is None:
        return None
    if isinstance(trajectory, (str, bytes, Path)):
        raise InputError(f"video {rec.source}: its action model must be rows (an N x k array), not a "
                         f"{type(trajectory).__name__}: read a CSV with cbr.library.read_trajectory")
    try:
        arr = np.asarray(trajectory, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"video {rec.source}: its action model must be rows of numbers (an N x k "
                         "array)") from None
    if arr.ndim != 2 or arr.shape[1] < 2:
        raise InputError(f"video {rec.source}: its action model must be rows of x, y[, ...], not an "
                         f"array of shape {arr.shape}")
    if not np.isfinite(arr).all():
        raise InputError(f"video {rec.source}: its action model holds NaN or infinite values")
    if len(arr) != len(rec):
        raise InputError(f"video {rec.source}: its action model has {len(arr)} rows and the recording "
                         f"{len(rec)} frames; give one row per frame")
    return arr


def open_recording(source: str | Path | Recording, fps: float | None = None,
                   trajectory=None) -> tuple[Recording, Motion, np.ndarray | None]:
    """The recording (read when a path), its motion analysis and its action model (one row
    per frame, or None), refused when too short, still throughout, or the rows are not the
    frames."""
    rec = source if isinstance(source, Recording) else read_recording(source, fps)
    rows = per_frame(trajectory, rec)
    if len(rec) < MIN_FRAMES:
        raise InputError(f"video {rec.source}: too short ({len(rec)} frames; a demonstration needs "
                         f"at least {MIN_FRAMES}: a still scene, the action, a still scene)")
    motion = analyse(rec.small)
    if not motion.motion.any():
        raise InputError(f"video {rec.source}: nothing changed (no motion in {len(rec)} frames)")
    return rec, motion, rows


def find_keyframes(source: str | Path | Recording, fps: float | None = None,
                   trajectory=None) -> Keyframes:
    """S_i and S_f of the recording at ``source`` (a video file or a folder of frames), with
    ``trajectory`` (one row per frame) cut to theirs."""
    rec, motion, rows = open_recording(source, fps, trajectory)
    first, last = opening_rest(rec, motion), ending_rest(rec, motion)
    presence = motion.presence(motion.still(first))
    if presence[last.start] > 0:
        raise InputError(f"video {rec.source}: the demonstrator never left, or was in view at the start "
                         f"(at the end, frames {last.start}-{last.end}, {presence[last.start]:.1%} of the view "
                         "reaching in from its edge differs from the opening scene; a recording must begin "
                         "and end with the demonstrator out of view)")
    i, f = first.end, last.start
    change = motion.interior_change(i, f)
    if change <= 0:
        raise InputError(f"video {rec.source}: nothing changed (the scene at the end, frame {f}, is "
                         f"the scene at the start, frame {i})")
    images = rec.frames([i, f])
    reason = (f"S_i = frame {i} ({i / rec.fps:.1f} s), the last of the still opening (frames 0-{i}) "
              f"before the first motion; S_f = frame {f} ({f / rec.fps:.1f} s), the first of the still "
              f"ending (frames {f}-{last.end}) with nothing reaching in from the edge; "
              f"{change:.1%} of the view changed between them")
    return Keyframes(i, f, len(rec), rec.fps, motion.motion, presence, change, reason,
                     images[i], images[f], None if rows is None else rows[i:f + 1])


def opening_rest(rec: Recording, motion: Motion) -> Rest:
    if not motion.rests or motion.rests[0].start != 0:
        raise InputError(f"video {rec.source}: no still scene at the start (it moves within its first "
                         f"frames), so there is no S_i before the demonstrator acts")
    return motion.rests[0]


def ending_rest(rec: Recording, motion: Motion) -> Rest:
    last = motion.rests[-1] if motion.rests else None
    if last is None or last.end != len(rec) - 1 or last.start == 0:
        raise InputError(f"video {rec.source}: the scene never settles (it still moves within its last "
                         f"frames), so there is no S_f")
    return last
