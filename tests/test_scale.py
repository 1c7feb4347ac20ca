"""What lets a memory grow to 10,000 cases: the fractal index built in parts equals the one
built whole, consistent feature sampling, the SIFT shortlist (faiss) scoring its cases exactly,
descriptors kept on disk, and representations read lazily."""

from __future__ import annotations

import numpy as np
import pytest

from cbr import CaseMemory, Config
from cbr.errors import ConfigError
from cbr.bench.growth import LazyRepresentations
from cbr.datasets.tabletop import generate_library
from strategies.fractal import FractalStrategy, build_index, code_features, feature_subsets, intersections
from strategies.sift_matching import DescriptorFile, SiftMatchingStrategy, have_faiss


def _features(rng, n_cases):
    common = rng.integers(-2**62, 2**62, 30)
    hashes = [np.unique(np.concatenate([rng.integers(-2**62, 2**62, 40), rng.choice(common, 20),
                                        rng.integers(0, 200, 30)])) for _ in range(n_cases)]
    return hashes, [rng.integers(1, 300, len(h)).astype(np.int32) for h in hashes]


@pytest.mark.parametrize("salience", ["count", "idf"])
def test_fractal_index_built_in_parts_scores_as_the_whole(salience):
    hashes, counts = _features(np.random.default_rng(1), 60)
    whole = build_index(hashes, counts, 0.1, salience)
    parts = build_index(hashes, counts, 0.1, salience, part_size=16)   # about 2^8 parts
    assert whole.dense.shape == parts.dense.shape and whole.dense.shape[0] > 0
    for t in range(8):
        a, fa = intersections(whole, hashes[t], counts[t])
        b, fb = intersections(parts, hashes[t], counts[t])
        np.testing.assert_allclose(a, b)
        assert fa == pytest.approx(fb) and a[t] == pytest.approx(fa)   # a case shares all with itself


def test_feature_sampling_is_consistent_and_keeps_features_without_positions():
    rng = np.random.default_rng(0)
    codes = np.zeros((400, 7), np.float32)
    codes[:, 0:4] = rng.integers(0, 50, (400, 4)) * 6
    codes[:, 4] = rng.integers(0, 8, 400)
    codes[:, 6] = rng.normal(0, 20, 400)
    subsets = feature_subsets("all")
    full = code_features(codes, 6, subsets, 8.0, 1.0)
    half = code_features(codes, 6, subsets, 8.0, 1.0, sample=0.5)
    other = code_features(codes[::-1], 6, subsets, 8.0, 1.0, sample=0.5)   # same codes, reordered
    assert set(half) <= set(full) and set(half) == set(other)
    free = [s for s in subsets if not {"S", "D"} & set(s)]
    positioned = [s for s in subsets if {"S", "D"} & set(s)]
    sampled = code_features(codes, 6, free + positioned, 8.0, 1.0, sample=0.5)
    assert set(code_features(codes, 6, free, 8.0, 1.0)) <= set(sampled)     # never sampled
    share = len(code_features(codes, 6, positioned, 8.0, 1.0, 0.25)) / len(
        code_features(codes, 6, positioned, 8.0, 1.0))
    assert 0.2 < share < 0.3
    assert FractalStrategy(sample=0.25).get_params()["sample"] == 0.25
    with pytest.raises(ConfigError, match="sample"):
        FractalStrategy(sample=0.0)


def test_descriptor_file_maps_and_streams_what_was_written():
    rng = np.random.default_rng(2)
    parts = [rng.integers(0, 256, (n, 128), dtype=np.uint8) for n in (5, 0, 300, 17)]
    sink = DescriptorFile(sample_every=4)
    for p in parts:
        sink.append(p)
    everything = np.concatenate(parts)
    np.testing.assert_array_equal(np.asarray(sink.mapped()), everything)
    np.testing.assert_array_equal(np.concatenate(list(sink.chunks(rows=50))), everything)
    np.testing.assert_array_equal(np.concatenate(sink.sample), everything[::4])


@pytest.fixture(scope="module")
def sift_memory(tmp_path_factory):
    root = generate_library(tmp_path_factory.mktemp("scale") / "lib", participants=2,
                            orientations=2, show_progress=False)
    config = Config.from_dict({"strategies": {"sift-matching": {}}})
    memory = CaseMemory.open(root, config=config, show_progress=False)
    return memory, memory.representations("sift-matching")


@pytest.mark.skipif(not have_faiss(), reason="the [scale] extra (faiss-cpu) is not installed")
def test_shortlisted_cases_score_exactly_and_the_rest_zero(sift_memory):
    memory, reps = sift_memory
    exact = SiftMatchingStrategy(shortlist=0)
    ann = SiftMatchingStrategy(shortlist=8, ann_min_cases=0)
    assert ann.uses_ann(len(reps)) and not exact.uses_ann(len(reps))
    ip, ap = exact.prepare(reps), ann.prepare(reps)
    assert ap["initial"].ann is not None and ip["initial"].ann is None
    agree = 0
    for t in range(0, len(reps), 3):
        e, a = exact.similarity(reps[t], ip), ann.similarity(reps[t], ap)
        chosen = ann.shortlisted(reps[t], ap)
        assert 0 < len(chosen) <= 8 and t in chosen             # a case is its own nearest
        np.testing.assert_allclose(a[chosen], e[chosen])
        rest = np.setdiff1d(np.arange(len(reps)), chosen)
        assert (a[rest] == 0).all()
        e[t] = a[t] = -1
        agree += int(np.argmax(e) == np.argmax(a))
    assert agree >= 0.8 * len(range(0, len(reps), 3))


def test_lazy_representations_read_what_the_memory_holds(sift_memory):
    memory, reps = sift_memory
    lazy = LazyRepresentations(memory, "sift-matching")
    assert len(lazy) == len(reps)
    for a, b in zip(lazy, reps):
        assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    assert np.array_equal(lazy[3]["final/descriptors"], reps[3]["final/descriptors"])
