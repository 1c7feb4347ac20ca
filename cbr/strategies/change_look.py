"""change-look: what the changed thing looks like, before and after, and nothing else of the scene.

The appearance strategies compare whole pictures, so a library whose scenes hold other things
in other places (distractors, another table) drowns the skill in them; change-graph describes
how a scene changed and deliberately not what changed. This strategy is the other half: the
colours and the outline of *the changed region* (cbr/strategies/change.py: S_f brought into S_i's
camera, the pixels that changed, the demonstrator's body left out), so the same task done by
another participant in another scene finds its like. Per demonstration, at the working size:

1. the changed region M (the body excluded), dilated by ``grow`` px to take in the edges;
2. a colour histogram of S_i in M and one of S_f in M (CIELAB, ``bins`` of lightness x
   ``bins_ab`` x ``bins_ab`` of the two chroma axes, lightness coarser: shading is not colour),
   each summing to 1;
3. M's outline: the first four Hu moments of the mask, as -sign(h) log10 |h| / 10, and M's
   elongation (1 - minor / major axis).

Score: similarity = 1 / (1 + ``w_colour`` (chi2(S_i histograms) + chi2(S_f histograms)) / 2 +
``w_shape`` |outline - outline'|_1), where chi2(p, q) = sum (p - q)^2 / (p + q) / 2 is in [0, 1].
Decomposable: a case's score needs only its own arrays. A demonstration where nothing changed has
empty histograms and scores 1 / (1 + w_colour) against every changed one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Sequence

import cv2
import numpy as np

from cbr.case import Case, Demonstration
from cbr.protocols import Field, Figure, Layout, Representation, StrategyBase
from cbr.registry import check_params, choice, ranged
from cbr.strategies.change import body_mask, changed_region, pack_mask, registered_states, to_lab, unpack_mask
from cbr.strategies.figures import as_bgr, banner, side_by_side

OUTLINE = 5
def _histogram(lab: np.ndarray, mask: np.ndarray, bins: int, bins_ab: int) -> np.ndarray:
    if not mask.any():
        return np.zeros(bins * bins_ab * bins_ab, np.float32)
    hist = cv2.calcHist([lab.astype(np.uint8)], [0, 1, 2], mask.astype(np.uint8), [bins, bins_ab, bins_ab],
                        [0, 256, 0, 256, 0, 256]).ravel()
    return (hist / max(float(hist.sum()), 1.0)).astype(np.float32)


def outline(mask: np.ndarray) -> np.ndarray:
    """The first four Hu moments of ``mask`` (log-scaled into about [-1, 1]) and its elongation."""
    out = np.zeros(OUTLINE, np.float32)
    if mask.sum() < 5:
        return out
    m = cv2.moments(mask.astype(np.uint8), binaryImage=True)
    hu = cv2.HuMoments(m).ravel()[:4]
    out[:4] = -np.sign(hu) * np.log10(np.abs(hu) + 1e-30) / 10.0
    mu20, mu02, mu11 = m["mu20"] / m["m00"], m["mu02"] / m["m00"], m["mu11"] / m["m00"]
    spread = np.sqrt(0.25 * (mu20 - mu02) ** 2 + mu11 ** 2)
    major, minor = 0.5 * (mu20 + mu02) + spread, 0.5 * (mu20 + mu02) - spread
    out[4] = 1.0 - np.sqrt(max(minor, 0.0) / max(major, 1e-9))
    return out


def chi2(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Chi-squared distance of histograms summing to 1 (rows of ``q``), in [0, 1]."""
    total = p + q
    return 0.5 * np.where(total > 0, (p - q) ** 2 / np.maximum(total, 1e-12), 0.0).sum(axis=-1)


@dataclass
class ChangeLookStrategy(StrategyBase):
    """The changed region's colours before and after and its outline; every field is a YAML
    parameter (this module's docstring, docs/change-graph.md)."""

    name: ClassVar[str] = "change-look"
    version: ClassVar[str] = "2"
    score_params: ClassVar[tuple[str, ...]] = ("w_colour", "w_shape")
    working_size: list = ranged([320, 240], 32, 2048, length=(2, 2))
    diff_threshold: float = ranged(30.0, 1.0, 255.0)
    min_region: int = ranged(20, 1, 100000)
    register: str = choice("direct", ("shake", "similarity", "direct"))
    body: str = choice("suppress", ("suppress", "keep"))
    grow: int = ranged(2, 0, 20)
    bins: int = ranged(4, 1, 32)
    bins_ab: int = ranged(8, 2, 32)
    w_colour: float = ranged(1.0, 0.0, 1000.0)
    w_shape: float = ranged(1.0, 0.0, 1000.0)

    def __post_init__(self) -> None:
        check_params(self)

    def layout(self) -> Layout:
        n = int(self.bins) * int(self.bins_ab) ** 2
        return {"before": Field("float32", (n,)), "after": Field("float32", (n,)),
                "outline": Field("float32", (OUTLINE,)), "region": Field("uint8", (None,))}

    def region(self, demonstration: Demonstration) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(S_i, S_f registered, the changed region without the body, the body)."""
        a, b = registered_states(demonstration, self.working_size, self.register, "none",
                                 self.diff_threshold)
        changed = changed_region(a, b, self.diff_threshold, self.min_region, False)
        body = body_mask(a, b, changed) if self.body == "suppress" else np.zeros(changed.shape, bool)
        region = changed & ~body
        if self.grow > 0 and region.any():
            k = 2 * int(self.grow) + 1
            region = cv2.dilate(region.astype(np.uint8), np.ones((k, k), np.uint8)).astype(bool) & ~body
        return a, b, region, body

    def encode(self, demonstration: Demonstration) -> Representation:
        a, b, region, _ = self.region(demonstration)
        return {"before": _histogram(to_lab(a), region, self.bins, self.bins_ab),
                "after": _histogram(to_lab(b), region, self.bins, self.bins_ab),
                "outline": outline(region), "region": pack_mask(region)}

    def prepare(self, case_reprs: Sequence[Representation]) -> dict[str, np.ndarray]:
        layout = self.layout()
        return {k: (np.stack([r[k] for r in case_reprs]).astype(np.float32) if case_reprs
                    else np.zeros((0, *layout[k].shape), np.float32)) for k in layout if k != "region"}

    def similarity(self, target_repr: Representation, prepared: dict[str, np.ndarray]) -> np.ndarray:
        colour = 0.5 * (chi2(target_repr["before"], prepared["before"])
                        + chi2(target_repr["after"], prepared["after"]))
        shape = np.abs(prepared["outline"] - target_repr["outline"]).sum(axis=-1)
        return 1.0 / (1.0 + self.w_colour * colour + self.w_shape * shape).astype(np.float64)

    def diagnose(self, rep: Representation) -> list[str]:
        if not rep["before"].any():
            return ["change-look: nothing changed between S_i and S_f (the body left out)"]
        return []

    def explain_summary(self, target_repr: Representation, case_repr: Representation) -> str:
        """How alike the changed regions look, in a phrase (for the sentence saying why)."""
        colour = float(0.5 * (chi2(target_repr["before"], case_repr["before"][None])[0]
                              + chi2(target_repr["after"], case_repr["after"][None])[0]))
        shape = float(np.abs(target_repr["outline"] - case_repr["outline"]).sum())
        return (f"the changed regions differ by {colour:.3f} in colour and {shape:.3f} in outline "
                f"(weighted {self.w_colour:g} and {self.w_shape:g}: distance "
                f"{self.w_colour * colour + self.w_shape * shape:.3f})")

    def explain(self, target_repr: Representation, case_repr: Representation,
                target: Demonstration, case: Case) -> list[Figure]:
        """Each demonstration's changed region (as encoded) cut out of S_i and of S_f."""
        panels, counts = [], {}
        for who, rep, demo in (("target", target_repr, target), (f"case {case.id}", case_repr, case)):
            region = unpack_mask(rep["region"], self.working_size)
            for state, img in (("S_i", demo.initial.image), ("S_f", demo.final.image)):
                cut = as_bgr(img, self.working_size)
                cut[~region] = (255, 255, 255)
                panels.append(banner(cut, f"{who} {state}"))
            counts["target_pixels" if who == "target" else "case_pixels"] = int(region.sum())
        colour = float(0.5 * (chi2(target_repr["before"], case_repr["before"][None])[0]
                              + chi2(target_repr["after"], case_repr["after"][None])[0]))
        caption = (f"The changed region of target and case, before and after; colour distance "
                   f"{colour:.2f}, outline distance "
                   f"{float(np.abs(target_repr['outline'] - case_repr['outline']).sum()):.2f}. "
                   + self.explain_summary(target_repr, case_repr) + ".")
        return [Figure(f"{self.name}.png", side_by_side(*panels), caption, counts)]
