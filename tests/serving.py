"""Test helpers for `vcbr serve`: a real server process on a free loopback port (or uvicorn on a
thread of the test process, ``InProcess``, to serve an app a test changed), the small libraries
they serve (rendered once per session, representations cached, copied per test), raw HTTP on a
socket, the server's memory, and a small tmpfs to fill."""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Iterator

import httpx
import yaml

REPO = Path(__file__).resolve().parent.parent
FAST = {"strategies": {"sift-matching": {}}, "reuse": {"method": "sift-similarity"},
        "abstain": {"alpha": 0.15}}   # 6 cases: a rate under 1/7 could never abstain (cbr/novelty.py)


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def write_config(folder: Path, doc: dict = FAST) -> Path:
    path = folder / "serve-config.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


class Server:
    """``vcbr serve LIB ARGS`` on 127.0.0.1 and a free port, until ``stop``."""

    def __init__(self, library: Path, *args: str, env: dict[str, str] | None = None, timeout: float = 90):
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.log = library.parent / f"server-{self.port}.log"
        base = {k: v for k, v in os.environ.items() if k != "VCBR_TOKEN"}
        base["PYTHONPATH"] = str(REPO)
        base.update(env or {})
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "cbr.cli", "serve", str(library), "--host", "127.0.0.1",
             "--port", str(self.port), *args],
            stdout=subprocess.DEVNULL, stderr=self.log.open("w"), cwd=REPO, env=base)
        deadline = time.monotonic() + timeout
        while True:
            if self.proc.poll() is not None:
                raise RuntimeError(f"vcbr serve exited with {self.proc.returncode}: {self.output()}")
            try:
                if httpx.get(f"{self.url}/health", timeout=2).status_code in (200, 401):
                    break
            except httpx.HTTPError:
                pass
            if time.monotonic() > deadline:
                self.stop()
                raise RuntimeError(f"vcbr serve did not answer in {timeout} s: {self.output()}")
            time.sleep(0.1)

    def output(self) -> str:
        return self.log.read_text() if self.log.exists() else ""

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=15)

    def __enter__(self) -> "Server":
        return self

    def __exit__(self, *exc) -> None:
        self.stop()


def copy_library(template: Path, dest: Path) -> Path:
    """A copy of a library with its cache (no saved index unless the template has one)."""
    shutil.copytree(template, dest)
    return dest


class Template:
    """A rendered 6-case library (box-closing and pouring, p1, orientation 1) whose
    representations under ``FAST`` are cached, other renders of the same skills (``extra``) to
    use as targets, and the config file."""

    def __init__(self, root: Path):
        from cbr import CaseMemory, Config
        from cbr.datasets.tabletop import generate_library

        self.root = root
        self.lib = generate_library(root / "template", participants=1, orientations=1,
                                    skills=["box-closing", "pouring"], show_progress=False)
        self.extra = generate_library(root / "extra", seed=3, participants=1, orientations=1,
                                      skills=["box-closing", "pouring"], show_progress=False)
        self.config = write_config(root)
        CaseMemory.open(self.lib, config=Config.from_dict(FAST), show_progress=False).encode_all()
        self._n = 0

    def copy(self) -> Path:
        self._n += 1
        return copy_library(self.lib, self.root / f"lib{self._n}")

    def target(self, skill: str = "pouring", kind: str = "a") -> tuple[Path, Path]:
        folder = self.extra / skill / "p1"
        return folder / f"{kind}-1-initial.jpg", folder / f"{kind}-1-final.jpg"


def blank(size=(180, 300)):
    import numpy as np

    return np.full(size + (3,), 128, np.uint8)


def noise(seed: int, size=(180, 300)):
    import numpy as np

    return np.random.default_rng(seed).integers(0, 256, size + (3,), dtype=np.uint8)


def text_page(seed: int, size=(360, 600)):
    """An image unrelated to a tabletop: a page of printed text."""
    import cv2
    import numpy as np

    rng = np.random.default_rng(seed)
    img = np.full(size + (3,), 250, np.uint8)
    words = ["case", "based", "reasoning", "robot", "skill", "fractal", "feature", "retrieval", "memory"]
    for row, y in enumerate(range(30, size[0] - 10, 28)):
        line = " ".join(rng.choice(words, 5))
        cv2.putText(img, line, (12, y), cv2.FONT_HERSHEY_SIMPLEX, 0.8, (20, 20, 20), 2, cv2.LINE_AA)
    return img


class InProcess:
    """uvicorn on a thread of this process serving ``app`` with the service's bounded protocol
    (cbr/service/protocol.py), on 127.0.0.1 and a free port, until ``stop``."""

    def __init__(self, app, header_timeout: float = 5.0, body_timeout: float = 120.0,
                 max_connections: int = 256, idle_timeout: int = 5):
        import uvicorn

        from cbr.service.protocol import protocol_class

        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        config = uvicorn.Config(app, host="127.0.0.1", port=self.port, log_level="critical",
                                timeout_keep_alive=idle_timeout,
                                http=protocol_class(header_timeout, body_timeout, max_connections))
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, daemon=True)
        self.thread.start()
        deadline = time.monotonic() + 30
        while not self.server.started:
            if time.monotonic() > deadline or not self.thread.is_alive():
                raise RuntimeError("uvicorn did not start")
            time.sleep(0.02)

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=15)

    def __enter__(self) -> "InProcess":
        return self

    def __exit__(self, *exc) -> None:
        self.stop()


def raw_http(port: int, data: bytes, timeout: float = 10.0) -> tuple[int | None, bytes]:
    """Send ``data`` on a new socket and read until the server closes it or ``timeout``:
    (the status of the first response or None, everything read)."""
    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as sock:
        try:
            sock.sendall(data)
        except OSError:
            pass
        got = b""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                chunk = sock.recv(65536)
            except socket.timeout:
                break
            except OSError:
                break
            if not chunk:
                break
            got += chunk
            head, sep, body = got.partition(b"\r\n\r\n")
            if sep and b"content-length:" in head.lower():
                length = int(head.lower().split(b"content-length:")[1].split(b"\r\n")[0])
                if len(body) >= length:
                    break
    try:
        status = int(got.split(b" ", 2)[1]) if got.startswith(b"HTTP/1.") else None
    except (IndexError, ValueError):
        status = None
    return status, got


def rss_mb(pid: int, key: str = "VmRSS") -> float:
    """A process's resident memory (``VmRSS``) or its peak (``VmHWM``), in MB."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith(key + ":"):
            return int(line.split()[1]) / 1024
    raise KeyError(key)


def big_pair(folder: Path, side: int = 6000) -> tuple[Path, Path]:
    """Two ``side`` x ``side`` PNGs of flat shapes: 36 MP, about 125 kB each at 6000."""
    import cv2
    import numpy as np

    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for i, name in enumerate(("big-a.png", "big-b.png")):
        path = folder / f"{side}-{name}"
        if not path.exists():
            img = np.full((side, side, 3), 120, np.uint8)
            f = side / 6000
            cv2.rectangle(img, (int((1000 + i * 400) * f), int(1000 * f)),
                          (int((2500 + i * 400) * f), int(2600 * f)), (30, 60, 200), -1)
            cv2.circle(img, (int(4200 * f), int((4000 - i * 300) * f)), int(700 * f), (200, 180, 20), -1)
            cv2.imwrite(str(path), img, [cv2.IMWRITE_PNG_COMPRESSION, 9])
        out.append(path)
    return out[0], out[1]


def big_pair_16bit_rgba(folder: Path, side: int = 6300) -> tuple[Path, Path]:
    """Two ``side`` x ``side`` 16-bit RGBA PNGs of flat shapes (39.7 MP, about 3.5 MB each at
    6300): 8 bytes a pixel decoded unchanged, where an 8-bit RGB one is 3."""
    import cv2
    import numpy as np

    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for i, name in enumerate(("big16-a.png", "big16-b.png")):
        path = folder / f"{side}-{name}"
        if not path.exists():
            img = np.full((side, side, 4), 30000, np.uint16)
            img[:, :, 3] = 65535
            f = side / 6000
            cv2.rectangle(img, (int((1000 + i * 400) * f), int(1000 * f)),
                          (int((2500 + i * 400) * f), int(2600 * f)), (8000, 16000, 52000, 65535), -1)
            cv2.circle(img, (int(4200 * f), int((4000 - i * 300) * f)), int(700 * f), (52000, 46000, 5000, 65535), -1)
            cv2.imwrite(str(path), img, [cv2.IMWRITE_PNG_COMPRESSION, 1])
            del img
        out.append(path)
    return out[0], out[1]


@contextlib.contextmanager
def small_tmpfs(folder: Path, size_mb: int) -> Iterator[Path | None]:
    """A tmpfs of ``size_mb`` mounted at ``folder`` (None when this machine does not allow it:
    not root, or no mount), unmounted afterwards."""
    folder.mkdir(parents=True, exist_ok=True)
    if os.geteuid() != 0 or shutil.which("mount") is None:
        yield None
        return
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size_mb}m", "tmpfs", str(folder)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        yield None
        return
    try:
        yield folder
    finally:
        subprocess.run(["umount", "-l", str(folder)], capture_output=True)


def fill(folder: Path) -> Path:
    """Write a file in ``folder`` until its file system is full."""
    filler = folder / "filler.bin"
    fd = os.open(filler, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    try:
        block = b"\0" * (1 << 20)
        while True:
            try:
                if os.write(fd, block) < len(block):
                    block = block[:4096]
            except OSError:
                if len(block) <= 1:
                    break
                block = block[:max(1, len(block) // 16)]
    finally:
        os.close(fd)
    return filler
