name: families-analogical-arm-dev
description: >
  Development split (f1-f4 on each family's first two tasks; docs/robot-families.md): choices are
  made on these targets only, the test split (configs/protocols/families-analogical-arm.yaml) is
  not looked at before its figures are measured. The skill-families library (cases/robot-families,
  docs/robot-families.md), families-analogical with the arm left hovering over the work in every
  final state (arm_final: true, on both sides), on the dev split: a target is compared only with
  demonstrations of other tasks by other participants, label = skill family. 48 targets, 33
  candidates each, 3 of them of the target's family. Chance (guessing by the label frequency of
  each target's library): 9.1 % (3/33).
label_field: label
targets:
  where: {split: dev, arm_final: true, complete: true}
library:
  where: {split: dev, arm_final: true, complete: true}
  differ: [task, group]
