"""Visual explanations of a retrieval, in the manner of the paper's Figures 3-5.

For the retrieved case (or a named one), each strategy draws its own figures (``explain`` of
cbr/protocols.py) from the very representations the retrieval scored (nothing is re-extracted,
so an explanation can never disagree with a score); this module adds what decided: for the top
candidates, each strategy's part of the overall score (its weight times its normalised score,
``cbr.fusion.contributions``, whose sum is the score the retrieval ranked by), a plain sentence
per figure and for the whole saying why the case ranked where it did (what matched, how much,
against the runner-up: ``why_strategy``, ``why_overall``), and an index.html laying them out with
the numbers. ``failure_galleries`` explains an evaluation's wrong
retrievals, each against the protocol's own candidates.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Sequence

import cv2
import numpy as np

from cbr.case import Case, Demonstration
from cbr.evaluation import ENSEMBLE
from cbr.fusion import contributions, fuse, weights_used
from cbr.protocols import Figure
from cbr.strategies.figures import paragraph
from cbr.visualisation._optional import templates
from cbr.visualisation.charts import contributions_chart

CONTRIBUTIONS = "contributions.png"


@dataclass
class ScoreParts:
    """What decided a retrieval: for some candidates (best first), each strategy's part of the
    overall score; ``ranks`` are overall ranks among all ``n_candidates``."""

    ids: list[str]
    labels: list[str]
    ranks: list[int]
    names: list[str]
    parts: np.ndarray            # (len(ids), len(names))
    raw: np.ndarray              # the strategies' raw scores, same shape
    weights: dict[str, float]
    n_candidates: int

    @property
    def totals(self) -> np.ndarray:
        return self.parts.sum(axis=1)


def score_parts(memory, retrieval, case: Case | None = None,
                candidates: Sequence[int] | None = None) -> ScoreParts:
    """Each strategy's part of the overall score of the retrieval's candidates (and of ``case``
    when it is not among them), over the candidate set the retrieval ranked: every case of the
    memory, or the case indices ``candidates``."""
    names = list(memory.strategies)
    idx = np.arange(len(memory)) if candidates is None else np.asarray(candidates, dtype=np.int64)
    reps = {n: retrieval.target_representations.get(n) or memory.encode(retrieval.target, n)
            for n in names}
    raw = {n: memory.similarity(n, reps[n])[idx] for n in names}
    spec = memory.config.combine
    parts = contributions(raw, spec, retrieval.weights)
    total = fuse(raw, spec, retrieval.weights)
    order = np.lexsort((idx, -total))              # as CaseMemory.retrieve ranks: ties by library order
    rank_of = np.empty(len(idx), dtype=np.int64)
    rank_of[order] = np.arange(1, len(idx) + 1)
    where = {int(i): p for p, i in enumerate(idx)}
    shown = [where[memory.index_of(c.case.id)] for c in retrieval.candidates]
    extra = where.get(memory.index_of(case.id)) if case is not None else None
    if extra is not None and extra not in shown:
        shown.append(extra)
    rows = np.array(shown, dtype=np.int64)
    cases = [memory.cases[int(i)] for i in idx[rows]]
    return ScoreParts([c.id for c in cases], [c.label for c in cases], rank_of[rows].tolist(), names,
                      np.stack([parts[n] for n in names], axis=1)[rows],
                      np.stack([raw[n] for n in names], axis=1)[rows],
                      weights_used(names, spec, retrieval.weights), len(idx))


def _how(spec, n: int) -> str:
    if spec.method == "single":
        return f"the raw score of {spec.strategy or 'the single strategy'}"
    if spec.method == "rrf":
        return f"weight / ({spec.rrf_k:g} + rank) over the {n} candidates (reciprocal-rank fusion)"
    return f"weight x {spec.normalise}-normalised score over the {n} candidates"


def contributions_figure(memory, sp: ScoreParts, case: Case) -> Figure:
    spec = memory.config.combine
    rows = [f"{r}. {i} ({lab})" for r, i, lab in zip(sp.ranks, sp.ids, sp.labels)]
    image = contributions_chart("What decided: each strategy's part of the overall score", rows,
                                sp.names, sp.parts, [sp.weights[n] for n in sp.names],
                                f"part of the overall score: {_how(spec, sp.n_candidates)}",
                                highlight=sp.ids.index(case.id) if case.id in sp.ids else None)
    return Figure(CONTRIBUTIONS, image,
                  f"What decided: for the top candidates (and the explained case, in bold), each "
                  f"strategy's part of the overall score, {_how(spec, sp.n_candidates)}; "
                  "the bar ends at the overall score the retrieval ranked by.",
                  {"candidates": len(sp.ids)})


def ordinal(n: int) -> str:
    return f"{n}{'th' if 10 <= n % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th')}"


def _rival(order: np.ndarray, pos: int) -> tuple[int, int]:
    """(rank of candidate ``pos`` in ``order``, the position it is compared with: the runner-up
    when it ranks first, else the first)."""
    rank = int(np.nonzero(order == pos)[0][0]) + 1
    if len(order) < 2:
        return rank, pos
    return rank, int(order[1] if rank == 1 else order[0])


def why_strategy(memory, name: str, t_rep, case: Case, candidates: Sequence[int] | None = None) -> str:
    """One plain sentence: where strategy ``name`` ranked ``case`` among the candidates (all cases,
    or the indices ``candidates``), against its runner-up (or its first), and what of the target
    each of the two matched (the strategy's ``explain_summary``, when it has one)."""
    idx = np.arange(len(memory)) if candidates is None else np.asarray(candidates, dtype=np.int64)
    raw = memory.similarity(name, t_rep)[idx]
    order = np.lexsort((idx, -raw))                  # ties by library order, as retrieval ranks
    pos = int(np.nonzero(idx == memory.index_of(case.id))[0][0])
    rank, other_pos = _rival(order, pos)
    other = memory.cases[int(idx[other_pos])]
    head = f"{name} ranked {case.id} {ordinal(rank)} of {len(idx)} with {raw[pos]:.4g}"
    if other_pos == pos:
        return head + "."
    head += (f"; the runner-up {other.id} ({other.label}) scored {raw[other_pos]:.4g}" if rank == 1 else
             f"; its first, {other.id} ({other.label}), scored {raw[other_pos]:.4g}")
    summary = getattr(memory.strategies[name], "explain_summary", None)
    if summary is None:
        return head + "."
    mine = summary(t_rep, memory.encode(case, name))
    theirs = summary(t_rep, memory.encode(other, name))
    return f"{head}. Against {case.id}: {mine}; against {other.id}: {theirs}."


def why_overall(sp: "ScoreParts", case: Case) -> str:
    """One plain sentence: where ``case`` ranked overall, against the runner-up (or the first),
    and which strategies' parts made the difference."""
    if case.id not in sp.ids:
        return f"{case.id} is not among the candidates."
    e = sp.ids.index(case.id)
    ranks = np.asarray(sp.ranks)
    rank = int(ranks[e])
    others = [k for k in range(len(sp.ids)) if k != e]
    head = f"{case.id} ({case.label}) ranked {ordinal(rank)} of {sp.n_candidates} overall with {sp.totals[e]:.3f}"
    if not others:
        return head + "."
    o = min(others, key=lambda k: ranks[k]) if rank != 1 else \
        min(others, key=lambda k: abs(int(ranks[k]) - 2))
    role = "the runner-up" if rank == 1 else "the first"
    diff = sp.parts[e] - sp.parts[o]
    up = [j for j in np.argsort(-diff) if diff[j] > 5e-4][:2]
    down = [j for j in np.argsort(diff) if diff[j] < -5e-4][:2]
    parts = []
    if up:
        parts.append("it gained most on " + " and ".join(f"{sp.names[j]} (+{diff[j]:.3f})" for j in up))
    if down:
        parts.append(("and " if up else "it ") + "lost most on " + " and ".join(f"{sp.names[j]} ({diff[j]:.3f})" for j in down))
    top = max(sp.names, key=lambda n: sp.weights[n])
    return (f"{head}; {role}, {sp.ids[o]} ({sp.labels[o]}), {sp.totals[o]:.3f}"
            + (f": {', '.join(parts)}" if parts else "") + f". The largest weight was {top}'s "
            f"({sp.weights[top]:.3g}).")


@dataclass
class Explanation:
    case: Case
    strategy_figures: dict[str, list[Figure]]
    contributions: Figure
    parts: ScoreParts
    why: str = ""                            # the sentence for the whole retrieval
    why_by_strategy: dict[str, str] | None = None

    @property
    def figures(self) -> list[Figure]:
        return [f for figs in self.strategy_figures.values() for f in figs] + [self.contributions]


def write_png(path: Path, image: np.ndarray) -> None:
    """``image`` as a PNG of 5 bits per channel: a figure of photographs is a fifth of the size
    and looks the same. zlib level 1, not 9: 9 is forty times slower (0.74 s a figure, which made
    a report's failure galleries of hundreds of figures take minutes) for a quarter less."""
    coarse = np.where(image >= 0xF8, np.uint8(255), image & np.uint8(0xF8))    # white stays white
    cv2.imwrite(str(path), coarse, [cv2.IMWRITE_PNG_COMPRESSION, 1])


def _with_sentence(fig: Figure, sentence: str) -> Figure:
    """``fig`` with ``sentence`` above its image and first in its caption."""
    return replace(fig, image=paragraph(fig.image, sentence), caption=f"{sentence} {fig.caption}")


def describe(demo: Demonstration) -> str:
    return f"{demo.id} ({demo.label})" if isinstance(demo, Case) else "the target"


def explain_retrieval(memory, target: Demonstration, retrieval, out: Path, case_id: str | None = None,
                      candidates: Sequence[int] | None = None, ranked_by: str | None = None) -> Explanation:
    """Write every strategy's figures, the contributions chart and index.html into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    case = memory.case(case_id) if case_id else retrieval.best.case
    by_strategy: dict[str, list[Figure]] = {}
    notes: list[str] = []
    sentences: dict[str, str] = {}
    for name, strategy in memory.strategies.items():
        t_rep = retrieval.target_representations.get(name) or memory.encode(target, name)
        memory.index_of(case.id)                                # a case of this memory
        c_rep = memory.encode(case, name)                       # its representation alone
        notes += strategy.diagnose(t_rep)
        sentences[name] = why_strategy(memory, name, t_rep, case, candidates)
        by_strategy[name] = [_with_sentence(f, sentences[name]) for f in strategy.explain(t_rep, c_rep, target, case)]
    sp = score_parts(memory, retrieval, case, candidates)
    overall = why_overall(sp, case)
    result = Explanation(case, by_strategy, _with_sentence(contributions_figure(memory, sp, case), overall),
                         sp, overall, sentences)
    for fig in result.figures:
        write_png(out / fig.name, fig.image)
    who = f"Target {target.id} ({target.label})" if isinstance(target, Case) else "The target"
    what = f"{case.id} ({case.label})"
    heading = (f"{who}: {ranked_by} retrieved {what}" if ranked_by else
               f"{who}: retrieved {what}" if case_id is None else f"{who} against {what}")
    rows = [{"rank": r, "id": i, "label": lab, "overall": float(tot),
             "raw": [float(v) for v in raw], "parts": [float(v) for v in part], "explained": i == case.id}
            for r, i, lab, tot, raw, part in zip(sp.ranks, sp.ids, sp.labels, sp.totals, sp.raw, sp.parts)]
    page = templates().get_template("explanation.html.j2").render(
        heading=heading, target=describe(target), case=case, names=sp.names, weights=sp.weights, rows=rows,
        n_candidates=sp.n_candidates, how_parts=_how(memory.config.combine, sp.n_candidates),
        signals=retrieval.signals, notes=notes, figures=result.figures, why=overall,
        why_by_strategy=sentences)
    (out / "index.html").write_text(page, encoding="utf-8")
    return result


def explain(memory, target: Demonstration, retrieval, out: Path, case_id: str | None = None) -> list[Figure]:
    """Write figures and index.html for one retrieval into ``out``; returns the figures."""
    return explain_retrieval(memory, target, retrieval, out, case_id).figures


def protocol_retrieval(memory, target: int, candidates: np.ndarray, weights: dict[str, float] | None,
                       k: int = 5):
    """The retrieval of case ``target`` among the case indices ``candidates`` (a protocol's
    library for it), combined with ``weights`` (the evaluation's, when it recorded them; else
    the memory's own selector or config)."""
    from cbr.memory import Candidate, Retrieval  # noqa: PLC0415 - the core's result types

    names = list(memory.strategies)
    case = memory.cases[target]
    reps = {n: memory.representations(n)[target] for n in names}
    sub = {n: memory.similarity(n, reps[n])[candidates] for n in names}
    signals: dict[str, float] = {}
    if weights is None:
        weights, signals = memory.retriever.weights_for(case, sub, candidates)
    fused = fuse(sub, memory.config.combine, weights)
    order = np.lexsort((candidates, -fused))[:k]
    cands = [Candidate(memory.cases[int(candidates[j])], float(fused[j]),
                       {n: float(s[j]) for n, s in sub.items()}, r + 1) for r, j in enumerate(order)]
    best = {n: memory.cases[int(candidates[int(np.argmax(s))])].id for n, s in sub.items()}
    return Retrieval(case, cands, best, weights or dict(memory.config.combine.weights), reps, signals)


def _slug(s: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in s)


def failure_galleries(results: Sequence, memory, out: Path, per_strategy: int = 8) -> list[dict[str, Any]]:
    """For each protocol and strategy (and the memory's ensemble, not the oracle), explain up to
    ``per_strategy`` wrong retrievals against the protocol's candidates for that target; a page
    per gallery shows, per failure, the target, what it retrieved, the strategy's score for it
    and the strategy's own figure. Returns one link (title, href, counts) per gallery."""
    links = []
    cases = memory.cases
    for pr in results:
        targets = pr.protocol.target_indices(cases)
        mask = pr.protocol.candidate_mask(cases, targets)
        row_of = {int(t): r for r, t in enumerate(targets)}
        recorded = {o.target: o.weights for r in pr.results if r.strategy == ENSEMBLE for o in r.outcomes}
        for r in pr.results:
            if r.kind == "oracle" or (r.kind == "ensemble" and r.strategy != ENSEMBLE):
                continue   # the oracle retrieves nothing; another config's ensemble is not this memory's
            wrong_all = [o for o in r.outcomes if not o.correct]
            if not wrong_all:
                continue
            slug = f"failures-{_slug(pr.protocol.name)}-{_slug(r.strategy)}"
            items = []
            for o in wrong_all[:per_strategy]:
                t = memory.index_of(o.target)
                cand = np.nonzero(mask[row_of[t]])[0]
                weights = recorded.get(o.target)       # the weights the evaluation's ensemble used
                retrieval = protocol_retrieval(memory, t, cand, weights)
                sub = f"{slug}/{_slug(o.target)}"
                ex = explain_retrieval(memory, cases[t], retrieval, out / sub, case_id=o.retrieved,
                                       candidates=cand, ranked_by=r.strategy)
                own = ex.strategy_figures.get(r.strategy) or [ex.contributions]
                items.append({"target": o.target, "target_label": o.true_label, "retrieved": o.retrieved,
                              "retrieved_label": o.retrieved_label, "score": o.score,
                              "first_correct": o.first_correct_rank, "href": f"{sub}/index.html",
                              "thumb": f"{sub}/{own[0].name}", "caption": own[0].caption})
            page = templates().get_template("gallery.html.j2").render(
                strategy=r.strategy, kind=r.kind, protocol=pr.protocol.name, library=pr.library,
                wrong=len(wrong_all), total=len(r.outcomes), items=items)
            (out / f"{slug}.html").write_text(page, encoding="utf-8")
            links.append({"title": f"{pr.protocol.name} / {r.strategy}", "href": f"{slug}.html",
                          "wrong": len(wrong_all), "total": len(r.outcomes), "shown": len(items)})
    return links
