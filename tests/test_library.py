"""Manifest round trip and every validation error of library loading."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from cbr.case import VCBRError
from cbr.library import load_library, save_library


def _edit(root: Path, fn) -> None:
    doc = yaml.safe_load((root / "cases.yaml").read_text())
    fn(doc)
    (root / "cases.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))


def test_round_trip_keeps_every_field(toy_library: Path):
    name, cases = load_library(toy_library)
    assert name == "toy" and len(cases) == 6
    save_library(toy_library, name, cases)
    name2, cases2 = load_library(toy_library)
    assert name2 == name
    for a, b in zip(cases, cases2):
        assert (a.id, a.label, a.group, a.objects, a.metadata) == (b.id, b.label, b.group, b.objects, b.metadata)
        assert a.initial.digest() == b.initial.digest()
    assert cases2[0].metadata["skill"] == "da"


def test_trajectory_round_trip(toy_library: Path):
    traj = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    np.savetxt(toy_library / "t.csv", traj, delimiter=",", header="x,y,z", comments="")
    _edit(toy_library, lambda d: d["cases"][0].update(trajectory="t.csv"))
    _, cases = load_library(toy_library)
    np.testing.assert_allclose(cases[0].trajectory, traj)
    save_library(toy_library, "toy", cases)
    assert yaml.safe_load((toy_library / "cases.yaml").read_text())["cases"][0]["trajectory"] == "t.csv"


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["cases"][1].update(id=d["cases"][0]["id"]), r"case dark/000: field 'id' is a duplicate"),
    (lambda d: d["cases"][0].update(initial="nope.png"), r"case dark/000: field 'initial': image nope.png not found"),
    (lambda d: d["cases"][0].update(final="../outside.png"), r"case dark/000: field 'final': path '../outside.png' leaves the library"),
    (lambda d: d["cases"][0].update(final="/etc/passwd"), r"case dark/000: field 'final': path '/etc/passwd' must be relative"),
    (lambda d: d["cases"][0].update(label=3), r"case dark/000: field 'label' must be a non-empty string"),
    (lambda d: d["cases"][0].update(objects="box"), r"case dark/000: field 'objects' must be a list of strings"),
    (lambda d: d["cases"][0].pop("label"), r"case dark/000: field 'label' is missing"),
    (lambda d: d["cases"][0].update(id=""), r"case #1: field 'id' must be a non-empty string"),
    (lambda d: d["cases"][0].update(trajectory="none.csv"), r"case dark/000: field 'trajectory': file none.csv not found"),
    (lambda d: d.update(extra=1), r"unknown key\(s\) \['extra'\]"),
])
def test_validation_errors_name_case_and_field(toy_library: Path, edit, message):
    _edit(toy_library, edit)
    with pytest.raises(VCBRError, match=message):
        load_library(toy_library)


def test_undecodable_image(toy_library: Path):
    (toy_library / "dark" / "000" / "initial.png").write_bytes(b"not an image at all")
    with pytest.raises(VCBRError, match=r"case dark/000: field 'initial': cannot decode image"):
        load_library(toy_library)


def test_not_a_library(tmp_path: Path):
    with pytest.raises(VCBRError, match="cases.yaml is missing"):
        load_library(tmp_path)
    (tmp_path / "cases.yaml").write_text("cases: [unclosed")
    with pytest.raises(VCBRError, match="not valid YAML"):
        load_library(tmp_path)
