"""The evaluation report: PNG charts and an index.html that lays them out with the numbers.

The report is written whole or not at all: everything goes into a temporary folder beside the
destination, which is moved into place (index.html last) only once every file is written. A
protocol without targets shows "n/a" in the table and is left out of the charts.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Sequence

import cv2
import numpy as np

from cbr.errors import InputError
from cbr.evaluation.tables import rows
from cbr.visualisation._optional import templates
from cbr.visualisation.charts import accuracy_chart, confusion_chart


def _slug(s: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in s)


def write_report(results: Sequence, memory, out: Path, galleries: int = 8) -> Path:
    """Write the accuracy chart, a confusion matrix per protocol and strategy, (per strategy) a
    gallery of its first ``galleries`` failures explained (none with 0: each costs an
    explanation, about a second) and index.html into ``out``; returns the index's path."""
    if isinstance(galleries, bool) or not isinstance(galleries, int) or galleries < 0:
        raise InputError(f"galleries: a whole number of failures per gallery, 0 or more, not {galleries!r}")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".partial", dir=out.parent))
    try:
        _write(results, memory, tmp, galleries)
        _install(tmp, out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return out / "index.html"


def _install(tmp: Path, out: Path) -> None:
    """Move the finished report into ``out`` (replacing what an older report wrote there, and
    nothing else), index.html last."""
    out.mkdir(parents=True, exist_ok=True)
    for entry in sorted(tmp.iterdir(), key=lambda p: p.name == "index.html"):
        dest = out / entry.name
        if dest.is_dir() and not dest.is_symlink():
            shutil.rmtree(dest)
        os.replace(entry, dest)


def _write(results: Sequence, memory, out: Path, galleries: int) -> None:
    names = [r.strategy for r in results[0].results] if results else []
    summaries = [[r.summary() for r in pr.results] for pr in results]
    with_targets = [i for i, s in enumerate(summaries) if s and s[0]["targets"]]
    empty = [results[i].protocol.name for i, s in enumerate(summaries) if i not in with_targets]
    accuracy = None
    if with_targets:
        acc = np.array([[s["accuracy"] for s in summaries[i]] for i in with_targets])
        ci = np.array([[s["wilson95"] for s in summaries[i]] for i in with_targets])
        protos = [f"{results[i].protocol.name}\n({summaries[i][0]['targets']} targets)" for i in with_targets]
        cv2.imwrite(str(out / "accuracy.png"),
                    accuracy_chart(f"Top-1 accuracy on {memory.name} (Wilson 95 % intervals)",
                                   protos, names, acc, ci))
        accuracy = "accuracy.png"
    cells = rows(results, pad=False)
    table = [{"protocol": a[0], "targets": a[1], "cells": list(zip(a[2:], b[2:]))}
             for a, b in zip(cells["top1"], cells["top3"])]
    sections = []
    for i, pr in enumerate(results):
        images = []
        if i in with_targets:
            for r, s in zip(pr.results, summaries[i]):
                labels = sorted({o.true_label for o in r.outcomes} | {o.retrieved_label for o in r.outcomes})
                m = np.array([[s["confusion"].get(t, {}).get(p, 0) for p in labels] for t in labels])
                fname = f"confusion-{_slug(pr.protocol.name)}-{_slug(r.strategy)}.png"
                cv2.imwrite(str(out / fname), confusion_chart(f"{pr.protocol.name}: {r.strategy}", labels, m))
                images.append(fname)
        sections.append({"name": pr.protocol.name, "description": pr.protocol.description,
                         "images": images, "skipped": len(pr.skipped)})
    links = []
    if galleries:
        from cbr.visualisation.explain import failure_galleries  # noqa: PLC0415 - only with galleries

        links = failure_galleries(results, memory, out, per_strategy=galleries)
    page = templates().get_template("report.html.j2").render(
        library=memory.name, n_cases=len(memory), config=str(memory.config.source), names=names,
        accuracy=accuracy, empty=empty, table=table, sections=sections, galleries=links)
    (out / "index.html").write_text(page, encoding="utf-8")
