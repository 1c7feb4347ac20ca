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
- answers 408 and closes a connection whose request body, ``body_grace`` seconds after its head
  and at every second from then on, has come at less than ``min_body_rate`` bytes a second on
  average (a byte every few seconds would otherwise hold a connection for the whole body
  timeout, and a few hundred such the connection cap); time in which the server itself stopped
  reading (uvicorn's flow control, the application not keeping up) is not counted;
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
    min_body_rate: float = 1024.0       # bytes a second, on average; 0: no minimum
    body_grace: float = 5.0             # seconds after the head before the rate is checked

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        self._timer: asyncio.TimerHandle | None = None
        self._rate_timer: asyncio.TimerHandle | None = None
        self._waiting: str | None = None
        self._body_bytes = 0
        self._body_time = 0.0          # seconds of the body's wait counted so far
        self._body_checked = 0.0
        super().connection_made(transport)
        if len(self.connections) > self.max_connections:
            self._close_with(503, f"the server holds {self.max_connections} connections already "
                                  "(--max-connections); try again")
            return
        self._follow()

    def data_received(self, data: bytes) -> None:
        if self._waiting == "body":
            self._body_bytes += len(data)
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
            if waiting == "body" and self.min_body_rate > 0:
                self._body_bytes, self._body_time = 0, 0.0
                self._body_checked = self.loop.time()
                self._rate_timer = self.loop.call_later(self.body_grace, self._check_rate)

    def _check_rate(self) -> None:
        """Cut a body coming slower than ``min_body_rate`` on average since its head (408)."""
        self._rate_timer = None
        if self._waiting != "body" or self.transport is None or self.transport.is_closing():
            return
        now = self.loop.time()
        if not getattr(getattr(self, "flow", None), "read_paused", False):
            self._body_time += now - self._body_checked      # paused by us: not the client's time
        self._body_checked = now
        if self._body_time >= self.body_grace and self._body_bytes < self.min_body_rate * self._body_time:
            self._refuse_body(f"the request body came at {self._body_bytes / self._body_time:.0f} bytes/s, "
                              f"slower than the {self.min_body_rate:g} bytes/s required (--min-body-rate)")
            return
        self._rate_timer = self.loop.call_later(1.0, self._check_rate)

    def _refuse_body(self, detail: str) -> None:
        """408 and closed, unless the application already began its answer (then closed only)."""
        cycle = getattr(self, "cycle", None)
        if cycle is not None and getattr(cycle, "response_started", False):
            self._close()
        else:
            self._close_with(408, detail)

    def _cancel(self) -> None:
        for name in ("_timer", "_rate_timer"):
            timer = getattr(self, name, None)
            if timer is not None:
                timer.cancel()
            setattr(self, name, None)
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
                   max_connections: int = 256, min_body_rate: float = 1024.0,
                   body_grace: float = 5.0) -> type[BoundedH11Protocol]:
    """A ``BoundedH11Protocol`` subclass with these bounds, to pass as uvicorn's ``http``."""
    attrs: dict[str, Any] = {"header_timeout": float(header_timeout), "body_timeout": float(body_timeout),
                             "max_connections": int(max_connections), "min_body_rate": float(min_body_rate),
                             "body_grace": float(body_grace)}
    return type("VcbrH11Protocol", (BoundedH11Protocol,), attrs)
