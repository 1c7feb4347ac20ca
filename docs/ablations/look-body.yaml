strategies:
  change-look: {body: keep}
combine: {method: weighted, normalise: zscore}
