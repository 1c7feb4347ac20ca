"""Persistence of retained cases: their files under ``retained/`` and the manifest.

Every write takes the library's inter-process lock (``.vcbr.lock``, the ``filelock`` package),
re-reads the manifest from disk, adds the change and replaces the manifest atomically, so writers
in several processes never lose each other's cases. A case's files go to
``retained/<escaped id>/``, where the escape is reversible (every byte outside ``A-Za-z0-9_-``
becomes ``%XX``), so two ids never share a folder.

>>> escape_id("box/p1/003"), escape_id("x_y"), escape_id("..")
('box%2Fp1%2F003', 'x_y', '%2E%2E')
"""

from __future__ import annotations

import hashlib
import re
import shutil
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

import cv2
from filelock import FileLock

from cbr.case import Case, ImageSource
from cbr.errors import InputError, VCBRError
from cbr.library import MANIFEST, case_entry, load_library, write_manifest, write_trajectory

LOCK_NAME = ".vcbr.lock"
RETAINED = "retained"
_MAX_NAME = 120


def escape_id(case_id: str) -> str:
    """A folder name for a case id: reversible, never '.' or '..', at most ~120 characters."""
    out = re.sub(rb"[^A-Za-z0-9_-]", lambda m: b"%%%02X" % m.group(0)[0],
                 case_id.encode("utf-8")).decode("ascii")
    if len(out) > _MAX_NAME:  # keep names within filesystem limits: a prefix and a hash
        out = out[:_MAX_NAME - 17] + "~" + hashlib.sha1(case_id.encode()).hexdigest()[:16]
    return out


class LibraryWriter:
    """Writes cases into a library folder under its lock."""

    def __init__(self, root: Path, name: str):
        self.root = Path(root)
        self.name = name
        self.lock = FileLock(str(self.root / LOCK_NAME), timeout=120)

    @contextmanager
    def locked(self) -> Iterator[list[Case]]:
        """Hold the library lock; yields the cases on disk now (a fresh read of the manifest)."""
        with self.lock:
            if (self.root / MANIFEST).is_file():
                _, cases = load_library(self.root, check_images=False)
            else:
                cases = []
            yield cases

    def retain(self, case: Case) -> tuple[Case, list[Case]]:
        """Write ``case``'s files and add it to the manifest; returns (the case as stored, every
        case on disk before it). A duplicate id, here or written by another process, is refused
        and nothing is written."""
        with self.locked() as on_disk:
            if any(c.id == case.id for c in on_disk):
                raise InputError(f"case {case.id}: field 'id' is a duplicate")
            folder = self.root / RETAINED / escape_id(case.id)
            created = not folder.exists()
            try:
                stored = self._write_files(case, folder)
                write_manifest(self.root, self.name,
                               [case_entry(c, self.root) for c in on_disk] + [case_entry(stored, self.root)])
            except BaseException:
                if created and folder.exists():
                    shutil.rmtree(folder, ignore_errors=True)  # no orphan files
                raise
            return stored, on_disk

    def _write_files(self, case: Case, folder: Path) -> Case:
        folder.mkdir(parents=True, exist_ok=True)
        paths = {}
        for key, src in (("initial", case.initial), ("final", case.final)):
            if src.path is not None and src.path.resolve().is_relative_to(self.root.resolve()):
                paths[key] = src.path
                continue
            ext = src.path.suffix.lower() if src.path is not None else ".png"
            dest = folder / f"{key}{ext}"
            if src.path is not None:
                shutil.copyfile(src.path, dest)
            elif not cv2.imwrite(str(dest), src.image):
                raise VCBRError(f"case {case.id}: cannot write {dest}")
            paths[key] = dest
        metadata = dict(case.metadata)
        if case.trajectory is not None:
            tpath = folder / "trajectory.csv"
            write_trajectory(tpath, case.trajectory)
            metadata["_trajectory_path"] = tpath.relative_to(self.root).as_posix()
        return Case(ImageSource(paths["initial"]), ImageSource(paths["final"]),
                    objects=list(case.objects), object_features=dict(case.object_features),
                    parameters=dict(case.parameters), trajectory=case.trajectory,
                    id=case.id, label=case.label, group=case.group, metadata=metadata)

    # -- maintenance: remove, relabel -------------------------------------------------------
    def remove(self, case_id: str) -> tuple[Case, list[Case]]:
        """Take a case out of the manifest (re-read under the lock, replaced atomically), then
        delete its files under ``retained/``; returns (the removed case, the cases on disk
        after). Files elsewhere in the library (the cases it was made with) are left alone. A
        crash between the two steps leaves orphan files, never a case without its images."""
        with self.locked() as on_disk:
            gone = next((c for c in on_disk if c.id == case_id), None)
            if gone is None:
                raise InputError(f"no case with id {case_id!r} in {self.name}")
            rest = [c for c in on_disk if c.id != case_id]
            write_manifest(self.root, self.name, [case_entry(c, self.root) for c in rest])
            folder = self.root / RETAINED / escape_id(case_id)
            if folder.is_dir() and not folder.is_symlink() and not any(
                    _inside(src.path, folder) for c in rest for src in (c.initial, c.final)):
                shutil.rmtree(folder, ignore_errors=True)   # unless another case uses its files
            return gone, rest

    def relabel(self, case_id: str, label: str | None = None,
                metadata: dict | None = None) -> tuple[Case, list[Case]]:
        """Change a case's label and/or merge ``metadata`` into its own (a key set to None is
        removed), under the lock; returns (the changed case, the cases on disk after)."""
        with self.locked() as on_disk:
            at = next((i for i, c in enumerate(on_disk) if c.id == case_id), None)
            if at is None:
                raise InputError(f"no case with id {case_id!r} in {self.name}")
            cases = list(on_disk)
            cases[at] = relabelled(cases[at], label, metadata)
            write_manifest(self.root, self.name, [case_entry(c, self.root) for c in cases])
            return cases[at], cases


def _inside(path: Path | None, folder: Path) -> bool:
    return path is not None and path.resolve().is_relative_to(folder.resolve())


#: manifest fields a metadata key may not name (they have their own meaning)
RESERVED_KEYS = frozenset({"id", "label", "initial", "final", "trajectory", "group", "objects",
                           "object_features", "parameters"})


def relabelled(case: Case, label: str | None = None, metadata: dict | None = None) -> Case:
    """A copy of ``case`` with a new label and/or metadata merged in (None removes a key)."""
    if label is not None and (not isinstance(label, str) or not label.strip()):
        raise InputError(f"case {case.id}: field 'label' must be a non-empty string")
    meta = dict(case.metadata)
    if metadata is not None:
        if not isinstance(metadata, dict) or not all(isinstance(k, str) for k in metadata):
            raise InputError(f"case {case.id}: metadata must be a mapping with string keys")
        for key, value in metadata.items():
            if key in RESERVED_KEYS or key.startswith("_"):
                raise InputError(f"case {case.id}: metadata key {key!r} is reserved")
            if value is None:
                meta.pop(key, None)
            else:
                meta[key] = value
    return Case(case.initial, case.final, objects=list(case.objects),
                object_features=dict(case.object_features), parameters=dict(case.parameters),
                trajectory=case.trajectory, id=case.id, label=label or case.label,
                group=case.group, metadata=meta)
