"""Fractal strategy: known answers for codes, features and Tversky similarity."""

from __future__ import annotations

from collections import Counter

import cv2
import numpy as np
import pytest

from cbr.case import Demonstration
from cbr.strategies.fractal import (FractalStrategy, code_features, derive_block_sizes,
                                feature_subsets, search_level)


def texture(seed: int, shape=(180, 300), lo: int = 20, hi: int = 200) -> np.ndarray:
    rng = np.random.default_rng(seed)
    img = cv2.GaussianBlur((rng.random(shape) * 255).astype(np.uint8), (3, 3), 0).astype(np.float32)
    img = (img - img.min()) / (img.max() - img.min())
    return (lo + img * (hi - lo)).astype(np.uint8)


def codes_of(rep, level):
    return rep[f"L{level}/codes"]


def test_block_sizes_for_the_papers_image_size():
    assert derive_block_sizes(300, 180, 7, 6) == [60, 30, 20, 15, 12, 10, 6]
    sizes = derive_block_sizes(256, 256, 7, 6)
    assert len(sizes) == 7 and sizes == sorted(sizes, reverse=True) and min(sizes) >= 6


def test_identity_gives_identity_codes_zero_shift_zero_translation():
    img = texture(1)
    s = FractalStrategy()
    rep = s.encode_images(img, img)
    for level in range(7):
        c = codes_of(rep, level)
        assert np.all(c[:, 4] == 0), f"level {level}: a non-identity transform"
        assert np.allclose(c[:, 6:], 0, atol=1e-3)
        assert np.all(c[:, 0:2] == c[:, 2:4])


def test_rotation_by_90_degrees_gives_rotation_codes():
    img = texture(2, shape=(120, 120))
    rotated = np.ascontiguousarray(np.rot90(img, -1))  # clockwise
    s = FractalStrategy(working_size=[120, 120])
    rep = s.encode_images(img, rotated)
    for level, b in enumerate(s.sizes()):
        c = codes_of(rep, level)
        assert np.mean(c[:, 4] == 1) > 0.95, f"level {level} (block {b}): not rot90"
        # block (x, y) lands at (n - y - b, x) under a clockwise quarter turn
        expect = np.stack([120 - c[:, 1] - b, c[:, 0]], axis=1)
        assert np.mean(np.all(c[:, 2:4] == expect, axis=1)) > 0.95


def test_paper_transform_set_has_no_diagonal_reflections():
    img = texture(3, shape=(120, 120))
    transposed = np.ascontiguousarray(img.T)
    dihedral = FractalStrategy(working_size=[120, 120]).encode_images(img, transposed)
    paper = FractalStrategy(working_size=[120, 120], transforms="paper").encode_images(img, transposed)
    assert np.mean(codes_of(dihedral, 3)[:, 4] == 6) > 0.95
    assert not np.isin(codes_of(paper, 3)[:, 4], [6, 7]).any()


@pytest.mark.parametrize("model, expected", [("mean", 20.0), ("contraction", 15.0)])
def test_uniform_brightness_change_gives_the_colour_shift(model, expected):
    img = texture(4)
    brighter = (img.astype(np.int16) + 20).clip(0, 255).astype(np.uint8)
    rep = FractalStrategy(shift_model=model).encode_images(img, brighter)
    for level in range(7):
        c = codes_of(rep, level)
        assert np.all(c[:, 4] == 0)
        assert np.median(c[:, 6]) == pytest.approx(expected, abs=0.5)


def test_translated_object_yields_its_translation_feature():
    bg = np.full((180, 300), 128, np.uint8)
    obj = texture(5, shape=(40, 40))
    before, after = bg.copy(), bg.copy()
    before[60:100, 60:100] = obj
    after[70:110, 80:120] = obj                       # moved by (tx, ty) = (20, 10)
    s = FractalStrategy(block_sizes=[10], features=["T"])
    rep = s.encode_images(before, after)
    c = codes_of(rep, 0)
    inside = (c[:, 0] >= 60) & (c[:, 0] < 100) & (c[:, 1] >= 60) & (c[:, 1] < 100)
    t = c[inside][:, 2:4] - c[inside][:, 0:2]
    assert inside.sum() == 16 and np.all(t == [20, 10])
    # the hashed translation feature (2, 1) in block units is in the representation, 16 times
    probe = np.array([[60, 60, 80, 70, 0, 0, 0]], np.float32)
    h = code_features(probe, 10, feature_subsets(["T"]), 8.0, 1.0)[0]
    assert rep["L0/count"][rep["L0/hash"] == h].tolist() == [16]


def _demo(img_a, img_b):
    return Demonstration(cv2.cvtColor(img_a, cv2.COLOR_GRAY2BGR), cv2.cvtColor(img_b, cv2.COLOR_GRAY2BGR))


def test_similarity_properties():
    s = FractalStrategy()
    shift = lambda im: np.roll(im, 30, axis=1)          # noqa: E731
    flip = lambda im: np.ascontiguousarray(im[::-1])    # noqa: E731
    demos = [_demo(texture(10), shift(texture(10))), _demo(texture(11), shift(texture(11))),
             _demo(texture(12), flip(texture(12))), _demo(texture(13), flip(texture(13)))]
    reps = [s.encode(d) for d in demos]
    index = s.prepare(reps)
    sims = np.array([s.similarity(r, index) for r in reps])
    assert np.all(sims >= 0) and np.all(sims <= 7 + 1e-9)
    assert np.allclose(np.diag(sims), 7.0)                 # identical: 1 per level
    assert np.all(np.diag(sims)[:, None] >= sims)
    assert sims[0, 1] > sims[0, 2] and sims[0, 1] > sims[0, 3]   # same transformation wins
    assert sims[2, 3] > sims[2, 0] and sims[2, 3] > sims[2, 1]
    assert np.allclose(sims, sims.T)                        # alpha = beta: symmetric


def test_batch_similarity_equals_multiset_tversky():
    s = FractalStrategy(alpha=0.7, beta=0.2, levels=3, min_block=15)
    reps = [s.encode(_demo(texture(i), np.roll(texture(i), 5 * i, axis=0))) for i in range(4)]
    got = s.level_similarities(reps[0], s.prepare(reps))
    for level in range(len(s.sizes())):
        x = Counter(dict(zip(reps[0][f"L{level}/hash"].tolist(), reps[0][f"L{level}/count"].tolist())))
        for j, r in enumerate(reps):
            y = Counter(dict(zip(r[f"L{level}/hash"].tolist(), r[f"L{level}/count"].tolist())))
            inter = sum((x & y).values())
            want = inter / (inter + 0.7 * (sum(x.values()) - inter) + 0.2 * (sum(y.values()) - inter))
            assert got[level, j] == pytest.approx(want)


def test_mutual_representation_unites_both_directions():
    a, b = texture(20), np.roll(texture(20), 12, axis=1)
    one = FractalStrategy(levels=2, min_block=30).encode_images(a, b)
    both = FractalStrategy(levels=2, min_block=30, mutual=True).encode_images(a, b)
    assert both["L0/count"].sum() == 2 * one["L0/count"].sum()


def test_search_level_matches_a_brute_force_search():
    rng = np.random.default_rng(7)
    src = rng.random((1, 24, 36)).astype(np.float32) * 255
    dst = rng.random((1, 24, 36)).astype(np.float32) * 255
    from cbr.strategies.fractal.search import _grid_blocks, dihedral
    codes = search_level(src, dst, 6, range(8), tie_weight=0.0)
    sb, sp = _grid_blocks(src, 6)
    db, dp = _grid_blocks(dst, 6)
    for n in range(len(sb)):
        best = min(((np.sum((dihedral(sb[n], k) - sb[n].mean() - (db[m] - db[m].mean())) ** 2), k, m)
                    for k in range(8) for m in range(len(db))))
        assert (codes[n, 4], tuple(codes[n, 2:4])) == (best[1], tuple(dp[best[2]]))
        assert codes[n, 5] == pytest.approx(best[0], rel=1e-3)


def test_shake_estimate_ignores_the_moved_object():
    from cbr.strategies.registration import dominant_shift, shake_shift

    bg = texture(30, lo=90, hi=130).astype(np.float32)
    shaken = cv2.warpAffine(bg, np.float32([[1, 0, 1.4], [0, 1, -0.8]]), bg.shape[::-1],
                            borderMode=cv2.BORDER_REFLECT)
    before, after = bg.copy(), shaken.copy()
    obj = texture(31, shape=(50, 70), lo=0, hi=255).astype(np.float32)
    before[40:90, 30:100] = obj
    after[60:110, 160:230] = obj                    # the skill moves it by (130, 20)
    dx, dy = shake_shift(before, after)
    assert abs(dx - 1.4) < 0.3 and abs(dy + 0.8) < 0.3
    ddx, ddy = dominant_shift(before, after)        # whole-image correlation follows the object
    assert abs(ddx - 130) < 2 and abs(ddy - 20) < 2


def test_idf_salience_equals_weighted_multiset_tversky():
    s = FractalStrategy(levels=2, min_block=30, salience="idf")
    reps = [s.encode(_demo(texture(i), np.roll(texture(i), 7 * i, axis=1))) for i in range(5)]
    got = s.level_similarities(reps[0], s.prepare(reps))
    n = len(reps)
    for level in range(2):
        counters = [Counter(dict(zip(r[f"L{level}/hash"].tolist(), r[f"L{level}/count"].tolist()))) for r in reps]
        df = Counter(h for c in counters for h in c)
        w = {h: np.log((1 + n) / (1 + d)) + 1 for h, d in df.items()}
        f = lambda c: sum(w[h] * k for h, k in c.items())  # noqa: E731
        for j, y in enumerate(counters):
            inter = f(counters[0] & y)
            assert got[level, j] == pytest.approx(inter / (f(counters[0]) + f(y) - inter))


def test_dense_search_finds_an_off_grid_translation():
    img = texture(40)
    moved = np.roll(img, 3, axis=1)                  # 3 px: not a multiple of any block size
    grid = FractalStrategy(block_sizes=[12]).encode_images(img, moved)["L0/codes"]
    dense = FractalStrategy(block_sizes=[12], search="dense", stride=3).encode_images(img, moved)["L0/codes"]
    inner = (dense[:, 0] >= 12) & (dense[:, 0] < 300 - 24)
    assert np.all(dense[inner, 2] - dense[inner, 0] == 3) and np.all(dense[inner, 3] == dense[inner, 1])
    assert not np.all(grid[inner, 2] - grid[inner, 0] == 3)


def test_per_channel_colour_shift():
    bgr = np.stack([texture(41), texture(42), texture(43)], axis=2)
    redder = bgr.copy()
    redder[:, :, 2] = (bgr[:, :, 2].astype(np.int16) + 24).clip(0, 255).astype(np.uint8)
    c = FractalStrategy(colour="channels", block_sizes=[20]).encode_images(bgr, redder)["L0/codes"]
    assert np.all(c[:, 4] == 0)
    np.testing.assert_allclose(np.median(c[:, 6:9], axis=0), [0, 0, 24], atol=0.5)


def test_max_over_levels_stays_within_one():
    s = FractalStrategy(combine_levels="max", levels=3, min_block=20)
    reps = [s.encode(_demo(texture(i), np.roll(texture(i), 9, axis=1))) for i in (50, 51)]
    sims = s.similarity(reps[0], s.prepare(reps))
    assert sims[0] == pytest.approx(1.0) and 0 <= sims[1] <= 1
