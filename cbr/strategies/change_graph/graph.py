"""The graph of one change, and the matching of two.

**Nodes.** A node is a *thing that changed*: a connected part of what is unlike the table in
either state (the body left out), holding changed pixels. Its attributes (``NODE``) say how it
changed and never what it is (no colour, shape or size of its own):

| attribute | meaning |
|---|---|
| ``departure`` / ``arrival`` / ``recolour`` | shares of its change where a thing left (table after), came (table before), or changed in place |
| ``extent`` | its changed pixels over its occupied pixels: a whole thing moved (1) or a part of it changed |
| ``grow`` | tanh(2 log(occupied after / before)): it spread out (a drawer pulled out, a door swung) or drew in |
| ``reveal`` / ``hide`` | shares of its change whose colour after (before) the other state has nowhere: an inside uncovered / covered |
| ``static`` | its share that is occupied and unchanged in both states: it is attached to something that stayed (a drawer's cabinet, a plate under a placed thing, a knob's base) |
| ``turn`` | how much better a rotation about one of its points explains the change than the best small shift does |
| ``moved_out`` / ``moved_in`` | the strongest *moved* edge leaving / entering it (below) |
| ``distance`` | the length of that edge in the moved thing's own sizes (tanh) |

**Edges.** A *moved* edge i -> j says the departure of node i reappears in node j: their colours
alike (the departure's S_i colours, the arrival's S_f colours) and their areas alike; its weight
is the product. A pushed or carried thing gives two nodes joined by one, a thing moved less than
its own size one node with a loop.

**Mass.** Each node's share of the change. At most ``MAX_NODES`` nodes, the heaviest.

**Matching.** Two graphs are compared by the exact assignment of their nodes, over every
permutation (``MAX_NODES``! of them), of node costs (the mass-weighted attribute distance; a
node left unmatched costs its mass) plus the edge weights that disagree under the assignment: a
graph edit distance of graphs of at most four nodes, vectorised over the cases.
"""

from __future__ import annotations

import itertools
import math

import cv2
import numpy as np

from cbr.strategies.change import LAB_WEIGHTS, palette, to_lab
from cbr.strategies.change_graph.parse import kinds, rotation_gain, to_grey, unseen_share

NODE = ("departure", "arrival", "recolour", "extent", "grow", "reveal", "hide", "static", "turn",
        "moved_out", "moved_in", "distance")
D = len(NODE)
MAX_NODES = 4
PERMUTATIONS = np.array(list(itertools.permutations(range(MAX_NODES))), np.intp)


def _moved_weight(lab_a: np.ndarray, lab_b: np.ndarray, left: np.ndarray, came: np.ndarray) -> float:
    """How alike the thing that left (S_i colours of ``left``) and the thing that came (S_f
    colours of ``came``) are: colour and area."""
    n_left, n_came = int(left.sum()), int(came.sum())
    if n_left < 8 or n_came < 8:
        return 0.0
    pa, pb = palette(lab_a, left, k=3, sample=600), palette(lab_b, came, k=3, sample=600)
    d = np.linalg.norm((pa[:, None] - pb[None]) * LAB_WEIGHTS, axis=2)
    colour = math.exp(-float(0.5 * (d.min(axis=1).mean() + d.min(axis=0).mean())) / 15.0)
    return colour * min(n_left, n_came) / max(n_left, n_came)


def _centroid(mask: np.ndarray) -> np.ndarray:
    ys, xs = np.nonzero(mask)
    return np.array([xs.mean(), ys.mean()])


def build(a: np.ndarray, b: np.ndarray, na: np.ndarray, nb: np.ndarray, changed: np.ndarray,
          valid: np.ndarray, min_thing: int = 15, delta: float = 12.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(nodes (MAX_NODES, D), masses (MAX_NODES,), moved edges (MAX_NODES, MAX_NODES)) of the
    change between registered float BGR states ``a`` and ``b``; rows beyond the graph's nodes
    are zero."""
    nodes = np.zeros((MAX_NODES, D), np.float32)
    mass = np.zeros(MAX_NODES, np.float32)
    edges = np.zeros((MAX_NODES, MAX_NODES), np.float32)
    ch = changed & valid
    occ = (na | nb) & valid
    n, labels = cv2.connectedComponents(occ.astype(np.uint8), connectivity=8)
    counts = np.bincount(labels[ch], minlength=n)
    counts[0] = 0
    order = [k for k in np.argsort(-counts, kind="stable") if counts[k] >= min_thing][:MAX_NODES]
    if not order:
        return nodes, mass, edges
    dep, arr, rec = kinds(ch, na, nb)
    la, lb = to_lab(a), to_lab(b)
    ga, gb = to_grey(a), to_grey(b)
    pal_a, pal_b = palette(la, na & valid), palette(lb, nb & valid)
    things = [labels == k for k in order]
    total = float(sum(counts[k] for k in order))
    for i, thing in enumerate(things):
        c = ch & thing
        m = float(c.sum())
        inside = float((thing & (na | nb)).sum())
        extent = min(1.0, m / max(inside, 1.0))
        row = nodes[i]
        row[0], row[1], row[2] = (dep & thing).sum() / m, (arr & thing).sum() / m, (rec & thing).sum() / m
        row[3] = extent
        row[4] = math.tanh(2.0 * math.log((float((nb & thing).sum()) + 1) / (float((na & thing).sum()) + 1)))
        came, left = (arr | rec) & thing, (dep | rec) & thing      # shares of the whole change
        row[5] = unseen_share(lb, came, pal_a, delta) * float(came.sum()) / m
        row[6] = unseen_share(la, left, pal_b, delta) * float(left.sum()) / m
        row[7] = float((thing & na & nb & ~changed).sum()) / max(float(thing.sum()), 1.0)
        if 0.03 < extent < 0.9:
            row[8] = rotation_gain(ga, gb, thing & na, c, valid)
        mass[i] = m / total
    best = np.zeros((MAX_NODES, 2))            # (weight, distance) of the best edge out / in
    for i, j in itertools.product(range(len(things)), repeat=2):
        left, came = dep & things[i], (arr | rec) & things[j]
        w = _moved_weight(la, lb, left, came)
        if w <= 0.0:
            continue
        edges[i, j] = w
        size = math.sqrt(max(float(left.sum()), float(came.sum())))
        dist = math.tanh(float(np.hypot(*(_centroid(came) - _centroid(left)))) / size / 2.0)
        if w > best[i, 0]:
            best[i] = w, dist
            nodes[i, 9] = w
            nodes[i, 11] = max(nodes[i, 11], dist)
        if w > nodes[j, 10]:
            nodes[j, 10] = w
            nodes[j, 11] = max(nodes[j, 11], dist)
    return nodes, mass, edges


def match(nodes: np.ndarray, mass: np.ndarray, edges: np.ndarray, case_nodes: np.ndarray,
          case_mass: np.ndarray, case_edges: np.ndarray, weights: np.ndarray, w_edge: float,
          unmatched: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Graph distance of one graph to each of N (arrays with a leading N), and the best
    assignment of each (N, MAX_NODES): the target's node i matched with the case's ``[n, i]``."""
    real_t, real_c = mass > 0, case_mass > 0                           # (K,), (N, K)
    attr = (np.abs(nodes[None, :, None, :] - case_nodes[:, None, :, :]) * weights).sum(-1)   # (N, K, K)
    both = real_t[None, :, None] & real_c[:, None, :]
    half = 0.5 * (mass[None, :, None] + case_mass[:, None, :])
    cost = np.where(both, half * attr, unmatched * (mass[None, :, None] + case_mass[:, None, :]))
    rows = np.arange(MAX_NODES)
    node_cost = cost[:, rows, PERMUTATIONS].sum(-1)                    # (N, P)
    permuted = case_edges[:, PERMUTATIONS[:, :, None], PERMUTATIONS[:, None, :]]   # (N, P, K, K)
    edge_cost = np.abs(permuted - edges[None, None]).sum((-1, -2))     # (N, P)
    total = node_cost + w_edge * edge_cost
    best = total.argmin(axis=1)
    return total[np.arange(len(total)), best], PERMUTATIONS[best]
