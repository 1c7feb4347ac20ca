"""The skill-families library (cbr/datasets/families, docs/robot-families.md): the generator is
deterministic and records what the manifest says, and the bundled cases/robot-families is the
6 x 4 x 10 x 2 design with the fixed split, every file present and every task's change visible.
The generator tests need PyBullet (the sim extra); the bundled-library tests do not."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from collections import Counter
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from cbr.datasets import families
from cbr.errors import InputError
from cbr.library import load_library

REPO = Path(__file__).resolve().parent.parent
BUNDLED = REPO / "cases" / "robot-families"
needs_pybullet = pytest.mark.skipif(importlib.util.find_spec("pybullet") is None,
                                    reason="the generator needs the sim extra (pip install 'visual-cbr[sim]')")

# The split as docs/robot-families.md fixes it, written out here so that a reordered task list fails.
DEV_GROUPS = {"f1", "f2", "f3", "f4"}
DEV_TASKS = {"open-drawer", "open-lid", "close-drawer", "close-lid", "push-cube", "push-puck",
             "press-side-button", "press-console-button", "place-on-plate", "place-in-bin",
             "turn-knob", "turn-faucet"}
FIELDS = {"id": str, "label": str, "task": str, "group": str, "initial": str, "final": str,
          "trajectory": str, "objects": list, "arm_initial": bool, "arm_final": bool, "complete": bool,
          "repetition": int, "split": str}


def _rule(group: str, task: str) -> str:
    if group in DEV_GROUPS and task in DEV_TASKS:
        return "dev"
    if group not in DEV_GROUPS and task not in DEV_TASKS:
        return "test"
    return "none"


def _changed(a: np.ndarray, b: np.ndarray) -> int:
    return int((np.abs(a.astype(int) - b.astype(int)).max(axis=2) > 40).sum())


def _tiny(out: Path, seed: int = 2027, tasks=("open-drawer", "turn-valve")) -> Path:
    return families.generate_library(out, seed=seed, participants=["f5"], tasks=list(tasks), show_progress=False)


@needs_pybullet
def test_a_tiny_subset_has_the_fields_and_the_same_seed_gives_the_same_bytes(tmp_path):
    a, b = _tiny(tmp_path / "a"), _tiny(tmp_path / "b")
    files = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    assert len(files) == 1 + 2 * 5        # manifest + per run: initial, 2 finals, 2 trajectories
    for rel in files:
        assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel
    doc = yaml.safe_load((a / "cases.yaml").read_text())
    assert doc["name"] == "robot-families" and len(doc["cases"]) == 4
    for entry in doc["cases"]:
        assert set(entry) == set(FIELDS), entry["id"]
        for key, kind in FIELDS.items():
            assert type(entry[key]) is kind, (entry["id"], key)
        assert entry["arm_initial"] is False and entry["group"] == "f5"
        assert entry["split"] == _rule("f5", entry["task"])
        assert entry["label"] == families.TASKS[entry["task"]]
    assert [e["split"] for e in doc["cases"]] == ["none", "none", "test", "test"]
    assert [e["id"] for e in doc["cases"]] == ["open/f5/open-drawer", "open/f5/open-drawer-arm",
                                              "turn/f5/turn-valve", "turn/f5/turn-valve-arm"]
    other = _tiny(tmp_path / "c", seed=7, tasks=["open-drawer"])
    for name in ("open/f5/open-drawer-initial.jpg", "open/f5/open-drawer-final.jpg"):
        assert (other / name).read_bytes() != (a / name).read_bytes(), name


@needs_pybullet
def test_the_arm_twin_shares_the_initial_state_and_differs_in_the_final_one(tmp_path):
    lib = _tiny(tmp_path / "lib")
    _, cases = load_library(lib)
    by_id = {c.id: c for c in cases}
    for cid in ("open/f5/open-drawer", "turn/f5/turn-valve"):
        away, arm = by_id[cid], by_id[cid + "-arm"]
        assert away.metadata["arm_final"] is False and arm.metadata["arm_final"] is True
        assert np.array_equal(away.initial.image, arm.initial.image)
        assert _changed(away.initial.image, away.final.image) > 100, cid      # the mechanism moved
        assert _changed(away.final.image, arm.final.image) > 1000, cid        # the arm is in view
        ta, tb = away.trajectory, arm.trajectory
        assert ta.shape[1] == tb.shape[1] == 4 and set(np.unique(ta[:, 3])) == {0.0, 1.0}
        common = min(len(ta), len(tb)) - 8                                    # the same motion ...
        assert np.array_equal(ta[:common], tb[:common]) and not np.array_equal(ta[-1], tb[-1])  # ... two endings
        held = ta[ta[:, 3] == 1]                                              # while holding: in the image
        assert ((held[:, 0] >= 0) & (held[:, 0] < 320) & (held[:, 1] >= 0) & (held[:, 1] < 240)).all(), cid


@needs_pybullet
def test_the_cli_makes_the_library_and_its_sheet(tmp_path):
    out = subprocess.run([sys.executable, "-m", "cbr.cli", "-q", "generate", "robot-families", str(tmp_path / "lib"),
                          "--participants", "1", "--tasks", "press-lever", "--sheet", str(tmp_path / "sheet.png")],
                         capture_output=True, text=True, cwd=REPO)
    assert out.returncode == 0, out.stderr
    doc = yaml.safe_load((tmp_path / "lib" / "cases.yaml").read_text())
    assert [c["id"] for c in doc["cases"]] == ["press/f1/press-lever", "press/f1/press-lever-arm"]
    sheet = cv2.imread(str(tmp_path / "sheet.png"))
    assert sheet.shape == (24 + 124, 150 + 3 * 160 + 8, 3)     # header, one row of three half-size images


def test_bad_arguments_and_a_missing_extra_are_one_clear_error(tmp_path, monkeypatch):
    if importlib.util.find_spec("pybullet") is not None:     # the arguments are checked after the import
        with pytest.raises(InputError, match="unknown task 'open-window'"):
            families.generate_library(tmp_path / "x", tasks=["open-window"], show_progress=False)
        with pytest.raises(InputError, match="f1..f99"):
            families.generate_library(tmp_path / "x", participants=["p1"], show_progress=False)
    monkeypatch.setitem(sys.modules, "pybullet", None)
    with pytest.raises(InputError, match=r"visual-cbr\[sim\]"):
        families.generate_library(tmp_path / "y", show_progress=False)
    assert not (tmp_path / "y").exists()


@pytest.fixture(scope="module")
def bundled():
    return yaml.safe_load((BUNDLED / "cases.yaml").read_text())["cases"]


def test_the_bundled_library_is_the_design_with_the_fixed_split(bundled):
    assert len(bundled) == 480 and len({e["id"] for e in bundled}) == 480
    tasks_of = {}
    for e in bundled:
        tasks_of.setdefault(e["label"], set()).add(e["task"])
    assert set(tasks_of) == {"open", "close", "push", "press", "pick-place", "turn"}
    assert all(len(t) == 4 for t in tasks_of.values())
    assert {t for ts in tasks_of.values() for t in ts} >= DEV_TASKS
    assert sorted({e["group"] for e in bundled}, key=lambda g: int(g[1:])) == [f"f{i}" for i in range(1, 11)]
    pairs = Counter((e["task"], e["group"], e["arm_final"]) for e in bundled)
    assert set(pairs.values()) == {1} and len(pairs) == 24 * 10 * 2
    for e in bundled:
        assert e["split"] == _rule(e["group"], e["task"]), e["id"]
        assert e["arm_initial"] is False and isinstance(e["complete"], bool)
        assert e["id"].endswith("-arm") == e["arm_final"]
        for key in ("initial", "final", "trajectory"):
            assert (BUNDLED / e[key]).is_file(), (e["id"], key)
    assert Counter(e["split"] for e in bundled) == {"dev": 96, "test": 144, "none": 240}
    named = {BUNDLED / e[key] for e in bundled for key in ("initial", "final", "trajectory")}
    assert sum(f.stat().st_size for f in named) < 10 << 20     # the library, not a cache beside it


def test_every_bundled_task_changes_the_scene_visibly(bundled):
    """Per run: S_i to S_f (arm folded away) changes over 100 pixels by more than 40 grey levels;
    the twin with the arm hovering shares S_i and differs from the armless S_f."""
    by_id = {e["id"]: e for e in bundled}
    least: dict[str, int] = {}
    for e in bundled:
        if e["arm_final"]:
            continue
        si, sf = (cv2.imread(str(BUNDLED / e[k])) for k in ("initial", "final"))
        least[e["task"]] = min(least.get(e["task"], 1 << 30), _changed(si, sf))
        twin = by_id[e["id"] + "-arm"]
        assert twin["initial"] == e["initial"] and twin["final"] != e["final"]
        assert _changed(sf, cv2.imread(str(BUNDLED / twin["final"]))) > 1000, e["id"]
    assert len(least) == 24
    assert min(least.values()) > 100, sorted(least.items(), key=lambda kv: kv[1])[:3]


def test_the_protocols_select_what_they_describe():
    from cbr.evaluation.protocol import Protocol

    _, cases = load_library(BUNDLED, check_images=False)
    labels = np.array([c.label for c in cases])
    expect = {  # protocol file: targets, candidates per target, of them of the target's family
        "configs/protocols/families-analogical.yaml": (72, 55, 5),
        "configs/protocols/families-analogical-arm.yaml": (72, 55, 5),
        "configs/protocols/families-loo.yaml": (144, 60, 10),
        "docs/dev-splits/families-analogical-dev.yaml": (48, 33, 3),
        "docs/dev-splits/families-analogical-arm-dev.yaml": (48, 33, 3),
        "docs/dev-splits/families-loo-dev.yaml": (96, 36, 6)}
    for path, (n, size, same) in expect.items():
        proto = Protocol.load(REPO / path)
        name = Path(path).stem.removesuffix("-dev")
        targets = proto.target_indices(cases)
        mask = proto.candidate_mask(cases, targets)
        assert len(targets) == n, path
        assert {cases[t].metadata["split"] for t in targets} == {"dev" if path.startswith("docs") else "test"}
        sizes, hits = mask.sum(axis=1), (mask & (labels[None] == labels[targets][:, None])).sum(axis=1)
        assert set(sizes) == {size} and set(hits) == {same}, path
        assert f"{100 * same / size:.1f} % ({same}/{size})" in " ".join(proto.description.split()), path
        for row, t in zip(mask, targets):
            cands = [cases[i] for i in np.nonzero(row)[0]]
            assert all(c.group != cases[t].group for c in cands)
            if "analogical" in name:
                assert all(c.metadata["task"] != cases[t].metadata["task"] for c in cands)
                assert {c.metadata["arm_final"] for c in cands} == {name.endswith("-arm")}
            else:
                assert {c.metadata["arm_final"] for c in cands} == {cases[t].metadata["arm_final"]}
