# The learned meta-selector in pick mode: per target, the strategy most likely to be right
# decides alone (docs/meta.md). Otherwise as configs/default.yaml: the same seven strategies and
# parameters, z-scored scores, the same model (fitted for those seven strategies), the same reuse
# step and abstention (tests/test_shipped_configs.py checks that it stays so).
strategies:
  fractal: {register: dominant}
  sift-matching: {sigma: 2.0, normalise: meanstd}
  sift-transformation: {}
  change-flow: {colour: match, register: direct, border: body}
  change-graph: {}
  change-look: {}
  motion: {}
combine:
  method: selector
  normalise: zscore
selector:
  kind: learned
  output: pick          # weights (configs/default.yaml) | pick
  power: 4              # as the default; with pick only the order of P(right) counts
  model: [models/robot-sim-dev-selector.json, models/tabletop-dev-selector.json]   # relative to this file
reuse: {method: sift-similarity}   # the action model into the target's frame (docs/configuration.md)
abstain: {alpha: 0.01, strategies: [fractal, sift-matching, sift-transformation, change-flow, change-graph, change-look]}
