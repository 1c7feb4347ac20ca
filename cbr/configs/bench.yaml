# The speed targets `vcbr bench` checks (docs/performance.md): each is printed with whether it was
# met, and `vcbr bench --check` exits 1 when one is missed. Measured as ratios or medians in one
# run, since the machines are shared.
encode:
  strategy: fractal     # encode one demonstration with this strategy's defaults ...
  max_ratio: 3.0        # ... in at most this many times OpenCV SIFT detectAndCompute on both images
query_ms:               # one target against --cases encoded cases (up to 10,000), median over targets
  fractal: 100
  sift-matching: 100
  sift-transformation: 100
  change-flow: 100
  change-graph: 100
  change-look: 100
  motion: 100
rss_mb: 2048            # peak resident memory of the process holding every index of --cases cases
