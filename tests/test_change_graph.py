"""change-graph and change-look on drawn scenes whose change is known: the demonstrator's body is
found and left out, a moved thing is two nodes joined by a moved edge, a part pulled out grows and
reveals where one pushed in shrinks and hides, the matching is the same whatever the node order,
and a skill done with other things in another scene finds its like (docs/change-graph.md)."""

from __future__ import annotations

import numpy as np
import pytest

from cbr.case import Demonstration
from cbr.strategies.change import body_mask, changed_region, registered_states
from cbr.strategies.change_graph import ChangeGraphStrategy
from cbr.strategies.change_graph.graph import MAX_NODES, NODE, match
from cbr.strategies.change_look import ChangeLookStrategy

TABLE = (150, 160, 165)
ATTR = {n: i for i, n in enumerate(NODE)}


def _table(seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    img = np.full((240, 320, 3), TABLE, np.uint8)
    return np.clip(img.astype(int) + rng.integers(-2, 3, img.shape), 0, 255).astype(np.uint8)


def _box(img, x, y, w, h, colour):
    img[y:y + h, x:x + w] = colour
    return img


def _distractors(img, seed):
    rng = np.random.default_rng(seed + 100)
    for _ in range(2):
        x, y = int(rng.integers(200, 280)), int(rng.integers(20, 200))
        _box(img, x, y, 18, 18, tuple(int(c) for c in rng.integers(0, 255, 3)))
    return img


def _push(colour, seed=0, dx=70):
    a = _distractors(_box(_table(seed), 60, 100, 24, 24, colour), seed)
    b = _distractors(_box(_table(seed), 60 + dx, 100, 24, 24, colour), seed)
    return Demonstration(a, b)


def _drawer(colour, seed=0, out=True, arm=False):
    """A cabinet with a drawer (inside a new colour) pulled out toward the left, or pushed in."""
    closed = _distractors(_box(_table(seed), 100, 80, 60, 70, colour), seed)
    opened = _box(_box(closed.copy(), 60, 90, 40, 50, (40, 200, 230)), 60, 90, 6, 50, colour)
    a, b = (closed, opened) if out else (opened, closed)
    if arm:
        b = _arm(b)
    return Demonstration(a, b.copy())


def _arm(img):
    """A white and grey arm reaching in from the left edge over the table."""
    img = img.copy()
    _box(img, 0, 20, 50, 30, (235, 235, 235))
    _box(img, 40, 20, 14, 60, (90, 90, 90))
    return img


def test_the_body_reaching_in_from_the_border_is_found_and_a_change_inside_is_not():
    demo = _drawer((200, 60, 40), arm=True)
    a, b = registered_states(demo, (320, 240), "shake")
    changed = changed_region(a, b, 30.0, 20, False)
    body = body_mask(a, b, changed)
    assert body[25:45, 5:45].mean() > 0.95              # the arm
    assert not body[95:135, 66:95].any()                 # the drawer, inside the picture
    no_arm = _drawer((200, 60, 40))
    a, b = registered_states(no_arm, (320, 240), "shake")
    assert not body_mask(a, b, changed_region(a, b, 30.0, 20, False)).any()


def test_a_moved_thing_is_two_nodes_joined_by_a_moved_edge():
    rep = ChangeGraphStrategy().encode(_push((40, 40, 200)))
    real = rep["mass"] > 0
    assert real.sum() == 2
    nodes = rep["nodes"][real]
    assert np.allclose(sorted(nodes[:, ATTR["extent"]]), [1.0, 1.0], atol=0.05)   # whole things
    assert rep["edges"].max() > 0.8 and nodes[:, ATTR["distance"]].max() > 0.5
    assert {round(float(x)) for x in nodes[:, ATTR["departure"]]} == {0, 1}


@pytest.mark.parametrize("out", [True, False], ids=["pulled out", "pushed in"])
def test_a_part_pulled_out_grows_and_reveals_and_pushed_in_shrinks_and_hides(out):
    rep = ChangeGraphStrategy().encode(_drawer((200, 60, 40), out=out))
    main = rep["nodes"][int(np.argmax(rep["mass"]))]
    grow, reveal, hide = main[ATTR["grow"]], main[ATTR["reveal"]], main[ATTR["hide"]]
    assert (grow > 0.2 and reveal > hide + 0.3) if out else (grow < -0.2 and hide > reveal + 0.3)
    assert main[ATTR["extent"]] < 0.9 and main[ATTR["static"]] > 0.3   # a part of a thing that stays


def test_the_arm_left_in_view_changes_the_graph_little():
    s = ChangeGraphStrategy()
    away, arm = s.encode(_drawer((200, 60, 40))), s.encode(_drawer((200, 60, 40), arm=True))
    prepared = s.prepare([away, s.encode(_drawer((200, 60, 40), out=False))])
    sim = s.similarity(arm, prepared)
    assert sim[0] > sim[1]                               # still a pull, not a push
    assert arm["body"][0] > 0.02 and away["body"][0] == 0


def test_matching_does_not_depend_on_the_order_of_the_nodes():
    rng = np.random.default_rng(3)
    nodes = rng.random((5, MAX_NODES, len(NODE))).astype(np.float32)
    mass = rng.dirichlet(np.ones(MAX_NODES), 5).astype(np.float32)
    mass[:, 3] = 0
    nodes[:, 3] = 0
    edges = (rng.random((5, MAX_NODES, MAX_NODES)) * (rng.random((5, MAX_NODES, MAX_NODES)) > 0.7)).astype(np.float32)
    edges[:, 3, :] = edges[:, :, 3] = 0
    weights = np.ones(len(NODE), np.float32)
    d, _ = match(nodes[0], mass[0], edges[0], nodes, mass, edges, weights, 0.5)
    assert d[0] == pytest.approx(0.0, abs=1e-6) and (d[1:] > 0).all()
    perm = np.array([2, 0, 3, 1])
    d2, assignment = match(nodes[0], mass[0], edges[0], nodes[:, perm], mass[:, perm],
                           edges[:, perm][:, :, perm], weights, 0.5)
    assert np.allclose(d, d2, atol=1e-5)
    assert list(perm[assignment[0]]) == [0, 1, 2, 3]     # node i found where the permutation put it


def test_the_same_skill_with_other_things_in_other_scenes_is_nearest():
    """Analogy: a pull with a blue cabinet retrieves the pull with a red one, not the push-in of
    the blue one, nor a thing pushed across the table."""
    s = ChangeGraphStrategy()
    target = s.encode(_drawer((200, 60, 40), seed=1))
    library = [_drawer((40, 60, 200), seed=2), _drawer((200, 60, 40), seed=3, out=False),
               _push((200, 60, 40), seed=4)]
    sim = s.similarity(target, s.prepare([s.encode(d) for d in library]))
    assert int(np.argmax(sim)) == 0, sim


def test_change_look_finds_the_same_thing_changed_in_another_scene():
    s = ChangeLookStrategy()
    target = s.encode(_push((40, 40, 200), seed=1))
    library = [_push((40, 40, 200), seed=2, dx=60), _push((40, 200, 40), seed=3),
               _drawer((40, 40, 200), seed=4)]
    sim = s.similarity(target, s.prepare([s.encode(d) for d in library]))
    assert int(np.argmax(sim)) == 0, sim
    nothing = s.encode(Demonstration(_table(5), _table(5)))
    assert not nothing["before"].any() and s.diagnose(nothing)


def _rotation_gain_by_loop(ga, gb, thing, changed, valid, step=20, pad=4):
    """rotation_gain as first written: one cv2.warpAffine per shift and per rotation."""
    import cv2

    ys, xs = np.nonzero(thing | changed)
    if len(xs) < 10:
        return 0.0
    x0, x1 = max(xs.min() - pad, 0), min(xs.max() + pad + 1, ga.shape[1])
    y0, y1 = max(ys.min() - pad, 0), min(ys.max() + pad + 1, ga.shape[0])
    pa, pb = ga[y0:y1, x0:x1], gb[y0:y1, x0:x1]
    region = ((thing | changed) & valid)[y0:y1, x0:x1]
    if region.sum() < 10:
        return 0.0
    base = float(np.abs(pa - pb)[region].mean()) + 1e-6
    oy, ox = np.nonzero(thing[y0:y1, x0:x1])
    if len(ox) == 0:
        return 0.0

    def error(m):
        moved = cv2.warpAffine(pa, m, (pa.shape[1], pa.shape[0]), borderMode=cv2.BORDER_REPLICATE)
        return float(np.abs(moved - pb)[region].mean())

    reach = max(3, int(0.5 * np.sqrt(len(ox))))
    shifted = min([error(np.float32([[1, 0, dx], [0, 1, dy]]))
                   for dx in range(-reach, reach + 1, 3) for dy in range(-reach, reach + 1, 3)])
    qs = (0.2, 0.5, 0.8)
    pivots = {(float(np.quantile(ox, qx)), float(np.quantile(oy, qy))) for qx in qs for qy in qs}
    turned = min(error(cv2.getRotationMatrix2D(centre, angle, 1.0)) for centre in sorted(pivots)
                 for angle in range(-180 + step, 180, step) if angle != 0)
    return max(0.0, (min(base, shifted) - turned) / base)


def test_the_rotation_search_gives_exactly_what_one_warp_per_candidate_gave():
    import cv2

    from cbr.strategies.change_graph.parse import rotation_gain

    rng = np.random.default_rng(0)
    for trial in range(60):
        h, w = (int(v) for v in rng.integers(20, 160, 2))
        ga = cv2.GaussianBlur(rng.uniform(0, 255, (h, w)).astype(np.float32), (0, 0), 2.0)
        if trial % 2:
            gb = cv2.warpAffine(ga, cv2.getRotationMatrix2D((w / 2, h / 2), float(rng.uniform(-90, 90)), 1.0), (w, h))
        else:
            gb = np.roll(ga, (int(rng.integers(-6, 7)), int(rng.integers(-6, 7))), (0, 1))
        gb = gb + rng.normal(0, 2, (h, w)).astype(np.float32)
        thing = np.zeros((h, w), bool)
        y0, x0 = int(rng.integers(0, h // 2)), int(rng.integers(0, w // 2))
        thing[y0:y0 + int(rng.integers(3, h // 2 + 3)), x0:x0 + int(rng.integers(3, w // 2 + 3))] = True
        changed, valid = rng.uniform(size=(h, w)) < 0.1, rng.uniform(size=(h, w)) < 0.9
        assert rotation_gain(ga, gb, thing, changed, valid) == \
            _rotation_gain_by_loop(ga, gb, thing, changed, valid), trial
