"""One's own demonstrations into a case library: ``init_library`` makes an empty one,
``read_source`` reads what an import names, ``import_items`` copies it in.

Two source layouts (docs/library-format.md):

- a folder ``SRC/LABEL/DEMO/`` holding ``initial.(jpg|jpeg|png)`` and ``final.(jpg|jpeg|png)``,
  and optionally ``trajectory.csv``: a case with id ``LABEL/DEMO`` and label ``LABEL``;
- a CSV file with a header line naming the columns ``label``, ``initial``, ``final`` and
  optionally ``group``, ``trajectory``, ``id`` (any other column is metadata, kept as text);
  paths relative to the CSV's folder. Without an ``id`` column a row's id is
  ``LABEL/<12 hex digits of its images' content hash>``: the same row, wherever it stands,
  gets the same id.

Every entry is checked before anything is written (its images decode, its trajectory reads, its
id and label are valid); a bad one is reported with its path and left out, the rest imported
(``strict``: nothing is written when any is bad). The files are copied to ``retained/<escaped
id>/`` and the manifest extended by ``LibraryWriter.transaction`` (cbr/retained.py), under the
library's lock, in batches: a batch that fails leaves the manifest as it was and removes the
folders it created; an interrupted import keeps the batches written before. An id the library
holds already with the same images is left as it is, so running an import again adds nothing;
with other images it is reported, never replaced.
"""

from __future__ import annotations

import csv
import hashlib
import io
import os
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable

from cbr.case import MAX_IMAGE_BYTES, MAX_LABEL, Case, ImageSource, check_text, decode_image
from cbr.errors import InputError, StoreError
from cbr.files import read_file, read_text, within
from cbr.library import MANIFEST, MAX_TRAJECTORY_BYTES, read_manifest, read_trajectory, write_manifest
from cbr.retained import LOCK_NAME, RESERVED_KEYS, RETAINED, LibraryWriter, escape_id

IMAGE_SUFFIXES = (".jpg", ".jpeg", ".png")
MAX_CSV_BYTES = 64 << 20
#: a batch is written under the lock when it holds this many cases or took this many seconds
BATCH_CASES, BATCH_SECONDS = 200, 2.0
#: what a library folder holds that is derived or transient (a new library's .gitignore)
DERIVED = (".vcbr-cache.sqlite*", ".vcbr-index/", LOCK_NAME, ".cases.*.yaml.tmp")


@dataclass
class Item:
    """One demonstration an import names: where it came from (``where``, for reports) and the
    files to copy. ``digests`` are filled by ``check_item``."""

    where: str
    id: str
    label: str
    initial: Path
    final: Path
    trajectory: Path | None = None
    group: str | None = None
    metadata: dict[str, str] = field(default_factory=dict)
    digests: tuple[str, str] | None = None


@dataclass
class Report:
    """What an import did: ids imported, ids already held with the same images, and the
    entries left out (``where`` -> the one-line reason)."""

    imported: list[str] = field(default_factory=list)
    present: list[str] = field(default_factory=list)
    problems: dict[str, str] = field(default_factory=dict)
    cases: int = 0      # the library's case count afterwards


def init_library(library_dir: str | Path, name: str | None = None) -> Path:
    """Make an empty case library (``cases: []``) in a new or empty folder; refuse one that
    holds a library already or any other file."""
    root = Path(library_dir)
    if os.path.lexists(root) and not root.is_dir():
        raise InputError(f"{root} exists and is not a folder")
    if root.is_dir():
        if os.path.lexists(root / MANIFEST):
            raise InputError(f"{root} already holds a case library ({MANIFEST}); nothing is changed")
        held = sorted(os.listdir(root))
        if held:
            raise InputError(f"{root} is not empty (it holds {len(held)} entries, e.g. "
                             f"{ascii(held[0])[1:-1]}); vcbr init makes a library in a new or empty folder")
    label = name if name is not None else root.resolve().name or "library"
    check_text(label, "the library's name", 256)
    root.mkdir(parents=True, exist_ok=True)
    write_manifest(root, label, [])
    (root / ".gitignore").write_text("# derived from the cases, safe to delete\n" +
                                     "".join(f"{p}\n" for p in DERIVED), encoding="utf-8")
    return root


# -- reading a source --------------------------------------------------------------------------
def read_source(source: str | Path) -> tuple[list[Item], dict[str, str]]:
    """The items a source names (a folder of ``LABEL/DEMO/`` folders, or a CSV file) and the
    entries already seen to be bad (``where`` -> reason). Not yet checked: ``check_item``."""
    src = Path(source)
    if not os.path.lexists(src):
        raise InputError(f"--from: {src} not found")
    if src.is_dir():
        return _folder_items(src)
    if src.is_file() and src.suffix.lower() == ".csv":
        return _csv_items(src)
    raise InputError(f"--from: {src} is neither a folder of LABEL/DEMO/ folders nor a .csv file")


def _visible(folder: Path) -> list[Path]:
    """The entries of ``folder`` that are not hidden (``.git``, ``.DS_Store``), sorted."""
    return sorted((p for p in folder.iterdir() if not p.name.startswith(".")), key=lambda p: p.name)


def _folder_items(src: Path) -> tuple[list[Item], dict[str, str]]:
    items: list[Item] = []
    problems: dict[str, str] = {}
    labels = [p for p in _visible(src) if p.is_dir()]
    if not labels:
        raise InputError(f"--from: {src} holds no LABEL/ folder (the layout is "
                         "LABEL/DEMO/initial.jpg + final.jpg)")
    for label_dir in labels:
        loose = [p.name for p in _visible(label_dir) if p.is_file() and p.suffix.lower() in IMAGE_SUFFIXES]
        if loose:           # LABEL/initial.jpg: one level too shallow, or another layout altogether
            problems[str(label_dir)] = (f"holds images directly ({', '.join(loose[:3])}"
                                        f"{', ...' if len(loose) > 3 else ''}); the layout is "
                                        "LABEL/DEMO/initial.jpg + final.jpg (a case library is not a "
                                        "source: its cases.yaml names its images)")
        for demo in (p for p in _visible(label_dir) if p.is_dir()):
            found: dict[str, Any] = {}
            held = list(demo.iterdir())
            for state in ("initial", "final"):       # initial.jpg, initial.PNG, final.jpeg
                paths = [p for p in held if p.stem.lower() == state and p.suffix.lower() in IMAGE_SUFFIXES]
                if len(paths) != 1:
                    what = "is missing" if not paths else \
                        f"is ambiguous ({', '.join(sorted(p.name for p in paths))})"
                    problems[str(demo)] = f"{state}.(jpg|png) {what}"
                    break
                found[state] = paths[0]
            else:
                traj = demo / "trajectory.csv"
                items.append(Item(str(demo), f"{label_dir.name}/{demo.name}", label_dir.name,
                                  found["initial"], found["final"],
                                  traj if os.path.lexists(traj) else None))
    if not items and not problems:
        raise InputError(f"--from: {src} holds no LABEL/DEMO/ folder")
    return items, problems


CSV_COLUMNS = ("label", "initial", "final")
CSV_OPTIONAL = ("group", "trajectory", "id")


def _csv_items(src: Path) -> tuple[list[Item], dict[str, str]]:
    text = read_text(src, MAX_CSV_BYTES, "CSV file", InputError).lstrip("\ufeff")
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise InputError(f"--from: {src} is empty; its first line names the columns "
                         f"{','.join(CSV_COLUMNS)}") from None
    except csv.Error as exc:
        raise InputError(f"--from: {src}: not CSV: {exc}") from None
    missing = [c for c in CSV_COLUMNS if c not in header]
    if missing:
        raise InputError(f"--from: {src}: column(s) {', '.join(missing)} missing from the header "
                         f"line (it names {ascii(','.join(header))[1:-1][:80]})")
    repeated = sorted({h for h in header if header.count(h) > 1})
    reserved = sorted(h for h in header if h not in CSV_COLUMNS + CSV_OPTIONAL and
                      (h in RESERVED_KEYS or h.startswith("_") or not h))
    if repeated or reserved:
        raise InputError(f"--from: {src}: column(s) {', '.join(map(repr, repeated + reserved))} "
                         "repeated, empty or reserved (metadata columns may not be named so)")
    items: list[Item] = []
    problems: dict[str, str] = {}
    base = src.parent
    try:
        for row in reader:
            where = f"{src}:{reader.line_num}"
            if not any(cell.strip() for cell in row):
                continue
            if len(row) != len(header):
                problems[where] = f"{len(row)} cells, the header names {len(header)} columns"
                continue
            cells = {h: cell.strip() for h, cell in zip(header, row)}
            bad = [c for c in CSV_COLUMNS if not cells[c]]
            if bad:
                problems[where] = f"empty {', '.join(bad)}"
                continue
            traj = cells.get("trajectory") or None
            items.append(Item(where, cells.get("id") or "", cells["label"],
                              base / cells["initial"], base / cells["final"],
                              base / traj if traj else None, cells.get("group") or None,
                              {k: v for k, v in cells.items()
                               if k not in CSV_COLUMNS + CSV_OPTIONAL and v}))
    except csv.Error as exc:
        raise InputError(f"--from: {src}:{reader.line_num}: not CSV: {exc}") from None
    return items, problems


# -- checking ----------------------------------------------------------------------------------
def check_item(item: Item) -> None:
    """Refuse (one-line InputError) an item whose images do not decode, whose trajectory does
    not read or whose id, label or group is not valid; fill in its digests and, for a CSV row
    without one, its id."""
    digests = []
    for state, path in (("initial", item.initial), ("final", item.final)):
        try:
            data = read_file(path, MAX_IMAGE_BYTES, "image", InputError) if os.path.lexists(path) \
                else None
            if data is None or os.path.isdir(path):
                raise InputError(f"{state} image {path} not found")
            decode_image(data, str(path))
        except InputError as exc:
            text = str(exc)
            raise InputError(text if str(path) in text else f"{state}: {text}") from None
        digests.append(hashlib.sha1(data).hexdigest())
    if item.trajectory is not None:
        if not item.trajectory.is_file():
            raise InputError(f"trajectory {item.trajectory} not found (or not a regular file)")
        read_trajectory(item.trajectory)
    item.digests = (digests[0], digests[1])
    if not item.id:
        content = hashlib.sha1((digests[0] + digests[1]).encode()).hexdigest()
        item.id = f"{item.label}/{content[:12]}"
    try:
        check_text(item.label, "label", MAX_LABEL)
        if not item.label.strip():
            raise InputError("the label is empty or blank")
        Case(ImageSource(item.initial), ImageSource(item.final), id=item.id, label=item.label,
             group=item.group)
    except InputError as exc:
        raise InputError(str(exc).replace(f"case {item.id}: ", "")) from None


def check_items(items: Iterable[Item], problems: dict[str, str]) -> list[Item]:
    """The items that pass ``check_item`` and have an id no earlier one has; the others are
    recorded in ``problems``."""
    good: list[Item] = []
    ids: dict[str, str] = {}
    for item in items:
        try:
            check_item(item)
        except InputError as exc:
            problems[item.where] = str(exc)
            continue
        if item.id in ids:
            problems[item.where] = f"id {item.id} repeats {ids[item.id]}'s"
            continue
        ids[item.id] = item.where
        good.append(item)
    return good


# -- writing -----------------------------------------------------------------------------------
def _same_images(root: Path, entry: dict[str, Any], item: Item) -> bool:
    """Whether a manifest entry's two images are the item's (by content)."""
    real = os.path.realpath(root)
    try:
        held = tuple(ImageSource(root / str(entry.get(k)), real).digest() for k in ("initial", "final"))
    except InputError:
        return False
    return held == item.digests


def import_items(library_dir: str | Path, items: list[Item], report: Report,
                 progress: Callable[[int], None] | None = None) -> Report:
    """Copy checked items into the library: their files to ``retained/<escaped id>/``, their
    entries appended to the manifest, a batch per transaction of the library's writer.
    ``progress(n)`` is told of every n items done."""
    root = Path(library_dir)
    doc = read_manifest(root)
    writer = LibraryWriter(root, str(doc.get("name") or root.name))
    base = os.path.realpath(root / RETAINED)
    if os.path.lexists(root / RETAINED) and not within(base, os.path.realpath(root)):
        raise StoreError(f"{root}: {RETAINED}/ leads out of the library folder (a symlink); "
                         "nothing is imported")
    pending = []
    known = {e.get("id"): e for e in doc["cases"] if isinstance(e, dict)}
    for item in items:        # what an earlier run imported: no transaction at all
        if item.id in known and _same_images(root, known[item.id], item):
            report.present.append(item.id)
        else:
            pending.append(item)
    if progress and len(pending) < len(items):
        progress(len(items) - len(pending))
    while pending:
        batch, created, started = [], [], time.monotonic()
        try:
            with writer.transaction() as manifest:
                held = {e.get("id"): e for e in manifest.entries if isinstance(e, dict)}
                while pending and len(batch) < BATCH_CASES and \
                        time.monotonic() - started < BATCH_SECONDS:
                    item = pending.pop(0)
                    batch.append(item)
                    if item.id in held:
                        if _same_images(root, held[item.id], item):
                            report.present.append(item.id)
                        else:
                            report.problems[item.where] = (
                                f"the library holds a case {item.id} with other images already "
                                "(not replaced; vcbr remove it first to import this one)")
                        continue
                    entry, folder = _copy(root, item, created)
                    manifest.entries.append(entry)
                    held[item.id] = entry
                    report.imported.append(item.id)
        except BaseException:
            for folder in created:
                shutil.rmtree(folder, ignore_errors=True)
            done = {i.id for i in batch}
            report.imported = [i for i in report.imported if i not in done]
            raise
        if progress:
            progress(len(batch))
    report.cases = len(read_manifest(root)["cases"])
    return report


def _copy(root: Path, item: Item, created: list[Path]) -> tuple[dict[str, Any], Path]:
    """Write an item's files into the library; its manifest entry and folder."""
    folder = root / RETAINED / escape_id(item.id)
    if not folder.exists():
        folder.mkdir(parents=True)
        created.append(folder)
    rel = f"{RETAINED}/{folder.name}"
    entry: dict[str, Any] = {"id": item.id, "label": item.label}
    for state, path in (("initial", item.initial), ("final", item.final)):
        name = f"{state}{path.suffix.lower()}"
        (folder / name).write_bytes(read_file(path, MAX_IMAGE_BYTES, "image", InputError))
        entry[state] = f"{rel}/{name}"
    if item.trajectory is not None:
        (folder / "trajectory.csv").write_bytes(
            read_file(item.trajectory, MAX_TRAJECTORY_BYTES, "trajectory", InputError))
        entry["trajectory"] = f"{rel}/trajectory.csv"
    if item.group is not None:
        entry["group"] = item.group
    entry.update(item.metadata)
    return entry, folder
