strategies:
  change-graph: {w_extent: 0}
combine: {method: weighted, normalise: zscore}
