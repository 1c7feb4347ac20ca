"""Staged against unstaged retrieval cost on the same targets, in one run (same machine load):

    python -m tests.staged_cost [LIBRARY] [STAGED_CONFIG] [N_TARGETS]

For every N-th case of the library as a leave-one-out target (the other cases its candidates),
times the unstaged scoring (each strategy's ``similarity`` against every case, what the default
config does before it combines) and the staged config's pipeline (cbr/staged.py, as
``CaseMemory.retrieve`` runs it), and counts the cases each scores. Prints medians and means.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from cbr import CaseMemory, Config
from cbr.staged import FunctionScorer, run


def main(library: str = "cases/tabletop", config: str = "configs/staged.yaml",
         n_targets: str = "30") -> None:
    memory = CaseMemory.open(library, Config.load(config), show_progress=False)
    pipeline = memory.config.pipeline
    names = list(memory.strategies)
    reps = {n: memory.representations(n) for n in names}
    for n in names:
        memory.similarity(n, reps[n][0])          # indexes built or loaded before any timing
    n = len(memory.cases)
    targets = np.linspace(0, n - 1, int(n_targets)).astype(int)
    unstaged: dict[str, list[float]] = {s: [] for s in names}
    staged: list[float] = []
    scored: dict[str, list[int]] = {s: [] for s in names}
    for t in targets:
        cand = np.array([i for i in range(n) if i != t])
        for s in names:
            t0 = time.perf_counter()
            memory.similarity(s, reps[s][t])
            unstaged[s].append(time.perf_counter() - t0)
        scorer = FunctionScorer(lambda s, t=t: (memory.similarity(s, reps[s][t]), n),
                                lambda s, pos, t=t: memory.retriever.similarity_at(s, reps[s][t], pos))
        t0 = time.perf_counter()
        ranking = run(pipeline, cand, scorer)
        staged.append(time.perf_counter() - t0)
        for s in names:
            scored[s].append(ranking.cost.get(s, 0))
    total = np.sum([unstaged[s] for s in names], axis=0)
    print(f"{len(targets)} leave-one-out targets of {memory.name} ({n} cases)")
    print("| scoring per target | median ms | mean ms | cases scored |")
    print("|---|---|---|---|")
    for s in names:
        print(f"| unstaged {s} | {1000 * np.median(unstaged[s]):.1f} | "
              f"{1000 * np.mean(unstaged[s]):.1f} | {n} |")
    print(f"| unstaged, all {len(names)} | {1000 * np.median(total):.1f} | "
          f"{1000 * np.mean(total):.1f} | {len(names) * n} |")
    print(f"| staged ({config}) | {1000 * np.median(staged):.1f} | {1000 * np.mean(staged):.1f} | "
          f"{sum(np.mean(v) for v in scored.values()):.0f} "
          f"({', '.join(f'{s} {np.mean(v):.0f}' for s, v in scored.items())}) |")


if __name__ == "__main__":
    main(*sys.argv[1:4])
