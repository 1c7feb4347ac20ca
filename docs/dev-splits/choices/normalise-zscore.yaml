# configs/default.yaml (as of 806e25d) with one combination setting changed (normalise-zscore), for choosing it on the
# development splits (docs/results.md, "Which split each default was chosen on").
strategies:
  fractal: {register: dominant}   # measured choice (docs/fractal.md); the paper's method: none
  sift-matching: {sigma: 2.0, normalise: meanstd}   # camera-robust, chosen on the development splits (docs/camera.md)
  sift-transformation: {}
  change-flow: {colour: match, register: similarity}   # added on robot-sim r1-r3; camera parameters: docs/camera.md
combine:
  method: selector
  normalise: zscore
selector:
  # Per target, P(each strategy's top-1 is right) from image and ranking signals weights the
  # rank-normalised scores. `vcbr evaluate` trains it by nested leave-one-out within each
  # protocol and ignores `model`; retrieval uses `model`, made (on the development split of
  # robot-sim, participants r1-r3, with this file's strategies and a rules selector) by
  #   vcbr meta fit cases/robot-sim -o configs/models/robot-sim-dev-selector.json \
  #     --protocol docs/dev-splits/robot-sim-loo-dev.yaml --config <this file, selector: {kind: rules}>
  kind: learned
  output: weights       # weights | pick
  power: 4              # weights = P(right) ** power (1 and 4 measured, docs/meta.md)
  model: ../../../configs/models/robot-sim-dev-selector.json   # relative to this file
reuse: {method: sift-similarity}   # the action model into the target's frame (docs/configuration.md)
abstain: {alpha: 0.01}
