"""CaseSet: a memory's cases in library order, kept in step with the library's manifest.

One job: which cases there are and where each one sits. A persistent set follows its manifest
(``refresh`` re-reads it when another process replaced it, one ``stat`` otherwise) and changes
it only through the library's writer (``write``), under its lock. Every change returns a
*mapping*: for each new position, the old position whose cached representations still hold
(the same image files), or None. Whoever keeps per-case data (cbr/representations.py) remaps it
with that list; the case set calls nobody back.

>>> import numpy as np
>>> from cbr.case import Case
>>> a = Case(np.zeros((8, 8, 3), np.uint8), np.zeros((8, 8, 3), np.uint8), id="a", label="x")
>>> cases = CaseSet([a])
>>> len(cases), "a" in cases, cases.index_of("a")
(1, True, 0)
>>> cases.add(Case(a.initial, a.final, id="b", label="y"))
1
>>> cases.retain(Case(a.initial, a.final, id="c", label="y"))
[0, 1, None]
>>> cases.replace([cases.case("b")])
[1]
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Callable, Iterator, Sequence

import numpy as np

from cbr.case import Case
from cbr.errors import InputError
from cbr.library import MANIFEST, parse_cases, read_manifest
from cbr.retained import LibraryWriter, relabelled

#: for each position of the new cases, the old position whose representations still hold
Mapping = list


class CaseSet:
    """The cases of a memory, their positions and content digests, and (with ``root``) the
    manifest they were read from."""

    def __init__(self, cases: Sequence[Case] = (), root: Path | None = None, name: str = "memory"):
        self.root = root
        self.name = name
        self.writer = LibraryWriter(root, name) if root is not None else None
        self.cases: list[Case] = []
        self._pos: dict[str, int] = {}
        self.version = 0                       # bumped whenever the cases change
        self._digests: tuple[int, list[str]] | None = None
        self._signature = _signature(root / MANIFEST) if root is not None else None
        #: cases set aside because they cannot be encoded: id -> (the case, why); they stay out
        #: while their entry names the same files
        self.skipped: dict[str, tuple[Case, str]] = {}
        self._skipped_digest: dict[str, str] = {}
        #: manifest entries left out because they do not load (read while running): key -> why,
        #: the key the entry's id (or ``#N``); ``"manifest"`` when the whole file did not parse
        self.refused: dict[str, str] = {}
        #: the cases of the entries this set's writer last wrote, by the entry's repr
        self._parsed: dict[str, Case] = {}
        for case in cases:
            self.add(case)

    # -- reading ----------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.cases)

    def __iter__(self) -> Iterator[Case]:
        return iter(self.cases)

    def __contains__(self, case_id: object) -> bool:
        return case_id in self._pos

    def case(self, case_id: str) -> Case:
        if case_id not in self._pos:
            raise InputError(f"no case with id {case_id!r} in {self.name}")
        return self.cases[self._pos[case_id]]

    def held(self, case_id: str) -> Case:
        """A case by id, a case set aside (``skipped``) included: what remove and relabel take."""
        if case_id not in self._pos and case_id in self.skipped:
            return self.skipped[case_id][0]
        return self.case(case_id)

    def index_of(self, case_id: str) -> int:
        self.case(case_id)
        return self._pos[case_id]

    def holds(self, demonstration: object) -> bool:
        """Whether ``demonstration`` is this set's own case object (not a copy of it)."""
        i = self._pos.get(getattr(demonstration, "id", None))  # type: ignore[arg-type]
        return i is not None and self.cases[i] is demonstration

    def digests(self) -> list[str]:
        """Every case's content digest, in case order (what the indexes are keyed by)."""
        cached = self._digests
        if cached is None or cached[0] != self.version:
            cached = (self.version, [c.digest() for c in self.cases])
            self._digests = cached
        return cached[1]

    # -- changing ---------------------------------------------------------------------------
    def add(self, case: Case) -> int:
        """Append a case (in memory only); returns its position."""
        if case.id in self._pos:
            raise InputError(f"case {case.id}: field 'id' is a duplicate")
        self._pos[case.id] = len(self.cases)
        self.cases.append(case)
        self.version += 1
        return len(self.cases) - 1

    def replace(self, fresh: Sequence[Case]) -> Mapping:
        """Make the cases ``fresh`` (in their order): an unchanged case keeps its object, a case
        whose files are the same keeps its representations (the returned mapping)."""
        old = self._pos
        cases, mapping = [], []
        fresh = [c for c in fresh if not self._still_skipped(c)]
        for case in fresh:
            i = old.get(case.id)
            mine = self.cases[i] if i is not None else None
            same = mine is not None and (mine is case or _same_files(mine, case))
            if same and _same_entry(mine, case):   # type: ignore[arg-type]
                case = mine                        # type: ignore[assignment]
            cases.append(case)
            mapping.append(i if same else None)
        self.cases = cases
        self._pos = {c.id: i for i, c in enumerate(cases)}
        self.version += 1
        return mapping

    def skip(self, case_id: str, reason: str) -> Mapping:
        """Set a case aside (in this set only, not in the manifest): it cannot be encoded."""
        self.set_aside({case_id: (self.case(case_id), reason)})
        return self.replace(self.cases)

    def set_aside(self, cases: dict[str, tuple[Case, str]]) -> None:
        """Keep these cases (id -> (case, why)) out while their files' bytes stay the same."""
        for case_id, (case, why) in cases.items():
            self.skipped[case_id] = (case, why)
            self._skipped_digest[case_id] = case.digest()

    def _still_skipped(self, case: Case) -> bool:
        held = self.skipped.get(case.id)
        if held is None:
            return False
        before = self._skipped_digest[case.id]
        if not _same_files(held[0], case) or case.digest() != before:
            del self.skipped[case.id]               # other files or bytes: another chance
            self._skipped_digest.pop(case.id, None)
            return False
        self.skipped[case.id] = (case, held[1])     # as its entry says now (a relabel)
        return True

    def _forget_skipped(self, ids: set[str]) -> None:
        """Cases set aside are forgotten once their ids are gone (removed, by us or by hand)."""
        for case_id in [c for c in self.skipped if c not in ids]:
            del self.skipped[case_id]
            self._skipped_digest.pop(case_id, None)

    def stale(self) -> bool:
        """Whether the manifest on disk changed since this set last read or wrote it."""
        return self.root is not None and _signature(self.root / MANIFEST) != self._signature

    def refresh(self) -> Mapping | None:
        """Take in what other processes wrote: when the manifest changed on disk, re-read it and
        ``replace``; None (after one ``stat``) when nothing changed. An entry that does not load
        is left out and reported (``refused``); a manifest that does not parse at all leaves
        the cases as they were (reported under ``"manifest"``) until it is written again."""
        if self.root is None:
            return None
        sig = _signature(self.root / MANIFEST)
        if sig == self._signature:
            return None
        self._signature = sig
        try:
            entries = read_manifest(self.root)["cases"]
        except InputError as exc:
            self.refused = {"manifest": f"{MANIFEST} is not read, the cases stay as they were: {exc}"}
            return None
        return self._take(entries)

    def _take(self, entries: list, own: bool = False) -> Mapping:
        """``replace`` with the cases of these manifest entries, those that do not load refused.
        ``own``: entries this set's writer wrote, parsed again only where they changed since
        the last write (a manifest read from disk is parsed whole: its files checked again)."""
        refused: dict[str, str] = {}
        known = self._parsed if own else {}
        cases = parse_cases(self.root, entries, check_images=False, refused=refused,  # type: ignore[arg-type]
                            known=known)
        keep = {repr(e) for e in entries} if len(known) > len(cases) else None
        self._parsed = known if keep is None else {k: c for k, c in known.items() if k in keep}
        self.refused = refused
        self._forget_skipped({c.id for c in cases})     # a set-aside entry taken out of the manifest
        return self.replace(cases)

    def retain(self, case: Case) -> Mapping:
        """Add ``case``: through the writer (its files copied under ``retained/``), or in memory."""
        if self.writer is None:
            self.add(case)
            return [*range(len(self.cases) - 1), None]
        return self.write(lambda writer: writer.retain(case))

    def remove(self, case_id: str) -> Mapping:
        """Take a case out, a case set aside (``skipped``) too; an entry ``refused`` can be taken
        out as well (it holds no case), by its id or, when it has no usable one, by the ``#N``
        it is reported under."""
        if case_id not in self.refused or self.writer is None:
            self.held(case_id)
        elif case_id.startswith("#") and case_id not in self._pos:    # no usable id: by position
            position = int(case_id[1:]) - 1
            return self.write(lambda writer: writer.remove_refused(position, case_id))
        if self.writer is None:
            self.skipped.pop(case_id, None)
            self._skipped_digest.pop(case_id, None)
            return self.replace([c for c in self.cases if c.id != case_id])
        return self.write(lambda writer: writer.remove(case_id))

    def relabel(self, case_id: str, label: str | None, metadata: dict | None) -> Mapping:
        """A case's label and/or metadata changed (``metadata`` merged; a key set to None goes);
        a case set aside can be relabelled too (it stays aside)."""
        if self.writer is None:
            new = relabelled(self.held(case_id), label, metadata)
            if case_id not in self._pos:
                self.skipped[case_id] = (new, self.skipped[case_id][1])
                return self.replace(self.cases)
            return self.replace([new if c.id == case_id else c for c in self.cases])
        return self.write(lambda writer: writer.relabel(case_id, label, metadata))

    def write(self, change: Callable[[LibraryWriter], object]) -> Mapping:
        """Run ``change`` on the library's writer under its lock and take in the manifest it
        wrote (with whatever other processes wrote before)."""
        assert self.writer is not None and self.root is not None
        with self.writer.lock:          # reentrant: the manifest as written, before anyone else
            change(self.writer)
            st, entries = self.writer.written            # type: ignore[misc]
            own = not self.writer.reread                 # no one else wrote in between
        self._signature = (st.st_ino, st.st_size, st.st_mtime_ns)
        return self._take(entries, own=own)


def _signature(path: Path) -> tuple[int, int, int] | None:
    """What changes when a file is replaced or written: inode, size, modification time."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_ino, st.st_size, st.st_mtime_ns)


def _same_files(a: Case, b: Case) -> bool:
    """Whether ``b`` names ``a``'s files, and they are still the files ``a`` read."""
    def same(x, y) -> bool:
        if x.path is None or y.path is None:
            return x is y
        return (x.path == y.path or x.path.resolve() == y.path.resolve()) and x.unchanged()
    return same(a.initial, b.initial) and same(a.final, b.final)


def _same_entry(a: Case, b: Case) -> bool:
    """The same fields, compared by ``repr`` (1 and True are equal, but not the same value)."""
    def fields(c: Case) -> str:
        return repr((c.label, c.group, list(c.objects), c.object_features, c.parameters,
                     c.metadata))
    ta, tb = a.trajectory, b.trajectory
    same_traj = (ta is None) == (tb is None) and (ta is None or np.array_equal(ta, tb))
    return same_traj and fields(a) == fields(b)
