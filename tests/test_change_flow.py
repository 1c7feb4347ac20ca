"""The change-flow strategy (cbr/strategies/change_flow.py): it describes what changed, so a
transformation done on another object is closer than another transformation on the same one."""

from __future__ import annotations

import cv2
import numpy as np

from cbr.case import Demonstration
from cbr.strategies.change import changed_region
from cbr.strategies.change_flow import DESCRIPTOR, DIM, ChangeFlowStrategy


def _table(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    img = np.full((180, 300, 3), (150, 170, 185), np.float32)
    img += rng.normal(0, 3, img.shape)
    return img.clip(0, 255).astype(np.uint8)


def _obj(img, centre, size, colour, angle=0.0, shape="box"):
    out = img.copy()
    if shape == "box":
        pts = cv2.boxPoints(((float(centre[0]), float(centre[1])), (size * 1.6, size), angle)).astype(np.int32)
        cv2.fillConvexPoly(out, pts, colour, cv2.LINE_AA)
    else:
        cv2.ellipse(out, (int(centre[0]), int(centre[1])), (size, int(size * 0.6)), angle, 0, 360,
                    colour, -1, cv2.LINE_AA)
    return out


def _demo(motion: str, size: int, colour, shape: str, seed: int) -> Demonstration:
    base = _table(seed)
    start = np.array([110.0, 90.0])
    si = _obj(base, start, size, colour, 10.0, shape)
    if motion == "slide":
        sf = _obj(base, start + [55, 0], size, colour, 10.0, shape)
    elif motion == "turn":
        sf = _obj(base, start, size, colour, 55.0, shape)
    else:                                                     # a long move up and right
        sf = _obj(base, start + [120, -55], size, colour, 10.0, shape)
    return Demonstration(si, sf)


def test_same_motion_on_other_objects_beats_other_motions_on_the_same_object():
    s = ChangeFlowStrategy()
    motions = ("slide", "turn", "carry")
    cases = [_demo(m, 16, (40, 40, 200), "box", 1) for m in motions]
    prepared = s.prepare([s.encode(c) for c in cases])
    for m in motions:
        for size, colour, shape in ((24, (60, 180, 60), "ellipse"), (11, (200, 90, 30), "box")):
            scores = s.similarity(s.encode(_demo(m, size, colour, shape, 7)), prepared)
            assert motions[int(np.argmax(scores))] == m, (m, shape, scores)


def test_descriptor_terms_mean_what_they_say():
    s = ChangeFlowStrategy()
    names = [n for n, _ in DESCRIPTOR]
    slide = s.encode(_demo("slide", 16, (40, 40, 200), "box", 3))["descriptor"]
    turn = s.encode(_demo("turn", 16, (40, 40, 200), "box", 3))["descriptor"]
    assert slide[names.index("direction_x")] > 0.5 > abs(slide[names.index("direction_y")])
    assert slide[names.index("displacement_rel")] > turn[names.index("displacement_rel")]
    assert turn[names.index("rotation")] > slide[names.index("rotation")]
    still = Demonstration(_table(4), _table(4))
    rep = s.encode(still)
    assert rep["descriptor"].shape == (DIM,) and rep["descriptor"][-1] == 1.0
    assert s.diagnose(rep) and not s.diagnose(s.encode(_demo("slide", 16, (40, 40, 200), "box", 3)))


def test_a_change_touching_the_border_is_dropped_or_kept_as_configured():
    a = _table(5).astype(np.float32)
    b = a.copy()
    b[60:120, 0:40] = 255.0                   # an arm reaching in from the left edge
    b[80:100, 150:170] = 0.0                  # an object appearing in the middle
    drop = changed_region(a, b, 30.0, 20, True)
    keep = changed_region(a, b, 30.0, 20, False)
    assert drop[90, 160] and not drop[90, 20] and keep[90, 20]


def _with_arm(img: np.ndarray, tip) -> np.ndarray:
    """A grey arm reaching up from the bottom border to ``tip`` (x, y), 18 px wide."""
    out = img.copy()
    cv2.line(out, (int(tip[0]), img.shape[0] - 1), (int(tip[0]), int(tip[1])), (215, 215, 215), 18)
    return out


def test_border_body_keeps_a_change_the_arm_touches_and_drops_only_the_arm():
    """The arm left in S_f touching the slid object: ``border: drop`` drops the object's arrival
    with the arm (one region reaching the border), so the slide reads as a thing that left;
    ``border: body`` keeps it, so the slide reads as the same slide without the arm, and the arm
    alone reads as no change."""
    slid = _demo("slide", 16, (40, 40, 200), "box", 4)
    touched = Demonstration(slid.initial.image, _with_arm(slid.final.image, (165, 106)))
    only_arm = Demonstration(slid.initial.image, _with_arm(slid.initial.image, (40, 60)))
    balance, unchanged = 0, DIM - 1
    drop, body = ChangeFlowStrategy(border="drop"), ChangeFlowStrategy(border="body")
    dropped = drop.encode(touched)["descriptor"]
    clean, kept = (body.encode(d)["descriptor"] for d in (slid, touched))
    assert dropped[balance] > 0.9 and abs(clean[balance]) < 0.2       # only the departure is left
    assert abs(kept[balance] - clean[balance]) < 0.2 and kept[unchanged] == 0.0
    assert np.abs(kept - clean).sum() < 0.5 * np.abs(dropped - clean).sum()
    assert kept[2] > 0.5 and clean[2] > 0.5                            # still a slide to the right
    assert body.encode(only_arm)["descriptor"][unchanged] == 1.0


def test_a_case_scores_the_same_bits_whatever_rows_it_is_prepared_with():
    """As a shard of a sharded memory holds some rows and one process all: the score of a case is
    the same to the last bit (a matrix product summed each row in an order that depends on the
    number of rows, and a sharded ranking differed from one process's)."""
    s = ChangeFlowStrategy()
    rng = np.random.default_rng(0)
    reps = [{"descriptor": rng.uniform(-1, 1, DIM).astype(np.float32), "arrows": np.zeros((0, 4), np.float32)}
            for _ in range(37)]
    target = {"descriptor": rng.uniform(-1, 1, DIM).astype(np.float32)}
    whole = s.similarity(target, s.prepare(reps))
    for lo, hi in ((0, 1), (5, 9), (3, 37), (36, 37)):
        assert np.array_equal(s.similarity(target, s.prepare(reps[lo:hi])), whole[lo:hi])


def test_border_body_drops_what_still_reaches_the_border_after_the_body(monkeypatch):
    """What the body mask misses (here: all of it, the mask found nothing) and still touches the
    border goes as with ``border: drop``, so an arm left in S_f away from the object, or a strip a
    camera's motion leaves along an edge, is no change; the slide is read as without it."""
    import cbr.strategies.change_flow as change_flow

    slid = _demo("slide", 16, (40, 40, 200), "box", 4)
    away = Demonstration(slid.initial.image, _with_arm(slid.final.image, (40, 60)))
    body, drop, keep = (ChangeFlowStrategy(border=b) for b in ("body", "drop", "keep"))
    monkeypatch.setattr(change_flow, "body_mask", lambda a, b, changed: np.zeros(changed.shape, bool))
    got, dropped = body.encode(away)["descriptor"], drop.encode(away)["descriptor"]
    np.testing.assert_array_equal(got, dropped)
    assert np.abs(got - keep.encode(away)["descriptor"]).sum() > 0.1     # the arm counted there
