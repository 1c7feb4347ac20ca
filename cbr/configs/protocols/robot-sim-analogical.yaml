name: robot-sim-analogical
description: >
  The physics-simulated library (cases/robot-sim, docs/robot-sim.md), analogical retrieval: a
  target is compared only to the same participant's demonstrations with another object kind
  (every scene holds two objects of one kind and a tray, so the skill is visible only in what
  changed, not in which objects are there), label = skill. Demonstrations whose skill goal
  failed in simulation (complete: false, a toppled duck stack) are left out on both sides.
  Library per target: 2 other kinds x 4 skills x 3 repetitions = 24 candidates (fewer where a
  stack failed), a quarter of them of the target's skill. Chance: about 25 %.
label_field: label
targets:
  where: {complete: true}
library:
  where: {complete: true}
  same: [group]
  differ: [object_kind]
