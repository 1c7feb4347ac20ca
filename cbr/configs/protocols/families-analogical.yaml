name: families-analogical
description: >
  The skill-families library (cases/robot-families, docs/robot-families.md), analogical retrieval
  on the test split (test participants on test tasks), label = skill family: a target is compared
  only with demonstrations of other tasks by other participants, so the family must be recognised
  on another mechanism or object than the target's (open and close share their mechanisms: the
  other family's run on the target's own mechanism is a candidate, the same family's is not).
  Final states with the arm folded away (arm_final: false). 72 targets, 55 candidates each, 5 of
  them of the target's family. Chance (guessing by the label frequency of each target's library):
  9.1 % (5/55).
label_field: label
targets:
  where: {split: test, arm_final: false, complete: true}
library:
  where: {split: test, arm_final: false, complete: true}
  differ: [task, group]
