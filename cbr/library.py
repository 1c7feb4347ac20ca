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
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any, Iterable

import numpy as np
import yaml

from cbr.case import Case, ImageSource, read_image
from cbr.errors import InputError

MANIFEST = "cases.yaml"
_RESERVED = {"id", "label", "initial", "final", "trajectory", "group", "objects",
             "object_features", "parameters"}

try:  # libyaml is much faster for libraries of tens of thousands of cases
    _Loader: Any = yaml.CSafeLoader
    _Dumper: Any = yaml.CSafeDumper
except AttributeError:  # pragma: no cover - PyYAML built without libyaml
    _Loader, _Dumper = yaml.SafeLoader, yaml.SafeDumper


def read_trajectory(path: Path) -> np.ndarray:
    """An action model from CSV: a header line of column names, then one row per time step."""
    try:  # the plain case parsed directly (np.loadtxt costs ~1 ms a file: a library's open)
        lines = path.read_text(encoding="utf-8").splitlines()[1:]
        rows = [[float(v) for v in line.split(",")] for line in lines if line.strip()]
        if rows and len({len(r) for r in rows}) == 1:
            return np.array(rows, dtype=np.float64)
    except (OSError, ValueError, UnicodeDecodeError):
        pass
    try:  # anything else: numpy's reader and its error message
        arr = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read trajectory {path}: {exc}") from None
    return arr


def write_trajectory(path: Path, traj: np.ndarray, columns: Iterable[str] | None = None) -> None:
    cols = list(columns) if columns else ["x", "y", "z", "gripper"][: traj.shape[1]]
    cols += [f"c{i}" for i in range(len(cols), traj.shape[1])]
    np.savetxt(path, traj, delimiter=",", header=",".join(cols), comments="", fmt="%.4f")


def _inside(root: Path, rel: Any, where: str, real: dict[str, str] | None = None) -> Path:
    """``root / rel`` with every symlink resolved, refused if it leaves ``root``. ``real``
    caches resolved folders across the calls of one load (most cases share folders)."""
    if not isinstance(rel, str) or not rel:
        raise InputError(f"{where}: must be a relative path string")
    if os.path.isabs(rel):
        raise InputError(f"{where}: path {rel!r} must be relative to the library folder")
    real = {} if real is None else real
    top = real.get("") or real.setdefault("", os.path.realpath(root))
    folder, base = os.path.split(os.path.join(str(root), rel))
    rfolder = real.get(folder) or real.setdefault(folder, os.path.realpath(folder))
    full = os.path.join(rfolder, base)
    if base in ("", ".", "..") or os.path.islink(full):
        full = os.path.realpath(full)
    if full != top and not full.startswith(top.rstrip(os.sep) + os.sep):
        raise InputError(f"{where}: path {rel!r} leaves the library folder")
    return Path(full)


def _case_from_entry(root: Path, entry: Any, index: int, check_images: bool,
                     real: dict[str, str] | None = None) -> Case:
    if not isinstance(entry, dict):
        raise InputError(f"{MANIFEST}: case #{index + 1} must be a mapping, not {type(entry).__name__}")
    cid = entry.get("id")
    if not isinstance(cid, str) or not cid:
        raise InputError(f"{MANIFEST}: case #{index + 1}: field 'id' must be a non-empty string")
    where = f"case {cid}"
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
        if not path.is_file():
            raise InputError(f"{where}: field '{key}': image {entry[key]} not found")
        if check_images:
            try:
                read_image(path)
            except InputError:
                raise InputError(f"{where}: field '{key}': cannot decode image {entry[key]}") from None
        images[key] = ImageSource(path)
    traj = None
    if entry.get("trajectory") is not None:
        tpath = _inside(root, entry["trajectory"], f"{where}: field 'trajectory'", real)
        if not tpath.is_file():
            raise InputError(f"{where}: field 'trajectory': file {entry['trajectory']} not found")
        try:
            traj = read_trajectory(tpath)
        except InputError as exc:
            raise InputError(f"{where}: field 'trajectory': {exc}") from None
    metadata = {k: v for k, v in entry.items() if k not in _RESERVED}
    if traj is not None:
        metadata["_trajectory_path"] = entry["trajectory"]
    try:
        return Case(images["initial"], images["final"], objects=list(objects),
                    object_features=dict(entry.get("object_features", {})),
                    parameters=dict(entry.get("parameters", {})), trajectory=traj,
                    id=cid, label=entry["label"], group=None if group is None else str(group),
                    metadata=metadata)
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


def load_library(library_dir: str | Path, check_images: bool = True) -> tuple[str, list[Case]]:
    """Read and validate a library folder; returns (name, cases).

    Every problem raises ``InputError`` naming the case and the field. ``check_images`` decodes
    each image once (an undecodable file is caught at load rather than at first retrieval).
    """
    root = Path(library_dir)
    manifest = root / MANIFEST
    if not root.is_dir():
        raise InputError(f"library folder not found: {root}")
    if not manifest.is_file():
        raise InputError(f"{root} is not a case library: {MANIFEST} is missing")
    try:
        doc = yaml.load(manifest.read_text(encoding="utf-8"), Loader=_Loader)
    except yaml.YAMLError as exc:
        raise InputError(f"{manifest}: not valid YAML: {str(exc).splitlines()[0]}") from None
    if doc is None:
        doc = {}
    if not isinstance(doc, dict):
        raise InputError(f"{manifest}: must be a mapping with 'name' and 'cases'")
    unknown = set(doc) - {"name", "cases", "description"}
    if unknown:
        raise InputError(f"{manifest}: unknown key(s) {sorted(unknown)}; valid: cases, description, name")
    entries = doc.get("cases") or []
    if not isinstance(entries, list):
        raise InputError(f"{manifest}: 'cases' must be a list")
    cases: list[Case] = []
    seen: set[str] = set()
    real: dict[str, str] = {}
    for i, entry in enumerate(entries):
        case = _case_from_entry(root, entry, i, check_images, real)
        if case.id in seen:
            raise InputError(f"case {case.id}: field 'id' is a duplicate")
        seen.add(case.id)
        cases.append(case)
    return str(doc.get("name") or root.name), cases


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
    if case.group is not None:
        entry["group"] = case.group
    if case.objects:
        entry["objects"] = list(case.objects)
    if case.object_features:
        entry["object_features"] = dict(case.object_features)
    if case.parameters:
        entry["parameters"] = dict(case.parameters)
    entry.update({k: v for k, v in case.metadata.items() if not k.startswith("_")})
    return entry


def _realpath(path: str, _cache: dict[str, str] = {}) -> str:  # noqa: B006 - a deliberate cache
    """``os.path.realpath`` of a library folder, remembered (a manifest write relativises every
    case's two paths against it)."""
    key = os.path.abspath(path)           # a relative root means what the cwd says now
    if key not in _cache or not os.path.isdir(_cache[key]):
        _cache[key] = os.path.realpath(key)
    return _cache[key]


def write_manifest(root: Path, name: str, entries: list[dict[str, Any]]) -> None:
    """Write ``cases.yaml`` atomically: a crash leaves either the old or the new manifest."""
    root.mkdir(parents=True, exist_ok=True)
    text = yaml.dump({"name": name, "cases": entries}, Dumper=_Dumper, sort_keys=False,
                     allow_unicode=True, default_flow_style=None, width=100)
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


def save_library(library_dir: str | Path, name: str, cases: list[Case]) -> None:
    """Save cases whose image files already lie inside ``library_dir`` as its manifest."""
    root = Path(library_dir)
    write_manifest(root, name, [case_entry(c, root) for c in cases])
