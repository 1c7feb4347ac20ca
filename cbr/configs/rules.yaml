# The rules meta-selector: the paper's conclusions (sections 6-7) as thresholds on signals.
# The first rule whose every condition holds gives the weights; see docs/meta.md for the signals.
# Otherwise as configs/default.yaml: the same seven strategies and parameters, z-scored scores,
# the same reuse step and abstention (tests/test_shipped_configs.py checks that it stays so).
# The paper knew three strategies. change-flow (docs/change-flow.md) gets fractal's weight in
# every rule: like fractal it describes the change, not the objects' features, needs no SIFT
# features, and leaves out what enters from the image border (a hand). change-graph
# (docs/change-graph.md) gets change-flow's weight for the same reasons, and change-look, which
# compares what the changed region looks like, sift-matching's; motion (docs/motion.md), which
# reads no picture, change-flow's. Choices made by analogy, not measured.
strategies:
  fractal: {register: dominant}
  sift-matching: {sigma: 2.0, normalise: meanstd}
  sift-transformation: {}
  change-flow: {colour: match, register: direct, border: body}
  change-graph: {}
  change-look: {}
  motion: {}
combine:
  method: selector
  normalise: zscore
selector:
  kind: rules
  output: weights
  rules:
    # "the feature-matching method is sensitive to clutter" / "the Fractal method is also
    # applicable to demonstrations that include some clutter, such as the demonstrator's hand"
    - name: hand-or-clutter-in-view
      when: {border_change: [0.15, null]}
      weights: {fractal: 1.0, change-flow: 1.0, sift-transformation: 0.5, sift-matching: 0.25, change-graph: 1.0, change-look: 0.25, motion: 1.0}
    # "feature transformation is less effective ... few features in the initial or final state,
    # or ... poor correspondence": most initial features collapse onto few final ones
    - name: correspondences-collapse
      when: {collapse: [0.6, null]}
      weights: {fractal: 1.0, change-flow: 1.0, sift-matching: 1.0, sift-transformation: 0.0, change-graph: 1.0, change-look: 1.0, motion: 1.0}
    # "feature matching is best suited ... when enough visual features can be extracted ... and
    # no clutter is present"; with good correspondences, feature transformation helps too
    - name: plentiful-features-good-correspondence
      when: {features_initial: [4.6, null], features_final: [4.6, null], ratio_share: [0.3, null]}
      weights: {sift-matching: 1.0, sift-transformation: 0.5, fractal: 0.25, change-flow: 0.25, change-graph: 0.25, change-look: 1.0, motion: 0.25}
    - name: plentiful-features
      when: {features_initial: [4.6, null], features_final: [4.6, null]}
      weights: {sift-matching: 1.0, fractal: 0.5, change-flow: 0.5, sift-transformation: 0.25, change-graph: 0.5, change-look: 1.0, motion: 0.5}
  # "the Fractal method is most effective ... in which the visual transformation should be
  # emphasised": otherwise
  default: {weights: {fractal: 1.0, change-flow: 1.0, sift-matching: 0.5, sift-transformation: 0.5, change-graph: 1.0, change-look: 0.5, motion: 1.0}}
reuse: {method: sift-similarity}   # the action model into the target's frame (docs/configuration.md)
abstain: {alpha: 0.01, strategies: [fractal, sift-matching, sift-transformation, change-flow, change-graph, change-look]}
