# The default configuration: the paper's three strategies, change-flow (a representation of
# the change, not the objects: docs/change-flow.md), change-graph and change-look
# (docs/change-graph.md) and motion (the action model's stroke, docs/motion.md), combined by
# the learned meta-selector
# (measured best, docs/meta.md). Every key is documented in docs/configuration.md; which split
# each default was chosen on: docs/results.md, "Transfer".
strategies:
  fractal: {register: dominant}   # measured choice (docs/fractal.md); the paper's method: none
  sift-matching: {sigma: 2.0, normalise: meanstd}   # camera-robust, chosen on the development splits (docs/camera.md)
  sift-transformation: {}
  # added on robot-sim r1-r3; camera parameters: docs/camera.md; border: body (the demonstrator's
  # body left out, not every region at the border) chosen on the development splits of all three
  # libraries (docs/results.md, "Third round")
  change-flow: {colour: match, register: direct, border: body}
  # how the scene changed, as a graph, and what the changed region looks like, the demonstrator's
  # body left out (docs/change-graph.md); added on the development splits of all three libraries
  # (robot-families f1-f4, robot-sim r1-r3, tabletop p1-p6: docs/results.md, "Analogy across tasks")
  change-graph: {}
  change-look: {}
  # how the hand moved, from the action model (docs/motion.md): silent without one; added on the
  # development splits of all three libraries (docs/results.md, "Analogy across tasks")
  motion: {}
combine:
  method: selector
  normalise: zscore    # re-chosen on the development splits (docs/results.md); was rank
selector:
  # Per target, P(each strategy's top-1 is right) from image and ranking signals weights the
  # z-scored scores. `vcbr evaluate` trains it by nested leave-one-out within each
  # protocol and ignores `model`; retrieval uses the model fitted on the library it serves (by
  # the cases' content, docs/meta.md), else the rules of configs/rules.yaml with a warning. Both
  # made on a development split with this file's strategies and a rules selector:
  #   vcbr meta fit cases/robot-sim -o configs/models/robot-sim-dev-selector.json \
  #     --protocol docs/dev-splits/robot-sim-loo-dev.yaml --config configs/rules.yaml
  #   vcbr meta fit cases/tabletop -o configs/models/tabletop-dev-selector.json \
  #     --protocol docs/dev-splits/loo-dev.yaml --config configs/rules.yaml
  kind: learned
  output: weights       # weights | pick
  power: 4              # weights = P(right) ** power (1 and 4 measured, docs/meta.md)
  model: [models/robot-sim-dev-selector.json, models/tabletop-dev-selector.json]   # relative to this file
reuse: {method: sift-similarity}   # the action model into the target's frame (docs/configuration.md)
# Answer "abstained" for a target too far from every case: one conformal test over the six
# picture strategies against the library's own nearest-case scores, at most alpha of targets like
# the cases refused (cbr/novelty.py; alpha is a rate set beforehand, not fitted; a library of
# fewer than 99 cases never abstains at 0.01; docs/serve.md measures it). motion does not vote:
# where a library repeats a stroke (robot-families photographs each run twice) every case's
# nearest stroke is its twin, and its calibration refused 96 % of families-analogical-dev
# (docs/motion.md)
abstain: {alpha: 0.01, strategies: [fractal, sift-matching, sift-transformation, change-flow, change-graph, change-look]}
