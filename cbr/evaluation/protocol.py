"""Evaluation protocols as data (configs/protocols/*.yaml): which cases are targets, which form
each target's library.

A protocol says which label field counts as correct, which cases are targets and which cases
form each target's library: cases matching ``library.where``, never the target itself, sharing
the target's value of every ``same`` field and differing on every ``differ`` field. A protocol
may carry a published result (``paper_results``) to print beside ours, and a ``camera``
(cbr/evaluation/camera.py): then each target is seen through that camera while its library stays
clean (the target's own original is never a candidate, as the target itself never is).

>>> Protocol.from_dict({"name": "loo"}).label_field
'label'
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from cbr.case import Case
from cbr.config import read_yaml, shipped
from cbr.errors import ConfigError
from cbr.evaluation.camera import Camera

DEFAULT_PROTOCOLS = ("loo", "aggregate", "individual", "analogical")


@dataclass(frozen=True)
class Protocol:
    """Which cases are targets and which form each target's library."""

    name: str
    label_field: str = "label"
    targets_where: dict[str, Any] = field(default_factory=dict)
    library_where: dict[str, Any] = field(default_factory=dict)
    same: tuple[str, ...] = ()
    differ: tuple[str, ...] = ()
    description: str = ""
    paper_targets: int | None = None
    #: a published result to print beside ours: strategy -> top-1 accuracy in percent
    paper_results: dict[str, float] = field(default_factory=dict)
    #: targets seen through another camera (None: as recorded)
    camera: Camera | None = None

    @classmethod
    def load(cls, path: str | Path) -> "Protocol":
        path = Path(path)
        builtin = shipped("protocols", f"{path}.yaml")
        if not path.is_file() and builtin.is_file():
            path = builtin
        if not path.is_file():
            names = sorted(p.stem for p in shipped("protocols").glob("*.yaml"))
            raise ConfigError(f"protocol not found: {path} (built-in: {', '.join(names)})")
        return cls.from_dict(read_yaml(path, "protocol"), str(path))

    @classmethod
    def from_dict(cls, doc: Any, source: str = "<protocol>") -> "Protocol":
        if not isinstance(doc, dict):
            raise ConfigError(f"{source}: a protocol must be a mapping")
        valid = {"name", "description", "label_field", "targets", "library", "paper_targets",
                 "paper_results", "camera"}
        unknown = set(doc) - valid
        if unknown:
            raise ConfigError(f"{source}: unknown key(s) {sorted(unknown)}; valid: {', '.join(sorted(valid))}")
        targets = doc.get("targets") or {}
        library = doc.get("library") or {}
        for where, part, keys in (("targets", targets, {"where"}),
                                  ("library", library, {"where", "same", "differ"})):
            if not isinstance(part, dict):
                raise ConfigError(f"{source}: '{where}' must be a mapping")
            bad = set(part) - keys
            if bad:
                raise ConfigError(f"{source}: {where}: unknown key(s) {sorted(bad)}; valid: {', '.join(sorted(keys))}")
            if not isinstance(part.get("where", {}), dict):
                raise ConfigError(f"{source}: {where}.where must map fields to a value or a list")
        for key in ("same", "differ"):
            if not isinstance(library.get(key, []), list):
                raise ConfigError(f"{source}: library.{key} must be a list of field names")
        return cls(name=str(doc.get("name") or Path(source).stem),
                   label_field=str(doc.get("label_field", "label")),
                   targets_where=dict(targets.get("where") or {}),
                   library_where=dict(library.get("where") or {}),
                   same=tuple(library.get("same") or ()), differ=tuple(library.get("differ") or ()),
                   description=str(doc.get("description", "")).strip(),
                   paper_targets=doc.get("paper_targets"),
                   paper_results=_paper_results(doc.get("paper_results"), source),
                   camera=Camera.from_dict(doc["camera"], source) if doc.get("camera") is not None
                   and doc.get("camera") is not False else None)

    def through(self, camera: Camera | None) -> "Protocol":
        """This protocol with its targets seen through ``camera`` (None: clean), renamed
        ``name+camera:<kinds>``; published results dropped (they were not measured so)."""
        if camera is None:
            return replace(self, camera=None)
        base = self.name.split("+camera")[0]
        return replace(self, name=f"{base}+camera:{camera.tag}", camera=camera, paper_results={})

    def to_dict(self) -> dict[str, Any]:
        out = {"name": self.name, "label_field": self.label_field,
               "targets": {"where": self.targets_where},
               "library": {"where": self.library_where, "same": list(self.same),
                           "differ": list(self.differ)}}
        if self.camera is not None:
            out["camera"] = self.camera.to_dict()
        return out

    def target_indices(self, cases: Sequence[Case]) -> np.ndarray:
        return np.nonzero(_where(cases, self.targets_where))[0]

    def candidate_mask(self, cases: Sequence[Case], targets: np.ndarray) -> np.ndarray:
        """(len(targets), len(cases)) bool: which cases form each target's library."""
        mask = np.repeat(_where(cases, self.library_where)[None, :], len(targets), axis=0)
        mask[np.arange(len(targets)), targets] = False
        for name in self.same + self.differ:
            codes, present = _codes(cases, name)
            eq = codes[targets][:, None] == codes[None, :]
            both = present[targets][:, None] & present[None, :]
            mask &= (eq & both) if name in self.same else (~eq & both)
        return mask


def value(case: Case, name: str) -> Any:
    v = case.attribute(name)
    return tuple(v) if isinstance(v, list) else v


def _codes(cases: Sequence[Case], name: str) -> tuple[np.ndarray, np.ndarray]:
    values = [value(c, name) for c in cases]
    lookup: dict[Any, int] = {}
    codes = np.array([lookup.setdefault(repr(v), len(lookup)) for v in values])
    return codes, np.array([v is not None for v in values])


def _where(cases: Sequence[Case], where: Mapping[str, Any]) -> np.ndarray:
    keep = np.ones(len(cases), bool)
    for name, allowed in where.items():
        allowed_list = allowed if isinstance(allowed, list) else [allowed]
        ok = []
        for c in cases:
            v = value(c, name)
            items = v if isinstance(v, tuple) else (v,)
            ok.append(any(item in allowed_list or str(item) in map(str, allowed_list)
                          for item in items if item is not None))
        keep &= np.array(ok, bool)
    return keep


def _paper_results(doc: Any, source: str) -> dict[str, float]:
    if doc is None:
        return {}
    if not isinstance(doc, dict) or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                            for v in doc.values()):
        raise ConfigError(f"{source}: paper_results must map strategy names to percentages")
    return {str(k): float(v) for k, v in doc.items()}

