"""Generating the skill-families library: participants' styles and habits, static distractors,
one simulated run per participant and task (two cases: the final state with the arm folded away
and with it hovering), the files, the manifest with its fixed development/test split, and the
contact sheet. The design is docs/robot-families.md."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Sequence

import cv2
import numpy as np
from tqdm import tqdm

from cbr.datasets.families import skills
from cbr.datasets.families.scene import Assembly, FamilyScene, jitter
from cbr.datasets.families.tasks import FAMILIES
from cbr.datasets.robot_sim import _pybullet, participant_style
from cbr.errors import InputError
from cbr.library import write_manifest, write_trajectory

TASKS = {task: family for family, tasks in FAMILIES.items() for task in tasks}
DEV_PARTICIPANTS = 4            # f1-f4 development, the rest test
DEV_TASKS = 2                   # per family the first two tasks development, the last two test
DISTRACTORS = ("mug", "book", "ball", "bottle", "sponge")


def style(seed: int, index: int) -> dict[str, Any]:
    """A participant's camera, light, table, placement and habits (robot-sim's scene style, a
    wider camera offset with a tilt and roll, and the habits of these skills)."""
    rng = np.random.default_rng([seed, index, 0])
    st = participant_style(rng)
    deg = math.radians
    st.update({
        "camera": [float(rng.uniform(-0.03, 0.03)), float(rng.uniform(-0.03, 0.03)), float(rng.uniform(-0.04, 0.04))],
        "camera_angles": [float(rng.uniform(-deg(3), deg(3))), float(rng.uniform(-deg(3), deg(3))),
                          float(rng.uniform(-deg(4), deg(4)))],
        "area": [float(rng.uniform(-0.03, 0.06)), float(rng.uniform(-0.04, 0.04))],
        "yaw": float(rng.uniform(-deg(10), deg(10))),
        "drawer": float(rng.uniform(0.08, 0.12)), "lid": float(rng.uniform(100, 125)),
        "panel": float(rng.uniform(0.085, 0.1)), "door": float(rng.uniform(70, 100)),
        "press": float(rng.uniform(0.75, 1.0)), "rocker": float(rng.uniform(15, 20)),
        "lever": [float(rng.uniform(40, 50)), float(rng.uniform(3, 10))],
        "turn": float(rng.uniform(60, 120)), "turn_dir": 1.0 if rng.random() < 0.5 else -1.0,
        "push": float(rng.uniform(0.10, 0.15)), "push_angle": float(rng.uniform(-15, 15)),
        "side": 1.0 if rng.random() < 0.5 else -1.0, "place": float(rng.uniform(0.13, 0.17)),
    })
    return st


def _habit(st: dict, rng: np.random.Generator) -> dict:
    """This run's habits: the participant's, each varied by a few per cent."""
    out = dict(st)
    for key in ("drawer", "lid", "door", "press", "rocker", "turn", "push", "place"):
        out[key] = st[key] * float(rng.uniform(0.95, 1.05))
    out["panel"] = min(0.1, st["panel"] * float(rng.uniform(0.97, 1.03)))
    out["press"] = min(1.0, out["press"])
    return out


def _distractor(scene: FamilyScene, name: str, rng: np.random.Generator, xy) -> int:
    """A static everyday object (it does not move: mass 0)."""
    a = Assembly()
    c = jitter(rng.choice([(0.9, 0.9, 0.88), (0.75, 0.2, 0.15), (0.2, 0.3, 0.6), (0.3, 0.55, 0.3)]), rng)
    if name == "mug":
        a.cyl(0.035, 0.09, (0, 0, 0.045), c)
        a.box((0.012, 0.004, 0.025), (0.042, 0, 0.05), c)
    elif name == "book":
        a.box((0.05, 0.07, 0.012), (0, 0, 0.012), c)
        a.box((0.048, 0.066, 0.0125), (0.003, 0, 0.012), jitter((0.92, 0.9, 0.82), rng, 0.03))
    elif name == "ball":
        a.add("sphere", (0.03,), (0, 0, 0.03), jitter((0.95, 0.5, 0.1), rng))
    elif name == "bottle":
        g = jitter((0.2, 0.5, 0.3), rng)
        a.cyl(0.025, 0.12, (0, 0, 0.06), g)
        a.cyl(0.01, 0.04, (0, 0, 0.14), g)
    else:
        a.box((0.045, 0.03, 0.015), (0, 0, 0.015), jitter((0.95, 0.85, 0.2), rng))
        a.box((0.045, 0.03, 0.004), (0, 0, 0.032), jitter((0.2, 0.55, 0.25), rng))
    return scene.assemble(a, xy, float(rng.uniform(-math.pi, math.pi)))


def _place_distractors(scene: FamilyScene, keep: np.ndarray, rng: np.random.Generator) -> list[str]:
    """One or two distractors at the edges of the view, clear of the task's objects and motion."""
    names = list(rng.choice(DISTRACTORS, size=int(rng.integers(1, 3)), replace=False))
    cx, cy, _ = scene.style["camera"]
    placed: list[np.ndarray] = []
    out = []
    for name in names:
        for _ in range(200):
            xy = np.array([cx + rng.uniform(-0.25, 0.27), cy + rng.uniform(-0.2, 0.2)])
            gap = np.maximum([keep[0] - xy[0], keep[2] - xy[1]], [xy[0] - keep[1], xy[1] - keep[3]])
            if np.linalg.norm(np.maximum(gap, 0)) > 0.07 and all(np.linalg.norm(xy - q) > 0.12 for q in placed):
                _distractor(scene, str(name), rng, xy)
                placed.append(xy)
                out.append(str(name))
                break
    return out


def _keep_out(scene: FamilyScene, rig) -> np.ndarray:
    """Where the task's objects are at either end of the motion (and the hand's way in)."""
    rects = []
    if rig.joint >= 0:
        for q in (rig.goal, rig.rest):
            scene.set_q(rig.body, rig.joint, q)
            rects.append(scene.footprint(rig.bodies))
    else:
        rects.append(scene.footprint(rig.bodies))
        rects.append(np.r_[rig.target[0] - 0.06, rig.target[0] + 0.06, rig.target[1] - 0.06, rig.target[1] + 0.06])
    r = np.array(rects)
    box = np.array([r[:, 0].min(), r[:, 1].max(), r[:, 2].min(), r[:, 3].max()])
    box[0] -= 0.08                              # the hand comes in from the robot's side
    return box


def simulate(p, data_path: str, st: dict, family: str, task: str, rng: np.random.Generator):
    """One run: (S_i, (S_f with arm, its trajectory), (S_f without, its trajectory), objects, complete)."""
    scene = FamilyScene(p, data_path, st, rng)
    try:
        habit = _habit(st, rng)
        xy = np.array(st["area"]) + rng.uniform(-0.015, 0.015, 2)
        yaw = st["yaw"] + float(rng.uniform(-math.radians(3), math.radians(3)))
        rig = FAMILIES[family][task](scene, rng, habit, xy, yaw)
        keep = _keep_out(scene, rig)
        objects = rig.names + _place_distractors(scene, keep, rng)
        if rig.joint >= 0:
            q0, q1 = (rig.goal, rig.rest) if family == "close" else (rig.rest, rig.goal)
            scene.set_q(rig.body, rig.joint, q0)
        else:
            scene.settle(60)
        si = scene.photograph()
        if rig.joint >= 0:
            rec, ok = skills.mechanism(scene, rig, q0, q1, rng)
        elif family == "push":
            rec, ok = skills.push(scene, rig, rng)
        else:
            rec, ok = skills.place(scene, rig, rng)
        with_arm, without = skills.finish(scene, rig, rec, rng)
    finally:
        scene.close()
    return si, with_arm, without, objects, bool(ok)


def split_of(group_index: int, task: str) -> str:
    """dev: a development participant (f1-f4) on a development task (the family's first two);
    test: a test participant (f5-) on a test task (its last two); none otherwise."""
    dev_task = list(FAMILIES[TASKS[task]]).index(task) < DEV_TASKS
    dev_group = group_index < DEV_PARTICIPANTS
    return "dev" if dev_task and dev_group else "test" if not dev_task and not dev_group else "none"


def _groups(participants: int | Sequence[str]) -> list[int]:
    if isinstance(participants, int) and not isinstance(participants, bool):
        if not 1 <= participants <= 99:
            raise InputError("participants must be 1..99")
        return list(range(participants))
    out = []
    for g in participants:
        if not (isinstance(g, str) and g[:1] == "f" and g[1:].isdigit() and 1 <= int(g[1:]) <= 99):
            raise InputError(f"participant names are f1..f99, not {g!r}")
        out.append(int(g[1:]) - 1)
    return sorted(set(out))


def generate_library(out: str | Path, seed: int = 2027, participants: int | Sequence[str] = 10,
                     tasks: Sequence[str] | None = None, repetitions: int = 1, quality: int = 80,
                     show_progress: bool = True) -> Path:
    """Simulate and photograph the library folder with its cases.yaml; returns the folder.
    ``participants``: how many (f1..fN) or which (["f5"]); ``tasks``: a subset (default all)."""
    p, pd = _pybullet()
    tasks = list(tasks or TASKS)
    bad = [t for t in tasks if t not in TASKS]
    if bad:
        raise InputError(f"unknown task {bad[0]!r}; valid: {', '.join(TASKS)}")
    groups = _groups(participants)
    if not 1 <= repetitions <= 20:
        raise InputError("repetitions must be 1..20")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"seed must be an integer >= 0, not {seed!r}")
    if not 10 <= quality <= 100:
        raise InputError("JPEG quality must be 10..100")
    root = Path(out)
    if (root / "cases.yaml").exists():
        raise InputError(f"{root} already holds a case library; choose an empty folder")
    order = [t for t in TASKS if t in tasks]
    jobs = [(i, t, r) for i in groups for t in order for r in range(repetitions)]
    params = [int(cv2.IMWRITE_JPEG_QUALITY), quality]
    families = list(FAMILIES)
    entries = []
    for i, task, r in tqdm(jobs, desc="simulate", unit="run", disable=not show_progress):
        family = TASKS[task]
        rng = np.random.default_rng([seed, i + 1, families.index(family) + 1,
                                     list(FAMILIES[family]).index(task) + 1, r + 1])
        si, (sf_arm, traj_arm), (sf, traj), objects, ok = simulate(p, pd.getDataPath(), style(seed, i + 1),
                                                                   family, task, rng)
        group = f"f{i + 1}"
        stem = task if r == 0 else f"{task}-{r + 1}"
        folder = root / family / group
        folder.mkdir(parents=True, exist_ok=True)
        rel = f"{family}/{group}/{stem}"
        for name, img in (("initial", si), ("final", sf), ("arm-final", sf_arm)):
            good, buf = cv2.imencode(".jpg", img, params)
            if not good:
                raise InputError(f"cannot encode {rel} {name}")
            (root / f"{rel}-{name}.jpg").write_bytes(buf.tobytes())
        write_trajectory(root / f"{rel}-trajectory.csv", traj)
        write_trajectory(root / f"{rel}-arm-trajectory.csv", traj_arm)
        for arm in (False, True):
            tag = "-arm" if arm else ""
            entries.append({"id": f"{rel}{tag}", "label": family, "task": task, "group": group,
                            "initial": f"{rel}-initial.jpg", "final": f"{rel}-{'arm-' if arm else ''}final.jpg",
                            "trajectory": f"{rel}{tag}-trajectory.csv", "objects": list(objects),
                            "arm_initial": False, "arm_final": arm, "complete": ok,
                            "repetition": r + 1, "split": split_of(i, task)})
    write_manifest(root, "robot-families", entries)
    return root


def contact_sheet(library_dir: str | Path, group: str = "f1", scale: float = 0.5) -> np.ndarray:
    """One row per task of one participant's first repetition: initial | final | final with the
    arm, the images at ``scale``."""
    from cbr.datasets.sheet import contact_sheet as assemble
    from cbr.library import load_library

    _, cases = load_library(library_dir, check_images=False)
    by_id = {c.id: c for c in cases}
    rows = []

    def small(img):
        return cv2.resize(img, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)

    for task, family in TASKS.items():
        c, arm = by_id.get(f"{family}/{group}/{task}"), by_id.get(f"{family}/{group}/{task}-arm")
        if c is None or arm is None:
            continue
        sf = small(c.final.image)
        both = np.hstack([sf, np.full((sf.shape[0], 4, 3), 255, np.uint8), small(arm.final.image)])
        demo = SimpleNamespace(initial=SimpleNamespace(image=small(c.initial.image)),
                               final=SimpleNamespace(image=both))
        rows.append((demo, [family, task, f"{group}, {'complete' if c.metadata['complete'] else 'incomplete'}"]))
    if not rows:
        raise InputError(f"no run of {group} in {library_dir}")
    sheet = assemble(rows, label_width=150)
    w = rows[0][0].initial.image.shape[1]
    tw = cv2.getTextSize("S_f, arm in view", cv2.FONT_HERSHEY_SIMPLEX, 0.5, 1)[0][0]
    cv2.putText(sheet, "S_f, arm in view", (150 + 2 * (w + 4) + (w - tw) // 2, 17), cv2.FONT_HERSHEY_SIMPLEX,
                0.5, (30, 30, 30), 1, cv2.LINE_AA)
    return sheet
