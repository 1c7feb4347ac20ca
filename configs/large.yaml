# For memories of thousands to tens of thousands of cases (docs/scaling.md): the paper's three
# strategies as configured by default (without change-flow, which is not yet measured at scale),
# with a sixteenth of the fractal features that name a position kept (consistent sampling). The
# SIFT shortlists need no setting: they start above 2,000 cases in every config. On the bundled
# library's leave-one-out this costs fractal 1.2 points (64.8 -> 63.6 %), which is why it is not
# the default; `vcbr bench --cases 10000 --config configs/large.yaml` measures it at scale.
strategies:
  fractal: {register: dominant, sample: 0.0625}   # sample chosen on a development library (docs/scaling.md)
  sift-matching: {}
  sift-transformation: {}
combine:
  method: selector
  normalise: rank
selector:
  # Per target, P(each strategy's top-1 is right) from image and ranking signals weights the
  # rank-normalised scores. `vcbr evaluate` trains it by nested leave-one-out within each
  # protocol and ignores `model`; retrieval uses `model`, made with
  #   vcbr meta fit cases/tabletop -o configs/models/tabletop-selector.json
  kind: learned
  output: weights       # weights | pick
  power: 4              # weights = P(right) ** power (1 and 4 measured, docs/meta.md)
  model: models/tabletop-selector.json   # relative to this file (trained with the default config)
reuse: {method: sift-similarity}   # the action model into the target's frame (docs/configuration.md)
# Answer "abstained" for a target too far from every case: a strategy finds it novel when its
# best score is below all but alpha / 3 of the library's own nearest-case scores (cbr/novelty.py;
# alpha is a rate set beforehand, not fitted; docs/serve.md measures it)
abstain: {alpha: 0.01}
