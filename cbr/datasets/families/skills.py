"""The robot's motions in the skill-families library: the end effector (inverse kinematics, as in
robot-sim) goes to the part it acts on and through the motion. An articulated part's joint is
driven kinematically in step with the hand (``along``); a pushed or carried object follows the
hand (robot-sim's recorder) and physics settles it on release. ``finish`` ends one run twice: the
arm left hovering near the work, and the arm folded away out of view."""

from __future__ import annotations

import math

import numpy as np

from cbr.datasets.families.scene import FamilyScene
from cbr.datasets.families.tasks import Rig
from cbr.datasets.robot_sim import BASE, FOLDED, H, W, _Recorder

START = np.array([BASE[0] + 0.25, 0.0, 0.35])       # where the hand comes from (out of view)


class Recorder(_Recorder):
    """robot-sim's recorder, and a motion that drives a joint with the hand."""

    def grip_point(self, rig: Rig) -> np.ndarray:
        return self.s.link_pos(rig.body, rig.grip) + rig.offset

    def along(self, rig: Rig, q0: float, q1: float, steps: int) -> None:
        y0 = self.yaw
        for k in range(1, steps + 1):
            e = 0.5 - 0.5 * math.cos(math.pi * k / steps)
            q = q0 + (q1 - q0) * e
            self.s.set_q(rig.body, rig.joint, q)
            pos = self.grip_point(rig)
            yaw = y0 + rig.turn * (q - q0)
            self.s.reach(pos, yaw, 0.04 - 0.03 * self.grip)
            self.rows.append([*self.s.ee(), self.grip])
            self.at, self.yaw = pos, yaw


def _begin(scene: FamilyScene, rng: np.random.Generator) -> Recorder:
    rec = Recorder(scene, rng)
    rec.at = START.copy()
    rec.move(START, yaw=0.0, steps=1)
    return rec


def mechanism(scene: FamilyScene, rig: Rig, q0: float, q1: float, rng: np.random.Generator):
    """Take hold of (or touch) the grip part, drive the joint from q0 to q1, let go and rise."""
    rec = _begin(scene, rng)
    hover = scene.height(rig.bodies) + 0.1
    g = rec.grip_point(rig)
    pre = g + rig.approach
    yaw = rig.yaw - 0.5 * rig.turn * (q1 - q0)        # a turn goes through the wrist's middle
    rec.move([pre[0], pre[1], max(hover, pre[2])], yaw=yaw, steps=10)
    rec.move(pre, steps=6)
    rec.move(g, steps=5, grip=1.0)
    rec.along(rig, q0, q1, steps=int(rng.integers(14, 19)))
    back = rec.at + rig.approach * (0.6 if rig.approach[2] < 0.01 else 1.0)
    rec.move(back, steps=5, grip=0.0)
    rec.move([back[0], back[1], max(hover, back[2])], steps=5)
    return rec, abs(scene.q(rig.body, rig.joint) - q1) < 1e-3


def push(scene: FamilyScene, rig: Rig, rng: np.random.Generator):
    """Come down behind the object and slide it along the table to the rig's end point."""
    rec = _begin(scene, rng)
    body = rig.free
    pa, _ = scene.pose(body)
    travel = rig.target - pa[:2]
    d = float(np.linalg.norm(travel))
    u = travel / d
    lo, hi = scene.p.getAABB(body, physicsClientId=scene.cid)
    reach = 0.5 * float(abs(u[0]) * (hi[0] - lo[0]) + abs(u[1]) * (hi[1] - lo[1]))   # centre to its back
    behind = pa[:2] - u * (reach + 0.03)
    hover = scene.height(rig.bodies) + 0.12
    yaw = math.atan2(u[1], u[0])
    z = min(0.02, 0.6 * hi[2])
    rec.move([behind[0], behind[1], hover], yaw=yaw, steps=10)
    rec.move([behind[0], behind[1], z], steps=6, grip=1.0)
    contact = pa[:2] - u * (reach + 0.012)
    rec.move([contact[0], contact[1], z], steps=3)
    rec.pushed = (body, pa[:2] - rec.at[:2])
    end = contact + u * d
    rec.move([end[0], end[1], z], steps=int(rng.integers(10, 14)))
    rec.release()
    rec.move([rec.at[0] - 0.04 * u[0], rec.at[1] - 0.04 * u[1], hover], steps=6)
    return rec, rig.check(scene)


def place(scene: FamilyScene, rig: Rig, rng: np.random.Generator):
    """Pick the object from above, carry it over the target and set it down on (in) it."""
    rec = _begin(scene, rng)
    body = rig.free
    pa, orn = scene.pose(body)
    ya = float(scene.p.getEulerFromQuaternion(orn)[2])
    top = scene.top(body)
    bottom = pa[2] - scene.bottom_offset(body)
    grasp_z = max(0.012, top - 0.015)
    clear = scene.height(rig.bodies) + 0.1
    rec.move([pa[0], pa[1], clear], yaw=ya, steps=10)
    rec.move([pa[0], pa[1], grasp_z], steps=6)
    rec.grasp(body)
    rec.move([pa[0], pa[1], clear], steps=6)
    goal = rig.target + rng.uniform(-0.008, 0.008, 2)
    z = rig.surface + (grasp_z - bottom) + 0.006
    rec.move([goal[0], goal[1], clear], yaw=rig.yaw, steps=int(rng.integers(10, 14)))
    rec.move([goal[0], goal[1], z], steps=6)
    rec.release()
    rec.move([goal[0], goal[1], clear], steps=6)
    return rec, rig.check(scene)


def finish(scene: FamilyScene, rig: Rig, rec: Recorder, rng: np.random.Generator):
    """The run's two endings, photographed: (final with the arm left in view, withdrawn 10-18 cm
    from the part it acted on toward its base and 10-16 cm above the work, its trajectory), (final with the arm folded away, its trajectory). Nothing is simulated
    between the two photographs: the arm's joints are set, so nothing in the scene moves."""
    rows, at, yaw = list(rec.rows), rec.at.copy(), rec.yaw
    if rig.joint >= 0:    # between the part held and the mechanism's middle: in view, above the work
        near = 0.5 * (scene.link_pos(rig.body, rig.grip) + scene.pose(rig.body)[0])
    else:
        near = scene.pose(rig.free)[0]
    # retreated toward its base and raised, as a demonstrator's hand withdraws: the arm is in
    # view (it reaches in from the robot's side, over part of the scene), the part it acted on
    # mostly not hidden under it
    back, side = rng.uniform(0.10, 0.18), rng.uniform(-0.05, 0.05)
    z = scene.height(rig.bodies) + rng.uniform(0.10, 0.16)
    while back > 0.0:    # the hand stays in the picture (40 px from its edges) at every placement
        x, y = scene.to_pixels(np.array([[near[0] - back, near[1] + side, z]]))[0]
        if 40 <= x <= W - 40 and 40 <= y <= H - 40:
            break
        back -= 0.02
    rec.move([near[0] - max(back, 0.0), near[1] + side, z], steps=6, grip=0.0)
    with_arm = scene.photograph(), rec.trajectory()
    rec.rows, rec.at, rec.yaw = rows, at, yaw
    rec.move(START, yaw=0.0, steps=8, grip=0.0)
    scene.set_joints(FOLDED, 0.04)
    return with_arm, (scene.photograph(), rec.trajectory())
