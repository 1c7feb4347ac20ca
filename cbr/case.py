"""The case model: demonstrations d = <p, a> (paper section 3) and labelled cases.

Images are OpenCV arrays (BGR or grey, uint8), loaded lazily from a path or given directly.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from cbr.errors import InputError, VCBRError

__all__ = ["Case", "Demonstration", "ImageSource", "VCBRError", "decode_image", "read_image",
           "to_grey", "to_working_size"]


class ImageSource:
    """An image given by a file path or a numpy array, decoded on first use.

    >>> src = ImageSource(np.zeros((8, 8, 3), np.uint8))
    >>> src.image.shape
    (8, 8, 3)
    """

    __slots__ = ("path", "_array", "_digest")

    def __init__(self, image: str | Path | np.ndarray):
        if isinstance(image, np.ndarray):
            self.path: Path | None = None
            self._array: np.ndarray | None = _check_array(image)
        elif isinstance(image, (str, Path)):
            self.path = Path(image)
            self._array = None
        else:
            raise InputError(f"an image must be a path or a numpy array, not {type(image).__name__}")
        self._digest: str | None = None

    @property
    def image(self) -> np.ndarray:
        if self._array is None:
            assert self.path is not None
            self._array = read_image(self.path)
        return self._array

    def digest(self) -> str:
        """Hash of the image content (file bytes, or array bytes and shape)."""
        if self._digest is None:
            h = hashlib.sha1()
            if self.path is not None and self._array is None:
                try:
                    h.update(self.path.read_bytes())
                except OSError as exc:
                    raise InputError(f"cannot read image {self.path}: {exc.strerror}") from None
            else:
                arr = self.image
                h.update(str(arr.shape).encode())
                h.update(np.ascontiguousarray(arr).tobytes())
            self._digest = h.hexdigest()
        return self._digest

    def __repr__(self) -> str:
        return f"ImageSource({str(self.path) if self.path else 'array'})"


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


def read_image(path: Path) -> np.ndarray:
    """Decode an image file to a uint8 BGR or grey array; a clear error if it cannot."""
    if not path.is_file():
        raise InputError(f"image not found: {path}")
    return decode_image(np.fromfile(str(path), dtype=np.uint8), str(path))


def decode_image(data: bytes | np.ndarray, what: str = "image") -> np.ndarray:
    """Decode encoded image bytes (PNG, JPEG, ... as read from a file or an upload) to a uint8
    BGR or grey array, as ``read_image`` does; a clear error if they do not decode."""
    buf = np.frombuffer(data, dtype=np.uint8) if isinstance(data, (bytes, bytearray, memoryview)) \
        else np.asarray(data, dtype=np.uint8)
    img = cv2.imdecode(buf, cv2.IMREAD_UNCHANGED) if buf.size else None
    if img is None:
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
            traj = np.asarray(self.trajectory, dtype=np.float64)
            if traj.ndim != 2 or traj.shape[1] < 2:
                raise InputError(f"a trajectory must be an N x k array with k >= 2, not {traj.shape}")
            self.trajectory = traj

    @classmethod
    def from_paths(cls, initial: str | Path, final: str | Path, **kw: Any) -> "Demonstration":
        return cls(ImageSource(initial), ImageSource(final), **kw)

    def load(self) -> "Demonstration":
        """Decode both images now (a clear error at once rather than at first use)."""
        for src in (self.initial, self.final):
            _ = src.image
        return self

    def digest(self) -> str:
        """Content hash of the two state images; representations are cached under it."""
        return hashlib.sha1((self.initial.digest() + self.final.digest()).encode()).hexdigest()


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
        if not isinstance(self.label, str) or not self.label:
            raise InputError(f"case {self.id}: a case needs a non-empty string label")

    def attribute(self, name: str) -> Any:
        """A field by name, for protocols: id, label, group, objects, or any metadata key."""
        if name in ("id", "label", "group"):
            return getattr(self, name)
        if name == "objects":
            return tuple(self.objects)
        return self.metadata.get(name)
