"""Configuration errors name the bad key; plugins are found by entry point; fusion behaves."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from cbr.case import VCBRError
from cbr.errors import ConfigError
from cbr.config import CombineSpec, Config
from cbr.fusion import fuse, normalise, ranks
from cbr.registry import make_strategy
from cbr.store import dumps_representation, loads_representation

REPO = Path(__file__).resolve().parent.parent


def test_default_config_loads_the_seven_strategies():
    config = Config.default()
    assert list(config.build()) == ["fractal", "sift-matching", "sift-transformation", "change-flow",
                                    "change-graph", "change-look", "motion"]


@pytest.mark.parametrize("doc, message", [
    ({"strategies": {"fractal": {}}, "combin": {}}, r"unknown key\(s\) \['combin'\]; valid: abstain, combine, pipeline, reuse, selector, strategies"),
    ({"strategies": {"fractl": {}}}, r"unknown strategy 'fractl'; valid: .*fractal"),
    ({"strategies": {"fractal": {"levls": 3}}}, r"strategy fractal: unknown parameter\(s\) \['levls'\]; valid: .*levels"),
    ({"strategies": {"fractal": {"levels": "many"}}}, r"parameter 'levels' must be an integer"),
    ({"strategies": {"fractal": {"transforms": "all"}}}, r"parameter 'transforms' must be one of paper, dihedral"),
    ({"strategies": {"sift-matching": {"matcher": "flann"}}}, r"'matcher' must be one of paper, ratio, verified"),
    ({"strategies": {"fractal": {}}, "combine": {"method": "vote"}}, r"combine.method 'vote' is unknown; valid: single"),
    ({"strategies": {"fractal": {}}, "combine": {"weights": {"sift": 1}}}, r"combine.weights: 'sift' is not configured"),
    ({"strategies": {"fractal": {}}, "combine": {"normalize": "rank"}}, r"combine: unknown key\(s\) \['normalize'\]"),
    ({"strategies": {}}, r"'strategies' must map at least one"),
])
def test_config_errors_name_the_bad_key(doc, message):
    with pytest.raises(VCBRError, match=message):
        Config.from_dict(doc)


def test_config_file_errors(tmp_path):
    with pytest.raises(VCBRError, match="config file not found"):
        Config.load(tmp_path / "none.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("strategies: [")
    with pytest.raises(VCBRError, match="not valid YAML"):
        Config.load(bad)
    unsafe = tmp_path / "unsafe.yaml"
    unsafe.write_text("strategies: !!python/object/apply:os.system ['true']")
    with pytest.raises(VCBRError):
        Config.load(unsafe)


@pytest.mark.parametrize("text", ["change-flow: {diff_threshold: %s}", "strategies: {fractal: {levels: %s}}",
                                  "strategies: {fractal: {}}\ncombine: {weights: {fractal: -%s}}"])
def test_an_integer_of_100000_digits_in_a_config_is_one_line(tmp_path, text):
    path = tmp_path / "huge.yaml"
    path.write_text(text % ("9" * 100_000))
    with pytest.raises(ConfigError, match="not valid YAML") as err:
        Config.load(path)
    assert "\n" not in str(err.value) and len(str(err.value)) < 400


def test_representations_round_trip_without_pickle():
    rep = {"a": np.arange(5, dtype=np.int64), "b/c": np.ones((2, 3), np.float32)}
    back = loads_representation(dumps_representation(rep))
    assert set(back) == set(rep) and all(np.array_equal(back[k], rep[k]) for k in rep)
    with pytest.raises(VCBRError, match="object array"):
        dumps_representation({"x": np.array([{"a": 1}], dtype=object)})
    import io
    buf = io.BytesIO()
    np.savez(buf, x=np.array([{"a": 1}], dtype=object))  # a pickled payload
    with pytest.raises(VCBRError, match="corrupt"):
        loads_representation(buf.getvalue())


def test_fusion_normalises_before_weighting():
    scores = {"a": np.array([100.0, 50.0, 0.0]), "b": np.array([0.0, 0.9, 1.0])}
    assert np.allclose(normalise(scores["a"], "minmax"), [1, 0.5, 0])
    assert np.allclose(ranks(np.array([3.0, 1.0, 3.0])), [1.5, 3, 1.5])
    both = fuse(scores, CombineSpec("weighted", weights={"a": 1, "b": 1}))
    assert np.allclose(both, [1.0, 1.4, 1.0])
    only_b = fuse(scores, CombineSpec("weighted"), weights={"a": 0.0, "b": 1.0})
    assert int(np.argmax(only_b)) == 2
    rrf = fuse(scores, CombineSpec("rrf", rrf_k=1.0))
    assert np.allclose(rrf, [1 / 2 + 1 / 4, 1 / 3 + 1 / 3, 1 / 4 + 1 / 2])
    assert np.allclose(fuse(scores, CombineSpec("single", strategy="a")), scores["a"])


PLUGIN = textwrap.dedent("""
    from dataclasses import dataclass
    from typing import ClassVar
    import numpy as np
    from cbr.protocols import Field, StrategyBase

    @dataclass
    class Constant(StrategyBase):
        name: ClassVar[str] = "constant"
        value: float = 1.0
        def layout(self):
            return {"v": Field("float64", (1,))}
        def encode(self, demonstration):
            return {"v": np.array([self.value])}
        def similarity(self, target_repr, prepared):
            return np.array([float(target_repr["v"][0] * r["v"][0]) for r in prepared])
""")


def test_third_party_strategy_found_by_entry_point(tmp_path):
    (tmp_path / "vcbr_plugin.py").write_text(PLUGIN)
    info = tmp_path / "vcbr_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: vcbr-plugin\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[visual_cbr.strategies]\nconstant = vcbr_plugin:Constant\n")
    code = ("from cbr.registry import available, make_strategy; from cbr.config import Config;"
            "assert 'constant' in available();"
            "s = make_strategy('constant', {'value': 2.0}); print(s.name, s.get_params());"
            "Config.from_dict({'strategies': {'constant': {'value': 3.0}}})")
    env = {"PYTHONPATH": f"{tmp_path}:{REPO}", "PATH": "/usr/bin:/bin"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "constant {'value': 2.0}"


def test_builtin_strategies_reject_bad_parameters():
    with pytest.raises(VCBRError, match="strategy sift-transformation: unknown parameter"):
        make_strategy("sift-transformation", {"blur": 3})


def test_zscore_normalisation():
    z = normalise(np.array([1.0, 2.0, 3.0]), "zscore")
    assert np.allclose(z, [-1.2247449, 0.0, 1.2247449]) and np.allclose(normalise(np.ones(3), "zscore"), 0)
