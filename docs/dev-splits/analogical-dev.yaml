name: analogical-dev
description: >
  Development split (docs/results.md): defaults are chosen on these targets only; the figures
  reported in docs/results.md are on every protocol and on the held-out participants.
label_field: label
targets:
  where: {label: [box-closing, pouring], complete: true, group: [p1, p2, p3, p4, p5, p6]}
library:
  where: {label: [box-closing, pouring], complete: true}
  same: [group]
  differ: [objects]
