name: robot-sim-loo
description: >
  The physics-simulated library (cases/robot-sim, docs/robot-sim.md): leave-one-out over every
  demonstration whose skill goal held in simulation (complete), label = skill. Every other such
  demonstration, of any participant and object kind, is a candidate; the target's own
  participant and kind are among them, so this is the easy, within-object protocol. Chance:
  4 skills, about 25 %.
label_field: label
targets:
  where: {complete: true}
library:
  where: {complete: true}
