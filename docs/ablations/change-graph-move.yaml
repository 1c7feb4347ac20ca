strategies:
  change-graph: {w_move: 0}
combine: {method: weighted, normalise: zscore}
