"""GET /health (``public``: answered without the token, and then only the status and the case
count), GET /info and GET /metrics (the Prometheus text format, cbr/service/metrics.py)."""

from __future__ import annotations

import time
from collections import Counter

from fastapi import APIRouter, Request
from fastapi.responses import Response

from cbr import __version__
from cbr.segments import INDEX_DIR
from cbr.service.models import (AbstainInfo, CacheInfo, ConfigInfo, HealthOut, IndexInfo, InfoOut,
                                KeptInfo, LimitsInfo, StrategyInfo)
from cbr.service.routers.common import service
from cbr.service import uploads

router = APIRouter(tags=["info"])
public = APIRouter(tags=["info"])


def skipped(memory) -> dict[str, str]:
    """The cases the memory set aside (``CaseMemory.skipped``: id -> why), one line each."""
    found = getattr(memory, "skipped", None) or {}
    return {str(k): " ".join(str(v).split()) for k, v in dict(found).items()}


def unavailable(memory) -> str | None:
    """Why retrievals cannot be answered now, or None: an index whose shards sit on a Dask
    cluster that does not answer, or has no worker left (cbr/shards.py ``ShardedIndex.problem``)."""
    for index in memory.retriever.indexes.values():
        problem = getattr(index, "problem", None)
        why = problem() if problem is not None else None
        if why:
            return why
    return None


@public.get("/health", response_model=HealthOut, response_model_exclude_none=True,
            summary="Alive, how many cases, and (with the token, or none needed) how many are set aside; "
                    "503 when retrievals cannot be answered (a cluster gone)",
            responses={503: {"model": HealthOut, "description": "retrievals would fail (a cluster gone)"}})
def health(request: Request, response: Response) -> HealthOut:
    with service(request).reading() as memory:
        bad = skipped(memory)
        told = getattr(request.state, "authorised", True)
        down = unavailable(memory)
        if down:
            response.status_code = 503
        return HealthOut(status="unavailable" if down else "degraded" if bad else "ok", cases=len(memory),
                         skipped=len(bad) if told else None, reason=down if told else None)


@router.get("/info", response_model=InfoOut, summary="The library, its strategies, config and cache")
def info(request: Request) -> InfoOut:
    state = service(request)
    with state.reading() as memory:
        strategies = []
        for name, strategy in memory.strategies.items():
            index = memory.retriever.indexes[name]
            strategies.append(StrategyInfo(
                name=name, version=str(getattr(strategy, "version", "1")),
                params=_plain(strategy.get_params()),
                index=IndexInfo(segments=len(index.segments), rows=sum(s.rows for s in index.segments),
                                alive=sum(s.n_alive for s in index.segments),
                                loaded_from_disk=index.loaded_from_disk)))
        cfg = memory.config
        abstain = None if cfg.abstain is None else AbstainInfo(
            alpha=cfg.abstain.alpha, strategies=list(cfg.abstain.strategies or memory.strategies),
            min_similarity=dict(cfg.abstain.min_similarity))
        folder = memory.root / INDEX_DIR if memory.root is not None else None
        files = [f for f in folder.iterdir() if f.is_file()] if folder is not None and folder.is_dir() else []
        limits = state.limits
        return InfoOut(
            library=memory.name, path=str(memory.root) if memory.root else None, version=__version__,
            cases=len(memory), labels=dict(sorted(Counter(c.label for c in memory.cases).items())),
            strategies=strategies,
            config=ConfigInfo(source=cfg.source, combine=cfg.combine.method,
                              selector=cfg.selector.get("kind") if cfg.selector else None,
                              reuse=cfg.reuse.get("method") if cfg.reuse else None, abstain=abstain),
            cache=CacheInfo(path=None if memory.store.path == ":memory:" else memory.store.path,
                            representations=memory.store.count(),
                            index_dir=str(folder) if folder is not None else None,
                            index_files=len(files), index_bytes=sum(f.stat().st_size for f in files)),
            limits=LimitsInfo(max_body_bytes=limits.max_body, max_pixels=limits.max_pixels,
                              max_k=limits.max_k, max_batch=limits.max_batch, work_bytes=limits.work,
                              max_video_frames=uploads.VIDEO_MAX_FRAMES,
                              max_video_seconds=uploads.VIDEO_MAX_SECONDS),
            kept=KeptInfo(**state.retrievals.stats()), skipped=skipped(memory),
            auth=state.token is not None, uptime_s=time.time() - state.started,
            refreshes=state.refreshes)


@router.api_route("/metrics", methods=["GET", "HEAD"], response_class=Response,
                  summary="Request counts, latency histograms per route, the memory's cases and segments, "
                          "the process's memory (Prometheus text format)")
def metrics(request: Request) -> Response:
    from cbr.service.metrics import CONTENT_TYPE_LATEST

    return Response(request.app.state.metrics.text(), media_type=CONTENT_TYPE_LATEST)


def _plain(value):
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (str, int, float, bool)) or value is None:
        return value
    return str(value)
