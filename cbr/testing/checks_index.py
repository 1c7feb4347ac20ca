"""The checks of ``prepare`` and ``similarity``: finite scores, one per case (``scores_finite``),
a case most similar to itself (``self_most_similar``), an index grown or shrunk as the memory
does it scoring as one prepared whole (``incremental_equals_full``), saved and loaded back
(``saved_index_round_trip``), and of no case (``empty_library``)."""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Sequence

import numpy as np

from cbr.protocols import Representation
from cbr.segments import INDEX_DIR, StrategyIndex, _load_arrays, _save_arrays, map_npz

from .compare import close
from .subject import Failed, Subject, require


def check_scores_finite(sub: Subject) -> None:
    reps, prepared = sub.reps, sub.prepared
    for i, rep in enumerate(reps):
        scores = sub.scores(rep, prepared)
        require(scores.shape == (len(reps),),
                f"case {i} against {len(reps)} cases gives scores of shape {scores.shape}")
        bad = int((~np.isfinite(scores)).sum())
        require(not bad, f"case {i}: {bad} of {len(reps)} scores are NaN or infinite: {scores}")
        require(close(scores, sub.scores(rep, prepared)), f"case {i} scored twice differs")


def check_self_most_similar(sub: Subject) -> None:
    reps, prepared = sub.reps, sub.prepared
    for i, rep in enumerate(reps):
        scores = sub.scores(rep, prepared)
        best = float(scores.max())
        require(scores[i] >= best - 1e-9 * max(1.0, abs(best)),
                f"case {i} scores {scores[i]!r} against itself, {best!r} against case "
                f"{int(scores.argmax())} (higher must mean more similar)")


def check_incremental_equals_full(sub: Subject) -> None:
    s, cases, reps = sub.strategy, sub.cases, sub.reps
    digests = [c.digest() for c in cases]
    n = len(cases)
    index = StrategyIndex(s)
    fetch = lambda rows: [reps[i] for i in rows]  # noqa: E731
    for upto in sorted({max(1, n - 2), n - 1, n}):          # cases retained one after the other
        index.update(digests[:upto], fetch)
    full = sub.prepared
    for i in range(n):
        grown = index.scores(reps[i], digests, fetch)
        whole = sub.scores(reps[i], full)
        require(close(grown, whole), f"case {i}: scores over an index grown by retained cases "
                f"{grown} differ from those over one prepared whole {whole}"
                + (" (decomposable is true: is it?)" if s.decomposable else ""))
    keep = [i for i in range(n) if i != 1]                  # case 1 removed
    fetch_kept = lambda rows: [reps[keep[i]] for i in rows]  # noqa: E731
    shrunk = index.scores(reps[0], [digests[i] for i in keep], fetch_kept)
    whole = sub.scores(reps[0], s.prepare([reps[i] for i in keep]))
    require(close(shrunk, whole), f"with case 1 removed, the index's scores {shrunk} differ from "
            f"those of one prepared without it {whole}")


def check_saved_index_round_trip(sub: Subject) -> None:
    s, cases, reps, prepared = sub.strategy, sub.cases, sub.reps, sub.prepared
    before = [sub.scores(r, prepared) for r in reps]
    try:
        arrays = _save_arrays(s, prepared)
    except (TypeError, ValueError) as exc:
        raise Failed(f"its prepared index cannot be saved ({exc}): list its dataclasses in "
                     "prepared_types, or implement save_prepared/load_prepared") from None
    bad = [k for k, v in arrays.items() if not isinstance(v, np.ndarray) or v.dtype.hasobject]
    require(not bad, f"the saved index holds {bad[:1]}, not a numeric numpy array")
    with tempfile.TemporaryDirectory(prefix="vcbr-check-") as folder:
        path = Path(folder) / "index.npz"
        np.savez(path, **arrays)
        loaded = _load_arrays(s, map_npz(path))
        for i, rep in enumerate(reps):
            after = sub.scores(rep, loaded)
            require(close(before[i], after), f"case {i}: scores against the saved index loaded "
                    f"back {after} differ from those against it before {before[i]}")
        digests = [c.digest() for c in cases]
        StrategyIndex(s, folder).update(digests, lambda rows: [reps[i] for i in rows])

        def refuse(rows: Sequence[int]) -> list[Representation]:
            raise Failed("a memory opened again prepares the index instead of loading it")

        again = StrategyIndex(s, folder)
        again.update(digests, refuse)
        require(again.loaded_from_disk, "the index saved beside the cache is not loaded back")
        for i, rep in enumerate(reps):
            after = again.scores(rep, digests, refuse)
            require(close(before[i], after), f"case {i}: scores of the index loaded from "
                    f"{INDEX_DIR}/ {after} differ from those before {before[i]}")


def check_empty_library(sub: Subject) -> None:
    s, reps = sub.strategy, sub.reps
    prepared = s.prepare([])
    scores = sub.scores(reps[0], prepared)
    require(scores.shape == (0,), f"against prepare([]) similarity gives shape {scores.shape}, not (0,)")
