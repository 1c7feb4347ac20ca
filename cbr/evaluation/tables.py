"""Evaluation results as text: the paper's Table 1 layout, plain or Markdown.

A protocol with no target prints "n/a"; a protocol that carries ``paper_results`` gets the
published figures in a table of their own. ``agreement`` counts, per protocol, the targets by how
many single strategies got them right, and how many of those each ensemble got right. ``cost``
(when measured, e.g. by ``vcbr evaluate``) gives each column's mean scoring time per target and
the cases it scored per target, summed over its strategies. ``chance`` gives, per protocol, the
top-1 accuracy a uniformly random candidate would have (the mean share of a target's candidates
that carry its label). ``coverage`` gives, per protocol and column, the share of targets the
memory answers (abstention applied as ``retrieve`` applies it, cbr/evaluation/abstention.py)
and the top-1 accuracy on those; it is left out, with a one-line note, when every target was
answered.
"""

from __future__ import annotations

from typing import Sequence

from cbr.errors import InputError
from cbr.evaluation.metrics import ProtocolResult

TABLES = ("top1", "coverage", "top3", "paper", "agreement", "cost", "chance")
DEFAULT_TABLES = ("top1", "coverage", "top3", "paper", "cost")   # cost: printed when it was measured


def check_tables(tables: Sequence[str]) -> tuple[str, ...]:
    unknown = [t for t in tables if t not in TABLES]
    if unknown:
        raise InputError(f"unknown table {unknown[0]!r}; valid: {', '.join(TABLES)}")
    return tuple(tables)


def _top1(s: dict, pad: bool = True) -> str:
    if s["accuracy"] is None:
        return "n/a"
    lo, hi = s["wilson95"]
    if not pad:
        return f"{100 * s['accuracy']:.1f}% [{100 * lo:.0f}-{100 * hi:.0f}]"
    return f"{100 * s['accuracy']:5.1f}% [{100 * lo:3.0f}-{100 * hi:3.0f}]"


def _top3(s: dict) -> str:
    return "n/a" if s["top3"] is None else f"{100 * s['top3']:.1f}% / {s['mrr']:.3f}"


def _coverage(s: dict) -> str:
    if s.get("coverage") is None:
        return "n/a"
    acc = s.get("answered_accuracy")
    return f"{100 * s['coverage']:.1f}% / " + ("n/a" if acc is None else f"{100 * acc:.1f}%")


def _cost(s: dict) -> str:
    cost = s.get("cost")
    if not cost:
        return "-"
    return f"{cost['ms']:.1f} ms / {sum(cost['scored'].values()):.0f}"


def rows(results: Sequence[ProtocolResult], pad: bool = True) -> dict[str, list[list[str]]]:
    """The tables as rows of cells: top-1, top-3 / MRR, the published results and the cost."""
    names = [r.strategy for r in results[0].results] if results else []
    out: dict[str, list[list[str]]] = {"top1": [], "coverage": [], "top3": [], "paper": [], "cost": []}
    for pr in results:
        summaries = [r.summary() for r in pr.results]
        n = summaries[0]["targets"] if summaries else 0
        out["top1"].append([pr.protocol.name, str(n)] + [_top1(s, pad) for s in summaries])
        out["top3"].append([pr.protocol.name, ""] + [_top3(s) for s in summaries])
        out["coverage"].append([pr.protocol.name, str(n)] + [_coverage(s) for s in summaries])
        if any(s.get("cost") for s in summaries):
            out["cost"].append([pr.protocol.name, ""] + [_cost(s) for s in summaries])
        ref = pr.protocol.paper_results
        if ref:
            out["paper"].append([pr.protocol.name, str(pr.protocol.paper_targets or "")] +
                                [f"{ref[n_]:.1f}%" if n_ in ref else "-" for n_ in names])
    return out


def agreement_rows(results: Sequence[ProtocolResult]) -> tuple[list[str], list[list[str]]]:
    """Header and rows: per protocol and k single strategies right (all of them down to none),
    the number of such targets and how many of them each ensemble got right."""
    if not results:
        return [], []
    singles = [r.strategy for r in results[0].results if r.kind == "strategy"]
    ensembles = [r.strategy for r in results[0].results if r.kind == "ensemble"]
    header = ["protocol", "single strategies right", "targets"] + [f"{e} right" for e in ensembles]
    table = []
    for pr in results:
        by = {r.strategy: r.outcomes for r in pr.results}
        n = len(by[singles[0]]) if singles else 0
        right = [sum(by[s][i].correct for s in singles) for i in range(n)]
        for k in range(len(singles), -1, -1):
            mine = [i for i, r in enumerate(right) if r == k]
            table.append([pr.protocol.name, f"{k} of {len(singles)}", str(len(mine))] +
                         [str(sum(by[e][i].correct for i in mine)) for e in ensembles])
    return header, table


def chance_rows(results: Sequence[ProtocolResult]) -> tuple[list[str], list[list[str]]]:
    """Header and rows: per protocol, its targets and the chance level of top-1 accuracy."""
    body = []
    for pr in results:
        n = len(pr.results[0].outcomes) if pr.results else 0
        body.append([pr.protocol.name, str(n), "n/a" if pr.chance is None else f"{100 * pr.chance:.1f}%"])
    return ["protocol", "targets", "chance"], body


def format_table(results: Sequence[ProtocolResult], markdown: bool = False,
                 tables: Sequence[str] = DEFAULT_TABLES) -> str:
    """Protocols x strategies: top-1 with Wilson 95 % interval, then top-3 and mean reciprocal
    rank, then any published results of the same protocols (``tables`` picks which, in the
    order of ``TABLES``, and may add ``agreement``)."""
    if not results:
        return "no protocol evaluated"
    check_tables(tables)
    names = [r.strategy for r in results[0].results]
    header = ["protocol", "targets"] + names
    cells = rows(results, pad=not markdown)
    everything = all(s.get("coverage") in (None, 1.0) for pr in results for s in (r.summary() for r in pr.results))
    if everything:
        cells["coverage"] = []
    titles = {"top1": f"Top-1 accuracy [Wilson 95 % interval] on {results[0].library}",
              "coverage": "Answered (abstention as retrieve applies it): coverage / top-1 on the answered",
              "top3": "Top-3 accuracy / mean reciprocal rank",
              "paper": "Published results (the protocol's paper_results), same layout",
              "agreement": "Targets by how many single strategies got them right",
              "cost": "Cost per target: ms of scoring / cases scored (summed over strategies)",
              "chance": "Chance level of top-1 accuracy (a uniformly random candidate)"}
    width = max(22, *(len(n) + 2 for n in names))
    lines: list[str] = []
    for key in (k for k in TABLES if k in tables):
        extra = {"agreement": agreement_rows, "chance": chance_rows}
        head, body = extra[key](results) if key in extra else (header, cells[key])
        if not body:
            continue
        if lines:
            lines.append("")
        lines.append(titles[key] if not markdown else f"**{titles[key]}**")
        if markdown:
            lines += ["", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
            lines += ["| " + " | ".join(r) + " |" for r in body]
        elif key in extra:
            w = [max(len(h), *(len(r[j]) for r in body)) + 2 for j, h in enumerate(head)]
            lines.append("".join(f"{h:>{w[j]}}" if j > 1 else f"{h:<{w[j]}}" for j, h in enumerate(head)))
            lines += ["".join(f"{c:>{w[j]}}" if j > 1 else f"{c:<{w[j]}}" for j, c in enumerate(r))
                      for r in body]
        else:
            lines.append(f"{head[0]:<12}{head[1]:>8}  " + "".join(f"{n:>{width}}" for n in names))
            lines += [f"{r[0]:<12}{r[1]:>8}  " + "".join(f"{c:>{width}}" for c in r[2:]) for r in body]
    if everything and "coverage" in tables:
        lines.append("note: every target was answered (abstention as retrieve applies it)")
    for pr in results:
        if pr.skipped:
            lines.append(f"note: {pr.protocol.name}: {len(pr.skipped)} target(s) had no candidate "
                         f"and were skipped (e.g. {pr.skipped[0]})")
    return "\n".join(lines)
