"""Physics-simulated skill families: the third bundled library (``cases/robot-families``) and its
generator, ``vcbr generate robot-families OUT`` (docs/robot-families.md).

A Franka Panda in PyBullet (robot-sim's scene, camera and recorder: cbr/datasets/robot_sim.py)
performs 6 skill families (the label: open, close, push, press, pick-place, turn), each on 4
tasks with their own mechanism or objects (articulated objects built in code, prismatic and
revolute joints), for 10 participants (``group`` f1..f10, a seed each: camera, light, table,
placement, habits). Each run gives two cases, its final state photographed with the arm folded
away and with it hovering over the work (``arm_final``). The development/test ``split`` is fixed
in the manifest. Modules: ``scene`` (the simulation and the part assembler), ``tasks`` (each
task's objects), ``skills`` (the robot's motions), ``generate`` (runs, files, manifest, sheet).
"""

from cbr.datasets.families.generate import TASKS, contact_sheet, generate_library, split_of
from cbr.datasets.families.tasks import FAMILIES

__all__ = ["FAMILIES", "TASKS", "contact_sheet", "generate_library", "split_of"]
