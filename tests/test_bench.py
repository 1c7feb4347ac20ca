"""The benchmark command runs end to end on a small memory and prints its figures."""

from __future__ import annotations

from cbr.bench import run_bench


def test_bench_prints_ratio_and_comparison_times(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("VCBR_BENCH_DIR", str(tmp_path))
    assert run_bench(n_cases=20, repeat=2) == 0
    out = capsys.readouterr().out
    assert "ratio fractal / SIFT" in out and "compare one target with 20 encoded cases" in out
    for name in ("fractal", "sift-matching", "sift-transformation"):
        assert name in out.split("compare one target")[1]
