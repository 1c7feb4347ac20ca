"""The change-graph Strategy: encode a demonstration as the graph of its change
(cbr/strategies/change_graph/graph.py), compare graphs by their exact node assignment."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Sequence

import cv2
import numpy as np

from cbr.case import Case, Demonstration
from cbr.protocols import Field, Figure, Layout, Representation, StrategyBase
from cbr.registry import check_params, choice, ranged
from cbr.strategies.change import body_mask, changed_region, pack_mask, registered_states, unpack_mask
from cbr.strategies.change_graph.graph import MAX_NODES, NODE, D, build, match
from cbr.strategies.change_graph.parse import occupied
from cbr.strategies.figures import as_bgr, banner, side_by_side, text

#: which weight each node attribute is compared under
GROUPS = {"departure": "how", "arrival": "how", "recolour": "how", "extent": "extent",
          "grow": "extent", "reveal": "reveal", "hide": "reveal", "static": "extent",
          "turn": "turn", "moved_out": "move", "moved_in": "move", "distance": "move"}


@dataclass
class ChangeGraphStrategy(StrategyBase):
    """A demonstration as the graph of how its scene changed, independent of what the things
    look like, the demonstrator's body left out; every field is a YAML parameter
    (docs/change-graph.md)."""

    name: ClassVar[str] = "change-graph"
    version: ClassVar[str] = "2"
    score_params: ClassVar[tuple[str, ...]] = ("w_how", "w_extent", "w_reveal", "w_turn", "w_move",
                                               "w_edge", "unmatched")
    working_size: list = ranged([320, 240], 32, 2048, length=(2, 2))
    diff_threshold: float = ranged(30.0, 1.0, 255.0)
    occupied_threshold: float = ranged(40.0, 1.0, 255.0)
    min_region: int = ranged(20, 1, 100000)
    register: str = choice("direct", ("shake", "similarity", "direct"))
    colour: str = choice("none", ("none", "match"))
    body: str = choice("suppress", ("suppress", "keep"))
    # chosen on the development split of robot-families (docs/change-graph.md): the shares of
    # departure, arrival and recolour describe the mechanism more than the skill, so they are
    # kept (explanations) but not compared by default
    w_how: float = ranged(0.0, 0.0, 1000.0)
    w_extent: float = ranged(0.5, 0.0, 1000.0)
    w_reveal: float = ranged(1.0, 0.0, 1000.0)
    w_turn: float = ranged(0.5, 0.0, 1000.0)
    w_move: float = ranged(0.5, 0.0, 1000.0)
    w_edge: float = ranged(0.5, 0.0, 1000.0)
    unmatched: float = ranged(1.0, 0.0, 1000.0)

    def __post_init__(self) -> None:
        check_params(self)

    def layout(self) -> Layout:
        return {"nodes": Field("float32", (MAX_NODES, D)), "mass": Field("float32", (MAX_NODES,)),
                "edges": Field("float32", (MAX_NODES, MAX_NODES)), "body": Field("float32", (1,)),
                "changed_mask": Field("uint8", (None,)), "body_mask": Field("uint8", (None,))}

    # -- encoding --------------------------------------------------------------------------------
    def parse(self, demonstration: Demonstration) -> dict[str, np.ndarray]:
        """The registered states and the masks the graph is built from (also drawn by explain)."""
        a, b = registered_states(demonstration, self.working_size, self.register, self.colour,
                                 self.diff_threshold)
        table = np.median(cv2.GaussianBlur(a, (5, 5), 0).reshape(-1, 3), axis=0)
        changed = changed_region(a, b, self.diff_threshold, self.min_region, False)
        body = (body_mask(a, b, changed) if self.body == "suppress"
                else np.zeros(changed.shape, bool))
        return {"a": a, "b": b, "na": occupied(a, table, self.occupied_threshold),
                "nb": occupied(b, table, self.occupied_threshold), "changed": changed, "body": body}

    def encode(self, demonstration: Demonstration) -> Representation:
        p = self.parse(demonstration)
        nodes, mass, edges = build(p["a"], p["b"], p["na"], p["nb"], p["changed"], ~p["body"])
        return {"nodes": nodes, "mass": mass, "edges": edges,
                "body": np.array([p["body"].mean()], np.float32),
                "changed_mask": pack_mask(p["changed"] & ~p["body"]), "body_mask": pack_mask(p["body"])}

    # -- comparison ------------------------------------------------------------------------------
    def weights(self) -> np.ndarray:
        w = {"how": self.w_how, "extent": self.w_extent, "reveal": self.w_reveal,
             "turn": self.w_turn, "move": self.w_move}
        return np.array([w[GROUPS[n]] for n in NODE], np.float32)

    def prepare(self, case_reprs: Sequence[Representation]) -> dict[str, np.ndarray]:
        def stack(key: str, shape: tuple[int, ...]) -> np.ndarray:
            if not case_reprs:
                return np.zeros((0, *shape), np.float32)
            return np.stack([r[key] for r in case_reprs]).astype(np.float32)
        return {"nodes": stack("nodes", (MAX_NODES, D)), "mass": stack("mass", (MAX_NODES,)),
                "edges": stack("edges", (MAX_NODES, MAX_NODES))}

    def distances(self, target_repr: Representation,
                  prepared: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """The graph distance to each case and the node assignment that gives it."""
        if len(prepared["nodes"]) == 0:
            return np.zeros(0), np.zeros((0, MAX_NODES), np.intp)
        return match(target_repr["nodes"], target_repr["mass"], target_repr["edges"],
                     prepared["nodes"], prepared["mass"], prepared["edges"], self.weights(),
                     self.w_edge, self.unmatched)

    def similarity(self, target_repr: Representation, prepared: dict[str, np.ndarray]) -> np.ndarray:
        return 1.0 / (1.0 + self.distances(target_repr, prepared)[0].astype(np.float64))

    def diagnose(self, rep: Representation) -> list[str]:
        notes = []
        if not (rep["mass"] > 0).any():
            notes.append("change-graph: nothing changed between S_i and S_f (the body left out); "
                         "every case with a change scores lower than one without")
        if float(rep["body"][0]) > 0.25:
            notes.append(f"change-graph: the demonstrator's body covers {rep['body'][0]:.0%} of S_f; "
                         "what it hides is not seen")
        return notes

    def explain_summary(self, target_repr: Representation, case_repr: Representation) -> str:
        """How alike the two changes' graphs are, in a phrase (for the sentence saying why)."""
        dist = float(self.distances(target_repr, self.prepare([case_repr]))[0][0])
        return (f"graph distance {dist:.3f} between the target's {int((target_repr['mass'] > 0).sum())} "
                f"changed things and its {int((case_repr['mass'] > 0).sum())}")

    def explain(self, target_repr: Representation, case_repr: Representation,
                target: Demonstration, case: Case) -> list[Figure]:
        """Each demonstration's S_f with its nodes outlined and numbered as matched (the body in
        magenta), and the attributes that differ most between matched nodes."""
        one = self.prepare([case_repr])
        dist, assignment = self.distances(target_repr, one)
        order = assignment[0]
        panels = []
        for who, rep, demo in (("target", target_repr, target), (f"case {case.id}", case_repr, case)):
            img = as_bgr(demo.final.image, self.working_size)       # the masks as encoded
            body = unpack_mask(rep["body_mask"], self.working_size)
            changed = unpack_mask(rep["changed_mask"], self.working_size)
            img[body] = (0.5 * img[body] + (90, 0, 90)).astype(np.uint8)
            edge = cv2.morphologyEx(changed.astype(np.uint8), cv2.MORPH_GRADIENT, np.ones((3, 3), np.uint8))
            img[edge > 0] = (40, 39, 214)
            n_nodes = int((rep["mass"] > 0).sum())
            panels.append(banner(img, f"{who}: {n_nodes} changed things"))
        gaps = []
        for i, j in enumerate(order):
            if target_repr["mass"][i] > 0 and case_repr["mass"][j] > 0:
                diff = np.abs(target_repr["nodes"][i] - case_repr["nodes"][j]) * self.weights()
                k = int(diff.argmax())
                gaps.append(f"node {i + 1}: {NODE[k]} {target_repr['nodes'][i][k]:.2f} vs {case_repr['nodes'][j][k]:.2f}")
        figure = side_by_side(*panels)
        text(figure, f"graph distance {float(dist[0]):.2f}", (8, figure.shape[0] - 6), 0.4)
        caption = ("S_f of target (left) and case (right), changed regions outlined in red, the "
                   "demonstrator's body in magenta; matched nodes differ most in: "
                   + ("; ".join(gaps) if gaps else "no node matched") + ". "
                   + self.explain_summary(target_repr, case_repr) + ".")
        return [Figure(f"{self.name}.png", figure, caption,
                       {"target_nodes": int((target_repr["mass"] > 0).sum()),
                        "case_nodes": int((case_repr["mass"] > 0).sum())})]
