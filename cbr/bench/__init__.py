"""``vcbr bench``: speed figures measured as ratios and medians in one run, checked against the
targets in configs/bench.yaml."""
