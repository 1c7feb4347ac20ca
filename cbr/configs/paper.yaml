# The paper's methods as its text describes them, for reproducing Table 1: no registration,
# the paper's six transforms, brute-force (cross-checked) matching with raw counts, and the
# feature-transformation pseudo-code's smallest-distance-at-any-level rule.
strategies:
  fractal: {register: none, transforms: paper}
  sift-matching: {matcher: paper, score: count}
  sift-transformation: {matcher: paper, combine_levels: min}
combine:
  method: weighted
  normalise: rank
reuse: {method: sift-similarity}   # the action model into the target's frame (docs/configuration.md)
