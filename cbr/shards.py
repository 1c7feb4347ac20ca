"""Retrieval sharded on a Dask cluster: the memory's index segments live on the workers, each
worker scores the segments it holds, and the scores come back to be ranked and fused.

``shard(memory, client)`` (or ``vcbr serve LIB --scheduler ADDRESS``) replaces each strategy's
index (cbr/segments.py) by a ``ShardedIndex``: the cases are cut into one run per worker, each
run prepared *on* its worker from representations sent in chunks (the first run by ``prepare``,
the others, for a strategy that prepares segments like another (``SegmentPrepared``), like the
first, so a sampled index keeps one set of feature classes) and kept there as a Dask
future; the calling process keeps only each segment's digests and alive mask. A query sends the
target's representation to every worker holding a segment, each scores its segments, and the
scores are put back in case order and tombstones dropped exactly as ``StrategyIndex.scores``
does, so ranking, fusion, abstention and confidence are computed by the same code over the same
numbers: the ranking is the one process's over the same segments (tests/test_livescale.py
checks it on a LocalCluster of two workers). Fusion normalises each strategy's scores over all
candidates, which needs every case's score (8 bytes a case: 80 kB at 10,000) rather than each
shard's top k; one strategy's ranking alone could merge top-k lists.

Writes go on as in one process: a retain's new cases become a segment prepared on the worker
holding the first one (like it), removals are tombstones; merges prepare their cases on a
worker. Nothing here is saved to ``.vcbr-index/`` (the worker's objects are not in this
process): a sharded memory prepares its shards at start. docs/scaling.md sizes it.
"""

from __future__ import annotations

import itertools
import logging
import re
import threading
from typing import Any, Sequence

import numpy as np

from cbr.errors import InputError, StoreError, VCBRError
from cbr.protocols import Representation, SegmentPrepared
from cbr.segments import Fetch, Segment, StrategyIndex

CHUNK = 64      # representations sent to a worker at a time
SCORE_TIMEOUT = 60.0   # seconds a query waits for a worker's scores
log = logging.getLogger(__name__)


def _prepare_on_worker(strategy: Any, chunks: Sequence[Sequence[Representation]], base: Any) -> Any:
    reps = [r for chunk in chunks for r in chunk]
    return strategy.prepare(reps) if base is None else strategy.prepare_like(reps, base)


def _score_on_worker(strategy: Any, rep: Representation, prepared: Any) -> np.ndarray:
    return np.asarray(strategy.similarity(rep, prepared), dtype=np.float64)


class ShardedIndex(StrategyIndex):
    """A ``StrategyIndex`` whose segments' prepared objects are Dask futures on the workers."""

    def __init__(self, strategy: Any, client: Any, workers: Sequence[str]):
        super().__init__(strategy, None)
        self.client, self.workers = client, list(workers)
        self._next = itertools.cycle(self.workers)
        self._tried_load = True          # never loaded from disk: prepared on the workers
        self._home: dict[Any, str] = {}  # the worker each segment's prepared object stays on

    def _remote(self, reps: Sequence[Representation], base: Any, worker: str) -> Any:
        from distributed import wait

        # hash=False: two chunks of equal content (duplicate cases) would share one key, and the
        # first released would cancel the other's task ("lost dependencies")
        chunks = [self.client.scatter(list(reps[i:i + CHUNK]), workers=[worker], hash=False)
                  for i in range(0, len(reps), CHUNK)]
        prepared = self.client.submit(_prepare_on_worker, self.strategy, chunks, base,
                                      workers=[worker], pure=False)
        wait([prepared])        # the chunks are released once it is made (and an error shows now)
        if prepared.status == "error":
            prepared.result()
        self._home[prepared.key] = worker
        return prepared

    def _prepare(self, digests: list[str], fetch: Fetch, start: int, end: int,
                 before: Sequence[Segment] = ()) -> Segment:
        like = self._like and before and start > 0
        worker = self._worker_of(before[0]) if like else next(self._next)
        prepared = self._remote(fetch(range(start, end)), before[0].prepared if like else None, worker)
        return Segment(list(digests[start:end]), prepared, np.ones(end - start, bool))

    def _worker_of(self, seg: Segment) -> str:
        return self._home.get(seg.prepared.key, self.workers[0])

    def _rebuild(self, digests: list[str], fetch: Fetch) -> bool:
        """One run of cases per worker: the first prepared whole, the others like it when the
        strategy prepares segments so (``SegmentPrepared``), else each on its own (exact for a
        ``decomposable`` strategy); one run for a strategy that is neither."""
        n = len(digests)
        self._set_like(n)
        runs = len(self.workers) if self.strategy.decomposable else 1
        edges = np.linspace(0, n, min(runs, max(n, 1)) + 1).astype(int)
        segments: list[Segment] = []
        for w, (lo, hi) in zip(self.workers, zip(edges[:-1], edges[1:])):
            if hi > lo:
                base = segments[0].prepared if segments and isinstance(self.strategy, SegmentPrepared) \
                    and self._like else None
                segments.append(Segment(list(digests[lo:hi]), self._remote(fetch(range(lo, hi)), base, w),
                                        np.ones(hi - lo, bool)))
        self.segments = segments
        return True

    def _merge(self, digests: list[str], fetch: Fetch, most: int | None) -> bool:
        return False          # the shards stay as cut: a merge would undo them

    def save(self) -> None:
        return None

    def scores(self, rep: Representation, digests: Sequence[str], fetch: Fetch) -> np.ndarray:
        segments = self.update(digests, fetch)
        if self._lost(segments):
            segments = self._recover(digests, fetch)
        try:
            return self._gather(rep, segments)
        except VCBRError:
            raise
        except Exception:      # a worker died while it scored: its shards went with it
            if not self._lost(segments):
                raise
            return self._gather(rep, self._recover(digests, fetch))

    def _gather(self, rep: Representation, segments: Sequence[Segment]) -> np.ndarray:
        # each segment scored where it is kept (never moved): the target goes to those workers
        from distributed import wait

        futures = [self.client.submit(_score_on_worker, self.strategy, rep, seg.prepared, pure=False,
                                      workers=[self._worker_of(seg)], allow_other_workers=False)
                   for seg in segments]
        try:                   # a worker stopped (still connected) would hold the query for ever
            wait(futures, timeout=SCORE_TIMEOUT)
        except TimeoutError:
            raise StoreError(f"strategy {self.strategy.name}: a worker of the Dask cluster did not "
                             f"answer in {SCORE_TIMEOUT:g} s") from None
        parts = []
        for seg, s in zip(segments, self.client.gather(futures)):
            if s.shape != (seg.rows,):
                raise InputError(f"strategy {self.strategy.name}: a shard gave {s.shape} scores "
                                 f"for {seg.rows} cases")
            parts.append(s[seg.alive])
        out = np.concatenate(parts) if parts else np.zeros(0)
        if not np.isfinite(out).all():
            raise InputError(f"strategy {self.strategy.name}: NaN or infinite scores from a shard")
        return out

    def _live(self) -> list[str]:
        try:
            workers = self.client.scheduler_info().get("workers")
        except Exception as exc:  # noqa: BLE001 - any failure to reach it is the same answer
            workers, why = None, f" ({type(exc).__name__})"
        else:
            why = ""
        if workers is None:    # the scheduler is gone: the client has no word of its workers
            raise StoreError(f"strategy {self.strategy.name}: the Dask scheduler does not answer{why}")
        return sorted(workers)

    def problem(self) -> str | None:
        """Why this index cannot score now (the scheduler gone, no worker left), or None: what
        GET /health reports."""
        try:
            live = self._live()
        except StoreError as exc:
            return str(exc)
        return None if live else f"strategy {self.strategy.name}: the Dask cluster has no worker left"

    def _lost(self, segments: Sequence[Segment]) -> bool:
        """Whether a segment's worker has left the cluster (or its object is gone): a score sent
        there would wait for that worker for ever."""
        live = set(self._live())
        return any(self._worker_of(seg) not in live or seg.prepared.status != "finished"
                   for seg in segments)

    def _recover(self, digests: Sequence[str], fetch: Fetch) -> list[Segment]:
        """The shards prepared again on the workers left (a worker restarted by its nanny is a
        new one), from the representations this process reads from the cache: nothing is lost
        while one worker answers; with none, one line (503 in the service)."""
        live = self._live()
        if not live:
            raise StoreError(f"strategy {self.strategy.name}: the Dask cluster has no worker left "
                             "to hold its shards")
        log.warning(f"strategy {self.strategy.name}: a worker holding its shards left the cluster; "
                    f"they are prepared again on the {len(live)} workers left")
        self.workers, self._next, self._home = live, itertools.cycle(live), {}
        self._rebuild(list(digests), fetch)
        return self.segments


def connect(address: str, timeout: float = 30.0) -> Any:
    """A ``dask.distributed.Client`` of the scheduler at ``address`` with at least one worker
    (the ``cluster`` extra); one line's ``InputError`` otherwise."""
    try:
        from distributed import Client
    except ImportError:
        raise InputError("sharded retrieval needs the cluster extra: pip install 'visual-cbr[cluster]'") from None
    check_address(address)
    outcome: dict[str, Any] = {}

    def _connect() -> None:       # on a thread: a peer that is not a scheduler may never answer
        try:
            client = Client(address, timeout=timeout)
            client.wait_for_workers(1, timeout=timeout)
            outcome["client"] = client
        except (OSError, TimeoutError, ValueError, MemoryError, Exception) as exc:  # noqa: B014
            outcome["error"] = exc     # MemoryError: a peer's bytes read as a frame length

    worker = threading.Thread(target=_connect, daemon=True)
    worker.start()
    worker.join(2 * timeout + 5)
    if "client" in outcome:
        return outcome["client"]
    exc = outcome.get("error")
    reason = f" ({type(exc).__name__}: {str(exc).splitlines()[0][:200] if str(exc) else ''})" if exc else \
        " (the peer accepted the connection but never answered as a Dask scheduler)"
    raise InputError(f"--scheduler {address}: no scheduler with a worker answered in {timeout:g} s{reason}")


ADDRESS = re.compile(r"^(tcp|tls|ucx|inproc)://[^\s/]+:(\d{1,5})$")


def check_address(address: str) -> None:
    """A scheduler address's form (``tcp://host:port``, port 1-65535), before anything is loaded."""
    m = ADDRESS.match(address or "")
    if not m or not 1 <= int(m.group(2)) <= 65535:
        raise InputError(f"--scheduler {address!r}: not a scheduler address; give tcp://HOST:PORT "
                         "(port 1-65535)")


def shard(memory: Any, client: Any) -> list[str]:
    """Put ``memory``'s indexes on ``client``'s workers (the module docstring); the workers
    used. The memory then retrieves, retains and removes as before."""
    workers = sorted(client.scheduler_info()["workers"])
    if not workers:
        raise InputError("the Dask cluster has no worker")
    retriever = memory.retriever
    for name, strategy in memory.strategies.items():
        retriever.indexes[name] = ShardedIndex(strategy, client, workers)
    retriever.prepare_all()
    return workers
