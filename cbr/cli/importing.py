"""The commands that make a case library and bring one's own demonstrations into it: ``vcbr
init`` (an empty library), ``import`` (a folder of LABEL/DEMO/ pairs or a CSV file, through
cbr/intake.py) and ``validate`` (the manifest against the schema, every image readable:
cbr/validation.py). docs/library-format.md describes the format and the layouts.

Exit statuses of ``import``: 0 every entry imported (or there already), 1 some bad entries left
out and the rest imported, 2 nothing imported (a bad source or library, or ``--strict``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cbr.errors import InputError


def _add_init(sub) -> None:
    p = sub.add_parser("init", help="make an empty case library (cases: []) in a new or empty "
                       "folder; docs/library-format.md")
    p.add_argument("library")
    p.add_argument("--name", help="the library's name (default: the folder's)")
    p.set_defaults(handler=cmd_init)


def cmd_init(args: argparse.Namespace) -> int:
    from cbr.intake import init_library

    root = init_library(args.library, args.name)
    if not args.quiet:
        print(f"made an empty library in {root}; add cases with `vcbr import {root} --from SRC` "
              f"or `vcbr retain {root} ...`")
    return 0


def _add_import(sub) -> None:
    p = sub.add_parser("import", help="copy one's own demonstrations into a library: a folder "
                       "LABEL/DEMO/initial.(jpg|png) + final.(jpg|png) [+ trajectory.csv], or a "
                       "CSV label,initial,final[,group,trajectory,id]; docs/library-format.md")
    p.add_argument("library")
    p.add_argument("--from", dest="source", required=True, metavar="SRC",
                   help="a folder of LABEL/DEMO/ folders, or a .csv file")
    p.add_argument("--strict", action="store_true", help="import nothing when any entry is bad "
                   "(default: report each bad entry, import the rest, exit status 1)")
    p.add_argument("--dry-run", action="store_true", help="check every entry, write nothing")
    p.set_defaults(handler=cmd_import)


def cmd_import(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from cbr.intake import Report, check_items, import_items, read_source
    from cbr.library import MANIFEST, read_manifest

    root = Path(args.library)
    if not (root / MANIFEST).is_file():
        raise InputError(f"{root} is not a case library: {MANIFEST} is missing (`vcbr init "
                         f"{root}` makes an empty one)")
    read_manifest(root)                  # a manifest that does not parse: refused before reading
    items, problems = read_source(args.source)
    quiet = args.quiet
    with tqdm(total=len(items), desc="1/2 check", unit="demo", disable=quiet, leave=False) as bar:
        def checked():
            for item in items:
                yield item
                bar.update(1)
        good = check_items(checked(), problems)
    for where, why in problems.items():
        print(f"vcbr: bad entry {where}: {' '.join(why.split())}", file=sys.stderr)
    if problems and (args.strict or not good):
        raise InputError(f"{len(problems)} bad entr{'y' if len(problems) == 1 else 'ies'} in "
                         f"{args.source} (above); nothing is imported")
    if args.dry_run:
        print(f"would import {len(good)} case(s) from {args.source}; "
              f"{len(problems)} bad entr{'y' if len(problems) == 1 else 'ies'}")
        return 1 if problems else 0
    report = Report(problems=dict(problems))
    with tqdm(total=len(good), desc="2/2 copy", unit="demo", disable=quiet, leave=False) as bar:
        import_items(root, good, report, bar.update)
    late = {w: r for w, r in report.problems.items() if w not in problems}
    for where, why in late.items():
        print(f"vcbr: bad entry {where}: {' '.join(why.split())}", file=sys.stderr)
    already = f", {len(report.present)} already there" if report.present else ""
    bad = f", {len(report.problems)} bad entr{'y' if len(report.problems) == 1 else 'ies'} left " \
          "out (above)" if report.problems else ""
    print(f"imported {len(report.imported)} case(s) into {root}{already}{bad}; "
          f"the library now holds {report.cases} cases")
    if report.problems and not report.imported and not report.present:
        return 2            # every entry was bad: nothing changed, as when they are found early
    return 1 if report.problems else 0


def _add_validate(sub) -> None:
    p = sub.add_parser("validate", help="check a library: its manifest against the schema "
                       "(cbr/configs/cases.schema.json), every image readable, ids unique")
    p.add_argument("library")
    p.set_defaults(handler=cmd_validate)


def cmd_validate(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from cbr.validation import validate_library

    def bar(entries):
        return tqdm(entries, desc="validate", unit="case", disable=args.quiet, leave=False)

    n, problems = validate_library(args.library, bar)
    for line in problems:
        print(" ".join(line.split()))
    if problems:
        print(f"vcbr: error: {args.library}: {len(problems)} problem(s)", file=sys.stderr)
        return 2
    print(f"ok: {args.library}: {n} cases, every image readable, ids unique")
    return 0


PARSERS = {"init": _add_init, "import": _add_import, "validate": _add_validate}


def register(subparsers, *names: str) -> None:
    """Add the commands ``names`` of this module (default: all of them) to ``subparsers``."""
    for name in names or PARSERS:
        PARSERS[name](subparsers)
