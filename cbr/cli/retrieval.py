"""``vcbr retrieve`` and ``vcbr explain``: the cases most similar to a demonstration (two images,
or a recording with ``--video``), as a table or JSON, and figures of why a case was retrieved.
``json_document`` is the one shape of the command line's JSON outputs (``retrieve --json``,
``evaluate --json``, ``segment --json``)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cbr.cli.common import add_config_arg, add_demo_args, add_video_args, open_memory, read_demonstration


def _add_retrieve(sub) -> None:
    p = sub.add_parser("retrieve", help="retrieve the cases most similar to a demonstration")
    p.add_argument("library")
    add_demo_args(p, required=False)
    add_video_args(p)
    p.add_argument("-k", type=int, default=1, help="how many cases (default 1)")
    p.add_argument("--strategy", help="rank by this configured strategy alone")
    add_config_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of a table: "
                   '{"provenance", "config", "results": [the retrieval]} (docs/cli.md)')
    p.set_defaults(handler=cmd_retrieve)


def cmd_retrieve(args: argparse.Namespace) -> int:
    target = read_demonstration(args)
    memory = open_memory(args)
    retrieval = memory.retrieve(target, k=args.k, strategy=args.strategy)
    for note in retrieval.diagnostics if not args.quiet else ():
        print(f"note: {note}", file=sys.stderr)
    if args.json:
        result = retrieval.to_dict()
        chosen = getattr(args, "keyframes_chosen", None)
        if chosen:                  # as the service answers a video: the frames and the reason
            result["keyframes"] = chosen
            result["diagnostics"] = [f"keyframes: {chosen['reason']}", *result["diagnostics"]]
        print(json.dumps(json_document(memory.config, args.config, [result]), indent=2))
        return 0
    if retrieval.abstained:
        print(f"abstained: {retrieval.abstain_reason}")
        print("nearest cases (not an answer):")
    names = [args.strategy] if args.strategy else list(memory.strategies)
    wid = max([24, *(len(c.case.id) for c in retrieval.candidates)])    # columns stay aligned
    wlab = max([16, *(len(c.case.label) for c in retrieval.candidates)])
    print(f"{'rank':>4}  {'case':<{wid}} {'label':<{wlab}} {'score':>8}  " +
          "  ".join(f"{n:>19}" for n in names))
    for c in retrieval.candidates:
        print(f"{c.rank:>4}  {c.case.id:<{wid}} {c.case.label:<{wlab}} {c.score:8.3f}  " +
              "  ".join(f"{c.scores[n]:19.3f}" for n in names))
    if not retrieval.abstained and retrieval.confidence is not None:
        print(f"answer: {retrieval.label}, confidence {retrieval.confidence:.2f} (P(right), "
              "calibrated on the library's own cases)")
    return 0


def json_document(config, config_arg: str | None, results: list) -> dict:
    """What every ``--json`` of the command line writes, one shape: the provenance of the
    results (versions and the config's digest, cbr/provenance.py), the config as given on the
    command line (its path, or "default" for the shipped one) and the results, a list."""
    from cbr.provenance import provenance

    return {"provenance": provenance(config), "config": config_arg or "default", "results": results}


def _add_explain(sub) -> None:
    p = sub.add_parser("explain", help="draw why a case was retrieved")
    p.add_argument("library")
    add_demo_args(p, required=False)
    add_video_args(p)
    p.add_argument("--case", help="explain this case instead of the retrieved one")
    add_config_arg(p)
    p.add_argument("--out", required=True, help="output folder")
    p.set_defaults(handler=cmd_explain)


def cmd_explain(args: argparse.Namespace) -> int:
    from cbr.visualisation.explain import explain

    target = read_demonstration(args)
    memory = open_memory(args)
    retrieval = memory.retrieve(target, k=5)
    figures = explain(memory, target, retrieval, Path(args.out), args.case)
    print(f"wrote {len(figures)} figures and {Path(args.out) / 'index.html'}")
    return 0


PARSERS = {"retrieve": _add_retrieve, "explain": _add_explain}


def register(subparsers, *names: str) -> None:
    """Add the commands ``names`` of this module (default: all of them) to ``subparsers``."""
    for name in names or PARSERS:
        PARSERS[name](subparsers)
