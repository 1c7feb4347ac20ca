# The three strategies with equal weights on rank-normalised scores: the baseline ensemble.
strategies:
  fractal: {register: dominant}
  sift-matching: {}
  sift-transformation: {}
combine:
  method: weighted
  normalise: rank
  weights: {fractal: 1.0, sift-matching: 1.0, sift-transformation: 1.0}
reuse: {method: sift-similarity}   # the action model into the target's frame (docs/configuration.md)
