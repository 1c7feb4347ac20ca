"""The vcbr command line: real subprocesses, one-line errors with exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import cv2
import yaml

from tests.conftest import PLUGIN_DIR, scene

REPO = Path(__file__).resolve().parent.parent





def vcbr(*args: str, cwd: Path = REPO) -> subprocess.CompletedProcess:
    env = {"PYTHONPATH": f"{REPO}:{PLUGIN_DIR}", "PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-m", "cbr.cli", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, env=env)


def _toy_config(tmp_path: Path) -> Path:
    cfg = tmp_path / "toy.yaml"
    cfg.write_text(yaml.safe_dump({"strategies": {"test-histogram": {}}}))
    return cfg


def _images(tmp_path: Path, b0: int, b1: int) -> tuple[Path, Path]:
    si, sf = tmp_path / f"si{b0}.png", tmp_path / f"sf{b1}.png"
    cv2.imwrite(str(si), scene(71, b0))
    cv2.imwrite(str(sf), scene(72, b1, shift=20))
    return si, sf


def test_help_lists_the_commands():
    out = vcbr("--help")
    assert out.returncode == 0
    for cmd in ("retrieve", "retain", "encode", "info", "evaluate", "generate", "bench", "explain", "meta"):
        assert cmd in out.stdout


def test_retrieve_retain_encode_info(toy_library, tmp_path):
    cfg = _toy_config(tmp_path)
    si, sf = _images(tmp_path, 140, 60)
    out = vcbr("encode", toy_library, "--config", cfg)
    assert out.returncode == 0, out.stderr
    out = vcbr("retrieve", toy_library, "--initial", si, "--final", sf, "-k", "2", "--config", cfg, "--json")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)["results"][0]
    assert [c["label"] for c in doc["candidates"]] == ["dark", "dark"]
    out = vcbr("retain", toy_library, "--initial", si, "--final", sf, "--label", "dark",
               "--id", "dark/cli", "--config", cfg)
    assert out.returncode == 0 and "7 cases" in out.stdout
    out = vcbr("info", toy_library, "--config", cfg)
    assert out.returncode == 0 and "cases    7" in out.stdout and "cached 7/7" in out.stdout


def test_bad_input_is_one_line_exit_2(toy_library, tmp_path):
    cfg = _toy_config(tmp_path)
    si, sf = _images(tmp_path, 140, 60)
    cases = [
        ("retrieve", tmp_path / "nolib", "--initial", si, "--final", sf),
        ("retrieve", toy_library, "--initial", tmp_path / "none.png", "--final", sf, "--config", cfg),
        ("retrieve", toy_library, "--initial", si, "--final", sf, "--config", tmp_path / "no.yaml"),
        ("retrieve", toy_library, "--initial", si),
        ("retain", toy_library, "--initial", si, "--final", sf, "--label", "x", "--id", "dark/000", "--config", cfg),
        ("evaluate", toy_library, "--config", cfg, "--gallery", "3"),             # no --report
        ("evaluate", toy_library, "--config", cfg, "--report", tmp_path / "rep", "--gallery", "-1"),
        ("nonsense",),
    ]
    for args in cases:
        out = vcbr(*args)
        assert out.returncode == 2, (args, out.stderr)
        lines = out.stderr.strip().splitlines()
        assert len(lines) == 1 and "error" in lines[0] and "Traceback" not in out.stderr, (args, out.stderr)


def test_meta_fit_and_show(toy_library, tmp_path):
    cfg = _toy_config(tmp_path)
    model = tmp_path / "m.json"
    out = vcbr("meta", "fit", toy_library, "-o", model, "--config", cfg)
    assert out.returncode == 0, out.stderr
    assert model.is_file() and "training_outcomes: 6" in out.stdout
    shown = vcbr("meta", "show", model)
    assert shown.returncode == 0 and "test-histogram:purity" in shown.stdout
    model.write_text(model.read_text().replace('"intercept": ', '"intercept": 1'))
    bad = vcbr("meta", "show", model)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1 and "corrupt" in bad.stderr


def test_evaluate_camera_flag_gives_one_protocol_per_value(toy_library, tmp_path):
    cfg = _toy_config(tmp_path)
    out = vcbr("evaluate", toy_library, "--config", cfg, "--protocol", "loo", "--camera", "clean",
               "all", "defocus+pose", "--camera-seed", "3", "--json", tmp_path / "r.json")
    assert out.returncode == 0, out.stderr
    doc = json.loads((tmp_path / "r.json").read_text())["protocols"]
    assert [r["protocol"]["name"] for r in doc] == ["loo", "loo+camera:all", "loo+camera:defocus+pose"]
    assert "camera" not in doc[0]["protocol"]
    assert doc[2]["protocol"]["camera"] == {"kinds": ["defocus", "pose"], "strength": 1.0, "seed": 3,
                                            "states": "independent"}
    out = vcbr("evaluate", toy_library, "--config", cfg, "--protocol", "loo", "--camera", "fog")
    assert out.returncode == 2 and "unknown kind" in out.stderr and len(out.stderr.strip().splitlines()) == 1


def test_each_command_group_module_registers_its_commands_in_help_order():
    import importlib

    from cbr.cli import COMMANDS, build_parser

    modules = sorted(p.stem for p in (REPO / "cbr" / "cli").glob("*.py")
                     if p.stem not in {"__init__", "__main__", "common"})
    for stem in modules:
        module = importlib.import_module(f"cbr.cli.{stem}")
        assert module.__doc__ and len(Path(module.__file__).read_text().splitlines()) < 300, stem
        assert all(COMMANDS[name] is module for name in module.PARSERS), stem   # each command once
    assert sorted({m.__name__ for m in COMMANDS.values()}) == [f"cbr.cli.{s}" for s in modules]
    listed = build_parser()._subparsers._group_actions[0].choices   # the order --help lists them
    assert list(listed) == list(COMMANDS)
    for name, parser in listed.items():                              # each runs its module's handler
        assert parser.get_default("handler").__module__ == COMMANDS[name].__name__
