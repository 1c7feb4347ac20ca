strategies:
  change-graph: {w_turn: 0}
combine: {method: weighted, normalise: zscore}
