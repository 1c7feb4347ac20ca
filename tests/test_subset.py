"""Accuracy of a saved evaluation over some of its targets (cbr/evaluation/subset.py)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cbr.errors import InputError
from cbr.evaluation.subset import format_subset, main, parse_where, subset_accuracy


def _results():
    cols = [("a", "strategy"), ("b", "strategy"), ("ensemble", "ensemble"), ("oracle", "oracle")]
    right = {"t1": {"a": True, "b": False, "ensemble": True},
             "t2": {"a": False, "b": False, "ensemble": False},
             "t3": {"a": False, "b": True, "ensemble": True}}
    retrievals = [{"target": t, "strategy": s, "retrieved": "x", "correct": ok, "score": 1.0}
                  for t, row in right.items() for s, ok in row.items()]
    return [{"protocol": {"name": "loo"}, "results": [{"strategy": c, "kind": k} for c, k in cols],
             "retrievals": retrievals}]


def test_accuracy_over_the_kept_targets_only_with_the_oracle_recomputed():
    (row,) = subset_accuracy(_results(), {"t1", "t2"})
    assert row["targets"] == 2
    assert row["accuracy"] == {"a": 0.5, "b": 0.0, "ensemble": 0.5, "oracle": 0.5}
    (row,) = subset_accuracy(_results(), {"t3"})
    assert row["accuracy"]["oracle"] == 1.0 and row["accuracy"]["a"] == 0.0
    assert subset_accuracy(_results(), set())[0]["accuracy"]["a"] is None
    assert "| loo | 2 | 50.0 | 0.0 | 50.0 | 50.0 |" in format_subset(subset_accuracy(_results(), {"t1", "t2"}))


def test_where_is_parsed_and_bad_terms_are_refused():
    assert parse_where(["group=p7,p8", "label=pour"]) == {"group": {"p7", "p8"}, "label": {"pour"}}
    for bad in ("group", "=p7", "group=", "group=,"):
        with pytest.raises(InputError):
            parse_where([bad])


def test_main_selects_targets_by_a_case_field(tmp_path, capsys):
    """On the bundled robot-sim library: only targets of participant r4 count."""
    results = _results()
    for x in results[0]["retrievals"]:
        x["target"] = {"t1": "push/r4/cube-1", "t2": "push/r1/cube-1", "t3": "push/r4/bar-1"}[x["target"]]
    path = tmp_path / "r.json"
    path.write_text(json.dumps(results))
    assert main([str(Path(__file__).resolve().parent.parent / "cases" / "robot-sim"), str(path), "group=r4"]) == 0
    assert "| loo | 2 | 50.0 | 50.0 | 100.0 | 100.0 |" in capsys.readouterr().out
