"""Hostile inputs, enumerated: bad configs, manifests, images, caches, model files, API calls and
command lines, each run against a fresh copy of a small library.

The promise checked for every one: a valid result with exit status 0 (or the API's value), or one
line with exit status 2 (a ``VCBRError`` from the API); never a traceback (an exception other than
``VCBRError``, or the CLI's internal-error status 70), never a hang (``TIMEOUT`` s), never NaN or
Inf printed with status 0, never garbage accepted (status 0 where the input must be refused),
never a wrong answer from a damaged cache, never a changed manifest, feedback log or new file in
the library after a refusal, and never a refusal that does not say what its input calls for
(each refused input names, as ``says``, a pattern its one line must match).

``python -m tests.hostile`` prints the counts table of docs/reliability.md (``--json``: every
case's outcome, expectation and error line); tests/test_hostile.py runs it under an
address-space limit and checks every input against its own expectation.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import logging
import math
import os
import random
import re
import signal
import sqlite3
import shutil
import struct
import sys
import tempfile
import time
import zipfile
import zlib
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import cv2
import numpy as np
import yaml

from tests.conftest import TOY_CONFIG, scene, write_library

TIMEOUT = 60                       # seconds before a case counts as a hang
PROGRESS = re.compile(r"\d+%\|.*\|")    # a tqdm progress bar, not a message
FAILURES = ("traceback", "hang", "nan", "accepted", "wrong", "changed", "multiline", "refused-valid",
            "unclear")


@dataclass
class Result:
    code: int                      # CLI exit status; the API: 0 (a value) or 2 (a VCBRError)
    out: str = ""
    err: str = ""
    value: Any = None


@dataclass
class Hostile:
    kind: str
    name: str
    run: Callable[[Path, Path], Result]          # (library folder, scratch folder)
    expect: str = "refused"                      # refused | ok | either
    check: Callable[[Result], bool] | None = None  # an ok result must pass it
    ok_codes: tuple[int, ...] = (0,)
    setup: Callable[[Path, Path], Any] | None = None   # makes the input, before the snapshot
    writes: bool = False           # a valid result may add cases (never change what was there)
    says: str | None = None        # a regex the one line of a refusal must match: the expected error


class Hang(Exception):
    pass


# -- running one input -------------------------------------------------------------------------
def cli(*argv: Any) -> Result:
    """``vcbr`` in this process: stdout, stderr (logging included) and the exit status."""
    from cbr.cli import main

    out, err = io.StringIO(), io.StringIO()
    logging.root.handlers.clear()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:    # argparse
            code = exc.code if isinstance(exc.code, int) else 2
    logging.root.handlers.clear()
    return Result(code, out.getvalue(), err.getvalue())


def api(fn: Callable[[], Any]) -> Result:
    """An API call: 0 with its value, or 2 with a VCBRError's message (anything else raises)."""
    from cbr.errors import VCBRError

    try:
        return Result(0, value=fn())
    except VCBRError as exc:
        return Result(2, err=f"error: {exc}")


def _precious(lib: Path) -> dict[str, str]:
    """What a refusal must not change: every file of the library but the disposable cache and
    the saved indexes (.vcbr-index/, rebuilt from the cases whenever missing or stale)."""
    out = {}
    for path in sorted(lib.rglob("*")):
        if path.relative_to(lib).parts[0] == ".vcbr-index":
            continue
        if path.is_file() and not path.name.startswith((".vcbr-cache.sqlite", ".vcbr.lock")):
            out[str(path.relative_to(lib))] = hashlib.sha1(path.read_bytes()).hexdigest()
    return out


def _non_finite(text: str) -> bool:
    words = set(text.replace(",", " ").replace(":", " ").lower().split())
    return bool(words & {"nan", "inf", "-inf", "infinity", "-infinity", "nan%"})


def _finite_value(value: Any) -> bool:
    from cbr.memory import Retrieval

    if isinstance(value, Retrieval):
        return all(math.isfinite(c.score) and all(map(math.isfinite, c.scores.values()))
                   for c in value.candidates)
    return True


def _changed(h: Hostile, ok: bool, before: dict[str, str], after: dict[str, str]) -> bool:
    """Whether precious files changed: a refusal changes nothing; a valid result of a command
    that writes may add files and rewrite the manifest, and changes nothing else."""
    if not (ok and h.writes):
        return after != before
    return any(after.get(k) != v for k, v in before.items() if k != "cases.yaml")


def error_lines(res: Result) -> list[str]:
    """The lines of stderr that are not warnings or progress bars: a refusal's one line."""
    return [line for line in res.err.splitlines()
            if line.strip() and "WARNING" not in line and not PROGRESS.search(line)]


def classify(h: Hostile, res: Result | None, error: str, changed: bool) -> str:
    if res is None:
        return error
    err_lines = error_lines(res)
    if res.code == 2:
        if len(err_lines) != 1 or "error" not in err_lines[0]:
            return "multiline"
        if changed:
            return "changed"
        if h.expect == "ok":
            return "refused-valid"
        if h.says is not None and not re.search(h.says, err_lines[0]):
            return "unclear"
        return "refused"
    if res.code in h.ok_codes:
        if _non_finite(res.out) or not _finite_value(res.value):
            return "nan"
        if h.expect == "refused":
            return "accepted"
        if h.check is not None and not h.check(res):
            return "wrong"
        return "changed" if changed else "ok"
    return "traceback" if res.code == 70 else f"exit-{res.code}"


def run_case(h: Hostile, template: Path, scratch: Path) -> dict[str, Any]:
    tmp = Path(tempfile.mkdtemp(dir=scratch))
    lib = tmp / "lib"
    shutil.copytree(template, lib, symlinks=True)
    if h.setup is not None:
        h.setup(lib, tmp)
    before = _precious(lib)

    def alarm(*_: Any) -> None:
        raise Hang()

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(TIMEOUT)
    res, error, detail = None, "", ""
    start = time.perf_counter()
    try:
        res = h.run(lib, tmp)
    except Hang:
        error = "hang"
    except Exception as exc:  # noqa: BLE001 - an exception is what is being counted
        error, detail = "traceback", f"{type(exc).__name__}: {str(exc)[:200]}"
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    seconds = time.perf_counter() - start
    ok = res is not None and res.code in h.ok_codes
    changed = lib.exists() and _changed(h, ok, before, _precious(lib))
    outcome = classify(h, res, error, changed)
    if res is not None and not detail:
        lines = error_lines(res) if res.code == 2 else []
        detail = (lines if len(lines) == 1 else res.err.strip().splitlines() or [""])[-1][:300]
    for child in tmp.iterdir():   # restore permissions a case took away, then clean up
        with contextlib.suppress(OSError):
            os.chmod(child, 0o755)
    shutil.rmtree(tmp, ignore_errors=True)
    return {"kind": h.kind, "name": h.name, "expect": h.expect, "says": h.says, "outcome": outcome,
            "code": None if res is None else res.code, "changed": changed, "detail": detail,
            "seconds": round(seconds, 3)}


# -- building blocks ---------------------------------------------------------------------------
def _png(img: np.ndarray) -> bytes:
    return cv2.imencode(".png", img)[1].tobytes()


def _jpg(img: np.ndarray) -> bytes:
    return cv2.imencode(".jpg", img)[1].tobytes()


def png_chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png_bomb(width: int = 16000, height: int = 16000) -> bytes:
    """A valid grey PNG of ``width`` x ``height`` zeros: a few hundred KB that decode to
    width * height bytes."""
    comp = zlib.compressobj(9)
    row = bytes(width + 1)
    parts = [comp.compress(row) for _ in range(height)] + [comp.flush()]
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr) + png_chunk(b"IDAT", b"".join(parts))
            + png_chunk(b"IEND", b""))


def jpeg_header(width: int, height: int) -> bytes:
    """A JPEG start (SOI, SOF0) that claims ``width`` x ``height`` and then ends."""
    sof = struct.pack(">BHHB", 8, height, width, 1) + bytes([1, 0x11, 0])
    return b"\xff\xd8" + b"\xff\xc0" + struct.pack(">H", len(sof) + 2) + sof + b"\xff\xd9"


TARGET = {"dark": (scene(71, 140), scene(72, 60, shift=20))}


def target_files(tmp: Path) -> tuple[Path, Path]:
    si, sf = tmp / "si.png", tmp / "sf.png"
    if not si.exists():
        cv2.imwrite(str(si), TARGET["dark"][0])
        cv2.imwrite(str(sf), TARGET["dark"][1])
    return si, sf


def toy_config(tmp: Path, doc: Any = None, name: str = "toy.yaml") -> Path:
    path = tmp / name
    path.write_text(yaml.safe_dump(doc if doc is not None else TOY_CONFIG))
    return path


def retrieve(lib: Path, tmp: Path, *extra: Any, config: Path | None = None) -> Result:
    si, sf = target_files(tmp)
    return cli("retrieve", lib, "--initial", si, "--final", sf, "--json",
               "--config", config or toy_config(tmp), *extra)


def top_is_dark(res: Result) -> bool:
    try:
        return json.loads(res.out)["results"][0]["candidates"][0]["label"] == "dark"
    except (ValueError, KeyError, IndexError):
        return False


def edit_manifest(lib: Path, fn: Callable[[dict], Any]) -> None:
    doc = yaml.safe_load((lib / "cases.yaml").read_text())
    fn(doc)
    (lib / "cases.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))


# -- the inputs --------------------------------------------------------------------------------
BAD_PARAMS = {
    "fractal": {
        "block_sizes": [[0], [-4], ["a"], [1], [2], [100000], 1.5, "x", [6] * 40, [float("nan")], [7.5]],
        "levels": [0, -1, 1000, 1.5, "7", True, float("nan"), float("inf")],
        "min_block": [0, 1, 10**9],
        "working_size": [[0, 0], [100000, 100000], [300], [300, 180, 3], "300x180",
                         [float("nan"), 180], [4096, 4096]],
        "stride": [-1, 10**6],
        "contraction": [-1.0, 2.0, float("nan")],
        "shift_step": [0.0, -1.0, float("inf")],
        "position_step": [0.0],
        "alpha": [float("nan"), -1.0, float("inf")],
        "beta": [float("nan")],
        "tie_weight": [-1.0],
        "dense_fraction": [2.0],
        "max_shake": [1000.0, -1.0, 80.0],
        "transforms": ["all", 8],
        "search": ["x"],
        "colour": [1],
        "features": ["x", ["Q"], 5, [[[]]], ["K+"]],
        "mutual": ["yes"],
        "register": [3],
        "salience": [None],
    },
    "sift-matching": {
        "nfeatures": [-1, 10**9],
        "n_octave_layers": [0, 100],
        "contrast_threshold": [-1.0, float("nan")],
        "edge_threshold": [0.0],
        "sigma": [0.0, float("nan")],
        "matcher": ["flann"],
        "ratio": [0.0, 2.0, float("nan")],
        "ransac_threshold": [0.0],
        "min_verify": [0],
        "score": ["x"],
        "working_size": [[0, 0], [8192, 8192]],
    },
    "sift-transformation": {
        "blur_levels": [0, 100000, -1],
        "w_loc": [float("nan"), float("inf"), -1.0],
        "w_ang": [float("nan")],
        "w_len": [-1.0],
        "combine_levels": ["x"],
    },
}

BAD_CONFIG_DOCS: dict[str, Any] = {
    "combine weight NaN": {"strategies": {"test-histogram": {}, "fractal": {"levels": 1}},
                           "combine": {"weights": {"fractal": float("nan")}}},
    "combine weight Inf": {"strategies": {"test-histogram": {}, "fractal": {"levels": 1}},
                           "combine": {"weights": {"fractal": float("inf")}}},
    "combine weight -1": {"strategies": {"test-histogram": {}}, "combine": {"weights": {"test-histogram": -1}}},
    "combine weight text": {"strategies": {"test-histogram": {}}, "combine": {"weights": {"test-histogram": "a"}}},
    "combine weights all 0": {"strategies": {"test-histogram": {}, "fractal": {"levels": 1}},
                              "combine": {"method": "weighted",
                                          "weights": {"test-histogram": 0, "fractal": 0}}},
    "combine weights a list": {"strategies": {"test-histogram": {}}, "combine": {"weights": [1]}},
    "rrf_k 0": {"strategies": {"test-histogram": {}}, "combine": {"method": "rrf", "rrf_k": 0}},
    "rrf_k NaN": {"strategies": {"test-histogram": {}}, "combine": {"method": "rrf", "rrf_k": float("nan")}},
    "combine method unknown": {"strategies": {"test-histogram": {}}, "combine": {"method": "vote"}},
    "normalise unknown": {"strategies": {"test-histogram": {}}, "combine": {"normalise": "l2"}},
    "single strategy not configured": {"strategies": {"test-histogram": {}},
                                       "combine": {"method": "single", "strategy": "fractal"}},
    "selector power NaN": {"strategies": {"test-histogram": {}}, "combine": {"method": "selector"},
                           "selector": {"kind": "learned", "model": "m.json", "power": float("nan")}},
    "selector power for rules": {"strategies": {"test-histogram": {}}, "combine": {"method": "selector"},
                                 "selector": {"kind": "rules", "power": 2}},
    "selector power 0": {"strategies": {"test-histogram": {}},
                         "selector": {"kind": "learned", "model": "m.json", "power": 0}},
    "selector power 1e9": {"strategies": {"test-histogram": {}},
                           "selector": {"kind": "learned", "model": "m.json", "power": 1e9}},
    "selector kind unknown": {"strategies": {"test-histogram": {}}, "selector": {"kind": "oracle"}},
    "rule weight NaN": {"strategies": {"test-histogram": {}}, "combine": {"method": "selector"},
                        "selector": {"kind": "rules", "rules": [{"when": {"collapse": [0, 1]},
                                                                "weights": {"test-histogram": float("nan")}}]}},
    "rule weight text": {"strategies": {"test-histogram": {}}, "combine": {"method": "selector"},
                         "selector": {"kind": "rules", "rules": [{"when": {"collapse": [0, 1]},
                                                                 "weights": {"test-histogram": "a"}}]}},
    "rule bound NaN": {"strategies": {"test-histogram": {}}, "combine": {"method": "selector"},
                       "selector": {"kind": "rules", "rules": [{"when": {"collapse": [float("nan"), 1]},
                                                               "use": "test-histogram"}]}},
    "rule weights a list": {"strategies": {"test-histogram": {}}, "combine": {"method": "selector"},
                            "selector": {"kind": "rules", "default": {"weights": [1]}}},
    "model file missing": {"strategies": {"test-histogram": {}}, "combine": {"method": "selector"},
                           "selector": {"kind": "learned", "model": "none.json"}},
    "reuse method unknown": {"strategies": {"test-histogram": {}}, "reuse": {"method": "affine"}},
    "reuse min_inliers 0": {"strategies": {"test-histogram": {}},
                            "reuse": {"method": "sift-similarity", "min_inliers": 0}},
    "reuse scale_range [2, 3]": {"strategies": {"test-histogram": {}},
                                 "reuse": {"method": "sift-similarity", "scale_range": [2, 3]}},
    "reuse scale_range NaN": {"strategies": {"test-histogram": {}},
                              "reuse": {"method": "sift-similarity", "scale_range": [float("nan"), 2]}},
    "reuse scale_range [0, 1]": {"strategies": {"test-histogram": {}},
                                 "reuse": {"method": "sift-similarity", "scale_range": [0, 1]}},
    "reuse ratio 5": {"strategies": {"test-histogram": {}}, "reuse": {"method": "sift-similarity", "ratio": 5}},
    "reuse max_side 0": {"strategies": {"test-histogram": {}},
                         "reuse": {"method": "sift-similarity", "max_side": 0}},
    "strategies empty": {"strategies": {}},
    "strategies a list": {"strategies": ["fractal"]},
    "strategy params a list": {"strategies": {"fractal": [1]}},
    "strategy name an int": {"strategies": {1: {}}},
    "unknown top-level key": {"strategies": {"test-histogram": {}}, "combin": {}},
    "a list": [1, 2],
    "a number": 3,
    "bins NaN (third-party, no range)": {"strategies": {"test-histogram": {"bins": float("nan")}}},
}

# What the one line of each refusal must say (a regex): the key, the value and what is wrong.
CONFIG_SAYS: dict[str, str] = {
    "combine weight NaN": r"combine\.weights\.fractal must be a finite number >= 0, not nan",
    "combine weight Inf": r"combine\.weights\.fractal must be a finite number >= 0, not inf",
    "combine weight -1": r"combine\.weights\.test-histogram must be a finite number >= 0, not -1",
    "combine weight text": r"combine\.weights\.test-histogram must be a finite number >= 0, not 'a'",
    "combine weights all 0": r"combine\.weights are all 0",
    "combine weights a list": r"combine\.weights must map strategy names to numbers",
    "rrf_k 0": r"combine\.rrf_k must be a finite number > 0, not 0",
    "rrf_k NaN": r"combine\.rrf_k must be a finite number > 0, not nan",
    "combine method unknown": r"combine\.method 'vote' is unknown; valid: .*weighted",
    "normalise unknown": r"combine\.normalise 'l2' is unknown; valid: minmax, rank, zscore",
    "single strategy not configured": r"combine\.strategy 'fractal' is not configured",
    "selector power NaN": r"selector\.power must be a number in \(0, 64\], not nan",
    "selector power for rules": r"selector: unknown key\(s\) \['power'\]",
    "selector power 0": r"selector\.power must be a number in \(0, 64\], not 0",
    "selector power 1e9": r"selector\.power must be a number in \(0, 64\]",
    "selector kind unknown": r"unknown selector kind 'oracle'; valid: learned, rules",
    "rule weight NaN": r"selector\.rules\[0\]\.weights\.test-histogram must be a finite number >= 0, not nan",
    "rule weight text": r"selector\.rules\[0\]\.weights\.test-histogram must be a finite number >= 0, not 'a'",
    "rule bound NaN": r"selector\.rules\[0\]\.when\.collapse must be \[low, high\] of finite numbers",
    "rule weights a list": r"selector\.default\.weights must map strategy names to numbers",
    "model file missing": r"selector model not found: .*none\.json",
    "reuse method unknown": r"unknown reuse method 'affine'; valid: sift-similarity",
    "reuse min_inliers 0": r"reuse method sift-similarity: parameter 'min_inliers' = 0 is outside",
    "reuse scale_range [2, 3]": r"parameter 'scale_range' must be \[low, high\] with low <= 1 <= high",
    "reuse scale_range NaN": r"parameter 'scale_range' = \[nan, 2\] is outside",
    "reuse scale_range [0, 1]": r"parameter 'scale_range' = \[0, 1\] is outside",
    "reuse ratio 5": r"parameter 'ratio' = 5\.0 is outside",
    "reuse max_side 0": r"parameter 'max_side' = 0 is outside",
    "strategies empty": r"'strategies' must map at least one strategy name .*valid names: .*fractal",
    "strategies a list": r"'strategies' must map at least one strategy name",
    "strategy params a list": r"strategies\.fractal: parameters must be a mapping",
    "strategy name an int": r"unknown strategy 1; valid: .*fractal",
    "unknown top-level key": r"unknown key\(s\) \['combin'\]; valid: .*combine",
    "a list": r"a config must be a mapping",
    "a number": r"a config must be a mapping",
    "bins NaN (third-party, no range)": r"strategy test-histogram: parameter 'bins' must be an integer, not nan",
}

BAD_CONFIG_TEXTS: dict[str, bytes] = {
    "not UTF-8": b"strategies:\n  fractal: {levels: 3}\n# \xff\xfe\xfa\n",
    "not YAML": b"strategies: [",
    "nested 100000 deep": b"[" * 100000 + b"]" * 100000,
    "nested mappings 5000 deep": b"a: " * 5000 + b"1",
    "empty": b"",
    "binary junk": bytes(random.Random(1).randrange(256) for _ in range(4096)),
    "a python tag": b"strategies: !!python/object/apply:os.system ['true']",
    "2 MB": b"strategies: {test-histogram: {}}\n" + b"#" * (2 << 20),
    "billion laughs": b"a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
                      b"c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c]\n"
                      b"strategies: {test-histogram: {}}\n",
}
CONFIG_TEXT_SAYS: dict[str, str] = {
    "not UTF-8": r"bad\.yaml: not UTF-8 text",
    "not YAML": r"bad\.yaml: not valid YAML",
    "nested 100000 deep": r"bad\.yaml: nested too deeply",
    "nested mappings 5000 deep": r"bad\.yaml: not valid YAML",
    "empty": r"bad\.yaml: a config must be a mapping",
    "binary junk": r"bad\.yaml: (a config must be a mapping|not valid YAML|not UTF-8)",
    "a python tag": r"bad\.yaml: not valid YAML: could not determine a constructor for the tag .*python",
    "2 MB": r"bad\.yaml: a config file of \d+ bytes is too large",
    "billion laughs": r"bad\.yaml: unknown key\(s\) \['a', 'b', 'c', 'd'\]",
}

# Refusals whose line does not yet say what is wrong with the input (no key, or no reason): the
# regex is what they say now. The test fails when one of them starts to say more (then move it
# to the patterns above), so the list only shrinks.
UNCLEAR: dict[str, str] = {}   # input name -> the vague line it gives (none at present)

VALID_EDGE_CONFIGS: dict[str, Any] = {
    "fractal, one level of 60 px": {"strategies": {"fractal": {"block_sizes": [60]}}},
    "fractal, 2 levels dense": {"strategies": {"fractal": {"levels": 2, "min_block": 30, "search": "dense"}}},
    "sift-transformation, one blur level": {"strategies": {"sift-transformation": {"blur_levels": 1}}},
    "weights 0 and 1": {"strategies": {"test-histogram": {}, "fractal": {"levels": 1}},
                        "combine": {"weights": {"test-histogram": 1, "fractal": 0}}},
    "rrf": {"strategies": {"test-histogram": {}, "fractal": {"levels": 1}}, "combine": {"method": "rrf"}},
}


def config_cases() -> list[Hostile]:
    cases = []
    for strategy, params in BAD_PARAMS.items():
        for key, values in params.items():
            for value in values:
                doc = {"strategies": {strategy: {key: value}}}
                name = f"{strategy}.{key} = {value!r}"[:80]
                says = UNCLEAR.get(name, rf"toy\.yaml: strategy {strategy}: (parameter '{key}'|these "
                                         r"parameters need about [\d.]+ GiB of memory, more than the budget)")
                cases.append(Hostile("config", name, lambda lib, tmp, doc=doc: retrieve(
                    lib, tmp, config=toy_config(tmp, doc)), says=says))
    for name, doc in BAD_CONFIG_DOCS.items():
        cases.append(Hostile("config", name, lambda lib, tmp, doc=doc: retrieve(
            lib, tmp, config=toy_config(tmp, doc)), says=CONFIG_SAYS[name]))
    for name, text in BAD_CONFIG_TEXTS.items():
        def run(lib: Path, tmp: Path, text: bytes = text) -> Result:
            (tmp / "bad.yaml").write_bytes(text)
            return retrieve(lib, tmp, config=tmp / "bad.yaml")
        cases.append(Hostile("config", f"file: {name}", run, says=CONFIG_TEXT_SAYS[name]))
    cases.append(Hostile("config", "file: a directory", lambda lib, tmp: retrieve(lib, tmp, config=tmp),
                         says=r"config file not found"))
    for name, doc in VALID_EDGE_CONFIGS.items():
        cases.append(Hostile("config", f"valid: {name}", lambda lib, tmp, doc=doc: retrieve(
            lib, tmp, config=toy_config(tmp, doc)), expect="ok", check=top_is_dark))
    return cases


def manifest_cases() -> list[Hostile]:
    edits: dict[str, Callable[[dict], Any]] = {
        "id missing": lambda d: d["cases"][0].pop("id"),
        "id empty": lambda d: d["cases"][0].update(id=""),
        "id an int": lambda d: d["cases"][0].update(id=3),
        "id duplicate": lambda d: d["cases"][1].update(id=d["cases"][0]["id"]),
        "label missing": lambda d: d["cases"][0].pop("label"),
        "label a list": lambda d: d["cases"][0].update(label=["a"]),
        "initial absolute": lambda d: d["cases"][0].update(initial="/etc/passwd"),
        "initial outside": lambda d: d["cases"][0].update(initial="../../x.png"),
        "initial missing file": lambda d: d["cases"][0].update(initial="none.png"),
        "initial a number": lambda d: d["cases"][0].update(initial=5),
        "initial the folder": lambda d: d["cases"][0].update(initial="."),
        "trajectory missing file": lambda d: d["cases"][0].update(trajectory="none.csv"),
        "objects a string": lambda d: d["cases"][0].update(objects="box"),
        "objects of numbers": lambda d: d["cases"][0].update(objects=[1, 2]),
        "group a list": lambda d: d["cases"][0].update(group=[1]),
        "object_features a list": lambda d: d["cases"][0].update(object_features=[1]),
        "parameters NaN": lambda d: d["cases"][0].update(parameters={"speed": float("nan")}),
        "metadata NaN": lambda d: d["cases"][0].update(weight=float("nan")),
        "metadata Inf": lambda d: d["cases"][0].update(weight=float("inf")),
        "metadata 100 deep": lambda d: d["cases"][0].update(deep=_nested(100)),
        "metadata int key": lambda d: d["cases"][0].update(extra={1: "a"}),
        "case a string": lambda d: d["cases"].__setitem__(0, "box"),
        "cases a mapping": lambda d: d.update(cases={"a": 1}),
        "unknown top-level key": lambda d: d.update(version=2),
        "name a list": lambda d: d.update(name=[1]),
        "name an ANSI escape": lambda d: d.update(name="lib\x1b[2Jname"),
        "name a newline": lambda d: d.update(name="lib\nname"),
        "name 10,000 characters": lambda d: d.update(name="n" * 10_000),
        "id of spaces": lambda d: d["cases"][0].update(id="   "),
        "label of spaces": lambda d: d["cases"][0].update(label="   "),
        "objects an ANSI escape": lambda d: d["cases"][0].update(objects=["box\x1b[31m"]),
        "objects a NUL": lambda d: d["cases"][0].update(objects=["a\x00b"]),
        "objects 10,000 characters": lambda d: d["cases"][0].update(objects=["o" * 10_000]),
    }
    edit_says = {
        "id missing": r"case #1: field 'id' must be a non-empty string",
        "id empty": r"case #1: field 'id' must be a non-empty string",
        "id an int": r"case #1: field 'id' must be a non-empty string",
        "id duplicate": r"case dark/000: field 'id' is a duplicate",
        "label missing": r"case dark/000: field 'label' is missing",
        "label a list": r"case dark/000: field 'label' must be a non-empty string",
        "initial absolute": r"field 'initial': path '/etc/passwd' must be relative to the library folder",
        "initial outside": r"field 'initial': path '\.\./\.\./x\.png' leaves the library folder",
        "initial missing file": r"field 'initial': image none\.png not found",
        "initial a number": r"field 'initial': must be a relative path string",
        "initial the folder": r"field 'initial': image \. not found",
        "trajectory missing file": r"field 'trajectory': file none\.csv not found",
        "objects a string": r"field 'objects' must be a list of strings",
        "objects of numbers": r"field 'objects' must be a list of strings",
        "group a list": r"field 'group' must be a string",
        "object_features a list": r"field 'object_features' must be a mapping",
        "parameters NaN": r"field 'parameters'\.speed: nan is not a finite number",
        "metadata NaN": r"field 'weight': nan is not a finite number",
        "metadata Inf": r"field 'weight': inf is not a finite number",
        "metadata 100 deep": r"field 'deep': nested too deeply",
        "metadata int key": r"field 'extra': key 1 must be a string",
        "case a string": r"cases\.yaml: case #1 must be a mapping, not str",
        "cases a mapping": r"cases\.yaml: 'cases' must be a list",
        "unknown top-level key": r"cases\.yaml: unknown key\(s\) \['version'\]; valid: cases",
        "name a list": r"cases\.yaml: 'name' must be a string",
        "name an ANSI escape": r"cases\.yaml: 'name' must be printable text: 'lib\\x1b\[2Jname' holds",
        "name a newline": r"cases\.yaml: 'name' must be printable text",
        "name 10,000 characters": r"cases\.yaml: 'name' is 10000 characters long, 256 at most",
        "id of spaces": r"field 'id' must not be blank",
        "label of spaces": r"case dark/000: field 'label' must not be blank",
        "objects an ANSI escape": r"case dark/000: field 'objects' must be printable text: 'box\\x1b\[31m'",
        "objects a NUL": r"case dark/000: field 'objects' must be printable text",
        "objects 10,000 characters": r"case dark/000: field 'objects' is 10000 characters long, 128 at most",
    }
    texts = {
        "not UTF-8": b"name: toy\ncases: []\n# \xff\xfe\n",
        "not YAML": b"cases: [",
        "a list": b"- 1\n- 2\n",
        "nested 100000 deep": b"[" * 100000 + b"]" * 100000,
        "nested mappings 5000 deep": b"a: " * 5000 + b"1",
        "binary junk": bytes(random.Random(2).randrange(256) for _ in range(4096)),
        "billion laughs in metadata": (b"name: toy\ncases:\n- id: a\n  label: x\n  initial: dark/000/initial.png\n"
                                       b"  final: dark/000/final.png\n  a: &a [x, x, x, x, x, x, x, x, x, x]\n"
                                       b"  b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
                                       b"  c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\n"
                                       b"  d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
                                       b"  e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]\n"
                                       b"  f: [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n"),
    }
    texts["an integer of 100,000 digits in an entry"] = (
        b"name: toy\ncases:\n- id: a\n  label: x\n  initial: dark/000/initial.png\n"
        b"  final: dark/000/final.png\n  orientation: " + b"9" * 100_000 + b"\n")
    text_says = {
        "an integer of 100,000 digits in an entry": r"cases\.yaml: not valid YAML: Exceeds the limit",
        "not UTF-8": r"cases\.yaml: not UTF-8 text",
        "not YAML": r"cases\.yaml: not valid YAML",
        "a list": r"cases\.yaml: must be a mapping with 'name' and 'cases'",
        "nested 100000 deep": r"cases\.yaml: (not valid YAML|nested too deeply)",
        "nested mappings 5000 deep": r"cases\.yaml: (not valid YAML|nested too deeply)",
        "binary junk": r"cases\.yaml: (not valid YAML|not UTF-8)",
        "billion laughs in metadata": r"case a: field '\w': nested too deeply or too large",
    }
    cases = []
    def command(which: str) -> Callable[[Path, Path], Result]:
        def run(lib: Path, tmp: Path) -> Result:
            if which == "info":
                return cli("info", lib, "--config", toy_config(tmp))
            if which == "retrieve":
                return retrieve(lib, tmp)
            if which == "evaluate":
                return cli("evaluate", lib, "--config", toy_config(tmp))
            if which == "meta fit":
                return cli("meta", "fit", lib, "-o", tmp / "m.json", "--config", toy_config(tmp))
            si, sf = target_files(tmp)
            return cli("retain", lib, "--initial", si, "--final", sf, "--label", "dark",
                       "--id", "new/1", "--config", toy_config(tmp))
        return run

    for name, edit in edits.items():
        for which in ("info", "retrieve", "retain"):
            cases.append(Hostile("manifest", f"{name} ({which})", command(which),
                                 setup=lambda lib, tmp, edit=edit: edit_manifest(lib, edit),
                                 says=edit_says[name]))
    for name, text in texts.items():
        for which in ("info", "retain"):
            cases.append(Hostile("manifest", f"file {name} ({which})", command(which),
                                 setup=lambda lib, tmp, text=text: (lib / "cases.yaml").write_bytes(text),
                                 says=text_says[name]))
    for name, data in image_bytes().items():
        if name not in VALID_IMAGES:   # the case is set aside with one warning saying why, not a wedge
            aside = r"WARNING: case dark/000 is set aside: case dark/000: field 'initial': .*" + IMAGE_SAYS[name]
            cases.append(Hostile("manifest", f"case image: {name}", command("info"), setup=lambda lib, tmp, data=data:
                                 (lib / "dark" / "000" / "initial.png").write_bytes(data), expect="ok",
                                 check=lambda res, aside=aside: bool(re.search(aside, res.err)) and
                                 "set aside dark/000" in res.out))

    def trajectory(text: str) -> Callable[[Path, Path], Any]:
        def setup(lib: Path, tmp: Path) -> None:
            (lib / "t.csv").write_text(text)
            edit_manifest(lib, lambda d: d["cases"][0].update(trajectory="t.csv"))
        return setup

    finite = r"holds NaN or infinite values"
    header = r"must have a header line naming its columns \(x, y\[, \.\.\.\]\), then rows"
    for name, (text, says) in {"NaN": ("x,y\n1,2\nnan,3\n", finite),
                               "text": ("x,y\na,b\n", r"trajectory .*: line 2: 'a' is not a number"),
                               "one column": ("x\n1\n2\n", header), "empty": ("", header),
                               "header only": ("x,y\n", r"has a header but no rows"), "Inf": ("x,y\n1,inf\n", finite),
                               "ragged": ("x,y\n1,2\n3\n", r"trajectory .*: line 3 has 1 value; the header names 2"),
                               "no header": ("1,2\n3,4\n", header),
                               "header of other width": ("x,y,z,gripper\n1,2\n", r"line 2 has 2 values; the header "
                                                         "names 4 columns")}.items():
        cases.append(Hostile("manifest", f"trajectory: {name}", command("info"), setup=trajectory(text),
                             says=r"case dark/000: field 'trajectory': .*" + says))
    empty = lambda lib, tmp: (lib / "cases.yaml").write_text("")  # noqa: E731
    one = lambda lib, tmp: edit_manifest(lib, lambda d: d.update(cases=d["cases"][:1]))  # noqa: E731
    none = lambda lib, tmp: (lib / "cases.yaml").write_text("name: lib\ncases: []\n")  # noqa: E731
    for which, says in (("retrieve", r"cases.yaml: is empty"), ("evaluate", r"cases.yaml: is empty"),
                        ("meta fit", r"cases.yaml: is empty")):
        cases.append(Hostile("manifest", f"an empty manifest file ({which})", command(which), setup=empty, says=says))
    for which, says in (("retrieve", r"the case memory lib is empty"), ("evaluate", r"the library lib is empty"),
                        ("meta fit", r"the library lib has 0 case\(s\); fitting the selector needs \d+ at least")):
        cases.append(Hostile("manifest", f"a manifest of no cases ({which})", command(which), setup=none, says=says))
    cases.append(Hostile("manifest", "one case (meta fit)", command("meta fit"), setup=one,
                         says=r"the library toy has 1 case\(s\); fitting the selector needs \d+ at least"))
    cases.append(Hostile("manifest", "one case (evaluate)", command("evaluate"), setup=one, expect="either"))
    return cases


def _nested(depth: int) -> Any:
    out: Any = 1
    for _ in range(depth):
        out = [out]
    return out


VALID_IMAGES = ("16-bit PNG", "grey PNG", "RGBA PNG", "WebP", "BMP bottom-up", "TIFF", "PPM",
                "JPEG progressive")
UNKNOWN_FORMAT = r"cannot decode image: \S+ \(not a PNG, JPEG, .* file whose header states its size"
UNDECODABLE = r"cannot decode image: \S+$"
TOO_LARGE = r"image \S+ is \d+ x \d+ px, more than the limit of 40000000 pixels"
TOO_SMALL = r"image of \dx\d px is too small \(8 px at least\)"
IMAGE_SAYS = {   # what the refusal of each invalid image of image_bytes() says
    "zero bytes": UNKNOWN_FORMAT, "random bytes": UNKNOWN_FORMAT, "text": UNKNOWN_FORMAT,
    "truncated PNG": UNDECODABLE, "truncated JPEG": UNDECODABLE, "PNG signature only": UNKNOWN_FORMAT,
    "PNG header of 16000 x 16000, no data": TOO_LARGE,
    "PNG of 16000 x 16000 zeros (a decompression bomb)": TOO_LARGE, "PNG of 20 x 5000000": TOO_LARGE,
    "JPEG claiming 65000 x 65000": TOO_LARGE, "JPEG claiming 0 x 0": UNKNOWN_FORMAT,
    "PNM claiming 100000 x 100000": TOO_LARGE, "BMP claiming 2^31 wide": TOO_LARGE,
    "1 x 1 PNG": TOO_SMALL, "4 x 4 PNG": TOO_SMALL, "GIF claiming 65535 x 65535": TOO_LARGE,
    "JPEG 2000": UNKNOWN_FORMAT, "PNG with a flipped bit in the data": UNDECODABLE,
}


def image_bytes() -> dict[str, bytes]:
    img = scene(71, 140)
    png = _png(img)
    jpg = _jpg(img)
    return {
        "zero bytes": b"",
        "random bytes": bytes(random.Random(3).randrange(256) for _ in range(5000)),
        "text": b"not an image at all\n" * 10,
        "truncated PNG": png[: len(png) // 3],
        "truncated JPEG": jpg[: len(jpg) // 3],
        "PNG signature only": png[:8],
        "PNG header of 16000 x 16000, no data": png[:16] + struct.pack(">II", 16000, 16000) + png[24:33],
        "PNG of 16000 x 16000 zeros (a decompression bomb)": PNG_BOMB,
        "PNG of 20 x 5000000": png[:16] + struct.pack(">II", 20, 5_000_000) + png[24:],
        "JPEG claiming 65000 x 65000": jpeg_header(65000, 65000),
        "JPEG claiming 0 x 0": jpeg_header(0, 0),
        "PNM claiming 100000 x 100000": b"P6\n100000 100000\n255\n" + bytes(100),
        "BMP claiming 2^31 wide": b"BM" + bytes(16) + struct.pack("<ii", 2**31 - 1, 10) + bytes(40),
        "1 x 1 PNG": _png(np.zeros((1, 1, 3), np.uint8)),
        "4 x 4 PNG": _png(np.zeros((4, 4, 3), np.uint8)),
        "GIF claiming 65535 x 65535": b"GIF89a" + struct.pack("<HH", 65535, 65535) + bytes(20),
        "JPEG 2000": b"\x00\x00\x00\x0cjP  \r\n\x87\n" + bytes(100),
        "PNG with a flipped bit in the data": png[:60] + bytes([png[60] ^ 0xFF]) + png[61:],
        "16-bit PNG": _png((img.astype(np.uint16) * 257)),
        "grey PNG": _png(cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)),
        "RGBA PNG": _png(cv2.cvtColor(img, cv2.COLOR_BGR2BGRA)),
        "WebP": cv2.imencode(".webp", img)[1].tobytes(),
        "BMP bottom-up": cv2.imencode(".bmp", img)[1].tobytes(),
        "TIFF": cv2.imencode(".tiff", img)[1].tobytes(),
        "PPM": cv2.imencode(".ppm", img)[1].tobytes(),
        "JPEG progressive": cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_PROGRESSIVE, 1])[1].tobytes(),
    }


PNG_BOMB = b""


def image_cases() -> list[Hostile]:
    cases = []
    for name, data in image_bytes().items():
        def run(lib: Path, tmp: Path, data: bytes = data) -> Result:
            si, sf = target_files(tmp)
            bad = tmp / "bad.img"
            bad.write_bytes(data)
            return cli("retrieve", lib, "--initial", bad, "--final", sf, "--json",
                       "--config", toy_config(tmp))
        valid = name in VALID_IMAGES
        says = None if valid else IMAGE_SAYS[name]
        cases.append(Hostile("image", f"target: {name}", run, expect="ok" if valid else "refused", says=says))

        def run_retain(lib: Path, tmp: Path, data: bytes = data) -> Result:
            si, sf = target_files(tmp)
            bad = tmp / "bad.png"
            bad.write_bytes(data)
            return cli("retain", lib, "--initial", si, "--final", bad, "--label", "x",
                       "--config", toy_config(tmp))
        cases.append(Hostile("image", f"retain: {name}", run_retain, expect="ok" if valid else "refused",
                             writes=True, says=says))
    cases.append(Hostile("image", "target: a directory", lambda lib, tmp: cli(
        "retrieve", lib, "--initial", tmp, "--final", tmp, "--config", toy_config(tmp)),
        says=r"--initial: \S+ is not a regular file \(a folder\)"))
    cases.append(Hostile("image", "target: /dev/zero", lambda lib, tmp: cli(
        "retrieve", lib, "--initial", "/dev/zero", "--final", target_files(tmp)[1], "--config", toy_config(tmp)),
        says=r"--initial: /dev/zero is not a regular file \(a character device\)"))

    def fifo_target(lib: Path, tmp: Path) -> Result:
        os.mkfifo(tmp / "pipe.png")
        return cli("retrieve", lib, "--initial", tmp / "pipe.png", "--final", target_files(tmp)[1],
                   "--config", toy_config(tmp))
    cases.append(Hostile("image", "target: a FIFO", fifo_target,
                         says=r"--initial: \S+pipe\.png is not a regular file \(a FIFO\)"))
    cases.append(Hostile("image", "target: a missing file", lambda lib, tmp: cli(
        "retrieve", lib, "--initial", tmp / "none.png", "--final", tmp / "none.png",
        "--config", toy_config(tmp)), says=r"--initial: image not found: \S+none\.png"))
    return cases


# -- the cache ---------------------------------------------------------------------------------
def _blob_update(lib: Path, blob: Any) -> None:
    db = sqlite3.connect(lib / ".vcbr-cache.sqlite")
    with db:
        db.execute("UPDATE representations SET blob = ?", (blob,))
    db.close()


def _npz(**arrays: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return buf.getvalue()


def zip_bomb(declared: int = 8 << 30) -> bytes:
    """An .npz whose one member is 300 KB of deflated zeros that inflate to 300 MB, with an
    array header declaring ``declared`` bytes."""
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(header, {"descr": "<f8", "fortran_order": False,
                                                  "shape": (declared // 8,)})
    comp = zlib.compressobj(9, zlib.DEFLATED, -15)
    chunk = bytes(1 << 20)
    body = [comp.compress(header.getvalue())] + [comp.compress(chunk) for _ in range(300)]
    body.append(comp.flush())
    data = b"".join(body)
    size = len(header.getvalue()) + 300 * (1 << 20)
    crc = 0   # never checked: the declared sizes refuse it first
    name = b"i.npy"
    local = struct.pack("<4sHHHHHIIIHH", b"PK\x03\x04", 20, 0, 8, 0, 0, crc, len(data), size & 0xFFFFFFFF,
                        len(name), 0) + name
    central = struct.pack("<4sHHHHHHIIIHHHHHII", b"PK\x01\x02", 20, 20, 0, 8, 0, 0, crc, len(data),
                          size & 0xFFFFFFFF, len(name), 0, 0, 0, 0, 0, 0) + name
    end = struct.pack("<4sHHHHIIH", b"PK\x05\x06", 0, 0, 1, 1, len(central), len(local) + len(data), 0)
    return local + data + central + end


def overwrite_pages(path: Path, every: int = 4096, width: int = 64) -> None:
    data = bytearray(path.read_bytes())
    rng = random.Random(4)
    for start in range(every, len(data), every):
        data[start:start + width] = bytes(rng.randrange(256) for _ in range(min(width, len(data) - start)))
    path.write_bytes(bytes(data))


CACHE_DAMAGE: dict[str, Callable[[Path], Any]] = {
    "deleted": lambda lib: (lib / ".vcbr-cache.sqlite").unlink(),
    "empty file": lambda lib: (lib / ".vcbr-cache.sqlite").write_bytes(b""),
    "random bytes": lambda lib: (lib / ".vcbr-cache.sqlite").write_bytes(
        bytes(random.Random(5).randrange(256) for _ in range(20000))),
    "truncated to half": lambda lib: (lib / ".vcbr-cache.sqlite").write_bytes(
        (lib / ".vcbr-cache.sqlite").read_bytes()[: (lib / ".vcbr-cache.sqlite").stat().st_size // 2]),
    "garbage in every page header": lambda lib: overwrite_pages(lib / ".vcbr-cache.sqlite"),
    "garbage in the file header": lambda lib: (lib / ".vcbr-cache.sqlite").write_bytes(
        b"\x13" * 100 + (lib / ".vcbr-cache.sqlite").read_bytes()[100:]),
    "a folder in its place": lambda lib: ((lib / ".vcbr-cache.sqlite").unlink(),
                                          (lib / ".vcbr-cache.sqlite").mkdir()),
    "another schema version": lambda lib: _sql(lib, "UPDATE meta SET value = '0' WHERE key = 'schema'"),
    "the table dropped": lambda lib: _sql(lib, "DROP TABLE representations"),
    "a column dropped": lambda lib: _sql(lib, "ALTER TABLE representations DROP COLUMN created"),
    "blobs of random bytes": lambda lib: _blob_update(lib, bytes(random.Random(6).randrange(256) for _ in range(300))),
    "blobs of another layout": lambda lib: _blob_update(lib, _npz(other=np.zeros(3))),
    "blobs of the right fields, wrong shape": lambda lib: _blob_update(lib, _npz(i=np.zeros(3), f=np.zeros(3))),
    "blobs with NaN": lambda lib: _blob_update(lib, _npz(i=np.full(16, np.nan), f=np.zeros(16))),
    "blobs declaring 8 GB (a zip bomb)": lambda lib: _blob_update(lib, ZIP_BOMB),
    "blobs whose header declares 10^12 values": lambda lib: _blob_update(lib, lying_header()),
    "blobs of pickled objects": lambda lib: _blob_update(lib, _npz(i=np.array([{"a": 1}], dtype=object))),
    "blobs as text": lambda lib: _blob_update(lib, "text"),
    "blobs empty": lambda lib: _blob_update(lib, b""),
    "a garbage -wal file": lambda lib: (lib / ".vcbr-cache.sqlite-wal").write_bytes(b"\x00garbage" * 500),
    "a garbage -shm file": lambda lib: (lib / ".vcbr-cache.sqlite-shm").write_bytes(b"\xffgarbage" * 5000),
    "a symlink to a garbage file": lambda lib: ((lib / ".vcbr-cache.sqlite").unlink(),
                                                (lib.parent / "junk").write_bytes(b"junk" * 3000),
                                                (lib / ".vcbr-cache.sqlite").symlink_to(lib.parent / "junk")),
}


def _sql(lib: Path, statement: str) -> None:
    db = sqlite3.connect(lib / ".vcbr-cache.sqlite")
    with db:
        db.execute(statement)
    db.close()


def lying_header() -> bytes:
    """A valid-looking .npz whose array header declares 10^12 float64 values over 128 bytes."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as zf:
        header = io.BytesIO()
        np.lib.format.write_array_header_1_0(header, {"descr": "<f8", "fortran_order": False,
                                                      "shape": (10**12,)})
        zf.writestr("i.npy", header.getvalue() + bytes(128))
        zf.writestr("f.npy", header.getvalue() + bytes(128))
    return buf.getvalue()


ZIP_BOMB = b""


#: cache damage that leaves the cache a symlink out of the library: refused at open (docs/security.md)
CACHE_LEADS_OUT = {"a symlink to a garbage file"}


def cache_cases() -> list[Hostile]:
    cases = []
    for name, damage in CACHE_DAMAGE.items():
        for command in ("retrieve", "info", "encode", "retain"):
            def run(lib: Path, tmp: Path, command: str = command) -> Result:
                if command == "retrieve":
                    return retrieve(lib, tmp)
                if command == "retain":
                    si, sf = target_files(tmp)
                    out = cli("retain", lib, "--initial", si, "--final", sf, "--label", "dark",
                              "--id", "new/1", "--config", toy_config(tmp))
                    if out.code == 0:   # and then the library answers right
                        again = retrieve(lib, tmp, "-k", "2")
                        out.out = again.out if again.code == 0 else ""
                    return out
                return cli(command, lib, "--config", toy_config(tmp))
            check = top_is_dark if command in ("retrieve", "retain") else None
            out = name in CACHE_LEADS_OUT      # what the memory would write lands outside: refused
            cases.append(Hostile("cache", f"{name} ({command})", run, expect="refused" if out else "ok",
                                 check=check, setup=lambda lib, tmp, damage=damage: damage(lib),
                                 writes=command == "retain",
                                 says=r"\.vcbr-cache\.sqlite is a symlink leading out of the library" if out else None))
        cases.append(Hostile("cache", f"{name} (cache verify)", lambda lib, tmp: cli("cache", "verify", lib),
                             expect="ok", ok_codes=(0, 1), setup=lambda lib, tmp, damage=damage: damage(lib)))
    return cases


# -- selector model files ----------------------------------------------------------------------
def _model_doc() -> dict:
    from cbr.meta.learn import fit_selector
    from cbr.meta.selectors import learned_features

    names = ["test-histogram"]
    nf = len(learned_features(names))
    rng = np.random.default_rng(0)
    x = rng.normal(size=(20, nf))
    y = (x[:, :1] > 0)
    return json.loads(fit_selector(x, y, names).to_json())


def _resign(doc: dict) -> dict:
    body = json.dumps(doc["payload"], sort_keys=True)
    doc["sha256"] = hashlib.sha256(body.encode()).hexdigest()
    return doc


def model_cases() -> list[Hostile]:
    def edit(fn: Callable[[dict], Any], sign: bool = True) -> Callable[[], bytes]:
        def make() -> bytes:
            doc = _model_doc()
            fn(doc["payload"])
            return json.dumps(_resign(doc) if sign else doc, allow_nan=True).encode()
        return make

    def coef(value: float) -> Callable[[dict], Any]:
        return lambda p: p["models"]["test-histogram"]["coef"].__setitem__(0, value)

    makers: dict[str, Callable[[], bytes]] = {
        "a NaN coefficient, checksum valid": edit(coef(float("nan"))),
        "an Inf coefficient, checksum valid": edit(coef(float("inf"))),
        "a NaN intercept, checksum valid": edit(lambda p: p["models"]["test-histogram"].update(intercept=float("nan"))),
        "a zero scale, checksum valid": edit(lambda p: p["scaler"]["scale"].__setitem__(0, 0.0)),
        "a NaN mean, checksum valid": edit(lambda p: p["scaler"]["mean"].__setitem__(0, float("nan"))),
        "coefficients too short": edit(lambda p: p["models"]["test-histogram"].update(coef=[1.0])),
        "coefficients as text": edit(lambda p: p["models"]["test-histogram"].update(coef="abc")),
        "intercept a list": edit(lambda p: p["models"]["test-histogram"].update(intercept=[1, 2])),
        "models missing": edit(lambda p: p.pop("models")),
        "strategies a number": edit(lambda p: p.update(strategies=5)),
        "other features": edit(lambda p: p.update(features=["x"])),
        "output unknown": edit(lambda p: p.update(output="vote")),
        "format unknown": edit(lambda p: p.update(format="x")),
        "checksum mismatch": edit(coef(2.0), sign=False),
        "payload a list": lambda: json.dumps({"sha256": "0", "payload": [1]}).encode(),
        "a JSON list": lambda: b"[1, 2, 3]",
        "not JSON": lambda: b"{not json",
        "not UTF-8": lambda: b'{"payload": "\xff\xfe"}',
        "nested 100000 deep": lambda: b"[" * 100000 + b"]" * 100000,
        "empty": lambda: b"",
        "8 MB": lambda: b" " * (8 << 20) + b"{}",
    }
    non_finite = r"the model file holds NaN, infinite or non-positive scale values; fit it again"
    shape = r"the model file has arrays of the wrong shape"
    broken = r"the model file is incomplete or corrupted \("
    corrupt_json = r"not a selector model file \(corrupt JSON: "
    checksum = r"the model file is corrupted \(checksum mismatch\)"
    says = {
        "a NaN coefficient, checksum valid": non_finite, "an Inf coefficient, checksum valid": non_finite,
        "a NaN intercept, checksum valid": non_finite, "a zero scale, checksum valid": non_finite,
        "a NaN mean, checksum valid": non_finite, "coefficients too short": shape,
        "coefficients as text": broken, "intercept a list": shape, "models missing": broken + "KeyError",
        "strategies a number": broken, "other features": r"the model was trained on other signals",
        "output unknown": r"output must be weights or pick", "format unknown": r"not a visual-cbr selector "
        r"model \(format 'x'\)", "checksum mismatch": checksum, "payload a list": checksum,
        "a JSON list": broken, "not JSON": corrupt_json, "not UTF-8": corrupt_json,
        "nested 100000 deep": corrupt_json + "nested too deeply", "empty": corrupt_json,
        "8 MB": r"not a selector model file \(larger than \d+ bytes\)",
    }
    cases = []
    for name, make in makers.items():
        def show(lib: Path, tmp: Path, make: Callable = make) -> Result:
            (tmp / "m.json").write_bytes(make())
            return cli("meta", "show", tmp / "m.json")

        def use(lib: Path, tmp: Path, make: Callable = make) -> Result:
            (tmp / "m.json").write_bytes(make())
            cfg = toy_config(tmp, {"strategies": {"test-histogram": {}}, "combine": {"method": "selector"},
                                   "selector": {"kind": "learned", "model": "m.json"}})
            return retrieve(lib, tmp, config=cfg)
        cases.append(Hostile("model", f"{name} (meta show)", show, says=r"m\.json: " + says[name]))
        cases.append(Hostile("model", f"{name} (retrieve)", use, says=r"m\.json: " + says[name]))
    return cases


# -- the API -----------------------------------------------------------------------------------
def api_cases() -> list[Hostile]:
    from cbr import CaseMemory, Config, Demonstration
    from cbr.case import Case

    toy = Config.from_dict(TOY_CONFIG)

    def memory(lib: Path) -> "CaseMemory":
        return CaseMemory.open(lib, config=toy, show_progress=False)

    def target() -> "Demonstration":
        return Demonstration(*TARGET["dark"])

    def new_case(**kw: Any) -> Callable[[], Any]:
        def make() -> Any:
            base = dict(initial=TARGET["dark"][0], final=TARGET["dark"][1], id="new/1", label="dark")
            base.update(kw)
            return Case(**base)
        return make

    retrieve_calls: dict[str, Callable[[Any], Any]] = {
        "candidates=[]": lambda m: m.retrieve(target(), candidates=[]),
        "candidates a string": lambda m: m.retrieve(target(), candidates="dark/000"),
        "candidates twice the same": lambda m: m.retrieve(target(), candidates=["dark/000", "dark/000"]),
        "candidates unknown id": lambda m: m.retrieve(target(), candidates=["nope"]),
        "candidates of ints": lambda m: m.retrieve(target(), candidates=[1, 2]),
        "k=0": lambda m: m.retrieve(target(), k=0),
        "k=True": lambda m: m.retrieve(target(), k=True),
        "k=1.5": lambda m: m.retrieve(target(), k=1.5),
        "k=-3": lambda m: m.retrieve(target(), k=-3),
        "target a string": lambda m: m.retrieve("si.png"),
        "target None": lambda m: m.retrieve(None),
        "reuse rank 0": lambda m: m.reuse(m.retrieve(target()), target(), rank=0),
        "reuse without a reuse step": lambda m: m.reuse(m.retrieve(target()), target()),
        "revise without label": lambda m: m.revise(target(), m.retrieve(target())),
        "revise label 3": lambda m: m.revise(target(), m.retrieve(target()), label=3),
        "revise correct 'yes'": lambda m: m.revise(target(), m.retrieve(target()), correct="yes"),
        "revise retain_as a duplicate": lambda m: m.revise(target(), m.retrieve(target()), label="dark",
                                                           retain_as="dark/000"),
        "revise retain_as without label": lambda m: m.revise(target(), m.retrieve(target()), correct=True,
                                                             retain_as="x"),
        "case of an unknown id": lambda m: m.case("nope"),
        "strategy not configured": lambda m: m.representations("fractal"),
    }
    positive_k = r"k must be a positive integer, not "
    call_says = {
        "candidates=[]": r"candidates is empty", "candidates a string": r"candidates must be a list of case ids",
        "candidates twice the same": r"candidates holds a case id twice",
        "candidates unknown id": r"no case with id 'nope'", "candidates of ints": r"candidates must be a list of case ids",
        "k=0": positive_k + "0", "k=True": positive_k + "True", "k=1.5": positive_k + "1.5", "k=-3": positive_k + "-3",
        "target a string": r"a target must be a Demonstration, not str",
        "target None": r"a target must be a Demonstration, not NoneType",
        "reuse rank 0": r"rank 0 is not in the retrieval", "reuse without a reuse step": r"no 'reuse' section",
        "revise without label": r"revise needs the true label or correct=True/False",
        "revise label 3": r"a label must be a non-empty string", "revise correct 'yes'": r"correct must be True or False",
        "revise retain_as a duplicate": r"case dark/000: field 'id' is a duplicate",
        "revise retain_as without label": r"retaining a revised target needs its label",
        "case of an unknown id": r"no case with id 'nope'",
        "strategy not configured": r"strategy 'fractal' is not configured; configured: test-histogram",
    }
    # name: (the case to retain, None if it must be kept, else what its refusal says)
    retain_calls: dict[str, tuple[Callable[[], Any], str | None]] = {
        "np.float64 metadata": (new_case(metadata={"weight": np.float64(0.5), "n": np.int64(3)}), None),
        "numpy array metadata": (new_case(metadata={"v": np.arange(3)}), None),
        "NaN metadata": (new_case(metadata={"weight": float("nan")}), r"field 'weight': nan is not a finite number"),
        "np.float64 NaN metadata": (new_case(metadata={"weight": np.float64("nan")}),
                                    r"field 'weight': nan is not a finite number"),
        "object metadata": (new_case(metadata={"o": object()}), r"field 'o': a object cannot be stored"),
        "metadata with an int key": (new_case(metadata={1: "a"}), r"metadata key 1 must be a string"),
        "metadata with a reserved key": (new_case(metadata={"label": "other"}),
                                         r"metadata key 'label' is a reserved field"),
        "metadata 100 deep": (new_case(metadata={"d": _nested(100)}), r"field 'd': nested too deeply"),
        "objects of ints": (new_case(objects=[1, 2]), r"field 'objects' must be a list of strings"),
        "parameters with NaN": (new_case(parameters={"v": float("nan")}),
                                r"field 'parameters'\.v: nan is not a finite number"),
        "group a list": (new_case(group=["a"]), r"field 'group' must be a string"),
        "id with slashes and dots": (new_case(id="../../etc/x"), None),
        "id of 5000 characters": (new_case(id="x" * 5000), r"field 'id' is 5000 characters long, 256 at most"),
        "id of 256 characters": (new_case(id="x" * 256), None),
        "id with a newline and an escape": (new_case(id="a\n\x1b[31mb"), r"field 'id' must be printable text"),
        "id with NUL": (new_case(id="a\x00b"), r"field 'id' must be printable text: 'a\\x00b'"),
        "label of 1 MB": (new_case(label="y" * (1 << 20)), r"field 'label' is 1048576 characters long, 128 at most"),
        "id empty": (new_case(id=""), r"a case needs a non-empty string id"),
        "label empty": (new_case(label=""), r"a case needs a non-empty string label"),
        "label an int": (new_case(label=3), r"a case needs a non-empty string label"),
        "trajectory with NaN": (new_case(trajectory=np.array([[1.0, np.nan], [2, 3]])),
                                r"a trajectory must hold finite numbers"),
        "trajectory of shape (5,)": (new_case(trajectory=np.arange(5.0)),
                                     r"a trajectory must be an N x k array .*not \(5,\)"),
        "trajectory of text": (new_case(trajectory=[["a", "b"]]), r"a trajectory must be an N x k array of numbers"),
        "trajectory with no rows": (new_case(trajectory=np.zeros((0, 2))),
                                    r"a trajectory must be an N x k array .*not \(0, 2\)"),
        "image float32": (new_case(initial=np.zeros((50, 50, 3), np.float32)), r"image arrays must be uint8"),
        "image 2 x 2": (new_case(initial=np.zeros((2, 2, 3), np.uint8)), TOO_SMALL),
        "image of 5 channels": (new_case(initial=np.zeros((50, 50, 5), np.uint8)),
                                r"image arrays must be HxW or HxWx3, not shape \(50, 50, 5\)"),
        "image a number": (new_case(initial=5), r"an image must be a path or a numpy array, not int"),
        "image a missing path": (new_case(initial="/nonexistent/x.png"), r"image not found: /nonexistent/x\.png"),
        "a duplicate id": (new_case(id="dark/000"), r"case dark/000: field 'id' is a duplicate"),
        "not a Case": (lambda: "case", r"retain needs a Case, not str"),
    }
    cases = []
    for name, call in retrieve_calls.items():
        cases.append(Hostile("api", name, lambda lib, tmp, call=call: api(lambda: call(memory(lib))),
                             says=call_says[name]))
    for name, (make, says) in retain_calls.items():
        expect = "ok" if says is None else "refused"
        def run(lib: Path, tmp: Path, make: Callable = make) -> Result:
            def go() -> Any:
                m = memory(lib)
                m.retain(make())
                again = memory(lib)   # and the library still opens, with the case
                return again.retrieve(target())
            return api(go)
        cases.append(Hostile("api", f"retain: {name}", run, expect=expect, writes=True, says=says))

    def read_only(lib: Path, tmp: Path) -> Result:
        writable = memory(lib)
        writable.encode_all()
        writable.store.close()
        before = {p.name: (p.stat().st_mtime_ns, p.stat().st_size) for p in lib.iterdir()}
        m = CaseMemory.open(lib, config=toy, read_only=True, show_progress=False)
        r = m.retrieve(target())
        after = {p.name: (p.stat().st_mtime_ns, p.stat().st_size) for p in lib.iterdir()}
        if before != after:
            raise AssertionError(f"a read-only retrieval wrote: {sorted(set(after) ^ set(before))}")
        return Result(0, value=r)

    cases.append(Hostile("api", "read-only: retrieve writes nothing", read_only, expect="ok"))
    cases.append(Hostile("api", "read-only: retain", lambda lib, tmp: api(lambda: CaseMemory.open(
        lib, config=toy, read_only=True).retain(new_case()())), says=r"lib is opened read-only: cannot retain"))
    cases.append(Hostile("api", "read-only: revise", lambda lib, tmp: api(lambda: (lambda m: m.revise(
        target(), m.retrieve(target()), label="dark"))(CaseMemory.open(lib, config=toy, read_only=True))),
        says=r"lib is opened read-only: cannot revise"))
    return cases


# -- command lines -----------------------------------------------------------------------------
def cli_cases() -> list[Hostile]:
    def with_target(*argv: Any) -> Callable[[Path, Path], Result]:
        def run(lib: Path, tmp: Path) -> Result:
            si, sf = target_files(tmp)
            subst = {"LIB": lib, "SI": si, "SF": sf, "CFG": toy_config(tmp), "TMP": tmp}
            return cli(*[subst.get(a, a) if isinstance(a, str) else a for a in argv])
        return run

    lines = {
        "retrieve -k 0": ("retrieve", "LIB", "--initial", "SI", "--final", "SF", "-k", "0", "--config", "CFG"),
        "retrieve -k -1": ("retrieve", "LIB", "--initial", "SI", "--final", "SF", "-k", "-1", "--config", "CFG"),
        "retrieve -k abc": ("retrieve", "LIB", "--initial", "SI", "--final", "SF", "-k", "abc", "--config", "CFG"),
        "retrieve a missing library": ("retrieve", "TMP/none", "--initial", "SI", "--final", "SF"),
        "retrieve a file as library": ("retrieve", "SI", "--initial", "SI", "--final", "SF", "--config", "CFG"),
        "retrieve without --final": ("retrieve", "LIB", "--initial", "SI"),
        "retrieve --config a folder": ("retrieve", "LIB", "--initial", "SI", "--final", "SF", "--config", "TMP"),
        "retain a duplicate id": ("retain", "LIB", "--initial", "SI", "--final", "SF", "--label", "x",
                                  "--id", "dark/000", "--config", "CFG"),
        "retain an empty label": ("retain", "LIB", "--initial", "SI", "--final", "SF", "--label", "",
                                  "--config", "CFG"),
        "retain an empty id": ("retain", "LIB", "--initial", "SI", "--final", "SF", "--label", "x",
                               "--id", "", "--config", "CFG"),
        "retain an id of spaces": ("retain", "LIB", "--initial", "SI", "--final", "SF", "--label", "x",
                                   "--id", "   ", "--config", "CFG"),
        "retain a label of spaces": ("retain", "LIB", "--initial", "SI", "--final", "SF", "--label", "  ",
                                     "--config", "CFG"),
        "retain an object with an escape": ("retain", "LIB", "--initial", "SI", "--final", "SF", "--label", "x",
                                            "--objects", "a\x1b[2Jb", "--config", "CFG"),
        "retain a missing trajectory": ("retain", "LIB", "--initial", "SI", "--final", "SF", "--label", "x",
                                        "--trajectory", "TMP/none.csv", "--config", "CFG"),
        "retain a trajectory that is an image": ("retain", "LIB", "--initial", "SI", "--final", "SF",
                                                 "--label", "x", "--trajectory", "SI", "--config", "CFG"),
        "evaluate an unknown protocol": ("evaluate", "LIB", "--protocol", "nope", "--config", "CFG"),
        "evaluate an unknown strategy": ("evaluate", "LIB", "--strategy", "nope", "--config", "CFG"),
        "evaluate an unknown field": ("evaluate", "LIB", "--label-field", "nope", "--config", "CFG"),
        "evaluate --protocol and --same": ("evaluate", "LIB", "--protocol", "loo", "--same", "group",
                                           "--config", "CFG"),
        "explain an unknown case": ("explain", "LIB", "--initial", "SI", "--final", "SF", "--case", "nope",
                                    "--out", "TMP/out", "--config", "CFG"),
        "meta show a missing model": ("meta", "show", "TMP/none.json"),
        "meta fit an unknown protocol": ("meta", "fit", "LIB", "-o", "TMP/m.json", "--protocol", "nope",
                                         "--config", "CFG"),
        "meta fit -o into a missing folder": ("meta", "fit", "LIB", "-o", "TMP/no/such/m.json", "--config", "CFG"),
        "generate --participants 0": ("generate", "tabletop", "TMP/gen", "--participants", "0"),
        "generate --participants 1000000": ("generate", "tabletop", "TMP/gen", "--participants", "1000000"),
        "generate --seed -1": ("generate", "tabletop", "TMP/gen", "--seed", "-1", "--participants", "1",
                               "--orientations", "1", "--skills", "pouring"),
        "generate --jitter nan": ("generate", "tabletop", "TMP/gen", "--jitter", "nan"),
        "generate --clutter inf": ("generate", "tabletop", "TMP/gen", "--clutter", "inf"),
        "generate --quality 1000": ("generate", "tabletop", "TMP/gen", "--quality", "1000"),
        "generate --skills nope": ("generate", "tabletop", "TMP/gen", "--skills", "nope"),
        "generate into the library": ("generate", "tabletop", "LIB"),
        "bench --cases 0": ("bench", "--cases", "0"),
        "bench --cases -5": ("bench", "--cases", "-5"),
        "bench --repeat 0": ("bench", "--repeat", "0"),
        "encode --workers 0": ("encode", "LIB", "--workers", "0", "--config", "CFG"),
        "encode --limit -1": ("encode", "LIB", "--limit", "-1", "--config", "CFG"),
        "encode --workers and --scheduler": ("encode", "LIB", "--workers", "2", "--scheduler",
                                             "tcp://127.0.0.1:9", "--config", "CFG"),
        "encode --scheduler without a port": ("encode", "LIB", "--scheduler", "nonsense", "--config", "CFG"),
        "encode --scheduler unreachable": ("encode", "LIB", "--scheduler", "tcp://127.0.0.1:9",
                                           "--connect-timeout", "1", "--config", "CFG"),
        "cache verify a missing library": ("cache", "verify", "TMP/none"),
        "cache clear a missing library": ("cache", "clear", "TMP/none"),
        "cache with no subcommand": ("cache",),
        "an unknown command": ("nonsense",),
    }
    k = r"k must be a positive integer, not "
    generate = r"participants must be 1\.\.999 and orientations 1\.\.3"
    bench = r"bench: --cases must be 10\.\.35000 and --repeat 1\.\.100"
    dask = r"cannot reach a Dask scheduler"
    says = {
        "retrieve -k 0": k + "0", "retrieve -k -1": k + "-1", "retrieve -k abc": r"argument -k: invalid int value: 'abc'",
        "retrieve a missing library": r"library folder not found: \S*none$",
        "retrieve a file as library": r"library folder not found: \S+si\.png$",
        "retrieve without --final": r"give --initial and --final",
        "retrieve --config a folder": r"config file not found: ",
        "retain a duplicate id": r"case dark/000: field 'id' is a duplicate",
        "retain an empty label": r"a case needs a non-empty string label",
        "retain an empty id": r"a case needs a non-empty string id",
        "retain an id of spaces": r"field 'id' must not be blank \(3 spaces\)",
        "retain a label of spaces": r"field 'label' must not be blank",
        "retain an object with an escape": r"field 'objects' must be printable text: 'a\\x1b\[2Jb'",
        "retain a missing trajectory": r"trajectory not found: \S*none\.csv",
        "retain a trajectory that is an image": r"trajectory \S+si\.png: not UTF-8 text",
        "evaluate an unknown protocol": r"protocol not found: nope \(built-in: .*loo",
        "evaluate an unknown strategy": r"--strategy 'nope' is not in the config; configured: test-histogram",
        "evaluate an unknown field": r"no case of toy has the field 'nope'",
        "evaluate --protocol and --same": r"give either --protocol or --label-field/--same/--differ, not both",
        "explain an unknown case": r"no case with id 'nope'",
        "meta show a missing model": r"selector model not found: \S*none\.json",
        "meta fit an unknown protocol": r"protocol not found: nope",
        "meta fit -o into a missing folder": r"-o: the folder of \S+m\.json does not exist",
        "generate --participants 0": generate, "generate --participants 1000000": generate,
        "generate --seed -1": r"seed must be an integer >= 0, not -1",
        "generate --jitter nan": r"jitter is in pixels: 0\.\.10",
        "generate --clutter inf": r"clutter is a share of states: 0\.\.1",
        "generate --quality 1000": r"JPEG quality must be 10\.\.100",
        "generate --skills nope": r"unknown skill 'nope'; valid: .*pouring",
        "generate into the library": r"already holds a case library; choose an empty folder",
        "bench --cases 0": bench, "bench --cases -5": bench, "bench --repeat 0": bench,
        "encode --workers 0": r"--workers must be an integer from 1 to \d+ .*not 0",
        "encode --limit -1": r"--limit must be a positive integer, not -1",
        "encode --workers and --scheduler": r"argument --scheduler: not allowed with argument --workers",
        "encode --scheduler without a port": r"--scheduler nonsense: " + dask,
        "encode --scheduler unreachable": r"--scheduler tcp://127\.0\.0\.1:9: " + dask,
        "cache verify a missing library": r"library folder not found: \S*none$",
        "cache clear a missing library": r"library folder not found: \S*none$",
        "cache with no subcommand": r"the following arguments are required: cache_command",
        "an unknown command": r"argument command: invalid choice: 'nonsense'",
    }
    return [Hostile("cli", name, with_target(*argv), says=says[name]) for name, argv in lines.items()]


def all_cases() -> list[Hostile]:
    return config_cases() + manifest_cases() + image_cases() + cache_cases() + model_cases() + \
        api_cases() + cli_cases()


# -- the run -----------------------------------------------------------------------------------
def template_library(root: Path) -> Path:
    """The library every case starts from: 6 toy cases, their cache, a feedback record."""
    from cbr import CaseMemory, Config, Demonstration

    lib = write_library(root / "template")
    memory = CaseMemory.open(lib, config=Config.from_dict(TOY_CONFIG), show_progress=False)
    target = Demonstration(*TARGET["dark"])
    memory.revise(target, memory.retrieve(target), label="dark")
    memory.store.close()
    return lib


def run_all(only: str | None = None) -> list[dict[str, Any]]:
    global PNG_BOMB, ZIP_BOMB
    PNG_BOMB = png_bomb()
    ZIP_BOMB = zip_bomb()
    results = []
    with tempfile.TemporaryDirectory(prefix="vcbr-hostile-") as scratch:
        template = template_library(Path(scratch))
        for h in all_cases():
            if only and only not in f"{h.kind}: {h.name}":
                continue
            results.append(run_case(h, template, Path(scratch)))
    return results


def table(results: list[dict[str, Any]]) -> str:
    kinds = list(dict.fromkeys(r["kind"] for r in results))
    rows = ["| inputs | tried | valid result (exit 0) | refused (one line, exit 2) | traceback | hang | "
            "NaN or garbage accepted | wrong result | changed files | not one line | not the expected error |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    for kind in kinds + ["all"]:
        c = Counter(r["outcome"] for r in results if kind in ("all", r["kind"]))
        n = sum(c.values())
        rows.append(f"| {'**all**' if kind == 'all' else kind} | {n} | {c['ok']} | {c['refused']} | "
                    f"{c['traceback']} | {c['hang']} | {c['nan'] + c['accepted']} | "
                    f"{c['wrong'] + c['refused-valid']} | {c['changed']} | {c['multiline']} | {c['unclear']} |")
    return "\n".join(rows)


def limit_memory(gib: float) -> None:
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (int(gib * 2**30), int(gib * 2**30)))


def main(argv: list[str] | None = None) -> int:
    import argparse

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true", help="every case's outcome as JSON")
    p.add_argument("--only", help="run the cases whose 'kind: name' contains this")
    p.add_argument("--memory-gib", type=float, default=6.0, help="address-space limit")
    args = p.parse_args(argv)
    limit_memory(args.memory_gib)
    results = run_all(args.only)
    if args.json:
        print(json.dumps(results, indent=1))
    else:
        print(table(results))
        for r in results:
            if r["outcome"] not in ("ok", "refused"):
                print(f"{r['outcome']}: {r['kind']}: {r['name']}: {r['detail']}", file=sys.stderr)
    return 0 if all(r["outcome"] in ("ok", "refused") for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
