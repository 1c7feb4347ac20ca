"""``vcbr serve``: a library over HTTP (retrieve, retain, explain, a page) within the limits its
flags set; the app is cbr/service/. Without the serve extra, or with a flag out of range or an
empty token: one line, exit status 2."""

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
                   "(default: $VCBR_TOKEN; neither set: no token; an empty one is refused)")
    p.add_argument("--max-upload-mb", type=float, default=32.0, help="largest request body (default 32)")
    p.add_argument("--max-pixels", type=int, default=40_000_000, help="largest image (default 40 MP)")
    p.add_argument("--keep", type=int, default=128, help="recent retrievals kept for reuse, revise and "
                   "explain (default 128)")
    p.add_argument("--keep-mb", type=float, default=256.0, help="memory for the kept retrievals, all "
                   "together; the oldest are forgotten first (default 256, at least --max-upload-mb)")
    p.add_argument("--allow-host", action="append", default=[], metavar="NAME",
                   help="also answer requests whose Host header names NAME (repeatable; default: "
                   "127.0.0.1, localhost, ::1 and --host)")
    p.add_argument("--allow-origin", action="append", default=[], metavar="ORIGIN",
                   help="also accept requests from web pages of ORIGIN, e.g. http://lab-pc:8888 "
                   "(repeatable; default: the service's own page only)")
    p.add_argument("--header-timeout", type=float, default=5.0, help="seconds a client has to send a "
                   "request's head (default 5)")
    p.add_argument("--body-timeout", type=float, default=120.0, help="seconds a client has to send a "
                   "request's body (default 120)")
    p.add_argument("--min-body-rate", type=float, default=1024.0, help="bytes a second a request body "
                   "must average, checked from 5 s after its head; slower is answered 408 (default "
                   "1024; 0: no minimum)")
    p.add_argument("--idle-timeout", type=int, default=5, help="seconds a keep-alive connection may stay "
                   "idle (default 5)")
    p.add_argument("--max-connections", type=int, default=256, help="connections open at once; more are "
                   "refused with 503 (default 256)")
    p.add_argument("--access-log", action="store_true", help="log every request")
    p.set_defaults(handler=cmd_serve)


def cmd_serve(args: argparse.Namespace) -> int:
    import os

    if not serve_extra():
        return 2
    from cbr.service.guard import check_allowed
    from cbr.service.server import Network, serve
    from cbr.service.state import Limits

    if not 0 <= args.port <= 65535:
        raise InputError(f"--port must be 0..65535, not {args.port}")
    if not (args.max_upload_mb > 0 and args.max_pixels > 0 and args.keep >= 1 and args.keep_mb > 0):
        raise InputError("--max-upload-mb, --max-pixels, --keep and --keep-mb must be positive")
    if args.keep_mb < args.max_upload_mb:
        raise InputError(f"--keep-mb {args.keep_mb:g} is below --max-upload-mb {args.max_upload_mb:g}: "
                         "a retrieval could not be kept")
    if not 0 <= args.min_body_rate <= 1 << 30:       # NaN fails this too
        raise InputError(f"--min-body-rate must be 0..{1 << 30} bytes a second, not {args.min_body_rate:g}")
    if not (0 < args.header_timeout <= 3600 and 0 < args.body_timeout <= 86400 and 0 < args.idle_timeout <= 3600
            and args.max_connections >= 1):
        raise InputError("--header-timeout, --body-timeout, --idle-timeout and --max-connections must be "
                         "positive (timeouts at most an hour, a day for the body)")
    check_allowed(args.host, args.allow_host, args.allow_origin)
    token = args.token if args.token is not None else os.environ.get("VCBR_TOKEN")
    check_token(token, "--token" if args.token is not None else "VCBR_TOKEN")
    limits = Limits(max_body=int(args.max_upload_mb * 1024 * 1024), max_pixels=args.max_pixels,
                    keep_bytes=int(args.keep_mb * 1024 * 1024))
    network = Network(allow_hosts=list(args.allow_host), allow_origins=list(args.allow_origin),
                      header_timeout=args.header_timeout, body_timeout=args.body_timeout,
                      idle_timeout=args.idle_timeout, max_connections=args.max_connections,
                      min_body_rate=args.min_body_rate)
    return serve(args.library, args.config, args.host, args.port, token, limits, args.keep,
                 args.access_log, network)


def check_token(token: str | None, where: str) -> None:
    """A token is absent (None: no authentication) or printable ASCII without spaces; an empty
    or blank one is refused rather than taken to mean "no token"."""
    if token is None:
        return
    if not token.strip():
        raise InputError(f"{where} is empty: give a token, or unset it to serve without one")
    if not all(33 <= ord(ch) < 127 for ch in token):
        raise InputError(f"{where} must be printable ASCII without spaces (it is sent in an HTTP header)")


PARSERS = {"serve": _add_serve}


def register(subparsers, *names: str) -> None:
    """Add the commands ``names`` of this module (default: all of them) to ``subparsers``."""
    for name in names or PARSERS:
        PARSERS[name](subparsers)
