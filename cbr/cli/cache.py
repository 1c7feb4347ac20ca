"""The commands on a library's representation cache: ``vcbr encode`` fills it (and the index),
on more cores or a Dask cluster if asked; ``vcbr cache verify`` checks it, ``cache clear``
deletes it."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cbr.cli.common import Parser, add_config_arg, open_memory


def _add_encode(sub) -> None:
    p = sub.add_parser("encode", help="precompute every strategy's representations and index "
                       "(the cache and .vcbr-index/), on more cores or a Dask cluster if asked; "
                       "resumable: only what is missing is encoded")
    p.add_argument("library")
    add_config_arg(p)
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="N", help="encode on N local worker "
                       "processes; this process stores (default: encode in this process)")
    where.add_argument("--scheduler", metavar="ADDRESS", help="encode on the workers of the Dask "
                       "scheduler at ADDRESS, e.g. tcp://host:8786 (the cluster extra; "
                       "docs/scaling.md)")
    p.add_argument("--limit", type=int, metavar="K", help="stop after encoding K demonstrations "
                   "(a rerun goes on from there)")
    p.add_argument("--connect-timeout", type=float, default=30.0, metavar="S",
                   help="--scheduler: seconds to reach it and see a worker (default 30)")
    p.set_defaults(handler=cmd_encode)


def cmd_encode(args: argparse.Namespace) -> int:
    from cbr.encoding import check_options, check_scheduler, encode_missing

    check_options(args.workers, args.scheduler, args.limit, args.connect_timeout)  # before any work
    if args.scheduler is not None:
        check_scheduler(args.scheduler, args.connect_timeout)
    memory = open_memory(args)
    report = encode_missing(memory, workers=args.workers, scheduler=args.scheduler,
                            limit=args.limit, connect_timeout=args.connect_timeout)
    print(report.summary())
    if report.missing:
        return 0
    memory.prepare_all()    # indexes prepared from the store, read lazily, or loaded as saved
    print(f"{memory.name}: {len(memory)} cases encoded and indexed for {', '.join(memory.strategies)}")
    if memory.read_only:
        print(f"note: {memory.root} is read-only: the new encodings were not cached", file=sys.stderr)
    return 0


def _add_cache(sub) -> None:
    p = sub.add_parser("cache", help="check or delete a library's representation cache")
    csub = p.add_subparsers(dest="cache_command", required=True, parser_class=Parser)
    q = csub.add_parser("verify", help="SQLite's quick_check and a decode of every stored "
                        "representation, reading only; exit status 1 when damaged")
    q.add_argument("library")
    q = csub.add_parser("clear", help="delete the cache and damaged copies set aside (it is "
                        "rebuilt on use; cases and feedback are kept)")
    q.add_argument("library")
    p.set_defaults(handler=cmd_cache)


def cmd_cache(args: argparse.Namespace) -> int:
    from cbr.library import read_manifest
    from cbr.store import STORE_NAME, Store, cache_files

    root = Path(args.library)
    read_manifest(root)   # a library folder, or one clear line
    path = root / STORE_NAME
    if args.cache_command == "clear":
        files = cache_files(path)
        for f in files:
            f.unlink()
        print(f"removed {len(files)} file(s): {', '.join(f.name for f in files) or 'no cache'}")
        return 0
    if not path.exists():
        print(f"no cache at {path} (it is built on first use)")
        return 0
    store = Store(path, read_only=True)
    problems = store.verify()
    if problems:
        print(f"cache damaged: {path}: {'; '.join(problems)}; `vcbr cache clear {root}` deletes "
              "it (it is rebuilt on use)")
        return 1
    print(f"cache ok: {path}: {store.count()} representations, "
          f"{path.stat().st_size / 2**20:.1f} MiB")
    return 0


PARSERS = {"encode": _add_encode, "cache": _add_cache}


def register(subparsers, *names: str) -> None:
    """Add the commands ``names`` of this module (default: all of them) to ``subparsers``."""
    for name in names or PARSERS:
        PARSERS[name](subparsers)
