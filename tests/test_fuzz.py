"""Fuzzing (hypothesis) over manifests, configs, image bytes, stored blobs and selector model
files. The invariant everywhere: a valid result, or a VCBRError (one line, exit 2 from the CLI);
never another exception, NaN in a result, or a changed manifest or feedback file on failure.

Each run draws new examples (``derandomize=False``), bounded (``max_examples``) so the whole file
runs in well under two minutes. A failure is reproducible: hypothesis shrinks it, prints the
falsifying example and the ``@reproduce_failure`` blob (``print_blob``), and keeps it in its
example database (.hypothesis/), where the next run tries it first; ``pytest
--hypothesis-seed=N`` replays a whole run.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import shutil
import sqlite3
import tempfile
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from cbr import CaseMemory, Config, Demonstration
from cbr.case import Case, read_image
from cbr.errors import VCBRError
from cbr.library import MANIFEST, load_library
from cbr.protocols import memory_estimate
from cbr.store import STORE_NAME, Store, dumps_representation, loads_representation
from tests.conftest import TOY_CONFIG, HistogramStrategy, scene, write_library

FUZZ = settings(max_examples=60, deadline=None, derandomize=False, print_blob=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
TOY = Config.from_dict(TOY_CONFIG)
TARGET = Demonstration(scene(71, 140), scene(72, 60, shift=20))
WORK = Path(tempfile.mkdtemp(prefix="vcbr-fuzz-"))
TEMPLATE = write_library(WORK / "template")
CaseMemory.open(TEMPLATE, config=TOY, show_progress=False).revise(
    TARGET, CaseMemory.open(TEMPLATE, config=TOY, show_progress=False).retrieve(TARGET), label="dark")


def _fresh() -> Path:
    lib = Path(tempfile.mkdtemp(dir=WORK)) / "lib"
    shutil.copytree(TEMPLATE, lib)
    return lib


def _precious(lib: Path) -> dict[str, bytes]:
    return {str(p.relative_to(lib)): p.read_bytes() for p in sorted(lib.rglob("*"))
            if p.is_file() and not p.name.startswith((".vcbr-cache", ".vcbr.lock"))}


def _mutate(data: bytes, edits: list[tuple[int, int, int]], cut: int | None) -> bytes:
    """Bytes with some replaced, inserted or deleted, maybe cut short."""
    out = bytearray(data)
    for kind, pos, value in edits:
        if not out:
            break
        pos %= len(out)
        if kind == 0:
            out[pos] = value
        elif kind == 1:
            out[pos:pos] = bytes([value]) * (1 + value % 7)
        else:
            del out[pos:pos + 1 + value % 13]
    if cut is not None:
        out = out[: cut % (len(out) + 1)]
    return bytes(out)


EDITS = st.lists(st.tuples(st.integers(0, 2), st.integers(0, 2**20), st.integers(0, 255)), max_size=12)
CUTS = st.none() | st.integers(0, 2**20)
SCALARS = (st.none() | st.booleans() | st.integers(-10**12, 10**12) | st.floats(allow_nan=True)
           | st.text(max_size=12) | st.sampled_from([".", "..", "/etc/passwd", "dark/000/initial.png"]))
VALUES = st.recursive(SCALARS, lambda inner: st.lists(inner, max_size=4)
                      | st.dictionaries(st.text(max_size=8) | st.integers(), inner, max_size=4), max_leaves=12)


# -- manifests -----------------------------------------------------------------------------------
FIELDS = ["id", "label", "initial", "final", "trajectory", "group", "objects", "object_features",
          "parameters", "skill", "weight"]


@FUZZ
@given(st.lists(st.tuples(st.integers(0, 5), st.sampled_from(FIELDS), VALUES), min_size=1, max_size=6),
       st.booleans())
def test_fuzzed_manifest_entries_load_or_refuse_and_a_retain_changes_nothing_on_failure(edits, drop):
    lib = _fresh()
    doc = yaml.safe_load((lib / MANIFEST).read_text())
    for i, key, value in edits:
        entry = doc["cases"][i]
        if drop and key in entry:
            entry.pop(key)
        else:
            entry[key] = value
    (lib / MANIFEST).write_text(yaml.safe_dump(doc, allow_unicode=True))
    _load_query_retain(lib)


@FUZZ
@given(EDITS, CUTS)
def test_fuzzed_manifest_bytes_load_or_refuse(edits, cut):
    lib = _fresh()
    (lib / MANIFEST).write_bytes(_mutate((lib / MANIFEST).read_bytes(), edits, cut))
    _load_query_retain(lib)


def _load_query_retain(lib: Path) -> None:
    before = _precious(lib)
    try:
        memory = CaseMemory.open(lib, config=TOY, show_progress=False)
        r = memory.retrieve(TARGET, k=3)
        assert all(math.isfinite(c.score) for c in r.candidates)
    except VCBRError:
        assert _precious(lib) == before
        return
    try:
        memory.retain(Case(TARGET.initial, TARGET.final, id="fuzz/new", label="dark"))
    except VCBRError:
        assert _precious(lib) == before
        return
    cases = load_library(lib)[1]                   # a retain leaves a library that loads
    assert cases[-1].id == "fuzz/new" and len(cases) == len(memory)


# -- configs -------------------------------------------------------------------------------------
PARAMS = {
    "fractal": ["working_size", "levels", "block_sizes", "min_block", "transforms", "search", "stride",
                "alpha", "beta", "contraction", "max_shake", "features", "salience", "colour"],
    "sift-matching": ["working_size", "nfeatures", "n_octave_layers", "ratio", "sigma", "matcher"],
    "sift-transformation": ["blur_levels", "w_loc", "w_ang", "w_len", "combine_levels"],
    "test-histogram": ["bins"],
}
NUMBERS = (st.integers(-10**6, 10**6) | st.floats(allow_nan=True, allow_infinity=True)
           | st.lists(st.integers(-10, 5000) | st.floats(allow_nan=True), max_size=14) | SCALARS)


@st.composite
def config_docs(draw):
    names = draw(st.lists(st.sampled_from(sorted(PARAMS)), min_size=1, max_size=3, unique=True))
    strategies = {n: {k: draw(NUMBERS) for k in draw(st.lists(st.sampled_from(PARAMS[n]), max_size=3))}
                  for n in names}
    doc = {"strategies": strategies}
    if draw(st.booleans()):
        doc["combine"] = {draw(st.sampled_from(["method", "weights", "rrf_k", "normalise", "strategy"])):
                          draw(st.dictionaries(st.sampled_from(names), NUMBERS, max_size=3) | NUMBERS
                               | st.sampled_from(["weighted", "rrf", "single", "selector"]))}
    if draw(st.booleans()):
        doc["selector"] = draw(st.fixed_dictionaries({"kind": st.sampled_from(["rules", "learned", "x"])},
                                                     optional={"power": NUMBERS, "output": SCALARS,
                                                               "rules": VALUES, "default": VALUES}))
    return doc


@FUZZ
@given(config_docs())
def test_fuzzed_configs_build_within_range_or_refuse(doc):
    try:
        config = Config.from_dict(doc)
    except VCBRError:
        return
    strategies = config.build()
    for s in strategies.values():
        for value in s.get_params().values():
            for v in value if isinstance(value, list) else [value]:
                assert not (isinstance(v, float) and not math.isfinite(v))
        assert (memory_estimate(s) or 0) <= 2 << 30
    assert all(math.isfinite(w) and w >= 0 for w in config.combine.weights.values())


@settings(FUZZ, max_examples=40)
@given(config_docs())
def test_fuzzed_toy_configs_run_end_to_end(doc):
    doc["strategies"] = {"test-histogram": doc["strategies"].get("test-histogram", {})}
    doc.pop("selector", None)
    try:
        config = Config.from_dict(doc)
    except VCBRError:
        return
    memory = CaseMemory.from_cases(load_library(TEMPLATE)[1], config=config)
    r = memory.retrieve(TARGET, k=3)
    assert all(math.isfinite(c.score) for c in r.candidates)


# -- image bytes ---------------------------------------------------------------------------------
SEED_IMAGES = {ext: cv2.imencode(ext, scene(1, 120, size=(48, 64)))[1].tobytes()
               for ext in (".png", ".jpg", ".bmp", ".webp", ".tiff")}


@FUZZ
@given(st.sampled_from(sorted(SEED_IMAGES)), EDITS, CUTS)
def test_fuzzed_image_bytes_decode_or_refuse(ext, edits, cut):
    path = Path(tempfile.mkdtemp(dir=WORK)) / f"img{ext}"
    path.write_bytes(_mutate(SEED_IMAGES[ext], edits, cut))
    try:
        img = read_image(path)
    except VCBRError:
        return
    assert img.dtype == np.uint8 and img.ndim in (2, 3) and min(img.shape[:2]) >= 8
    assert img.shape[0] * img.shape[1] <= 40_000_000


# -- stored blobs --------------------------------------------------------------------------------
SEED_BLOB = dumps_representation(HistogramStrategy().encode(TARGET))


@FUZZ
@given(EDITS, CUTS)
def test_fuzzed_blobs_decode_or_are_a_miss(edits, cut):
    blob = _mutate(SEED_BLOB, edits, cut)
    try:
        rep = loads_representation(blob)
        assert all(np.isfinite(a).all() for a in rep.values() if a.dtype.kind in "fc")
    except VCBRError:
        pass
    store = Store(None)
    strategy = HistogramStrategy()
    store.put_many(strategy, [("c", "h", strategy.encode(TARGET))])
    store.db.execute("UPDATE representations SET blob = ?", (blob,))
    got = store.get_many(strategy, [("c", "h")])
    assert got == {} or set(got[("c", "h")]) == {"i", "f"}


@settings(FUZZ, max_examples=25)
@given(EDITS)
@example(edits=[(0, 32438, 128)])    # found 2026-12-17: a pragma's answer that is not UTF-8
def test_fuzzed_cache_files_never_crash_a_retrieval_nor_touch_feedback(edits):
    lib = _fresh()
    cache = lib / STORE_NAME
    cache.write_bytes(_mutate(cache.read_bytes(), [(0, p % 2**16, v) for _, p, v in edits] * 4, None))
    before = _precious(lib)
    memory = CaseMemory.open(lib, config=TOY, show_progress=False)
    assert memory.retrieve(TARGET).best.case.label == "dark"
    assert _precious(lib) == before


# -- selector model files ------------------------------------------------------------------------
def _model() -> dict:
    from cbr.meta.learn import fit_selector
    from cbr.meta.selectors import learned_features

    names = ["test-histogram"]
    x = np.random.default_rng(0).normal(size=(20, len(learned_features(names))))
    return json.loads(fit_selector(x, x[:, :1] > 0, names).to_json())


SEED_MODEL = _model()
PATHS = st.lists(st.sampled_from(["payload", "models", "test-histogram", "coef", "intercept", "scaler",
                                  "mean", "scale", "strategies", "features", "output", "format",
                                  "version", 0, 1, 5]), min_size=1, max_size=4)


@FUZZ
@given(st.lists(st.tuples(PATHS, VALUES), min_size=1, max_size=3), st.booleans())
def test_fuzzed_model_files_load_with_finite_weights_or_refuse(edits, resign):
    from cbr.meta.selectors import LearnedSelector

    doc = json.loads(json.dumps(SEED_MODEL))
    for path, value in edits:
        node = doc
        for key in path[:-1]:
            node = node.get(key) if isinstance(node, dict) else (node[key] if isinstance(node, list)
                                                                  and isinstance(key, int) and key < len(node) else None)
            if node is None:
                break
        if isinstance(node, dict):
            node[path[-1]] = value
        elif isinstance(node, list) and isinstance(path[-1], int) and path[-1] < len(node):
            node[path[-1]] = value
    doc = json.loads(json.dumps(doc, allow_nan=True))   # as a file holds it: every key a string
    if resign and isinstance(doc.get("payload"), (dict, list)):
        doc["sha256"] = hashlib.sha256(json.dumps(doc["payload"], sort_keys=True).encode()).hexdigest()
    path = Path(tempfile.mkdtemp(dir=WORK)) / "m.json"
    path.write_text(json.dumps(doc, allow_nan=True))
    try:
        model = LearnedSelector.load(path)
    except VCBRError:
        return
    signals = {f: float(v) for f, v in zip(model.features, np.random.default_rng(1).normal(size=len(model.features)))}
    weights = model.weights_from_signals(signals)
    assert all(math.isfinite(w) and w >= 0 for w in weights.values())
