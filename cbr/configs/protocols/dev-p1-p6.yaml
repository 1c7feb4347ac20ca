name: dev-p1-p6
description: >
  A development split of the bundled tabletop library: leave-one-out among participants p1-p6
  only (216 cases), for choosing parameters (e.g. configs/staged.yaml's) without looking at the
  figures reported over the whole library. It needs a `group` field holding the participant.
label_field: label
targets:
  where: {group: [p1, p2, p3, p4, p5, p6]}
library:
  where: {group: [p1, p2, p3, p4, p5, p6]}
