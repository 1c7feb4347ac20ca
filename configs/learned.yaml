# The learned meta-selector: per target, the probability that each strategy's top-1 is right,
# predicted from the target's signals, weights the rank-normalised scores (docs/meta.md).
# `vcbr evaluate` trains it by nested leave-one-out and ignores `model`; retrieval uses `model`,
# made with: vcbr meta fit cases/tabletop -o configs/models/tabletop-selector.json
strategies:
  fractal: {register: dominant}   # measured choice, docs/fractal.md; the paper: none
  sift-matching: {}
  sift-transformation: {}
combine:
  method: selector
  normalise: rank
selector:
  kind: learned
  output: weights       # weights | pick
  power: 4              # weights = P(right) ** power; measured best of 1, 4 (docs/meta.md)
  model: models/tabletop-selector.json   # relative to this file
