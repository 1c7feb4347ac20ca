strategies:
  change-graph: {body: keep}
combine: {method: weighted, normalise: zscore}
