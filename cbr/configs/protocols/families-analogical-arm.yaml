name: families-analogical-arm
description: >
  The skill-families library (cases/robot-families, docs/robot-families.md), families-analogical
  with the arm left hovering over the work in every final state (arm_final: true, on both sides),
  on the test split: a target is compared only with demonstrations of other tasks by other
  participants, label = skill family. 72 targets, 55 candidates each, 5 of them of the target's
  family. Chance (guessing by the label frequency of each target's library): 9.1 % (5/55).
label_field: label
targets:
  where: {split: test, arm_final: true, complete: true}
library:
  where: {split: test, arm_final: true, complete: true}
  differ: [task, group]
