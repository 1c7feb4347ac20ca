"""What lets a memory grow to 10,000 cases: the fractal index built in parts equals the one
built whole, consistent sampling of the index's rare features, the SIFT shortlist (faiss) scoring its cases exactly,
descriptors kept on disk, and representations read lazily."""

from __future__ import annotations

import numpy as np
import pytest

from cbr import CaseMemory, Config
from cbr.errors import ConfigError
from cbr.segments import StrategyIndex
from cbr.datasets.tabletop import generate_library
from cbr.strategies.fractal import (FractalStrategy, build_index, dense_sums, feature_ids, intersections,
                                sampled)
from cbr.strategies.sift_matching import DescriptorFile, SiftMatchingStrategy, have_faiss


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


def test_index_sampling_keeps_frequent_features_and_samples_rare_ones_consistently():
    rng = np.random.default_rng(0)
    hashes, counts = _features(rng, 60)
    full = build_index(hashes, counts, 0.1, "count")
    half = build_index(hashes, counts, 0.1, "count", sample=0.5)
    # every frequent feature stays; about half of the rare ones (as postings) do
    np.testing.assert_array_equal(half.dense, full.dense)
    share = len(half.rare_cases) / len(full.rare_cases)
    assert 0.35 < share < 0.65
    # the kept rare features are the hash-sampled ones, whichever case has them
    kept = sampled(np.concatenate(hashes), 0.5)
    assert 0.4 < kept.mean() < 0.6
    assert sampled(hashes[0], 0.5).tolist() == sampled(hashes[0].copy(), 0.5).tolist()
    # f(Y) counts the kept features only, and a case still shares all it kept with itself
    assert np.all(half.sizes < full.sizes)
    for t in range(5):
        inter, fx = intersections(half, hashes[t], counts[t])
        assert inter[t] == pytest.approx(fx) == pytest.approx(half.sizes[t])
    # a feature of the target that no case has counts in f(X) only when it is in the sample
    novel = rng.integers(-2**62, 2**62, 2000)
    _, fx_new = intersections(half, novel, np.ones(len(novel), np.int32))
    assert fx_new == sampled(novel, 0.5).sum()
    assert intersections(full, novel, np.ones(len(novel), np.int32))[1] == len(novel)
    # the frequent features sampled too: fewer dense rows, and a case still its own best match
    both = build_index(hashes, counts, 0.1, "count", sample=0.5, dense_sample=0.5)
    assert 0 < both.dense.shape[0] < full.dense.shape[0]
    for t in range(5):
        inter, fx = intersections(both, hashes[t], counts[t])
        assert inter[t] == pytest.approx(fx) == pytest.approx(both.sizes[t])
        assert fx < intersections(half, hashes[t], counts[t])[1]


def test_fractal_samples_only_above_sample_min_cases():
    rng = np.random.default_rng(3)
    hashes, counts = _features(rng, 30)
    reps = [{"block_sizes": np.array([6], np.int32), "L0/hash": h, "L0/count": c}
            for h, c in zip(hashes, counts)]
    small = FractalStrategy(block_sizes=[6], sample=0.25, sample_min_cases=30).prepare(reps)
    large = FractalStrategy(block_sizes=[6], sample=0.25, sample_min_cases=29).prepare(reps)
    assert small[0].sample == 1.0 and large[0].sample == 0.25
    assert len(large[0].rare_cases) < 0.5 * len(small[0].rare_cases)
    # below the threshold a retain adds a segment; past it, a memory whose first segment is
    # sampled adds one prepared with its classes (``prepare_like``), so the retained copies of
    # cases 0 and 1 score as those cases do, and the others as against the first segment alone
    for floor, segments in ((100, [30, 2]), (20, [30, 2])):
        st = FractalStrategy(block_sizes=[6], sample=0.25, sample_min_cases=floor)
        more = reps + [{**reps[0]}, {**reps[1]}]
        index = StrategyIndex(st)
        index.update([f"d{i}" for i in range(30)], lambda rows: [reps[i] for i in rows])
        digests = [f"d{i}" for i in range(32)]
        got = index.scores(more[5], digests, lambda rows: [more[i] for i in rows])
        assert [seg.rows for seg in index.segments] == segments
        np.testing.assert_allclose(got[:30], st.similarity(more[5], st.prepare(reps)))
        np.testing.assert_allclose(got[30:], got[:2])
        if floor == 100:
            np.testing.assert_allclose(got, st.similarity(more[5], st.prepare(more)))
    # a memory that crosses the threshold prepares whole
    st = FractalStrategy(block_sizes=[6], sample=0.25, sample_min_cases=30)
    index = StrategyIndex(st)
    index.update([f"d{i}" for i in range(30)], lambda rows: [reps[i] for i in rows])
    index.update([f"d{i}" for i in range(32)], lambda rows: [more[i] for i in rows])
    assert [seg.rows for seg in index.segments] == [32]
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
    lazy = memory.cache.lazy("sift-matching", range(len(memory.cases)))
    assert len(lazy) == len(reps)
    for a, b in zip(lazy, reps):
        assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    assert np.array_equal(lazy[3]["final/descriptors"], reps[3]["final/descriptors"])


@pytest.mark.parametrize("big", [False, True])
def test_dense_sums_equal_the_plain_minimum_sum(big):
    rng = np.random.default_rng(5)
    dense = rng.integers(0, 3000 if big else 40, (300, 50)).astype(np.uint16)
    rows = rng.choice(300, 120, replace=False)
    counts = rng.integers(1, 4000 if big else 30, 120)       # big: past what uint16 sums hold
    expected = np.minimum(dense[rows].astype(np.int64), counts[:, None]).sum(axis=0)
    np.testing.assert_array_equal(dense_sums(dense, rows, counts), expected)
    cases = np.array([0, 3, 4, 17, 49])
    np.testing.assert_array_equal(dense_sums(dense, rows, counts, cases=cases), expected[cases])
    assert dense_sums(dense, rows[:0], counts[:0]).tolist() == [0] * 50


def test_preparing_an_index_keeps_no_representation(sift_memory):
    memory, reps = sift_memory
    fresh = CaseMemory.open(memory.root, config=memory.config, show_progress=False)
    scores = fresh.similarity("sift-matching", reps[0])
    assert not fresh.retriever.indexes["sift-matching"].loaded_from_disk        # it was prepared here
    assert all(r is None for r in fresh.cache.held["sift-matching"])     # read a chunk at a time
    np.testing.assert_allclose(scores, memory.similarity("sift-matching", reps[0]))


def test_fractal_intersections_equal_the_minimum_sum_with_heavy_rows():
    rng = np.random.default_rng(8)
    hashes, counts = _features(rng, 40)
    counts = [np.where(rng.random(len(c)) < 0.2, c * 4, c).astype(np.int32) for c in counts]  # up to ~1200
    index = build_index(hashes, counts, 0.1, "count")
    assert len(index.heavy) > 0 and len(index.dense) > 0 and index.dense.dtype == np.uint8
    maps = [dict(zip(h.tolist(), c.tolist())) for h, c in zip(hashes, counts)]
    for t in range(6):
        inter, fx = intersections(index, hashes[t], counts[t])
        expected = [sum(min(v, m.get(k, 0)) for k, v in maps[t].items()) for m in maps]
        np.testing.assert_array_equal(inter, expected)
        assert fx == counts[t].sum()


def test_sampled_prepare_reads_only_what_the_index_may_keep_and_equals_the_full_build():
    rng = np.random.default_rng(9)
    hashes, counts = _features(rng, 80)
    reps = [{"block_sizes": np.array([6], np.int32), "L0/hash": h, "L0/count": c}
            for h, c in zip(hashes, counts)]
    st = FractalStrategy(block_sizes=[6], sample=0.25, dense_sample=0.5, sample_min_cases=10)
    got = st.prepare(reps)[0]
    whole = build_index(hashes, counts, st.dense_fraction, "count", 0.25, 0.5)
    for t in range(6):
        np.testing.assert_array_equal(intersections(got, hashes[t], counts[t])[0],
                                      intersections(whole, hashes[t], counts[t])[0])
    np.testing.assert_array_equal(got.sizes, whole.sizes)


def test_a_sampled_index_finds_every_listed_feature_through_its_two_tables():
    rng = np.random.default_rng(10)
    hashes, counts = _features(rng, 60)
    index = build_index(hashes, counts, 0.1, "count", sample=0.25, dense_sample=0.5)
    assert index.frequent is not None and len(index.frequent_ids) > 0
    probe = np.concatenate(hashes[:5] + [rng.integers(-2**62, 2**62, 500)])
    np.testing.assert_array_equal(feature_ids(index, probe), index.vocab.lookup(probe))


@pytest.mark.parametrize("combine,salience", [("sum", "count"), ("max", "count"), ("sum", "idf")])
def test_fine_level_shortlist_scores_its_cases_exactly_and_bounds_the_rest(combine, salience):
    rng = np.random.default_rng(11)
    levels = [_features(rng, 60) for _ in range(3)]
    reps = [{"block_sizes": np.array([24, 12, 6], np.int32),
             **{f"L{lv}/{k}": levels[lv][j][i] for lv in range(3) for j, k in enumerate(("hash", "count"))}}
            for i in range(60)]
    params = dict(block_sizes=[24, 12, 6], sample_min_cases=0, combine_levels=combine,
                  salience=salience)
    short = FractalStrategy(shortlist=5, shortlist_levels=2, **params)
    exact = FractalStrategy(shortlist=0, **params)
    assert short.shortlisting(60) and not exact.shortlisting(60)
    assert not FractalStrategy(shortlist=5).shortlisting(1000)        # only above sample_min_cases
    assert not FractalStrategy(shortlist=5, sample_min_cases=0).shortlisting(50)   # ... and 10 x 5
    index = short.prepare(reps)
    assert len(index[2].dense) and len(index[1].dense)          # the dense tier is in the test
    assert any(len(ix.heavy) for ix in index[1:])               # ... and its uint16 rows
    assert short.index_variant(60) == "sampled+shortlist" and exact.index_variant(60) == "sampled"
    ranked_same = 0
    for t in range(0, 60, 4):
        target = {**reps[t], **{f"L{lv}/count": reps[t][f"L{lv}/count"] + 1 for lv in range(3)}}
        got, want = short.similarity(target, index), exact.similarity(target, index)
        per_level = short.level_similarities(target, index)
        np.testing.assert_allclose(per_level[0], exact.level_similarities(target, index)[0])
        top = np.argsort(-got, kind="stable")[:5]
        np.testing.assert_allclose(got[top], want[top])        # the shortlist is scored exactly
        rest = np.setdiff1d(np.arange(60), top)
        assert (got[rest] <= want[rest] + 1e-12).all()          # the others keep a lower bound
        assert got[rest].max() <= got[top].min() + 1e-12
        assert (got[rest] < want[rest]).any()                  # ... which is not the exact score
        ranked_same += int(np.argmax(got) == np.argmax(want))
    assert ranked_same == 15
