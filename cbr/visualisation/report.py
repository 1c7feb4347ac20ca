"""The evaluation report: PNG plots and an index.html that lays them out with the numbers."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Sequence

import cv2
import numpy as np

from cbr.visualisation.plots import bar_chart, confusion_image


def _slug(s: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in s)


def write_report(results: Sequence, memory, out: Path, galleries: bool = True) -> Path:
    """Write accuracy and confusion plots (and, per strategy, a gallery of explained failures)."""
    out.mkdir(parents=True, exist_ok=True)
    names = [r.strategy for r in results[0].results] if results else []
    protos = [pr.protocol.name for pr in results]
    acc = np.array([[r.summary()["accuracy"] for r in pr.results] for pr in results])
    ci = np.array([[r.summary()["wilson95"] for r in pr.results] for pr in results])
    cv2.imwrite(str(out / "accuracy.png"),
                bar_chart(f"Top-1 accuracy on {memory.name} (Wilson 95 % intervals)", protos, names, acc, ci))
    parts = [f"<h1>Evaluation of {html.escape(memory.name)}</h1>",
             f"<p>{len(memory)} cases; config {html.escape(str(memory.config.source))}</p>",
             '<img src="accuracy.png" alt="accuracy per strategy and protocol">',
             "<h2>Table</h2><table border=1 cellpadding=4><tr><th>protocol</th><th>targets</th>" +
             "".join(f"<th>{html.escape(n)}</th>" for n in names) + "</tr>"]
    for pr in results:
        cells = []
        for r in pr.results:
            s = r.summary()
            cells.append(f"<td>{100 * s['accuracy']:.1f}% [{100 * s['wilson95'][0]:.0f}-"
                         f"{100 * s['wilson95'][1]:.0f}]<br>top-3 {100 * s['top3']:.1f}%, "
                         f"MRR {s['mrr']:.3f}</td>")
        n = pr.results[0].summary()["targets"] if pr.results else 0
        parts.append(f"<tr><td>{html.escape(pr.protocol.name)}</td><td>{n}</td>{''.join(cells)}</tr>")
    parts.append("</table>")
    for pr in results:
        parts.append(f"<h2>{html.escape(pr.protocol.name)}: confusion matrices</h2>"
                     f"<p>{html.escape(pr.protocol.description)}</p>")
        for r in pr.results:
            s = r.summary()
            labels = sorted({o.true_label for o in r.outcomes} | {o.retrieved_label for o in r.outcomes})
            m = np.array([[s["confusion"].get(t, {}).get(p, 0) for p in labels] for t in labels])
            fname = f"confusion-{_slug(pr.protocol.name)}-{_slug(r.strategy)}.png"
            cv2.imwrite(str(out / fname), confusion_image(f"{pr.protocol.name}: {r.strategy}", labels, m))
            parts.append(f'<img src="{fname}" alt="{html.escape(fname)}">')
    if galleries:
        from cbr.visualisation.explain import failure_galleries

        links = failure_galleries(results, memory, out)
        if links:
            parts.append("<h2>Failures, explained</h2><ul>" + "".join(
                f'<li><a href="{html.escape(href)}">{html.escape(title)}</a></li>' for title, href in links) + "</ul>")
    index = out / "index.html"
    index.write_text("<!doctype html><meta charset=utf-8><title>visual-cbr evaluation</title>"
                     "<style>body{font-family:sans-serif;max-width:1100px;margin:auto} img{margin:4px}"
                     "</style>" + "\n".join(parts), encoding="utf-8")
    return index
