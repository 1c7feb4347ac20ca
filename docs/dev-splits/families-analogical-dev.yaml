name: families-analogical-dev
description: >
  Development split (f1-f4 on each family's first two tasks; docs/robot-families.md): choices are
  made on these targets only, the test split (configs/protocols/families-analogical.yaml) is not
  looked at before its figures are measured. The skill-families library (cases/robot-families,
  docs/robot-families.md), analogical retrieval on the dev split (dev participants on dev tasks),
  label = skill family: a target is compared only with demonstrations of other tasks by other
  participants, so the family must be recognised on another mechanism or object than the target's
  (open and close share their mechanisms: the other family's run on the target's own mechanism is
  a candidate, the same family's is not). Final states with the arm folded away (arm_final:
  false). 48 targets, 33 candidates each, 3 of them of the target's family. Chance (guessing by
  the label frequency of each target's library): 9.1 % (3/33).
label_field: label
targets:
  where: {split: dev, arm_final: false, complete: true}
library:
  where: {split: dev, arm_final: false, complete: true}
  differ: [task, group]
