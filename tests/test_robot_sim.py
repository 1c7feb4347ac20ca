"""The physics-simulated library (cbr/datasets/robot_sim.py): deterministic, what it records is
what happened in the simulation, and one clear error without the ``sim`` extra."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from cbr.errors import InputError
from cbr.library import load_library

REPO = Path(__file__).resolve().parent.parent
pytest.importorskip("pybullet", reason="the sim extra (pip install 'visual-cbr[sim]')")

from cbr.datasets import robot_sim  # noqa: E402


def _tiny(out: Path) -> Path:
    return robot_sim.generate_library(out, participants=1, repetitions=1, skills=["push", "stack"],
                                      kinds=["cube", "bar"], arm_in_view=0.5, show_progress=False)


def test_same_seed_same_manifest_and_bytes_and_the_library_opens(tmp_path):
    a, b = _tiny(tmp_path / "a"), _tiny(tmp_path / "b")
    assert (a / "cases.yaml").read_bytes() == (b / "cases.yaml").read_bytes()
    files = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    assert len(files) == 1 + 4 * 3            # manifest + (initial, final, trajectory) per demo
    for rel in files:
        assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel
    _, cases = load_library(a)
    assert {c.label for c in cases} == {"push", "stack"}
    assert {c.metadata["object_kind"] for c in cases} == {"cube", "bar"}
    for c in cases:
        assert c.initial.image.shape == (robot_sim.H, robot_sim.W, 3)
        assert isinstance(c.metadata["arm_final"], bool) and c.metadata["arm_initial"] is False
        traj = c.trajectory
        assert traj.shape[1] == 4 and len(traj) > 20 and set(np.unique(traj[:, 3])) <= {0.0, 1.0}
    other = robot_sim.generate_library(tmp_path / "c", seed=7, participants=1, repetitions=1,
                                       skills=["push"], kinds=["cube"], show_progress=False)
    assert (other / "push/r1/cube-1-initial.jpg").read_bytes() != (a / "push/r1/cube-1-initial.jpg").read_bytes()


def test_the_skill_changes_the_scene_and_the_trajectory_lands_on_the_object(tmp_path):
    lib = _tiny(tmp_path / "lib")
    _, cases = load_library(lib)
    for c in cases:
        diff = np.abs(c.initial.image.astype(int) - c.final.image.astype(int)).max(axis=2)
        assert (diff > 40).sum() > 100, c.id                  # something visibly moved
        assert c.metadata["complete"] is True, c.id            # cubes and bars stack and push
        xy = c.trajectory[:, :2]
        inside = (xy[:, 0] >= 0) & (xy[:, 0] < robot_sim.W) & (xy[:, 1] >= 0) & (xy[:, 1] < robot_sim.H)
        low = c.trajectory[:, 2] < 0.06                        # the gripper at the object's height
        assert inside[low].all() and low.any(), c.id


def test_bad_arguments_and_a_missing_extra_are_one_clear_error(tmp_path, monkeypatch):
    with pytest.raises(InputError, match="unknown skill"):
        robot_sim.generate_library(tmp_path / "x", skills=["juggle"], show_progress=False)
    with pytest.raises(InputError, match="object kind"):
        robot_sim.generate_library(tmp_path / "x", kinds=["ball"], show_progress=False)
    monkeypatch.setitem(sys.modules, "pybullet", None)
    with pytest.raises(InputError, match=r"visual-cbr\[sim\]"):
        robot_sim.generate_library(tmp_path / "y", show_progress=False)


def test_the_bundled_library_matches_its_protocols():
    from cbr.evaluation.protocol import Protocol

    _, cases = load_library(REPO / "cases" / "robot-sim", check_images=False)
    assert len({c.label for c in cases}) >= 4 and len({c.group for c in cases}) >= 6
    assert len({c.metadata["object_kind"] for c in cases}) >= 3
    assert any(c.metadata["arm_final"] for c in cases) and not all(c.metadata["arm_final"] for c in cases)
    proto = Protocol.load("robot-sim-analogical")
    targets = proto.target_indices(cases)
    mask = proto.candidate_mask(cases, targets)
    for row, t in zip(mask, targets):
        cands = np.nonzero(row)[0]
        assert len(cands) and all(cases[i].group == cases[t].group for i in cands)
        assert all(cases[i].metadata["object_kind"] != cases[t].metadata["object_kind"] for i in cands)
        assert {cases[i].label for i in cands} >= {cases[t].label}


@pytest.mark.slow
def test_generate_cli_writes_a_robot_sim_library_and_sheet(tmp_path):
    out = subprocess.run([sys.executable, "-m", "cbr.cli", "-q", "generate", "robot-sim", str(tmp_path / "lib"),
                          "--participants", "1", "--repetitions", "1", "--skills", "rotate",
                          "--sheet", str(tmp_path / "sheet.png")], capture_output=True, text=True, cwd=REPO)
    assert out.returncode == 0, out.stderr
    doc = yaml.safe_load((tmp_path / "lib" / "cases.yaml").read_text())
    assert [c["object_kind"] for c in doc["cases"]] == list(robot_sim.KINDS)
    import cv2

    sheet = cv2.imread(str(tmp_path / "sheet.png"))
    assert sheet.shape[1] == 130 + 2 * robot_sim.W + 4 and sheet.shape[0] > 3 * robot_sim.H
