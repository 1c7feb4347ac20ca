"""The hostile inputs of tests/hostile.py: none may end in a traceback, a hang, NaN or garbage
accepted, a wrong answer or a changed file; and, as real processes, every refusal is one line."""

from __future__ import annotations

import json
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
import yaml

from tests.conftest import PLUGIN_DIR
from tests.hostile import PNG_BOMB, png_bomb, target_files

REPO = Path(__file__).resolve().parent.parent
ENV = {"PYTHONPATH": f"{REPO}:{PLUGIN_DIR}", "PATH": "/usr/bin:/bin"}


@pytest.mark.slow
def test_every_hostile_input_is_answered_or_refused_in_one_line():
    out = subprocess.run([sys.executable, "-m", "tests.hostile", "--json"], capture_output=True,
                         text=True, cwd=REPO, env=ENV, timeout=900)
    assert out.stdout.strip(), out.stderr[-3000:]
    results = json.loads(out.stdout)
    counts = Counter(r["outcome"] for r in results)
    bad = [f"{r['outcome']}: {r['kind']}: {r['name']}: {r['detail']}" for r in results
           if r["outcome"] not in ("ok", "refused")]
    assert not bad, "\n".join(bad)
    assert len(results) > 500 and counts["refused"] > 350 and counts["ok"] > 100
    assert out.returncode == 0


def _vcbr(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "cbr.cli", *map(str, args)], capture_output=True,
                          text=True, cwd=REPO, env=ENV, timeout=120)


def test_refusals_are_one_line_on_the_real_stderr(toy_library, tmp_path):
    """C libraries (libpng, libjpeg) write to file descriptor 2 themselves: as a real process,
    an undecodable image must still give exactly one line."""
    cfg = tmp_path / "toy.yaml"
    cfg.write_text(yaml.safe_dump({"strategies": {"test-histogram": {}}}))
    si, sf = target_files(tmp_path)
    png = si.read_bytes()
    inputs = {"truncated.png": png[: len(png) // 3],
              "flipped.png": png[:60] + bytes([png[60] ^ 0xFF]) + png[61:],
              "bomb.png": PNG_BOMB or png_bomb(),
              "truncated.jpg": b"\xff\xd8\xff\xe0\x00\x10JFIF\x00" + bytes(40)}
    for name, data in inputs.items():
        (tmp_path / name).write_bytes(data)
        out = _vcbr("retrieve", toy_library, "--initial", tmp_path / name, "--final", sf,
                    "--config", cfg)
        assert out.returncode == 2, (name, out.stderr)
        assert len(out.stderr.strip().splitlines()) == 1, (name, out.stderr)
        assert out.stderr.startswith("vcbr: error:"), (name, out.stderr)
    bad = tmp_path / "bad.yaml"
    bad.write_bytes(b"strategies:\n  fractal: {block_sizes: [2]}\n")
    out = _vcbr("retrieve", toy_library, "--initial", si, "--final", sf, "--config", bad)
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1
    assert "GiB of memory" in out.stderr
