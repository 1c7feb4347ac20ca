name: families-loo-dev
description: >
  Development split (f1-f4 on each family's first two tasks; docs/robot-families.md): choices are
  made on these targets only, the test split (configs/protocols/families-loo.yaml) is not looked
  at before its figures are measured. The skill-families library (cases/robot-families,
  docs/robot-families.md), task leave-one-out on the dev split, label = skill family: a target is
  compared with the other participants' demonstrations of every dev task, its own task included,
  final states of its own kind (same arm_final; differing on group also keeps out the run's own
  twin render). Both arm_final values are targets. 96 targets, 36 candidates each, 6 of them of
  the target's family. Chance (guessing by the label frequency of each target's library): 16.7 %
  (6/36).
label_field: label
targets:
  where: {split: dev, complete: true}
library:
  where: {split: dev, complete: true}
  same: [arm_final]
  differ: [group]
