"""Explanations: drawn from the representations the retrieval scored, files that exist."""

from __future__ import annotations

import re
from pathlib import Path

import cv2
import numpy as np
import pytest

from cbr import CaseMemory, Demonstration
from cbr.datasets.tabletop import generate_library


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    root = tmp_path_factory.mktemp("explain")
    lib = generate_library(root / "lib", participants=1, orientations=2, skills=["box-closing", "pouring"],
                           show_progress=False)
    other = generate_library(root / "other", seed=9, participants=1, orientations=1,
                             skills=["box-closing"], show_progress=False)
    return lib, other


def _target(other: Path) -> Demonstration:
    return Demonstration.from_paths(other / "box-closing/p1/a-1-initial.jpg", other / "box-closing/p1/a-1-final.jpg")


def test_figures_match_the_representations_and_scores_do_not_change(small, tmp_path):
    from cbr.visualisation.explain import explain

    lib, other = small
    memory = CaseMemory.open(lib)
    target = _target(other)
    before = memory.retrieve(target, k=3)
    figures = {f.name: f for f in explain(memory, target, before, tmp_path / "why")}
    after = memory.retrieve(target, k=3)
    assert [(c.case.id, c.score) for c in before.candidates] == [(c.case.id, c.score) for c in after.candidates]
    case = before.best.case
    i = memory.index_of(case.id)
    sm = memory.strategies["sift-matching"]
    counts = sm.match_counts(before.target_representations["sift-matching"], memory.retriever.prepared("sift-matching"))
    assert figures["sift-matching-initial.png"].counts["matches"] == counts["initial"][i]
    assert figures["sift-matching-final.png"].counts["matches"] == counts["final"][i]
    st_case = memory.representations("sift-transformation")[i]
    level = figures["sift-transformation.png"].counts["level"]      # the level the score took
    assert figures["sift-transformation.png"].counts["case_arrows"] == len(st_case[f"L{level}/src"])
    assert figures["sift-transformation.png"].counts["target_arrows"] == \
        len(before.target_representations["sift-transformation"][f"L{level}/src"])
    fr_case = memory.representations("fractal")[i]
    fractal = memory.strategies["fractal"]
    counts = figures["fractal.png"].counts
    assert counts["case_codes"] == sum(len(fr_case[f"L{lv}/codes"]) for lv in range(len(fractal.sizes())))
    assert 0 < counts["case_shared"] <= counts["case_codes"]
    itself = fractal.explain(fr_case, fr_case, case, case)[0].counts   # a case shares all with itself
    assert itself["target_shared"] == itself["target_codes"] and itself["shared_features"] == itself["target_features"]
    img = cv2.imread(str(tmp_path / "why" / "sift-matching-initial.png"))
    assert img.shape[1] == 300 * 2 and img.shape[0] > 180 + 22     # the sentence above the title
    assert cv2.imread(str(tmp_path / "why" / "fractal.png")).shape[1] == 300 * 2 + 10
    assert sorted(figures) == sorted(["contributions.png", "sift-matching-initial.png", "sift-matching-final.png",
                                      *(f"{n}.png" for n in memory.strategies if n != "sift-matching")])
    index = (tmp_path / "why" / "index.html").read_text()
    refs = re.findall(r'src="([^"]+)"', index)
    assert sorted(refs) == sorted(figures) and all((tmp_path / "why" / r).is_file() for r in refs)


def test_a_target_without_sift_features_gets_a_figure_that_says_so(small, tmp_path):
    from cbr.visualisation.explain import explain

    lib, _ = small
    memory = CaseMemory.open(lib)
    flat = np.full((180, 300, 3), 128, np.uint8)
    target = Demonstration(flat, flat)
    figures = {f.name: f for f in explain(memory, target, memory.retrieve(target, k=2), tmp_path / "flat")}
    assert figures["sift-matching-initial.png"].counts["matches"] == 0
    assert figures["sift-transformation.png"].counts["target_arrows"] == 0
    assert (tmp_path / "flat" / "sift-matching-initial.png").stat().st_size > 5000
    assert "no SIFT features" in (tmp_path / "flat" / "index.html").read_text()


def test_explain_cli(small, tmp_path):
    import subprocess
    import sys

    lib, other = small
    target = other / "box-closing/p1/a-1"
    out = subprocess.run([sys.executable, "-m", "cbr.cli", "explain", str(lib), "--initial", f"{target}-initial.jpg",
                          "--final", f"{target}-final.jpg", "--case", "pouring/p1/a-1", "--out", str(tmp_path / "o")],
                         capture_output=True, text=True, cwd=Path(__file__).resolve().parent.parent)
    assert out.returncode == 0, out.stderr
    assert "pouring/p1/a-1" in (tmp_path / "o" / "index.html").read_text()
    bad = subprocess.run([sys.executable, "-m", "cbr.cli", "explain", str(lib), "--initial", "none.jpg",
                          "--final", "none.jpg", "--out", str(tmp_path / "o2")], capture_output=True, text=True,
                         cwd=Path(__file__).resolve().parent.parent)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1


def test_the_contributions_add_up_to_the_scores_the_retrieval_ranked_by(small, tmp_path):
    from cbr.fusion import normalise
    from cbr.visualisation.explain import explain, score_parts

    lib, other = small
    memory = CaseMemory.open(lib)
    target = _target(other)
    retrieval = memory.retrieve(target, k=3)
    sp = score_parts(memory, retrieval)
    assert sp.ids == [c.case.id for c in retrieval.candidates] and sp.ranks == [1, 2, 3]
    assert np.allclose(sp.totals, [c.score for c in retrieval.candidates])
    assert sp.weights == pytest.approx(retrieval.weights)
    norm = memory.config.combine.normalise
    for j, name in enumerate(sp.names):    # each part: the weight times the normalised score
        full = normalise(memory.similarity(name, retrieval.target_representations[name]), norm)
        idx = [memory.index_of(i) for i in sp.ids]
        assert np.allclose(sp.parts[:, j], sp.weights[name] * full[idx])
    last = memory.retrieve(target, k=len(memory)).candidates[-1].case    # ranked last of all
    with_case = score_parts(memory, retrieval, last)       # a case outside the top: shown too, with its rank
    assert with_case.ids[-1] == last.id and with_case.ranks[-1] == len(memory)
    figures = {f.name: f for f in explain(memory, target, retrieval, tmp_path / "why", last.id)}
    assert figures["contributions.png"].counts["candidates"] == 4
    assert cv2.imread(str(tmp_path / "why" / "contributions.png")).std() > 20
    assert f"<h1>The target against {last.id} ({last.label})</h1>" in \
        (tmp_path / "why" / "index.html").read_text()
