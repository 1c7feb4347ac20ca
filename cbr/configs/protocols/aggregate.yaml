name: aggregate
description: >
  Paper: "a source demonstration is retrieved for two participants' demonstrations (two skills
  each performed with two objects at three configurations, resulting in a total of 12 target
  demonstrations) from a library of 48 source demonstrations, which included 24 demonstrations
  of each skill." Here: targets are participants p1 and p2 with the first standard object set
  (2 participants x 2 skills x 3 orientations = 12); the library is four other participants'
  (p3-p6) demonstrations with both standard object sets (4 x 2 skills x 2 sets x 3 = 48).
# Fitzgerald et al. 2015, Table 1: top-1 accuracy in percent
paper_results: {fractal: 100.0, sift-matching: 100.0, sift-transformation: 91.7}
paper_targets: 12
label_field: label
targets:
  where: {label: [box-closing, pouring], group: [p1, p2], object_set: a, complete: true}
library:
  where: {label: [box-closing, pouring], group: [p3, p4, p5, p6], object_set: [a, b], complete: true}
  differ: [group]
