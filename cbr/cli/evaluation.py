"""``vcbr evaluate``: leave-one-out evaluation under the paper's protocols, its arguments and
its printing; the choosing of strategies and protocols and the run are cbr/evaluation/suite.py."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cbr.cli.common import add_config_arg, open_memory
from cbr.errors import InputError
from cbr.cli.retrieval import json_document
from cbr.evaluation.metrics import evaluation_rows


def _add_evaluate(sub) -> None:
    p = sub.add_parser("evaluate", help="leave-one-out evaluation under the paper's protocols")
    p.add_argument("library")
    add_config_arg(p)
    p.add_argument("--protocol", action="extend", nargs="+", help="protocol YAML files or built-in "
                   "names (default: loo, aggregate, individual, analogical from configs/protocols)")
    p.add_argument("--strategy", action="extend", nargs="+", help="evaluate only these strategies")
    p.add_argument("--label-field", help="field that counts as correct (builds a protocol)")
    p.add_argument("--same", action="extend", nargs="+", default=[], help="fields a candidate must share")
    p.add_argument("--differ", action="extend", nargs="+", default=[], help="fields a candidate must differ on")
    p.add_argument("--json", dest="json_out", metavar="FILE", help="write the results as JSON to "
                   'this file (- : to stdout, instead of the tables): {"provenance", "config", '
                   '"results": [one item per protocol]} (docs/cli.md)')
    p.add_argument("--markdown", action="store_true", help="print the tables as Markdown")
    p.add_argument("--table", action="extend", nargs="+", metavar="TABLE",
                   help="which tables to print: top1, top3, paper, agreement, cost, chance (default: "
                   "top1 top3 paper cost); agreement counts targets by how many single strategies "
                   "got them right, and how many of those each ensemble got right; cost: each "
                   "column's mean scoring ms and cases scored per target; chance is the top-1 "
                   "accuracy of a random candidate")
    p.add_argument("--compare", action="extend", nargs="+", default=[], metavar="CONFIG",
                   help="also evaluate the combination of each of these configs, a column each "
                   "named after the file")
    p.add_argument("--report", help="write PNG charts and index.html to this folder (needs the viz extra)")
    p.add_argument("--gallery", type=int, metavar="N",
                   help="with --report: explain each strategy's first N failures per protocol "
                   "(default 8; 0: no galleries; each explanation takes about a second)")
    p.add_argument("--no-ensemble", action="store_true", help="skip the combined ensemble")
    p.add_argument("--camera", nargs="*", metavar="KIND", help="see each protocol's targets through "
                   "another camera (docs/camera.md), the library clean: one protocol per value, "
                   "each 'all' (the default kinds; the flag alone), 'clean' (no camera), a kind "
                   "(exposure, defocus, pose, perspective, noise, jpeg) or kinds joined by '+'")
    p.add_argument("--camera-strength", type=float, default=1.0, help="camera strength (default 1)")
    p.add_argument("--camera-seed", type=int, default=2026, help="camera seed (default 2026)")
    p.set_defaults(handler=cmd_evaluate)


def cmd_evaluate(args: argparse.Namespace) -> int:
    from cbr.evaluation import format_table
    from cbr.evaluation.suite import choose_protocols, choose_strategies, run_suite
    from cbr.evaluation.tables import DEFAULT_TABLES, check_tables
    from cbr.memory import CaseMemory

    tables = check_tables(args.table or DEFAULT_TABLES)
    if args.gallery is not None and args.gallery < 0:
        raise InputError(f"--gallery: a number of failures, 0 or more, not {args.gallery}")
    if args.gallery is not None and not args.report:
        raise InputError("--gallery needs --report (the galleries are pages of the report)")
    if args.report:
        from cbr.visualisation._optional import require

        require()   # before minutes of evaluation, not after
    if args.json_out and args.json_out != "-" and not Path(args.json_out).resolve().parent.is_dir():
        raise InputError(f"--json: the folder of {args.json_out} does not exist")   # before the work
    memory = open_memory(args)
    names = choose_strategies(memory, args.strategy)
    protocols = choose_protocols(memory, args.protocol, label_field=args.label_field,
                                 same=args.same, differ=args.differ, cameras=args.camera,
                                 camera_strength=args.camera_strength, camera_seed=args.camera_seed)
    others = {Path(c).stem: CaseMemory.open(args.library, config=c) for c in args.compare}
    results = run_suite(memory, protocols, names, ensemble=not args.no_ensemble, compare=others)
    if args.json_out:
        rows, per_protocol = evaluation_rows(results)   # results: one row per protocol and column
        doc = json.dumps(json_document(memory.config, args.config, rows) | {"protocols": per_protocol},
                         indent=1)
        if args.json_out == "-":
            print(doc)
        else:
            print(format_table(results, markdown=args.markdown, tables=tables))
            Path(args.json_out).write_text(doc)
            print(f"wrote {args.json_out}", file=sys.stderr)
    else:
        print(format_table(results, markdown=args.markdown, tables=tables))
    if not args.quiet and memory.root is not None:
        print(cache_note(memory.root), file=sys.stderr)
    if args.report:
        from cbr.visualisation.report import write_report

        index = write_report(results, memory, Path(args.report), galleries=8 if args.gallery is None else args.gallery)
        print(f"wrote {index}", file=sys.stderr)
    return 0


PARSERS = {"evaluate": _add_evaluate}


def register(subparsers, *names: str) -> None:
    """Add the commands ``names`` of this module (default: all of them) to ``subparsers``."""
    for name in names or PARSERS:
        PARSERS[name](subparsers)


def cache_note(root: Path) -> str:
    """One line: how much the library's cache and indexes hold on disk, and that they may go."""
    from cbr.segments import INDEX_DIR
    from cbr.store import STORE_NAME, cache_files

    files = cache_files(root / STORE_NAME)
    index = root / INDEX_DIR
    if index.is_dir():
        files += [f for f in index.rglob("*") if f.is_file()]
    size = sum(f.stat().st_size for f in files if not f.is_symlink())
    return (f"cache: {size / 2**20:,.0f} MiB in {root / STORE_NAME} and {index}/ (representations and "
            f"indexes, reused by the next run; safe to delete, rebuilt on use)")
