"""``vcbr bench``: speed figures against their targets (cbr/bench/), or instead a load run
against ``vcbr serve``, the abstention report, the novelty report or the video figures."""

from __future__ import annotations

import argparse

from cbr.cli.common import add_config_arg
from cbr.cli.serve import serve_extra
from cbr.errors import InputError


def _add_bench(sub) -> None:
    p = sub.add_parser("bench", help="print speed figures (ratios measured in one run) and targets")
    p.add_argument("--cases", type=int, default=1000, help="case memory size for comparisons")
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--markdown", action="store_true", help="print the targets table as Markdown")
    p.add_argument("--check", action="store_true", help="exit 1 when a target is missed")
    p.add_argument("--json", dest="bench_json", metavar="FILE", help="also write the per-strategy "
                   "figures (query p50/p95, index build, index size, encode time, peak memory) "
                   "as JSON (docs/performance.md)")
    p.add_argument("--serve", action="store_true", help="instead: cold start and a load run against "
                   "`vcbr serve` (docs/serve.md)")
    p.add_argument("--abstain", action="store_true", help="instead: how often the memory abstains on "
                   "held-out demonstrations and on unrelated images (docs/serve.md)")
    p.add_argument("--novelty", action="store_true", help="instead: hold one label out at a time and "
                   "report how well the novelty score separates its demonstrations from known ones "
                   "(AUROC) and the abstention trade-off (docs/novelty.md)")
    p.add_argument("--video", action="store_true", help="instead: keyframes and skill spans found in simulated "
                   "recordings against the truth, and retrieval accuracy with them (docs/video.md)")
    p.add_argument("--split", choices=("test", "dev"), default="test", help="--video: the reported "
                   "participants and sequence seed (test) or the development ones (dev)")
    p.add_argument("--library", help="--serve, --abstain, --novelty: the library (default cases/tabletop; --serve "
                   "copies it, never changes it); --video: a robot-sim library (default cases/robot-sim)")
    add_config_arg(p)
    p.add_argument("--clients", type=int, default=4, help="--serve: concurrent retrieving clients")
    p.add_argument("--retrieves", type=int, default=50, help="--serve: retrievals per client")
    p.add_argument("--writers", type=int, default=2, help="--serve: concurrent retaining clients")
    p.add_argument("--retains", type=int, default=20, help="--serve: retains per writer")
    p.set_defaults(handler=cmd_bench)


def cmd_bench(args: argparse.Namespace) -> int:
    from cbr.bench.speed import run_bench

    if args.video:
        from cbr.bench.video import run_video_bench

        return run_video_bench(args.library, args.config, args.bench_json, args.split,
                               show_progress=not args.quiet)
    if args.novelty:
        from cbr.bench.novelty import run_novelty_report

        return run_novelty_report(args.library or "cases/tabletop", args.config, markdown=args.markdown,
                                  show_progress=not args.quiet)
    if args.abstain:
        from cbr.bench.abstain import run_abstain_report

        return run_abstain_report(args.library or "cases/tabletop", args.config, markdown=args.markdown)
    if args.serve:
        if not serve_extra():
            return 2
        from cbr.service.bench import run_serve_bench

        return run_serve_bench(library=args.library, config=args.config, clients=args.clients,
                               retrieves=args.retrieves, writers=args.writers, retains=args.retains,
                               markdown=args.markdown)

    if not 10 <= args.cases <= 35_000 or not 1 <= args.repeat <= 100:
        raise InputError("bench: --cases must be 10..35000 and --repeat 1..100")
    return run_bench(n_cases=args.cases, repeat=args.repeat, markdown=args.markdown, check=args.check,
                     json_path=args.bench_json, config_path=args.config)


PARSERS = {"bench": _add_bench}


def register(subparsers, *names: str) -> None:
    """Add the commands ``names`` of this module (default: all of them) to ``subparsers``."""
    for name in names or PARSERS:
        PARSERS[name](subparsers)
