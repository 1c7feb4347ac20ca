"""Run the service: open the memory, make it warm, serve it with uvicorn within its bounds
(the Host and Origin checks, cbr/service/guard.py; header, body and idle timeouts and a
connection cap, cbr/service/protocol.py)."""

from __future__ import annotations

import ctypes
import ctypes.util
import ipaddress
import os
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from cbr.memory import CaseMemory
from cbr.service.state import Limits, ServiceState


def is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


@dataclass
class Network:
    """Who may connect and for how long (docs/security.md)."""

    allow_hosts: list[str] = field(default_factory=list)      # besides loopback and the bound host
    allow_origins: list[str] = field(default_factory=list)    # besides the service's own origin
    header_timeout: float = 5.0       # s for a request head, from the connection or last response
    body_timeout: float = 120.0       # s for a request body, from its head
    min_body_rate: float = 1024.0     # bytes/s a body must average, checked from 5 s after its head
    idle_timeout: int = 5             # s a keep-alive connection may stay idle
    max_connections: int = 256


#: glibc's M_MMAP_THRESHOLD, and the size from which blocks are mapped (returned when freed)
_M_MMAP_THRESHOLD = -3
MAP_FROM = 4 << 20


def map_large_blocks(size: int = MAP_FROM) -> bool:
    """Have glibc map every allocation of ``size`` bytes or more and unmap it when freed, instead
    of keeping it in a heap arena: decoding a large upload on a worker thread otherwise leaves
    tens of MB per thread held after the request (3 reuses of a 36 MP pair: +60 to +135 MB of RSS
    without, +0.3 MB with; 30 small retrievals took 9.3 s against 9.2 s). Not done when the
    ``MALLOC_MMAP_THRESHOLD_`` environment variable sets it, nor off glibc. Whether it was set."""
    if os.environ.get("MALLOC_MMAP_THRESHOLD_") is not None or not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        return bool(libc.mallopt(_M_MMAP_THRESHOLD, int(size)))
    except (OSError, AttributeError):
        return False


def build(library: str | Path, config: str | Path | None = None, token: str | None = None,
          limits: Limits | None = None, keep: int = 128, show_progress: bool = True,
          host: str = "127.0.0.1", network: Network | None = None, scheduler: str | None = None):
    """(the app, its state): the memory opened and warm (indexes loaded or prepared, selector,
    calibration), ready for its first request; with ``scheduler``, its indexes sharded on that
    Dask cluster's workers (cbr/shards.py)."""
    from cbr.service.app import create_app

    network = network or Network()
    # a bad manifest entry is left out and reported (/health degraded), as while running
    memory = CaseMemory.open(library, config=config, show_progress=show_progress, strict=False)
    if scheduler is not None:
        from cbr.shards import connect, shard

        workers = shard(memory, connect(scheduler))
        print(f"vcbr serve: the indexes are sharded on {len(workers)} workers of {scheduler}",
              file=sys.stderr, flush=True)
    state = ServiceState(memory, limits=limits, token=token, keep=keep)
    state.warm()
    return create_app(state, host, network.allow_hosts, network.allow_origins), state


def one_library_thread() -> None:
    """OpenCV's and BLAS's own thread pools down to one thread in this process. The service
    already runs each request on a thread of its own and a retrieval's strategies side by side
    (cbr/representations.py); those pools on top of that oversubscribed the two cores, their
    idle threads spinning: a served retrieval took about 1.3 s of CPU, 1.0 s without them
    (docs/serve.md)."""
    import cv2
    from threadpoolctl import threadpool_limits

    cv2.setNumThreads(1)
    threadpool_limits(limits=1)


def _exit_on_term(signum: int, frame) -> None:
    raise SystemExit(0)


def serve(library: str | Path, config: str | Path | None = None, host: str = "127.0.0.1",
          port: int = 8000, token: str | None = None, limits: Limits | None = None, keep: int = 128,
          access_log: bool = False, network: Network | None = None,
          scheduler: str | None = None) -> int:
    import uvicorn

    from cbr.service.protocol import protocol_class

    network = network or Network()
    map_large_blocks()          # before any worker thread has its heap
    one_library_thread()
    t0 = time.perf_counter()
    app, state = build(library, config, token, limits, keep, host=host, network=network,
                       scheduler=scheduler)
    memory = state.memory
    if not is_loopback(host) and token is None:
        print(f"vcbr serve: warning: serving {host} without --token: anyone who can reach port {port} "
              "can read and change the library", file=sys.stderr)
    print(f"vcbr serve: {memory.name} ({len(memory)} cases, {', '.join(memory.strategies)}) warm in "
          f"{time.perf_counter() - t0:.1f} s; http://{host}:{port}/ (API docs /docs)"
          f"{'; bearer token required' if token else ''}", file=sys.stderr, flush=True)
    if threading.current_thread() is threading.main_thread():
        # uvicorn shuts down gracefully on SIGTERM, then raises the signal again with the handler
        # it found: the default one ended the process there, before the finally below (its
        # explanation folder was left in the temporary folder). Ours exits through it.
        signal.signal(signal.SIGTERM, _exit_on_term)
    try:
        uvicorn.run(app, host=host, port=port, log_level="warning", access_log=access_log,
                    timeout_graceful_shutdown=5, timeout_keep_alive=network.idle_timeout,
                    http=protocol_class(network.header_timeout, network.body_timeout,
                                        network.max_connections, network.min_body_rate))
    finally:
        state.close()
    return 0
