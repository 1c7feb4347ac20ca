"""Abstention in a leave-one-out evaluation, judged as ``CaseMemory.retrieve`` judges it.

One job: for each target of a protocol, whether the memory would have answered it. The verdict
is cbr/novelty.py's, with the target's best score per voting strategy over the protocol's
candidates, and a calibration made from the score matrices themselves: every other case's best
score against the rest of the library, the target left out of it too (its top two scores per
row give that in one pass). So `vcbr evaluate` reports what `vcbr retrieve` delivers: the share
of targets answered (``coverage``) and the accuracy on them beside the top-1 over all.

The calibration is over the whole library less the target, not over the protocol's candidates
only (a protocol that hides a target's own task from it would otherwise need a calibration per
target); a protocol that narrows the candidates therefore abstains at least as often as
retrieval from a library of just those candidates would.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from cbr.novelty import AbstainSpec, judge


class LeaveOneOutAbstention:
    """Per target, the verdict of a memory that holds every case but the target."""

    def __init__(self, spec: AbstainSpec, matrices: Mapping[str, np.ndarray], names: Sequence[str]):
        self.spec = spec
        self.voters = [n for n in (spec.strategies or names) if n in matrices]
        self._top: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        for n in self.voters:
            s = np.array(matrices[n], dtype=np.float64, copy=True)
            np.fill_diagonal(s, -np.inf)                 # a case is not its own nearest case
            if s.shape[1] < 3:
                continue
            two = np.argpartition(-s, 1, axis=1)[:, :2]
            first = np.take_along_axis(s, two, axis=1)
            swap = first[:, 1] > first[:, 0]
            two[swap] = two[swap][:, ::-1]
            vals = np.take_along_axis(s, two, axis=1)
            self._top[n] = (two[:, 0], vals[:, 0], vals[:, 1])
        self._matrices = matrices

    def verdict(self, target: int, candidates: np.ndarray):
        """The verdict (cbr.novelty.Verdict) for ``target`` scored against ``candidates``."""
        best, cal = {}, {}
        for n in self.voters:
            if n not in self._top or not len(candidates):
                continue
            arg, v1, v2 = self._top[n]
            nearest = np.where(arg == target, v2, v1)    # the target left out as a neighbour
            cal[n] = np.delete(nearest, target)           # and as a calibration case
            best[n] = float(np.max(np.asarray(self._matrices[n])[target, candidates]))
        return judge(best, cal, self.spec) if best else None
