"""The visual retrieval strategies of visual-cbr, one module each, and what they share.

One job: turn a demonstration's two images into a representation and score representations
against each other. Each strategy is a dataclass whose fields are its parameters and which
implements ``cbr.protocols.Strategy`` (``encode``, ``layout``, ``prepare``, ``similarity``,
``diagnose``, ``explain``); each is registered in pyproject.toml under the entry-point group
``visual_cbr.strategies``:

- ``fractal``: McGreggor & Goel's fractal transformation codes and Tversky similarity
  (paper section 4.1; strategies/fractal.py).
- ``sift-matching``: count of SIFT features shared with the case (section 4.2).
- ``sift-transformation``: SIFT feature displacements S_i -> S_f compared over 7 blur levels
  (section 4.3).

Shared: the SIFT layer (sift.py), the explanation drawing functions (figures.py), and the reuse
step built on the SIFT layer (reuse.py, ``visual_cbr.reusers``: ``sift-similarity``).
"""
