"""The simulated scene of the skill-families library: the robot-sim scene (table, Panda, overhead
camera, lights) with a tilted and rolled camera, and articulated or static objects assembled in
code from boxes, cylinders and spheres (``Assembly``: a PyBullet multibody whose joints are
prismatic, revolute or fixed). Nothing here knows a skill; cbr/datasets/families/tasks.py builds
each task's objects from these parts."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from cbr.datasets.robot_sim import BASE, CAMERA_HEIGHT, FOLDED, FOV, H, W, _Scene

FIXED, PRISMATIC, REVOLUTE = "fixed", "prismatic", "revolute"


def jitter(rgb, rng: np.random.Generator, spread: float = 0.1) -> list[float]:
    """A colour varied by about ``spread`` (as robot-sim varies its objects), RGBA."""
    c = np.clip(np.array(rgb) * rng.uniform(1 - spread, 1 + spread) + rng.uniform(-0.03, 0.03, 3), 0, 1)
    return [float(v) for v in c] + [1.0]


@dataclass
class _Part:
    shape: str | None            # "box" (size = half extents), "cyl" (radius, height), "sphere" (radius,)
    size: tuple
    pos: tuple                   # link frame relative to the parent's frame (the joint's place)
    rgba: list
    parent: int                  # -1: the base (an invisible frame on the table)
    joint: str = FIXED
    axis: tuple = (0.0, 0.0, 0.0)
    rpy: tuple = (0.0, 0.0, 0.0)  # the shape's orientation in its link frame


@dataclass
class Assembly:
    """Parts, each a link of one multibody: ``add`` returns the link index (the joint index too)."""

    parts: list[_Part] = field(default_factory=list)

    def add(self, shape, size, pos, rgba=None, parent=-1, joint=FIXED, axis=(0, 0, 0), rpy=(0, 0, 0)) -> int:
        self.parts.append(_Part(shape, tuple(size), tuple(pos), rgba or [1, 1, 1, 1], parent, joint,
                                tuple(axis), tuple(rpy)))
        return len(self.parts) - 1

    def frame(self, pos, parent=-1, joint=REVOLUTE, axis=(0, 0, 1)) -> int:
        """An invisible moving frame: the joint that the parts fixed to it turn or slide with."""
        return self.add(None, (), pos, None, parent, joint, axis)

    def box(self, half, pos, rgba, parent=-1, rpy=(0, 0, 0)) -> int:
        return self.add("box", half, pos, rgba, parent, rpy=rpy)

    def cyl(self, radius, height, pos, rgba, parent=-1, rpy=(0, 0, 0)) -> int:
        return self.add("cyl", (radius, height), pos, rgba, parent, rpy=rpy)


class FamilyScene(_Scene):
    """A table, the folded Panda and whatever ``assemble`` adds; the participant's camera."""

    def __init__(self, p, data_path: str, style: dict, rng: np.random.Generator):
        self.p, self.rng, self.style, self.kind = p, rng, style, None
        self.cid = p.connect(p.DIRECT)
        p.resetSimulation(physicsClientId=self.cid)
        p.setAdditionalSearchPath(data_path, physicsClientId=self.cid)
        p.setGravity(0, 0, -9.81, physicsClientId=self.cid)
        self.table = self._box((0.8, 0.6, 0.02), (0.0, 0.0, -0.02), style["table"] + [1], mass=0)
        self.robot = p.loadURDF("franka_panda/panda.urdf", BASE, useFixedBase=True,
                                physicsClientId=self.cid)
        self.set_joints(FOLDED, 0.04)

    def reach(self, xyz, yaw, grip):
        """robot-sim's inverse kinematics, refined once more from its answer (a turning wrist
        needs it: one solve leaves the hand up to 2 cm off)."""
        super().reach(xyz, yaw, grip)
        if np.linalg.norm(self.ee() - np.asarray(xyz)) > 0.003:
            super().reach(xyz, yaw, grip)

    def matrices(self):
        p = self.p
        cx, cy, dz = self.style["camera"]
        tx, ty, roll = self.style["camera_angles"]
        h = CAMERA_HEIGHT + dz
        eye = [cx + h * math.tan(tx), cy + h * math.tan(ty), h]
        view = p.computeViewMatrix(eye, [cx, cy, 0.0], [-math.sin(roll), math.cos(roll), 0])
        proj = p.computeProjectionMatrixFOV(FOV, W / H, 0.1, 2.0)
        return view, proj

    def _shape(self, part: _Part):
        p, cid = self.p, self.cid
        if part.shape is None:
            return -1, -1
        orn = p.getQuaternionFromEuler(part.rpy)
        if part.shape == "box":
            geo, kw, ck = p.GEOM_BOX, {"halfExtents": part.size}, {"halfExtents": part.size}
        elif part.shape == "cyl":
            geo = p.GEOM_CYLINDER
            kw, ck = {"radius": part.size[0], "length": part.size[1]}, {"radius": part.size[0], "height": part.size[1]}
        else:
            geo, kw, ck = p.GEOM_SPHERE, {"radius": part.size[0]}, {"radius": part.size[0]}
        col = p.createCollisionShape(geo, collisionFrameOrientation=orn, physicsClientId=cid, **ck)
        vis = p.createVisualShape(geo, rgbaColor=part.rgba, visualFrameOrientation=orn,
                                  specularColor=[0.1, 0.1, 0.1], physicsClientId=cid, **kw)
        return col, vis

    def assemble(self, asm: Assembly, xy, yaw: float) -> int:
        """The assembly as one fixed-base multibody at ``xy`` on the table, turned by ``yaw``;
        the robot passes through it (it is moved kinematically)."""
        p, cid = self.p, self.cid
        kinds = {FIXED: p.JOINT_FIXED, PRISMATIC: p.JOINT_PRISMATIC, REVOLUTE: p.JOINT_REVOLUTE}
        shapes = [self._shape(part) for part in asm.parts]
        n = len(asm.parts)
        body = p.createMultiBody(
            0, -1, -1, [float(xy[0]), float(xy[1]), 0.0], p.getQuaternionFromEuler([0, 0, yaw]),
            linkMasses=[0] * n, linkCollisionShapeIndices=[s[0] for s in shapes],
            linkVisualShapeIndices=[s[1] for s in shapes], linkPositions=[q.pos for q in asm.parts],
            linkOrientations=[[0, 0, 0, 1]] * n, linkInertialFramePositions=[[0, 0, 0]] * n,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * n,
            linkParentIndices=[q.parent + 1 for q in asm.parts],
            linkJointTypes=[kinds[q.joint] for q in asm.parts], linkJointAxis=[q.axis for q in asm.parts],
            physicsClientId=cid)
        self.ignore_robot(body)
        return body

    def free(self, shape: str, size, rgba, xy, yaw: float, mass: float = 0.15) -> int:
        """A loose object standing on the table (it falls, slides and settles under physics)."""
        p, cid = self.p, self.cid
        part = _Part(shape, tuple(size), (0, 0, 0), rgba, -1)
        col, vis = self._shape(part)
        body = p.createMultiBody(mass, col, vis, [0, 0, 0.5], physicsClientId=cid)
        p.changeDynamics(body, -1, lateralFriction=1.0, rollingFriction=0.002, spinningFriction=0.002,
                         physicsClientId=cid)
        self.place(body, xy, yaw)
        self.ignore_robot(body)
        return body

    def ignore_robot(self, body: int) -> None:
        p, cid = self.p, self.cid
        for link in range(-1, p.getNumJoints(self.robot, physicsClientId=cid)):
            for other in range(-1, p.getNumJoints(body, physicsClientId=cid)):
                p.setCollisionFilterPair(self.robot, body, link, other, 0, physicsClientId=cid)

    def set_q(self, body: int, joint: int, q: float) -> None:
        self.p.resetJointState(body, joint, q, physicsClientId=self.cid)

    def q(self, body: int, joint: int) -> float:
        return float(self.p.getJointState(body, joint, physicsClientId=self.cid)[0])

    def link_pos(self, body: int, link: int) -> np.ndarray:
        return np.array(self.p.getLinkState(body, link, computeForwardKinematics=True,
                                            physicsClientId=self.cid)[4])

    def footprint(self, bodies) -> np.ndarray:
        """x0, x1, y0, y1 of the bodies' parts on the table, as they are now."""
        p, cid = self.p, self.cid
        lo, hi = np.full(2, np.inf), np.full(2, -np.inf)
        for body in bodies:
            for link in range(-1, p.getNumJoints(body, physicsClientId=cid)):
                a, b = p.getAABB(body, link, physicsClientId=cid)
                if link == -1 and p.getNumJoints(body, physicsClientId=cid):
                    continue                    # an assembly's base is an invisible frame
                lo, hi = np.minimum(lo, a[:2]), np.maximum(hi, b[:2])
        return np.array([lo[0], hi[0], lo[1], hi[1]])

    def height(self, bodies) -> float:
        p, cid = self.p, self.cid
        return max(p.getAABB(b, link, physicsClientId=cid)[1][2] for b in bodies
                   for link in range(-1, p.getNumJoints(b, physicsClientId=cid)))
