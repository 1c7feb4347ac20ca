"""motion: how the demonstrator's hand moved while it acted, from the action model, not the images.

Every other strategy reads S_i and S_f; a demonstration also records the action model, the
end effector's positions over time (``Demonstration.trajectory``: x, y in the initial image's
pixel frame, then height and gripper where the recorder has them). Skills of one family move the
hand alike whatever the mechanism: a push slides it along the table, a pick-and-place lifts,
carries and lowers it, a press is a short stroke into a part. And the hand's path is not
disturbed by what the scene looks like, where the demonstrator's body is at the end, or which
object was used. So this strategy compares the *shape* of the stroke, made invariant by
construction (docs/motion.md):

1. **The stroke**: the rows while the gripper is closed (the fourth column > 0.5, from the first
   closed row to the last) when the recorder has one and it closes; otherwise the whole action
   model. Approach and retreat depend on where the object stands, so they are left out.
2. **Its own frame**: x, y relative to the stroke's start, in units of the initial image's
   diagonal (the camera's resolution drops out), rotated so that the stroke's chord (start to end)
   is the first axis; the distance off the chord is taken unsigned (a mirrored stroke is the
   same stroke). So the camera's and the scene's orientation, and which way a thing was pushed,
   drop out. Height relative to the stroke's start (metres, the recorder's unit).
3. **Its time**: each of the three signals (along the chord, off it, height) resampled at
   ``samples`` points evenly over the stroke's duration (the recorder's rate drops out).

Score: similarity = 1 / (1 + mean |a - b| over the signals, along and off the chord divided by
``xy_scale`` (a share of the diagonal), height by ``z_scale`` (metres)). Decomposable. A
demonstration without an action model has none (``has`` 0): it scores 0 against every case, and
every case without one scores 0 against any target, below any comparison of two strokes (> 0);
so the ensemble learns nothing from it and it changes no ranking.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Sequence

import cv2
import numpy as np

from cbr.case import Case, Demonstration
from cbr.protocols import Field, Figure, Layout, Representation, StrategyBase
from cbr.registry import check_params, ranged
from cbr.strategies.figures import banner, side_by_side

SIGNALS = ("along", "off", "height")


def stroke(trajectory: np.ndarray) -> np.ndarray:
    """The rows of the action model while the gripper is closed (all rows without a gripper
    column or when it never closes)."""
    if trajectory.shape[1] >= 4:
        closed = np.flatnonzero(trajectory[:, 3] > 0.5)
        if len(closed) >= 2:
            return trajectory[closed[0]:closed[-1] + 1]
    return trajectory


def signals(trajectory: np.ndarray, diagonal: float, samples: int) -> np.ndarray:
    """(3, samples): the stroke along its chord and off it (shares of ``diagonal``), and its
    height (the third column, 0 without one), each relative to its start, at even times."""
    seg = stroke(trajectory)
    xy = (seg[:, :2] - seg[0, :2]) / max(diagonal, 1e-9)
    chord = xy[-1]
    length = float(np.hypot(*chord))
    if length > 1e-9:
        u = chord / length
        along, off = xy @ u, np.abs(xy @ np.array([-u[1], u[0]]))
    else:      # the hand did not travel: every displacement is off the (empty) chord
        along, off = np.zeros(len(xy)), np.hypot(xy[:, 0], xy[:, 1])
    height = seg[:, 2] - seg[0, 2] if seg.shape[1] >= 3 else np.zeros(len(seg))
    t = np.linspace(0.0, 1.0, len(seg)) if len(seg) > 1 else np.zeros(1)
    q = np.linspace(0.0, 1.0, samples)
    if len(seg) == 1:
        return np.zeros((3, samples))
    return np.stack([np.interp(q, t, s) for s in (along, off, height)])


@dataclass
class MotionStrategy(StrategyBase):
    """The shape of the hand's stroke from the action model; every field is a YAML parameter
    (this module's docstring, docs/motion.md)."""

    name: ClassVar[str] = "motion"
    version: ClassVar[str] = "1"
    score_params: ClassVar[tuple[str, ...]] = ("xy_scale", "z_scale")
    samples: int = ranged(16, 2, 256)
    xy_scale: float = ranged(0.1, 1e-4, 10.0)
    z_scale: float = ranged(0.05, 1e-4, 100.0)

    def __post_init__(self) -> None:
        check_params(self)

    def layout(self) -> Layout:
        return {"signals": Field("float32", (len(SIGNALS), int(self.samples))), "has": Field("uint8", ())}

    def encode(self, demonstration: Demonstration) -> Representation:
        traj = demonstration.trajectory
        if traj is None:
            return {"signals": np.zeros((len(SIGNALS), self.samples), np.float32), "has": np.array(0, np.uint8)}
        h, w = demonstration.initial.image.shape[:2]
        sig = signals(np.asarray(traj, np.float64), float(np.hypot(h, w)), int(self.samples))
        return {"signals": sig.astype(np.float32), "has": np.array(1, np.uint8)}

    def prepare(self, case_reprs: Sequence[Representation]) -> dict[str, np.ndarray]:
        shape = (len(SIGNALS), int(self.samples))
        sig = (np.stack([r["signals"] for r in case_reprs]).astype(np.float32) if case_reprs
               else np.zeros((0, *shape), np.float32))
        has = np.array([bool(r["has"]) for r in case_reprs], bool)
        return {"signals": sig, "has": has}

    def _scales(self) -> np.ndarray:
        return np.array([self.xy_scale, self.xy_scale, self.z_scale], np.float64)[:, None]

    def distances(self, target_repr: Representation, prepared: dict[str, np.ndarray]) -> np.ndarray:
        diff = np.abs(prepared["signals"].astype(np.float64) - target_repr["signals"].astype(np.float64))
        return (diff / self._scales()).mean(axis=(1, 2))

    def similarity(self, target_repr: Representation, prepared: dict[str, np.ndarray]) -> np.ndarray:
        if not int(target_repr["has"]):
            return np.zeros(len(prepared["has"]))
        return np.where(prepared["has"], 1.0 / (1.0 + self.distances(target_repr, prepared)), 0.0)

    def diagnose(self, rep: Representation) -> list[str]:
        if not int(rep["has"]):
            return ["motion: the demonstration has no action model (trajectory): it scores 0 "
                    "against every case"]
        return []

    def explain_summary(self, target_repr: Representation, case_repr: Representation) -> str:
        """How alike the two strokes are, in a phrase."""
        if not (int(target_repr["has"]) and int(case_repr["has"])):
            return "one of the two has no action model"
        diff = np.abs(target_repr["signals"].astype(np.float64) - case_repr["signals"].astype(np.float64))
        per = (diff / self._scales()).mean(axis=1)
        return ("the hands' strokes differ by " + ", ".join(f"{v:.2f} {s}" for s, v in zip(SIGNALS, per))
                + f" (mean {per.mean():.2f})")

    def explain(self, target_repr: Representation, case_repr: Representation,
                target: Demonstration, case: Case) -> list[Figure]:
        """The two strokes' signals over time: one panel per signal, target and case drawn in it."""
        panels = [_curves(title, [(rep["signals"][k], colour) for rep, colour in
                                  ((target_repr, (200, 90, 20)), (case_repr, (20, 130, 240)))
                                  if int(rep["has"])], scale)
                  for k, (title, scale) in enumerate(zip(SIGNALS, (self.xy_scale, self.xy_scale, self.z_scale)))]
        caption = ("The hand's stroke (while the gripper is closed) along its chord, off it and in "
                   "height over the stroke's time, target (blue) against case (orange); "
                   + self.explain_summary(target_repr, case_repr) + ".")
        counts = {"target_has": int(target_repr["has"]), "case_has": int(case_repr["has"])}
        return [Figure(f"{self.name}.png", banner(side_by_side(*panels), caption[:90]), caption, counts)]


def _curves(title: str, series: list[tuple[np.ndarray, tuple[int, int, int]]], scale: float,
            size: tuple[int, int] = (220, 140)) -> np.ndarray:
    """A white panel with each series as a polyline over even times, in units of ``scale``."""
    w, h = size
    img = np.full((h, w, 3), 255, np.uint8)
    cv2.line(img, (0, h // 2), (w, h // 2), (200, 200, 200), 1)
    top = max([2.0] + [float(np.abs(s).max() / scale) for s, _ in series])
    for s, colour in series:
        x = np.linspace(4, w - 4, len(s))
        y = h / 2 - (s / scale) / top * (h / 2 - 16)
        cv2.polylines(img, [np.stack([x, y], 1).astype(np.int32)], False, colour, 2, cv2.LINE_AA)
    return banner(img, f"{title} (scale {scale:g})")
