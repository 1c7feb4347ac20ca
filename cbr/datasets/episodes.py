"""Whole robot-sim episodes as videos, with their true keyframes and spans (docs/video.md).

The robot-sim generator (robot_sim.py) photographs a demonstration twice; here the same
simulation is filmed at every motion step (``FPS`` frames a second): a still opening, the arm
coming in from behind its base, the skill, the arm leaving (or, for the library's
``arm_final`` demonstrations, hovering still a while first), a still ending.

- ``case_episode(seed, participant, skill, kind, repetition)`` films exactly the demonstration
  ``generate_library(seed)`` photographed as ``<skill>/r<participant>/<kind>-<repetition>``: the
  film's sensor noise has its own generator, so the simulation's draws are the library's.
- ``sequence_episode(seed, index)``: 2-4 skills one after another on one scene of a participant
  of the library (``library_seed``), the arm leaving between some of them and, between the
  others, hovering still over the work as the library's ``arm_final`` demonstrations end
  (``PAUSE`` frames).

The truth comes from the renderer: the frames of a still stretch (the opening, a wait, a gap,
the ending) are renders equal to the byte, so a true S_i is the last frame of the still
stretch before a skill (before the arm or its shadow changes anything) and a true S_f the first
of the one after it; whether the arm is in view there comes from the segmentation mask.
Deterministic by seed; nothing is committed (``write`` makes the files on demand).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from cbr.datasets.robot_sim import (H, KINDS, SKILLS, W, _pybullet, _Recorder, _Scene, leave,
                                    participant_style, perform)
from cbr.errors import InputError
from cbr.library import write_trajectory

FPS = 10.0
STILL = (6, 12)            # frames of the still opening and ending
PAUSE = (15, 30)           # frames the arm waits in view between two skills (1.5-3 s)
GAP = (4, 10)              # frames of the empty scene between two skills when the arm left
QUALITY = 90               # MJPG quality of the written video


@dataclass
class Episode:
    """The frames of one episode and the truth about them."""

    name: str
    frames: list[np.ndarray] = field(repr=False)
    visible: list[bool] = field(repr=False)
    spans: list[dict] = field(default_factory=list)       # {"start", "end", "label", "complete"}
    fps: float = FPS
    meta: dict = field(default_factory=dict)
    #: the action model as the robot logs it while filmed: one row per frame, x, y in the
    #: frames' pixels, height (m) and gripper (1 closed), as the library's trajectories
    trajectory: np.ndarray | None = field(default=None, repr=False)

    @property
    def initial(self) -> int:
        return self.spans[0]["start"]

    @property
    def final(self) -> int:
        return self.spans[-1]["end"]

    def truth(self) -> dict:
        return {"name": self.name, "fps": self.fps, "n_frames": len(self.frames),
                "initial": self.initial, "final": self.final, "spans": self.spans, **self.meta}

    def write(self, path: str | Path) -> Path:
        """The episode as an MJPG ``.avi`` at ``path``, its truth beside it (``.json``) and its
        action model, one row per frame (``.trajectory.csv``, as ``--trajectory`` reads it)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), self.fps, (W, H))
        if not writer.isOpened():
            raise InputError(f"cannot write a video at {path} (OpenCV's MJPG writer)")
        writer.set(cv2.VIDEOWRITER_PROP_QUALITY, QUALITY)
        for frame in self.frames:
            writer.write(frame)
        writer.release()
        path.with_suffix(".json").write_text(json.dumps(self.truth(), indent=1))
        if self.trajectory is not None:
            write_trajectory(path.with_suffix(".trajectory.csv"), self.trajectory)
        return path


class _Film:
    """Renders the scene after every motion step, with sensor noise of its own generator."""

    def __init__(self, scene: _Scene, rng: np.random.Generator):
        self.scene, self.rng = scene, rng
        self.frames: list[np.ndarray] = []
        self.visible: list[bool] = []
        self.render: list[int] = []          # per frame, which render (equal renders share one)
        self.rows: list[list[float]] = []    # per frame, the end effector (world) and gripper
        self.recorder = None                 # the _Recorder moving the arm (its gripper)
        self._clean: np.ndarray | None = None
        self._seen, self._id = False, 0

    def shoot(self) -> None:
        s, p = self.scene, self.scene.p
        view, proj = s.matrices()
        st = s.style
        _, _, rgba, _, seg = p.getCameraImage(W, H, view, proj, renderer=p.ER_TINY_RENDERER, shadow=1,
                                              lightDirection=st["light_dir"], lightColor=st["light_colour"],
                                              lightAmbientCoeff=st["ambient"], lightDiffuseCoeff=0.5,
                                              lightSpecularCoeff=0.05, physicsClientId=s.cid)
        clean = np.asarray(rgba, np.uint8).reshape(H, W, 4)[:, :, :3].astype(np.float32)
        same = self._clean is not None and np.array_equal(clean, self._clean)
        self._clean = clean
        self._seen = bool((np.asarray(seg).reshape(H, W) == s.robot).any())
        self._id = self._id if same else len(self.render)
        self._row = [*s.ee(), self.recorder.grip if self.recorder is not None else 0.0]
        self.hold(1)

    def hold(self, n: int) -> None:
        """``n`` more frames of the last render (the scene still), each with fresh noise."""
        for _ in range(int(n)):
            rgb = self._clean + self.rng.normal(0, 2.0, self._clean.shape)
            self.frames.append(cv2.cvtColor(rgb.clip(0, 255).astype(np.uint8), cv2.COLOR_RGB2BGR))
            self.visible.append(self._seen)
            self.render.append(self._id)
            self.rows.append(self._row)

    def trajectory(self) -> np.ndarray:
        """The rows as the library's action models are: pixels x, y, height, gripper."""
        rows = np.array(self.rows, np.float64)
        return np.c_[self.scene.to_pixels(rows[:, :3]), rows[:, 2], rows[:, 3]]

    def last(self) -> int:
        return len(self.frames) - 1

    def still_run(self, t: int) -> tuple[int, int]:
        """The first and last frame of the run of equal renders holding frame ``t``: the scene
        did not change in it (nor the arm's shadow)."""
        a = b = t
        while a > 0 and self.render[a - 1] == self.render[t]:
            a -= 1
        while b + 1 < len(self.render) and self.render[b + 1] == self.render[t]:
            b += 1
        return a, b


def _spans(film: _Film, rests: list[int], labels: list[tuple[str, bool]]) -> list[dict]:
    """The true spans: between the still runs holding the frames ``rests`` (the end of the
    opening, of each wait or gap, of the ending), S_i the last frame of one, S_f the first of
    the next; whether the arm is in view there (``visible``) from the segmentation mask."""
    runs = [film.still_run(t) for t in rests]
    out = []
    for (_, s), (e, _), (skill, ok) in zip(runs, runs[1:], labels):
        out.append({"start": int(s), "end": int(e), "label": skill, "complete": bool(ok),
                    "arm_at_start": film.visible[s], "arm_at_end": film.visible[e]})
    return out


def case_episode(seed: int, participant: int, skill: str, kind: str, repetition: int,
                 arm_in_view: float = 0.35) -> Episode:
    """The film of the library demonstration ``<skill>/r<participant>/<kind>-<repetition>`` of
    ``generate_library(seed, arm_in_view=arm_in_view)`` (participant and repetition from 1)."""
    if skill not in SKILLS or kind not in KINDS:
        raise InputError(f"unknown skill {skill!r} or object kind {kind!r}")
    p, pd = _pybullet()
    i, r = participant - 1, repetition - 1
    key = [seed, i, SKILLS.index(skill) + 1, KINDS.index(kind) + 1, r + 1]
    rng = np.random.default_rng(key)
    arm_final = bool(rng.random() < arm_in_view)
    style = participant_style(np.random.default_rng([seed, i, 0]))
    frng = np.random.default_rng(key + [29])
    scene = _Scene(p, pd.getDataPath(), style, kind, rng)
    film = _Film(scene, frng)
    try:
        rng.normal(0, 2.0, (H, W, 3))          # the library's S_i photograph drew its noise here
        film.shoot()
        film.hold(frng.integers(*STILL) - 1)
        start = film.last()
        rec = _Recorder(scene, rng)
        rec.on_step, film.recorder = film.shoot, rec
        _, ok = perform(scene, skill, rng, arm_final, rec)
        if arm_final:
            film.hold(frng.integers(*PAUSE))
            leave(scene, rec)
        film.hold(frng.integers(*STILL))
        traj = film.trajectory()
    finally:
        scene.close()
    spans = _spans(film, [start, film.last()], [(skill, ok)])
    return Episode(f"{skill}/r{participant}/{kind}-{repetition}", film.frames, film.visible, spans,
                   meta={"arm_final": arm_final, "complete": ok, "kind": kind, "group": f"r{participant}"},
                   trajectory=traj)


def sequence_plan(rng: np.random.Generator) -> list[str]:
    """2-4 skills: pushes and turns, then any skill last (a stack or a tray ends a sequence)."""
    n = int(rng.integers(2, 5))
    return [str(rng.choice(SKILLS[:2])) for _ in range(n - 1)] + [str(rng.choice(SKILLS))]


def sequence_episode(seed: int, index: int, participants: tuple[int, ...] = (1, 2, 3, 4, 5, 6),
                     library_seed: int = 2026) -> Episode:
    """Sequence ``index`` of ``seed``: one scene of a participant (from 1) of the library of
    ``library_seed``, 2-4 skills on object A one after another."""
    p, pd = _pybullet()
    rng = np.random.default_rng([seed, index, 4242])
    participant = int(rng.choice(participants))
    kind = str(rng.choice(KINDS))
    plan = sequence_plan(rng)
    style = participant_style(np.random.default_rng([library_seed, participant - 1, 0]))
    frng = np.random.default_rng([seed, index, 29])
    scene = _Scene(p, pd.getDataPath(), style, kind, rng)
    film = _Film(scene, frng)
    rests, labels, stays = [], [], []
    try:
        film.shoot()
        film.hold(frng.integers(*STILL) - 1)
        rests.append(film.last())
        rec = _Recorder(scene, rng)
        rec.on_step, film.recorder = film.shoot, rec
        for j, skill in enumerate(plan):
            stay = j < len(plan) - 1 and bool(rng.random() < 0.5)
            _, ok = perform(scene, skill, rng, stay, rec)
            if not stay:
                rec.at = None
            film.hold(frng.integers(*(PAUSE if stay else GAP if j < len(plan) - 1 else STILL)))
            rests.append(film.last())
            labels.append((skill, ok))
            stays.append(stay)
        traj = film.trajectory()
    finally:
        scene.close()
    spans = _spans(film, rests, labels)
    return Episode(f"sequence-{seed}-{index}", film.frames, film.visible, spans,
                   meta={"group": f"r{participant}", "kind": kind, "plan": plan,
                         "arm_stays": stays[:-1]}, trajectory=traj)
