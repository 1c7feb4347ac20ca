name: camera
description: >
  Plain leave-one-out with every target seen through another camera (cbr/evaluation/camera.py,
  docs/camera.md): exposure and white balance, defocus, a small rotation, scale and shift, sensor
  noise, JPEG 60, drawn per image from the seed. The library stays clean; the target's own
  original is never a candidate. The seed is the shared acceptance check's; choose parameters on
  another seed (docs/camera.md).
label_field: label
camera:
  kinds: [exposure, defocus, pose, noise, jpeg]
  strength: 1.0
  seed: 2026
  states: independent
