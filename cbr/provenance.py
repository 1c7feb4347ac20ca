"""Provenance: what made a result, recorded with it.

One job: the versions a figure depends on (visual-cbr, OpenCV, NumPy, Python) and a digest of
the configuration, as one mapping that every JSON output of the command line and the service
carries under ``"provenance"``. OpenCV's SIFT and resampling change between releases, so two
tables agree only when their provenances do (constraints.txt pins the published ones).

>>> sorted(provenance())
['config_digest', 'numpy', 'opencv', 'python', 'visual_cbr']
>>> provenance()["config_digest"] is None
True
"""

from __future__ import annotations

import hashlib
import json
import platform
from typing import Any


def config_digest(config: Any) -> str:
    """SHA-256 (first 16 hex digits) of a config's canonical form: equal configs, equal digests,
    whatever the file's comments, key order or spelled-out defaults."""
    doc = config.to_dict() if hasattr(config, "to_dict") else config
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def provenance(config: Any = None) -> dict[str, Any]:
    """The versions of what computes a result, and ``config``'s digest (None without one)."""
    from importlib.metadata import PackageNotFoundError, version

    import cv2
    import numpy as np

    try:
        ours = version("visual-cbr")
    except PackageNotFoundError:  # pragma: no cover - a source tree that was never installed
        ours = "0+unknown"
    return {"visual_cbr": ours, "opencv": cv2.__version__, "numpy": np.__version__,
            "python": platform.python_version(),
            "config_digest": None if config is None else config_digest(config)}
