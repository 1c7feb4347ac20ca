"""The demonstrations the battery checks with: its own synthetic ones (``synthetic_cases``, small
in-memory images of three kinds of change), or a caller's, validated and decoded (``as_cases``)."""

from __future__ import annotations

from typing import Sequence

import cv2
import numpy as np

from cbr.case import Case, Demonstration

SKILLS = ("slide", "vanish", "tint")     # what changes between S_i and S_f


def scene(rng: np.random.Generator, h: int, w: int) -> np.ndarray:
    """A textured BGR scene: a gradient, mild noise and a dozen random shapes (corners and blobs
    for feature detectors, blocks of varied content for block matching)."""
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    tilt = rng.uniform(-1, 1, 3)
    base = 110 + 50 * tilt[None, None, :] * (x / w - 0.5)[..., None] + 30 * (y / h - 0.5)[..., None]
    img = np.clip(base + rng.normal(0, 5, (h, w, 3)), 0, 255).astype(np.uint8)
    for _ in range(12):
        colour = tuple(int(c) for c in rng.integers(0, 256, 3))
        cx, cy = int(rng.integers(0, w)), int(rng.integers(0, h))
        r = int(rng.integers(4, max(5, min(h, w) // 8)))
        if rng.random() < 0.5:
            cv2.circle(img, (cx, cy), r, colour, -1)
        else:
            cv2.rectangle(img, (cx - r, cy - r), (cx + r, cy + r // 2), colour, -1)
    return img


def synthetic_cases(per_skill: int = 2, seed: int = 0, size: tuple[int, int] = (180, 300)) -> list[Case]:
    """``per_skill`` cases of each of three skills on textured scenes of ``size`` (h, w), all in
    memory: ``slide`` moves an object right, ``vanish`` takes it away, ``tint`` changes its
    colour. Each case has its own scene and object; the same arguments give the same images.

    >>> cases = synthetic_cases(per_skill=1)
    >>> [c.label for c in cases], cases[0].initial.image.shape
    (['slide', 'vanish', 'tint'], (180, 300, 3))
    """
    if per_skill < 1:
        raise ValueError("synthetic_cases: per_skill must be at least 1")
    h, w = size
    cases = []
    for i in range(per_skill):
        for k, skill in enumerate(SKILLS):
            rng = np.random.default_rng([seed, i, k])
            initial = scene(rng, h, w)
            final = initial.copy()
            ow, oh = int(rng.integers(w // 8, w // 5)), int(rng.integers(h // 6, h // 4))
            x0, y0 = int(rng.integers(w // 10, w // 2 - ow)), int(rng.integers(h // 8, h - oh - h // 8))
            colour = (40, 60, 220) if k != 2 else (220, 120, 30)
            cv2.rectangle(initial, (x0, y0), (x0 + ow, y0 + oh), colour, -1)
            cv2.circle(initial, (x0 + ow // 2, y0 + oh // 2), max(2, oh // 4), (240, 240, 240), -1)
            if skill == "slide":
                dx = w // 4
                cv2.rectangle(final, (x0 + dx, y0), (x0 + dx + ow, y0 + oh), colour, -1)
                cv2.circle(final, (x0 + dx + ow // 2, y0 + oh // 2), max(2, oh // 4), (240, 240, 240), -1)
            elif skill == "tint":
                cv2.rectangle(final, (x0, y0), (x0 + ow, y0 + oh), (60, 200, 60), -1)
                cv2.circle(final, (x0 + ow // 2, y0 + oh // 2), max(2, oh // 4), (240, 240, 240), -1)
            cases.append(Case(initial, final, objects=["object"], id=f"{skill}/{i:03d}", label=skill,
                              group=f"g{i}"))
    return cases


def as_cases(demonstrations: Sequence[Demonstration]) -> list[Case]:
    """A caller's demonstrations as decoded cases of distinct ids (a plain ``Demonstration``
    becomes a case of label ``demo``); a bad argument is a ``TypeError`` or ``ValueError``."""
    demos = list(demonstrations)
    if len(demos) < 2:
        raise ValueError("check_strategy needs at least two demonstrations")
    out = []
    for i, d in enumerate(demos):
        if not isinstance(d, Demonstration):
            raise TypeError(f"check_strategy: demonstration {i} is a {type(d).__name__}, not a "
                            "Demonstration")
        if not isinstance(d, Case):
            d = Case(d.initial, d.final, list(d.objects), dict(d.object_features),
                     dict(d.parameters), d.trajectory, id=f"demo-{i:03d}", label="demo")
        out.append(d.load())      # decoded before any thread reads it, as the core does
    ids = [c.id for c in out]
    if len(set(ids)) != len(ids):
        raise ValueError("check_strategy: the demonstrations' case ids must be distinct")
    return out
