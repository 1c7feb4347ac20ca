"""The meta-selector: pick or weight the retrieval strategy that fits each demonstration.

One job: from signals measured on a target demonstration (feature count, correspondence quality,
clutter, magnitude of change) decide how much each strategy's opinion counts. The paper ends by
finding that each strategy wins under different conditions (sections 6-7); ``rules`` encodes its
conclusions as thresholds, ``learned`` fits a scikit-learn model to leave-one-out outcomes.
"""
