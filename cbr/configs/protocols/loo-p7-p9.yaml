name: loo-p7-p9
description: >
  Leave-one-out with the targets of participants p7-p9 only (108 of 324), every other case a
  candidate: the report split of the camera study (docs/camera.md), whose parameters were chosen
  on participants p1-p6 and a camera seed (7) other than the reported one (2026). With --camera
  it gives the per-kind table of docs/results.md.
label_field: label
targets:
  where: {group: [p7, p8, p9]}
