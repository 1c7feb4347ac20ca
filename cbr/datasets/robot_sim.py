"""Physics-simulated robot demonstrations: the second bundled library and its generator.

``vcbr generate robot-sim OUT`` scripts a Franka Panda (``pybullet_data``) in PyBullet (DIRECT
mode, the headless TinyRenderer) through four skills on three object kinds, and photographs the
table from overhead before and after (320 x 240 JPEG, the tabletop library's scale). The design,
fixed before any method was run on it (docs/robot-sim.md):

- **Every scene holds the same things**: two objects of one kind (the one the robot moves, ``A``,
  and a second, ``B``) and a shallow tray. So the skill is visible only in *what changed*, not in
  which objects are there.
- **Skills** (the label): ``push`` (A slides 9-14 cm away from the robot on the table),
  ``rotate`` (A is lifted, turned 35-55 degrees about the vertical and set down where it was),
  ``stack`` (A is put on top of B), ``place-in-tray`` (A is put into the tray).
- **Object kinds** (``object_kind``): ``cube`` (red, 5 cm), ``bar`` (green, 12 x 4 x 3 cm),
  ``duck`` (yellow mesh, about 6 cm); they differ in shape, colour and size.
- **Participants** (``group`` r1..rN): a seed each, with a table colour, light direction and
  colour, camera offset, placement area, tray position and habits (push distance, turn
  direction) of their own; each does every skill on every kind ``repetitions`` times from
  random start poses.
- **The arm** starts out of view; after the skill it is either folded away or left hovering over
  the table (``arm_final: true``, a share ``arm_in_view`` of the final states).
- **Physics** settles every released object (a stacked duck may topple): ``complete`` records
  whether the skill's goal holds in the simulated final state.
- **Trajectory**: the end effector over time, x, y in image pixels of the overhead camera, z in
  metres above the table, gripper 0 open / 1 closed (the tabletop CSV columns).

Deterministic: the same seed gives the same manifest and the same image bytes (the simulation is
reset per demonstration, every random draw comes from a seeded generator). PyBullet is the
optional ``sim`` extra: ``pip install 'visual-cbr[sim]'``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from tqdm import tqdm

from cbr.errors import InputError
from cbr.library import write_manifest, write_trajectory

W, H = 320, 240
SKILLS = ("push", "rotate", "stack", "place-in-tray")
KINDS = ("cube", "bar", "duck")
EXTRA_HINT = ("the robot-sim generator needs PyBullet, the optional 'sim' extra: "
              "pip install 'visual-cbr[sim]'")
EE_LINK = 11                       # panda_grasptarget
ARM_JOINTS = tuple(range(7))
FOLDED = (0.0, -1.6, 0.0, -2.9, 0.0, 1.6, 0.785)   # arm pulled back behind its base, out of view
BASE = (-0.55, 0.0, 0.0)
ENTRY = (BASE[0] + 0.25, 0.0, 0.35)                 # where the arm comes in and goes out
CAMERA_HEIGHT = 0.95
FOV = 30.0                       # vertical field of view, degrees: about 0.51 x 0.68 m of table


def _pybullet():
    try:
        import pybullet
        import pybullet_data
    except ImportError:
        raise InputError(EXTRA_HINT) from None
    return pybullet, pybullet_data


def participant_style(rng: np.random.Generator) -> dict[str, Any]:
    """A participant's scene and habits (drawn once per participant)."""
    wood = np.array([0.62, 0.48, 0.33]) * rng.uniform(0.85, 1.15) + rng.uniform(-0.05, 0.05, 3)
    grey = np.full(3, rng.uniform(0.45, 0.75)) + rng.uniform(-0.03, 0.03, 3)
    table = wood if rng.random() < 0.5 else grey
    ang = rng.uniform(0, 2 * math.pi)
    return {
        "table": np.clip(table, 0.1, 0.95).tolist(),
        "light_dir": [math.cos(ang) * 0.6, math.sin(ang) * 0.6, 1.0],
        "light_colour": np.clip(1.0 + rng.uniform(-0.08, 0.08, 3), 0.8, 1.0).tolist(),
        "ambient": float(rng.uniform(0.45, 0.65)),
        "camera": [float(rng.uniform(-0.015, 0.015)), float(rng.uniform(-0.015, 0.015)),
                   float(rng.uniform(-0.03, 0.03))],
        "area": [float(rng.uniform(-0.16, -0.10)), float(rng.uniform(-0.03, 0.03))],  # x0, y0
        "tray": [float(rng.uniform(0.02, 0.16)), float(rng.uniform(0.13, 0.16)) * (1 if rng.random() < 0.5 else -1)],
        "push": float(rng.uniform(0.09, 0.14)),
        "turn": 1.0 if rng.random() < 0.5 else -1.0,
    }


class _Scene:
    """One demonstration's simulation: the table, tray, robot and the two objects."""

    def __init__(self, p, data_path: str, style: dict, kind: str, rng: np.random.Generator):
        self.p, self.rng, self.style, self.kind = p, rng, style, kind
        self.cid = p.connect(p.DIRECT)
        p.resetSimulation(physicsClientId=self.cid)
        p.setAdditionalSearchPath(data_path, physicsClientId=self.cid)
        p.setGravity(0, 0, -9.81, physicsClientId=self.cid)
        self.table = self._box((0.8, 0.6, 0.02), (0.0, 0.0, -0.02), style["table"] + [1], mass=0)
        self.tray_xy = np.array(style["tray"]) + rng.uniform(-0.01, 0.01, 2)
        self._tray(self.tray_xy)
        self.robot = p.loadURDF("franka_panda/panda.urdf", BASE, useFixedBase=True,
                                physicsClientId=self.cid)
        self.set_joints(FOLDED, 0.04)
        colour = {"cube": (0.8, 0.12, 0.1), "bar": (0.15, 0.65, 0.25), "duck": (0.95, 0.8, 0.15)}[kind]
        colour = np.clip(np.array(colour) * rng.uniform(0.9, 1.1) + rng.uniform(-0.03, 0.03, 3), 0, 1)
        self.objects = [self._object(kind, colour.tolist() + [1]) for _ in range(2)]
        for body in self.objects:
            for link in range(-1, p.getNumJoints(self.robot, physicsClientId=self.cid)):
                p.setCollisionFilterPair(self.robot, body, link, -1, 0, physicsClientId=self.cid)
        # start poses: A and B apart in the participant's area, each with a random yaw
        x0, y0 = style["area"]
        a = np.array([x0, y0]) + rng.uniform(-0.03, 0.03, 2)
        b = a + np.array([rng.uniform(-0.02, 0.06), -rng.uniform(0.10, 0.13) * np.sign(self.tray_xy[1])])
        for body, xy in zip(self.objects, (a, b)):
            self.place(body, xy, float(rng.uniform(-math.pi, math.pi)))
        self.settle(120)

    def close(self) -> None:
        self.p.disconnect(self.cid)

    # -- building --------------------------------------------------------------------------------
    def _box(self, half, pos, rgba, mass=0.0):
        p = self.p
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.cid)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=rgba, physicsClientId=self.cid)
        return p.createMultiBody(mass, col, vis, pos, physicsClientId=self.cid)

    def _tray(self, xy):
        rgba = [0.25, 0.27, 0.32, 1]
        s, t, h = 0.075, 0.006, 0.025          # half size, wall half thickness, wall height
        self._box((s, s, 0.003), (xy[0], xy[1], 0.003), rgba)
        for dx, dy, hx, hy in ((s, 0, t, s), (-s, 0, t, s), (0, s, s, t), (0, -s, s, t)):
            self._box((hx, hy, h / 2), (xy[0] + dx, xy[1] + dy, h / 2), rgba)

    def _object(self, kind, rgba):
        p = self.p
        if kind == "duck":
            body = p.loadURDF("duck_vhacd.urdf", [0, 0, 0.5], globalScaling=0.75,
                              physicsClientId=self.cid)
            p.changeVisualShape(body, -1, rgbaColor=rgba, physicsClientId=self.cid)
        else:
            half = (0.025, 0.025, 0.025) if kind == "cube" else (0.06, 0.02, 0.015)
            body = self._box(half, (0, 0, 0.5), rgba, mass=0.1)
        p.changeDynamics(body, -1, lateralFriction=1.2, rollingFriction=0.002, spinningFriction=0.002,
                         physicsClientId=self.cid)
        return body

    # -- state -----------------------------------------------------------------------------------
    def pose(self, body):
        pos, orn = self.p.getBasePositionAndOrientation(body, physicsClientId=self.cid)
        return np.array(pos), orn

    def bottom_offset(self, body) -> float:
        """Height of the body's frame above its lowest point (from its current AABB)."""
        lo, _ = self.p.getAABB(body, physicsClientId=self.cid)
        return float(self.pose(body)[0][2] - lo[2])

    def top(self, body) -> float:
        return float(self.p.getAABB(body, physicsClientId=self.cid)[1][2])

    def place(self, body, xy, yaw, z=None):
        p = self.p
        p.resetBasePositionAndOrientation(body, [xy[0], xy[1], 0.5],
                                          p.getQuaternionFromEuler([0, 0, yaw]), physicsClientId=self.cid)
        z = z if z is not None else self.bottom_offset(body) + 0.002
        p.resetBasePositionAndOrientation(body, [xy[0], xy[1], z],
                                          p.getQuaternionFromEuler([0, 0, yaw]), physicsClientId=self.cid)
        p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self.cid)

    def settle(self, steps: int) -> None:
        for _ in range(steps):
            self.p.stepSimulation(physicsClientId=self.cid)

    def set_joints(self, q, grip):
        for j, v in zip(ARM_JOINTS, q):
            self.p.resetJointState(self.robot, j, v, physicsClientId=self.cid)
        for j in (9, 10):
            self.p.resetJointState(self.robot, j, grip, physicsClientId=self.cid)

    def reach(self, xyz, yaw, grip):
        p = self.p
        orn = p.getQuaternionFromEuler([math.pi, 0, yaw])
        q = p.calculateInverseKinematics(self.robot, EE_LINK, list(xyz), orn, maxNumIterations=60,
                                         residualThreshold=1e-4, physicsClientId=self.cid)
        self.set_joints(q[:7], grip)

    def ee(self) -> np.ndarray:
        return np.array(self.p.getLinkState(self.robot, EE_LINK, physicsClientId=self.cid)[4])

    # -- camera ----------------------------------------------------------------------------------
    def matrices(self):
        p = self.p
        cx, cy, dz = self.style["camera"]
        view = p.computeViewMatrix([cx, cy, CAMERA_HEIGHT + dz], [cx, cy, 0.0], [0, 1, 0])
        proj = p.computeProjectionMatrixFOV(FOV, W / H, 0.1, 2.0)
        return view, proj

    def to_pixels(self, xyz: np.ndarray) -> np.ndarray:
        view, proj = self.matrices()
        v = np.array(view).reshape(4, 4, order="F")
        pr = np.array(proj).reshape(4, 4, order="F")
        hom = np.c_[xyz, np.ones(len(xyz))] @ (pr @ v).T
        ndc = hom[:, :2] / hom[:, 3:4]
        return np.c_[(ndc[:, 0] + 1) * W / 2, (1 - ndc[:, 1]) * H / 2]

    def photograph(self) -> np.ndarray:
        p = self.p
        view, proj = self.matrices()
        st = self.style
        _, _, rgba, _, _ = p.getCameraImage(W, H, view, proj, renderer=p.ER_TINY_RENDERER, shadow=1,
                                            lightDirection=st["light_dir"], lightColor=st["light_colour"],
                                            lightAmbientCoeff=st["ambient"], lightDiffuseCoeff=0.5,
                                            lightSpecularCoeff=0.05, physicsClientId=self.cid)
        rgb = np.asarray(rgba, np.uint8).reshape(H, W, 4)[:, :, :3].astype(np.float32)
        rgb += self.rng.normal(0, 2.0, rgb.shape)             # sensor noise
        return cv2.cvtColor(rgb.clip(0, 255).astype(np.uint8), cv2.COLOR_RGB2BGR)


class _Recorder:
    """Moves the end effector along straight segments, recording it (and a carried object)."""

    def __init__(self, scene: _Scene, rng: np.random.Generator):
        self.s, self.rng, self.rows = scene, rng, []
        self.carried: tuple[int, np.ndarray, float] | None = None   # body, offset, yaw offset
        self.pushed: tuple[int, np.ndarray] | None = None           # body, offset in xy
        self.at: np.ndarray | None = None
        self.yaw, self.grip = 0.0, 0.0
        self.on_step = None          # called after every motion step (episode videos film it)

    def move(self, xyz, yaw=None, steps=10, grip=None):
        xyz = np.asarray(xyz, float)
        start = self.at if self.at is not None else xyz
        y0 = self.yaw
        y1 = self.yaw if yaw is None else yaw
        g = self.grip if grip is None else grip
        for k in range(1, steps + 1):
            e = 0.5 - 0.5 * math.cos(math.pi * k / steps)
            pos = start + (xyz - start) * e
            yaw_k = y0 + (y1 - y0) * e
            self.s.reach(pos, yaw_k, 0.04 - 0.03 * g)
            self._drag(pos, yaw_k)
            ee = self.s.ee()
            self.rows.append([*ee, g])
            self.grip = g            # what a film of this step records (episodes.py)
            if self.on_step:
                self.on_step()
        self.at, self.yaw, self.grip = xyz, y1, g

    def _drag(self, pos, yaw):
        p, cid = self.s.p, self.s.cid
        if self.carried:
            body, off, dyaw = self.carried
            p.resetBasePositionAndOrientation(body, (pos + off).tolist(),
                                              p.getQuaternionFromEuler([0, 0, yaw + dyaw]), physicsClientId=cid)
        if self.pushed:
            body, off = self.pushed
            cur, orn = self.s.pose(body)
            p.resetBasePositionAndOrientation(body, [pos[0] + off[0], pos[1] + off[1], cur[2]], orn,
                                              physicsClientId=cid)

    def grasp(self, body):
        pos, orn = self.s.pose(body)
        yaw = self.s.p.getEulerFromQuaternion(orn)[2]
        self.carried = (body, pos - self.at, yaw - self.yaw)
        self.grip = 1.0

    def release(self):
        body = self.carried[0] if self.carried else self.pushed[0] if self.pushed else None
        self.carried = self.pushed = None
        self.grip = 0.0
        if body is not None:
            self.s.p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self.s.cid)
        for _ in range(6):           # 150 steps (0.6 s), in six parts an episode video films
            self.s.settle(25)
            if self.on_step:
                self.on_step()

    def trajectory(self) -> np.ndarray:
        rows = np.array(self.rows)
        px = self.s.to_pixels(rows[:, :3])
        return np.c_[px, rows[:, 2], rows[:, 3]]


def _yaw(scene: _Scene, body) -> float:
    return float(scene.p.getEulerFromQuaternion(scene.pose(body)[1])[2])


def perform(scene: _Scene, skill: str, rng: np.random.Generator, arm_final: bool,
            rec: _Recorder | None = None) -> tuple[np.ndarray, bool]:
    """Script the skill on object A; returns the trajectory and whether the goal holds. With
    ``rec`` (an episode's recorder) the arm starts where that recorder left it, if anywhere."""
    a, b = scene.objects
    rec = rec or _Recorder(scene, rng)
    pa, _ = scene.pose(a)
    ya = _yaw(scene, a)
    start_a = pa.copy()
    hover = 0.18
    if rec.at is None:
        rec.at = np.array(ENTRY)
        rec.move(rec.at, yaw=0.0, steps=1)
    grasp_z = max(0.015, scene.top(a) - 0.015)
    if skill == "push":
        d = scene.style["push"] * rng.uniform(0.9, 1.1)
        back = max(0.035, abs(scene.bottom_offset(a)) + 0.03)
        behind = pa[:2] - np.array([back + 0.02, 0.0])
        rec.move([behind[0], behind[1], hover], yaw=0.0, steps=10)
        rec.move([behind[0], behind[1], 0.02], steps=6, grip=1.0)
        rec.move([behind[0] + 0.02, behind[1], 0.02], steps=3)
        rec.pushed = (a, pa[:2] - rec.at[:2])
        rec.move([behind[0] + 0.02 + d, behind[1], 0.02], steps=10)
        end_xy = scene.pose(a)[0][:2]
        rec.release()
        rec.move([rec.at[0], rec.at[1], hover], steps=5)
        ok = bool(np.linalg.norm(scene.pose(a)[0][:2] - start_a[:2]) > 0.06)
        del end_xy
    else:
        rec.move([pa[0], pa[1], hover], yaw=ya, steps=10)
        rec.move([pa[0], pa[1], grasp_z], steps=6)
        rec.grasp(a)
        lift = 0.12 if skill != "rotate" else 0.05
        rec.move([pa[0], pa[1], grasp_z + lift], steps=5)
        if skill == "rotate":
            turn = scene.style["turn"] * math.radians(rng.uniform(35, 55))
            rec.move([pa[0], pa[1], grasp_z + lift], yaw=ya + turn, steps=8)
            rec.move([pa[0], pa[1], grasp_z + 0.004], steps=5)
            rec.release()
            ok = abs((_yaw(scene, a) - ya + math.pi) % (2 * math.pi) - math.pi) > math.radians(20)
        else:
            if skill == "stack":
                pb, _ = scene.pose(b)
                goal = pb[:2] + rng.uniform(-0.004, 0.004, 2)
                z = scene.top(b) + (grasp_z - (pa[2] - scene.bottom_offset(a))) + 0.004
                yaw = _yaw(scene, b)     # A is set down turned like B, the way a careful stacker does
            else:
                goal = scene.tray_xy + rng.uniform(-0.02, 0.02, 2)
                yaw = None
                z = grasp_z + 0.012
            rec.move([goal[0], goal[1], max(z, grasp_z) + 0.08], yaw=yaw, steps=10)
            rec.move([goal[0], goal[1], z], steps=5)
            rec.release()
            pa_end, _ = scene.pose(a)
            if skill == "stack":
                pb, _ = scene.pose(b)
                ok = bool(np.linalg.norm(pa_end[:2] - pb[:2]) < 0.05 and pa_end[2] > pb[2] + 0.01)
            else:
                ok = bool(np.all(np.abs(pa_end[:2] - scene.tray_xy) < 0.075))
        rec.move([rec.at[0], rec.at[1], hover], steps=5)
    if arm_final:   # leave the arm hovering over the table, somewhere near the work
        rec.move([rec.at[0] - rng.uniform(0.02, 0.08), rec.at[1] + rng.uniform(-0.06, 0.06),
                  rng.uniform(0.15, 0.22)], steps=6, grip=0.0)
    else:
        leave(scene, rec)
    return rec.trajectory(), ok


def leave(scene: _Scene, rec: _Recorder) -> None:
    """The arm back to where it came in, then folded away (out of view)."""
    rec.move(ENTRY, yaw=0.0, steps=8, grip=0.0)
    scene.set_joints(FOLDED, 0.04)
    if rec.on_step:
        rec.on_step()


def generate_library(out: str | Path, seed: int = 2026, participants: int = 6, repetitions: int = 3,
                     skills: list[str] | None = None, kinds: list[str] | None = None,
                     arm_in_view: float = 0.35, quality: int = 80, show_progress: bool = True) -> Path:
    """Simulate and photograph a library folder with its cases.yaml; returns the folder."""
    p, pd = _pybullet()
    skills = list(skills or SKILLS)
    kinds = list(kinds or KINDS)
    for what, got, valid in (("skill", skills, SKILLS), ("object kind", kinds, KINDS)):
        bad = [s for s in got if s not in valid]
        if bad:
            raise InputError(f"unknown {what} {bad[0]!r}; valid: {', '.join(valid)}")
    if not 1 <= participants <= 99 or not 1 <= repetitions <= 20:
        raise InputError("participants must be 1..99 and repetitions 1..20")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"seed must be an integer >= 0, not {seed!r}")
    if not 0.0 <= arm_in_view <= 1.0:
        raise InputError("arm_in_view is a share of final states: 0..1")
    if not 10 <= quality <= 100:
        raise InputError("JPEG quality must be 10..100")
    root = Path(out)
    if (root / "cases.yaml").exists():
        raise InputError(f"{root} already holds a case library; choose an empty folder")
    styles = {i: participant_style(np.random.default_rng([seed, i, 0])) for i in range(participants)}
    jobs = [(i, s, k, r) for i in range(participants) for s in skills for k in kinds
            for r in range(repetitions)]
    entries = []
    params = [int(cv2.IMWRITE_JPEG_QUALITY), quality]
    for i, skill, kind, r in tqdm(jobs, desc="simulate", unit="demo", disable=not show_progress):
        rng = np.random.default_rng([seed, i, SKILLS.index(skill) + 1, KINDS.index(kind) + 1, r + 1])
        arm_final = bool(rng.random() < arm_in_view)
        scene = _Scene(p, pd.getDataPath(), styles[i], kind, rng)
        try:
            si = scene.photograph()
            traj, ok = perform(scene, skill, rng, arm_final)
            sf = scene.photograph()
        finally:
            scene.close()
        group = f"r{i + 1}"
        stem = f"{kind}-{r + 1}"
        folder = root / skill / group
        folder.mkdir(parents=True, exist_ok=True)
        for name, img in (("initial", si), ("final", sf)):
            good, buf = cv2.imencode(".jpg", img, params)
            if not good:
                raise InputError(f"cannot encode {skill}/{group}/{stem} {name}")
            (folder / f"{stem}-{name}.jpg").write_bytes(buf.tobytes())
        write_trajectory(folder / f"{stem}-trajectory.csv", traj)
        entries.append({"id": f"{skill}/{group}/{stem}", "label": skill,
                        "initial": f"{skill}/{group}/{stem}-initial.jpg",
                        "final": f"{skill}/{group}/{stem}-final.jpg",
                        "trajectory": f"{skill}/{group}/{stem}-trajectory.csv",
                        "group": group, "objects": [f"{kind}-a", f"{kind}-b", "tray"],
                        "object_kind": kind, "repetition": r + 1, "complete": ok,
                        "arm_initial": False, "arm_final": arm_final})
    write_manifest(root, "robot-sim", entries)
    return root


def contact_sheet(library_dir: str | Path, group: str = "r1", repetition: int = 1) -> np.ndarray:
    """One row per skill and object kind: initial | final of one participant's demonstration."""
    from cbr.datasets.sheet import contact_sheet as assemble, first_of_each
    from cbr.library import load_library

    _, cases = load_library(library_dir, check_images=False)
    rows = [(c, [c.label, f"objects: {c.metadata['object_kind']}",
                 f"{c.group}, arm {'in' if c.metadata.get('arm_final') else 'out'}"])
            for c in first_of_each(cases, SKILLS, KINDS, "object_kind", group, repetition=repetition)]
    if not rows:
        raise InputError(f"no demonstration of {group} at repetition {repetition} in {library_dir}")
    return assemble(rows, label_width=130)
