"""The command line's JSON outputs, one shape: ``vcbr retrieve --json`` and ``vcbr evaluate
--json FILE`` (or ``-``, stdout) each write ``{"provenance", "config", "results": [...]}``, the
provenance that of the config used (cbr/provenance.py)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import cv2
import yaml

from cbr.config import Config
from cbr.evaluation.metrics import protocol_rows
from cbr.provenance import provenance
from tests.conftest import PLUGIN_DIR, scene

REPO = Path(__file__).resolve().parent.parent


def vcbr(*args) -> subprocess.CompletedProcess:
    env = {"PYTHONPATH": f"{REPO}:{PLUGIN_DIR}", "PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-m", "cbr.cli", *map(str, args)], capture_output=True,
                          text=True, cwd=REPO, env=env, timeout=300)


def _config(tmp_path: Path) -> Path:
    cfg = tmp_path / "toy.yaml"
    cfg.write_text(yaml.safe_dump({"strategies": {"test-histogram": {"bins": 8}}}))
    return cfg


def _check_envelope(doc: dict, cfg: Path) -> None:
    assert set(doc) - {"protocols"} == {"provenance", "config", "results"}   # evaluate adds protocols
    assert doc["config"] == str(cfg)
    assert doc["provenance"] == provenance(Config.load(cfg))
    assert doc["provenance"]["config_digest"] != provenance(Config.default())["config_digest"]
    assert isinstance(doc["results"], list)


def test_retrieve_json_is_the_retrieval_beside_its_provenance(toy_library, tmp_path):
    cfg = _config(tmp_path)
    si, sf = tmp_path / "si.png", tmp_path / "sf.png"
    cv2.imwrite(str(si), scene(71, 140))
    cv2.imwrite(str(sf), scene(72, 60, shift=20))
    out = vcbr("retrieve", toy_library, "--initial", si, "--final", sf, "-k", "2", "--config", cfg,
               "--json")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    _check_envelope(doc, cfg)
    (r,) = doc["results"]
    assert r["label"] == "dark" and [c["label"] for c in r["candidates"]] == ["dark", "dark"]
    assert {"abstained", "candidates", "strategy_best", "weights"} <= set(r)


def test_evaluate_json_file_and_stdout_hold_the_same_rows(toy_library, tmp_path):
    cfg = _config(tmp_path)
    path = tmp_path / "r.json"
    out = vcbr("evaluate", toy_library, "--config", cfg, "--protocol", "loo", "--json", path)
    assert out.returncode == 0, out.stderr
    assert "loo" in out.stdout and f"wrote {path}" in out.stderr       # the tables, then the file
    doc = json.loads(path.read_text())
    _check_envelope(doc, cfg)
    assert {r["protocol"] for r in doc["results"]} == {"loo"}     # one row per protocol and column
    (row,) = protocol_rows(doc)
    assert row["protocol"]["name"] == "loo"
    assert {"library", "protocol", "results", "retrievals"} <= set(row)
    assert {r["strategy"] for r in row["results"]} >= {"test-histogram"}
    piped = vcbr("evaluate", toy_library, "--config", cfg, "--protocol", "loo", "--json", "-")
    assert piped.returncode == 0, piped.stderr
    assert _timeless(json.loads(piped.stdout)) == _timeless(doc)         # stdout holds the JSON alone


def _timeless(doc):
    """``doc`` without its measured times (``cost.ms``: the one part two runs differ in)."""
    if isinstance(doc, dict):
        return {k: _timeless(v) for k, v in doc.items() if k != "ms"}
    return [_timeless(v) for v in doc] if isinstance(doc, list) else doc


def test_help_says_the_exit_statuses_and_bad_input_is_2():
    out = vcbr("--help")
    assert out.returncode == 0
    epilog = out.stdout[out.stdout.index("exit status:"):]
    codes = {line.split()[0] for line in epilog.splitlines()[1:] if line[:3].strip().isdigit()}
    assert codes == {"0", "1", "2", "70", "130"}
    assert "2    bad input" in epilog and "70   internal error" in epilog
    bad = vcbr("retrieve", "no-such-library", "--initial", "a.png", "--final", "b.png")
    assert bad.returncode == 2


def test_evaluate_refuses_a_json_path_in_no_folder_before_any_work(toy_library, tmp_path):
    """Found by a blind probe: the whole evaluation ran, then the write failed."""
    out = vcbr("evaluate", toy_library, "--protocol", "loo", "--json", tmp_path / "none" / "r.json")
    assert out.returncode == 2 and "--json: the folder of" in out.stderr and "encode" not in out.stderr
