"""Change flow: a demonstration as a description of *what changed*, not of the objects.

The paper's three strategies compare appearance (fractal codes, SIFT descriptors) or feature
displacements tied to appearance. This one describes the transformation alone, so two
demonstrations of one skill with different objects can look alike. Per demonstration:

1. S_f is brought into S_i's camera (cbr/strategies/registration.py): with ``colour: match`` its
   colours are fitted onto S_i's per channel (another exposure or white balance); it is shifted
   back by the camera shake (phase correlation, as the fractal strategy does), or with
   ``register: similarity`` warped by the camera's rotation, scale and shift estimated from
   optical flow over the static scene, or with ``register: direct`` estimated from the pixels
   themselves (robust Gauss-Newton with a joint gain and offset; it holds on plain scenes with
   too little texture for the flow fit), when that fit exists, is more than a shift, and leaves
   fewer pixels changed than the shift does.
2. The *changed region* M: pixels whose blurred colour differs by more than ``diff_threshold``
   (with ``tolerance`` t px: by more than that outside the other image's range within t px, so a
   residual misregistration or blur difference of an edge is no change), opened, small regions (< ``min_region`` px) dropped; with ``border: drop`` the regions that
   touch the image border too (an arm or hand reaching in from an edge is not the skill); with
   ``border: body`` the demonstrator's body in S_f first (``body_mask`` of
   cbr/strategies/change.py: changed pixels reaching in from the border that look like the body
   where it enters, as change-graph drops it), then what still touches the border, so a change
   the arm touches is kept and a strip the camera's motion leaves along an edge is not.
3. Inside M, *departure* (the pixel became more like the table: something left) and *arrival*
   (it became less like the table: something came), measured against the table colour, the
   median colour outside M; and dense optical flow (OpenCV's DIS) of S_i -> S_f.
4. A vector of object-free quantities, each scaled to about [-1, 1]: the balance of departure
   and arrival, the displacement between their centroids in units of the moved thing's own size
   s (sqrt of the departure area) and of the image, its direction, the changed area in units of
   s^2, how much of M was occupied before and after (an object changed in place), the number of
   changed regions, the rotation and scale of a similarity transform fitted to the flow in M
   (RANSAC), the flow's direction histogram (8 bins, magnitude-weighted) and mean magnitude in
   units of s, and the mean brightness change.

Score: similarity = 1 / (1 + sum_k w_k |u_k - c_k|), the groups weighted by ``w_motion``
(displacement, direction, rotation, scale), ``w_shape`` (balance, areas, regions, brightness) and
``w_flow`` (the flow histogram and magnitude). Decomposable: a case's score needs only its own
vector. See docs/change-flow.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, Sequence

import cv2
import numpy as np

from cbr.case import Case, Demonstration, to_grey
from cbr.protocols import Field, Figure, Layout, Representation, StrategyBase
from cbr.registry import check_params, choice, ranged
from cbr.strategies.change import body_mask, changed_pixels, changed_region, regions, registered_states
from cbr.strategies.figures import as_bgr, banner, draw_arrows, side_by_side, stacked

#: the descriptor, in order; the group decides which weight applies
DESCRIPTOR = (
    ("balance", "shape"), ("displacement_rel", "motion"), ("direction_x", "motion"),
    ("direction_y", "motion"), ("displacement_abs", "motion"), ("occupied_both", "shape"),
    ("area_rel", "shape"), ("regions", "shape"), ("rotation", "motion"), ("scale", "motion"),
    *((f"flow_dir_{k}", "flow") for k in range(8)), ("flow_magnitude", "flow"),
    ("brightness", "shape"), ("unchanged", "shape"),
)
DIM = len(DESCRIPTOR)


def _centroid(weight: np.ndarray, xx: np.ndarray, yy: np.ndarray) -> np.ndarray | None:
    total = float(weight.sum())
    if total <= 1e-6:
        return None
    return np.array([(weight * xx).sum() / total, (weight * yy).sum() / total])


@dataclass
class ChangeFlowStrategy(StrategyBase):
    """Describes the change S_i -> S_f as an object-free vector; every field is a YAML parameter
    (docs/change-flow.md)."""

    name: ClassVar[str] = "change-flow"
    version: ClassVar[str] = "11"
    score_params: ClassVar[tuple[str, ...]] = ("w_motion", "w_shape", "w_flow")
    working_size: list = ranged([300, 180], 32, 2048, length=(2, 2))
    diff_threshold: float = ranged(30.0, 1.0, 255.0)
    min_region: int = ranged(20, 1, 100000)
    border: str = choice("drop", ("drop", "keep", "body"))
    register: str = choice("shake", ("shake", "similarity", "direct"))
    colour: str = choice("none", ("none", "match"))
    tolerance: int = ranged(0, 0, 5)
    w_motion: float = ranged(1.0, 0.0, 1000.0)
    w_shape: float = ranged(1.0, 0.0, 1000.0)
    w_flow: float = ranged(1.0, 0.0, 1000.0)

    def __post_init__(self) -> None:
        check_params(self)

    def layout(self) -> Layout:
        return {"descriptor": Field("float32", (DIM,)), "arrows": Field("float32", (None, 4))}

    # -- encoding --------------------------------------------------------------------------------
    def _states(self, demonstration: Demonstration) -> tuple[np.ndarray, np.ndarray]:
        return registered_states(demonstration, self.working_size, self.register, self.colour,
                                 self.diff_threshold, self.tolerance)

    def _changed_pixels(self, a: np.ndarray, b: np.ndarray) -> int:
        return changed_pixels(a, b, self.diff_threshold, self.tolerance)

    def encode(self, demonstration: Demonstration) -> Representation:
        a, b = self._states(demonstration)
        h, w = a.shape[:2]
        diag = math.hypot(w, h)
        vec = np.zeros(DIM, np.float32)
        arrows = np.zeros((0, 4), np.float32)
        mask = changed_region(a, b, self.diff_threshold, self.min_region, self.border == "drop",
                              self.tolerance)
        if self.border == "body" and mask.any():
            # the body taken out; what still reaches the border after it (a strip the camera's
            # motion left along an edge, an arm the mask missed) goes too, as with drop
            mask = regions(mask & ~body_mask(a, b, mask), self.min_region, True)
        area = int(mask.sum())
        if area == 0:
            vec[DIM - 1] = 1.0
            return {"descriptor": vec, "arrows": arrows}
        outside = ~mask
        table = np.median(a[outside], axis=0) if outside.any() else a.reshape(-1, 3).mean(axis=0)
        ba, bb = cv2.GaussianBlur(a, (5, 5), 0), cv2.GaussianBlur(b, (5, 5), 0)
        da = np.abs(ba - table).max(axis=2)          # how unlike the table each state is
        db = np.abs(bb - table).max(axis=2)
        depart = np.where(mask, np.clip((da - db) / 64.0, 0, 1), 0).astype(np.float32)
        arrive = np.where(mask, np.clip((db - da) / 64.0, 0, 1), 0).astype(np.float32)
        yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
        dep_area, arr_area = float(depart.sum()), float(arrive.sum())
        s = math.sqrt(max(dep_area, arr_area, 4.0))   # the moved thing's size, px
        c_dep, c_arr = _centroid(depart, xx, yy), _centroid(arrive, xx, yy)
        vec[0] = math.tanh(math.log((dep_area + 1.0) / (arr_area + 1.0)) / 2.0)
        if c_dep is not None and c_arr is not None:
            d = c_arr - c_dep
            n = float(np.hypot(*d))
            vec[1] = math.tanh(n / s / 3.0)
            conf = min(1.0, n / s)
            if n > 1e-6:
                vec[2], vec[3] = d[0] / n * conf, d[1] / n * conf
            vec[4] = min(1.0, 3.0 * n / diag)
        occupied = (da > self.diff_threshold) & (db > self.diff_threshold) & mask
        vec[5] = occupied.sum() / area
        vec[6] = math.tanh(area / (s * s) / 4.0)
        n_regions = cv2.connectedComponents(mask.astype(np.uint8), connectivity=8)[0] - 1
        vec[7] = math.tanh(n_regions / 4.0)
        ga = to_grey(a.clip(0, 255).astype(np.uint8))
        gb = to_grey(b.clip(0, 255).astype(np.uint8))
        dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
        flow = dis.calc(ga, gb, None)
        fx, fy = flow[..., 0][mask], flow[..., 1][mask]
        mag = np.hypot(fx, fy)
        moving = mag > 0.5
        if moving.sum() >= 6:
            src = np.stack([xx[mask][moving], yy[mask][moving]], axis=1)
            dst = src + np.stack([fx[moving], fy[moving]], axis=1)
            model, inl = cv2.estimateAffinePartial2D(src, dst, method=cv2.RANSAC,
                                                     ransacReprojThreshold=2.0, maxIters=500,
                                                     confidence=0.99, refineIters=5)
            if model is not None:
                rot = math.atan2(model[1, 0], model[0, 0])
                scale = math.hypot(model[0, 0], model[1, 0])
                vec[8] = min(1.0, abs(rot) / (math.pi / 4))
                vec[9] = max(-1.0, min(1.0, 5.0 * math.log(max(scale, 1e-3))))
            ang = np.arctan2(fy[moving], fx[moving])
            bins = ((ang + math.pi) / (2 * math.pi) * 8).astype(int) % 8
            hist = np.bincount(bins, weights=mag[moving], minlength=8)
            vec[10:18] = hist / max(hist.sum(), 1e-9)
            step = max(1, int(moving.sum()) // 24)
            arrows = np.concatenate([src[::step], dst[::step]], axis=1).astype(np.float32)
        vec[18] = math.tanh(float(mag.mean()) / s)
        vec[19] = math.tanh(float((gb.astype(np.float32) - ga.astype(np.float32))[mask].mean()) / 50.0)
        return {"descriptor": vec, "arrows": arrows}

    # -- comparison ------------------------------------------------------------------------------
    def weights(self) -> np.ndarray:
        w = {"motion": self.w_motion, "shape": self.w_shape, "flow": self.w_flow}
        return np.array([w[g] for _, g in DESCRIPTOR], np.float32)

    def prepare(self, case_reprs: Sequence[Representation]) -> np.ndarray:
        if not case_reprs:
            return np.zeros((0, DIM), np.float32)
        return np.stack([r["descriptor"] for r in case_reprs]).astype(np.float32)

    def similarity(self, target_repr: Representation, prepared: np.ndarray) -> np.ndarray:
        # a sum per row, not a matrix product: BLAS sums a row in an order that depends on how
        # many rows there are, so a case scored in a shard differed in its last bits
        diff = np.abs(prepared.astype(np.float64) - target_repr["descriptor"].astype(np.float64)[None, :])
        d = (diff * np.asarray(self.weights(), np.float64)[None, :]).sum(axis=1)
        return 1.0 / (1.0 + d)

    def diagnose(self, rep: Representation) -> list[str]:
        if rep["descriptor"][DIM - 1] > 0.5:
            return ["change-flow: nothing changed between S_i and S_f (after dropping regions at the "
                    "border); every case with a change scores lower than one without"]
        return []

    def explain_summary(self, target_repr: Representation, case_repr: Representation) -> str:
        """What of the target's change this case's resembles, in a phrase."""
        gap = np.abs(target_repr["descriptor"] - case_repr["descriptor"]) * self.weights()
        near = [DESCRIPTOR[k][0] for k in np.argsort(gap)[:3]]
        far = [f"{DESCRIPTOR[k][0]} {gap[k]:.2f}" for k in np.argsort(-gap)[:3]]
        return (f"the changes differ by {float(gap.sum()):.3f} over {DIM} terms (score 1 / (1 + that)); "
                f"alike in {', '.join(near)}; apart in {', '.join(far)}")

    def explain(self, target_repr: Representation, case_repr: Representation,
                target: Demonstration, case: Case) -> list[Figure]:
        """Per demonstration, S_i and S_f with the flow arrows of its changed region (from S_i
        positions to where they went in S_f), target above, case below, and the descriptor
        terms that differ most."""
        rows, counts = [], {}
        for who, key, rep, demo in (("target", "target", target_repr, target),
                                    (f"case {case.id}", "case", case_repr, case)):
            arr = rep["arrows"]
            note = None if len(arr) else "no flow in a changed region"
            rows.append(side_by_side(*(
                draw_arrows(as_bgr(img, self.working_size), arr[:, :2], arr[:, 2:],
                            [(40, 39, 214)] * len(arr), f"{who} {state}: {len(arr)} flow arrows", note)
                for state, img in (("S_i", demo.initial.image), ("S_f", demo.final.image)))))
            counts[f"{key}_arrows"] = int(len(arr))
        caption = ("Flow of the changed region S_i -> S_f, target above, case below, each on S_i and "
                   "on S_f: " + self.explain_summary(target_repr, case_repr) + ".")
        return [Figure(f"{self.name}.png", banner(stacked(*rows), "change flow"), caption, counts)]
