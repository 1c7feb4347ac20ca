"""``GET /metrics``: the service in the Prometheus text format (prometheus-client, the serve
extra), for a scraper or a dashboard.

- ``vcbr_requests_total{method, route, status}``: requests answered, by route template
  (``/cases/{case_id:path}``, never the path itself, so the label set stays bounded);
- ``vcbr_request_seconds{method, route}``: a latency histogram per route, from the request's
  head to the last byte of the answer;
- ``vcbr_cases``, ``vcbr_index_segments{strategy}``, ``vcbr_index_merges_total``: the memory;
- ``vcbr_resident_bytes``, ``vcbr_peak_resident_bytes``: this process's memory (and the
  ``process_*`` figures prometheus-client gives on Linux).

The timing is an ASGI middleware (``Timing``) outside the routes; the memory's figures are read
when scraped (``MemoryCollector``), without the memory's lock (a count and a list's length).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any, Iterator

from prometheus_client import CONTENT_TYPE_LATEST, CollectorRegistry, Counter, Histogram, generate_latest
from prometheus_client.core import CounterMetricFamily, GaugeMetricFamily
from prometheus_client.process_collector import ProcessCollector
from starlette.types import ASGIApp, Message, Receive, Scope, Send

#: latency buckets (seconds): a retrieval takes tens of ms to seconds, a retain about one
METHODS = frozenset({"GET", "HEAD", "POST", "PUT", "PATCH", "DELETE", "OPTIONS"})
BUCKETS = (0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0, 60.0)
__all__ = ["CONTENT_TYPE_LATEST", "Metrics", "Timing"]


class MemoryCollector:
    """The memory's figures, read at each scrape."""

    def __init__(self, state: Any):
        self.state = state

    def collect(self) -> Iterator[Any]:
        memory = self.state.memory
        yield GaugeMetricFamily("vcbr_cases", "Cases in the memory", value=len(memory.caseset))
        segs = GaugeMetricFamily("vcbr_index_segments", "Segments of each strategy's index",
                                 labels=["strategy"])
        for name, index in list(memory.retriever.indexes.items()):
            segs.add_metric([name], len(index.segments))
        yield segs
        yield CounterMetricFamily("vcbr_index_merges", "Background merges of index segments done",
                                  value=getattr(self.state, "compactions", 0))
        now, peak = _resident()
        yield GaugeMetricFamily("vcbr_resident_bytes", "Resident memory of the process", value=now)
        yield GaugeMetricFamily("vcbr_peak_resident_bytes", "Peak resident memory of the process",
                                value=peak)


def _resident() -> tuple[float, float]:
    """(VmRSS, VmHWM) in bytes from /proc/self/status (0 where it is not there)."""
    out = {"VmRSS:": 0.0, "VmHWM:": 0.0}
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            key = line.split(":", 1)[0] + ":"
            if key in out:
                out[key] = float(line.split()[1]) * 1024
    except OSError:
        pass
    return out["VmRSS:"], out["VmHWM:"]


class Metrics:
    """One service's registry (not the global one: two apps in a process stay apart)."""

    def __init__(self, state: Any):
        self.registry = CollectorRegistry()
        self.requests = Counter("vcbr_requests", "Requests answered", ["method", "route", "status"],
                                registry=self.registry)
        self.seconds = Histogram("vcbr_request_seconds", "Request latency, head to last byte",
                                 ["method", "route"], buckets=BUCKETS, registry=self.registry)
        self.registry.register(MemoryCollector(state))
        ProcessCollector(registry=self.registry)

    def observe(self, method: str, route: str, status: int, seconds: float) -> None:
        # any client may send any method name: a label from outside HTTP's few is "other", so
        # the series stay bounded (as routes are by template)
        method = method if method in METHODS else "other"
        self.requests.labels(method, route, str(status)).inc()
        self.seconds.labels(method, route).observe(seconds)

    def text(self) -> bytes:
        return generate_latest(self.registry)


class Timing:
    """ASGI middleware: each HTTP request's route template, status and latency into ``metrics``;
    a path no route matched counts as ``unmatched``."""

    def __init__(self, app: ASGIApp, metrics: Metrics):
        self.app, self.metrics = app, metrics

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        t = time.perf_counter()
        status = 500

        async def sending(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = int(message["status"])
            await send(message)

        try:
            await self.app(scope, receive, sending)
        finally:
            route = getattr(scope.get("route"), "path", None) or "unmatched"
            self.metrics.observe(scope.get("method", ""), route, status, time.perf_counter() - t)
