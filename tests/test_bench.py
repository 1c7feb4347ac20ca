"""The benchmark command runs end to end on a small memory, states each target and whether it
was met, and ``check`` fails on a miss."""

from __future__ import annotations

import json
import re
from pathlib import Path

from cbr.bench import speed
from cbr.bench.speed import run_bench
from cbr.config import Config, read_yaml, shipped


def test_bench_states_every_target_and_whether_it_was_met(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("VCBR_BENCH_DIR", str(tmp_path))
    measured, real = [], speed.measure_speed

    def once(*args, **kwargs):      # measured once: the later runs judge the same figures
        if not measured:
            measured.append(real(*args, **kwargs))
        return measured[0]

    monkeypatch.setattr(speed, "measure_speed", once)
    out_json = tmp_path / "figures.json"
    # serve=False: the served figures (a vcbr serve process, about 60 requests) are the
    # acceptance check's (shared/acceptance/livescale.sh), not this test's
    assert run_bench(n_cases=20, repeat=2, json_path=str(out_json), serve=False) == 0
    out = capsys.readouterr().out
    verdicts = re.findall(r"; target at most [0-9.]+ (?:times|ms|MB): (met|NOT met)\n", out)
    assert len(verdicts) == 2 + len(Config.default().strategies)   # encode ratio, each strategy, memory
    figures = json.loads(out_json.read_text())
    assert figures["cases"] == 20 and figures["rss_mb"] > 50 and "serve" not in figures
    assert set(figures["strategies"]) == set(figures["encode_ms"]) == set(Config.default().strategies)
    for s in figures["strategies"].values():
        assert 0 <= s["query_ms_p50"] <= s["query_ms_p95"]
        assert s["index_build_s"] >= 0 and s["index_mb"] >= 0 and s["disk_mb"] >= 0
        assert s["build_rss_mb"] > 50        # built in a child process, then loaded mapped
    assert not list(Path(figures["library"]).glob(".bench-index-*"))   # the saved indexes go
    assert figures["strategies"]["fractal"]["index_mb"] > 0 and figures["strategies"]["fractal"]["query_ms_p50"] > 0
    for name in Config.default().strategies:
        assert re.search(rf"  {name}, one target compared with 20 cases \(median\): [0-9.]+ ms; ", out)
    assert re.search(r"encoding one demonstration with fractal, as a multiple of the time OpenCV SIFT "
                     r"detectAndCompute takes on its two images: [0-9.]+ times; target at most 3 times: ", out)
    assert re.search(rf"\n{sum(v == 'met' for v in verdicts)} of {len(verdicts)} targets met ", out)
    impossible = read_yaml(shipped("bench.yaml"), "bench")
    impossible["query_ms"]["fractal"] = 1e-9
    assert run_bench(n_cases=20, repeat=2, targets=impossible) == 0        # reported, not checked
    assert "target at most 1e-09 ms: NOT met" in capsys.readouterr().out
    assert run_bench(n_cases=20, repeat=2, targets=impossible, check=True, markdown=True) == 1
    out = capsys.readouterr().out
    assert re.search(r"\| fractal, one target compared with 20 cases \(median\) \| [0-9.]+ ms \| "
                     r"at most 1e-09 ms \| \*\*no\*\* \|", out)
    # Markdown all through (docs/performance.md pastes it): list items, then the table
    assert all(line.startswith(("- ", "| ", "|---")) for line in out.splitlines() if line), out
