"""Installed from a wheel, not from the source tree, visual-cbr works: the configs, protocols and
selector model are package data, the plugins are entry points, and nothing reads the checkout.

The wheel is built from this checkout, installed into a fresh venv (dependencies from the package
index, the pip cache makes it quick after the first time), and used from a folder outside the
repository, as a pip user would.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent


def _run(cmd: list[str], cwd: Path, timeout: int = 900) -> subprocess.CompletedProcess:
    env = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root")}
    out = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)
    assert out.returncode == 0, f"{' '.join(cmd)}\n{out.stdout[-2000:]}\n{out.stderr[-2000:]}"
    return out


@pytest.mark.slow
def test_the_installed_wheel_generates_evaluates_and_opens_from_elsewhere(tmp_path):
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path / "dist"),
          str(REPO)], tmp_path)
    wheel = next((tmp_path / "dist").glob("visual_cbr-*.whl"))
    _run([sys.executable, "-m", "venv", str(tmp_path / "venv")], tmp_path)
    bin_ = tmp_path / "venv" / "bin"
    _run([str(bin_ / "pip"), "install", "-q", str(wheel)], tmp_path)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    version = _run([str(bin_ / "vcbr"), "--version"], elsewhere).stdout
    assert version.startswith("vcbr (visual-cbr) ") and version.split()[-1][0].isdigit()
    lib = tmp_path / "lib"
    _run([str(bin_ / "vcbr"), "generate", "tabletop", str(lib), "--participants", "1",
          "--orientations", "1"], elsewhere)
    table = _run([str(bin_ / "vcbr"), "-q", "evaluate", str(lib)], elsewhere).stdout
    for protocol in ("loo", "aggregate", "individual", "analogical"):   # shipped protocols found
        assert protocol in table
    assert "ensemble" in table and "%" in table
    code = ("from cbr import CaseMemory; m = CaseMemory.open(%r); "
            "print(len(m.cases), m.config.source, sorted(m.strategies), type(m.selector).__name__)"
            % str(lib))
    out = _run([str(bin_ / "python"), "-c", code], elsewhere).stdout.split()
    assert out[0] == "12" and "site-packages/cbr/configs/default.yaml" in out[1]
    assert out[-1] == "BoundSelector"         # the shipped selector model was found and loaded
    site = next((tmp_path / "venv" / "lib").glob("python*/site-packages"))
    assert not list(site.glob("*.pth")) or REPO.as_posix() not in "".join(
        p.read_text() for p in site.glob("*.pth"))     # a real install, not a link to the checkout
