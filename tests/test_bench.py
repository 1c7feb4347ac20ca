"""The benchmark command runs end to end on a small memory, states each target and whether it
was met, and ``check`` fails on a miss."""

from __future__ import annotations

import re

from cbr.bench.speed import run_bench
from cbr.config import read_yaml, shipped


def test_bench_states_every_target_and_whether_it_was_met(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("VCBR_BENCH_DIR", str(tmp_path))
    assert run_bench(n_cases=20, repeat=2) == 0
    out = capsys.readouterr().out
    verdicts = re.findall(r"target <= [0-9.]+ (?:x|ms): (met|MISSED)", out)
    assert len(verdicts) == 4                 # the encode ratio and one query target per strategy
    for name in ("fractal", "sift-matching", "sift-transformation"):
        assert re.search(rf"{name}: one target against 20 cases +[0-9.]+ ms", out)
    impossible = read_yaml(shipped("bench.yaml"), "bench")
    impossible["query_ms"]["fractal"] = 1e-9
    assert run_bench(n_cases=20, repeat=2, targets=impossible) == 0        # reported, not checked
    assert "MISSED" in capsys.readouterr().out
    assert run_bench(n_cases=20, repeat=2, targets=impossible, check=True, markdown=True) == 1
    out = capsys.readouterr().out
    assert "| fractal: one target against 20 cases |" in out
    # Markdown all through (docs/performance.md pastes it): list items, then the table
    assert all(line.startswith(("- ", "| ", "|---")) for line in out.splitlines() if line), out
