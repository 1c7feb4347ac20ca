name: robot-sim-analogical-dev
description: >
  Development split (docs/results.md): defaults are chosen on these targets only; the figures
  reported in docs/results.md are on every protocol and on the held-out participants.
label_field: label
targets:
  where: {complete: true, group: [r1, r2, r3]}
library:
  where: {complete: true, group: [r1, r2, r3]}
  same: [group]
  differ: [object_kind]
