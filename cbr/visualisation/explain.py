"""Visual explanations of a retrieval, in the manner of the paper's Figures 3-5.

For the retrieved case (or a named one), each strategy draws its own figures (``explain`` of
cbr/protocols.py) from the very representations the retrieval scored (nothing is re-extracted,
so an explanation can never disagree with a score); this module adds a chart of every strategy's
normalised score for the top candidates, the selector's weights when one is configured, and an
index.html laying them out with the numbers.
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import Sequence

import cv2
import numpy as np

from cbr.case import Case, Demonstration
from cbr.fusion import normalise
from cbr.protocols import Figure
from cbr.visualisation.plots import bar_chart


# -- the explanation ---------------------------------------------------------------------------
def explain(memory, target: Demonstration, retrieval, out: Path, case_id: str | None = None) -> list[Figure]:
    """Write figures and index.html for one retrieval into ``out``; returns the figures."""
    out.mkdir(parents=True, exist_ok=True)
    case = memory.case(case_id) if case_id else retrieval.best.case
    figures: list[Figure] = []
    notes: list[str] = []
    for name, strategy in memory.strategies.items():
        t_rep = retrieval.target_representations.get(name) or memory.encode(target, name)
        memory.index_of(case.id)                                # a case of this memory
        c_rep = memory.encode(case, name)                       # its representation alone
        notes += strategy.diagnose(t_rep)
        for fig in strategy.explain(t_rep, c_rep, target, case):
            cv2.imwrite(str(out / fig.name), fig.image)
            figures.append(fig)
    # scores of the top candidates, each strategy normalised over the retrieval's candidates
    cands = retrieval.candidates
    names = list(memory.strategies)
    raw = np.array([[c.scores[n] for n in names] for c in cands]) if cands else np.zeros((0, len(names)))
    norm = np.stack([normalise(raw[:, j], "minmax") for j in range(len(names))], axis=1) if len(cands) else raw
    chart = bar_chart("Scores of the top candidates (min-max over them, per strategy)",
                      [f"{c.rank}. {c.case.label}" for c in cands], names, norm, percent=False)
    cv2.imwrite(str(out / "scores.png"), chart)
    figures.append(Figure("scores.png", chart, "Each strategy's score for the top candidates."))
    if retrieval.signals:
        weights = retrieval.weights or {}
        wimg = bar_chart("Meta-selector: strategy weights for this target", ["weights"], list(weights),
                         np.array([[weights[n] for n in weights]]), vmax=max(1.0, max(weights.values(), default=1)),
                         percent=False, width=600, height=300)
        cv2.imwrite(str(out / "weights.png"), wimg)
        figures.append(Figure("weights.png", wimg, "Strategy weights the meta-selector gave this target."))
    _write_index(out, case, retrieval, figures, notes)
    return figures


def _write_index(out: Path, case: Case, retrieval, figures: list[Figure], notes: list[str]) -> None:
    rows = "".join(
        f"<tr><td>{c.rank}</td><td>{html.escape(c.case.id)}</td><td>{html.escape(c.case.label)}</td>"
        f"<td>{c.score:.3f}</td>" + "".join(f"<td>{v:.3f}</td>" for v in c.scores.values()) + "</tr>"
        for c in retrieval.candidates)
    head = "".join(f"<th>{html.escape(n)}</th>" for n in (retrieval.candidates[0].scores if retrieval.candidates else {}))
    sig = "".join(f"<tr><td>{html.escape(k)}</td><td>{v:.3f}</td></tr>" for k, v in retrieval.signals.items())
    parts = [f"<h1>Why {html.escape(case.id)} ({html.escape(case.label)})</h1>",
             "<table border=1 cellpadding=3><tr><th>rank</th><th>case</th><th>label</th><th>overall</th>"
             f"{head}</tr>{rows}</table>"]
    if notes:
        parts.append("<h2>Diagnostics</h2><ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>")
    if sig:
        parts.append(f"<h2>Signals</h2><table border=1 cellpadding=3>{sig}</table>")
    for f in figures:
        parts.append(f'<figure><img src="{html.escape(f.name)}" alt="{html.escape(f.name)}">'
                     f"<figcaption>{html.escape(f.caption)}</figcaption></figure>")
    (out / "index.html").write_text("<!doctype html><meta charset=utf-8><title>visual-cbr explanation</title>"
                                    "<style>body{font-family:sans-serif} figure{margin:12px 0}</style>"
                                    + "\n".join(parts), encoding="utf-8")


def failure_galleries(results: Sequence, memory, out: Path, per_strategy: int = 8) -> list[tuple[str, str]]:
    """For each protocol and strategy, explain up to ``per_strategy`` wrong retrievals; a gallery page
    links them. Returns (title, href) pairs."""
    from cbr.memory import Candidate, Retrieval  # noqa: PLC0415 - the core, imported late

    links = []
    for pr in results:
        for r in pr.results:
            wrong = [o for o in r.outcomes if not o.correct][:per_strategy]
            if not wrong:
                continue
            slug = f"failures-{pr.protocol.name}-{r.strategy}"
            items = []
            for o in wrong:
                target = memory.case(o.target)
                case = memory.case(o.retrieved)
                reps = {n: memory.representations(n)[memory.index_of(target.id)] for n in memory.strategies}
                i = memory.index_of(case.id)
                scores = {n: float(memory.similarity(n, reps[n])[i]) for n in memory.strategies}
                ret = Retrieval(target, [Candidate(case, scores.get(r.strategy, 0.0), scores, 1)],
                                {}, {}, reps)
                sub = f"{slug}/{target.id.replace('/', '_')}"
                figs = explain(memory, target, ret, out / sub)
                own = [f.name for f in figs if f.name.startswith(r.strategy)]  # its own figure
                items.append((target, case, sub, f"{sub}/{own[0] if own else 'scores.png'}"))
            page = [f"<h1>{html.escape(r.strategy)}: wrong retrievals under {html.escape(pr.protocol.name)}</h1>",
                    f"<p>{len([o for o in r.outcomes if not o.correct])} of {len(r.outcomes)} targets wrong; "
                    f"the first {len(items)} explained.</p>"]
            for target, case, sub, thumb in items:
                page.append(f'<p><a href="{html.escape(sub)}/index.html">{html.escape(target.id)} '
                            f"({html.escape(target.label)}) retrieved {html.escape(case.id)} "
                            f'({html.escape(case.label)})<br><img src="{html.escape(thumb)}" width=480></a></p>')
            (out / f"{slug}.html").write_text("<!doctype html><meta charset=utf-8>" + "\n".join(page), encoding="utf-8")
            links.append((f"{pr.protocol.name} / {r.strategy}: {len(wrong)} failures explained", f"{slug}.html"))
    return links
