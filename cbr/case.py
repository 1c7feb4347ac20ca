"""The case model: demonstrations d = <p, a> (paper section 3) and labelled cases.

Images are OpenCV arrays (BGR or grey, uint8), loaded lazily from a path or given directly. An
image file is checked before it is decoded: at most ``MAX_IMAGE_BYTES`` long, of a format whose
header states its size (PNG, JPEG, BMP, WebP, TIFF, PNM/PFM, Sun raster, GIF), and at most
``MAX_IMAGE_PIXELS`` pixels (``$VCBR_MAX_IMAGE_PIXELS``, default 40 million), so a small file
that inflates to gigabytes is refused before OpenCV allocates anything.

>>> image_size(b"\\x89PNG\\r\\n\\x1a\\n" + bytes([0, 0, 0, 13]) + b"IHDR" + (16000).to_bytes(4, "big") * 2)
(16000, 16000)
"""

from __future__ import annotations

import hashlib
import os
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

MAX_IMAGE_PIXELS = int(os.environ.get("VCBR_MAX_IMAGE_PIXELS", "") or 40_000_000)
MAX_IMAGE_BYTES = 256 << 20
# OpenCV's own cap (read at its first decode) as a second line behind the header check
os.environ.setdefault("OPENCV_IO_MAX_IMAGE_PIXELS", str(MAX_IMAGE_PIXELS))

import cv2  # noqa: E402  (after the environment variable above)
import numpy as np  # noqa: E402

from cbr.errors import InputError, VCBRError
from cbr.files import image_size, read_file  # noqa: F401 - image_size: re-exported

__all__ = ["Case", "Demonstration", "ImageSource", "VCBRError", "decode_image", "read_image",
           "to_grey", "to_working_size"]


class ImageSource:
    """An image given by a file path or a numpy array, decoded on first use.

    >>> src = ImageSource(np.zeros((8, 8, 3), np.uint8))
    >>> src.image.shape
    (8, 8, 3)
    """

    __slots__ = ("path", "root", "_array", "_digest", "_stat")

    def __init__(self, image: str | Path | np.ndarray, root: str | None = None):
        #: the library folder a file named by a manifest must stay in when it is read (resolved)
        self.root = root
        if isinstance(image, np.ndarray):
            self.path: Path | None = None
            self._array: np.ndarray | None = _check_array(image)
        elif isinstance(image, (str, Path)):
            self.path = Path(image)
            self._array = None
        else:
            raise InputError(f"an image must be a path or a numpy array, not {type(image).__name__}")
        self._digest: str | None = None
        self._stat: tuple[int, ...] | None = None     # the file's as its digest was taken

    def release(self) -> None:
        """Forget the decoded pixels of an image read from a file (it is decoded again when
        next used), so that encoding a large library does not keep every image in memory."""
        if self.path is not None:
            self._array = None

    @property
    def image(self) -> np.ndarray:
        if self._array is None:
            assert self.path is not None
            self._array = read_image(self.path, self.root)
        return self._array

    def file_bytes(self) -> bytes:
        """The image file's bytes, read as every read of it is: a regular file, at most
        ``MAX_IMAGE_BYTES``, inside its library folder when it came from a manifest (what a
        server sends for a case image; cbr/files.py)."""
        if self.path is None:
            raise InputError("an in-memory image has no file")
        return _read_bytes(self.path, self.root)

    def digest(self) -> str:
        """Hash of the image content: the file's bytes when there is a file (whether or not it
        was decoded first: the cache key must not depend on the order of calls), else the
        array's bytes and shape."""
        if self._digest is None:
            h = hashlib.sha1()
            if self.path is not None:
                stat = _file_id(self.path)             # before the read: a later change shows
                h.update(_read_bytes(self.path, self.root))
                self._stat = stat
            else:
                arr = self.image
                h.update(str(arr.shape).encode())
                h.update(np.ascontiguousarray(arr).tobytes())
            self._digest = h.hexdigest()
        return self._digest

    def unchanged(self) -> bool:
        """Whether the file is still the one the digest was taken of (inode, size, modification
        and change times); True before any digest and for an array. A case removed and retained
        again under the same id has new files at the same paths."""
        return self._stat is None or self.path is None or _file_id(self.path) == self._stat

    def __repr__(self) -> str:
        return f"ImageSource({str(self.path) if self.path else 'array'})"


def _file_id(path: Path) -> tuple[int, ...] | None:
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)


def _check_array(arr: np.ndarray) -> np.ndarray:
    if arr.dtype != np.uint8:
        raise InputError(f"image arrays must be uint8, not {arr.dtype}")
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[:, :, 0]
    if arr.ndim not in (2, 3) or (arr.ndim == 3 and arr.shape[2] not in (3, 4)):
        raise InputError(f"image arrays must be HxW or HxWx3, not shape {arr.shape}")
    if arr.ndim == 3 and arr.shape[2] == 4:
        arr = cv2.cvtColor(arr, cv2.COLOR_BGRA2BGR)
    if min(arr.shape[:2]) < 8:
        raise InputError(f"image of {arr.shape[1]}x{arr.shape[0]} px is too small (8 px at least)")
    return arr


@contextmanager
def _quiet_stderr() -> Iterator[None]:
    """File descriptor 2 sent to /dev/null for the duration (C libraries write to it directly)."""
    try:
        saved, null = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    except OSError:
        yield
        return
    try:
        os.dup2(null, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(null)


def _read_bytes(path: Path, root: str | None = None) -> bytes:
    """An image file's bytes, refused beyond ``MAX_IMAGE_BYTES``, when it is not a regular file
    (a FIFO, a device, a folder) and, with ``root``, when it resolves outside that folder
    (cbr/files.py)."""
    if not os.path.lexists(path) or os.path.isdir(path):
        raise InputError(f"image not found: {path}")
    return read_file(path, MAX_IMAGE_BYTES, "image", InputError, inside=root)


def read_image(path: Path, root: str | None = None) -> np.ndarray:
    """Decode an image file to a uint8 BGR or grey array; a clear error if it cannot. With
    ``root`` (a library folder), a file resolving outside it is refused before it is opened."""
    return decode_image(_read_bytes(path, root), str(path))


def decode_image(data: bytes, what: str = "image") -> np.ndarray:
    """Decode encoded image bytes (PNG, JPEG, ... as read from a file or an upload) to a uint8
    BGR or grey array, refusing more than ``MAX_IMAGE_PIXELS`` before decoding; a clear error
    if they do not decode."""
    data = bytes(data)
    size = image_size(data)
    if size is None:
        raise InputError(f"cannot decode image: {what} (not a PNG, JPEG, BMP, WebP, TIFF, PNM, PFM, "
                         "Sun raster or GIF file whose header states its size)")
    if size[0] * size[1] > MAX_IMAGE_PIXELS:
        raise InputError(f"image {what} is {size[0]} x {size[1]} px, more than the limit of "
                         f"{MAX_IMAGE_PIXELS} pixels (VCBR_MAX_IMAGE_PIXELS)")
    try:
        with _quiet_stderr():   # libpng and libjpeg print their own complaints on fd 2
            img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED)
    except cv2.error:
        img = None
    if img is None or img.ndim not in (2, 3) or img.size == 0:
        raise InputError(f"cannot decode image: {what}")
    if img.dtype != np.uint8:
        img = cv2.convertScaleAbs(img, alpha=255.0 / max(1, int(img.max())))
    return _check_array(img)


def to_grey(img: np.ndarray) -> np.ndarray:
    """Luminance (OpenCV's BT.601 weights) of a BGR or grey image."""
    return img if img.ndim == 2 else cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)


def to_working_size(img: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Resize to a strategy's working size (width, height), stretching if the aspect differs.

    INTER_AREA when shrinking (no aliasing), INTER_LINEAR when enlarging.
    """
    w, h = size
    if img.shape[1] == w and img.shape[0] == h:
        return img
    shrink = img.shape[1] * img.shape[0] > w * h
    return cv2.resize(img, (w, h), interpolation=cv2.INTER_AREA if shrink else cv2.INTER_LINEAR)


#: the largest magnitude in an action model: pixels and metres; beyond it a square overflows
MAX_TRAJECTORY_VALUE = 1e9


@dataclass
class Demonstration:
    """A skill demonstration: problem <objects, object features, parameters>, S_i, S_f, action model.

    ``trajectory`` is the action model a: end-effector positions over time, an N x k float array
    one row per time step, whose first two columns are x, y in the initial image's pixel frame
    (further columns: height, gripper, ...; see ``CaseMemory.reuse``).
    A target is a demonstration without a label.

    >>> d = Demonstration(np.zeros((180, 300, 3), np.uint8), np.zeros((180, 300, 3), np.uint8))
    >>> d.initial.image.shape
    (180, 300, 3)
    """

    initial: ImageSource
    final: ImageSource
    objects: list[str] = field(default_factory=list)
    object_features: dict[str, Any] = field(default_factory=dict)
    parameters: dict[str, Any] = field(default_factory=dict)
    trajectory: np.ndarray | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.initial, ImageSource):
            self.initial = ImageSource(self.initial)
        if not isinstance(self.final, ImageSource):
            self.final = ImageSource(self.final)
        if self.trajectory is not None:
            try:
                traj = np.asarray(self.trajectory, dtype=np.float64)
            except (TypeError, ValueError):
                raise InputError("a trajectory must be an N x k array of numbers") from None
            if traj.ndim != 2 or traj.shape[1] < 2 or len(traj) == 0:
                raise InputError(f"a trajectory must be an N x k array with N >= 1, k >= 2, not "
                                 f"{traj.shape}")
            if not np.isfinite(traj).all():
                raise InputError("a trajectory must hold finite numbers (no NaN or Inf)")
            if np.abs(traj).max() > MAX_TRAJECTORY_VALUE:
                raise InputError(f"a trajectory's values must lie within +-{MAX_TRAJECTORY_VALUE:g} (pixels, "
                                 f"metres), not {np.abs(traj).max():g}")
            self.trajectory = traj

    @classmethod
    def from_paths(cls, initial: str | Path, final: str | Path, **kw: Any) -> "Demonstration":
        return cls(ImageSource(initial), ImageSource(final), **kw)

    @classmethod
    def from_video(cls, path: str | Path, fps: float | None = None, trajectory: Any = None,
                   **kw: Any) -> "Demonstration":
        """S_i and S_f picked from a recording (a video file or a folder of frames): the scene
        before the demonstrator acts and after it left and the objects settled; one-line
        ``InputError`` when there are none. ``trajectory``, the action model the robot logged
        while filming (one row per frame), becomes the demonstration's, cut to the rows from S_i
        to S_f. ``cbr.video.find_keyframes`` gives the choice with its reasons (docs/video.md)."""
        from cbr.video import find_keyframes

        k = find_keyframes(path, fps, trajectory)
        return cls(ImageSource(k.initial_image), ImageSource(k.final_image), trajectory=k.trajectory, **kw)

    def load(self) -> "Demonstration":
        """Decode both images now (a clear error at once rather than at first use)."""
        for src in (self.initial, self.final):
            _ = src.image
        return self

    def digest(self) -> str:
        """Content hash of the two state images and the action model (when there is one: a
        strategy may read it); representations are cached under it. Without an
        action model it is the images' alone, as before there was a strategy that reads one."""
        text = self.initial.digest() + self.final.digest()
        if self.trajectory is not None:
            traj = np.ascontiguousarray(self.trajectory, np.float64)
            text += "+a" + hashlib.sha1(str(traj.shape).encode() + traj.tobytes()).hexdigest()
        return hashlib.sha1(text.encode()).hexdigest()


#: the longest case id and label (or group) a library holds: they name folders, lines of output
#: and JSON fields, so they are bounded, printable text
MAX_ID = 256
MAX_LABEL = 128


def check_text(value: str, what: str, limit: int) -> None:
    r"""Refuse text that is longer than ``limit`` or holds a character that is not printable
    (a newline, NUL, an escape sequence: what would corrupt a terminal, a log line or a file
    name); the error shows the value escaped, never raw.

    >>> check_text("skill/p1/a-1", "field 'id'", MAX_ID)
    >>> check_text("a\x1b[31mb", "field 'id'", MAX_ID)
    Traceback (most recent call last):
    ...
    cbr.errors.InputError: field 'id' must be printable text: 'a\x1b[31mb' holds '\x1b'
    """
    if len(value) > limit:
        raise InputError(f"{what} is {len(value)} characters long, {limit} at most: "
                         f"{ascii(value[:40])}...")
    if not value.isprintable():
        bad = next(c for c in value if not c.isprintable())
        raise InputError(f"{what} must be printable text: {ascii(value[:60])} holds {ascii(bad)}")


@dataclass
class Case(Demonstration):
    """A retained demonstration: an id, an action label, and free metadata (group, skill, ...)."""

    id: str = ""
    label: str = ""
    group: str | None = None
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        super().__post_init__()
        if not isinstance(self.id, str) or not self.id:
            raise InputError("a case needs a non-empty string id")
        check_text(self.id, "field 'id'", MAX_ID)
        if not self.id.strip():
            raise InputError(f"field 'id' must not be blank ({len(self.id)} spaces)")
        if not isinstance(self.label, str) or not self.label:
            raise InputError(f"case {self.id}: a case needs a non-empty string label")
        check_text(self.label, f"case {self.id}: field 'label'", MAX_LABEL)
        if not self.label.strip():
            raise InputError(f"case {self.id}: field 'label' must not be blank ({len(self.label)} spaces)")
        if self.group is not None:
            if not isinstance(self.group, str):
                raise InputError(f"case {self.id}: field 'group' must be a string")
            check_text(self.group, f"case {self.id}: field 'group'", MAX_LABEL)
        for obj in self.objects:     # named in output and protocols: printable and bounded too
            if not isinstance(obj, str):
                raise InputError(f"case {self.id}: field 'objects' must be a list of strings")
            check_text(obj, f"case {self.id}: field 'objects'", MAX_LABEL)

    def attribute(self, name: str) -> Any:
        """A field by name, for protocols: id, label, group, objects, or any metadata key."""
        if name in ("id", "label", "group"):
            return getattr(self, name)
        if name == "objects":
            return tuple(self.objects)
        return self.metadata.get(name)
