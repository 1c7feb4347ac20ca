"""The hostile inputs of tests/hostile.py, one by one: each refused input gives exactly one line
with exit 2 that says the error it calls for, each valid one its right result; none ends in a
traceback, a hang, NaN or garbage accepted, or a changed file. And, as real processes, a refusal
is one line even when a C library writes to file descriptor 2 itself."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tests.conftest import PLUGIN_DIR
from tests.hostile import PNG_BOMB, UNCLEAR, all_cases, png_bomb, target_files

REPO = Path(__file__).resolve().parent.parent
ENV = {"PYTHONPATH": f"{REPO}:{PLUGIN_DIR}", "PATH": "/usr/bin:/bin"}
CASES = {(h.kind, h.name): h for h in all_cases()}
KINDS = list(dict.fromkeys(kind for kind, _ in CASES))


@pytest.fixture(scope="module")
def run() -> tuple[dict[tuple[str, str], dict], int]:
    """Every input run once, in one process under the address-space limit."""
    out = subprocess.run([sys.executable, "-m", "tests.hostile", "--json"], capture_output=True,
                         text=True, cwd=REPO, env=ENV, timeout=900)
    assert out.stdout.strip(), out.stderr[-3000:]
    results = json.loads(out.stdout)
    by_input = {(r["kind"], r["name"]): r for r in results}
    assert len(by_input) == len(results), "two inputs share a name"
    assert set(by_input) == set(CASES), f"inputs not run: {sorted(set(CASES) - set(by_input))[:5]}"
    return by_input, out.returncode


def _problem(h, r: dict) -> str | None:
    """What is wrong with one input's outcome, or None."""
    line = r["detail"]
    if r["outcome"] == "refused" and h.expect in ("refused", "either"):
        if r["code"] != 2:
            return f"refused with exit {r['code']}"
        if r["changed"]:
            return "refused, but files of the library changed"
        if h.says is not None and not re.search(h.says, line):
            return f"refused without saying /{h.says}/: {line}"
        return None
    if r["outcome"] == "ok" and h.expect in ("ok", "either"):
        return None if r["code"] in h.ok_codes and not r["changed"] else f"ok, exit {r['code']}"
    if r["outcome"] == "unclear" and h.name in UNCLEAR:
        return (f"now says more than UNCLEAR expects: {line}; give it a pattern of what it says and "
                "remove it from tests/hostile.py's UNCLEAR")
    return f"expected {h.expect}, got {r['outcome']}: {line}"


@pytest.mark.slow
@pytest.mark.parametrize("kind", KINDS)
def test_each_hostile_input_gives_its_expected_outcome_and_error(run, kind):
    outcomes, _ = run
    problems = []
    for key, h in CASES.items():
        if key[0] == kind:
            problem = _problem(h, outcomes[key])
            if problem:
                problems.append(f"{h.name}: {problem}")
    assert not problems, f"{len(problems)} of the {kind} inputs:\n" + "\n".join(problems)


@pytest.mark.slow
def test_every_refusal_names_its_error_and_the_run_exits_0(run):
    outcomes, code = run
    assert all(h.says for h in CASES.values() if h.expect == "refused")
    assert {r["outcome"] for r in outcomes.values()} <= {"ok", "refused"}
    assert code == 0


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
