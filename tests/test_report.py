"""The evaluation report on a one-participant library (what a new user tries first): written
whole, "n/a" for a protocol without targets, galleries that show the target, what it retrieved,
the strategy's real score and the strategy's own figure; the viz extra is optional."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import cv2
import numpy as np
import pytest

from cbr.evaluation.metrics import protocol_rows

from cbr import CaseMemory
from cbr.config import Config
from cbr.datasets.tabletop import generate_library
from cbr.evaluation import Protocol, evaluate_memory
from tests.conftest import PLUGIN_DIR

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """12 demonstrations: one participant, 4 skills, 3 object sets, one orientation; under the
    aggregate protocol its 2 targets have no candidate (0 targets evaluated)."""
    return generate_library(tmp_path_factory.mktemp("report") / "lib", participants=1, orientations=1,
                            show_progress=False)


#: failures explained per gallery (fewer than the default 8: each is an explanation, ~1 s)
GALLERY = 3


@pytest.fixture(scope="module")
def cli_report(small, tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    run = subprocess.run([sys.executable, "-m", "cbr.cli", "evaluate", str(small), "--protocol", "loo",
                          "aggregate", "--report", str(out / "rep"), "--gallery", str(GALLERY), "--json", str(out / "r.json")],
                         capture_output=True, text=True, cwd=REPO)
    return run, out


class _Items(HTMLParser):
    """The gallery's failure entries (their data- attributes and thumbnail) and the page's h1."""

    def __init__(self):
        super().__init__()
        self.items: list[dict] = []
        self.h1 = ""
        self._in_h1 = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "li" and a.get("class") == "failure":
            self.items.append({k[5:]: v for k, v in a.items() if k.startswith("data-")})
        elif tag == "img" and self.items and "thumb" not in self.items[-1]:
            self.items[-1]["thumb"] = a["src"]
        elif tag == "h1":
            self._in_h1 = True

    def handle_endtag(self, tag):
        self._in_h1 = self._in_h1 and tag != "h1"

    def handle_data(self, data):
        if self._in_h1:
            self.h1 += data


def _parse(path: Path) -> _Items:
    p = _Items()
    p.feed(path.read_text(encoding="utf-8"))
    return p


def test_a_protocol_without_targets_is_na_and_the_report_is_whole(cli_report):
    run, out = cli_report
    assert run.returncode == 0, run.stderr
    rep = out / "rep"
    index = (rep / "index.html").read_text()
    columns = len(Config.default().strategies) + 2                  # the strategies, ensemble, oracle
    assert re.search(r"<td>aggregate</td><td[^>]*>0</td>\s*(<td[^>]*>n/a<br>top-3 / MRR n/a</td>){%d}</tr>"
                     % columns, index)
    assert (rep / "accuracy.png").is_file() and not list(rep.glob("confusion-aggregate-*"))
    assert len(list(rep.glob("confusion-loo-*.png"))) == columns
    for src in re.findall(r'(?:src|href)="([^"]+)"', index):
        assert (rep / src).is_file(), src
    assert [p.name for p in out.iterdir() if p.name.startswith(".")] == []   # no temporary folder left
    # full label names on the confusion matrices: wide enough for "block-stacking", not cut
    assert cv2.imread(str(rep / "confusion-loo-fractal.png")).shape[1] > 400


def test_the_gallery_shows_the_target_what_it_retrieved_its_score_and_own_figure(cli_report, small):
    run, out = cli_report
    assert run.returncode == 0, run.stderr
    rep = out / "rep"
    docs = {d["protocol"]["name"]: d for d in protocol_rows(json.loads((out / "r.json").read_text()))}
    memory = CaseMemory.open(small)
    galleries = sorted(rep.glob("failures-loo-*.html"))
    strategies = {g.stem.removeprefix("failures-loo-") for g in galleries}
    assert strategies <= {*memory.strategies, "ensemble"}
    assert {"fractal", "ensemble"} <= strategies                    # (12 targets: some are wrong)
    capped = 0
    for gallery in galleries:
        strategy = gallery.stem.removeprefix("failures-loo-")
        wrong = {x["target"]: x for x in docs["loo"]["retrievals"]
                 if x["strategy"] == strategy and not x["correct"]}
        items = _parse(gallery).items
        assert 0 < len(items) == min(GALLERY, len(wrong))
        capped += len(wrong) > GALLERY
        for it in items:
            evaluated = wrong[it["target"]]
            assert it["retrieved"] == evaluated["retrieved"]
            assert float(it["score"]) == pytest.approx(evaluated["score"]) and evaluated["score"] != 0
            t = memory.index_of(it["target"])
            if strategy != "ensemble":       # the strategy's own raw score for the retrieved case
                rep_t = memory.representations(strategy)[t]
                own = memory.similarity(strategy, rep_t)[memory.index_of(it["retrieved"])]
                assert float(it["score"]) == pytest.approx(own)
            thumb = Path(it["thumb"]).name
            assert thumb.startswith(strategy if strategy != "ensemble" else "contributions")
            img = cv2.imread(str(rep / it["thumb"]))
            assert img is not None and img.std() > 20                 # a drawn figure, not an empty chart
            sub = _parse(rep / Path(it["thumb"]).parent / "index.html")
            assert sub.h1.startswith(f"Target {it['target']} (") and it["retrieved"] in sub.h1
            # the page's overall score of the explained case: the ensemble's is what it ranked by
            page = (rep / Path(it["thumb"]).parent / "index.html").read_text()
            overall = float(re.search(r'<tr class="explained">.*?</td>\s*<td class="num">([-\d.]+)</td>',
                                      page, re.S).group(1))
            if strategy == "ensemble":
                assert overall == pytest.approx(float(it["score"]), abs=5e-4)
    assert capped                         # some strategy had more failures than --gallery shows


def test_a_failing_report_leaves_the_old_one_untouched(small, tmp_path, monkeypatch):
    import cbr.visualisation.report as report

    memory = CaseMemory.open(small)
    memory.show_progress = False
    results = evaluate_memory(memory, [Protocol.load("loo")], ensemble=False)
    out = tmp_path / "rep"
    out.mkdir()
    (out / "index.html").write_text("old report")
    (out / "notes.txt").write_text("the user's own file")

    def broken(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(report, "confusion_chart", broken)     # fails after accuracy.png is drawn
    with pytest.raises(RuntimeError, match="disk full"):
        report.write_report(results, memory, out, galleries=0)
    assert sorted(p.name for p in out.iterdir()) == ["index.html", "notes.txt"]
    assert (out / "index.html").read_text() == "old report"
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]        # the temporary folder is gone
    monkeypatch.undo()
    index = report.write_report(results, memory, out, galleries=0)
    assert "old report" not in index.read_text() and (out / "accuracy.png").is_file()
    assert (out / "notes.txt").read_text() == "the user's own file"


def test_pages_escape_what_they_show():
    from cbr.visualisation._optional import templates

    page = templates().get_template("gallery.html.j2").render(
        strategy="s", kind="strategy", protocol="p", library="<lib>", wrong=1, total=1,
        items=[{"target": 'a"<script>', "target_label": "x&y", "retrieved": "r", "retrieved_label": "l",
                "score": 0.5, "first_correct": None, "href": "h", "thumb": "t.png", "caption": "c"}])
    assert "<script>" not in page and "&lt;script&gt;" in page and "x&amp;y" in page
    assert 'data-target="a&#34;&lt;script&gt;"' in page


def test_without_the_viz_extra_evaluate_works_and_report_says_what_to_install(toy_library, tmp_path):
    blocked = tmp_path / "blocked"
    for mod in ("matplotlib", "jinja2"):
        (blocked / mod).mkdir(parents=True)
        (blocked / mod / "__init__.py").write_text(f'raise ImportError("No module named {mod!r}")\n')
    cfg = tmp_path / "toy.yaml"
    cfg.write_text("strategies: {test-histogram: {}}\n")
    env = {"PYTHONPATH": f"{blocked}:{REPO}:{PLUGIN_DIR}", "PATH": "/usr/bin:/bin"}
    base = [sys.executable, "-m", "cbr.cli", "evaluate", str(toy_library), "--config", str(cfg),
            "--protocol", "loo"]
    plain = subprocess.run(base, capture_output=True, text=True, cwd=tmp_path, env=env)
    assert plain.returncode == 0, plain.stderr
    assert "test-histogram" in plain.stdout
    rep = subprocess.run(base + ["--report", str(tmp_path / "rep")], capture_output=True, text=True,
                         cwd=tmp_path, env=env)
    assert rep.returncode == 2 and not (tmp_path / "rep").exists()
    lines = rep.stderr.strip().splitlines()
    assert len(lines) == 1 and "needs the viz extra: pip install 'visual-cbr[viz]'" in lines[0]


def test_charts_draw_on_their_own_canvas_and_leave_no_pyplot_figure():
    from cbr.visualisation.charts import accuracy_chart, confusion_chart

    img = accuracy_chart("t", ["loo\n(3 targets)"], ["a", "b"], np.array([[1.0, 0.5]]),
                         np.array([[[0.4, 1.0], [0.1, 0.9]]]))
    assert img.ndim == 3 and img.shape[2] == 3 and img.dtype == np.uint8
    short = confusion_chart("t", ["a", "b"], np.array([[1, 0], [2, 3]]))
    long = confusion_chart("t", ["block-stacking", "block-sorting"], np.array([[1, 0], [2, 3]]))
    assert long.shape[0] > short.shape[0] and long.shape[1] > short.shape[1]   # room for full names
    import matplotlib.pyplot as plt

    assert plt.get_fignums() == []                     # nothing left open in pyplot's registry
