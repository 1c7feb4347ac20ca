name: robot-sim-loo-r4-r6
description: >
  robot-sim-loo with the targets of participants r4-r6 only, every other complete demonstration a
  candidate: the report split of the camera study on the simulated library (docs/camera.md),
  whose parameters were chosen on r1-r3 (and tabletop p1-p6) with a camera seed (7) other than
  the reported one (2026). With --camera it gives the per-kind table of docs/results.md.
label_field: label
targets:
  where: {complete: true, group: [r4, r5, r6]}
library:
  where: {complete: true}
