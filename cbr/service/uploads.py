"""Uploaded images: PNG or JPEG only, their size read from the header before anything is
decoded (a small file can declare a gigapixel image), kept as the bytes received and decoded
when a step needs the pixels (``EncodedImage``). An uploaded recording (``video_keyframes``) is
bounded in bytes (the request's), frames (``VIDEO_MAX_FRAMES``), duration
(``VIDEO_MAX_SECONDS``) and pixels a frame (``--max-pixels``); its S_i and S_f come back as PNG
bytes, then handled as uploaded images are.

>>> png_or_jpeg_size(b"\\x89PNG\\r\\n\\x1a\\n" + b"\\x00\\x00\\x00\\rIHDR" + (640).to_bytes(4, "big") + (480).to_bytes(4, "big"))
('png', 640, 480)
>>> png_or_jpeg_size(b"GIF89a...") is None
True
>>> import cv2; png = cv2.imencode(".png", np.zeros((20, 30, 3), np.uint8))[1].tobytes()
>>> img = check_upload(png, "initial", 1000)
>>> img.width, img.height, img.decoded_bytes, img.image.shape, img.release(), img._array is None
(30, 20, 1800, (20, 30, 3), None, True)
>>> png16 = cv2.imencode(".png", np.zeros((20, 30, 4), np.uint16))[1].tobytes()
>>> check_upload(png16, "initial", 1000).decoded_bytes          # 16-bit RGBA: 8 bytes a pixel
4800
"""

from __future__ import annotations

import hashlib
import os
import re
import struct
import tempfile

import cv2
import numpy as np

from cbr.case import ImageSource, decode_image
from cbr.errors import InputError
from cbr.service.errors import UploadError

VIDEO_MAX_FRAMES = 900
VIDEO_MAX_SECONDS = 120.0


#: PNG colour type -> channels OpenCV decodes it to unchanged (grey, -, RGB, palette, grey +
#: alpha, -, RGBA; a palette may carry transparency, so 4)
_PNG_CHANNELS = {0: 1, 2: 3, 3: 4, 4: 4, 6: 4}


def decode_peak(data: bytes, width: int, height: int) -> int:
    """The decoded size of an upload as decoding it first holds it (cbr/case.py ``decode_image``
    decodes unchanged, then reduces to 8-bit BGR), from its header: channels x bytes a sample,
    never less than the 3-channel 8-bit result. A 16-bit RGBA PNG is 8 bytes a pixel, not 3.
    Measured peaks of a decode (VmHWM, 16 MP) are twice this for every kind (OpenCV copies the
    decoded buffer): 6 bytes a pixel for 8-bit RGB, 8 RGBA, 12 16-bit RGB, 16 16-bit RGBA; the
    work budget counts ``WORK_FACTOR`` (2) times it."""
    per = 3
    if data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) >= 26:
        depth, colour = data[24], data[25]
        per = max(3, _PNG_CHANNELS.get(colour, 4) * (2 if depth == 16 else 1))
    return width * height * per


def png_or_jpeg_size(data: bytes) -> tuple[str, int, int] | None:
    """(format, width, height) from a PNG or JPEG header, or None if it is neither."""
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        if len(data) < 24 or data[12:16] != b"IHDR":
            raise UploadError("a PNG without its IHDR header", 415)
        w, h = struct.unpack(">II", data[16:24])
        return "png", w, h
    if data[:3] != b"\xff\xd8\xff":
        return None
    i = 2
    while i + 4 <= len(data):
        if data[i] != 0xFF:
            raise UploadError("a damaged JPEG header", 415)
        marker = data[i + 1]
        if marker == 0xFF:          # fill byte
            i += 1
            continue
        if marker in (0x01, 0xD8) or 0xD0 <= marker <= 0xD7:
            i += 2
            continue
        if marker == 0xD9 or i + 4 > len(data):
            break
        length = struct.unpack(">H", data[i + 2:i + 4])[0]
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            if i + 9 > len(data):
                break
            h, w = struct.unpack(">HH", data[i + 5:i + 9])
            return "jpeg", w, h
        i += 2 + length
    raise UploadError("a JPEG without a frame header", 415)


class EncodedImage(ImageSource):
    """An upload as the compressed bytes received (checked: PNG or JPEG, its size within the
    limit); ``image`` decodes them when a step needs the pixels, ``release`` forgets the pixels.

    A kept retrieval holds these, not arrays: a 6000 x 6000 PNG of 125 kB is 108 MB decoded.
    The content digest is the bytes' SHA-1, as for an image file (cbr/case.py), so the
    representations cached at retrieval are found again by reuse, explain and retain."""

    __slots__ = ("data", "field", "kind", "width", "height", "_peak")

    def __init__(self, data: bytes, field: str, kind: str, width: int, height: int):
        # not ImageSource.__init__: neither a path nor an array, the pixels come from ``data``;
        # every attribute of an ImageSource (path, its library folder, pixels, digest) is None
        for name in ImageSource.__slots__:
            setattr(self, name, None)
        self.data = bytes(data)
        self.field, self.kind, self.width, self.height = field, kind, width, height
        self._peak = decode_peak(self.data, width, height)

    @property
    def decoded_bytes(self) -> int:
        """What decoding the image takes at its peak, from its header's bit depth and channels
        (``decode_peak``): 3 bytes a pixel for 8-bit RGB, 8 for a 16-bit RGBA PNG. The work
        budget (cbr/service/kept.py) holds this while the pixels are in use."""
        return self._peak

    @property
    def image(self) -> np.ndarray:
        arr = self._array
        if arr is None:
            arr = self._array = decode_checked(self.data, self.field, self.kind)
        return arr

    def release(self) -> None:
        self._array = None

    def digest(self) -> str:
        if self._digest is None:
            self._digest = hashlib.sha1(self.data).hexdigest()
        return self._digest

    def __repr__(self) -> str:
        return f"EncodedImage({self.field}: {self.kind} {self.width} x {self.height}, {len(self.data)} bytes)"


def check_upload(data: bytes, field: str, max_pixels: int) -> EncodedImage:
    """The upload of ``field`` as an ``EncodedImage`` once its header is checked (not decoded),
    or an ``UploadError`` naming the field."""
    if not data:
        raise UploadError(f"field '{field}': the file is empty")
    try:
        found = png_or_jpeg_size(data)
    except UploadError as exc:
        raise UploadError(f"field '{field}': {exc}", exc.status) from None
    if found is None:
        raise UploadError(f"field '{field}': not a PNG or JPEG image", 415)
    kind, w, h = found
    if w * h > max_pixels:
        raise UploadError(f"field '{field}': a {w} x {h} image has more than the {max_pixels} pixels "
                          "allowed (--max-pixels)", 413)
    if w == 0 or h == 0:
        raise UploadError(f"field '{field}': a {w} x {h} {kind.upper()} image", 415)
    return EncodedImage(data, field, kind, w, h)


def decode_checked(data: bytes, field: str, kind: str) -> np.ndarray:
    """Decode checked upload bytes as a library image is decoded; an ``UploadError`` naming the
    field when they do not decode (415) or the image is refused (400, e.g. too small)."""
    try:
        return decode_image(data, f"field '{field}'")
    except InputError as exc:
        if str(exc).startswith("cannot decode image"):
            raise UploadError(f"field '{field}': the {kind.upper()} does not decode", 415) from None
        raise UploadError(f"field '{field}': {exc}", 400) from None


def decode_upload(data: bytes, field: str, max_pixels: int) -> np.ndarray:
    """The image of an upload field, or an ``UploadError`` naming the field."""
    return check_upload(data, field, max_pixels).image


def video_keyframes(data: bytes, field: str, max_pixels: int,
                    trajectory: np.ndarray | None = None) -> tuple[bytes, bytes, dict, np.ndarray | None]:
    """S_i and S_f of an uploaded recording as PNG bytes, which frames and why (cbr/video/
    ``Keyframes.summary``) and the rows of ``trajectory`` (logged one per frame) from S_i to S_f;
    an ``UploadError`` naming the field when it is no video, too large, has no keyframes or the
    rows are not its frames."""
    from cbr.video import find_keyframes
    from cbr.video.reader import Bounds, read_recording

    if not data:
        raise UploadError(f"field '{field}': the file is empty")
    fd, name = tempfile.mkstemp(prefix="vcbr-upload-", suffix=".video")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        rec = read_recording(name, bounds=Bounds(VIDEO_MAX_FRAMES, VIDEO_MAX_SECONDS, max_pixels))
        k = find_keyframes(rec, trajectory=trajectory)
    except InputError as exc:
        # the service's own limits apply, not the command line's variables the message names
        message = re.sub(r" \(VCBR_MAX_VIDEO_\w+\)", "", str(exc).replace(f"video {name}", "the video"))
        status = 413 if "more than" in message or "longer than" in message else 422
        named = "trajectory" if "its action model" in message else field
        raise UploadError(f"field '{named}': {message}", status) from None
    finally:
        os.unlink(name)
    pngs = [cv2.imencode(".png", img)[1].tobytes() for img in (k.initial_image, k.final_image)]
    return pngs[0], pngs[1], k.summary(), k.trajectory
