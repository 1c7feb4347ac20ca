"""`vcbr validate` and the shipped JSON Schema of cases.yaml: a sound library gives one `ok:`
line, each kind of problem one line naming the case (exit status 2); the schema is in the
package data, uses only keywords its validator implements, accepts the bundled library's
manifest and agrees with what cbr/library.py accepts."""

from __future__ import annotations

import json
import tomllib
from fnmatch import fnmatch
from pathlib import Path

import pytest
import yaml

from cbr.cli import main
from cbr.errors import InputError
from cbr.library import case_from_entry
from cbr.validation import ANNOTATIONS, KEYWORDS, SCHEMA_FILE, check_schema, schema
from tests.test_import import demo_folder, run

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture
def library(tmp_path) -> Path:
    lib = tmp_path / "lib"
    run("init", str(lib))
    assert run("import", str(lib), "--from", str(demo_folder(tmp_path / "src"))) == 0
    return lib


def edit(lib: Path, change) -> None:
    doc = yaml.safe_load((lib / "cases.yaml").read_text())
    change(doc)
    (lib / "cases.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))


def test_a_sound_library_is_one_ok_line(library, capsys):
    capsys.readouterr()
    assert main(["validate", str(library)]) == 0
    out = capsys.readouterr().out
    assert out.splitlines() == [f"ok: {library}: 6 cases, every image readable, ids unique"]


def test_each_problem_is_one_line_naming_its_case(library, capsys):
    entries = yaml.safe_load((library / "cases.yaml").read_text())["cases"]
    (library / entries[0]["final"]).write_bytes(b"\x89PNG broken")          # unreadable image
    (library / entries[1]["initial"]).unlink()                              # missing image

    def change(doc):
        doc["cases"][2]["label"] = 7                                        # schema: type
        doc["cases"][3]["id"] = doc["cases"][4]["id"]                       # a repeated id
        del doc["cases"][5]["final"]                                        # schema: required
    edit(library, change)
    capsys.readouterr()
    assert main(["-q", "validate", str(library)]) == 2
    out, err = capsys.readouterr()
    lines = out.splitlines()
    assert len(lines) == 5, out
    assert "cannot decode" in lines[0] and entries[0]["id"] in lines[0]
    assert "not found" in lines[1] and entries[1]["id"] in lines[1]
    assert "field 'label': 7 is not a string" in lines[2] and entries[2]["id"] in lines[2]
    assert "repeats case #4's" in lines[3] and entries[4]["id"] in lines[3]
    assert "field 'final' is missing" in lines[4] and entries[5]["id"] in lines[4]
    assert err.strip() == f"vcbr: error: {library}: 5 problem(s)"


def test_a_manifest_that_does_not_load_is_one_problem(tmp_path, capsys):
    lib = tmp_path / "lib"
    lib.mkdir()
    assert main(["validate", str(lib)]) == 2
    assert "cases.yaml is missing" in capsys.readouterr().out
    (lib / "cases.yaml").write_text("cases: [\n")
    assert main(["validate", str(lib)]) == 2
    assert "not valid YAML" in capsys.readouterr().out
    (lib / "cases.yaml").write_text("case: []\n")
    assert main(["validate", str(lib)]) == 2
    assert "unknown key" in capsys.readouterr().out


def test_the_schema_is_package_data_and_uses_only_what_its_validator_knows():
    doc = tomllib.loads((REPO / "pyproject.toml").read_text())
    patterns = doc["tool"]["setuptools"]["package-data"]["cbr.configs"]
    assert any(fnmatch(SCHEMA_FILE, p) for p in patterns)
    assert schema() == json.loads((REPO / "cbr" / "configs" / SCHEMA_FILE).read_text())

    def keywords(node, inside_properties=False):
        if isinstance(node, dict):
            for key, value in node.items():
                if inside_properties:
                    yield from keywords(value)
                else:
                    yield key
                    yield from keywords(value, key in ("properties", "$defs"))
        elif isinstance(node, list):
            for value in node:
                yield from keywords(value)
    used = set(keywords(schema()))
    assert used - {"type"} and used <= KEYWORDS | ANNOTATIONS, used - KEYWORDS - ANNOTATIONS


def test_the_schema_accepts_the_bundled_library_and_what_the_writer_writes(library):
    bundled = yaml.safe_load((REPO / "cases" / "tabletop" / "cases.yaml").read_text())
    assert list(check_schema(bundled)) == []
    assert list(check_schema(yaml.safe_load((library / "cases.yaml").read_text()))) == []


GOOD = {"id": "a/1", "label": "pour", "initial": "a/1/i.jpg", "final": "a/1/f.jpg"}
ENTRIES = [  # (an entry, whether cbr/library.py accepts it)
    (GOOD, True),
    ({**GOOD, "trajectory": "a/t.csv", "group": "p1", "objects": ["cup"],
      "object_features": {"cup": {"r": 1}}, "parameters": {"s": 0.5}, "light": [1, 2]}, True),
    ({**GOOD, "group": 3, "trajectory": None}, True),
    ({k: v for k, v in GOOD.items() if k != "label"}, False),
    ({k: v for k, v in GOOD.items() if k != "initial"}, False),
    ({**GOOD, "id": ""}, False),
    ({**GOOD, "id": 5}, False),
    ({**GOOD, "label": ""}, False),
    ({**GOOD, "label": ["pour"]}, False),
    ({**GOOD, "final": ""}, False),
    ({**GOOD, "final": 3}, False),
    ({**GOOD, "group": 1.5}, False),
    ({**GOOD, "objects": "cup"}, False),
    ({**GOOD, "objects": [1]}, False),
    ({**GOOD, "parameters": [1]}, False),
    ({**GOOD, "object_features": "x"}, False),
    ({**GOOD, "id": "x" * 257}, False),
    ({**GOOD, "label": "x" * 129}, False),
]


@pytest.mark.parametrize("entry, accepted", ENTRIES)
def test_the_schema_agrees_with_the_loader(tmp_path, entry, accepted):
    try:
        case_from_entry(tmp_path, entry, 0, check_images=False, check_files=False)
        loads = True
    except InputError:
        loads = False
    assert loads == accepted
    assert (list(check_schema({"cases": [entry]})) == []) == accepted
