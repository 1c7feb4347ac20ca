"""Visual explanations of a retrieval, in the manner of the paper's Figures 3-5.

For the retrieved case (or a named one) and each strategy, PNG figures drawn with OpenCV from the
very representations the retrieval scored (nothing is re-extracted, so an explanation can never
disagree with a score):

- sift-matching: target S_i beside case d_i and S_f beside d_f, matched features joined (Fig. 3e);
- sift-transformation: each demonstration's S_i with its feature transformations as arrows to
  their S_f positions (Fig. 3b/c);
- fractal: at one level, source block -> destination block correspondences as arrows over S_i,
  coloured by transform, target and case side by side (Fig. 3d);
- a bar chart of every strategy's normalised score for the top candidates, plus the
  meta-selector's signals and weights when a selector is configured;
- index.html laying them out with the numbers.
"""

from __future__ import annotations

import html
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import cv2
import numpy as np

from cbr.case import Case, Demonstration, to_working_size
from cbr.fusion import normalise
from cbr.plots import PALETTE, bar_chart, text

TRANSFORM_COLOURS = [(200, 200, 200), (40, 39, 214), (14, 127, 255), (0, 200, 255),
                     (180, 119, 31), (44, 160, 44), (189, 103, 148), (75, 86, 140)]


@dataclass
class Figure:
    name: str          # file name
    caption: str
    counts: dict[str, int] = field(default_factory=dict)   # what was drawn, for checking


def _bgr(img: np.ndarray, size=(300, 180)) -> np.ndarray:
    img = to_working_size(img, size)
    return cv2.cvtColor(img, cv2.COLOR_GRAY2BGR) if img.ndim == 2 else img.copy()


def _banner(img: np.ndarray, s: str) -> np.ndarray:
    out = np.full((img.shape[0] + 22, img.shape[1], 3), 255, np.uint8)
    out[22:] = img
    text(out, s, (6, 16), 0.45)
    return out


def _notice(img: np.ndarray, s: str) -> None:
    cv2.rectangle(img, (0, img.shape[0] // 2 - 16), (img.shape[1], img.shape[0] // 2 + 10), (255, 255, 255), -1)
    text(img, s, (img.shape[1] // 2, img.shape[0] // 2), 0.5, (0, 0, 200), anchor="centre")


def draw_matches(a: np.ndarray, b: np.ndarray, pa: np.ndarray, pb: np.ndarray,
                 title: str, empty_note: str | None = None) -> np.ndarray:
    """Two images side by side, matched points joined by lines."""
    h, w = a.shape[:2]
    canvas = np.hstack([a, np.full((h, 6, 3), 255, np.uint8), b])
    for k, (p, q) in enumerate(zip(pa, pb)):
        colour = PALETTE[k % len(PALETTE)]
        p1 = (int(round(p[0])), int(round(p[1])))
        p2 = (int(round(q[0])) + w + 6, int(round(q[1])))
        cv2.circle(canvas, p1, 3, colour, 1, cv2.LINE_AA)
        cv2.circle(canvas, p2, 3, colour, 1, cv2.LINE_AA)
        cv2.line(canvas, p1, p2, colour, 1, cv2.LINE_AA)
    if empty_note:
        _notice(canvas, empty_note)
    return _banner(canvas, title)


def draw_arrows(img: np.ndarray, src: np.ndarray, dst: np.ndarray, colours: Sequence[tuple],
                title: str, empty_note: str | None = None, scale: float = 1.0) -> np.ndarray:
    canvas = img.copy()
    for p, q, c in zip(src, dst, colours):
        p1 = (int(round(p[0] * scale)), int(round(p[1] * scale)))
        p2 = (int(round(q[0] * scale)), int(round(q[1] * scale)))
        if p1 == p2:
            cv2.circle(canvas, p1, 2, c, -1, cv2.LINE_AA)
        else:
            cv2.arrowedLine(canvas, p1, p2, c, 1, cv2.LINE_AA, tipLength=0.15)
    if empty_note:
        _notice(canvas, empty_note)
    return _banner(canvas, title)


def _side_by_side(left: np.ndarray, right: np.ndarray) -> np.ndarray:
    h = max(left.shape[0], right.shape[0])
    pad = lambda im: np.vstack([im, np.full((h - im.shape[0], im.shape[1], 3), 255, np.uint8)])  # noqa: E731
    return np.hstack([pad(left), np.full((h, 10, 3), 255, np.uint8), pad(right)])


# -- per-strategy drawers ----------------------------------------------------------------------
def figures_sift_matching(strategy, t_rep, c_rep, target: Demonstration, case: Case) -> list[tuple]:
    from strategies.sift import SiftFeatures

    out = []
    size = tuple(int(v) for v in strategy.working_size)
    for state, tsrc, csrc in (("initial", target.initial, case.initial), ("final", target.final, case.final)):
        ft = SiftFeatures(t_rep[f"{state}/points"], t_rep[f"{state}/descriptors"])
        fc = SiftFeatures(c_rep[f"{state}/points"], c_rep[f"{state}/descriptors"])
        qi, bj = strategy.match(ft, fc)
        note = None
        if len(ft) == 0 or len(fc) == 0:
            note = f"no SIFT features in the {'target' if len(ft) == 0 else 'case'} {state} image"
        img = draw_matches(_bgr(tsrc.image, size), _bgr(csrc.image, size), ft.points[qi], fc.points[bj],
                           f"sift-matching ({strategy.matcher}), {state}: {len(qi)} matched features "
                           f"(target {len(ft)}, case {len(fc)})", note)
        out.append((f"sift-matching-{state}.png", img,
                    f"Target {state} state (left) and case {case.id} (right): {len(qi)} shared features.",
                    {"matches": int(len(qi))}))
    return out


def figures_sift_transformation(strategy, t_rep, c_rep, target: Demonstration, case: Case,
                                level: int = 0) -> list[tuple]:
    size = tuple(int(v) for v in strategy.working_size)
    panels, counts = [], {}
    for who, rep, demo in (("target", t_rep, target), (f"case {case.id}", c_rep, case)):
        src, dst = rep[f"L{level}/src"], rep[f"L{level}/dst"]
        n_i, n_f = (int(v) for v in rep[f"L{level}/features"])
        note = None if len(src) else (f"no SIFT features in S_{'i' if n_i == 0 else 'f'}" if min(n_i, n_f) == 0
                                      else "no transformation survived matching")
        colours = [PALETTE[k % len(PALETTE)] for k in range(len(src))]
        panels.append(draw_arrows(_bgr(demo.initial.image, size), src, dst, colours,
                                  f"{who}: {len(src)} transformations", note))
        counts["target_arrows" if who == "target" else "case_arrows"] = int(len(src))
    return [("sift-transformation.png", _side_by_side(*panels),
             f"Feature transformations S_i -> S_f at blur level {level} (kernel {2 ** level} px), "
             "target left, case right.", counts)]


def figures_fractal(strategy, t_rep, c_rep, target: Demonstration, case: Case,
                    level: int | None = None) -> list[tuple]:
    sizes = strategy.sizes()
    level = min(1, len(sizes) - 1) if level is None else level   # 30 px blocks: readable arrows
    b = sizes[level]
    size = tuple(int(v) for v in strategy.working_size)
    panels, counts = [], {}
    for who, rep, demo in (("target", t_rep, target), (f"case {case.id}", c_rep, case)):
        codes = rep[f"L{level}/codes"]
        src, dst = codes[:, 0:2] + b / 2, codes[:, 2:4] + b / 2
        colours = [TRANSFORM_COLOURS[int(k)] for k in codes[:, 4]]
        moved = int(np.sum(np.any(codes[:, 0:2] != codes[:, 2:4], axis=1)))
        panels.append(draw_arrows(_bgr(demo.initial.image, size), src, dst, colours,
                                  f"{who}: {moved} of {len(codes)} codes move"))
        counts["target_codes" if who == "target" else "case_codes"] = int(len(codes))
    legend = np.full((22, 300 * 2 + 10, 3), 255, np.uint8)
    from strategies.fractal import TRANSFORM_NAMES
    x = 6
    for k, name in enumerate(TRANSFORM_NAMES):
        cv2.rectangle(legend, (x, 6), (x + 10, 16), TRANSFORM_COLOURS[k], -1)
        text(legend, name, (x + 13, 16), 0.35)
        x += 24 + cv2.getTextSize(name, cv2.FONT_HERSHEY_SIMPLEX, 0.35, 1)[0][0]
    fig = np.vstack([_side_by_side(*panels), legend])
    return [("fractal.png", fig, f"Fractal codes at level {level} (block {b} px): arrows from each source "
             "block of S_i to its best block of S_f, coloured by transform (legend); dots stay put.", counts)]


THUMBNAILS = {"fractal": "fractal.png", "sift-transformation": "sift-transformation.png",
              "sift-matching": "sift-matching-initial.png"}
DRAWERS = {"sift-matching": figures_sift_matching, "sift-transformation": figures_sift_transformation,
           "fractal": figures_fractal}


# -- the explanation ---------------------------------------------------------------------------
def explain(memory, target: Demonstration, retrieval, out: Path, case_id: str | None = None) -> list[Figure]:
    """Write figures and index.html for one retrieval into ``out``; returns the figures."""
    out.mkdir(parents=True, exist_ok=True)
    case = memory.case(case_id) if case_id else retrieval.best.case
    figures: list[Figure] = []
    notes: list[str] = []
    for name, strategy in memory.strategies.items():
        t_rep = retrieval.target_representations.get(name) or memory.encode(target, name)
        c_rep = memory.representations(name)[memory.index_of(case.id)]
        drawer = getattr(strategy, "explain_figures", None) or DRAWERS.get(name)
        if hasattr(strategy, "diagnose"):
            notes += strategy.diagnose(t_rep)
        if drawer is None:
            continue
        for fname, img, caption, counts in drawer(strategy, t_rep, c_rep, target, case):
            cv2.imwrite(str(out / fname), img)
            figures.append(Figure(fname, caption, counts))
    # scores of the top candidates, each strategy normalised over the retrieval's candidates
    cands = retrieval.candidates
    names = list(memory.strategies)
    raw = np.array([[c.scores[n] for n in names] for c in cands]) if cands else np.zeros((0, len(names)))
    norm = np.stack([normalise(raw[:, j], "minmax") for j in range(len(names))], axis=1) if len(cands) else raw
    chart = bar_chart("Scores of the top candidates (min-max over them, per strategy)",
                      [f"{c.rank}. {c.case.label}" for c in cands], names, norm, percent=False)
    cv2.imwrite(str(out / "scores.png"), chart)
    figures.append(Figure("scores.png", "Each strategy's score for the top candidates.", {}))
    if retrieval.signals:
        weights = retrieval.weights or {}
        wimg = bar_chart("Meta-selector: strategy weights for this target", ["weights"], list(weights),
                         np.array([[weights[n] for n in weights]]), vmax=max(1.0, max(weights.values(), default=1)),
                         percent=False, width=600, height=300)
        cv2.imwrite(str(out / "weights.png"), wimg)
        figures.append(Figure("weights.png", "Strategy weights the meta-selector gave this target.", {}))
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


def explain_cli(args, target: Demonstration) -> int:
    from cbr.memory import CaseMemory

    memory = CaseMemory.open(args.library, config=args.config)
    retrieval = memory.retrieve(target, k=5)
    figures = explain(memory, target, retrieval, Path(args.out), args.case)
    print(f"wrote {len(figures)} figures and {Path(args.out) / 'index.html'}")
    return 0


def failure_galleries(results: Sequence, memory, out: Path, per_strategy: int = 8) -> list[tuple[str, str]]:
    """For each protocol and strategy, explain up to ``per_strategy`` wrong retrievals; a gallery page
    links them. Returns (title, href) pairs."""
    from cbr.memory import Candidate, Retrieval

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
                explain(memory, target, ret, out / sub)
                items.append((target, case, sub))
            page = [f"<h1>{html.escape(r.strategy)}: wrong retrievals under {html.escape(pr.protocol.name)}</h1>",
                    f"<p>{len([o for o in r.outcomes if not o.correct])} of {len(r.outcomes)} targets wrong; "
                    f"the first {len(items)} explained.</p>"]
            for target, case, sub in items:
                thumb = f"{sub}/{THUMBNAILS.get(r.strategy, 'scores.png')}"
                if not (out / thumb).exists():
                    thumb = f"{sub}/scores.png"
                page.append(f'<p><a href="{html.escape(sub)}/index.html">{html.escape(target.id)} '
                            f"({html.escape(target.label)}) retrieved {html.escape(case.id)} "
                            f'({html.escape(case.label)})<br><img src="{html.escape(thumb)}" width=480></a></p>')
            (out / f"{slug}.html").write_text("<!doctype html><meta charset=utf-8>" + "\n".join(page), encoding="utf-8")
            links.append((f"{pr.protocol.name} / {r.strategy}: {len(wrong)} failures explained", f"{slug}.html"))
    return links
