"""Every write to a library folder: retained cases' files under ``retained/`` and the manifest.

``LibraryWriter.transaction()`` is the one way to change a manifest: it takes the library's
inter-process lock (``.vcbr.lock``, the ``filelock`` package), re-reads the manifest from disk,
hands its entries to the caller to change, checks that the result still loads, and replaces the
manifest atomically (cbr/library.py ``write_manifest``). So writers in several processes never
lose each other's cases, and a crash at any point leaves either the old or the new manifest.
``retain``, ``remove`` and ``relabel`` are written with it; a new kind of change should be too::

    with writer.transaction() as manifest:      # the lock is held inside the block
        manifest.entries = [e for e in manifest.entries if e["id"] != "box/7"]

The feedback log (cbr/feedback.py) appends under the same lock. A case's files go to
``retained/<escaped id>/``, where the escape is reversible (every byte outside ``A-Za-z0-9_-``
becomes ``%XX``), so two ids never share a folder. A retain that fails removes the folder it
created: no orphan files; one killed midway leaves a folder no entry names, which the next
transaction removes (under the lock, after a minute, if it holds only what a retain writes).
Deleting goes through descriptors of ``retained/`` opened without following symlinks, so it
never reaches outside the library; a ``retained/`` leading out of it is refused for writing.

>>> escape_id("box/p1/003"), escape_id("x_y"), escape_id("..")
('box%2Fp1%2F003', 'x_y', '%2E%2E')
"""

from __future__ import annotations

import hashlib
import logging
import os
import re
import shutil
import stat
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

import cv2
from filelock import FileLock, Timeout

from cbr.case import Case, ImageSource
from cbr.errors import InputError, StoreError
from cbr.files import ALLOW_OUTSIDE, read_file, under, within
from cbr.library import (MANIFEST, MAX_MANIFEST_BYTES, ManifestText, case_entry, case_from_entry,
                         entry_key, parse_cases, plain, read_manifest, write_manifest,
                         write_trajectory)

log = logging.getLogger(__name__)
LOCK_NAME = ".vcbr.lock"
LOCK_TIMEOUT = 120.0   # seconds a writer waits for another before giving up with a StoreError
RETAINED = "retained"
_MAX_NAME = 120
ORPHAN_AGE = 60.0      # seconds: a folder no manifest entry names is an orphan after this long
_RETAIN_FILE = re.compile(r"(initial|final)(\.[A-Za-z0-9]{1,8})?|trajectory\.csv")


def escape_id(case_id: str) -> str:
    """A folder name for a case id: reversible, never '.' or '..', at most ~120 characters."""
    out = re.sub(rb"[^A-Za-z0-9_-]", lambda m: b"%%%02X" % m.group(0)[0],
                 case_id.encode("utf-8")).decode("ascii")
    if len(out) > _MAX_NAME:  # keep names within filesystem limits: a prefix and a hash
        out = out[:_MAX_NAME - 17] + "~" + hashlib.sha1(case_id.encode()).hexdigest()[:16]
    return out


@dataclass
class Manifest:
    """A manifest as read under the lock: change ``entries`` (plain dicts, as in cases.yaml)."""

    name: str
    entries: list[dict[str, Any]]
    description: Any = None

    def find(self, case_id: str) -> dict[str, Any]:
        for entry in self.entries:
            if isinstance(entry, dict) and entry.get("id") == case_id:
                return entry
        raise InputError(f"no case with id {case_id!r} in the library")


class LibraryWriter:
    """Writes a library folder under its lock. ``lock`` is re-entrant within a process."""

    def __init__(self, root: Path, name: str):
        self.root = Path(root)
        self.name = name
        self.lock = FileLock(str(self.root / LOCK_NAME), timeout=LOCK_TIMEOUT)
        #: (os.stat of the manifest, its entries) as this writer last wrote them
        self.written: tuple[os.stat_result, list[dict[str, Any]]] | None = None
        #: the manifest as last written (name, entries, description), and its entries' YAML
        self._doc: tuple[bytes, str, list[Any], Any] | None = None
        self._text = ManifestText()
        #: whether the last transaction read a manifest another process (or a hand) wrote
        self.reread = True
        #: whether this library had a manifest when the writer was made (or has been written):
        #: one missing later was moved or deleted, and is not started again from nothing
        self.had_manifest = os.path.lexists(self.root / MANIFEST)

    @contextmanager
    def locked(self) -> Iterator[None]:
        """Hold the library lock (one-line StoreErrors when it cannot be taken)."""
        try:
            self.lock.acquire(poll_interval=0.005)
        except Timeout:
            raise StoreError(f"{self.root}: another writer has held the lock {LOCK_NAME} for "
                             f"more than {LOCK_TIMEOUT:.0f} s") from None
        except OSError as exc:
            raise StoreError(f"{self.root}: cannot take the lock {LOCK_NAME} "
                             f"({exc.strerror or exc}); is the library read-only?") from None
        try:
            yield
        finally:
            self.lock.release()

    @contextmanager
    def transaction(self) -> Iterator[Manifest]:
        """Under the lock, the manifest as on disk now; when the block ends without an
        exception, the changed manifest is checked (every entry loads, its files exist) and
        written atomically. An exception leaves the manifest as it was. Only new or edited
        entries are checked again: the others were checked when they were written."""
        with self.locked():
            doc = self._as_written()             # no one wrote it since: not parsed again
            self.reread = doc is None
            if doc is None:
                doc = self._read()
            manifest = Manifest(str(doc.get("name") or self.name), list(doc["cases"]),
                                doc.get("description"))
            self._clean_orphans(manifest.entries)
            read = {id(e): dict(e) if isinstance(e, dict) else e for e in manifest.entries}
            repeated = _repeated_ids(manifest.entries)     # a hand edit may have left some
            yield manifest
            changed = [e for e in manifest.entries if read.get(id(e)) != e]   # new or edited
            if _repeated_ids(manifest.entries) > repeated:
                raise InputError("the change would give two cases the same id")
            parse_cases(self.root, changed, check_images=False)
            self._doc = None
            data = write_manifest(self.root, manifest.name, manifest.entries,
                                  manifest.description, self._text)
            self.written = ((self.root / MANIFEST).stat(), manifest.entries)
            self._doc = (data, manifest.name, [dict(e) if isinstance(e, dict) else e   # entries
                                               for e in manifest.entries], manifest.description)
            self.had_manifest = True

    def _read(self) -> dict[str, Any]:
        """The manifest on disk (a FIFO, a folder, an empty file: refused); a library without
        one starts empty, unless it had one (moved or deleted: nothing is written)."""
        if os.path.lexists(self.root / MANIFEST):
            return read_manifest(self.root)
        if self.had_manifest or self._holds_retained():
            raise StoreError(f"{self.root}: {MANIFEST} is missing (moved or deleted?); nothing "
                             "is written: a new manifest would leave out every case of the "
                             "library (put it back, or remove the folder's retained/ cases)")
        return {"name": self.name, "cases": []}

    def _as_written(self) -> dict[str, Any] | None:
        """The manifest as this writer last wrote it (each entry a copy: a transaction may
        change them), when the file on disk holds exactly the bytes it wrote (read and compared:
        a file's inode, size and time can all be the same after another write on a file system
        of coarse times); else None, and the manifest is read and parsed."""
        if self._doc is None:
            return None
        try:
            now = read_file(self.root / MANIFEST, MAX_MANIFEST_BYTES, "manifest", InputError)
        except (InputError, OSError):
            return None
        data, name, entries, description = self._doc
        if now != data:
            return None
        return {"name": name, "description": description,
                "cases": [dict(e) if isinstance(e, dict) else e for e in entries]}

    def retain(self, case: Case) -> Case:
        """Write ``case``'s files and add it to the manifest; returns the case as stored. A
        duplicate id, here or written by another process, or a field the manifest cannot hold
        is refused before anything is written."""
        folder = self.root / RETAINED / escape_id(case.id)
        base = os.path.realpath(self.root / RETAINED)
        if os.path.lexists(self.root / RETAINED) and not within(base, os.path.realpath(self.root)):
            raise StoreError(f"{self.root}: {RETAINED}/ leads out of the library folder (a "
                             f"symlink); a case is not written there (${ALLOW_OUTSIDE} names the "
                             "folders outside it that may hold a library's files)")
        created = False
        try:
            with self.transaction() as manifest:
                if any(isinstance(e, dict) and e.get("id") == case.id for e in manifest.entries):
                    raise InputError(f"case {case.id}: field 'id' is a duplicate")
                stored = self._stored(case, folder)
                entry = case_entry(stored, self.root)
                case_from_entry(self.root, entry, len(manifest.entries), False, check_files=False)
                created = not folder.exists()
                self._write_files(case, stored, folder)
                manifest.entries.append(entry)
        except BaseException:
            if created and folder.exists():   # no orphan files: only the folder it created,
                with self._retained_fd() as fd:   # by descriptor (or through an allowed symlink)
                    shutil.rmtree(folder.name if fd is not None else folder, ignore_errors=True,
                                  dir_fd=fd)
            raise
        return stored

    def remove(self, case_id: str) -> dict[str, Any]:
        """Take a case out of the manifest, then delete its folder under ``retained/`` unless
        another case uses its files (files elsewhere, the cases it was made with, stay); returns
        its entry. A crash between the two steps leaves orphan files (removed at a later write,
        ``_clean_orphans``), never a case without its images. Nothing is deleted when
        ``retained/`` is not a real folder of the library (a symlink to elsewhere): the entry
        goes, the files stay."""
        with self.transaction() as manifest:
            entry = manifest.find(case_id)
            manifest.entries = [e for e in manifest.entries if e is not entry]
            rest = [self.root / str(e.get(k)) for e in manifest.entries if isinstance(e, dict)
                    for k in ("initial", "final")]
        folder = self.root / RETAINED / escape_id(case_id)
        if folder.is_dir() and not any(_inside(p, folder) for p in rest):
            with self._retained_fd() as fd:
                if fd is None:
                    log.warning("%s: the files of case %s are left: %s/ is not a folder of the "
                                "library (a symlink?)", self.root, case_id, RETAINED)
                else:        # by descriptor, never following a symlink out of the library
                    shutil.rmtree(folder.name, ignore_errors=True, dir_fd=fd)
        return entry

    def _holds_retained(self) -> bool:
        """Whether ``retained/`` holds any case folder (the library has had cases written)."""
        with self._retained_fd() as fd:
            if fd is None:
                return os.path.lexists(self.root / RETAINED)
            with os.scandir(fd) as found:
                return any(True for _ in found)

    def remove_refused(self, position: int, key: str) -> dict[str, Any]:
        """Take out the manifest entry at ``position`` (0-based), refused as ``key`` (``#N``: it
        has no usable id), provided it is still that entry; its files stay (an orphan folder is
        cleaned at a later write)."""
        with self.transaction() as manifest:
            entries = manifest.entries
            entry = entries[position] if 0 <= position < len(entries) else None
            earlier = {e["id"] for e in entries[:max(position, 0)]
                       if isinstance(e, dict) and isinstance(e.get("id"), str)}
            repeated = isinstance(entry, dict) and isinstance(entry.get("id"), str) and \
                entry["id"] in earlier                                      # a duplicate id
            if entry is None or (entry_key(entry, position) != key and not repeated):
                raise InputError(f"manifest entry {key} is no longer the refused one (the manifest "
                                 "changed); see the memory's skipped entries again")
            manifest.entries = entries[:position] + entries[position + 1:]
        return entry if isinstance(entry, dict) else {"entry": entry}

    @contextmanager
    def _retained_fd(self) -> Iterator[int | None]:
        """A descriptor of ``retained/`` when it is a real folder of the library (neither it nor
        the library's own path traversed through a symlink there), else None."""
        fds: list[int] = []
        try:
            fds.append(os.open(os.path.realpath(self.root), os.O_RDONLY | os.O_DIRECTORY))
            fds.append(os.open(RETAINED, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW, dir_fd=fds[0]))
        except OSError:
            pass
        try:
            yield fds[1] if len(fds) == 2 else None
        finally:
            for fd in fds:
                os.close(fd)

    def _clean_orphans(self, entries: list[Any]) -> None:
        """Under the lock: remove what an interrupted retain left, the folders under
        ``retained/`` that no manifest entry's file reaches (by its resolved path:
        ``_named_folders``), older than ``ORPHAN_AGE`` seconds and holding
        only what a retain writes (``initial.*``, ``final.*``, ``trajectory.csv``, all regular
        files). Everything by descriptor: nothing outside the library, no symlink followed."""
        now = time.time()
        for tmp in self.root.glob(".cases.*.yaml.tmp"):   # a manifest write killed midway
            try:
                st = tmp.lstat()
                if stat.S_ISREG(st.st_mode) and now - st.st_mtime > ORPHAN_AGE:
                    tmp.unlink()
            except OSError as exc:
                log.info("%s: %s is not removed (%s)", self.root, tmp.name, exc)
        with self._retained_fd() as fd:
            if fd is None:
                return
            with os.scandir(fd) as found:
                candidates = [d.name for d in found if d.is_dir(follow_symlinks=False)
                              and now - d.stat(follow_symlinks=False).st_mtime > ORPHAN_AGE]
            # a folder an entry names in its text is kept without resolving anything (keeping
            # is the safe side); only the others are decided by resolved paths (10,000 entries:
            # 0.2 s of every write)
            if candidates:
                by_text = _named_by_text(entries)
                candidates = [c for c in candidates if c not in by_text]
            if candidates:
                named = self._named_folders(entries)
                candidates = [c for c in candidates if c not in named]
            for name in candidates:
                try:
                    _remove_orphan(fd, name)
                except OSError as exc:
                    log.info("%s: %s/%s is not removed (%s)", self.root, RETAINED, name, exc)

    def _named_folders(self, entries: list[Any]) -> set[str]:
        """The folders of ``retained/`` that some entry's file lies in, decided by the resolved
        path (every symlink followed), not by its text: ``alias/x/initial.jpg`` through a symlink
        ``alias -> retained`` keeps ``retained/x``. Folders are resolved once per cleaning."""
        root = os.path.realpath(self.root)
        base = os.path.realpath(os.path.join(root, RETAINED))
        folders: dict[str, str] = {}
        named = set()
        for entry in entries:
            for key in ("initial", "final", "trajectory"):
                value = entry.get(key) if isinstance(entry, dict) else None
                if not isinstance(value, str) or not value or "\x00" in value:
                    continue
                folder, name = os.path.split(os.path.normpath(value))
                if folder not in folders:
                    folders[folder] = os.path.realpath(os.path.join(root, folder))
                path = os.path.join(folders[folder], name)
                if os.path.islink(path):
                    path = os.path.realpath(path)
                if under(path, base) and path != base:
                    named.add(os.path.relpath(path, base).split(os.sep)[0])
        return named

    def relabel(self, case_id: str, label: str | None = None,
                metadata: dict | None = None) -> dict[str, Any]:
        """Give a case a new label and/or merge ``metadata`` into its own (a key set to None is
        removed); returns its entry as written."""
        if label is not None and (not isinstance(label, str) or not label.strip()):
            raise InputError(f"case {case_id}: a label must be a non-empty string")
        with self.transaction() as manifest:
            entry = manifest.find(case_id)
            if label is not None:
                entry["label"] = label
            for key, value in _checked_metadata(case_id, metadata).items():
                if value is None:
                    entry.pop(key, None)
                else:
                    entry[key] = value
        return entry

    def _stored(self, case: Case, folder: Path) -> Case:
        """The case as it will be stored: its files' paths inside the library."""
        paths = {}
        for key, src in (("initial", case.initial), ("final", case.final)):
            if src.path is not None and src.path.resolve().is_relative_to(self.root.resolve()):
                paths[key] = src.path
            else:
                ext = src.path.suffix.lower() if src.path is not None and src.path.suffix else ".png"
                paths[key] = folder / f"{key}{ext}"
        metadata = dict(case.metadata)
        if case.trajectory is not None:
            metadata["_trajectory_path"] = (folder / "trajectory.csv").relative_to(self.root).as_posix()
        root = os.path.realpath(self.root)      # its files are read inside the library only
        return Case(ImageSource(paths["initial"], root), ImageSource(paths["final"], root),
                    objects=list(case.objects), object_features=dict(case.object_features),
                    parameters=dict(case.parameters), trajectory=case.trajectory,
                    id=case.id, label=case.label, group=case.group, metadata=metadata)

    def _write_files(self, case: Case, stored: Case, folder: Path) -> None:
        folder.mkdir(parents=True, exist_ok=True)
        for src, dest in ((case.initial, stored.initial.path), (case.final, stored.final.path)):
            assert dest is not None
            if src.path is not None and src.path == dest:
                continue
            if src.path is not None:   # read as every image is: a regular file, bounded
                Path(dest).write_bytes(src.file_bytes())
            else:   # encoded in memory, then written: a full disk is an OSError (ENOSPC), never
                ok, data = cv2.imencode(Path(dest).suffix or ".png", src.image)   # a short file
                if not ok:
                    raise StoreError(f"case {case.id}: cannot encode {Path(dest).name}")
                Path(dest).write_bytes(data.tobytes())
        if case.trajectory is not None:
            write_trajectory(folder / "trajectory.csv", case.trajectory)


def _repeated_ids(entries: list[Any]) -> int:
    """How many entries repeat an id given before them."""
    ids = [e["id"] for e in entries if isinstance(e, dict) and isinstance(e.get("id"), str)]
    return len(ids) - len(set(ids))


def _remove_orphan(parent: int, name: str) -> None:
    """Remove the folder ``name`` of the folder open as ``parent`` if it holds only files a
    retain writes; relative to descriptors, never following a symlink."""
    fd = os.open(name, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW, dir_fd=parent)
    try:
        with os.scandir(fd) as found:
            files = [(d.name, d.is_file(follow_symlinks=False)) for d in found]
        if not all(ok and _RETAIN_FILE.fullmatch(f) for f, ok in files):
            return        # not only what a retain writes: someone else's, left alone
        for f, _ in files:
            os.unlink(f, dir_fd=fd)
    finally:
        os.close(fd)
    os.rmdir(name, dir_fd=parent)
    log.info("removed %s/%s, left by an interrupted retain", RETAINED, name)


def _inside(path: Path | None, folder: Path) -> bool:
    return path is not None and path.resolve().is_relative_to(folder.resolve())


#: manifest fields a metadata key may not name (they have their own meaning)
RESERVED_KEYS = frozenset({"id", "label", "initial", "final", "trajectory", "group", "objects",
                           "object_features", "parameters"})


def _checked_metadata(case_id: str, metadata: dict | None) -> dict:
    if metadata is None:
        return {}
    if not isinstance(metadata, dict) or not all(isinstance(k, str) for k in metadata):
        raise InputError(f"case {case_id}: metadata must be a mapping with string keys")
    for key in metadata:
        if key in RESERVED_KEYS or key.startswith("_"):
            raise InputError(f"case {case_id}: metadata key {key!r} is reserved")
        plain(key, f"case {case_id}: metadata key")      # valid text (no lone surrogate)
    return {k: None if v is None else plain(v, f"case {case_id}: metadata {k!r}")
            for k, v in metadata.items()}


def _named_by_text(entries: list[Any]) -> set[str]:
    """The folders ``retained/NAME/...`` that entries' file fields name as text."""
    named = set()
    prefix = RETAINED + "/"
    for entry in entries:
        if isinstance(entry, dict):
            for key in ("initial", "final", "trajectory"):
                value = entry.get(key)
                if isinstance(value, str) and value.startswith(prefix):
                    named.add(value[len(prefix):].split("/", 1)[0])
    return named


def relabelled(case: Case, label: str | None = None, metadata: dict | None = None) -> Case:
    """A copy of ``case`` with a new label and/or metadata merged in (None removes a key)."""
    if label is not None and (not isinstance(label, str) or not label.strip()):
        raise InputError(f"case {case.id}: field 'label' must be a non-empty string")
    meta = dict(case.metadata)
    for key, value in _checked_metadata(case.id, metadata).items():
        if value is None:
            meta.pop(key, None)
        else:
            meta[key] = value
    return Case(case.initial, case.final, objects=list(case.objects),
                object_features=dict(case.object_features), parameters=dict(case.parameters),
                trajectory=case.trajectory, id=case.id, label=label or case.label,
                group=case.group, metadata=meta)
