"""Shared fixtures: small synthetic libraries written to tmp folders, and a toy strategy that is
registered the way a third-party package registers one: a dist-info with an entry point."""

from __future__ import annotations

import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import cv2
import numpy as np
import pytest
import yaml

from cbr.case import Demonstration
from cbr.protocols import Field, StrategyBase
from cbr.registry import ranged


def plugin_dir(name: str, entry_points: str) -> Path:
    """A folder holding only ``<name>.dist-info`` whose entry_points.txt is ``entry_points``:
    on sys.path (or PYTHONPATH) it registers plugins exactly as an installed package does."""
    root = Path(tempfile.mkdtemp(prefix="vcbr-plugin-"))
    info = root / f"{name.replace('-', '_')}-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(entry_points)
    return root


@dataclass
class HistogramStrategy(StrategyBase):
    """Test-only strategy: grey histograms of S_i and S_f, compared by histogram intersection."""

    name: ClassVar[str] = "test-histogram"
    version: ClassVar[str] = "1"
    bins: int = ranged(16, 2, 4096)

    def encode(self, demonstration: Demonstration):
        out = {}
        for key, src in (("i", demonstration.initial), ("f", demonstration.final)):
            img = src.image if src.image.ndim == 2 else cv2.cvtColor(src.image, cv2.COLOR_BGR2GRAY)
            h = np.histogram(img, bins=self.bins, range=(0, 256))[0].astype(np.float64)
            out[key] = h / h.sum()
        return out

    def layout(self):
        return {"i": Field("float64", (self.bins,)), "f": Field("float64", (self.bins,))}

    def similarity(self, target_repr, prepared):
        return np.array([np.minimum(target_repr["i"], r["i"]).sum() +
                         np.minimum(target_repr["f"], r["f"]).sum() for r in prepared])


PLUGIN_DIR = plugin_dir("vcbr-test-plugin",
                        "[visual_cbr.strategies]\ntest-histogram = tests.conftest:HistogramStrategy\n")
sys.path.append(str(PLUGIN_DIR))
TOY_CONFIG = {"strategies": {"test-histogram": {}}}


def scene(seed: int, brightness: int, shift: int = 0, size=(180, 300)) -> np.ndarray:
    """A textured image whose overall brightness carries the 'skill'."""
    rng = np.random.default_rng(seed)
    img = np.clip(rng.normal(brightness, 12, size + (3,)), 0, 255).astype(np.uint8)
    cv2.rectangle(img, (40 + shift, 40), (120 + shift, 120), (200, 80, 40), -1)
    return img


def toy_target(label: str, seed: int = 77) -> Demonstration:
    """A new target of ``write_library``'s kind: a 'dark' or a 'bright' demonstration."""
    b0, b1 = {"dark": (140, 60), "bright": (60, 160)}[label]
    return Demonstration(scene(seed, b0), scene(seed + 1, b1, shift=20))


def write_library(root: Path, n_per_label: int = 3, name: str = "toy") -> Path:
    """A library of two labels: 'dark' demos get darker, 'bright' demos get brighter."""
    entries = []
    for label, (b0, b1) in {"dark": (140, 60), "bright": (60, 160)}.items():
        for i in range(n_per_label):
            cid = f"{label}/{i:03d}"
            folder = root / label / f"{i:03d}"
            folder.mkdir(parents=True, exist_ok=True)
            cv2.imwrite(str(folder / "initial.png"), scene(i, b0))
            cv2.imwrite(str(folder / "final.png"), scene(100 + i, b1, shift=20))
            entries.append({"id": cid, "label": label, "initial": f"{label}/{i:03d}/initial.png",
                            "final": f"{label}/{i:03d}/final.png", "group": f"p{i % 2}",
                            "objects": [f"{label}-thing"], "skill": label[:2]})
    (root / "cases.yaml").write_text(yaml.safe_dump({"name": name, "cases": entries}, sort_keys=False))
    return root


@pytest.fixture
def toy_library(tmp_path: Path) -> Path:
    return write_library(tmp_path / "lib")


@pytest.fixture(scope="session")
def serve_template(tmp_path_factory):
    """A small rendered library to serve (tests/serving.py), made once per session."""
    from tests.serving import Template

    return Template(tmp_path_factory.mktemp("serve"))


REPO = Path(__file__).resolve().parent.parent


def bundled_subset(out: Path, groups: tuple[str, ...], orientations: tuple[int, ...] | None = None) -> Path:
    """cases/tabletop restricted to the participants ``groups`` (and the camera ``orientations``,
    all by default), in ``out``: its manifest filtered and those cases' files copied (a library
    reads nothing outside its folder; nothing is written into the source tree)."""
    import shutil

    bundled = REPO / "cases" / "tabletop"
    doc = yaml.safe_load((bundled / "cases.yaml").read_text())
    doc["cases"] = [e for e in doc["cases"] if e.get("group") in groups
                    and (orientations is None or e.get("orientation") in orientations)]
    for entry in doc["cases"]:
        for key in ("initial", "final", "trajectory"):
            if entry.get(key):
                (out / entry[key]).parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(bundled / entry[key], out / entry[key])
    (out / "cases.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    return out


@pytest.fixture(scope="session")
def tabletop_p1_p2(tmp_path_factory) -> Path:
    """The bundled library's first two participants (72 real cases of every skill), per test
    session (and per xdist worker): the tests over bundled cases use it, so that no run encodes
    all 324 (`make demo` does, and its benchmark)."""
    return bundled_subset(tmp_path_factory.mktemp("tabletop") / "tabletop", ("p1", "p2"))
