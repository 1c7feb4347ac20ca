"""Encoding a library's missing representations: in this process, on local worker processes
(``vcbr encode LIB --workers N``) or on a ``dask.distributed`` cluster (``--scheduler ADDRESS``).

The plan: for every configured strategy, the keys the store already holds
(``Store.stored_keys``); a case is work when one of its strategies' representations is missing.
A piece of work (a ``Job``) carries what a worker needs and nothing more: the strategies' names
and parameters (with the parameter hash the writer stores them under), the case's two image
files as bytes (read by this process and checked against the case's content hash) and its
problem fields (objects, features, parameters, action model). No memory, store or index is
ever pickled.

A worker builds each strategy once per process through the registry (and refuses to go on if
its parameter hash differs from the writer's: another version of visual-cbr or of a plugin),
decodes the bytes with ``decode_image``, the function an image file goes through in one
process, calls ``Strategy.encode`` and returns the representations' arrays. One writer, this
process, checks each against the layout its strategy declares and stores it with
``Store.put_many``, as one process does: so what is stored is byte for byte what one process
stores. (Arrays, not the store's ``.npz`` bytes, come back: decoding an archive to check it
cost the writer more than serialising it.) They are stored in batches as they arrive (``FLUSH_ITEMS``
results or ``FLUSH_SECONDS``, one SQLite transaction each). A run killed half-way keeps every
batch stored; a rerun encodes only what is missing, and a rerun with nothing missing starts no
worker and says so. ``limit`` stops after that many demonstrations (a time-boxed job).

The local workers are ``concurrent.futures.ProcessPoolExecutor`` processes started by
``spawn`` (a script calling ``encode_missing`` with ``workers`` needs the usual
``if __name__ == "__main__":`` guard). dask is the optional ``cluster`` extra, imported only when
a scheduler is given; its workers need visual-cbr and the plugins installed, not the
library's files, since the images travel with the work. docs/scaling.md says how to start a
cluster.
"""

from __future__ import annotations

import asyncio
import hashlib
import json
import logging
import math
import os
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor
from concurrent.futures import wait as wait_futures
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from multiprocessing import get_context
from typing import TYPE_CHECKING, Any, Iterable, Iterator, Sequence

import numpy as np
from tqdm import tqdm

from cbr.case import Case, Demonstration, ImageSource, decode_image
from cbr.errors import ConfigError, InputError, StoreError, VCBRError
from cbr.protocols import Representation, Strategy, check_layout
from cbr.registry import make_strategy, params_hash, registered

if TYPE_CHECKING:
    from cbr.memory import CaseMemory

log = logging.getLogger(__name__)

FLUSH_ITEMS = 64          # results stored per transaction, at most
FLUSH_SECONDS = 0.5       # and at least this often while results arrive
CONNECT_TIMEOUT = 30.0    # seconds to reach a scheduler and see a worker (dask's own default)
CLUSTER_HINT = ("--scheduler needs the cluster extra (dask.distributed): "
                "pip install 'visual-cbr[cluster]'")


def max_workers() -> int:
    """The most local worker processes ``--workers`` accepts: four per core."""
    return 4 * (os.cpu_count() or 1)


# -- what travels to a worker ----------------------------------------------------------------
@dataclass(frozen=True)
class StrategySpec:
    """A strategy as a worker rebuilds it: registered name, parameters, the expected hash."""

    name: str
    params: dict[str, Any]
    params_hash: str
    writer_version: str = ""         # visual-cbr's version in the writer, for the error


@dataclass
class Job:
    """One demonstration to encode for some strategies: all a worker receives."""

    case_id: str
    digest: str
    specs: tuple[StrategySpec, ...]
    initial: bytes | np.ndarray      # the image file's bytes (an array for an in-memory case)
    final: bytes | np.ndarray
    problem: dict[str, Any] = field(default_factory=dict)


_BUILT: dict[str, Strategy] = {}     # per worker process: each strategy is built once


def _strategy(spec: StrategySpec) -> Strategy:
    key = json.dumps([spec.name, spec.params, spec.params_hash], sort_keys=True, default=str)
    strategy = _BUILT.get(key)
    if strategy is None:
        from cbr import __version__

        try:
            strategy = make_strategy(spec.name, spec.params)
        except ConfigError as exc:
            raise ConfigError(f"on a worker (visual-cbr {__version__}): {exc}") from None
        got = params_hash(strategy)
        if got != spec.params_hash:
            raise ConfigError(f"strategy {spec.name}: a worker builds it with parameter hash {got}, "
                              f"the writer with {spec.params_hash}: install the same visual-cbr "
                              f"(the writer has {spec.writer_version or '?'}, the worker {__version__}) "
                              "and plugins on every worker")
        _BUILT[key] = strategy
    return strategy


def _source(image: bytes | np.ndarray, what: str) -> ImageSource:
    return ImageSource(decode_image(image, what) if isinstance(image, bytes) else image)


def encode_job(job: Job) -> tuple[str, str, dict[str, Representation]]:
    """Run on a worker: (case id, content hash, {strategy: representation})."""
    demo = Demonstration(_source(job.initial, f"case {job.case_id}: S_i"),
                         _source(job.final, f"case {job.case_id}: S_f"), **job.problem)
    out: dict[str, Representation] = {}
    for spec in job.specs:
        strategy = _strategy(spec)
        try:
            rep = strategy.encode(demo)
        except InputError as exc:
            if str(exc).startswith(f"case {job.case_id}:"):
                raise
            raise InputError(f"case {job.case_id}: {exc}") from None
        out[spec.name] = rep
    return job.case_id, job.digest, out


def _image_bytes(src: ImageSource, case: Case, which: str) -> bytes | np.ndarray:
    """What a worker receives for one image: the file's bytes, checked against the content
    hash the case is keyed by (so a file changed since the library was opened is not stored
    under the old key), or the array of an in-memory case."""
    if src.path is None:
        return src.image
    try:
        data = src.file_bytes()        # cbr/files.py: a regular file inside the library, bounded
    except InputError as exc:
        raise InputError(f"case {case.id}: {which} image: {exc}") from None
    if hashlib.sha1(data).hexdigest() != src.digest():
        raise InputError(f"case {case.id}: the {which} image {src.path} changed since the library "
                         "was opened; run it again")
    return data


def make_job(case: Case, specs: Sequence[StrategySpec]) -> Job:
    problem = {"objects": list(case.objects), "object_features": dict(case.object_features),
               "parameters": dict(case.parameters), "trajectory": case.trajectory}
    return Job(case.id, case.digest(), tuple(specs), _image_bytes(case.initial, case, "initial"),
               _image_bytes(case.final, case, "final"), problem)


# -- the plan and the report -----------------------------------------------------------------
@dataclass
class Plan:
    """What is missing: per case (its position), the strategies to encode it for."""

    cases: int
    strategies: list[str]
    cached: dict[str, int]
    work: list[tuple[int, tuple[str, ...]]]


def plan(memory: "CaseMemory", strategies: Iterable[str] | None = None) -> Plan:
    """The cases whose representations the store does not hold, per strategy (keys only: no
    blob is read)."""
    names = list(strategies or memory.strategies)
    keys = [(c.id, c.digest()) for c in memory.cases]
    held = {n: memory.store.stored_keys(memory.strategies[n]) for n in names}
    work = []
    for i, key in enumerate(keys):
        todo = tuple(n for n in names if key not in held[n])
        if todo:
            work.append((i, todo))
    cached = {n: sum(k in held[n] for k in keys) for n in names}
    return Plan(len(keys), names, cached, work)


@dataclass
class EncodeReport:
    """What a run did: per strategy, representations held before and stored by it."""

    cases: int
    strategies: list[str]
    cached: dict[str, int]
    encoded: dict[str, int]
    demonstrations: int          # encoded by this run
    missing: int                 # demonstrations still missing after it (a ``limit`` run)
    seconds: float
    where: str

    @property
    def rate(self) -> float:
        """Demonstrations encoded per second of this run's encoding."""
        return self.demonstrations / self.seconds if self.seconds > 0 else 0.0

    def summary(self) -> str:
        if not self.demonstrations and not self.missing:
            return (f"nothing to encode: the representations of all {self.cases} cases for "
                    f"{', '.join(self.strategies)} are cached")
        text = (f"encoded {self.demonstrations} of {self.cases} demonstrations "
                f"({sum(self.encoded.values())} representations) {self.where} in "
                f"{self.seconds:.1f} s: {self.rate:.2f} demonstrations/s")
        if self.missing:
            text += f"; {self.missing} still missing: run it again to go on"
        return text


# -- the backends: where encode_job runs -----------------------------------------------------
class _Backend:
    where = ""          # for the summary line
    label = ""          # for the progress bar
    window = 1
    lost: tuple[type[BaseException], ...] = ()

    def submit(self, job: Job) -> Any: ...

    def wait_any(self, running: set[Any]) -> Iterable[Any]: ...

    def cancel(self, running: set[Any]) -> None: ...

    def close(self, abort: bool = False) -> None: ...


class _Processes(_Backend):
    """``workers`` spawned processes on this machine."""

    lost = (BrokenProcessPool,)

    def __init__(self, workers: int):
        self.pool = ProcessPoolExecutor(workers, mp_context=get_context("spawn"))
        self.window = 2 * workers
        self.where = f"on {workers} local process{'es' if workers > 1 else ''}"
        self.label = f"encode on {workers} process{'es' if workers > 1 else ''}"

    def submit(self, job: Job) -> Any:
        return self.pool.submit(encode_job, job)

    def wait_any(self, running: set[Any]) -> Iterable[Any]:
        return wait_futures(running, return_when=FIRST_COMPLETED).done

    def cancel(self, running: set[Any]) -> None:
        for f in running:
            f.cancel()

    def close(self, abort: bool = False) -> None:
        """Wait for the workers; after an error or an interrupt, stop them at once (they
        write nothing, so the work they were doing is all that is lost)."""
        if abort:
            for process in list(getattr(self.pool, "_processes", {}).values()):
                process.terminate()
        self.pool.shutdown(wait=True, cancel_futures=True)


def require_cluster() -> Any:
    """The ``distributed`` module, or one clear error naming the extra."""
    try:
        import distributed
    except ImportError:
        raise InputError(CLUSTER_HINT) from None
    return distributed


def check_scheduler(address: str, timeout: float) -> None:
    """Connect to the scheduler once and hang up: an unreachable or malformed address is one
    clear error after at most ``timeout`` seconds (and no half-built client left behind)."""
    require_cluster()
    from distributed.comm import connect

    async def probe() -> None:
        comm = await connect(address, timeout=timeout)
        await comm.close()

    try:
        asyncio.run(probe())
    except (OSError, ValueError, TypeError, asyncio.TimeoutError) as exc:
        first = (str(exc).splitlines() or [type(exc).__name__])[0]
        raise InputError(f"--scheduler {address}: cannot reach a Dask scheduler: {first}") from None


class _Dask(_Backend):
    """The workers of a ``dask.distributed`` scheduler."""

    def __init__(self, address: str, timeout: float):
        distributed = require_cluster()
        from distributed.comm.core import CommClosedError

        check_scheduler(address, timeout)
        self.client = distributed.Client(address, timeout=f"{timeout}s", set_as_default=False)
        try:
            self.client.wait_for_workers(1, timeout=timeout)
        except (TimeoutError, asyncio.TimeoutError):
            self.client.close()
            raise InputError(f"--scheduler {address}: no worker joined within {timeout:g} s "
                             f"(start some: dask worker {address})") from None
        workers = self.client.scheduler_info(n_workers=-1)["workers"]
        threads = sum(int(w.get("nthreads", 1)) for w in workers.values())
        self.window = max(4, 2 * threads)
        self.where = (f"on the Dask cluster at {address} ({len(workers)} worker"
                      f"{'s' if len(workers) != 1 else ''}, {threads} thread{'s' if threads != 1 else ''})")
        self.label = f"encode on dask ({len(workers)} worker{'s' if len(workers) != 1 else ''})"
        self.lost = (distributed.KilledWorker, CommClosedError, asyncio.CancelledError)
        self.done = distributed.as_completed(loop=self.client.loop)   # this client's, not a default

    def submit(self, job: Job) -> Any:
        future = self.client.submit(encode_job, job, pure=False, retries=1)
        self.done.add(future)
        return future

    def wait_any(self, running: set[Any]) -> Iterable[Any]:
        return [next(self.done)]

    def cancel(self, running: set[Any]) -> None:
        if running:
            self.client.cancel(list(running))

    def close(self, abort: bool = False) -> None:
        self.client.close()


# -- the writer ------------------------------------------------------------------------------
def check_options(workers: int | None, scheduler: str | None, limit: int | None,
                  connect_timeout: float) -> None:
    """One clear error for a bad ``--workers``, ``--scheduler`` (or a missing cluster extra),
    ``--limit`` or ``--connect-timeout``, before any work."""
    if workers is not None and scheduler is not None:
        raise InputError("give --workers or --scheduler, not both")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or not 1 <= workers <= max_workers()):
        raise InputError(f"--workers must be an integer from 1 to {max_workers()} "
                         f"(four per core), not {workers!r}")
    if limit is not None and (isinstance(limit, bool) or not isinstance(limit, int) or limit < 1):
        raise InputError(f"--limit must be a positive integer, not {limit!r}")
    if isinstance(connect_timeout, bool) or not isinstance(connect_timeout, (int, float)) or \
            not math.isfinite(connect_timeout) or not 0 < connect_timeout <= 3600:
        raise InputError(f"--connect-timeout must be a number of seconds in (0, 3600], "
                         f"not {connect_timeout!r}")
    if scheduler is not None:
        if not isinstance(scheduler, str) or not scheduler.strip():
            raise InputError("--scheduler needs an address such as tcp://host:8786")
        require_cluster()


def encode_missing(memory: "CaseMemory", workers: int | None = None, scheduler: str | None = None,
                   limit: int | None = None, connect_timeout: float = CONNECT_TIMEOUT,
                   strategies: Iterable[str] | None = None,
                   show_progress: bool | None = None) -> EncodeReport:
    """Encode and store every representation the store of ``memory`` lacks.

    ``workers``: that many local processes; ``scheduler``: the workers of the Dask scheduler at
    that address; neither: this process (``CaseMemory.encode_all``). ``limit``: stop after that
    many demonstrations. Returns what was done; ``EncodeReport.summary()`` says it in a line."""
    check_options(workers, scheduler, limit, connect_timeout)
    show = memory.show_progress if show_progress is None else show_progress
    todo = plan(memory, strategies)
    names = todo.strategies
    work = todo.work[:limit] if limit is not None else todo.work
    encoded = {n: 0 for n in names}
    log.info("%d of %d cases need encoding for %s", len(todo.work), todo.cases, ", ".join(names))
    where = "in this process"
    start = time.perf_counter()
    if work and workers is None and scheduler is None:
        _in_process(memory, work, limit is None and len(names) == len(memory.strategies))
        for _, missing in work:
            for n in missing:
                encoded[n] += 1
    elif work:
        local = [n for n in names if not registered(memory.strategies[n])]
        if local:
            raise ConfigError(f"strategy {local[0]!r} was handed over as an instance of a class "
                              "no entry point registers, so a worker process cannot build it; "
                              "encode it in this process (no workers, no scheduler)")
        backend: _Backend = _Processes(workers) if workers is not None else \
            _Dask(scheduler, float(connect_timeout))          # type: ignore[arg-type]
        where = backend.where
        try:
            _write(memory, work, backend, encoded, show)
        except BaseException:
            backend.close(abort=True)
            raise
        backend.close()
    return EncodeReport(todo.cases, names, todo.cached, encoded, len(work),
                        len(todo.work) - len(work), time.perf_counter() - start, where)


def _in_process(memory: "CaseMemory", work: Sequence[tuple[int, tuple[str, ...]]], everything: bool) -> None:
    """One process: ``encode_all`` when every case is to be done, else the same
    ``cached_encode`` on the cases of ``work``."""
    if everything:
        memory.encode_all()
        return
    for name in dict.fromkeys(n for _, missing in work for n in missing):
        cases = [memory.cases[i] for i, missing in work if name in missing]
        memory.cached_encode(memory.strategies[name], cases)


def _write(memory: "CaseMemory", work: Sequence[tuple[int, tuple[str, ...]]], backend: _Backend,
           encoded: dict[str, int], show: bool) -> None:
    """Send the jobs (at most ``backend.window`` at a time), check and store what comes back."""
    strategies = memory.strategies
    from cbr import __version__

    specs = {n: StrategySpec(n, dict(memory.config.strategies[n]), params_hash(strategies[n]),
                             __version__) for n in encoded}
    layouts = {n: strategies[n].layout() for n in encoded}
    jobs = (make_job(memory.cases[i], [specs[n] for n in missing]) for i, missing in work)
    pending: dict[str, list[tuple[str, str, Representation]]] = {}
    last = time.monotonic()

    def flush() -> None:
        nonlocal last
        for name, items in pending.items():
            if items:
                memory.store.put_many(strategies[name], items)
                encoded[name] += len(items)
        pending.clear()
        last = time.monotonic()

    def take(result: tuple[str, str, dict[str, Representation]]) -> None:
        case_id, digest, reps = result
        for name, rep in reps.items():
            problem = check_layout(rep, layouts[name])
            if problem:
                raise StoreError(f"case {case_id}: a worker's {name} representation does not have "
                                 f"the layout the strategy declares: {problem}")
            pending.setdefault(name, []).append((case_id, digest, rep))

    bar = tqdm(total=len(work), desc=backend.label, unit="demo", leave=True,
               disable=not (show and len(work) > 1))
    running: set[Any] = set()
    try:
        for result in _windowed(backend, jobs, running):
            take(result)
            bar.update(1)
            if sum(map(len, pending.values())) >= FLUSH_ITEMS or time.monotonic() - last >= FLUSH_SECONDS:
                flush()
    except backend.lost as exc:
        backend.cancel(running)
        flush()
        first = (str(exc).splitlines() or [""])[0][:200]
        raise VCBRError(f"a worker was lost while encoding {backend.where} ({type(exc).__name__}"
                        f"{': ' + first if first else ''}); {_stored(encoded)} stored: run it "
                        "again to go on") from None
    except BaseException:
        backend.cancel(running)
        flush()          # keep what arrived before the error or the interrupt
        raise
    finally:
        bar.close()
    flush()


def _windowed(backend: _Backend, jobs: Iterator[Job], running: set[Any]) -> Iterator[Any]:
    """Results as they complete, with at most ``backend.window`` jobs submitted and not done
    (the images of a million cases are never all in memory)."""
    exhausted = False
    while True:
        while not exhausted and len(running) < backend.window:
            job = next(jobs, None)
            if job is None:
                exhausted = True
            else:
                running.add(backend.submit(job))
        if not running:
            return
        for future in list(backend.wait_any(running)):
            running.discard(future)
            yield future.result()


def _stored(encoded: dict[str, int]) -> str:
    return ", ".join(f"{n} {k}" for n, k in encoded.items()) + " representations"


__all__ = ["EncodeReport", "Job", "Plan", "StrategySpec", "check_scheduler", "encode_job",
           "check_options", "encode_missing", "make_job", "max_workers", "plan", "require_cluster"]
