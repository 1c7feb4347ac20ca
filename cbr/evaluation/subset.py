"""Top-1 accuracy of a saved evaluation restricted to some of its targets: e.g. only the
participants no default was chosen on (docs/results.md, "Only the held-out participants").

    python -m cbr.evaluation.subset LIBRARY RESULTS.json FIELD=V1,V2 [FIELD=...]

reads the ``--json`` file of ``vcbr evaluate LIBRARY ...`` and prints, per protocol, the top-1
accuracy of every column over the targets whose case has FIELD in the listed values (any field a
protocol can select on: ``group``, ``label``, a metadata key). The oracle column is recomputed
over the same targets (right when any single strategy is). Nothing is re-run.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path
from typing import Mapping, Sequence

from cbr.errors import InputError
from cbr.evaluation.metrics import protocol_rows
from cbr.library import load_library


def parse_where(items: Sequence[str]) -> dict[str, set[str]]:
    """``["group=p7,p8"]`` -> ``{"group": {"p7", "p8"}}``."""
    where: dict[str, set[str]] = {}
    for item in items:
        field, sep, values = item.partition("=")
        if not sep or not field or not values:
            raise InputError(f"{item!r}: expected FIELD=VALUE[,VALUE...]")
        vals = {v for v in values.split(",") if v}
        if not vals:
            raise InputError(f"{item!r}: no value after {field}=")
        where.setdefault(field, set()).update(vals)
    return where


def subset_accuracy(results: list[Mapping], keep: set[str]) -> list[dict]:
    """Per protocol of a ``--json`` result list: its name, the kept targets, and per column the
    top-1 accuracy over them (None for a column with no kept target)."""
    out = []
    for pr in results:
        columns = [r["strategy"] for r in pr["results"]]
        kinds = {r["strategy"]: r["kind"] for r in pr["results"]}
        singles = [c for c in columns if kinds[c] == "strategy"]
        right: dict[str, dict[str, bool]] = defaultdict(dict)
        for x in pr["retrievals"]:
            if x["target"] in keep:
                right[x["target"]][x["strategy"]] = bool(x["correct"])
        acc: dict[str, float | None] = {}
        for c in columns:
            if kinds[c] == "oracle":
                hits = [any(v.get(s, False) for s in singles) for v in right.values()]
            else:
                hits = [v[c] for v in right.values() if c in v]
            acc[c] = sum(hits) / len(hits) if hits else None
        out.append({"protocol": pr["protocol"]["name"], "targets": len(right), "accuracy": acc})
    return out


def format_subset(rows: list[dict]) -> str:
    """A Markdown table, one row per protocol with kept targets."""
    columns = list(dict.fromkeys(c for r in rows for c in r["accuracy"]))
    lines = ["| protocol | targets | " + " | ".join(columns) + " |",
             "|---|---|" + "---|" * len(columns)]
    for r in rows:
        if r["targets"]:
            cells = ["-" if r["accuracy"].get(c) is None else f"{100 * r['accuracy'][c]:.1f}" for c in columns]
            lines.append(f"| {r['protocol']} | {r['targets']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m cbr.evaluation.subset", description=__doc__.split("\n\n")[0])
    p.add_argument("library")
    p.add_argument("results", help="the --json file of vcbr evaluate on that library")
    p.add_argument("where", nargs="+", help="FIELD=V1,V2: keep targets whose case has one of these values")
    args = p.parse_args(argv)
    where = parse_where(args.where)
    _, cases = load_library(args.library, check_images=False)
    keep = {c.id for c in cases if all(str(c.attribute(f)) in vals for f, vals in where.items())}
    doc = json.loads(Path(args.results).read_text())
    results = protocol_rows(doc) if isinstance(doc, dict) and "protocols" in doc else doc   # or an old file
    print(format_subset(subset_accuracy(results if isinstance(results, list) else [results], keep)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
