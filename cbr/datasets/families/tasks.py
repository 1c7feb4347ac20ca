"""The objects of each task of the skill-families library, built in a ``FamilyScene``.

Every builder takes the scene, the run's random generator, the participant's habits, a place on
the table and a yaw, and returns a ``Rig``: the bodies and their names, and either the joint the
robot drives (an articulated mechanism, its rest and goal values and the part the hand holds)
or the loose object it moves and where to (push, pick-place). Local coordinates: x away from
the robot, y to its left, z up from the table. The open and close families share the four
mechanisms (``MECHANISMS``); which end is the start is the skill's (tasks.py knows none)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from cbr.datasets.families.scene import PRISMATIC, Assembly, FamilyScene, jitter

METAL = (0.22, 0.22, 0.24)


@dataclass
class Rig:
    names: list[str]
    bodies: list[int]
    yaw: float                                   # the mechanism's (and the hand's) yaw
    body: int = -1                               # articulated: the body and joint driven
    joint: int = -1
    rest: float = 0.0                            # closed / not pressed / not turned
    goal: float = 0.0                            # open / pressed / turned
    grip: int = -1                               # the link the hand holds or presses
    offset: np.ndarray = field(default_factory=lambda: np.zeros(3))      # hand - grip link, world
    approach: np.ndarray = field(default_factory=lambda: np.array([0, 0, 0.06]))  # from the grip point
    turn: float = 0.0                            # the hand's yaw follows the joint by this factor
    free: int = -1                               # loose object: the body and where it goes
    target: np.ndarray | None = None             # xy (push: the end point; place: the target's centre)
    surface: float = 0.0                         # place: the height of the surface it is put on
    check: Callable[[FamilyScene], bool] | None = None   # loose object: does the goal hold


def _rot(yaw: float, v) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    v = np.asarray(v, float)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2] if len(v) > 2 else 0.0])


def _rig(scene, names, asm, xy, yaw, joint, rest, goal, grip, offset=(0, 0, 0), approach=(0, 0, 0.06),
         turn=0.0) -> Rig:
    body = scene.assemble(asm, xy, yaw)
    return Rig(names, [body], yaw, body, joint, rest, goal, grip, _rot(yaw, offset), _rot(yaw, approach),
               turn)


# -- open / close --------------------------------------------------------------------------------
def drawer(scene, rng, habit, xy, yaw) -> Rig:
    """A cabinet with a drawer that slides out toward the robot, its light inside showing."""
    xy = np.asarray(xy) + _rot(yaw, (0.03, 0))[:2]        # room for the drawer in front
    a = Assembly()
    c, front, inside = jitter((0.25, 0.35, 0.55), rng), jitter((0.32, 0.48, 0.72), rng), jitter((0.92, 0.86, 0.68), rng)
    a.box((0.08, 0.11, 0.005), (0, 0, 0.005), c)
    a.box((0.082, 0.112, 0.006), (0, 0, 0.124), c)
    for s in (1, -1):
        a.box((0.08, 0.005, 0.06), (0, s * 0.105, 0.065), c)
    a.box((0.005, 0.11, 0.06), (0.075, 0, 0.065), c)
    slide = a.frame((0, 0, 0.012), joint=PRISMATIC, axis=(-1, 0, 0))
    a.box((0.07, 0.096, 0.004), (0, 0, 0.004), inside, parent=slide)
    a.box((0.006, 0.104, 0.052), (-0.079, 0, 0.054), front, parent=slide)
    for s in (1, -1):
        a.box((0.07, 0.004, 0.035), (0, s * 0.092, 0.038), inside, parent=slide)
    a.box((0.004, 0.096, 0.035), (0.066, 0, 0.038), inside, parent=slide)
    handle = a.box((0.01, 0.035, 0.007), (-0.095, 0, 0.07), jitter(METAL, rng), parent=slide)
    return _rig(scene, ["cabinet", "drawer"], a, xy, yaw, slide, 0.0, habit["drawer"], handle)


def lid(scene, rng, habit, xy, yaw) -> Rig:
    """A box whose lid is hinged at the back edge and swings up and over, showing the lining."""
    a = Assembly()
    c, top, lining = jitter((0.72, 0.42, 0.18), rng), jitter((0.85, 0.55, 0.25), rng), jitter((0.15, 0.62, 0.6), rng)
    a.box((0.075, 0.09, 0.004), (0, 0, 0.004), lining)
    for s in (1, -1):
        a.box((0.004, 0.09, 0.043), (s * 0.071, 0, 0.047), c)
        a.box((0.075, 0.004, 0.043), (0, s * 0.086, 0.047), c)
    hinge = a.frame((0.075, 0, 0.09), axis=(0, 1, 0))
    a.box((0.078, 0.092, 0.005), (-0.077, 0, 0.005), top, parent=hinge)
    tab = a.box((0.012, 0.025, 0.004), (-0.163, 0, 0.004), jitter(METAL, rng), parent=hinge)
    return _rig(scene, ["box", "lid"], a, xy, yaw, hinge, 0.0, math.radians(habit["lid"]), tab)


def panel(scene, rng, habit, xy, yaw) -> Rig:
    """A low housing whose top panel slides sideways in rails, uncovering a dark opening."""
    a = Assembly()
    c, plate = jitter((0.2, 0.42, 0.25), rng), jitter((0.55, 0.82, 0.55), rng)
    dark = jitter((0.06, 0.06, 0.07), rng, 0.0)
    a.box((0.09, 0.11, 0.004), (0, 0, 0.004), dark)
    for s in (1, -1):
        a.box((0.004, 0.11, 0.026), (s * 0.086, 0, 0.034), c)
        a.box((0.09, 0.004, 0.026), (0, s * 0.106, 0.034), c)
        a.box((0.01, 0.055, 0.003), (s * 0.08, -0.055, 0.057), c)
        a.box((0.006, 0.11, 0.004), (s * 0.084, 0, 0.064), jitter(METAL, rng))
    a.box((0.09, 0.055, 0.003), (0, 0.055, 0.057), c)
    a.box((0.07, 0.006, 0.003), (0, -0.104, 0.057), c)
    slide = a.frame((0, 0, 0.064), joint=PRISMATIC, axis=(0, 1, 0))
    a.box((0.078, 0.052, 0.003), (0, -0.05, 0), plate, parent=slide)
    knob = a.box((0.01, 0.014, 0.008), (0, -0.088, 0.01), jitter(METAL, rng), parent=slide)
    return _rig(scene, ["housing", "sliding-panel"], a, xy, yaw, slide, 0.0, habit["panel"], knob)


def door(scene, rng, habit, xy, yaw) -> Rig:
    """A tall cabinet whose door, hinged on a vertical edge, swings out toward the robot."""
    xy = np.asarray(xy) + _rot(yaw, (0.07, 0))[:2]        # room for the door's swing in front
    a = Assembly()
    c, d = jitter((0.82, 0.72, 0.5), rng), jitter((0.55, 0.15, 0.2), rng)
    a.box((0.08, 0.1, 0.005), (0, 0, 0.005), c)
    a.box((0.085, 0.105, 0.006), (0, 0, 0.174), c)
    for s in (1, -1):
        a.box((0.08, 0.005, 0.085), (0, s * 0.095, 0.09), c)
    a.box((0.005, 0.1, 0.085), (0.075, 0, 0.09), c)
    a.box((0.07, 0.09, 0.004), (0, 0, 0.09), jitter((0.9, 0.9, 0.85), rng))
    hinge = a.frame((-0.088, -0.1, 0), axis=(0, 0, 1))
    a.box((0.005, 0.1, 0.086), (0, 0.1, 0.09), d, parent=hinge)
    handle = a.box((0.008, 0.01, 0.03), (-0.014, 0.18, 0.12), jitter(METAL, rng), parent=hinge)
    return _rig(scene, ["cupboard", "door"], a, xy, yaw, hinge, 0.0, math.radians(habit["door"]), handle,
                approach=(-0.05, 0, 0.06))


MECHANISMS = {"drawer": drawer, "lid": lid, "sliding-panel": panel, "door": door}


# -- press ---------------------------------------------------------------------------------------
def side_button(scene, rng, habit, xy, yaw) -> Rig:
    """A box with a round button on its front face, pushed in toward the box."""
    a = Assembly()
    a.box((0.05, 0.07, 0.045), (0, 0, 0.045), jitter((0.42, 0.46, 0.56), rng))
    a.cyl(0.026, 0.004, (-0.052, 0, 0.05), jitter((0.1, 0.1, 0.1), rng, 0.0), rpy=(0, math.pi / 2, 0))
    slide = a.frame((-0.05, 0, 0.05), joint=PRISMATIC, axis=(1, 0, 0))
    a.cyl(0.018, 0.05, (-0.01, 0, 0), jitter((0.85, 0.12, 0.1), rng), parent=slide, rpy=(0, math.pi / 2, 0))
    tip = a.add(None, (), (-0.035, 0, 0), parent=slide)
    travel = 0.032 * habit["press"]
    return _rig(scene, ["button-box", "button"], a, xy, yaw, slide, 0.0, travel, tip, offset=(-0.012, 0, 0),
                approach=(-0.05, 0, 0))


def top_button(scene, rng, habit, xy, yaw) -> Rig:
    """A console whose face slopes toward the robot, a large button pressed into it."""
    a = Assembly()
    c = jitter((0.9, 0.74, 0.12), rng)
    slope = math.radians(35)
    a.box((0.055, 0.065, 0.03), (0, 0, 0.03), c)
    a.box((0.055, 0.065, 0.012), (0.004, 0, 0.07), c, rpy=(0, -slope, 0))
    n = np.array([-math.sin(slope), 0, math.cos(slope)])           # the sloped face's normal
    centre = np.array([0.004, 0, 0.07]) + n * 0.012
    a.cyl(0.03, 0.006, tuple(centre + n * 0.003), jitter((0.12, 0.12, 0.12), rng, 0.0), rpy=(0, -slope, 0))
    slide = a.frame(tuple(centre), joint=PRISMATIC, axis=tuple(-n))
    a.cyl(0.022, 0.04, tuple(n * 0.012), jitter((0.12, 0.32, 0.85), rng), parent=slide, rpy=(0, -slope, 0))
    cap = a.add(None, (), tuple(n * 0.032), parent=slide)
    travel = 0.028 * habit["press"]
    return _rig(scene, ["console", "button"], a, xy, yaw, slide, 0.0, travel, cap, offset=tuple(n * 0.01),
                approach=tuple(n * 0.06))


def rocker(scene, rng, habit, xy, yaw) -> Rig:
    """A rocker switch: the raised end (with its mark) is pressed down and the paddle tilts."""
    a = Assembly()
    a.box((0.05, 0.035, 0.022), (0, 0, 0.022), jitter((0.12, 0.12, 0.14), rng, 0.0))
    pivot = a.frame((0, 0, 0.044), axis=(0, 1, 0))
    a.box((0.045, 0.028, 0.007), (0, 0, 0.008), jitter((0.88, 0.88, 0.84), rng), parent=pivot)
    a.box((0.012, 0.018, 0.0015), (-0.03, 0, 0.0155), jitter((0.8, 0.15, 0.1), rng), parent=pivot)
    end = a.add(None, (), (-0.038, 0, 0.015), parent=pivot)
    tilt = math.radians(habit["rocker"])
    return _rig(scene, ["switch-box", "rocker"], a, xy, yaw, pivot, tilt, -tilt, end, offset=(0, 0, 0.01),
                approach=(0, 0, 0.05))


def lever(scene, rng, habit, xy, yaw) -> Rig:
    """A lever on a pivot block, pushed down from about 45 degrees to nearly flat."""
    a = Assembly()
    a.box((0.03, 0.03, 0.02), (0, 0, 0.02), jitter((0.5, 0.5, 0.52), rng))
    a.cyl(0.012, 0.07, (0, 0, 0.045), jitter((0.15, 0.15, 0.15), rng, 0.0), rpy=(math.pi / 2, 0, 0))
    hinge = a.frame((0, 0, 0.045), axis=(0, 1, 0))
    a.box((0.06, 0.008, 0.008), (-0.06, 0, 0), jitter((0.95, 0.5, 0.1), rng), parent=hinge)
    knob = a.add("sphere", (0.016,), (-0.125, 0, 0), jitter((0.1, 0.1, 0.1), rng, 0.0), parent=hinge)
    return _rig(scene, ["lever-base", "lever"], a, xy, yaw, hinge, math.radians(habit["lever"][0]),
                math.radians(habit["lever"][1]), knob, offset=(0, 0, 0.018), approach=(0, 0, 0.05))


# -- turn ----------------------------------------------------------------------------------------
def _turn_angle(habit) -> float:
    return habit["turn_dir"] * math.radians(habit["turn"])


def knob(scene, rng, habit, xy, yaw) -> Rig:
    """A dial: a black knob with a white pointer over a plate with tick marks."""
    a = Assembly()
    a.box((0.05, 0.05, 0.004), (0, 0, 0.004), jitter((0.72, 0.72, 0.74), rng))
    for k in range(5):
        t = math.radians(-120 + 60 * k)
        a.box((0.005, 0.0015, 0.001), (0.042 * math.cos(t), 0.042 * math.sin(t), 0.009),
              jitter((0.1, 0.1, 0.1), rng, 0.0), rpy=(0, 0, t))
    rot = a.frame((0, 0, 0.008))
    a.cyl(0.026, 0.03, (0, 0, 0.015), jitter((0.12, 0.12, 0.13), rng, 0.0), parent=rot)
    white = jitter((0.95, 0.95, 0.95), rng, 0.02)
    a.box((0.016, 0.005, 0.004), (0.012, 0, 0.032), white, parent=rot)       # the pointer, to the rim
    a.box((0.006, 0.006, 0.012), (0.028, 0, 0.024), white, parent=rot)       # and a notch over the rim
    return _rig(scene, ["dial-plate", "knob"], a, xy, yaw, rot, 0.0, _turn_angle(habit), rot,
                offset=(0, 0, 0.04), turn=1.0)


def faucet(scene, rng, habit, xy, yaw) -> Rig:
    """A tap: a chrome body and spout, a coloured lever handle swung about the vertical."""
    a = Assembly()
    chrome = jitter((0.74, 0.75, 0.78), rng, 0.05)
    a.cyl(0.04, 0.006, (0, 0, 0.003), chrome)
    a.cyl(0.022, 0.09, (0, 0, 0.045), chrome)
    a.box((0.045, 0.01, 0.01), (-0.05, 0, 0.07), chrome)
    rot = a.frame((0, 0, 0.09))
    h = jitter((0.2, 0.38, 0.8), rng)
    a.cyl(0.02, 0.015, (0, 0, 0.0075), h, parent=rot)
    a.box((0.045, 0.008, 0.005), (0.04, 0, 0.012), h, parent=rot)
    end = a.add(None, (), (0.078, 0, 0.012), parent=rot)
    return _rig(scene, ["faucet", "faucet-handle"], a, xy, yaw, rot, 0.0, _turn_angle(habit), end,
                offset=(0, 0, 0.01), turn=1.0)


def valve(scene, rng, habit, xy, yaw) -> Rig:
    """A valve wheel on a stem: rim, three spokes and one yellow grip on the rim."""
    a = Assembly()
    grey = jitter((0.45, 0.45, 0.47), rng)
    a.box((0.04, 0.04, 0.01), (0, 0, 0.01), grey)
    a.cyl(0.01, 0.09, (0, 0, 0.045), grey)
    rot = a.frame((0, 0, 0.095))
    w = jitter((0.75, 0.1, 0.1), rng)
    a.cyl(0.014, 0.012, (0, 0, 0), w, parent=rot)
    for k in range(12):
        t = 2 * math.pi * k / 12
        a.box((0.004, 0.0148, 0.005), (0.055 * math.cos(t), 0.055 * math.sin(t), 0), w, parent=rot, rpy=(0, 0, t))
    for k in range(3):
        t = 2 * math.pi * k / 3 + math.pi / 3
        a.box((0.0275, 0.003, 0.003), (0.0275 * math.cos(t), 0.0275 * math.sin(t), 0), w, parent=rot, rpy=(0, 0, t))
    a.cyl(0.009, 0.03, (0.055, 0, 0.015), jitter((0.95, 0.85, 0.15), rng), parent=rot)
    grip = a.add(None, (), (0.055, 0, 0.03), parent=rot)
    return _rig(scene, ["valve", "valve-wheel"], a, xy, yaw, rot, 0.0, _turn_angle(habit), grip,
                offset=(0, 0, 0.01), turn=1.0)


def crank(scene, rng, habit, xy, yaw) -> Rig:
    """A crank on top of a wooden box: an arm from the centre and an upright handle at its end."""
    a = Assembly()
    a.box((0.06, 0.06, 0.04), (0, 0, 0.04), jitter((0.6, 0.4, 0.25), rng))
    rot = a.frame((0, 0, 0.08))
    dark = jitter((0.2, 0.2, 0.22), rng, 0.0)
    a.cyl(0.012, 0.01, (0, 0, 0.005), dark, parent=rot)
    a.box((0.037, 0.008, 0.005), (0.035, 0, 0.01), dark, parent=rot)
    a.cyl(0.008, 0.045, (0.07, 0, 0.035), jitter((0.15, 0.55, 0.3), rng), parent=rot)
    grip = a.add(None, (), (0.07, 0, 0.05), parent=rot)
    return _rig(scene, ["crank-box", "crank"], a, xy, yaw, rot, 0.0, _turn_angle(habit), grip,
                offset=(0, 0, 0.005), turn=1.0)


# -- push ----------------------------------------------------------------------------------------
def _moved(body, start, least):
    def check(scene) -> bool:
        pos, orn = scene.pose(body)
        roll, pitch, _ = scene.p.getEulerFromQuaternion(orn)
        upright = abs(roll) < 0.3 and abs(pitch) < 0.3
        return bool(np.linalg.norm(pos[:2] - start[:2]) >= least and upright)
    return check


def _push(scene, names, body, yaw, xy, direction, d, extra=()) -> Rig:
    goal = np.asarray(xy, float)[:2] + direction[:2] * d
    return Rig(names, [body, *extra], yaw, free=body, target=goal,
               check=_moved(body, np.asarray(xy, float), 0.7 * d))


def push_cube(scene, rng, habit, xy, yaw) -> Rig:
    body = scene.free("box", (0.025, 0.025, 0.025), jitter((0.8, 0.15, 0.1), rng), xy, yaw + rng.uniform(-0.4, 0.4))
    return _push(scene, ["cube"], body, yaw, xy, _rot(yaw + math.radians(habit["push_angle"]), (1, 0)), habit["push"])


def push_puck(scene, rng, habit, xy, yaw) -> Rig:
    body = scene.free("cyl", (0.035, 0.02), jitter((0.1, 0.6, 0.72), rng), xy, 0.0)
    return _push(scene, ["puck"], body, yaw, xy, _rot(yaw + math.radians(habit["push_angle"]), (0, habit["side"])),
                 habit["push"])


def push_bar(scene, rng, habit, xy, yaw) -> Rig:
    body = scene.free("box", (0.015, 0.08, 0.015), jitter((0.15, 0.65, 0.25), rng), xy, yaw)
    return _push(scene, ["bar"], body, yaw, xy, _rot(yaw, (1, 0)), habit["push"])


def push_to_corner(scene, rng, habit, xy, yaw) -> Rig:
    """A box pushed away from the robot until it meets a wall, into the wall's corner."""
    d = habit["push"]
    s = habit["side"]
    body = scene.free("box", (0.035, 0.03, 0.025), jitter((0.6, 0.3, 0.7), rng), xy, yaw)
    a = Assembly()
    wall = jitter((0.55, 0.55, 0.58), rng)
    a.box((0.008, 0.09, 0.03), (0.043, s * 0.045, 0.03), wall)
    a.box((0.06, 0.008, 0.03), (-0.009, s * 0.038, 0.03), wall)
    corner = np.asarray(xy, float)[:2] + _rot(yaw, (d, 0))[:2]
    walls = scene.assemble(a, corner, yaw)
    return _push(scene, ["box", "corner-walls"], body, yaw, xy, _rot(yaw, (1, 0)), d, [walls])


# -- pick-place ----------------------------------------------------------------------------------
def _placed(body, centre, half, low, high):
    def check(scene) -> bool:
        pos, _ = scene.pose(body)
        lo, _ = scene.p.getAABB(body, physicsClientId=scene.cid)
        inside = np.all(np.abs(pos[:2] - centre) < half)
        return bool(inside and low <= lo[2] <= high)
    return check


def _place(scene, rng, habit, names, body, xy, yaw, asm, top, half, low, high) -> Rig:
    off = np.array([rng.uniform(-0.02, 0.05), habit["side"] * habit["place"], 0])
    centre = np.asarray(xy, float)[:2] + _rot(yaw, off)[:2]
    target = scene.assemble(asm, centre, yaw)
    return Rig(names, [body, target], yaw, free=body, target=centre, surface=top,
               check=_placed(body, centre, half, low, high))


def place_plate(scene, rng, habit, xy, yaw) -> Rig:
    body = scene.free("box", (0.02, 0.02, 0.02), jitter((0.95, 0.8, 0.15), rng), xy, yaw + rng.uniform(-0.5, 0.5))
    a = Assembly()
    a.cyl(0.07, 0.01, (0, 0, 0.005), jitter((0.93, 0.93, 0.9), rng, 0.03))
    a.cyl(0.045, 0.002, (0, 0, 0.011), jitter((0.82, 0.82, 0.8), rng, 0.03))
    return _place(scene, rng, habit, ["cube", "plate"], body, xy, yaw, a, 0.012, 0.065, 0.005, 0.03)


def place_bin(scene, rng, habit, xy, yaw) -> Rig:
    body = scene.free("cyl", (0.022, 0.07), jitter((0.3, 0.5, 0.82), rng), xy, 0.0)
    a = Assembly()
    c = jitter((0.28, 0.28, 0.33), rng)
    a.box((0.06, 0.06, 0.003), (0, 0, 0.003), c)
    for s in (1, -1):
        a.box((0.004, 0.06, 0.03), (s * 0.058, 0, 0.03), c)
        a.box((0.06, 0.004, 0.03), (0, s * 0.058, 0.03), c)
    return _place(scene, rng, habit, ["can", "bin"], body, xy, yaw, a, 0.006, 0.055, 0.0, 0.03)


def place_shelf(scene, rng, habit, xy, yaw) -> Rig:
    body = scene.free("box", (0.04, 0.025, 0.02), jitter((0.2, 0.55, 0.65), rng), xy, yaw)
    a = Assembly()
    c = jitter((0.55, 0.4, 0.3), rng)
    for s in (1, -1):
        a.box((0.06, 0.008, 0.045), (0, s * 0.062, 0.045), c)
    a.box((0.065, 0.075, 0.006), (0, 0, 0.096), c)
    return _place(scene, rng, habit, ["block", "shelf"], body, xy, yaw, a, 0.102, np.array([0.065, 0.075]), 0.09, 0.13)


def place_pad(scene, rng, habit, xy, yaw) -> Rig:
    body = scene.free("cyl", (0.03, 0.025), jitter((0.8, 0.2, 0.6), rng), xy, 0.0)
    a = Assembly()
    a.box((0.06, 0.06, 0.002), (0, 0, 0.002), jitter((0.18, 0.18, 0.2), rng, 0.0))
    mark = jitter((0.95, 0.95, 0.95), rng, 0.02)
    a.box((0.05, 0.004, 0.0005), (0, 0, 0.0045), mark)
    a.box((0.004, 0.05, 0.0005), (0, 0, 0.0045), mark)
    return _place(scene, rng, habit, ["disc", "target-pad"], body, xy, yaw, a, 0.005, 0.06, 0.0, 0.02)


FAMILIES: dict[str, dict[str, Callable]] = {
    "open": {f"open-{k}": v for k, v in MECHANISMS.items()},
    "close": {f"close-{k}": v for k, v in MECHANISMS.items()},
    "push": {"push-cube": push_cube, "push-puck": push_puck, "push-bar": push_bar,
             "push-box-to-corner": push_to_corner},
    "press": {"press-side-button": side_button, "press-console-button": top_button,
              "press-rocker": rocker, "press-lever": lever},
    "pick-place": {"place-on-plate": place_plate, "place-in-bin": place_bin,
                   "place-on-shelf": place_shelf, "place-on-pad": place_pad},
    "turn": {"turn-knob": knob, "turn-faucet": faucet, "turn-valve": valve, "turn-crank": crank},
}
