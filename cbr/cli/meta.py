"""``vcbr meta fit`` trains the learned meta-selector from leave-one-out outcomes (and revise()
feedback) and writes its model file; ``vcbr meta show`` describes a model file."""

from __future__ import annotations

import argparse
from pathlib import Path

from cbr.cli.common import Parser, add_config_arg, open_memory
from cbr.errors import InputError


def _add_meta(sub) -> None:
    p = sub.add_parser("meta", help="fit or describe the learned meta-selector")
    msub = p.add_subparsers(dest="meta_command", required=True, parser_class=Parser)
    q = msub.add_parser("fit", help="train the learned selector from leave-one-out outcomes")
    q.add_argument("library")
    q.add_argument("-o", "--output", required=True, help="model file (JSON)")
    add_config_arg(q)
    q.add_argument("--protocol", help="protocol whose outcomes train it (default: loo)")
    q.add_argument("--feedback", action="store_true", help="add revise() feedback of the library")
    q = msub.add_parser("show", help="describe a model file")
    q.add_argument("model")
    p.set_defaults(handler=cmd_meta)


def cmd_meta(args: argparse.Namespace) -> int:
    from cbr.meta.selectors import LearnedSelector

    if args.meta_command == "show":
        print(LearnedSelector.load(args.model).describe())
        return 0
    from cbr.evaluation import Protocol
    from cbr.meta.evaluation import fit_from_library

    Protocol.load(args.protocol or "loo")             # a bad protocol or output: before any work
    if not Path(args.output).resolve().parent.is_dir():
        raise InputError(f"-o: the folder of {args.output} does not exist")
    memory = open_memory(args)
    if len(memory) < 4:
        raise InputError(f"the library {memory.name} has {len(memory)} case(s); fitting the "
                         "selector needs 4 at least")
    model = fit_from_library(memory, list(memory.strategies), protocol=args.protocol or "loo",
                             feedback=args.feedback)
    model.save(Path(args.output))
    print(model.describe())
    print(f"wrote {args.output}")
    return 0


PARSERS = {"meta": _add_meta}


def register(subparsers, *names: str) -> None:
    """Add the commands ``names`` of this module (default: all of them) to ``subparsers``."""
    for name in names or PARSERS:
        PARSERS[name](subparsers)
