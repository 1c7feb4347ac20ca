name: families-loo
description: >
  The skill-families library (cases/robot-families, docs/robot-families.md), task leave-one-out on
  the test split, label = skill family (the target's task is known to the library, as in the
  independent benchmark's task leave-one-out; the analogical protocols are the ones that leave
  the task out): a target is compared with the other participants'
  demonstrations of every test task, its own task included, final states of its own kind (same
  arm_final; differing on group also keeps out the run's own twin render). Both arm_final values
  are targets. 144 targets, 60 candidates each, 10 of them of the target's family. Chance
  (guessing by the label frequency of each target's library): 16.7 % (10/60).
label_field: label
targets:
  where: {split: test, complete: true}
library:
  where: {split: test, complete: true}
  same: [arm_final]
  differ: [group]
