"""Evaluation results as text: the paper's Table 1 layout, plain or Markdown.

A protocol with no target prints "n/a"; a protocol that carries ``paper_results`` gets the
published figures in a table of their own.
"""

from __future__ import annotations

from typing import Sequence

from cbr.evaluation.metrics import ProtocolResult


def _pct(v: float | None) -> str:
    return "n/a" if v is None else f"{100 * v:.1f}%"


def _top1(s: dict) -> str:
    if s["accuracy"] is None:
        return "n/a"
    lo, hi = s["wilson95"]
    return f"{100 * s['accuracy']:5.1f}% [{100 * lo:3.0f}-{100 * hi:3.0f}]"


def _top3(s: dict) -> str:
    return "n/a" if s["top3"] is None else f"{100 * s['top3']:5.1f}% / {s['mrr']:.3f}"


def rows(results: Sequence[ProtocolResult]) -> dict[str, list[list[str]]]:
    """The tables as rows of cells: top-1, top-3 / MRR, and the published results."""
    names = [r.strategy for r in results[0].results] if results else []
    out: dict[str, list[list[str]]] = {"top1": [], "top3": [], "paper": []}
    for pr in results:
        summaries = [r.summary() for r in pr.results]
        n = summaries[0]["targets"] if summaries else 0
        out["top1"].append([pr.protocol.name, str(n)] + [_top1(s) for s in summaries])
        out["top3"].append([pr.protocol.name, ""] + [_top3(s) for s in summaries])
        ref = pr.protocol.paper_results
        if ref:
            out["paper"].append([pr.protocol.name, str(pr.protocol.paper_targets or "")] +
                                [f"{ref[n_]:.1f}%" if n_ in ref else "-" for n_ in names])
    return out


def format_table(results: Sequence[ProtocolResult], markdown: bool = False) -> str:
    """Protocols x strategies: top-1 with Wilson 95 % interval, then top-3 and mean reciprocal
    rank, then any published results of the same protocols."""
    if not results:
        return "no protocol evaluated"
    names = [r.strategy for r in results[0].results]
    header = ["protocol", "targets"] + names
    tables = rows(results)
    titles = {"top1": f"Top-1 accuracy [Wilson 95 % interval] on {results[0].library}",
              "top3": "Top-3 accuracy / mean reciprocal rank",
              "paper": "Published results (the protocol's paper_results), same layout"}
    width = max(22, *(len(n) + 2 for n in names))
    lines: list[str] = []
    for key in ("top1", "top3", "paper"):
        if not tables[key]:
            continue
        if lines:
            lines.append("")
        lines.append(titles[key] if not markdown else f"**{titles[key]}**")
        if markdown:
            lines += ["", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
            lines += ["| " + " | ".join(r) + " |" for r in tables[key]]
        else:
            lines.append(f"{header[0]:<12}{header[1]:>8}  " + "".join(f"{n:>{width}}" for n in names))
            lines += [f"{r[0]:<12}{r[1]:>8}  " + "".join(f"{c:>{width}}" for c in r[2:])
                      for r in tables[key]]
    for pr in results:
        if pr.skipped:
            lines.append(f"note: {pr.protocol.name}: {len(pr.skipped)} target(s) had no candidate "
                         f"and were skipped (e.g. {pr.skipped[0]})")
    return "\n".join(lines)
