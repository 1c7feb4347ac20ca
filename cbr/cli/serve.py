"""``vcbr serve``: a library over HTTP (retrieve, retain, explain, a page) within the limits its
flags set; the app is cbr/service/. Without the serve extra: one line, exit status 2."""

from __future__ import annotations

import argparse
import sys

from cbr.cli.common import add_config_arg
from cbr.errors import InputError


def serve_extra() -> bool:
    """Whether the serve extra is installed; if not, says how to install it (stderr)."""
    from cbr.service import EXTRA_HINT, missing_extra

    if missing_extra() is not None:
        print(EXTRA_HINT, file=sys.stderr)
        return False
    return True


def _add_serve(sub) -> None:
    p = sub.add_parser("serve", help="serve a library over HTTP: retrieve, retain, explain, a page")
    p.add_argument("library")
    add_config_arg(p)
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1: this machine only)")
    p.add_argument("--port", type=int, default=8000)
    p.add_argument("--token", help="require 'Authorization: Bearer TOKEN' on every request "
                   "(default: $VCBR_TOKEN; none: no token)")
    p.add_argument("--max-upload-mb", type=float, default=32.0, help="largest request body (default 32)")
    p.add_argument("--max-pixels", type=int, default=40_000_000, help="largest image (default 40 MP)")
    p.add_argument("--keep", type=int, default=128, help="recent retrievals kept for reuse, revise and "
                   "explain (default 128)")
    p.add_argument("--access-log", action="store_true", help="log every request")
    p.set_defaults(handler=cmd_serve)


def cmd_serve(args: argparse.Namespace) -> int:
    import os

    if not serve_extra():
        return 2
    from cbr.service.server import serve
    from cbr.service.state import Limits

    if not 0 <= args.port <= 65535:
        raise InputError(f"--port must be 0..65535, not {args.port}")
    if args.max_upload_mb <= 0 or args.max_pixels <= 0 or args.keep < 1:
        raise InputError("--max-upload-mb, --max-pixels and --keep must be positive")
    token = args.token if args.token is not None else os.environ.get("VCBR_TOKEN")
    limits = Limits(max_body=int(args.max_upload_mb * 1024 * 1024), max_pixels=args.max_pixels)
    return serve(args.library, args.config, args.host, args.port, token or None, limits, args.keep,
                 args.access_log)


PARSERS = {"serve": _add_serve}


def register(subparsers, *names: str) -> None:
    """Add the commands ``names`` of this module (default: all of them) to ``subparsers``."""
    for name in names or PARSERS:
        PARSERS[name](subparsers)
