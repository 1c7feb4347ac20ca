"""Bringing S_f into S_i's camera (cbr/strategies/registration.py) and change-flow's use of it: a
camera's exposure and bump between the two states are undone, a moved object is not mistaken
for the camera, and a residual misregistration of a pixel is not a change."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from cbr.case import Demonstration
from cbr.strategies.change import blurred_difference, changed_region, tolerant_difference
from cbr.strategies.change_flow import DESCRIPTOR, ChangeFlowStrategy
from cbr.strategies.registration import (camera_motion, direct_similarity, flow_similarity, match_colour,
                                     register_direct, register_similarity)


def _texture(seed: int, shape=(180, 300)) -> np.ndarray:
    """A smooth random texture, like a sand table: something for optical flow to follow."""
    rng = np.random.default_rng(seed)
    small = rng.uniform(60, 200, (shape[0] // 6, shape[1] // 6, 3)).astype(np.float32)
    return cv2.GaussianBlur(cv2.resize(small, shape[::-1], interpolation=cv2.INTER_CUBIC), (0, 0), 1.5)


def _bump(img: np.ndarray, angle: float, scale: float, shift) -> tuple[np.ndarray, np.ndarray]:
    h, w = img.shape[:2]
    m = cv2.getRotationMatrix2D((w / 2, h / 2), angle, scale)
    m[:, 2] += shift
    return cv2.warpAffine(img, m, (w, h), borderMode=cv2.BORDER_REFLECT), m


def _grey(img: np.ndarray) -> np.ndarray:
    return cv2.cvtColor(img.clip(0, 255).astype(np.uint8), cv2.COLOR_BGR2GRAY)


def test_match_colour_undoes_a_gain_offset_and_white_balance():
    a = _texture(1)
    b = np.clip(a * np.array([0.8, 0.9, 0.75], np.float32) + 15.0, 0, 255)
    assert np.abs(b - a).mean() > 10
    assert np.abs(match_colour(b, a) - a).mean() < 1.0


def test_flow_similarity_recovers_a_camera_bump_and_refuses_a_flat_image():
    a = _texture(2)
    b, m = _bump(a, 3.0, 1.03, (2.5, -1.5))
    model = flow_similarity(_grey(a), _grey(b))
    assert model is not None
    h, w = a.shape[:2]
    corners = np.array([[8, 8, 1], [w - 8, 8, 1], [8, h - 8, 1], [w - 8, h - 8, 1]], float).T
    assert np.abs(model @ corners - m @ corners).max() < 0.75
    warped = register_similarity(a, b, _grey(a), _grey(b))
    inner = (slice(15, -15), slice(15, -15))
    assert np.abs(warped[inner] - a[inner]).mean() < 0.25 * np.abs(b[inner] - a[inner]).mean()
    flat = np.full((180, 300), 128, np.uint8)
    assert flow_similarity(flat, flat) is None


def test_a_pixel_of_misregistration_is_not_a_change_but_an_object_is():
    rng = np.random.default_rng(3)
    blocks = rng.uniform(40, 220, (18, 30, 3)).astype(np.float32)
    a = cv2.resize(blocks, (300, 180), interpolation=cv2.INTER_NEAREST)    # sharp edges
    b = np.roll(a, 1, axis=1)                                               # a one-pixel residual
    cv2.rectangle(b, (140, 70), (170, 100), (255, 0, 255), -1)              # and a new object
    outside = np.ones(a.shape[:2], bool)
    outside[62:109, 132:179] = False
    outside[:, :4] = outside[:, -4:] = False
    assert (blurred_difference(a, b, 0)[outside] > 30).sum() > 500          # edges everywhere
    assert (blurred_difference(a, b, 1)[outside] > 30).sum() == 0
    tolerant = changed_region(a, b, 30.0, 20, True, tolerance=1)
    assert tolerant[75:95, 145:165].all()                                   # the object is still a change
    assert not tolerant[outside].any()
    assert np.array_equal(tolerant_difference(a, a, 1), np.zeros(a.shape[:2], np.float32))


def test_a_bump_is_measured_in_the_camera_s_pixels_when_the_working_size_stretches_them():
    """A camera image 600 x 360 turned 3 degrees and zoomed 2 %, both states resized unevenly
    to 300 x 100: the fit in camera pixels gives the bump back (3 + 100 log 1.02 = 4.98)."""
    big = cv2.resize(_texture(9), (600, 360), interpolation=cv2.INTER_CUBIC)
    turned, _ = _bump(big, 3.0, 1.02, (0.0, 0.0))
    small = [cv2.resize(x, (300, 100), interpolation=cv2.INTER_AREA) for x in (big, turned)]
    pixel = (600 / 300, 360 / 100)
    model = flow_similarity(_grey(small[0]), _grey(small[1]), pixel)
    assert model is not None
    assert abs(camera_motion(model, pixel) - (3.0 + 100 * np.log(1.02))) < 0.6
    assert abs(camera_motion(model) - camera_motion(model, pixel)) > 1.0   # stretched, it is not one
    assert flow_similarity(np.zeros((20, 20), np.uint8), np.zeros((20, 20), np.uint8)) is None


def test_an_object_s_own_motion_is_not_taken_for_the_camera():
    """A high-contrast object moved a little on a low-contrast table, the camera turned 1.5
    degrees: the flow's largest consensus is the object's, confined to its part of the image, so
    no camera transform is returned, and change-flow still describes the object's move."""
    table = (_texture(4) - 128) * 0.2 + 128
    obj = (_texture(5, (60, 80)) - 128) * 3 + 128
    si, sf = table.copy(), table.copy()
    si[40:100, 60:140] = obj
    sf[46:106, 72:152] = obj
    sf, _ = _bump(sf, 1.5, 1.0, (1.0, 0.5))
    assert flow_similarity(_grey(si), _grey(sf), min_spread=0.0) is not None   # the object's fit
    assert flow_similarity(_grey(si), _grey(sf)) is None
    s = ChangeFlowStrategy(register="similarity", colour="match", tolerance=1)
    vec = s.encode(Demonstration(si.clip(0, 255).astype(np.uint8), sf.clip(0, 255).astype(np.uint8)))
    names = [n for n, _ in DESCRIPTOR]
    assert vec["descriptor"][names.index("direction_x")] > 0.3
    assert vec["descriptor"][names.index("unchanged")] == 0.0


def test_change_flow_keeps_the_registration_that_leaves_less_changed(monkeypatch):
    """When the similarity fit is worse than the shake estimate (here: forced 6 px off), the
    registration that explains more of the scene as unchanged is kept."""
    import cbr.strategies.change as change

    a = _texture(7)
    b = np.roll(a, 2, axis=1)
    off = np.float32([[1, 0, 6], [0, 1, 0]])
    monkeypatch.setattr(change, "register_similarity",
                        lambda a, b, ga, gb, pixel: cv2.warpAffine(b, off, b.shape[1::-1],
                                                                   flags=cv2.WARP_INVERSE_MAP))
    s = ChangeFlowStrategy(register="similarity")
    ra, rb = s._states(Demonstration(a.astype(np.uint8), b.astype(np.uint8)))
    inner = (slice(15, -15), slice(15, -15))
    assert np.abs(ra[inner] - rb[inner]).mean() < 2.0


def _plain_table(objects) -> np.ndarray:
    """A plain table (one colour, a faint light gradient) with a dark tray outline and a few
    blocks: the robot-sim look, too little texture for a flow fit of the whole image."""
    h, w = 240, 320
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    img = np.dstack([150 + 0.05 * xx, 140 + 0.04 * yy, 120 + 0.0 * xx]).astype(np.float32)
    cv2.rectangle(img, (180, 20), (260, 90), (70, 60, 50), -1)
    for (x, y), colour in objects:
        cv2.rectangle(img, (x, y), (x + 24, y + 14), colour, -1)
    return cv2.GaussianBlur(img, (0, 0), 0.8)


def _corner_error(model: np.ndarray, truth: np.ndarray, w: int, h: int) -> float:
    corners = np.array([[8, 8, 1], [w - 8, 8, 1], [8, h - 8, 1], [w - 8, h - 8, 1]], float).T
    return float(np.abs(model @ corners - truth @ corners).max())


def test_direct_similarity_registers_a_plain_scene_through_another_exposure():
    """A bump of 3 degrees, 3 % and (6, -4) px, the exposure changed, one block moved and a bright
    arm in from the edge: the direct fit recovers the camera within a pixel at the corners,
    and register_direct brings S_f's static scene back onto S_i's."""
    si = _plain_table([((60, 150), (40, 160, 40)), ((120, 60), (200, 200, 40))])
    sf = _plain_table([((60, 150), (40, 160, 40)), ((150, 170), (200, 200, 40))])
    cv2.rectangle(sf, (0, 180), (110, 239), (235, 235, 235), -1)           # an arm
    sf = np.clip(sf * 0.8 + 25.0, 0, 255)
    bumped, m = _bump(sf, 3.0, 1.03, (6.0, -4.0))
    model = direct_similarity(_grey(si), _grey(bumped))
    assert model is not None
    assert _corner_error(model, m, 320, 240) < 1.0
    warped = register_direct(si, bumped, _grey(si), _grey(bumped))
    tray = (slice(15, 95), slice(175, 265))                                 # static, has edges
    unbumped = np.clip(_plain_table([]) * 0.8 + 25.0, 0, 255)
    assert np.abs(warped[tray] - unbumped[tray]).mean() < 0.25 * np.abs(bumped[tray] - unbumped[tray]).mean()


def test_direct_similarity_fits_the_camera_in_its_own_pixels():
    """A bump of a 600 x 540 camera seen at a 300 x 180 working size (pixel (2, 3)): the fit,
    brought back to camera pixels, is the bump; a fit that mixed up the axes is not."""
    camera = cv2.resize(_texture(11), (600, 540), interpolation=cv2.INTER_CUBIC)
    bumped, m = _bump(camera, 3.0, 1.02, (8.0, -6.0))
    small = [cv2.resize(x, (300, 180), interpolation=cv2.INTER_AREA) for x in (camera, bumped)]
    model = direct_similarity(_grey(small[0]), _grey(small[1]), (2.0, 3.0))
    assert model is not None
    d = np.diag([2.0, 3.0, 1.0])
    native = (d @ np.vstack([model, [0, 0, 1]]) @ np.linalg.inv(d))[:2]
    assert _corner_error(native, m, 600, 540) < 1.0


def test_register_direct_leaves_an_unmoved_camera_alone_and_refuses_nonsense():
    si = _plain_table([((60, 150), (40, 160, 40))])
    sf = _plain_table([((200, 150), (40, 160, 40))])                    # the object moved, not the camera
    model = direct_similarity(_grey(si), _grey(sf))
    assert model is not None and np.abs(model - np.eye(2, 3)).max() < 0.05   # fitted: no motion
    assert register_direct(si, sf, _grey(si), _grey(sf)) is None            # so nothing is resampled
    turned, _ = _bump(_texture(12), 25.0, 1.0, (0.0, 0.0))                  # beyond a camera bump
    assert direct_similarity(_grey(_texture(12)), _grey(turned)) is None
    assert direct_similarity(_grey(_texture(12)), _grey(_texture(13))) is None   # unrelated scenes
    assert direct_similarity(np.zeros((20, 20), np.uint8), np.zeros((20, 20), np.uint8)) is None


def test_change_flow_register_direct_undoes_a_bump_that_shake_leaves():
    """change-flow with ``register: direct``: a bumped plain scene whose block moved leaves
    mostly the block changed; with the shake estimate alone the tray's edges are changed too."""
    si = _plain_table([((60, 150), (40, 160, 40))])
    sf, _ = _bump(_plain_table([((200, 150), (40, 160, 40))]), 3.0, 1.03, (6.0, -4.0))
    demo = Demonstration(si.clip(0, 255).astype(np.uint8), sf.clip(0, 255).astype(np.uint8))
    changed = {}
    for register in ("shake", "direct"):
        s = ChangeFlowStrategy(register=register, colour="match")
        a, b = s._states(demo)
        changed[register] = s._changed_pixels(a, b)
    assert changed["direct"] < 0.6 * changed["shake"]


def test_recent_fits_compute_once_for_the_same_content_even_side_by_side():
    import threading
    import time

    from cbr.strategies.registration import RecentFits

    calls = []

    def slow(x: np.ndarray, k: int) -> np.ndarray:
        calls.append(k)
        time.sleep(0.2)
        out = x * k
        out.setflags(write=False)
        return out

    fits = RecentFits(size=2)
    a = np.arange(6.0)
    got = []
    threads = [threading.Thread(target=lambda: got.append(fits(slow, a.copy(), 2))) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert calls == [2] and all(g is got[0] for g in got)            # three callers, one call
    assert fits(slow, a + 1, 2)[0] == 2 and calls == [2, 2]          # other content: computed
    fits(slow, a, 3), fits(slow, a, 4)                               # the first falls out (size 2)
    fits(slow, a.copy(), 2)
    assert calls == [2, 2, 3, 4, 2]

    def failing(x: np.ndarray) -> None:
        calls.append("fail")
        raise ValueError("no fit")

    for _ in range(2):                                               # a failure is not kept
        with pytest.raises(ValueError):
            fits(failing, a)
    assert calls[-2:] == ["fail", "fail"]


def test_the_shared_direct_fit_is_the_fit_and_cannot_be_changed():
    from cbr.strategies.registration import fit_direct_similarity

    si, sf = _texture(3), _texture(3)
    sf = cv2.warpAffine(sf, cv2.getRotationMatrix2D((150, 90), 2.0, 1.02), (300, 180),
                        borderMode=cv2.BORDER_REFLECT)
    shared, again = direct_similarity(_grey(si), _grey(sf)), direct_similarity(_grey(si), _grey(sf))
    assert shared is again and np.array_equal(shared, fit_direct_similarity(_grey(si), _grey(sf)))
    with pytest.raises(ValueError):
        shared[0, 0] = 0.0
