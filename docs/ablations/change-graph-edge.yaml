strategies:
  change-graph: {w_edge: 0}
combine: {method: weighted, normalise: zscore}
