# The default configuration: the paper's three strategies and their weighted ensemble.
# Every key is documented in docs/configuration.md; parameters left out take their defaults.
strategies:
  fractal: {register: dominant}   # measured choice, docs/fractal.md; the paper: none
  sift-matching: {}
  sift-transformation: {}
combine:
  method: weighted      # single | weighted | rrf | selector
  normalise: rank       # minmax | rank | zscore (weighted only)
  weights: {fractal: 1.0, sift-matching: 1.0, sift-transformation: 1.0}
