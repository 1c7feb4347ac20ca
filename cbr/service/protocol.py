"""The HTTP/1.1 connection of ``vcbr serve``: uvicorn's h11 protocol with the bounds it lacks.

uvicorn closes a keep-alive connection idle for ``timeout_keep_alive`` seconds after a response,
but puts no time limit on a request's head or body: a client that opens a socket and sends
nothing, or a header a byte at a time (slowloris), holds it for ever, and a few hundred such
sockets hold the server's file descriptors and memory. ``protocol_class`` makes a subclass that

- closes a connection whose request head (request line and headers) is not complete within
  ``header_timeout`` seconds of the connection, or of the end of the previous response
  (408 with one JSON line when part of a head came, else closed silently);
- closes a connection whose request body is not complete within ``body_timeout`` seconds of
  its head (a body sent slower than any real upload);
- refuses a connection beyond ``max_connections`` open at once (503, one JSON line, closed)
  instead of holding it;
- answers a request h11 cannot parse with 400 and one JSON line (uvicorn: plain text).

Header size is bounded by h11 itself (``h11_max_incomplete_event_size``, 16 kB by default:
a larger head is a 400).
"""

from __future__ import annotations

import asyncio
import http
import json
from typing import Any

import h11
from uvicorn.protocols.http.h11_impl import H11Protocol


def raw_response(status: int, detail: str) -> bytes:
    """A complete HTTP/1.1 response that closes the connection: ``{"detail": ...}``."""
    body = json.dumps({"detail": detail}).encode()
    phrase = http.HTTPStatus(status).phrase
    return (f"HTTP/1.1 {status} {phrase}\r\ncontent-type: application/json\r\n"
            f"content-length: {len(body)}\r\nconnection: close\r\n\r\n").encode() + body


class BoundedH11Protocol(H11Protocol):
    """uvicorn's h11 protocol with header and body timeouts and a connection cap (class
    attributes, set by ``protocol_class``)."""

    header_timeout: float = 5.0
    body_timeout: float = 120.0
    max_connections: int = 256

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        self._timer: asyncio.TimerHandle | None = None
        self._waiting: str | None = None
        super().connection_made(transport)
        if len(self.connections) > self.max_connections:
            self._close_with(503, f"the server holds {self.max_connections} connections already "
                                  "(--max-connections); try again")
            return
        self._follow()

    def data_received(self, data: bytes) -> None:
        super().data_received(data)
        self._follow()

    def on_response_complete(self) -> None:
        super().on_response_complete()
        self._follow()

    def connection_lost(self, exc: Exception | None) -> None:
        self._cancel()
        super().connection_lost(exc)

    def send_400_response(self, msg: str) -> None:
        self._close_with(400, "an invalid HTTP request (malformed, or a request head over "
                              f"{getattr(self.conn, '_max_incomplete_event_size', 16384)} bytes)")

    # -- the timers ------------------------------------------------------------------------
    def _follow(self) -> None:
        """Arm the timer of what the connection waits for from the client, or none."""
        if self.transport is None or self.transport.is_closing():
            self._cancel()
            return
        state = self.conn.their_state
        waiting = "head" if state is h11.IDLE else "body" if state is h11.SEND_BODY else None
        if waiting == self._waiting:
            return
        self._cancel()
        if waiting is not None:
            delay = self.header_timeout if waiting == "head" else self.body_timeout
            self._timer = self.loop.call_later(delay, self._expired, waiting)
            self._waiting = waiting

    def _cancel(self) -> None:
        timer = getattr(self, "_timer", None)
        if timer is not None:
            timer.cancel()
        self._timer = None
        self._waiting = None

    def _expired(self, waiting: str) -> None:
        self._timer = None
        if self.transport.is_closing():
            return
        if waiting == "head":
            if self.conn.trailing_data[0]:
                self._close_with(408, f"the request head was not complete within {self.header_timeout:g} s")
            else:
                self._close()
        else:
            self._close()       # the application may be reading the body: no response of ours

    def _close_with(self, status: int, detail: str) -> None:
        if not self.transport.is_closing():
            self.transport.write(raw_response(status, detail))
        self._close()

    def _close(self) -> None:
        self._cancel()
        try:
            self.conn.send(h11.ConnectionClosed())
        except h11.LocalProtocolError:
            pass
        self.transport.close()


def protocol_class(header_timeout: float = 5.0, body_timeout: float = 120.0,
                   max_connections: int = 256) -> type[BoundedH11Protocol]:
    """A ``BoundedH11Protocol`` subclass with these bounds, to pass as uvicorn's ``http``."""
    attrs: dict[str, Any] = {"header_timeout": float(header_timeout), "body_timeout": float(body_timeout),
                             "max_connections": int(max_connections)}
    return type("VcbrH11Protocol", (BoundedH11Protocol,), attrs)
