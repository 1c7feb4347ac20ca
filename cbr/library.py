"""Case libraries on disk: a folder with a ``cases.yaml`` manifest, validated on load.

Manifest format (paths relative to the manifest's folder)::

    name: kitchen
    cases:
      - id: box/p1/003
        label: close-box
        initial: box/p1/003/initial.jpg
        final: box/p1/003/final.jpg
        trajectory: box/p1/003/trajectory.csv   # optional
        group: p1                               # optional
        objects: [box-a]                        # optional
        skill: close                            # any further key is metadata

Every value must be plain YAML data (strings, finite numbers, booleans, dates, lists, mappings
with string keys), nested at most ``MAX_DEPTH`` deep: what does not round-trip through the
manifest is refused when a library is loaded or a case retained, before anything is written.
"""

from __future__ import annotations

import datetime
import math
import os
import tempfile
from pathlib import Path
from typing import Any, Iterable

import numpy as np
import yaml

from cbr.case import MAX_ID, Case, ImageSource, check_text, read_image
from cbr.errors import InputError
from cbr.files import ALLOW_OUTSIDE, read_file, read_text, within

MANIFEST = "cases.yaml"
MAX_MANIFEST_BYTES = 256 << 20
MAX_TRAJECTORY_BYTES = 64 << 20
MAX_DEPTH = 32
_RESERVED = {"id", "label", "initial", "final", "trajectory", "group", "objects",
             "object_features", "parameters"}

try:  # libyaml is much faster for libraries of tens of thousands of cases
    _Loader: Any = yaml.CSafeLoader
    _Dumper: Any = yaml.CSafeDumper
except AttributeError:  # pragma: no cover - PyYAML built without libyaml
    _Loader, _Dumper = yaml.SafeLoader, yaml.SafeDumper


def read_trajectory(path: Path, root: str | None = None) -> np.ndarray:
    """An action model from CSV: a header line of column names, then one row per time step.
    A regular file of at most ``MAX_TRAJECTORY_BYTES``; with ``root`` (a library folder), one
    that resolves inside it (cbr/files.py)."""
    return parse_trajectory(read_text(path, MAX_TRAJECTORY_BYTES, "trajectory", InputError, inside=root),
                            f"trajectory {path}")


def parse_trajectory(text: str, where: str) -> np.ndarray:
    """The action model of CSV ``text`` (as ``read_trajectory``); ``where`` names it in errors.

    >>> parse_trajectory("x,y\\n1,2\\n3,4\\n", "t").tolist()
    [[1.0, 2.0], [3.0, 4.0]]
    """
    lines = text.splitlines()
    names = lines[0].split(",") if lines else []
    if len(names) < 2 or all(_number(v) is not None for v in names):
        raise InputError(f"{where} must have a header line naming its columns (x, y[, ...]), then rows")
    rows = []
    for n, line in enumerate(lines[1:], 2):          # line numbers as an editor shows them
        if not line.strip():
            continue
        parts = line.split(",")
        if len(parts) != len(names):
            raise InputError(f"{where}: line {n} has {len(parts)} value{'s' * (len(parts) != 1)}; the header "
                             f"names {len(names)} columns")
        row = [_number(v) for v in parts]
        if None in row:
            bad = parts[row.index(None)].strip()
            raise InputError(f"{where}: line {n}: {bad[:24]!r} is not a number")
        rows.append(row)
    if not rows:
        raise InputError(f"{where} has a header but no rows")
    arr = np.array(rows, dtype=np.float64)
    if not np.isfinite(arr).all():
        raise InputError(f"{where} holds NaN or infinite values")
    return arr


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


#: metadata given as JSON text (``vcbr relabel --metadata``, the service's form field): at most
#: this many bytes and this deep, one limit for every way in
MAX_METADATA_JSON = 64 * 1024
MAX_METADATA_DEPTH = 32


def plain(value: Any, where: str, _depth: int = 0, _budget: list[int] | None = None) -> Any:
    """``value`` as plain YAML data (numpy scalars and arrays become Python values), or an
    InputError naming ``where``: NaN, Inf, objects, non-string keys, nesting beyond
    ``MAX_DEPTH`` and more than 100 000 values are refused, and so are strings and keys that
    are not valid text (a lone surrogate such as ``"\\ud800"``, which JSON can carry but UTF-8
    cannot: the manifest could not be written).

    >>> plain({"w": np.float64(0.5), "n": [np.int64(2)]}, "case x")
    {'w': 0.5, 'n': [2]}
    >>> plain({"a": "x\\ud800"}, "case x")
    Traceback (most recent call last):
    ...
    cbr.errors.InputError: case x.a: 'x\\ud800' is not valid text (a lone surrogate: not UTF-8)
    """
    budget = [100_000] if _budget is None else _budget
    budget[0] -= 1
    if budget[0] < 0 or _depth > MAX_DEPTH:
        raise InputError(f"{where}: nested too deeply or too large to store in the manifest")
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, str):
        return _text(value, where)
    if value is None or isinstance(value, (bool, int, datetime.date)):
        return value
    if isinstance(value, float):
        if not math.isfinite(value):
            raise InputError(f"{where}: {value} is not a finite number")
        return value
    if isinstance(value, (list, tuple)):
        return [plain(v, where, _depth + 1, budget) for v in value]
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise InputError(f"{where}: key {k!r} must be a string")
            _text(k, f"{where}: key")
            out[k] = plain(v, f"{where}.{k}", _depth + 1, budget)
        return out
    raise InputError(f"{where}: a {type(value).__name__} cannot be stored in the manifest")


def _text(value: str, where: str) -> str:
    """``value`` when it can be written as UTF-8, else an InputError naming ``where``."""
    try:
        value.encode("utf-8")
    except UnicodeEncodeError:
        raise InputError(f"{ascii(where)[1:-1]}: {ascii(value[:60])} is not valid text "
                         "(a lone surrogate: not UTF-8)") from None
    return value


def write_trajectory(path: Path, traj: np.ndarray, columns: Iterable[str] | None = None) -> None:
    cols = list(columns) if columns else ["x", "y", "z", "gripper"][: traj.shape[1]]
    cols += [f"c{i}" for i in range(len(cols), traj.shape[1])]
    np.savetxt(path, traj, delimiter=",", header=",".join(cols), comments="", fmt="%.4f")


def _inside(root: Path, rel: Any, where: str, real: dict[str, str] | None = None) -> Path:
    """``root / rel`` with every symlink resolved, refused if it leaves ``root`` (unless into a
    folder of ``$VCBR_ALLOW_OUTSIDE``, cbr/files.py). ``real`` caches resolved folders across
    the calls of one load (most cases share folders): a path costs one ``lstat`` then, and a
    ``realpath`` only when it is a symlink. The path returned is in the resolved folder, under
    its own file name."""
    if not isinstance(rel, str) or not rel:
        raise InputError(f"{where}: must be a relative path string")
    if os.path.isabs(rel):
        raise InputError(f"{where}: path {rel!r} must be relative to the library folder")
    norm = os.path.normpath(rel)      # lexical first: '..' refused without a system call
    if norm == ".." or norm.startswith(".." + os.sep) or "\x00" in norm:
        raise InputError(f"{where}: path {rel!r} leaves the library folder")
    real = {} if real is None else real
    if "" not in real:
        real[""] = os.path.realpath(os.path.abspath(root))
    folder, name = os.path.split(norm)
    if folder not in real:
        real[folder] = os.path.realpath(os.path.join(real[""], folder))
    path = os.path.join(real[folder], name)
    if not within(real[folder], real[""]) or (os.path.islink(path) and
                                              not within(os.path.realpath(path), real[""])):
        raise InputError(f"{where}: path {rel!r} leaves the library folder through a symlink "
                         f"(${ALLOW_OUTSIDE} names the folders outside it that may be read)")
    return Path(path)


def case_from_entry(root: Path, entry: Any, index: int, check_images: bool,
                     check_files: bool = True, real: dict[str, str] | None = None) -> Case:
    """A case from a manifest entry; ``check_files`` False checks the entry alone (its files
    may not be written yet). Its images are read, whenever they are, only inside ``root``."""
    real = {} if real is None else real
    if not isinstance(entry, dict):
        raise InputError(f"{MANIFEST}: case #{index + 1} must be a mapping, not {type(entry).__name__}")
    cid = entry.get("id")
    if not isinstance(cid, str) or not cid:
        raise InputError(f"{MANIFEST}: case #{index + 1}: field 'id' must be a non-empty string")
    where = f"case {cid if cid.isprintable() else ascii(cid)}"
    for key in ("label", "initial", "final"):
        if key not in entry:
            raise InputError(f"{where}: field '{key}' is missing")
    if not isinstance(entry["label"], str) or not entry["label"]:
        raise InputError(f"{where}: field 'label' must be a non-empty string")
    group = entry.get("group")
    if group is not None and not isinstance(group, (str, int)):
        raise InputError(f"{where}: field 'group' must be a string")
    objects = entry.get("objects", [])
    if not isinstance(objects, list) or not all(isinstance(o, str) for o in objects):
        raise InputError(f"{where}: field 'objects' must be a list of strings")
    for key in ("object_features", "parameters"):
        if not isinstance(entry.get(key, {}), dict):
            raise InputError(f"{where}: field '{key}' must be a mapping")
    images = {}
    for key in ("initial", "final"):
        path = _inside(root, entry[key], f"{where}: field '{key}'", real)
        if check_files and not path.is_file():
            raise InputError(f"{where}: field '{key}': image {entry[key]} "
                             + ("not found" if not path.exists() or path.is_dir()
                                else "is not a regular file (a FIFO, a device or a socket)"))
        if check_files and check_images:
            try:
                read_image(path, real[""])
            except InputError as exc:
                raise InputError(f"{where}: field '{key}': {exc}") from None
        images[key] = ImageSource(path, real[""])
    traj = None
    if entry.get("trajectory") is not None:
        tpath = _inside(root, entry["trajectory"], f"{where}: field 'trajectory'", real)
        if check_files and not tpath.is_file():
            raise InputError(f"{where}: field 'trajectory': file {entry['trajectory']} not found")
        if check_files:
            try:
                traj = read_trajectory(tpath, real[""])
            except InputError as exc:
                raise InputError(f"{where}: field 'trajectory': {exc}") from None
    metadata = {k: plain(v, f"{where}: field {k!r}") for k, v in entry.items() if k not in _RESERVED}
    for key in ("object_features", "parameters"):
        plain(entry.get(key, {}), f"{where}: field '{key}'")
    if entry.get("trajectory") is not None:
        metadata["_trajectory_path"] = entry["trajectory"]
    try:
        return Case(images["initial"], images["final"], objects=list(objects),
                    object_features=dict(entry.get("object_features", {})),
                    parameters=dict(entry.get("parameters", {})), trajectory=traj,
                    id=cid, label=entry["label"], group=None if group is None else str(group),
                    metadata=metadata)
    except InputError as exc:
        text = str(exc)
        raise InputError(text if text.startswith(where + ":") else f"{where}: {text}") from None


def read_manifest(library_dir: str | Path) -> dict[str, Any]:
    """The manifest as a mapping with ``name`` and a ``cases`` list (entries not yet checked)."""
    root = Path(library_dir)
    manifest = root / MANIFEST
    if not root.is_dir():
        raise InputError(f"library folder not found: {root}")
    if not os.path.lexists(manifest) or manifest.is_dir():
        raise InputError(f"{root} is not a case library: {MANIFEST} is missing")
    try:
        text = read_file(manifest, MAX_MANIFEST_BYTES, "manifest", InputError).decode("utf-8")
        doc = yaml.load(text, Loader=_Loader)
    except UnicodeDecodeError as exc:
        raise InputError(f"{manifest}: not UTF-8 text (byte {exc.start})") from None
    except yaml.YAMLError as exc:
        raise InputError(f"{manifest}: not valid YAML: {str(exc).splitlines()[0]}") from None
    except RecursionError:
        raise InputError(f"{manifest}: nested too deeply") from None
    except ValueError as exc:      # PyYAML's int() of a number of more than 4300 digits
        raise InputError(f"{manifest}: not valid YAML: {str(exc).splitlines()[0][:120]}") from None
    if doc is None:     # an empty file (or only comments): truncated, not a library of no cases
        raise InputError(f"{manifest}: is empty; a manifest is a mapping with a 'cases' list "
                         "('cases: []' is a library of no cases)")
    if not isinstance(doc, dict):
        raise InputError(f"{manifest}: must be a mapping with 'name' and 'cases'")
    unknown = set(doc) - {"name", "cases", "description"}
    if unknown:
        raise InputError(f"{manifest}: unknown key(s) {sorted(unknown, key=str)}; valid: cases, description, name")
    if doc.get("cases") is None:
        doc["cases"] = []
    if not isinstance(doc["cases"], list):
        raise InputError(f"{manifest}: 'cases' must be a list")
    if not isinstance(doc.get("name") or "", str):
        raise InputError(f"{manifest}: 'name' must be a string")
    if doc.get("name"):      # printed by `vcbr info` and in errors: printable and bounded
        check_text(doc["name"], f"{manifest}: 'name'", MAX_ID)
    plain(doc.get("description"), f"{manifest}: 'description'")
    return doc


def parse_cases(root: Path, entries: list[Any], check_images: bool = True,
                refused: dict[str, str] | None = None,
                known: dict[str, Case] | None = None) -> list[Case]:
    """Cases from manifest entries; every problem raises ``InputError`` naming case and field.

    With ``refused`` (a dict), an entry that does not load is left out instead and recorded
    there: its id (``#N``, its position, when it has no usable id) -> the one-line reason. A
    running memory reads a manifest edited under it so: one bad entry is reported, not a wedge.
    ``known`` (an entry's ``repr`` -> its case) gives the cases of entries parsed before, and
    gets those parsed now: a writer reading back the manifest it wrote parses what it changed.
    """
    cases: list[Case] = []
    seen: set[str] = set()
    real: dict[str, str] = {}
    for i, entry in enumerate(entries):
        try:
            key = repr(entry) if known is not None else ""
            case = known.get(key) if known is not None else None
            if case is None:
                case = case_from_entry(root, entry, i, check_images, real=real)
                if known is not None:
                    known[key] = case
            if case.id in seen:
                raise InputError(f"case {case.id}: field 'id' is a duplicate")
        except InputError as exc:
            if refused is None:
                raise
            key = entry_key(entry, i)
            refused[key if key not in refused and key not in seen else f"#{i + 1}"] = str(exc)
            continue
        seen.add(case.id)
        cases.append(case)
    return cases


def entry_key(entry: Any, index: int) -> str:
    """How a manifest entry is named in reports: its id when that is a printable string of a
    valid length, else ``#N`` (its 1-based position)."""
    cid = entry.get("id") if isinstance(entry, dict) else None
    if isinstance(cid, str) and cid and cid.isprintable() and len(cid) <= MAX_ID:
        return cid
    return f"#{index + 1}"


def load_library(library_dir: str | Path, check_images: bool = True,
                 refused: dict[str, str] | None = None) -> tuple[str, list[Case]]:
    """Read and validate a library folder; returns (name, cases).

    Every problem raises ``InputError`` naming the case and the field. ``check_images`` decodes
    each image once (an undecodable file is caught at load rather than at first retrieval).
    ``refused``: as in ``parse_cases``, a bad entry is left out and recorded there.
    """
    root = Path(library_dir)
    doc = read_manifest(root)
    return str(doc.get("name") or root.name), parse_cases(root, doc["cases"], check_images, refused)


def _realpath(path: str, _cache: dict[str, str] = {}) -> str:  # noqa: B006 - a deliberate cache
    """``os.path.realpath`` of a library folder, remembered (a manifest write relativises every
    case's two paths against it)."""
    key = os.path.abspath(path)           # a relative root means what the cwd says now
    if key not in _cache or not os.path.isdir(_cache[key]):
        _cache[key] = os.path.realpath(key)
    return _cache[key]


def case_entry(case: Case, root: Path) -> dict[str, Any]:
    """The manifest entry of a case whose files lie inside ``root``."""
    real_root = _realpath(str(root))

    def rel(src: ImageSource, key: str) -> str:
        if src.path is None:
            raise InputError(f"case {case.id}: field '{key}': an in-memory image must be written "
                            "to the library before the manifest can be saved")
        path = str(src.path)
        if not (os.path.isabs(path) and path.startswith(real_root + os.sep)):
            path = os.path.realpath(path)   # a path load_library made is resolved already
        return Path(os.path.relpath(path, real_root)).as_posix()

    entry: dict[str, Any] = {"id": case.id, "label": case.label,
                             "initial": rel(case.initial, "initial"),
                             "final": rel(case.final, "final")}
    if case.metadata.get("_trajectory_path"):
        entry["trajectory"] = case.metadata["_trajectory_path"]
    elif case.trajectory is not None:
        raise InputError(f"case {case.id}: field 'trajectory': an in-memory action model must be "
                        "written to the library before the manifest can be saved")
    where = f"case {case.id}"
    if case.group is not None:
        entry["group"] = plain(case.group, f"{where}: field 'group'")
    if case.objects:
        entry["objects"] = plain(list(case.objects), f"{where}: field 'objects'")
    if case.object_features:
        entry["object_features"] = plain(dict(case.object_features), f"{where}: field 'object_features'")
    if case.parameters:
        entry["parameters"] = plain(dict(case.parameters), f"{where}: field 'parameters'")
    for k, v in case.metadata.items():
        if not isinstance(k, str):
            raise InputError(f"{where}: metadata key {k!r} must be a string")
        if k in _RESERVED:
            raise InputError(f"{where}: metadata key {k!r} is a reserved field")
        _text(k, f"{where}: metadata key")
        if not k.startswith("_"):
            entry[k] = plain(v, f"{where}: field {k!r}")
    return entry


class ManifestText:
    """cases.yaml's text, with each entry's YAML kept from the last call by the entry's content
    (its ``repr``): a writer that adds one case to a manifest of 10,000 dumps one entry, not
    10,000 (2.4 s). The text is the one ``yaml.dump`` gives for the whole manifest."""

    def __init__(self) -> None:
        self._entries: dict[str, str] = {}

    def __call__(self, name: str, entries: list[Any], description: Any = None) -> str:
        doc: dict[str, Any] = {"name": name}
        if description is not None:
            doc["description"] = description
        head = _dump({**doc, "cases": []})
        if not entries or not head.endswith("cases: []\n") or \
                not all(isinstance(e, dict) for e in entries):   # a list of plain values is
            return _dump({**doc, "cases": entries})               # dumped in flow style
        kept, parts = {}, []
        for entry in entries:
            key = repr(entry)
            text = kept[key] = self._entries.get(key) or kept.get(key) or _dump([entry])
            parts.append(text)
        self._entries = kept
        return head[:-len(" []\n")] + "\n" + "".join(parts)


def _dump(doc: Any) -> str:
    return yaml.dump(doc, Dumper=_Dumper, sort_keys=False, allow_unicode=True,
                     default_flow_style=None, width=100)


def write_manifest(root: Path, name: str, entries: list[dict[str, Any]],
                   description: Any = None, text: ManifestText | None = None) -> bytes:
    """Write ``cases.yaml`` atomically: a crash leaves either the old or the new manifest.
    ``text``: a writer's ``ManifestText``, which dumps only the entries it has not dumped.
    Returns the bytes written."""
    root.mkdir(parents=True, exist_ok=True)
    text = (text or ManifestText())(name, entries, description)
    fd, tmp = tempfile.mkstemp(dir=root, prefix=".cases.", suffix=".yaml.tmp")
    try:
        os.fchmod(fd, 0o644)  # mkstemp creates 0600; a manifest is meant to be shared
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, root / MANIFEST)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    dfd = os.open(root, os.O_RDONLY)
    try:
        os.fsync(dfd)
    finally:
        os.close(dfd)
    return text.encode("utf-8")


def save_library(library_dir: str | Path, name: str, cases: list[Case]) -> None:
    """Save cases whose image files already lie inside ``library_dir`` as its manifest."""
    root = Path(library_dir)
    write_manifest(root, name, [case_entry(c, root) for c in cases])
