"""Run the service: open the memory, make it warm, serve it with uvicorn."""

from __future__ import annotations

import ipaddress
import sys
import time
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


def build(library: str | Path, config: str | Path | None = None, token: str | None = None,
          limits: Limits | None = None, keep: int = 128, show_progress: bool = True):
    """(the app, its state): the memory opened and warm (indexes loaded or prepared, selector,
    calibration), ready for its first request."""
    from cbr.service.app import create_app

    memory = CaseMemory.open(library, config=config, show_progress=show_progress)
    state = ServiceState(memory, limits=limits, token=token, keep=keep)
    state.warm()
    return create_app(state), state


def serve(library: str | Path, config: str | Path | None = None, host: str = "127.0.0.1",
          port: int = 8000, token: str | None = None, limits: Limits | None = None, keep: int = 128,
          access_log: bool = False) -> int:
    import uvicorn

    t0 = time.perf_counter()
    app, state = build(library, config, token, limits, keep)
    memory = state.memory
    if not is_loopback(host) and token is None:
        print(f"vcbr serve: warning: serving {host} without --token: anyone who can reach port {port} "
              "can read and change the library", file=sys.stderr)
    print(f"vcbr serve: {memory.name} ({len(memory)} cases, {', '.join(memory.strategies)}) warm in "
          f"{time.perf_counter() - t0:.1f} s; http://{host}:{port}/ (API docs /docs)"
          f"{'; bearer token required' if token else ''}", file=sys.stderr, flush=True)
    try:
        uvicorn.run(app, host=host, port=port, log_level="warning", access_log=access_log,
                    timeout_graceful_shutdown=5)
    finally:
        state.close()
    return 0
