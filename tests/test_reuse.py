"""Reuse says when it cannot: untrusted transforms are refused with the reason, CaseMemory.reuse
falls back to the next candidate, then to the identity; on the bundled library every mapped
action model stays in the target image at a scale within the configured range."""

from __future__ import annotations

import os
from collections import Counter

import cv2
import numpy as np
import pytest

from cbr import CaseMemory, Config, Demonstration
from cbr.case import Case
from cbr.memory import Candidate, Retrieval
from cbr.strategies.reuse import SiftSimilarityReuse, within
from tests.conftest import TOY_CONFIG

CONFIG = Config.from_dict({**TOY_CONFIG, "reuse": {"method": "sift-similarity"}})
TRAJ = np.array([[100.0, 50.0, 0.2], [150.0, 80.0, 0.1], [120.0, 200.0, 0.0]])  # last: off-image


def _texture(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return cv2.GaussianBlur((rng.random((240, 320, 3)) * 255).astype(np.uint8), (5, 5), 0)


def _shifted(img: np.ndarray, dx: int) -> np.ndarray:
    out = np.zeros_like(img)
    out[:, dx:] = img[:, :-dx]
    return out


@pytest.mark.parametrize("matrix, reason", [
    (np.array([[-1.0, 0.0, 319.0], [0.0, 1.0, 0.0]]), "reflection"),
    (np.array([[1.0, 0.0, 900.0], [0.0, 1.0, 0.0]]), "out of the target image"),
    (np.array([[3.0, 0.0, 0.0], [0.0, 3.0, 0.0]]), "scale 3.00 is outside"),
    (np.array([[np.nan, 0.0, 0.0], [0.0, 1.0, 0.0]]), "not finite"),
])
def test_untrusted_transforms_are_refused_with_the_reason(monkeypatch, matrix, reason):
    base = _texture(3)
    case = Case(base, base, id="c", label="x", trajectory=TRAJ)

    def fake(src, dst, **kw):
        return matrix, np.ones((len(src), 1), np.uint8)
    monkeypatch.setattr("cbr.strategies.reuse.cv2.estimateAffinePartial2D", fake)
    out = SiftSimilarityReuse().reuse(case, Demonstration(base, base))
    assert not out.estimated and reason in out.reason
    np.testing.assert_array_equal(out.transform, np.eye(2, 3))
    np.testing.assert_array_equal(out.trajectory, TRAJ)


def test_reuse_falls_back_to_the_next_candidate_then_to_the_identity():
    base = _texture(3)
    target = Demonstration(_shifted(base, 30), _shifted(base, 30))
    unrelated = Case(_texture(8), _texture(8), id="unrelated", label="x", trajectory=TRAJ)
    plain = Case(_texture(9), _texture(9), id="plain", label="x")            # no action model
    good = Case(base, base, id="good", label="x", trajectory=TRAJ)
    memory = CaseMemory.from_cases([unrelated, plain, good], config=CONFIG)

    def retrieval(*cases: Case) -> Retrieval:
        return Retrieval(target, [Candidate(c, 1.0 - i / 10, {}, i + 1) for i, c in enumerate(cases)],
                         {}, {})

    out = memory.reuse(retrieval(unrelated, plain, good), target)
    assert out.estimated and out.case_id == "good"
    assert "case unrelated:" in out.reason and "SIFT correspondences" in out.reason
    assert "case plain has no action model" in out.reason and "used case good (rank 3)" in out.reason
    np.testing.assert_allclose(out.trajectory[:, 0], TRAJ[:, 0] + 30, atol=1.0)
    out = memory.reuse(retrieval(unrelated, plain), target)
    assert not out.estimated and out.case_id == "unrelated"
    assert "identity" in out.reason and "case unrelated:" in out.reason
    np.testing.assert_array_equal(out.trajectory, TRAJ)
    direct = memory.reuse(retrieval(good, unrelated), target)
    assert direct.estimated and direct.case_id == "good" and direct.reason == ""


@pytest.mark.slow
def test_reusing_the_top_1_of_bundled_cases_stays_in_the_image_at_a_sane_scale(tabletop_p1_p2):
    """Leave-one-out over the bundled library's first two participants (72 cases), retrieved by
    sift-matching (the config's reuse step is SIFT-based too). Every ``VCBR_REUSE_STEP``-th case
    (default 6) is a target against all the others; VCBR_REUSE_STEP=1 -s runs them all and
    prints the counts (docs/reliability.md)."""
    memory = CaseMemory.open(tabletop_p1_p2, show_progress=False)
    reuser = memory.reuser
    lo, hi = reuser.scale_range
    ids = [c.id for c in memory.cases]
    estimated = 0
    targets = memory.cases[::int(os.environ.get("VCBR_REUSE_STEP", "6"))]
    reasons: Counter = Counter()
    for case in targets:
        retrieval = memory.retrieve(case, k=3, candidates=[i for i in ids if i != case.id],
                                    strategy="sift-matching")
        out = memory.reuse(retrieval, case)
        source = memory.case(out.case_id)
        h, w = case.initial.image.shape[:2]
        inside = within(source.trajectory[:, :2], source.initial.image.shape, 0.0)
        assert within(out.trajectory[inside, :2], (h, w), 2.0).all(), (case.id, out.reason)
        assert within(out.trajectory[:, :2], (h, w), 0.2 * max(h, w)).all(), (case.id, out.reason)
        span = np.ptp(source.trajectory[:, :2], axis=0)
        mapped = np.ptp(out.trajectory[:, :2], axis=0)
        ratio = np.hypot(*mapped) / np.hypot(*span)
        assert lo - 0.01 <= ratio <= hi + 0.01, (case.id, ratio)
        np.testing.assert_array_equal(out.trajectory[:, 2:], source.trajectory[:, 2:])
        estimated += out.estimated
        if not out.estimated:
            assert "identity" in out.reason
        reasons["trusted top-1" if out.estimated and not out.reason else
                 "trusted a lower rank" if out.estimated else "identity"] += 1
    print(f"\nreuse over {len(targets)} bundled targets: {dict(reasons)}; 0 outside the image or "
          f"the scale range")
    assert estimated > 0                  # some neighbours share enough of the scene to map
