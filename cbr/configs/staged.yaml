# Staged retrieval (MAC/FAC; the pipeline key: docs/configuration.md#pipeline). Fractal, cheap
# against a whole library (an inverted index), shortlists each target's 100 best candidates; the
# two SIFT strategies score those 100 only (an index of just them, per target); reciprocal-rank
# fusion of the three, SIFT matching weighted most, decides. The choices (which strategy
# shortlists, k, rrf over weighted, the weights) were made on a development split,
# participants p1-p6 (configs/protocols/dev-p1-p6.yaml, python -m tests.staged_sweep), not on
# the figures reported in docs/results.md.
strategies:
  fractal: {register: dominant}
  sift-matching: {}
  sift-transformation: {}
pipeline:
  - {name: mac, kind: shortlist, strategy: fractal, k: 100}
  - {name: fac, kind: rerank, input: mac, strategies: [sift-matching, sift-transformation]}
  - name: answer
    kind: combine
    inputs: [mac, fac]
    method: rrf
    rrf_k: 10
    weights: {fractal: 0.5, sift-matching: 1.0, sift-transformation: 0.25}
reuse: {method: sift-similarity}   # the action model into the target's frame (docs/configuration.md)
abstain: {alpha: 0.01}
