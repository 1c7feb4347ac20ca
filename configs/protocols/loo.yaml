name: loo
description: >
  Plain leave-one-out over the whole library: every complete demonstration is a target and
  every other complete demonstration, of any skill, participant or object, is a candidate.
label_field: label
targets:
  where: {complete: true}
library:
  where: {complete: true}
