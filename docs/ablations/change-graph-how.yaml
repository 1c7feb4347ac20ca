strategies:
  change-graph: {w_how: 1.0}
combine: {method: weighted, normalise: zscore}
