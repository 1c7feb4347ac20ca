# The learned meta-selector in pick mode: per target, the strategy most likely to be right
# decides alone (docs/meta.md). Otherwise as configs/default.yaml.
strategies:
  fractal: {register: dominant}
  sift-matching: {}
  sift-transformation: {}
combine:
  method: selector
  normalise: rank
selector:
  kind: learned
  output: pick
  model: models/tabletop-selector.json
reuse: {method: sift-similarity}   # the action model into the target's frame (docs/configuration.md)
