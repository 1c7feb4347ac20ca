"""The README's examples run as written: every command of its command-line block and its
Python block, in a scratch folder whose cases/tabletop is a small part of the bundled library
(its first participant's 12 cases in the first camera orientation: the commands and their
outputs are what is tested here, not the numbers, which `make demo` and docs/results.md give on
all 324), so that the examples' retains and revisions never touch the checkout."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import bundled_subset

REPO = Path(__file__).resolve().parent.parent


def blocks(language: str) -> list[str]:
    text = (REPO / "README.md").read_text()
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


def test_the_quick_start_is_two_commands():
    quick = blocks("sh")[0].strip().splitlines()
    assert [line.split("#")[0].strip() for line in quick] == ["make demo", "make test"]


@pytest.mark.slow
def test_the_readme_examples_run_as_written(tmp_path):
    before = _checkout_state()
    bundled_subset(tmp_path / "cases" / "tabletop", ("p1",), orientations=(1,))
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}:/usr/bin:/bin",
           "VCBR_BENCH_DIR": str(tmp_path / "bench")}
    # after the quick start: the generate line and the command line (not the service's block:
    # `vcbr serve` runs until stopped; tests/test_serve.py runs it)
    sh = [b for b in blocks("sh")[1:] if "vcbr serve" not in b]
    assert len(sh) == 3 and "--version" in sh[-1]
    bundled = (tmp_path / "cases" / "tabletop" / "cases.yaml").read_bytes()
    for i, block in enumerate(sh):
        out = subprocess.run(["bash", "-e", "-c", block], cwd=tmp_path, env=env,
                             capture_output=True, text=True, timeout=1200)
        assert out.returncode == 0, f"{block}\n{out.stdout[-1500:]}\n{out.stderr[-1500:]}"
        if i:
            continue
        # the Python block comes after the first shell block (the targets and my-library)
        (python,) = blocks("python")
        run = subprocess.run([sys.executable, "-c", python], cwd=tmp_path, env=env,
                             capture_output=True, text=True, timeout=1200)
        assert run.returncode == 0, run.stderr[-2000:]
        assert run.stdout.split()[0] in {"box-closing", "pouring", "block-stacking", "block-sorting",
                                         "None"}               # None: the memory abstained
    assert (tmp_path / "out.json").is_file() and (tmp_path / "why" / "index.html").is_file()
    info = subprocess.run(["bash", "-c", "vcbr info mine --json"], cwd=tmp_path, env=env,
                          capture_output=True, text=True)
    assert json.loads(info.stdout)["cases"] == 1                  # the import of the one demo
    # the bundled library is only read; the writes went to my-library, and were undone there
    assert (tmp_path / "cases" / "tabletop" / "cases.yaml").read_bytes() == bundled
    mine = (tmp_path / "my-library" / "cases.yaml").read_text()
    assert "new/box-1" not in mine and "new/pour-1" not in mine
    assert not (REPO / "new-demos").exists()
    assert _checkout_state() == before                           # the checkout is as it was


def _checkout_state() -> str:
    """What git sees of the checkout's cases and docs (changed, added or removed files)."""
    out = subprocess.run(["git", "status", "--porcelain", "--ignored", "--", "cases", "docs"],
                         cwd=REPO, capture_output=True, text=True)
    return out.stdout if out.returncode == 0 else ""
