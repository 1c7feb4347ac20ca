"""Leave-one-out evaluation under protocols that are data (configs/protocols/*.yaml).

A protocol says which label field counts as correct, which cases are targets and which cases
form each target's library: cases matching ``library.where``, never the target itself, sharing
the target's value of every ``same`` field and differing on every ``differ`` field.

Each case is encoded once per strategy configuration (the memory's cache) and one score matrix
per strategy (every case as a target against every case) is computed once; every protocol is
then a selection of columns, so a full evaluation is O(N^2) cheap comparisons.
"""

from __future__ import annotations

import json
import math
import sys
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from cbr.case import Case, VCBRError
from cbr.config import read_yaml
from cbr.fusion import fuse
from cbr.progress import progress

PROTOCOL_DIR = Path(__file__).resolve().parent.parent / "configs" / "protocols"
DEFAULT_PROTOCOLS = ("loo", "aggregate", "individual", "analogical")
ENSEMBLE = "ensemble"
ORACLE = "oracle"
PAPER_TABLE1 = {"aggregate": {"fractal": 100.0, "sift-matching": 100.0, "sift-transformation": 91.7},
                "individual": {"fractal": 87.0, "sift-matching": 100.0, "sift-transformation": 35.2},
                "analogical": {"fractal": 65.3, "sift-matching": 93.8, "sift-transformation": 84.5}}


# -- protocols ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class Protocol:
    """Which cases are targets and which form each target's library."""

    name: str
    label_field: str = "label"
    targets_where: dict[str, Any] = field(default_factory=dict)
    library_where: dict[str, Any] = field(default_factory=dict)
    same: tuple[str, ...] = ()
    differ: tuple[str, ...] = ()
    description: str = ""
    paper_targets: int | None = None

    @classmethod
    def load(cls, path: str | Path) -> "Protocol":
        path = Path(path)
        if not path.is_file() and (PROTOCOL_DIR / f"{path}.yaml").is_file():
            path = PROTOCOL_DIR / f"{path}.yaml"
        if not path.is_file():
            raise VCBRError(f"protocol not found: {path} (built-in: {', '.join(DEFAULT_PROTOCOLS)})")
        return cls.from_dict(read_yaml(path, "protocol"), str(path))

    @classmethod
    def from_dict(cls, doc: Any, source: str = "<protocol>") -> "Protocol":
        if not isinstance(doc, dict):
            raise VCBRError(f"{source}: a protocol must be a mapping")
        valid = {"name", "description", "label_field", "targets", "library", "paper_targets"}
        unknown = set(doc) - valid
        if unknown:
            raise VCBRError(f"{source}: unknown key(s) {sorted(unknown)}; valid: {', '.join(sorted(valid))}")
        targets = doc.get("targets") or {}
        library = doc.get("library") or {}
        for where, part, keys in (("targets", targets, {"where"}),
                                  ("library", library, {"where", "same", "differ"})):
            if not isinstance(part, dict):
                raise VCBRError(f"{source}: '{where}' must be a mapping")
            bad = set(part) - keys
            if bad:
                raise VCBRError(f"{source}: {where}: unknown key(s) {sorted(bad)}; valid: {', '.join(sorted(keys))}")
            if not isinstance(part.get("where", {}), dict):
                raise VCBRError(f"{source}: {where}.where must map fields to a value or a list")
        for key in ("same", "differ"):
            if not isinstance(library.get(key, []), list):
                raise VCBRError(f"{source}: library.{key} must be a list of field names")
        return cls(name=str(doc.get("name") or Path(source).stem),
                   label_field=str(doc.get("label_field", "label")),
                   targets_where=dict(targets.get("where") or {}),
                   library_where=dict(library.get("where") or {}),
                   same=tuple(library.get("same") or ()), differ=tuple(library.get("differ") or ()),
                   description=str(doc.get("description", "")).strip(),
                   paper_targets=doc.get("paper_targets"))

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "label_field": self.label_field,
                "targets": {"where": self.targets_where},
                "library": {"where": self.library_where, "same": list(self.same),
                            "differ": list(self.differ)}}

    def target_indices(self, cases: Sequence[Case]) -> np.ndarray:
        return np.nonzero(_where(cases, self.targets_where))[0]

    def candidate_mask(self, cases: Sequence[Case], targets: np.ndarray) -> np.ndarray:
        """(len(targets), len(cases)) bool: which cases form each target's library."""
        mask = np.repeat(_where(cases, self.library_where)[None, :], len(targets), axis=0)
        mask[np.arange(len(targets)), targets] = False
        for name in self.same + self.differ:
            codes, present = _codes(cases, name)
            eq = codes[targets][:, None] == codes[None, :]
            both = present[targets][:, None] & present[None, :]
            mask &= (eq & both) if name in self.same else (~eq & both)
        return mask


def _value(case: Case, name: str) -> Any:
    v = case.attribute(name)
    return tuple(v) if isinstance(v, list) else v


def _codes(cases: Sequence[Case], name: str) -> tuple[np.ndarray, np.ndarray]:
    values = [_value(c, name) for c in cases]
    lookup: dict[Any, int] = {}
    codes = np.array([lookup.setdefault(repr(v), len(lookup)) for v in values])
    return codes, np.array([v is not None for v in values])


def _where(cases: Sequence[Case], where: Mapping[str, Any]) -> np.ndarray:
    keep = np.ones(len(cases), bool)
    for name, allowed in where.items():
        allowed_list = allowed if isinstance(allowed, list) else [allowed]
        ok = []
        for c in cases:
            v = _value(c, name)
            items = v if isinstance(v, tuple) else (v,)
            ok.append(any(item in allowed_list or str(item) in map(str, allowed_list)
                          for item in items if item is not None))
        keep &= np.array(ok, bool)
    return keep


# -- metrics -----------------------------------------------------------------------------------
def wilson(correct: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score 95 % interval of a proportion."""
    if n == 0:
        return (0.0, 0.0)
    p = correct / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


@dataclass
class Outcome:
    """One target's retrieval under one strategy."""

    target: str
    retrieved: str
    correct: bool
    first_correct_rank: int | None   # rank of the first candidate with the right label
    true_label: str
    retrieved_label: str


@dataclass
class StrategyResult:
    strategy: str
    outcomes: list[Outcome]

    def summary(self) -> dict[str, Any]:
        n = len(self.outcomes)
        correct = sum(o.correct for o in self.outcomes)
        top3 = sum(o.first_correct_rank is not None and o.first_correct_rank <= 3 for o in self.outcomes)
        mrr = sum(1.0 / o.first_correct_rank for o in self.outcomes if o.first_correct_rank) / n if n else 0.0
        per_label: dict[str, dict[str, Any]] = {}
        by_label = defaultdict(list)
        for o in self.outcomes:
            by_label[o.true_label].append(o.correct)
        for label, flags in sorted(by_label.items()):
            per_label[label] = {"accuracy": sum(flags) / len(flags), "correct": sum(flags), "targets": len(flags)}
        confusion: dict[str, dict[str, int]] = {}
        for (t, r), k in sorted(Counter((o.true_label, o.retrieved_label) for o in self.outcomes).items()):
            confusion.setdefault(t, {})[r] = k
        lo, hi = wilson(correct, n)
        return {"strategy": self.strategy, "accuracy": correct / n if n else 0.0, "correct": correct,
                "targets": n, "wilson95": [lo, hi], "top3": top3 / n if n else 0.0, "mrr": mrr,
                "per_label": per_label, "confusion": confusion}


@dataclass
class ProtocolResult:
    protocol: Protocol
    library: str
    results: list[StrategyResult]
    skipped: list[str] = field(default_factory=list)   # targets with an empty library

    def to_dict(self) -> dict[str, Any]:
        return {"library": self.library, "protocol": self.protocol.to_dict(),
                "results": [r.summary() for r in self.results],
                "retrievals": [{"target": o.target, "strategy": r.strategy, "retrieved": o.retrieved,
                                "correct": o.correct} for r in self.results for o in r.outcomes],
                "skipped_targets": self.skipped}


def rank_outcome(scores: np.ndarray, candidates: np.ndarray, labels: np.ndarray, target: int,
                 ids: Sequence[str]) -> Outcome:
    """Rank candidates by score (ties: library order) and describe the result."""
    order = candidates[np.lexsort((candidates, -scores))]
    hits = np.nonzero(labels[order] == labels[target])[0]
    best = int(order[0])
    return Outcome(ids[target], ids[best], bool(labels[best] == labels[target]),
                   int(hits[0]) + 1 if len(hits) else None, str(labels[target]), str(labels[best]))


# -- running -----------------------------------------------------------------------------------
def score_matrices(memory, names: Sequence[str]) -> dict[str, np.ndarray]:
    """Every case as a target against every case, per strategy: (N, N) raw scores."""
    out = {}
    for name in names:
        reps = memory.representations(name)
        rows = [memory.similarity(name, r)
                for r in progress(reps, len(reps), f"compare {name}", enabled=memory.show_progress)]
        out[name] = np.vstack(rows) if rows else np.zeros((0, 0))
    return out


def evaluate(memory, protocols: Sequence[Protocol], strategies: Sequence[str] | None = None,
             ensemble: bool = True, matrices: dict[str, np.ndarray] | None = None,
             weights_fn=None) -> list[ProtocolResult]:
    """Evaluate each strategy (and the config's combination) under each protocol.

    ``weights_fn(protocol, target_index, candidate_indices) -> weights or None`` supplies
    per-target ensemble weights (the meta-selector); by default the config's combination is used.
    """
    names = list(strategies or memory.strategies)
    memory.encode_all(names)
    matrices = matrices or score_matrices(memory, names)
    cases = memory.cases
    ids = [c.id for c in cases]
    results = []
    for protocol in protocols:
        labels = np.array([str(_value(c, protocol.label_field)) for c in cases], dtype=object)
        targets = protocol.target_indices(cases)
        mask = protocol.candidate_mask(cases, targets)
        per: dict[str, list[Outcome]] = {n: [] for n in names}
        if ensemble and len(names) > 1:
            per[ENSEMBLE] = []
        if len(names) > 1:
            per[ORACLE] = []
        skipped = []
        for row, t in enumerate(targets):
            cand = np.nonzero(mask[row])[0]
            if len(cand) == 0:
                skipped.append(ids[t])
                continue
            sub = {n: matrices[n][t, cand] for n in names}
            for n in names:
                per[n].append(rank_outcome(sub[n], cand, labels, t, ids))
            if ENSEMBLE in per:
                weights = weights_fn(protocol, t, cand) if weights_fn else None
                fused = fuse(sub, memory.config.combine, weights)
                per[ENSEMBLE].append(rank_outcome(fused, cand, labels, t, ids))
            if ORACLE in per:  # right if any single strategy's top-1 is right: the bound of selection
                singles = [per[n][-1] for n in names]
                per[ORACLE].append(next((o for o in singles if o.correct), singles[0]))
        results.append(ProtocolResult(protocol, memory.name,
                                      [StrategyResult(n, o) for n, o in per.items()], skipped))
    return results


def format_table(results: Sequence[ProtocolResult]) -> str:
    """The paper's Table 1 layout: protocols x strategies, top-1 with Wilson 95 % interval,
    then top-3 and mean reciprocal rank."""
    if not results:
        return "no protocol evaluated"
    names = [r.strategy for r in results[0].results]
    width = max(22, *(len(n) + 2 for n in names))
    lines = [f"Top-1 accuracy [Wilson 95 % interval] on {results[0].library}",
             f"{'protocol':<12}{'targets':>8}  " + "".join(f"{n:>{width}}" for n in names)]
    for pr in results:
        cells = []
        for r in pr.results:
            s = r.summary()
            lo, hi = s["wilson95"]
            cells.append(f"{100 * s['accuracy']:5.1f}% [{100 * lo:3.0f}-{100 * hi:3.0f}]")
        n = pr.results[0].summary()["targets"] if pr.results else 0
        lines.append(f"{pr.protocol.name:<12}{n:>8}  " + "".join(f"{c:>{width}}" for c in cells))
    lines += ["", "Top-3 accuracy / mean reciprocal rank",
              f"{'protocol':<12}{'':>8}  " + "".join(f"{n:>{width}}" for n in names)]
    for pr in results:
        cells = [f"{100 * s['top3']:5.1f}% / {s['mrr']:.3f}" for s in (r.summary() for r in pr.results)]
        lines.append(f"{pr.protocol.name:<12}{'':>8}  " + "".join(f"{c:>{width}}" for c in cells))
    paper = [pr for pr in results if pr.protocol.name in PAPER_TABLE1]
    if paper:
        lines += ["", "Paper's Table 1 (Fitzgerald et al. 2015), same layout",
                  f"{'protocol':<12}{'targets':>8}  " + "".join(f"{n:>{width}}" for n in names)]
        for pr in paper:
            ref = PAPER_TABLE1[pr.protocol.name]
            cells = [f"{ref[n]:5.1f}%" if n in ref else "-" for n in names]
            lines.append(f"{pr.protocol.name:<12}{pr.protocol.paper_targets or '':>8}  " +
                         "".join(f"{c:>{width}}" for c in cells))
    for pr in results:
        if pr.skipped:
            lines.append(f"note: {pr.protocol.name}: {len(pr.skipped)} target(s) had no candidate "
                         f"and were skipped (e.g. {pr.skipped[0]})")
    return "\n".join(lines)


def run_cli(args) -> int:
    from cbr.memory import CaseMemory

    memory = CaseMemory.open(args.library, config=args.config)
    names = args.strategy or list(memory.strategies)
    for n in names:
        if n not in memory.strategies:
            raise VCBRError(f"--strategy {n!r} is not in the config; configured: {', '.join(memory.strategies)}")
    if args.label_field or args.same or args.differ:
        if args.protocol:
            raise VCBRError("give either --protocol or --label-field/--same/--differ, not both")
        protocols = [Protocol("custom", label_field=args.label_field or "label",
                              same=tuple(args.same), differ=tuple(args.differ))]
    else:
        protocols = [Protocol.load(p) for p in (args.protocol or DEFAULT_PROTOCOLS)]
    memory.encode_all(names)
    matrices = score_matrices(memory, names)
    weights_fn = None
    if memory.config.combine.method == "selector" and not args.no_ensemble and len(names) > 1:
        from meta.evaluation import selector_weights_fn

        weights_fn = selector_weights_fn(memory, matrices, names)
    results = evaluate(memory, protocols, names, ensemble=not args.no_ensemble, matrices=matrices,
                       weights_fn=weights_fn)
    print(format_table(results))
    if args.json_out:
        docs = [r.to_dict() for r in results]
        Path(args.json_out).write_text(json.dumps(docs[0] if len(docs) == 1 else docs, indent=1))
        print(f"wrote {args.json_out}", file=sys.stderr)
    if args.report:
        from cbr.report import write_report

        index = write_report(results, memory, Path(args.report))
        print(f"wrote {index}", file=sys.stderr)
    return 0
