"""The development sweep behind configs/staged.yaml: top-1 of staged variants on participants
p1-p6 only (configs/protocols/dev-p1-p6.yaml), never on the whole-library figures reported.

    python -m tests.staged_sweep [LIBRARY]

Every variant's rerank strategies are decomposable, so the scores a shortlist's cases get are
their scores in the full matrices: the sweep computes each strategy's matrix once and runs every
pipeline (cbr/staged.py) over it. Costs are not measured here (``vcbr evaluate`` does).
"""

from __future__ import annotations

import itertools
import sys

import numpy as np

from cbr import CaseMemory, Config
from cbr.config import shipped
from cbr.evaluation import Protocol
from cbr.evaluation.runner import score_matrices
from cbr.pipeline import Pipeline
from cbr.staged import FixedScorer, run

STRATEGIES = {"fractal": {"register": "dominant"}, "sift-matching": {}, "sift-transformation": {}}


def variants():
    """(description, stages): which strategy shortlists, k, fusion and weights."""
    names = list(STRATEGIES)
    for first, k, method in itertools.product(names, (25, 50, 100), ("rrf", "weighted")):
        rest = [n for n in names if n != first]
        yield f"shortlist {first} k={k}, rerank {' + '.join(rest)}, {method} equal", [
            {"name": "mac", "kind": "shortlist", "strategy": first, "k": k},
            {"name": "fac", "kind": "rerank", "input": "mac", "strategies": rest},
            {"name": "answer", "kind": "combine", "inputs": ["mac", "fac"], "method": method}]
    for k, wf, wt, method in itertools.product((50, 100), (0.0, 0.25, 0.5), (0.0, 0.25, 0.5),
                                               ("rrf", "weighted")):
        yield f"shortlist fractal k={k}, {method} fractal {wf} sift-matching 1 " \
              f"sift-transformation {wt}", [
            {"name": "mac", "kind": "shortlist", "strategy": "fractal", "k": k},
            {"name": "fac", "kind": "rerank", "input": "mac",
             "strategies": ["sift-matching", "sift-transformation"]},
            {"name": "answer", "kind": "combine", "inputs": ["mac", "fac"], "method": method,
             "weights": {"fractal": wf, "sift-matching": 1.0, "sift-transformation": wt}}]


def main(library: str = "cases/tabletop") -> None:
    memory = CaseMemory.open(library, Config.from_dict({"strategies": STRATEGIES}),
                             show_progress=False)
    names = list(STRATEGIES)
    matrices = score_matrices(memory, names)
    protocol = Protocol.load(shipped("protocols", "dev-p1-p6.yaml"))
    cases = memory.cases
    labels = np.array([c.label for c in cases], dtype=object)
    targets = protocol.target_indices(cases)
    mask = protocol.candidate_mask(cases, targets)
    print(f"{protocol.name}: {len(targets)} targets")
    for name in names:
        right = sum(labels[c[np.argmax(matrices[name][t, c])]] == labels[t]
                    for t, c in ((t, np.nonzero(mask[r])[0]) for r, t in enumerate(targets)))
        print(f"{100 * right / len(targets):5.1f}%  {name} alone")
    for text, stages in variants():
        pipeline = Pipeline.parse(stages, names)
        right = 0
        for row, t in enumerate(targets):
            ranking = run(pipeline, np.nonzero(mask[row])[0],
                          FixedScorer({n: matrices[n][t] for n in names}))
            right += labels[ranking.order[0]] == labels[t]
        print(f"{100 * right / len(targets):5.1f}%  {text}", flush=True)


if __name__ == "__main__":
    main(*sys.argv[1:2])
