"""The ``vcbr`` command line, the top layer: the only code that sees an argparse ``Namespace``;
every command calls library functions with typed arguments.

This module assembles the parser (the global flags, then each command from the module of its
group, which adds its arguments beside its handler) and runs a command:

- importing.py: init, import, validate;
- library.py: info, retain, remove, relabel, generate;
- cache.py: encode, cache verify / clear;
- retrieval.py: retrieve, explain;  video.py: segment (a recording cut into skills);
- evaluation.py: evaluate (the protocols and the run: cbr/evaluation/suite.py);
- meta.py: meta fit / show;
- bench.py: bench;  serve.py: serve;
- common.py: what they share (the parser class, opening the library, reading a target).

Bad input: one line on stderr, exit status 2, no traceback, nothing changed. An unexpected
exception (a bug) is one line too, with exit status 70; ``-vv`` prints its traceback. ``-v``
shows diagnostics (logging at INFO, ``-vv`` DEBUG), ``-q`` only errors.
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path
from typing import Sequence

from cbr import __version__
from cbr.cli import bench, cache, evaluation, importing, library, meta, retrieval, serve, video
from cbr.cli.common import Parser
from cbr.errors import VCBRError

#: Each command and the module that registers and runs it, in the order ``vcbr --help`` lists them.
COMMANDS = {"init": importing, "import": importing, "validate": importing,
            "retrieve": retrieval, "retain": library, "remove": library, "relabel": library,
            "encode": cache, "info": library, "cache": cache, "evaluate": evaluation,
            "generate": library, "bench": bench, "serve": serve, "explain": retrieval, "segment": video,
            "meta": meta}

INTERNAL_ERROR = 70  # EX_SOFTWARE

#: ``vcbr --help``'s epilog: the exit statuses (docs/cli.md has them with examples)
EXIT_STATUSES = """exit status:
  0    done
  1    done, and it found a problem it reports: a missed target (bench --check), a damaged
       cache (cache verify), bad entries left out (import)
  2    bad input: a usage error, or a library, image, config or argument that cannot be used
       (one line on stderr; nothing changed)
  70   internal error, a bug: one line on stderr (-vv prints the traceback); please report it
  130  interrupted (Ctrl-C)"""


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="vcbr", description="Visual case-based reasoning over skill demonstrations.",
                    epilog=EXIT_STATUSES, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"vcbr (visual-cbr) {__version__}")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more diagnostics (-vv: debug)")
    parser.add_argument("-q", "--quiet", action="store_true", help="errors only")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for name, group in COMMANDS.items():
        group.register(sub, name)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    level = logging.ERROR if args.quiet else (logging.WARNING, logging.INFO, logging.DEBUG)[min(args.verbose, 2)]
    logging.basicConfig(level=level, format="vcbr: %(levelname)s: %(message)s", stream=sys.stderr)
    try:
        status = args.handler(args)
        for path, data in getattr(args, "pending_files", []) if status == 0 else []:
            Path(path).write_bytes(data)        # a figure of a command that failed is not left
        return status
    except VCBRError as exc:
        print(f"vcbr: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"vcbr: error: {exc.strerror or exc}: {exc.filename or ''}".rstrip(": "), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("vcbr: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug: still one line (the traceback with -vv)
        logging.getLogger("vcbr").debug("traceback", exc_info=True)
        first = (str(exc).splitlines() or [""])[0][:300]
        print(f"vcbr: internal error (please report it): {type(exc).__name__}: {first}",
              file=sys.stderr)
        return INTERNAL_ERROR
