"""``vcbr bench --novelty``: does the novelty score know when a skill is not in the library?

Hold one label out at a time: the library is every case without label L; every case is a target
(L's cases are *novel*, the others *known*, each known target with itself left out). Per
strategy, a target's novelty is the calibrated rank of cbr/novelty.py, computed on that
held-out library: p = (1 + #library cases whose nearest-other-case score <= the target's best
score) / (n + 1), small = novel; the memory's combined novelty is the smallest p over the
strategies (the memory abstains when any strategy finds the target novel). Reported:

- AUROC of -p separating the novel targets from the known, per held-out label and pooled over
  all of them (every target once per held-out label), per strategy and combined;
- the abstention trade-off of ``abstain.alpha``: for a few rates, the share of novel and of known
  targets abstained on, and the top-1 accuracy on the known targets answered (the retrieval is
  the config's combination with equal weights: the learned selector is not refitted per
  held-out label).

Everything comes from the (cases x cases) score matrices of one evaluation run; nothing is fitted.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from cbr.config import Config
from cbr.fusion import fuse
from cbr.memory import CaseMemory

ALPHAS = (0.01, 0.05, 0.1, 0.2, 0.4)


def auroc(novel_score: np.ndarray, is_novel: np.ndarray) -> float | None:
    """P(a novel target scores above a known one), ties counting a half (Mann-Whitney)."""
    pos, neg = novel_score[is_novel], novel_score[~is_novel]
    if len(pos) == 0 or len(neg) == 0:
        return None
    from scipy.stats import rankdata

    ranks = rankdata(np.concatenate([pos, neg]))
    return float((ranks[:len(pos)].sum() - len(pos) * (len(pos) + 1) / 2) / (len(pos) * len(neg)))


def held_out_novelty(matrices: Mapping[str, np.ndarray], labels: np.ndarray,
                     held: str) -> dict[str, np.ndarray]:
    """Per strategy, every target's calibrated p with ``held``'s cases out of the library."""
    lib = np.nonzero(labels != held)[0]
    n = len(labels)
    out = {}
    for name, m in matrices.items():
        inner = m[np.ix_(lib, lib)].astype(np.float64)
        np.fill_diagonal(inner, -np.inf)
        calibration = np.sort(inner.max(axis=1))
        against = m[:, lib].astype(np.float64)
        against[lib, np.arange(len(lib))] = -np.inf          # a known target without itself
        best = against.max(axis=1)
        below = np.searchsorted(calibration, best, side="right")
        out[name] = (1.0 + below) / (len(lib) + 1.0)
        assert out[name].shape == (n,)
    return out


def novelty_report(matrices: Mapping[str, np.ndarray], labels: Sequence[str], combine,
                   alphas: Sequence[float] = ALPHAS) -> dict:
    labels = np.asarray(labels, dtype=object)
    names = list(matrices)
    per_label, pooled_scores, pooled_novel = {}, {n: [] for n in names + ["combined"]}, []
    trade = {a: {"novel_abstained": 0, "novel": 0, "known_abstained": 0, "known": 0,
                 "known_answered_right": 0, "known_answered": 0} for a in alphas}
    for held in sorted(set(labels)):
        p = held_out_novelty(matrices, labels, held)
        p["combined"] = np.min(np.stack([p[n] for n in names]), axis=0)
        is_novel = labels == held
        per_label[held] = {n: auroc(-p[n], is_novel) for n in p}
        for n in p:
            pooled_scores[n].append(-p[n])
        pooled_novel.append(is_novel)
        lib = np.nonzero(~is_novel)[0]
        n_lib = len(lib)
        for t in range(len(labels)):
            cand = lib[lib != t]
            right = None
            if not is_novel[t] and len(cand):
                fused = fuse({n: matrices[n][t, cand] for n in names}, combine, None)
                right = labels[cand[int(np.argmax(fused))]] == labels[t]
            for a in alphas:
                k = max(1, int(np.floor(a / len(names) * (n_lib + 1))))
                abstain = bool(p["combined"][t] <= k / (n_lib + 1.0))
                row = trade[a]
                if is_novel[t]:
                    row["novel"] += 1
                    row["novel_abstained"] += abstain
                else:
                    row["known"] += 1
                    row["known_abstained"] += abstain
                    if not abstain:
                        row["known_answered"] += 1
                        row["known_answered_right"] += bool(right)
    novel = np.concatenate(pooled_novel)
    pooled = {n: auroc(np.concatenate(pooled_scores[n]), novel) for n in pooled_scores}
    return {"labels": sorted(set(labels)), "per_label": per_label, "pooled": pooled,
            "tradeoff": {str(a): v for a, v in trade.items()}, "strategies": names}


def format_novelty(report: dict, library: str, markdown: bool = False) -> str:
    cols = report["strategies"] + ["combined"]
    lines = [f"Hold one label out on {library}: AUROC of the novelty score (novel vs known targets)", ""]
    head = ["held-out label"] + cols
    body = [[lab] + [_f(report["per_label"][lab][c]) for c in cols] for lab in report["labels"]]
    body.append(["pooled"] + [_f(report["pooled"][c]) for c in cols])
    lines += _table(head, body, markdown)
    lines += ["", "Abstention trade-off (abstain when any strategy's calibrated p <= alpha / strategies)", ""]
    head = ["alpha", "novel abstained", "known abstained", "top-1 on known answered"]
    body = []
    for a, r in report["tradeoff"].items():
        body.append([a, _pct(r["novel_abstained"], r["novel"]), _pct(r["known_abstained"], r["known"]),
                     _pct(r["known_answered_right"], r["known_answered"])])
    lines += _table(head, body, markdown)
    return "\n".join(lines)


def _f(v: float | None) -> str:
    return "n/a" if v is None else f"{v:.3f}"


def _pct(a: int, b: int) -> str:
    return "n/a" if b == 0 else f"{100 * a / b:.1f}%"


def _table(head: list[str], body: list[list[str]], markdown: bool) -> list[str]:
    if markdown:
        return ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)] + \
               ["| " + " | ".join(r) + " |" for r in body]
    w = [max(len(h), *(len(r[j]) for r in body)) + 2 for j, h in enumerate(head)]
    return ["".join(f"{c:<{w[j]}}" if j == 0 else f"{c:>{w[j]}}" for j, c in enumerate(r))
            for r in [head] + body]


def run_novelty_report(library: str | Path, config: str | Path | None = None, markdown: bool = False,
                       show_progress: bool = False) -> int:
    from cbr.evaluation.runner import score_matrices

    cfg = Config.load(config) if config else Config.default()
    memory = CaseMemory.open(library, config=cfg, show_progress=show_progress)
    names = list(memory.strategies)
    memory.encode_all(names)
    matrices = score_matrices(memory, names)
    labels = [c.label for c in memory.cases]
    report = novelty_report(matrices, labels, cfg.combine)
    print(format_novelty(report, memory.name, markdown))
    return 0
