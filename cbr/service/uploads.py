"""Uploaded images: PNG or JPEG only, their size read from the header before anything is
decoded (a small file can declare a gigapixel image), then decoded as a library image is.

>>> png_or_jpeg_size(b"\\x89PNG\\r\\n\\x1a\\n" + b"\\x00\\x00\\x00\\rIHDR" + (640).to_bytes(4, "big") + (480).to_bytes(4, "big"))
('png', 640, 480)
>>> png_or_jpeg_size(b"GIF89a...") is None
True
"""

from __future__ import annotations

import struct

import numpy as np

from cbr.case import decode_image
from cbr.errors import InputError
from cbr.service.errors import UploadError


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


def decode_upload(data: bytes, field: str, max_pixels: int) -> np.ndarray:
    """The image of an upload field, or an ``UploadError`` naming the field."""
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
    try:
        return decode_image(data, f"field '{field}'")
    except InputError as exc:
        if str(exc).startswith("cannot decode image"):
            raise UploadError(f"field '{field}': the {kind.upper()} does not decode", 415) from None
        raise UploadError(f"field '{field}': {exc}", 400) from None
