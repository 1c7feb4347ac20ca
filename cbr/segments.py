"""One strategy's prepared index over a memory's cases, kept in segments, saved beside the cache.

A segment is the strategy's ``prepare`` over a run of cases, identified by the cases' content
digests, with an alive mask: a removed case is a tombstone (its row's scores are dropped), so a
removal costs nothing, and a retain prepares only the new cases, as a segment of their own.
Scores are the segments' alive scores concatenated, exact when the strategy is ``decomposable``
(a case's score depends on that case alone); one that is not is always prepared whole. One whose
``index_variant`` at the memory's size differs from a small segment's (an approximation that
starts at some size) is prepared whole too, unless it prepares segments like another
(``SegmentPrepared.prepare_like``: a sampled index's feature classes): then the first segment
is prepared whole and every later one like it. Segments are merged as a binary counter (the
newest two while the older is no larger than the newer: at most 1 + log2(n) segments, each case
prepared O(log n) times, the first one again only after the library doubled); a write does
the merges of at most ``merge_inline`` cases and leaves larger ones to ``compact`` (a server
runs it in the background). A segment whose tombstones pass a tenth of its rows (and
``grow_min``) is prepared again over its alive rows (a first one others are like: by
``compact``, all of them).

With a folder (``.vcbr-index/`` beside the representation cache), every segment is saved as
``<strategy>-<key>.npz`` (numpy arrays only, read with ``allow_pickle=False``) where the key
hashes the strategy's name, version and every parameter with the segment's digests, and a
listing ``<strategy>-<params key>.json`` names the segments and their alive rows. A memory
opened later loads the listing instead of preparing anything: it needs neither the cases'
representations nor their images, only their digests. The listing records each file's size
and SHA-256; a file is read whole into process memory (cbr/files.py ``read_npz``), never mapped,
so one truncated or replaced under a running process cannot crash it (SIGBUS), and it is
checked against both before it is used. A listing or file that is missing or of other cases is
a miss; one that is damaged (not JSON, nested too deeply, another size or digest, a FIFO or a
device in its place) is set aside as ``<name>.damaged-<time>`` with a warning, and the index
is prepared (and saved) again.

Saving uses the strategy's ``save_prepared``/``load_prepared`` hooks when it has them
(cbr/protocols.py), otherwise ``dump_tree``/``load_tree`` below: nested dicts, lists, tuples,
numpy arrays and scalars, plain scalars, and the dataclasses the strategy lists in its
``prepared_types`` (nothing else is ever instantiated from a file).

>>> from dataclasses import dataclass
>>> from cbr.protocols import StrategyBase
>>> @dataclass
... class Mean(StrategyBase):
...     name, version = "mean", "1"
...     def similarity(self, rep, prepared):
...         return np.array([-abs(r["v"][0] - rep["v"][0]) for r in prepared])
>>> reps = [{"v": np.array([float(i)])} for i in range(3)]
>>> index = StrategyIndex(Mean())
>>> index.scores(reps[0], ["a", "b", "c"], lambda rows: [reps[i] for i in rows]).tolist()
[-0.0, -1.0, -2.0]
>>> index.scores(reps[0], ["a", "c"], lambda rows: [reps[[0, 2][i]] for i in rows]).tolist()
[-0.0, -2.0]
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Iterable, Mapping, Sequence

import numpy as np

from cbr.errors import InputError, StoreError
from cbr.files import _atomic_write, _safe, load_json, map_npz, read_json, read_npz, set_aside, write_npz  # noqa: E501,F401
from cbr.protocols import PersistentPrepared, SegmentPrepared, index_variant, prepared_types

if TYPE_CHECKING:  # pragma: no cover
    from cbr.protocols import Representation, Strategy

log = logging.getLogger(__name__)

INDEX_DIR = ".vcbr-index"
TREE_KEY = "__tree__"
LISTING_FORMAT = "visual-cbr/index"
LISTING_VERSION = 2          # 2: each segment's file size and SHA-256
MAX_LISTING_BYTES = 256 << 20
Fetch = Callable[[Sequence[int]], "list[Representation]"]


# -- a pickle-free serialiser for prepared objects -------------------------------------------
def dump_tree(obj: Any, types: Iterable[type] = ()) -> dict[str, np.ndarray]:
    """Flatten ``obj`` into named numpy arrays plus a JSON description of its structure.

    >>> arrays = dump_tree({"x": np.arange(3), "n": [1, 2.5, None], "s": np.uint64(7)})
    >>> sorted(arrays)
    ['__tree__', 'a0', 'a1']
    >>> back = load_tree(arrays)
    >>> back["x"].tolist(), back["n"], type(back["s"]).__name__
    ([0, 1, 2], [1, 2.5, None], 'uint64')
    """
    allowed = set(types)
    arrays: dict[str, np.ndarray] = {}

    def put(a: np.ndarray) -> str:
        key = f"a{len(arrays)}"
        arrays[key] = a
        return key

    def walk(o: Any) -> Any:
        if isinstance(o, np.ndarray):
            if o.dtype == object:
                raise TypeError("an object array cannot be saved without pickle")
            return {"a": put(o)}
        if isinstance(o, np.generic):
            return {"s": put(np.asarray(o))}
        if o is None or isinstance(o, (bool, int, str)) or (isinstance(o, float) and np.isfinite(o)):
            return {"v": o}
        if isinstance(o, float):  # inf, nan: not JSON
            return {"s": put(np.asarray(o, dtype=np.float64)), "py": "float"}
        if dataclasses.is_dataclass(o) and not isinstance(o, type):
            if type(o) not in allowed:
                raise TypeError(f"{type(o).__name__} is not among the strategy's prepared_types")
            return {"c": type(o).__qualname__,
                    "f": {f.name: walk(getattr(o, f.name)) for f in dataclasses.fields(o)}}
        if isinstance(o, dict):
            if not all(isinstance(k, str) for k in o):
                raise TypeError("only dicts with string keys can be saved")
            return {"d": {k: walk(v) for k, v in o.items()}}
        if isinstance(o, (list, tuple)):
            return {"l" if isinstance(o, list) else "t": [walk(v) for v in o]}
        raise TypeError(f"a prepared {type(o).__name__} cannot be saved")

    tree = walk(obj)
    arrays[TREE_KEY] = np.frombuffer(json.dumps(tree).encode("utf-8"), dtype=np.uint8)
    return arrays


def load_tree(arrays: Mapping[str, np.ndarray], types: Iterable[type] = ()) -> Any:
    """Inverse of ``dump_tree``; only the listed dataclass types are instantiated."""
    by_name = {t.__qualname__: t for t in types}
    tree = load_json(bytes(np.asarray(arrays[TREE_KEY], dtype=np.uint8)), MAX_LISTING_BYTES, 400,
                     "a saved index's structure", ValueError)

    def build(node: Any) -> Any:
        if not isinstance(node, dict):
            raise ValueError("malformed tree")
        if "a" in node:
            return arrays[node["a"]]
        if "s" in node:
            value = np.asarray(arrays[node["s"]])[()]
            return float(value) if node.get("py") == "float" else value
        if "v" in node:
            return node["v"]
        if "c" in node:
            cls = by_name.get(node["c"])
            if cls is None:
                raise ValueError(f"type {node['c']!r} is not among the strategy's prepared_types")
            obj = object.__new__(cls)
            for name, value in node["f"].items():
                object.__setattr__(obj, name, build(value))
            return obj
        if "d" in node:
            return {k: build(v) for k, v in node["d"].items()}
        if "l" in node:
            return [build(v) for v in node["l"]]
        if "t" in node:
            return tuple(build(v) for v in node["t"])
        raise ValueError("malformed tree")

    return build(tree)


def prepared_key(strategy: "Strategy") -> str:
    """Hash of the strategy's name, code version and every parameter (score parameters too:
    some shape ``prepare``)."""
    blob = json.dumps({"name": strategy.name, "version": getattr(strategy, "version", "1"),
                       "params": strategy.get_params()}, sort_keys=True, default=str)
    return hashlib.sha1(blob.encode()).hexdigest()[:16]


def _save_arrays(strategy: "Strategy", prepared: Any) -> dict[str, np.ndarray]:
    if isinstance(strategy, PersistentPrepared):
        return dict(strategy.save_prepared(prepared))
    return dump_tree(prepared, prepared_types(strategy))


def _load_arrays(strategy: "Strategy", arrays: Mapping[str, np.ndarray]) -> Any:
    if isinstance(strategy, PersistentPrepared):
        return strategy.load_prepared(arrays)
    return load_tree(arrays, prepared_types(strategy))


# -- segments ---------------------------------------------------------------------------------
@dataclass(eq=False)
class Segment:
    """``prepare`` over the cases whose content digests are ``digests``; ``alive`` marks the
    rows that are still cases of the memory."""

    digests: list[str]
    prepared: Any
    alive: np.ndarray
    file: str | None = None
    size: int | None = None       # of the file, and its SHA-256, as written
    sha256: str | None = None

    rows = property(lambda self: len(self.digests))
    n_alive = property(lambda self: int(self.alive.sum()))


class StrategyIndex:
    """The segments covering a memory's cases for one strategy, optionally saved in ``folder``."""

    def __init__(self, strategy: "Strategy", folder: str | Path | None = None,
                 grow_share: float = 0.1, grow_min: int = 32, merge_inline: int = 8):
        self.strategy = strategy
        self.folder = Path(folder) if folder is not None else None
        self.grow_share = grow_share
        self.grow_min = grow_min
        self.segments: list[Segment] = []
        self.key = prepared_key(strategy)
        self.loaded_from_disk = False     # the segments came from the folder, not ``prepare``
        self.merge_inline = merge_inline  # cases a write may prepare at most for a merge
        self._like = False                # segments after the first are prepared like it
        self._tried_load = False
        self._synced: list[str] | None = None

    # -- keeping up with the cases -----------------------------------------------------------
    def _alive_digests(self) -> list[str]:
        return [d for s in self.segments for d, a in zip(s.digests, s.alive) if a]

    def _limit(self, rows: int) -> int:
        return max(self.grow_min, int(rows * self.grow_share))

    def update(self, digests: Sequence[str], fetch: Fetch) -> list[Segment]:
        """Bring the segments to cover exactly the cases whose digests are ``digests``, in order;
        ``fetch(positions)`` gives those cases' representations when something must be prepared."""
        digests = list(digests)
        if self._synced == digests:
            return self.segments
        if not self.segments and not self._tried_load:
            self._tried_load = True
            self.load()
        changed = self._align(digests, fetch)
        self._synced = digests
        if changed:
            self.save()
        return self.segments

    def _set_like(self, n: int) -> bool:
        """Whether ``n`` cases are of another variant than one case; ``_like``: and later
        segments are prepared like the first one (``SegmentPrepared``)."""
        mixed = index_variant(self.strategy, 1) != index_variant(self.strategy, n)
        self._like = mixed and isinstance(self.strategy, SegmentPrepared)
        return mixed

    def _align(self, digests: list[str], fetch: Fetch) -> bool:
        mixed = self._set_like(len(digests))
        if self._alive_digests() == digests:
            return False
        n = len(digests)
        # keep the alive rows that still come in order; every other row becomes a tombstone
        dead: list[tuple[Segment, int]] = []
        p = 0
        for seg in self.segments:
            for r in np.nonzero(seg.alive)[0]:
                if p < n and digests[p] == seg.digests[r]:
                    p += 1
                else:
                    dead.append((seg, int(r)))
        kept = p
        # segments of another variant than the whole's: prepared whole, unless like the first
        if not self.segments or kept == 0 or not self.strategy.decomposable or n == 0 or (
                mixed and not (self._like and index_variant(self.strategy, self.segments[0].rows)
                              == index_variant(self.strategy, n))):
            return self._rebuild(digests, fetch)
        for seg, r in dead:
            seg.alive = seg.alive.copy()
            seg.alive[r] = False
        segments: list[Segment] = []
        pos = 0
        for i, seg in enumerate(self.segments):
            alive = seg.n_alive
            if alive == 0 and (i or not self._like):
                continue
            # too many tombstones: that segment anew (a first one others are like: ``compact``)
            if seg.rows - alive > self._limit(seg.rows) and (i or not self._like):
                seg = self._prepare(digests, fetch, pos, pos + alive, segments)
            segments.append(seg)
            pos += alive
        # new cases: a segment of their own, merged as the module docstring says
        if kept < n:
            j, total, most = len(segments), n - kept, self.merge_inline
            while j > 0 and segments[j - 1].n_alive <= total and total + segments[j - 1].n_alive <= most:
                j -= 1
                total += segments[j].n_alive
            segments[j:] = [self._prepare(digests, fetch, n - total, n, segments[:j])]
        self.segments = segments
        self._merge(digests, fetch, self.merge_inline)
        return True

    def _next_merge(self, most: int | None = None) -> tuple[int, int]:
        """The binary counter's next merge of at most ``most`` cases (None: any): segments
        ``j:e``, the newest run in which each is no larger than the cases after it (0, 0: none)."""
        segs = self.segments
        for e in range(len(segs), 1, -1):
            j, total = e - 1, segs[e - 1].n_alive
            while j > 0 and segs[j - 1].n_alive <= total and (most is None or
                                                              total + segs[j - 1].n_alive <= most):
                j -= 1
                total += segs[j].n_alive
            if j < e - 1:
                return j, e
        return 0, 0

    def _merge(self, digests: list[str], fetch: Fetch, most: int | None) -> bool:
        """The binary counter's merges, each of at most ``most`` cases (None: any); whether
        anything was merged."""
        merged = False
        while True:
            segs = self.segments
            j, e = self._next_merge(most)
            if j == e:
                return merged
            if j == 0 and self._like:      # a new first segment: the others are made like it
                e = len(segs)
            start = sum(s.n_alive for s in segs[:j])
            end = start + sum(s.n_alive for s in segs[j:e])
            self.segments = segs[:j] + [self._prepare(digests, fetch, start, end, segs[:j])] + segs[e:]
            merged = True

    def compact(self, digests: Sequence[str], fetch: Fetch) -> bool:
        """Every merge the binary counter calls for, and segments with too many tombstones
        prepared again (the first one too: then all of them); whether anything changed (then
        saved). What ``update`` leaves for later so that a write stays short."""
        digests = list(digests)
        self.update(digests, fetch)
        self._set_like(len(digests))
        first = self.segments[0] if self.segments else None
        if first is not None and self._like and first.rows - first.n_alive > self._limit(first.rows):
            self._rebuild(digests, fetch)
            changed = True
        else:
            changed = self._merge(digests, fetch, None)
        if changed:
            self._synced = digests
            self.save()
        return changed

    def _prepare(self, digests: list[str], fetch: Fetch, start: int, end: int,
                 before: Sequence[Segment] = ()) -> Segment:
        """A segment of the cases ``start:end``: prepared like the first segment when segments
        follow one of another variant (``SegmentPrepared``), else on their own."""
        reps = fetch(range(start, end))
        if self._like and before and start > 0:
            prepared = self.strategy.prepare_like(reps, before[0].prepared)   # type: ignore[attr-defined]
        else:
            prepared = self.strategy.prepare(reps)
        return Segment(list(digests[start:end]), prepared, np.ones(end - start, bool))

    def _rebuild(self, digests: list[str], fetch: Fetch) -> bool:
        self.segments = [Segment(list(digests), self.strategy.prepare(fetch(range(len(digests)))),
                                 np.ones(len(digests), bool))] if digests else []
        return True

    def invalidate(self) -> None:
        """Forget every segment (cases were removed or changed): the next use prepares anew."""
        self.segments, self._synced, self._tried_load = [], None, True

    def prepared(self, digests: Sequence[str], fetch: Fetch) -> Any:
        """The index over all cases as one object (segments merged, tombstones dropped)."""
        segments = self.update(digests, fetch)
        if len(segments) != 1 or segments[0].n_alive != segments[0].rows:
            self._rebuild(list(digests), fetch)
            self.save()
        return self.segments[0].prepared if self.segments else self.strategy.prepare([])

    def scores(self, rep: "Representation", digests: Sequence[str], fetch: Fetch) -> np.ndarray:
        """The strategy's score of ``rep`` against every case, in case order."""
        parts = []
        for seg in self.update(digests, fetch):
            s = np.asarray(self.strategy.similarity(rep, seg.prepared), dtype=np.float64)
            if s.shape != (seg.rows,):  # a damaged saved segment: prepare everything again
                log.warning("%s: a saved index segment gives %s scores for %d cases; rebuilding",
                            self.strategy.name, s.shape, seg.rows)
                self.invalidate()
                self._rebuild(list(digests), fetch)
                self._synced = list(digests)
                self.save()
                return self.scores(rep, digests, fetch)
            parts.append(s[seg.alive])
        out = np.concatenate(parts) if parts else np.zeros(0)
        if not np.isfinite(out).all():
            raise InputError(f"strategy {self.strategy.name}: {int((~np.isfinite(out)).sum())} of "
                             f"{len(out)} scores are NaN or infinite; its representations may be "
                             "damaged")
        return out

    # -- on disk -----------------------------------------------------------------------------
    @property
    def listing_path(self) -> Path | None:
        if self.folder is None:
            return None
        return self.folder / f"{_safe(self.strategy.name)}-{self.key}.json"

    def _segment_name(self, seg: Segment) -> str:
        h = hashlib.sha1(self.key.encode())
        for d in seg.digests:
            h.update(d.encode())
        return f"{_safe(self.strategy.name)}-{h.hexdigest()[:20]}.npz"

    def save(self) -> None:
        """Write new segments and the listing (atomically); failures only cost speed later."""
        if self.folder is None:
            return
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            for seg in self.segments:
                name = self._segment_name(seg)
                if seg.file != name or seg.sha256 is None or not (self.folder / name).is_file():
                    size, digest = write_npz(self.folder / name, _save_arrays(self.strategy, seg.prepared))
                    seg.file, seg.size, seg.sha256 = name, size, digest
            listing = {"format": LISTING_FORMAT, "version": LISTING_VERSION,
                       "strategy": self.strategy.name, "key": self.key, "created": time.time(),
                       "segments": [{"file": s.file, "size": s.size, "sha256": s.sha256,
                                     "digests": s.digests, "dead": np.nonzero(~s.alive)[0].tolist()}
                                    for s in self.segments]}
            assert self.listing_path is not None
            _atomic_write(self.listing_path, json.dumps(listing).encode("utf-8"))
            self._collect_garbage()
        except (OSError, TypeError, ValueError) as exc:
            log.info("%s: the prepared index is not saved (%s)", self.strategy.name, exc)

    def load(self) -> bool:
        """Segments from the listing, if it and every file it names are readable and match (a
        damaged one is set aside, see the module docstring)."""
        path = self.listing_path
        if path is None or not os.path.lexists(path):
            return False
        assert self.folder is not None
        try:
            doc = read_json(path, MAX_LISTING_BYTES, 8, "index listing", StoreError,
                            inside=self.folder.parent)
            if not isinstance(doc, dict) or doc.get("format") != LISTING_FORMAT \
                    or doc.get("key") != self.key:
                raise StoreError(f"index listing {path}: not a listing of this strategy's index")
        except StoreError as exc:
            return self._damaged(path, exc)
        if doc.get("version") != LISTING_VERSION:
            return False     # written by another version: prepared again
        segments = []
        for entry in doc.get("segments") or []:
            try:
                digests = [str(d) for d in entry["digests"]]
                seg = Segment(digests, None, np.ones(len(digests), bool), str(entry["file"]),
                              int(entry["size"]), str(entry["sha256"]))
                if self._segment_name(seg) != entry["file"]:
                    return False
                seg.alive[np.asarray(entry["dead"], dtype=np.int64)] = False
            except (KeyError, TypeError, ValueError, IndexError) as exc:
                return self._damaged(path, StoreError(f"index listing {path}: damaged ({exc!r})"))
            file = self.folder / seg.file
            if not os.path.lexists(file):
                return False
            try:
                arrays = read_npz(file, seg.size, seg.size, seg.sha256,   # inside the library
                                  inside=self.folder.parent)
            except StoreError as exc:
                return self._damaged(file, exc)
            try:
                seg.prepared = _load_arrays(self.strategy, arrays)
            except (KeyError, TypeError, ValueError, IndexError, EOFError, AttributeError) as exc:
                log.warning("%s: the saved index in %s is not usable (%s); it is prepared again",
                            self.strategy.name, self.folder, exc)
                return False
            segments.append(seg)
        self.segments = segments
        self.loaded_from_disk = True
        return True

    def _damaged(self, path: Path, exc: Exception) -> bool:
        aside = set_aside(path)
        log.warning("%s: %s; %s, and the index is prepared again", self.strategy.name, exc,
                    f"set aside as {aside.name}" if aside else "it cannot be set aside")
        return False

    def _collect_garbage(self, min_age: float = 60.0) -> None:
        """Delete this strategy's segment files that no listing names (older than a minute, so a
        file another process has just written for its listing survives)."""
        assert self.folder is not None
        prefix = f"{_safe(self.strategy.name)}-"
        named: set[str] = set()
        for listing in self.folder.glob(f"{prefix}*.json"):
            try:
                doc = read_json(listing, MAX_LISTING_BYTES, 8, "index listing", StoreError,
                                inside=self.folder.parent)
                named.update(str(s["file"]) for s in doc["segments"])
            except (StoreError, KeyError, TypeError):
                continue
        now = time.time()
        for f in self.folder.glob(f"{prefix}*.npz"):
            if f.name not in named:
                try:
                    if now - f.stat().st_mtime > min_age:
                        f.unlink()
                except OSError:
                    pass
