"""The generic case-based reasoning core of visual-cbr.

One job: hold skill demonstrations as cases and run the CBR cycle over them (retain, retrieve,
reuse, revise) with whatever visual strategies a configuration names. It owns the case model,
case libraries on disk, the SQLite store, configuration, score fusion, evaluation and the
``vcbr`` command line; it knows nothing of how any strategy sees an image.

Example::

    from cbr import CaseMemory, Demonstration
    memory = CaseMemory.open("cases/tabletop")
    retrieval = memory.retrieve(Demonstration.from_paths("si.jpg", "sf.jpg"), k=3)
    print(retrieval.best.case.label, retrieval.best.score)
"""

from cbr.case import Case, Demonstration, ImageSource, VCBRError
from cbr.config import Config
from cbr.memory import CaseMemory, Candidate, Retrieval

__all__ = [
    "Case",
    "Candidate",
    "CaseMemory",
    "Config",
    "Demonstration",
    "ImageSource",
    "Retrieval",
    "VCBRError",
]
