"""The generic case-based reasoning core of visual-cbr.

One job: hold skill demonstrations as cases and run the CBR cycle over them (retain, retrieve,
reuse, revise) with whatever plugins a configuration names. The flat modules here are the core:
the case model (case), libraries on disk (library), the representation cache (store), the
feedback log (feedback), retained-case persistence (retained), configuration (config), plugin
interfaces and their registry (protocols, registry), score fusion (fusion), per-strategy indexes
(segments), the memory (memory) and errors (errors). They know no dataset, label or strategy by
name. Above them, in sub-packages: strategies/ (the plugins), meta/ (the meta-selector), configs/
(shipped configs, package data), evaluation/, visualisation/, datasets/, bench/, service/, cli/.

Example::

    from cbr import CaseMemory, Demonstration
    memory = CaseMemory.open("my-library")
    retrieval = memory.retrieve(Demonstration.from_paths("si.jpg", "sf.jpg"), k=3)
    print(retrieval.best.case.label, retrieval.best.score)
"""

from importlib.metadata import PackageNotFoundError, version

from cbr.case import Case, Demonstration, ImageSource
from cbr.config import Config
from cbr.errors import ConfigError, InputError, StoreError, VCBRError
from cbr.memory import CaseMemory
from cbr.retrieval import Candidate, Retrieval
from cbr.protocols import Reuse

try:
    __version__ = version("visual-cbr")
except PackageNotFoundError:  # pragma: no cover - a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "Case",
    "Candidate",
    "CaseMemory",
    "Config",
    "ConfigError",
    "Demonstration",
    "ImageSource",
    "InputError",
    "Retrieval",
    "Reuse",
    "StoreError",
    "VCBRError",
    "__version__",
]
