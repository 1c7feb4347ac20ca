"""Test helpers for `vcbr serve`: a real server process on a free loopback port, and the small
libraries it serves (rendered once per session, representations cached, copied per test)."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import yaml

REPO = Path(__file__).resolve().parent.parent
FAST = {"strategies": {"sift-matching": {}}, "reuse": {"method": "sift-similarity"},
        "abstain": {"alpha": 0.01}}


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
