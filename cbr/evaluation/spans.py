"""Scoring a recording's cut into skills against the true spans: boundary F1 and label accuracy.

A found span is right when both its ends lie within ``tolerance`` frames of a true span's ends
(S_i and S_f each); each true span is matched at most once (the closest first). Over a set of
recordings: precision = right found spans / found spans, recall = right / true spans, F1 their
harmonic mean; label accuracy = true spans whose matched span was labelled with the true label
(a true span unmatched, or matched by an abstained span, counts as wrong) / true spans.

>>> found = [(10, 40, "push"), (44, 90, "rotate")]
>>> true = [(11, 40, "push"), (52, 90, "stack")]
>>> s = span_scores([(found, true)], tolerance=5)
>>> s["f1"], s["label_accuracy"]
(0.5, 0.5)
"""

from __future__ import annotations

from typing import Iterable, Sequence

Span = tuple[int, int, "str | None"]


def match_spans(found: Sequence[Span], true: Sequence[Span], tolerance: int) -> dict[int, int]:
    """True span index -> found span index, for the pairs whose ends both lie within
    ``tolerance`` frames, each used once, the closest pairs first."""
    pairs = sorted((max(abs(f[0] - t[0]), abs(f[1] - t[1])), ti, fi)
                   for ti, t in enumerate(true) for fi, f in enumerate(found)
                   if abs(f[0] - t[0]) <= tolerance and abs(f[1] - t[1]) <= tolerance)
    matched: dict[int, int] = {}
    used: set[int] = set()
    for _, ti, fi in pairs:
        if ti not in matched and fi not in used:
            matched[ti] = fi
            used.add(fi)
    return matched


def span_scores(recordings: Iterable[tuple[Sequence[Span], Sequence[Span]]], tolerance: int) -> dict:
    """Precision, recall, F1 and label accuracy over ``(found, true)`` span lists."""
    n_found = n_true = right = labelled = 0
    for found, true in recordings:
        m = match_spans(found, true, tolerance)
        n_found += len(found)
        n_true += len(true)
        right += len(m)
        labelled += sum(found[fi][2] is not None and found[fi][2] == true[ti][2] for ti, fi in m.items())
    precision = right / n_found if n_found else 0.0
    recall = right / n_true if n_true else 0.0
    f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
    return {"precision": precision, "recall": recall, "f1": f1,
            "label_accuracy": labelled / n_true if n_true else 0.0,
            "found": n_found, "true": n_true, "right": right, "tolerance_frames": tolerance}
