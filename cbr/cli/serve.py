"""``vcbr serve``: a library over HTTP (retrieve, retain, explain, a page) within the limits its
flags set; the app is cbr/service/. Without the serve extra, or with a flag out of range or an
empty token: one line, exit status 2.

The token comes from ``--token-file PATH``, ``$VCBR_TOKEN`` or ``--token T``; the last is in the
process's command line, which every user of the machine can read (``ps``), so it is kept for
scripts but warned about."""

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
    token = p.add_mutually_exclusive_group()
    token.add_argument("--token-file", metavar="PATH", help="require 'Authorization: Bearer TOKEN' on "
                       "every request for data, TOKEN being the file's first line (default: $VCBR_TOKEN; "
                       "neither set: no token; an empty one is refused)")
    token.add_argument("--token", help="the same with TOKEN on the command line, where other users of "
                       "the machine can read it (ps): prefer --token-file or $VCBR_TOKEN")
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
    p.add_argument("--scheduler", metavar="ADDRESS", help="keep the indexes on the workers of this Dask "
                   "cluster, each scoring its shard (tcp://host:8786; the cluster extra; docs/scaling.md)")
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
    if args.scheduler is not None:
        from cbr.shards import check_address

        check_address(args.scheduler)         # at once, not after the library has been opened
    token, where = token_from(args.token, args.token_file, os.environ.get("VCBR_TOKEN"))
    check_token(token, where)
    limits = Limits(max_body=int(args.max_upload_mb * 1024 * 1024), max_pixels=args.max_pixels,
                    keep_bytes=int(args.keep_mb * 1024 * 1024))
    network = Network(allow_hosts=list(args.allow_host), allow_origins=list(args.allow_origin),
                      header_timeout=args.header_timeout, body_timeout=args.body_timeout,
                      idle_timeout=args.idle_timeout, max_connections=args.max_connections,
                      min_body_rate=args.min_body_rate)
    for warning in token_warnings(where, args.token_file):
        print(warning, file=sys.stderr)
    return serve(args.library, args.config, args.host, args.port, token, limits, args.keep,
                 args.access_log, network, scheduler=args.scheduler)


TOKEN_WARNING = ("vcbr serve: warning: --token is visible to other users of this machine (ps); "
                 "use --token-file PATH or VCBR_TOKEN instead")
#: a token file larger than this is not a token file (a path given by mistake)
MAX_TOKEN_FILE = 4096


def token_from(flag: str | None, path: str | None, env: str | None) -> tuple[str | None, str]:
    """(the token, where it came from): ``--token``, else the one line of ``--token-file`` (its
    line ending and surrounding blanks dropped), else ``$VCBR_TOKEN``; (None, "") when none is
    set. A file that cannot be read, is large or holds more than one line is one line's error."""
    if flag is not None:
        return flag, "--token"
    if path is not None:
        where = f"--token-file {path}"
        try:
            with open(path, "rb") as f:
                data = f.read(MAX_TOKEN_FILE + 1)
        except OSError as exc:
            raise InputError(f"{where}: cannot be read: {exc.strerror or exc}") from None
        if len(data) > MAX_TOKEN_FILE:
            raise InputError(f"{where}: over {MAX_TOKEN_FILE} bytes; it should hold the token alone")
        lines = [line.strip() for line in data.decode("latin-1").splitlines() if line.strip()]
        if len(lines) > 1:
            raise InputError(f"{where}: holds {len(lines)} lines; it should hold the token alone")
        return (lines[0] if lines else ""), where
    if env is not None:
        return env, "VCBR_TOKEN"
    return None, ""


def token_warnings(where: str, path: str | None) -> list[str]:
    """One line for each way the token given is readable by others: on the command line, or in
    a file other users may read."""
    import os
    import stat

    if where == "--token":
        return [TOKEN_WARNING]
    if path is not None:
        try:
            mode = os.stat(path).st_mode
        except OSError:
            return []
        if mode & (stat.S_IRGRP | stat.S_IROTH):
            return [f"vcbr serve: warning: --token-file {path} is readable by other users of this "
                    f"machine: chmod 600 {path}"]
    return []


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
