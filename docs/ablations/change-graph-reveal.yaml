strategies:
  change-graph: {w_reveal: 0}
combine: {method: weighted, normalise: zscore}
