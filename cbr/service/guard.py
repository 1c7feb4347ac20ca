"""Who may talk to the service through a browser: the Host and Origin checks (docs/security.md).

A web page of any site can make the visitor's browser send requests to ``127.0.0.1:8000``:
a form POST or a multipart ``fetch`` needs no preflight, so without a token it could retain,
relabel or delete cases; and by DNS rebinding (a name of the attacker's that resolves to
127.0.0.1) the page becomes same-origin with the service and reads everything. ``HostGuard``
answers both, before any route runs and before the body is read:

- the ``Host`` header must name an allowed host: the loopback names (``127.0.0.1``,
  ``localhost``, ``::1``), the address the server binds, and each ``--allow-host``; when it binds
  every address (``0.0.0.0``, ``::``) any IP address is allowed too (an address cannot be
  rebound: only a name can). Otherwise 421, one line.
- a request with an ``Origin`` header must come from the service's own origin (``http``, and the
  ``host:port`` of the Origin equal to the Host header: the service speaks plain HTTP, so an
  ``https://`` Origin is another page's) or an ``--allow-origin`` (of any scheme, such as a TLS
  proxy's ``https://`` origin); otherwise 403.
  This covers every method: writes (the forged form) and reads. A write without an Origin but
  with ``Sec-Fetch-Site: cross-site`` or ``same-site`` (a browser's own word that another site
  sent it) is refused as well.

>>> split_host("[::1]:8000"), split_host("LocalHost.:80"), split_host("a b")
(('::1', 8000), ('localhost', 80), None)
>>> g = HostGuard(None, bind="127.0.0.1")
>>> g.host_allowed("localhost"), g.host_allowed("evil.example"), g.host_allowed("10.0.0.1")
(True, False, False)
>>> g.origin_allowed("http://127.0.0.1:8000", "127.0.0.1:8000"), g.origin_allowed("http://evil.example", "127.0.0.1:8000")
(True, False)
>>> g.origin_allowed("https://127.0.0.1:8000", "127.0.0.1:8000")
False
>>> HostGuard(None, bind="0.0.0.0").host_allowed("192.168.1.20")
True
"""

from __future__ import annotations

import ipaddress
import re
from typing import Iterable
from urllib.parse import urlsplit

from starlette.responses import JSONResponse
from starlette.types import ASGIApp, Receive, Scope, Send

LOOPBACK_NAMES = ("127.0.0.1", "localhost", "::1")
WILDCARDS = ("0.0.0.0", "::", "")
UNSAFE = {"POST", "PUT", "PATCH", "DELETE"}
_NAME = re.compile(r"^[a-z0-9_.-]{1,253}$")
_DEFAULT_PORTS = {"http": 80, "https": 443}


def split_host(value: str, default_port: int | None = None) -> tuple[str, int | None] | None:
    """(lower-case name without a final dot, port) of a Host header's value, or None if it is
    not a host name, an IPv4 address or a bracketed IPv6 address with an optional port."""
    value = value.strip().lower()
    port: int | None = default_port
    if value.startswith("["):
        end = value.find("]")
        if end < 0:
            return None
        name, rest = value[1:end], value[end + 1:]
        try:
            ipaddress.IPv6Address(name)
        except ValueError:
            return None
    else:
        name, sep, rest = value.partition(":")
        rest = sep + rest
        if not _NAME.match(name):
            return None
    if rest:
        if not rest.startswith(":") or not rest[1:].isdigit() or not 0 < int(rest[1:]) < 65536:
            return None
        port = int(rest[1:])
    name = name.rstrip(".")
    return (name, port) if name else None


def _is_ip(name: str) -> bool:
    try:
        ipaddress.ip_address(name)
        return True
    except ValueError:
        return False


def _norm_name(name: str) -> str:
    name = name.strip().lower()
    if name.startswith("[") and name.endswith("]"):
        name = name[1:-1]
    return name.rstrip(".")


def _origin_key(origin: str) -> tuple[str, str, int] | None:
    """(scheme, host, port) of an Origin value (``null`` and anything malformed: None)."""
    try:
        parts = urlsplit(origin.strip())
        if parts.scheme not in _DEFAULT_PORTS or not parts.hostname or parts.path not in ("", "/") \
                or parts.query or parts.fragment or parts.username is not None:
            return None
        port = parts.port or _DEFAULT_PORTS[parts.scheme]
    except ValueError:
        return None
    return parts.scheme, _norm_name(parts.hostname), port


def check_allowed(bind: str, hosts: Iterable[str], origins: Iterable[str]) -> None:
    """An ``InputError`` naming the first ``--allow-host`` that is not a host name or address, or
    ``--allow-origin`` that is not an origin (``http://name:port``)."""
    from cbr.errors import InputError

    for h in hosts:
        found = split_host(h if not _is_ip(h) or ":" not in h else f"[{h}]")
        if found is None or found[1] is not None:
            raise InputError(f"--allow-host {h!r} is not a host name or address (no port, no scheme)")
    for o in origins:
        if _origin_key(o) is None:
            raise InputError(f"--allow-origin {o!r} is not an origin such as http://name:port")


class HostGuard:
    """The ASGI middleware of the Host and Origin checks (the module's docstring)."""

    def __init__(self, app: ASGIApp, bind: str = "127.0.0.1", hosts: Iterable[str] = (),
                 origins: Iterable[str] = ()):
        self.app = app
        bind = _norm_name(bind)
        self.any_ip = bind in WILDCARDS
        self.hosts = {_norm_name(h) for h in (*LOOPBACK_NAMES, *hosts)} | ({bind} if not self.any_ip else set())
        self.origins = set()
        for o in origins:
            key = _origin_key(o)
            if key is None:
                raise ValueError(f"--allow-origin {o!r} is not an origin such as http://name:port")
            self.origins.add(key)

    def host_allowed(self, name: str) -> bool:
        return name in self.hosts or (self.any_ip and _is_ip(name))

    def origin_allowed(self, origin: str, host: str | None) -> bool:
        key = _origin_key(origin)
        if key is None:
            return False
        if key in self.origins:
            return True
        if host is None:
            return False
        if key[0] != "http":        # the service speaks plain HTTP: https://itself is not its page
            return False
        own = split_host(host, _DEFAULT_PORTS["http"])
        return own is not None and own == (key[1], key[2])

    def refusal(self, scope: Scope) -> tuple[int, str] | None:
        """(status, one line) when the request is refused, else None."""
        headers: dict[bytes, bytes] = {}
        for k, v in scope.get("headers") or []:
            if k in (b"host", b"origin", b"sec-fetch-site"):
                if k in headers:
                    return 400, f"the request has two {k.decode().title()} headers"
                headers[k] = v
        host = headers.get(b"host", b"").decode("latin-1") or None
        if host is not None:
            found = split_host(host)
            if found is None:
                return 400, "a malformed Host header"
            if not self.host_allowed(found[0]):
                return 421, (f"the Host header names {found[0]!r}, not a name this service answers to "
                             "(vcbr serve --allow-host NAME adds one; docs/security.md)")
        origin = headers.get(b"origin", b"").decode("latin-1") or None
        if origin is not None and not self.origin_allowed(origin, host):
            return 403, (f"a request from the web page of another origin ({origin[:100]!r}) is refused "
                         "(vcbr serve --allow-origin ORIGIN allows one; docs/security.md)")
        site = headers.get(b"sec-fetch-site", b"").decode("latin-1").strip().lower()
        if origin is None and scope.get("method") in UNSAFE and site in ("cross-site", "same-site"):
            return 403, f"a write sent by the web page of another site (Sec-Fetch-Site: {site}) is refused"
        return None

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] in ("http", "websocket"):
            refused = self.refusal(scope)
            if refused is not None:
                if scope["type"] == "websocket":
                    await send({"type": "websocket.close", "code": 1008})
                    return
                await JSONResponse({"detail": refused[1]}, status_code=refused[0])(scope, receive, send)
                return
        await self.app(scope, receive, send)
