name: analogical
description: >
  Paper: "a source demonstration was retrieved for each of 161 target demonstrations (80
  box-closing, 81 pouring). Within each participant's demonstration set, the target
  demonstration was compared only to other demonstrations performed by the same participant
  ... compared to source demonstrations involving different objects ... a library containing six
  source demonstrations of the same skill and nine of the opposite skill. One box-closing
  demonstration was incomplete." Here: targets are all complete box-closing and pouring
  demonstrations (162 - 1 incomplete = 161); the library is the same participant's complete
  demonstrations with other objects (6 + 9 = 15, one fewer for that participant's box targets).
# Fitzgerald et al. 2015, Table 1: top-1 accuracy in percent
paper_results: {fractal: 65.3, sift-matching: 93.8, sift-transformation: 84.5}
paper_targets: 161
label_field: label
targets:
  where: {label: [box-closing, pouring], complete: true}
library:
  where: {label: [box-closing, pouring], complete: true}
  same: [group]
  differ: [objects]
