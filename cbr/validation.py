"""Checking a case library as a whole: its manifest against the shipped JSON Schema, every
image and trajectory readable, ids unique; one line per problem (``vcbr validate``).

The schema (``cbr/configs/cases.schema.json``, package data) documents ``cases.yaml`` for other
tools; it is checked here with a small validator of the keywords it uses (``type``,
``properties``, ``required``, ``additionalProperties``, ``items``, ``minLength``,
``maxLength``, ``$ref`` into ``$defs``), so no JSON Schema package is needed. What the schema
cannot say (printable text, paths inside the folder, images that decode) is checked by the
loader itself (cbr/library.py), entry by entry, so one bad case does not hide the next.

>>> errors = list(check_schema({"cases": [{"id": "a", "label": ""}]}))
>>> errors[0]
"cases[0]: field 'initial' is missing"
>>> errors[-1]
"cases[0].label: '' is shorter than 1 character(s)"
>>> list(check_schema({"name": 3}))
['name: 3 is not a string or null']
"""

from __future__ import annotations

import json
from functools import lru_cache
from importlib.resources import files
from pathlib import Path
from typing import Any, Callable, Iterator

from cbr.errors import InputError
from cbr.library import MANIFEST, case_from_entry, entry_key, read_manifest

SCHEMA_FILE = "cases.schema.json"
#: the JSON Schema keywords ``check_schema`` implements; the others it meets are annotations
KEYWORDS = frozenset({"type", "properties", "required", "additionalProperties", "items",
                      "minLength", "maxLength", "$ref"})
ANNOTATIONS = frozenset({"$schema", "$id", "$defs", "title", "description"})

_TYPES: dict[str, Callable[[Any], bool]] = {
    "object": lambda v: isinstance(v, dict),
    "array": lambda v: isinstance(v, list),
    "string": lambda v: isinstance(v, str),
    "integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
    "number": lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
    "boolean": lambda v: isinstance(v, bool),
    "null": lambda v: v is None,
}


_NAMES = {"object": "a mapping", "array": "a list", "string": "a string", "integer": "an integer",
          "number": "a number", "boolean": "a boolean", "null": "null"}


@lru_cache(maxsize=1)
def schema() -> dict[str, Any]:
    """The JSON Schema of ``cases.yaml`` shipped with the package."""
    return json.loads(Path(str(files("cbr.configs").joinpath(SCHEMA_FILE))).read_text("utf-8"))


def check_schema(doc: Any, node: dict[str, Any] | None = None, where: str = "") -> Iterator[str]:
    """The ways ``doc`` (a manifest as parsed from YAML) breaks the schema, one line each, in
    document order; a value of the wrong type is not looked into further."""
    root = schema()
    node = root if node is None else node
    if "$ref" in node:
        ref = node["$ref"]
        if not ref.startswith("#/$defs/"):
            raise InputError(f"{SCHEMA_FILE}: only '#/$defs/...' references are supported, not {ref!r}")
        node = {**root["$defs"][ref.rsplit("/", 1)[1]], **{k: v for k, v in node.items() if k != "$ref"}}
    here = where or "manifest"
    types = node.get("type")
    if types is not None:
        names = [types] if isinstance(types, str) else list(types)
        if not any(_TYPES[t](doc) for t in names):
            yield f"{here}: {_show(doc)} is not {' or '.join(_NAMES[t] for t in names)}"
            return
    if isinstance(doc, str):
        if "minLength" in node and len(doc) < node["minLength"]:
            yield f"{here}: {_show(doc)} is shorter than {node['minLength']} character(s)"
        if "maxLength" in node and len(doc) > node["maxLength"]:
            yield f"{here}: {_show(doc)} is longer than {node['maxLength']} characters"
    if isinstance(doc, list) and "items" in node:
        for i, item in enumerate(doc):
            yield from check_schema(item, node["items"], f"{where}[{i}]")
    if isinstance(doc, dict):
        for key in node.get("required", []):
            if key not in doc:
                yield f"{here}: field {key!r} is missing"
        props = node.get("properties", {})
        extra = node.get("additionalProperties", True)
        for key, value in doc.items():
            path = f"{where}.{key}" if where else str(key)
            if key in props:
                yield from check_schema(value, props[key], path)
            elif extra is False:
                yield f"{here}: unknown key {_show(key)}; valid: {', '.join(sorted(props))}"
            elif isinstance(extra, dict):
                yield from check_schema(value, extra, path)


def _show(value: Any) -> str:
    text = repr(value) if isinstance(value, (str, int, float, bool)) or value is None \
        else f"a {'mapping' if isinstance(value, dict) else type(value).__name__}"
    return ascii(text)[1:-1] if len(text) <= 60 else ascii(text[:57])[1:-1] + "..."


def validate_library(library_dir: str | Path, progress: Callable[[Any], Any] | None = None,
                     ) -> tuple[int, list[str]]:
    """Check the library at ``library_dir``: (the number of its manifest entries, the problems
    found, one line each naming the case and the field). ``progress`` wraps the entries'
    iteration (a progress bar). No problems: the library loads as a whole (``CaseMemory.open``)
    and every image it names decodes."""
    root = Path(library_dir)
    manifest = root / MANIFEST
    try:
        doc = read_manifest(root)
    except InputError as exc:
        return 0, [str(exc)]
    problems = [f"{manifest}: {p}" for p in check_schema(doc) if not p.startswith("cases[")]
    entries = doc["cases"]
    flagged: dict[int, list[str]] = {}
    for line in check_schema({"cases": entries}):
        if line.startswith("cases["):       # cases[3].label: ... -> field 'label': ...
            close = line.index("]")
            place, _, why = line[close + 1:].partition(": ")
            field = f"field {place.lstrip('.')!r}: " if place else ""
            flagged.setdefault(int(line[6:close]), []).append(field + why)
    seen: dict[str, int] = {}
    real: dict[str, str] = {}
    for i, entry in enumerate(progress(entries) if progress else entries):
        key = entry_key(entry, i)
        if i in flagged:
            problems += [f"{manifest}: case {key}: {line}" for line in flagged[i]]
        else:
            try:
                case_from_entry(root, entry, i, check_images=True, real=real)
            except InputError as exc:
                problems.append(f"{manifest}: {exc}")
        cid = entry.get("id") if isinstance(entry, dict) else None
        if isinstance(cid, str):
            if cid in seen:
                problems.append(f"{manifest}: case {key}: field 'id' repeats case #{seen[cid] + 1}'s")
            else:
                seen[cid] = i
    return len(entries), problems
