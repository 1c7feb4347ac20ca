"""The one place that opens the files visual-cbr reads: regular files only, bounded, inside.

Every file the project reads (case images, the manifest, trajectories, configs, selector model
files, saved indexes, calibration files, the feedback log) is opened by ``opened``:

- **regular files only.** ``os.stat`` before anything is opened, then ``os.open`` with
  ``O_NONBLOCK`` and ``fstat`` of what was opened: a FIFO, a device (``/dev/zero``, even through
  a symlink), a socket or a folder is refused before a byte is read, and nothing blocks.
- **bounded.** The caller gives the largest size it accepts; a larger file is refused from its
  size, and at most that many bytes plus one are ever read, so a file whose size lies (a file
  that grows while read, a ``/proc`` file of size 0) is still bounded.
- **inside.** A path a library's manifest names is given with ``inside`` (the library folder):
  it is resolved (``os.path.realpath``, every symlink) and must lie in that folder or in a folder
  listed in ``$VCBR_ALLOW_OUTSIDE`` (the user's opt-in: folders separated by ``:``); checked before
  the file is opened, the resolved path opened with ``O_NOFOLLOW``, and on Linux the open file
  checked again (``/proc/self/fd``), so a symlink swapped in between does not escape either.

``load_json`` parses JSON within a size and a nesting limit, the nesting measured by a linear
scan before ``json.loads`` (``[`` x 100 000 is refused in a millisecond, never a
``RecursionError``). ``read_npz`` reads a saved ``.npz`` into process memory, never a mapping of
the file (which a truncation under a running process turns into SIGBUS), after checking its
size and SHA-256 against what was recorded when it was saved. ``set_aside`` renames a damaged
file ``<name>.damaged-<time>``. Every refusal is one line, of the error class the caller names.

>>> load_json(b'{"a": [1, {"b": "]]"}]}', 100, 3)
{'a': [1, {'b': ']]'}]}
>>> load_json("[" * 100000, 1 << 20, 32, "a feedback line")
Traceback (most recent call last):
...
cbr.errors.InputError: a feedback line: nested too deeply (JSON of more than 32 levels)
>>> read_file("/dev/zero", 10, "index file")
Traceback (most recent call last):
...
cbr.errors.InputError: index file /dev/zero: not a regular file (a character device)
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import os
import re
import stat
import struct
import tempfile
import time
import zipfile
from contextlib import contextmanager, nullcontext
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping

import numpy as np

from cbr.errors import InputError, StoreError

ALLOW_OUTSIDE = "VCBR_ALLOW_OUTSIDE"
_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))
_PROC_FD = os.path.isdir("/proc/self/fd")


def file_kind(mode: int) -> str:
    """What a file that is not a regular one is, from its ``st_mode``: "a FIFO", "a folder", ..."""
    return next((name for test, name in _KINDS if test(mode)), "not a plain file")


_kind = file_kind


@lru_cache(maxsize=8)
def _allowed(value: str) -> tuple[str, ...]:
    return tuple(os.path.realpath(p) for p in value.split(os.pathsep) if p.strip())


def allowed_roots() -> tuple[str, ...]:
    """The folders of ``$VCBR_ALLOW_OUTSIDE``, resolved: a library's files may lie in them."""
    return _allowed(os.environ.get(ALLOW_OUTSIDE, ""))


def under(path: str, folder: str) -> bool:
    """Whether ``path`` is ``folder`` or lies in it (both resolved already; no system call).

    >>> under("/lib/a/b.png", "/lib"), under("/library/b.png", "/lib"), under("/x", "/")
    (True, False, True)
    """
    return path == folder or path.startswith(folder.rstrip(os.sep) + os.sep)


def within(path: str, root: str) -> bool:
    """Whether the resolved ``path`` lies in the resolved ``root`` or in an allowed folder."""
    return under(path, root) or any(under(path, r) for r in allowed_roots())


def resolve_inside(path: Any, root: Any, what: str = "file", error: type = InputError) -> str:
    """``path`` with every symlink resolved, refused unless it lies in ``root`` (resolved too)
    or in a folder of ``$VCBR_ALLOW_OUTSIDE``."""
    real = os.path.realpath(path)
    if not within(real, os.path.realpath(root)):
        raise error(f"{what} {os.fspath(path)}: leaves the library folder (through a symlink); "
                    f"{ALLOW_OUTSIDE} lists the folders outside it that may be read")
    return real


@contextmanager
def opened(path: Any, what: str = "file", error: type = InputError,
           inside: Any = None) -> Iterator[tuple[int, os.stat_result]]:
    """``(fd, fstat)`` of ``path`` opened for reading, refused unless it is a regular file (and,
    with ``inside``, resolved within that folder); closed when the block ends."""
    name = os.fspath(path)
    try:
        target = resolve_inside(name, inside, what, error) if inside is not None else name
        st = os.stat(target)
        if not stat.S_ISREG(st.st_mode):
            raise error(f"{what} {name}: not a regular file ({_kind(st.st_mode)})")
        flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0)
        if inside is not None:
            flags |= getattr(os, "O_NOFOLLOW", 0)
        fd = os.open(target, flags)
    except FileNotFoundError:
        raise error(f"{what} not found: {name}") from None
    except OSError as exc:
        raise error(f"cannot read {what} {name}: {exc.strerror or exc}") from None
    try:
        fst = os.fstat(fd)
        if not stat.S_ISREG(fst.st_mode):     # swapped between the stat and the open
            raise error(f"{what} {name}: not a regular file ({_kind(fst.st_mode)})")
        if inside is not None and _PROC_FD:
            try:
                real = os.readlink(f"/proc/self/fd/{fd}")
            except OSError:
                real = target
            if not within(real, os.path.realpath(inside)):
                raise error(f"{what} {name}: leaves the library folder (replaced while opened)")
        yield fd, fst
    finally:
        os.close(fd)


_CHUNK = 8 << 20


def _read_fd(fd: int, size: int, max_bytes: int, what: str, name: str, error: type,
             hasher: Any = None) -> np.ndarray:
    """At most ``max_bytes`` + 1 bytes of ``fd`` (``size`` is only a hint) into one uint8
    buffer, fed to ``hasher`` chunk by chunk as they are read (while they are in the cache)."""
    buf = np.empty(min(max(size, 0), max_bytes) + 1, np.uint8)
    n = 0
    while True:
        if n == len(buf):               # a file that grew, or whose size lies: bounded still
            if n > max_bytes:
                raise error(f"{what} {name}: larger than {max_bytes} bytes (it grew while read)")
            grown = np.empty(min(max(2 * n, 1 << 16), max_bytes + 1), np.uint8)
            grown[:n] = buf
            buf = grown
        view = memoryview(buf)[n:n + _CHUNK]
        got = os.readv(fd, [view])
        if got == 0:
            break
        if hasher is not None:
            hasher.update(view[:got])
        n += got
    return buf[:n]


def read_file(path: Any, max_bytes: int, what: str = "file", error: type = InputError,
              inside: Any = None) -> bytes:
    """The bytes of the regular file ``path``, at most ``max_bytes`` of them (see the module
    docstring); one-line ``error``s naming ``what`` and the path."""
    return read_buffer(path, max_bytes, what, error, inside).tobytes()


def read_buffer(path: Any, max_bytes: int, what: str = "file", error: type = InputError,
                inside: Any = None, hasher: Any = None) -> np.ndarray:
    """``read_file`` into a writable uint8 array (no copy of a large file), fed to ``hasher``
    (a ``hashlib`` object) as it is read."""
    name = os.fspath(path)
    with opened(path, what, error, inside) as (fd, st):
        if st.st_size > max_bytes:
            raise error(f"{what} {name} is {st.st_size} bytes, more than {max_bytes}")
        try:
            return _read_fd(fd, st.st_size, max_bytes, what, name, error, hasher)
        except OSError as exc:
            raise error(f"cannot read {what} {name}: {exc.strerror or exc}") from None


def read_text(path: Any, max_bytes: int, what: str = "file", error: type = InputError,
              inside: Any = None) -> str:
    """``read_file`` decoded as UTF-8 (a clear error naming the first bad byte otherwise)."""
    data = read_file(path, max_bytes, what, error, inside)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{what} {os.fspath(path)}: not UTF-8 text (byte {exc.start})") from None


# -- JSON within limits ------------------------------------------------------------------------
_STRING = re.compile(rb'"[^"\\]*+(?:\\.[^"\\]*+)*+"', re.S)
_STEP = np.zeros(256, np.int8)
_STEP[[ord("["), ord("{")]] = 1
_STEP[[ord("]"), ord("}")]] = -1


def json_depth(data: bytes) -> int:
    """How deeply JSON text nests (brackets outside strings), in one linear scan.

    >>> json_depth(b'[1, {"a": "[[[", "b": [2]}]'), json_depth(b'"x"')
    (3, 0)
    """
    if data.count(b"[") + data.count(b"{") <= 1:
        return int(bool(data.count(b"[") + data.count(b"{")))
    bare = _STRING.sub(b"", data) if b'"' in data else data
    steps = _STEP[np.frombuffer(bare, np.uint8)]
    return int(np.cumsum(steps, dtype=np.int64).max(initial=0))


def load_json(data: str | bytes | bytearray, max_bytes: int, max_depth: int,
              what: str = "JSON", error: type = InputError) -> Any:
    """``json.loads`` of ``data``, refused (one ``error`` line naming ``what``) when it is larger
    than ``max_bytes``, nests deeper than ``max_depth`` (checked before parsing) or is not JSON."""
    raw = data.encode("utf-8", "surrogatepass") if isinstance(data, str) else bytes(data)
    if len(raw) > max_bytes:
        raise error(f"{what}: {len(raw)} bytes of JSON, more than {max_bytes}")
    if raw.count(b"[") + raw.count(b"{") > max_depth and json_depth(raw) > max_depth:
        raise error(f"{what}: nested too deeply (JSON of more than {max_depth} levels)")
    try:
        return json.loads(data if isinstance(data, str) else raw)
    except RecursionError:
        raise error(f"{what}: nested too deeply") from None
    except (ValueError, UnicodeDecodeError) as exc:   # JSONDecodeError, too many digits
        raise error(f"{what}: not valid JSON ({str(exc).splitlines()[0][:120]})") from None


def read_json(path: Any, max_bytes: int, max_depth: int, what: str = "JSON file",
              error: type = InputError, inside: Any = None) -> Any:
    """``load_json`` of the regular file ``path`` (read with ``read_file``)."""
    return load_json(read_file(path, max_bytes, what, error, inside), max_bytes, max_depth,
                     f"{what} {os.fspath(path)}", error)


# -- saved arrays ------------------------------------------------------------------------------
def sha256(data: Any) -> str:
    return hashlib.sha256(data).hexdigest()


def read_npz(path: Any, max_bytes: int, size: int | None = None, digest: str | None = None,
             what: str = "saved index file", error: type = StoreError,
             inside: Any = None) -> dict[str, np.ndarray]:
    """The arrays of an .npz file, read into process memory (writable, independent of the file
    from then on), refused unless its size and SHA-256 are ``size`` and ``digest`` when given
    (and, with ``inside``, unless it resolves within that folder)."""
    name = os.fspath(path)
    hasher = hashlib.sha256() if digest is not None else None
    buf = read_buffer(path, max_bytes, what, error, inside, hasher=hasher)
    if size is not None and len(buf) != size:
        raise error(f"{what} {name} is {len(buf)} bytes, {size} when it was saved")
    if hasher is not None and hasher.hexdigest() != digest:
        raise error(f"{what} {name}: its SHA-256 differs from the one recorded when it was saved")
    return npz_arrays(buf, f"{what} {name}", error)


class _View(io.RawIOBase):
    """A seekable read-only file over a buffer, without copying it (for ``zipfile``)."""

    def __init__(self, buf: Any):
        self.buf, self.pos = memoryview(buf), 0

    def readable(self) -> bool:
        return True

    def seekable(self) -> bool:
        return True

    def tell(self) -> int:
        return self.pos

    def seek(self, offset: int, whence: int = 0) -> int:
        self.pos = max(0, offset + (0, self.pos, len(self.buf))[whence])
        return self.pos

    def readinto(self, b: Any) -> int:
        n = max(0, min(len(b), len(self.buf) - self.pos))
        b[:n] = self.buf[self.pos:self.pos + n]
        self.pos += n
        return n


def npz_arrays(buf: Any, what: str = "npz", error: type = StoreError) -> dict[str, np.ndarray]:
    """The arrays of an .npz held in ``buf``: stored members are views of it (no copy), each
    checked to lie inside its member; compressed members are read, their declared size bounded
    by the buffer's; object arrays and pickles are refused."""
    from numpy.lib import format as npformat

    out: dict[str, np.ndarray] = {}
    view = _View(buf)
    try:
        with zipfile.ZipFile(view) as zf:
            for info in zf.infolist():
                key = info.filename[:-4] if info.filename.endswith(".npy") else info.filename
                if info.compress_type == zipfile.ZIP_STORED:
                    head = bytes(view.buf[info.header_offset:info.header_offset + 30])
                    if len(head) != 30 or head[:4] != b"PK\x03\x04":
                        raise ValueError(f"damaged zip member {info.filename}")
                    name_len, extra_len = struct.unpack("<HH", head[26:30])
                    view.seek(info.header_offset + 30 + name_len + extra_len)
                    end: int | None = view.tell() + info.compress_size
                    fh: Any = view
                    held: Any = nullcontext()
                else:
                    fh = held = zf.open(info)
                    end = None
                with held:
                    version = npformat.read_magic(fh)
                    if version not in ((1, 0), (2, 0)):
                        raise ValueError(f"{key}: npy format {version} is not read")
                    reader = npformat.read_array_header_1_0 if version == (1, 0) else npformat.read_array_header_2_0
                    shape, fortran, dtype = reader(fh)
                    if dtype.hasobject:
                        raise ValueError(f"{key} is an object array")
                    count = math.prod(shape)
                    nbytes = count * dtype.itemsize
                    if end is None:              # compressed: bounded before it is inflated
                        if nbytes > 4 * len(buf) + (1 << 20):
                            raise ValueError(f"{key} declares {nbytes} bytes")
                        arr = np.frombuffer(fh.read(nbytes), dtype=dtype, count=count)
                    else:
                        offset = view.tell()
                        if offset + nbytes > min(end, len(buf)):
                            raise ValueError(f"{key} is truncated")
                        arr = np.frombuffer(buf, dtype=dtype, count=count, offset=offset) \
                            if count else np.empty(0, dtype)
                    if arr.size != count:
                        raise ValueError(f"{key} is truncated")
                    out[key] = arr.reshape(shape, order="F" if fortran else "C")
    except (ValueError, OSError, EOFError, KeyError, TypeError, struct.error, zipfile.BadZipFile,
            zipfile.LargeZipFile, NotImplementedError, OverflowError, MemoryError) as exc:
        raise error(f"{what}: not a readable .npz ({str(exc).splitlines()[0][:160] if str(exc) else type(exc).__name__})") from None
    return out


# -- damaged files -----------------------------------------------------------------------------
def damaged_name(path: Any) -> str:
    """Where a damaged file is set aside: ``<path>.damaged-<time>``."""
    stamp = time.strftime("%Y%m%dT%H%M%S") + f".{time.time_ns() % 10**9:09d}"
    return f"{os.fspath(path)}.damaged-{stamp}"


def set_aside(path: Any) -> Path | None:
    """Rename a damaged file (or a symlink, or a special file: never what it points to) out of
    the way; its new path, or None when it cannot be renamed (a read-only folder, gone)."""
    aside = damaged_name(path)
    try:
        os.replace(path, aside)
    except OSError:
        return None
    return Path(aside)


# -- writing: the saved indexes' files (cbr/segments.py) ----------------------------------------
def map_npz(path: Path) -> dict[str, np.ndarray]:
    """The arrays of a saved .npz, read into process memory (cbr/files.py ``read_npz``: the
    arrays are writable, and independent of the file once read, so nothing that happens to it
    later reaches them). The name is kept from when they were memory-mapped.

    >>> import tempfile; d = tempfile.mkdtemp()
    >>> np.savez(f"{d}/x.npz", a=np.arange(4.0), b=np.eye(2, dtype=np.uint8))
    >>> m = map_npz(Path(d) / "x.npz"); m["a"].tolist(), m["b"].tolist()
    ([0.0, 1.0, 2.0, 3.0], [[1, 0], [0, 1]])
    """
    return read_npz(path, 1 << 36)   # a file named without a recorded size


def write_npz(path: Path, arrays: Mapping[str, np.ndarray]) -> tuple[int, str]:
    """An uncompressed .npz of ``arrays`` written atomically to ``path``, whose bytes depend on
    the arrays alone (no time stamp: two processes saving one segment write the same file, of
    the same digest), streamed to the file rather than held in memory (a 10,000-case index can
    be 700 MB); its (size, sha256), read back in chunks."""
    _atomic(path, lambda fh: _npz(fh, arrays))
    h, size = hashlib.sha256(), 0
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 22), b""):
            h.update(chunk)
            size += len(chunk)
    return size, h.hexdigest()


def _npz(out: Any, arrays: Mapping[str, np.ndarray]) -> None:
    from numpy.lib import format as npformat

    with zipfile.ZipFile(out, "w", zipfile.ZIP_STORED, allowZip64=True) as zf:
        for key, arr in arrays.items():
            info = zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = 0o644 << 16
            with zf.open(info, "w", force_zip64=True) as member:
                npformat.write_array(member, np.asanyarray(arr), allow_pickle=False)


def _safe(name: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name)


def _atomic(path: Path, write: Callable[[Any], None], suffix: str = ".tmp") -> None:
    """``write(file)`` into a temporary file beside ``path``, then replace ``path`` with it: a
    crash leaves the old file or the new one, never half of one."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=suffix)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _atomic_write(path: Path, data: bytes) -> None:
    _atomic(path, lambda fh: fh.write(data))


# -- image headers -----------------------------------------------------------------------------
def image_size(data: bytes) -> tuple[int, int] | None:
    """(width, height) from an image file's header, or None when the format is not one whose
    header this reads (or the header is cut short)."""
    try:
        if data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR":
            return struct.unpack(">II", data[16:24])
        if data[:2] == b"\xff\xd8":
            return _jpeg_size(data)
        if data[:2] == b"BM":
            w, h = struct.unpack("<ii", data[18:26])
            return abs(w), abs(h)
        if data[:4] == b"RIFF" and data[8:12] == b"WEBP":
            return _webp_size(data)
        if data[:4] in (b"II*\x00", b"MM\x00*"):
            return _tiff_size(data)
        if data[:6] in (b"GIF87a", b"GIF89a"):
            return struct.unpack("<HH", data[6:10])
        if data[:4] == b"\x59\xa6\x6a\x95":  # Sun raster
            return struct.unpack(">II", data[4:12])
        m = re.match(rb"P[1-7Ff](?:\s+|#[^\n]*\n)+(\d+)(?:\s+|#[^\n]*\n)+(\d+)", data[:512])
        if m:
            return int(m.group(1)), int(m.group(2))
    except struct.error:
        return None
    return None


def _jpeg_size(data: bytes) -> tuple[int, int] | None:
    i = 2
    while i + 4 <= len(data):
        if data[i] != 0xFF:
            return None
        marker = data[i + 1]
        if marker == 0xFF:  # fill byte
            i += 1
            continue
        if marker in (0x01, *range(0xD0, 0xD8)):  # markers without a length
            i += 2
            continue
        (length,) = struct.unpack(">H", data[i + 2:i + 4])
        if marker in (0xC0, 0xC1, 0xC2, 0xC3, 0xC5, 0xC6, 0xC7, 0xC9, 0xCA, 0xCB, 0xCD, 0xCE, 0xCF):
            h, w = struct.unpack(">HH", data[i + 5:i + 9])
            return (w, h) if w and h else None
        if marker in (0xD9, 0xDA) or length < 2:  # end of image, start of scan: no frame header
            return None
        i += 2 + length
    return None


def _webp_size(data: bytes) -> tuple[int, int] | None:
    kind = data[12:16]
    if kind == b"VP8X":
        return (int.from_bytes(data[24:27], "little") + 1, int.from_bytes(data[27:30], "little") + 1)
    if kind == b"VP8L":
        bits = int.from_bytes(data[21:25], "little")
        return (bits & 0x3FFF) + 1, ((bits >> 14) & 0x3FFF) + 1
    if kind == b"VP8 ":
        w, h = struct.unpack("<HH", data[26:30])
        return w & 0x3FFF, h & 0x3FFF
    return None


def _tiff_size(data: bytes) -> tuple[int, int] | None:
    order = "<" if data[:2] == b"II" else ">"
    (ifd,) = struct.unpack(order + "I", data[4:8])
    (n,) = struct.unpack(order + "H", data[ifd:ifd + 2])
    found: dict[int, int] = {}
    for k in range(min(n, 512)):
        tag, typ, _count = struct.unpack(order + "HHI", data[ifd + 2 + 12 * k:ifd + 10 + 12 * k])
        raw = data[ifd + 10 + 12 * k:ifd + 14 + 12 * k]
        if tag in (256, 257) and typ in (3, 4):
            found[tag] = struct.unpack(order + ("H" if typ == 3 else "I"), raw[:2 if typ == 3 else 4])[0]
    return (found[256], found[257]) if len(found) == 2 else None
