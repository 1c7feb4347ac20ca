# The default config's strategies with equal weights on rank-normalised scores: the baseline
# ensemble (the same strategies and parameters, so `vcbr evaluate --compare` can set it beside it).
strategies:
  fractal: {register: dominant}
  sift-matching: {sigma: 2.0, normalise: meanstd}
  sift-transformation: {}
  change-flow: {colour: match, register: direct, border: body}
  change-graph: {}
  change-look: {}
  motion: {}
combine:
  method: weighted
  normalise: rank
  weights: {fractal: 1.0, sift-matching: 1.0, sift-transformation: 1.0, change-flow: 1.0,
            change-graph: 1.0, change-look: 1.0, motion: 1.0}
reuse: {method: sift-similarity}   # the action model into the target's frame (docs/configuration.md)
