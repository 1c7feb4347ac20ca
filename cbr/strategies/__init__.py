"""The visual retrieval strategies of visual-cbr, one plugin module (or package) each, and what
they share.

One job: turn a demonstration's two images into a representation and score representations
against each other. Each strategy is a dataclass whose fields are its parameters and which
implements ``cbr.protocols.Strategy`` (``encode``, ``layout``, ``prepare``, ``similarity``,
``diagnose``, ``explain``); each is registered in pyproject.toml under the entry-point group
``visual_cbr.strategies``, where the built-in ones are listed: ``fractal`` (fractal/),
``sift-matching`` (sift_matching.py), ``sift-transformation`` (sift_transformation.py),
``change-flow`` (change_flow.py), ``change-graph`` (change_graph/), ``change-look``
(change_look.py) and ``motion`` (motion.py: the action model, not the images); tests/test_docs.py keeps this list whole. The reuse
step (reuse.py) is registered the same way under ``visual_cbr.reusers``.

The plugins never import each other (an import-linter contract, pyproject.toml); what they share
is in the shared modules: the SIFT layer (sift.py), camera registration (registration.py), the
change between the states and the demonstrator's body (change.py), photometric normalisation
(photometric.py) and the explanation drawing (figures.py).
"""
