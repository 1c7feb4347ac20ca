name: individual
description: >
  Paper: "a source skill demonstration was retrieved for each of 54 target demonstrations (27
  per skill). Within each participant's demonstration set, the target demonstration was compared
  to the other demonstrations by the same participant ... a library containing two source
  demonstrations of the same skill and three of the opposite skill." Here: targets are every
  participant's demonstrations with the first standard object set (9 x 2 skills x 3 = 54); the
  library is the same participant's other demonstrations with that object set (2 + 3 = 5).
# Fitzgerald et al. 2015, Table 1: top-1 accuracy in percent
paper_results: {fractal: 87.0, sift-matching: 100.0, sift-transformation: 35.2}
paper_targets: 54
label_field: label
targets:
  where: {label: [box-closing, pouring], object_set: a, complete: true}
library:
  where: {label: [box-closing, pouring], complete: true}
  same: [group, object_set]
