"""Reading a recording, bounded: a video file OpenCV decodes, or a folder of frame images.

Every limit is checked while reading, before the next frame is kept: the file's size
(``MAX_VIDEO_BYTES``), the number of frames (``$VCBR_MAX_VIDEO_FRAMES``, default 3000), the
duration (``$VCBR_MAX_VIDEO_SECONDS``, default 600 s) and a frame's pixels (the image limit).
Only a small copy of each frame (``ANALYSIS_WIDTH`` px wide) is held for the motion analysis;
the full-size frames the keyframes need are decoded again by a second pass (``frames``), so a
long recording never sits in memory at full size.
"""

from __future__ import annotations

import os
import re
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, Sequence

# FFmpeg's own log lines (a corrupt or truncated file) would come before the one-line refusal
# on stderr and in a server's log: quiet unless the user set a level (read at its first use)
os.environ.setdefault("OPENCV_FFMPEG_LOGLEVEL", "-8")

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from cbr.errors import ConfigError, InputError  # noqa: E402
from cbr.files import file_kind, image_size, read_file  # noqa: E402


def _env_limit(name: str, default: float, cast: type) -> tuple[float, str]:
    """A positive limit from ``$name`` (the default when unset), and the error to raise at use
    when it is set to something else (not at import: every command would fail)."""
    raw = os.environ.get(name, "").strip()
    if not raw:
        return default, ""
    try:
        value = cast(raw)
    except ValueError:
        value = -1
    if not value > 0 or value != value or value == float("inf"):
        return default, f"${name} must be a positive {'integer' if cast is int else 'number'}, not {raw!r}"
    return value, ""


MAX_VIDEO_BYTES = 512 << 20
MAX_FRAMES, _FRAMES_ERROR = _env_limit("VCBR_MAX_VIDEO_FRAMES", 3000, int)
MAX_SECONDS, _SECONDS_ERROR = _env_limit("VCBR_MAX_VIDEO_SECONDS", 600.0, float)
MAX_FRAME_PIXELS, _PIXELS_ERROR = _env_limit("VCBR_MAX_IMAGE_PIXELS", 40_000_000, int)
MAX_FRAME_BYTES = 64 << 20
ANALYSIS_WIDTH = 160
FOLDER_FPS = 10.0
FRAME_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".webp", ".tif", ".tiff", ".ppm", ".pgm", ".gif")


@dataclass(frozen=True)
class Bounds:
    """What a recording may hold: frames, seconds, pixels a frame (the defaults: the module's
    limits, read from the environment when the module is imported)."""

    frames: int = 0
    seconds: float = 0.0
    pixels: int = 0

    def resolved(self) -> "Bounds":
        return Bounds(self.frames or MAX_FRAMES, self.seconds or MAX_SECONDS, self.pixels or MAX_FRAME_PIXELS)


@dataclass
class Recording:
    """A recording's small frames (T x h x w x 3 uint8), its rate and where it came from."""

    source: Path
    fps: float
    small: np.ndarray
    size: tuple[int, int]              # full frame width, height
    bounds: Bounds = Bounds()

    def __len__(self) -> int:
        return len(self.small)

    @property
    def seconds(self) -> float:
        return len(self) / self.fps

    def frames(self, indices: Sequence[int]) -> dict[int, np.ndarray]:
        """The full-size BGR frames at ``indices``, decoded again (one pass over the file)."""
        wanted = sorted({int(i) for i in indices})
        out: dict[int, np.ndarray] = {}
        for i, frame in enumerate(_decode(self.source, self.fps, self.bounds)):
            if i in wanted:
                out[i] = frame
                if len(out) == len(wanted):
                    break
        missing = [i for i in wanted if i not in out]
        if missing:
            raise InputError(f"video {self.source}: frame {missing[0]} could not be read again")
        return out


def read_recording(path: str | Path, fps: float | None = None, bounds: Bounds | None = None) -> Recording:
    """The recording at ``path`` (a video file, or a folder of frames in name order played at
    ``fps``, default 10), refused with one line when it is missing, unreadable or larger than
    ``bounds`` (default: the module's limits)."""
    for error in (_FRAMES_ERROR, _SECONDS_ERROR, _PIXELS_ERROR):
        if error:
            raise ConfigError(error)
    if not str(path).strip():
        raise InputError("video not found: an empty path")
    path = Path(path)
    bounds = (bounds or Bounds()).resolved()
    if not os.path.lexists(path):
        raise InputError(f"video not found: {path}")
    if fps is not None and not 0.1 <= float(fps) <= 1000:
        raise InputError(f"video {path}: fps must be 0.1..1000, not {fps}")
    try:
        st = os.stat(path)
    except OSError as exc:          # a symlink loop, a dangling link, no permission
        raise InputError(f"video {path}: {exc.strerror or exc}") from None
    if stat.S_ISDIR(st.st_mode):
        rate = float(fps or FOLDER_FPS)
    elif not stat.S_ISREG(st.st_mode):
        raise InputError(f"video {path}: not a regular file or a folder ({file_kind(st.st_mode)})")
    elif st.st_size > MAX_VIDEO_BYTES:
        raise InputError(f"video {path}: {st.st_size} bytes, more than the limit of {MAX_VIDEO_BYTES}")
    elif fps is not None:
        raise InputError(f"video {path}: a video file plays at its own rate ({_file_rate(path):g} fps); "
                         "fps is for a folder of frames")
    else:
        rate = _file_rate(path)
    small, size = [], None
    for frame in _decode(path, rate, bounds):
        if size is None:
            size = (frame.shape[1], frame.shape[0])
        elif (frame.shape[1], frame.shape[0]) != size:
            raise InputError(f"video {path}: frame {len(small)} is {frame.shape[1]} x {frame.shape[0]} px, "
                             f"the first was {size[0]} x {size[1]}")
        small.append(shrink(frame))
    if not small:
        raise InputError(f"video {path}: no frame could be read (not a video OpenCV decodes, or empty)")
    return Recording(path, rate, np.stack(small), size, bounds)


def shrink(frame: np.ndarray) -> np.ndarray:
    """A frame at the analysis width (aspect kept), 3 channels."""
    if frame.ndim == 2:
        frame = cv2.cvtColor(frame, cv2.COLOR_GRAY2BGR)
    h, w = frame.shape[:2]
    if w <= ANALYSIS_WIDTH:
        return frame
    return cv2.resize(frame, (ANALYSIS_WIDTH, max(1, round(h * ANALYSIS_WIDTH / w))),
                      interpolation=cv2.INTER_AREA)


def _file_rate(path: Path) -> float:
    cap = cv2.VideoCapture(str(path))
    try:
        rate = float(cap.get(cv2.CAP_PROP_FPS) or 0.0) if cap.isOpened() else 0.0
    finally:
        cap.release()
    if 0 < rate < 0.1:       # a slow time-lapse: its own rate, so its length is bounded as it is
        return rate
    return rate if 0.1 <= rate <= 1000 else FOLDER_FPS


def _decode(path: Path, fps: float, bounds: Bounds) -> Iterator[np.ndarray]:
    """Every frame of ``path`` in order (BGR), within ``bounds``."""
    b = bounds.resolved()
    frames = _folder_frames(path, b) if path.is_dir() else _file_frames(path, b)
    for n, frame in enumerate(frames):
        if n >= b.frames:
            raise InputError(f"video {path}: more than {b.frames} frames (VCBR_MAX_VIDEO_FRAMES)")
        if (n + 1) / fps > b.seconds:
            raise InputError(f"video {path}: longer than {b.seconds:g} s (VCBR_MAX_VIDEO_SECONDS)")
        if frame.shape[0] * frame.shape[1] > b.pixels:
            raise InputError(f"video {path}: frames of {frame.shape[1]} x {frame.shape[0]} px, more than "
                             f"{b.pixels} pixels")
        if min(frame.shape[:2]) < 16:
            raise InputError(f"video {path}: frames of {frame.shape[1]} x {frame.shape[0]} px are too small")
        yield frame


def _file_frames(path: Path, b: Bounds) -> Iterator[np.ndarray]:
    cap = cv2.VideoCapture(str(path))
    try:
        if not cap.isOpened():
            raise InputError(f"video {path}: not a video OpenCV can read")
        w, h = cap.get(cv2.CAP_PROP_FRAME_WIDTH), cap.get(cv2.CAP_PROP_FRAME_HEIGHT)
        if w * h > b.pixels:               # refused before a frame is decoded
            raise InputError(f"video {path}: frames of {int(w)} x {int(h)} px, more than "
                             f"{b.pixels} pixels")
        while True:
            good, frame = cap.read()
            if not good:
                return
            yield frame
    finally:
        cap.release()


def frame_order(name: str) -> tuple:
    """A frame file's place in its folder: its name with each run of digits read as a number, so
    that frame2.png comes before frame10.png whether or not the numbers are padded."""
    return tuple((0, int(part)) if part.isdigit() else (1, part) for part in re.split(r"(\d+)", name) if part)


def _folder_frames(path: Path, b: Bounds) -> Iterator[np.ndarray]:
    # hidden files (a macOS ._frame3.png beside frame3.png) are not frames
    names = sorted((p for p in path.iterdir() if p.suffix.lower() in FRAME_SUFFIXES
                    and not p.name.startswith(".")), key=lambda p: (frame_order(p.name), p.name))
    if len(names) > b.frames:
        raise InputError(f"video {path}: more than {b.frames} frames (VCBR_MAX_VIDEO_FRAMES)")
    for a, c in zip(names, names[1:]):
        if frame_order(a.name) == frame_order(c.name):
            raise InputError(f"video {path}: frames {a.name} and {c.name} have the same number, so "
                             "their order is not known")
    for name in names:
        data = read_file(name, MAX_FRAME_BYTES, "frame", InputError)
        size = image_size(data)
        if size is not None and size[0] * size[1] > b.pixels:     # refused before it is decoded
            raise InputError(f"video {path}: frame {name.name} is {size[0]} x {size[1]} px, more than "
                             f"{b.pixels} pixels")
        try:
            img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR) if data else None
        except cv2.error:
            img = None
        if img is None:
            raise InputError(f"video {path}: cannot decode frame {name.name}"
                             + ("" if data else " (an empty file)"))
        yield img
