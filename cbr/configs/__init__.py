"""The configuration data shipped with visual-cbr, read through ``importlib.resources``.

``default.yaml`` and the ensembles (``paper``, ``equal``, ``rules``, ``learned-pick``), the
evaluation protocols in ``protocols/``, the bench targets in ``bench.yaml`` and the learned
selector's model in ``models/``. No code: ``cbr.config.shipped("default.yaml")`` finds a file.
"""
