"""SIFT strategies: known answers, matcher-mode ordering, agreement with OpenCV, degenerate input."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from cbr.case import Demonstration
from cbr.strategies.sift import SiftFeatures, match_pair, match_segments
from cbr.strategies.sift_matching import SiftMatchingStrategy
from cbr.strategies.sift_transformation import SiftTransformationStrategy


def blobs(seed: int, shape=(360, 600)) -> np.ndarray:
    """A scene of random textured shapes: plenty of SIFT features."""
    rng = np.random.default_rng(seed)
    img = np.full(shape + (3,), 120, np.uint8)
    for _ in range(120):
        colour = tuple(int(v) for v in rng.integers(0, 255, 3))
        c = (int(rng.integers(0, shape[1])), int(rng.integers(0, shape[0])))
        if rng.random() < 0.5:
            cv2.circle(img, c, int(rng.integers(4, 20)), colour, -1)
        else:
            cv2.rectangle(img, c, (c[0] + int(rng.integers(5, 30)), c[1] + int(rng.integers(5, 30))), colour, -1)
    return img


def crop(img, x, y, w=300, h=180):
    return np.ascontiguousarray(img[y:y + h, x:x + w])


def test_known_translation_recovers_angle_and_length():
    big = blobs(1)
    tx, ty = 24, -18                      # the scene moves right and up in the final image
    si, sf = crop(big, 100, 80), crop(big, 100 - tx, 80 - ty)
    s = SiftTransformationStrategy(blur_levels=1)
    rep = s.encode(Demonstration(si, sf))
    t = rep["L0/t"]
    assert len(t) >= 15
    theta, length = math.atan2(ty, tx), math.hypot(tx, ty) / math.hypot(300, 180)
    good = (np.abs(np.angle(np.exp(1j * (t[:, 2] - theta)))) < 0.05) & (np.abs(t[:, 3] - length) < 0.005)
    assert good.mean() > 0.8
    np.testing.assert_allclose(rep["L0/dst"][good] - rep["L0/src"][good], [[tx, ty]] * good.sum(), atol=1.0)


def _demos():
    out = []
    for seed in range(5):
        big = blobs(10 + seed)
        out.append(Demonstration(crop(big, 50, 50), crop(big, 50 + 10 * seed, 60)))
    return out


@pytest.mark.parametrize("strategy", [SiftMatchingStrategy(), SiftMatchingStrategy(score="normalised"),
                                      SiftMatchingStrategy(matcher="paper"),
                                      SiftTransformationStrategy(), SiftTransformationStrategy(combine_levels="sum")])
def test_identical_demonstrations_score_best(strategy):
    demos = _demos()
    reps = [strategy.encode(d) for d in demos]
    index = strategy.prepare(reps)
    for i, r in enumerate(reps):
        sims = strategy.similarity(r, index)
        assert np.all(np.isfinite(sims))
        assert int(np.argmax(sims)) == i


def test_verified_never_above_ratio_never_above_paper():
    demos = _demos()
    s = SiftMatchingStrategy(matcher="paper")
    reps = [s.encode(d) for d in demos]
    index = s.prepare(reps)
    for r in reps:
        c = {m: s.match_counts(r, index, mode=m) for m in ("paper", "ratio", "verified")}
        for state in ("initial", "final"):
            assert np.all(c["verified"][state] <= c["ratio"][state])
            assert np.all(c["ratio"][state] <= c["paper"][state])
            assert c["paper"][state].sum() > c["verified"][state].sum() > 0


def test_paper_mode_equals_opencv_cross_checked_brute_force():
    demos = _demos()
    s = SiftMatchingStrategy(matcher="paper")
    reps = [s.encode(d) for d in demos]
    got = s.match_counts(reps[0], s.prepare(reps))["initial"]
    bf = cv2.BFMatcher(cv2.NORM_L2, crossCheck=True)
    q = reps[0]["initial/descriptors"].astype(np.float32)
    want = [len(bf.match(q, r["initial/descriptors"].astype(np.float32))) for r in reps]
    assert np.abs(got - want).max() <= 1   # float ties may fall either way


def test_pair_matcher_modes_are_nested():
    a, b = _demos()[1].initial.image, _demos()[1].final.image
    s = SiftMatchingStrategy()
    fa, fb = s.features(a), s.features(b)
    sets = {m: set(zip(*map(list, match_pair(fa, fb, m, 0.8, 8.0, 4)))) for m in ("paper", "ratio", "verified")}
    assert sets["verified"] <= sets["ratio"] <= sets["paper"] and sets["verified"]


def test_degenerate_demonstrations_give_finite_scores_and_diagnostics():
    flat = np.full((180, 300, 3), 128, np.uint8)
    single = flat.copy()
    cv2.circle(single, (150, 90), 10, (255, 255, 255), -1)   # one blob: one or two features
    busy = _demos()[0].initial.image
    targets = [Demonstration(flat, flat), Demonstration(busy, single), Demonstration(busy, flat)]
    for s in (SiftMatchingStrategy(), SiftTransformationStrategy(matcher="paper")):
        cases = [s.encode(d) for d in _demos()[:2] + targets]
        index = s.prepare(cases)
        for t in targets:
            rep = s.encode(t)
            assert np.all(np.isfinite(s.similarity(rep, index)))
        notes = s.diagnose(s.encode(targets[0]))
        assert notes and "no SIFT features" in notes[0]
    st = SiftTransformationStrategy()
    collapse = st.diagnose(st.encode(Demonstration(busy, single)))
    assert any("map onto" in n for n in collapse)
    assert any("no transformation at any blur level" in n for n in st.diagnose(st.encode(targets[2])))


def test_case_without_transformations_costs_the_maximum():
    s = SiftTransformationStrategy(blur_levels=2)
    busy = _demos()[0]
    flat = np.full((180, 300, 3), 128, np.uint8)
    reps = [s.encode(busy), s.encode(Demonstration(flat, flat))]
    d = s.level_distances(reps[0], s.prepare(reps))
    n0 = len(reps[0]["L0/t"])
    assert d[0, 0] == pytest.approx(0.0, abs=1e-3)
    assert d[0, 1] == pytest.approx(s.max_diff * n0)


def test_empty_features_object():
    empty = SiftFeatures(np.zeros((0, 2), np.float32), np.zeros((0, 128), np.uint8))
    i, j = match_pair(empty, empty, "verified", 0.8, 8.0, 4)
    assert len(i) == len(j) == 0


def test_retrieval_carries_the_diagnostics():
    from cbr import CaseMemory, Config
    from cbr.case import Case

    config = Config.from_dict({"strategies": {"sift-matching": {}, "sift-transformation": {}}})
    cases = [Case(d.initial.image, d.final.image, id=f"c{i}", label="x") for i, d in enumerate(_demos()[:3])]
    memory = CaseMemory.from_cases(cases, config=config)
    flat = np.full((180, 300, 3), 128, np.uint8)
    r = memory.retrieve(Demonstration(flat, flat))
    assert any("no SIFT features" in n for n in r.diagnostics)
    assert memory.retrieve(_demos()[4]).diagnostics == []


@pytest.mark.parametrize("chunk", [1 << 19, 2000])
def test_segment_matches_equal_a_float64_brute_force(chunk, monkeypatch):
    """The one-product distances are exact for uint8 descriptors, extreme values included, in
    one chunk or in many (2000 entries: a segment or two a chunk)."""
    import cbr.strategies.sift as sift

    monkeypatch.setattr(sift, "_CHUNK", chunk)
    rng = np.random.default_rng(3)
    q = rng.integers(0, 256, (40, 128)).astype(np.uint8)
    q[0] = 255
    lengths = rng.integers(1, 30, 12)
    base = rng.integers(0, 256, (int(lengths.sum()), 128)).astype(np.uint8)
    base[0], base[1] = 255, 0
    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])
    m = match_segments(q, base, starts, 0.8)
    got = set(zip(m.query.tolist(), m.base.tolist(), m.ratio_ok.tolist()))
    want = set()
    d = ((base[:, None, :].astype(np.float64) - q[None].astype(np.float64)) ** 2).sum(-1)
    for s, lo in enumerate(starts):
        seg = d[lo:lo + lengths[s]]
        for j in range(len(seg)):
            i = int(np.argmin(seg[j]))
            if seg[j, i] <= seg[:, i].min():            # cross-checked within the segment
                col = np.sort(seg[:, i])
                second = col[1] if len(col) > 1 else np.inf
                want.add((i, int(lo + j), bool(seg[j, i] < 0.64 * second)))
    assert got == want and len(got) > 12
