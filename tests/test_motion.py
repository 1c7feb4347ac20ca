"""motion: the shape of the hand's stroke, invariant to the camera's frame, the recorder's rate and
the direction of the stroke; silent (0) without an action model; the case digest holds the action
model so a cached stroke is never another trajectory's."""

import hashlib

import numpy as np
import pytest

from cbr.case import Case, Demonstration
from cbr.strategies.motion import MotionStrategy, stroke
from cbr.testing import check_strategy

BLANK = np.zeros((240, 320, 3), np.uint8)


def _traj(kind: str, rows: int = 40, angle: float = 0.0, length: float = 80.0) -> np.ndarray:
    """An approach, a stroke with the gripper closed, a retreat (x, y px; z m; gripper)."""
    t = np.linspace(0, 1, rows)
    u = np.array([np.cos(angle), np.sin(angle)])
    start = np.array([100.0, 120.0])
    xy, z = np.zeros((rows, 2)), np.full(rows, 0.02)
    if kind == "push":           # slide along the table
        xy[:] = start + np.outer(t, u) * length
    elif kind == "carry":        # lift, carry, lower
        xy[:] = start + np.outer(t, u) * length
        z = 0.02 + 0.12 * np.sin(np.pi * t)
    elif kind == "press":        # a short stroke down
        xy[:] = start + np.outer(t, u) * 5.0
        z = 0.10 - 0.03 * t
    approach = np.column_stack([np.linspace(-60, start[0], 10), np.full(10, 120.0), np.full(10, 0.35), np.zeros(10)])
    retreat = approach[::-1].copy()
    return np.vstack([approach, np.column_stack([xy, z, np.ones(rows)]), retreat])


def _demo(traj, image=BLANK) -> Demonstration:
    return Demonstration(image, image, trajectory=traj)


def _similarity(s: MotionStrategy, target: Demonstration, cases: list[Demonstration]) -> np.ndarray:
    return s.similarity(s.encode(target), s.prepare([s.encode(c) for c in cases]))


def test_the_stroke_is_what_the_closed_gripper_did():
    traj = _traj("push")
    seg = stroke(traj)
    assert len(seg) == 40 and (seg[:, 3] == 1).all()
    assert len(stroke(traj[:, :3])) == len(traj)          # no gripper column: the whole model


def test_a_stroke_is_the_same_through_another_camera_frame_and_recorder_rate():
    s = MotionStrategy()
    base = s.encode(_demo(_traj("carry")))["signals"]
    # the camera turned 70 degrees, twice the resolution, shifted: x, y follow; the image doubles
    traj = _traj("carry")
    c, si = np.cos(1.2), np.sin(1.2)
    moved = traj.copy()
    moved[:, :2] = 2.0 * traj[:, :2] @ np.array([[c, si], [-si, c]]) + [37.0, -15.0]
    turned = s.encode(_demo(moved, np.zeros((480, 640, 3), np.uint8)))["signals"]
    np.testing.assert_allclose(turned, base, atol=1e-4)
    # recorded at three times the rate
    fine = np.column_stack([np.interp(np.linspace(0, len(traj) - 1, 3 * len(traj)), np.arange(len(traj)), col)
                            for col in traj.T])
    fine[:, 3] = fine[:, 3] > 0.999           # closed from the row it closed at
    np.testing.assert_allclose(s.encode(_demo(fine))["signals"], base, atol=0.02)


def test_a_push_finds_a_push_the_other_way_before_a_carry_or_a_press():
    s = MotionStrategy()
    cases = [_demo(_traj("carry", angle=2.0)), _demo(_traj("press")), _demo(_traj("push", angle=2.5, length=70))]
    scores = _similarity(s, _demo(_traj("push", angle=-0.4)), cases)
    assert scores.argmax() == 2, scores
    carry = _similarity(s, _demo(_traj("carry", angle=1.0, length=90)), cases)
    assert carry.argmax() == 0, carry


def test_without_an_action_model_it_says_nothing():
    s = MotionStrategy()
    none = Demonstration(BLANK, BLANK)
    rep = s.encode(none)
    assert int(rep["has"]) == 0 and s.diagnose(rep)
    cases = [_demo(_traj("push")), none, _demo(_traj("press"))]
    assert (_similarity(s, none, cases) == 0).all()           # a target without one: no ranking
    scores = _similarity(s, _demo(_traj("push")), cases)
    assert scores[1] == 0 and (scores[[0, 2]] > 0).all()       # a case without one: below every stroke


def test_the_digest_holds_the_action_model():
    a, b = _demo(_traj("push")), _demo(_traj("press"))
    assert a.digest() != b.digest()
    assert a.digest() == _demo(_traj("push")).digest()
    plain = Demonstration(BLANK, BLANK)          # no action model: the images' hash, as before
    want = hashlib.sha1((plain.initial.digest() + plain.final.digest()).encode()).hexdigest()
    assert plain.digest() == want
    case = Case(BLANK, BLANK, id="c", label="push", trajectory=_traj("push"))
    assert case.digest() == a.digest()


def test_it_passes_the_strategy_checks():
    check_strategy(MotionStrategy())


def test_explanation_draws_both_strokes():
    s = MotionStrategy()
    t, c = _demo(_traj("push")), Case(BLANK, BLANK, id="c", label="push", trajectory=_traj("carry"))
    (fig,) = s.explain(s.encode(t), s.encode(c), t, c)
    assert fig.counts == {"target_has": 1, "case_has": 1} and fig.image.ndim == 3
    assert "height" in s.explain_summary(s.encode(t), s.encode(c))


@pytest.mark.parametrize("bad", [{"samples": 1}, {"xy_scale": 0}, {"z_scale": -1}])
def test_bad_parameters_are_refused(bad):
    with pytest.raises(Exception, match="motion|samples|scale"):
        MotionStrategy(**bad)
