"""An evaluation as ``vcbr evaluate`` runs it, callable from Python too: which strategies, which
protocols (built-in names or files, or one built from fields), the targets seen through cameras,
then the run (score matrices once, every protocol, configs compared).

Bad input raises ``InputError`` (``ConfigError`` for a bad protocol or camera) before any work;
the messages name the ``vcbr evaluate`` flags, each the parameter of the same name here.

>>> from cbr.evaluation.suite import choose_protocols, choose_strategies, run_suite   # doctest: +SKIP
>>> names = choose_strategies(memory)                                                 # doctest: +SKIP
>>> protocols = choose_protocols(memory, ["loo"], cameras=["clean", "defocus"])       # doctest: +SKIP
>>> results = run_suite(memory, protocols, names)                                     # doctest: +SKIP
"""

from __future__ import annotations

import sys

from typing import Mapping, Sequence

from cbr.errors import InputError
from cbr.evaluation.camera import DEFAULT_KINDS, Camera
from cbr.evaluation.metrics import ProtocolResult
from cbr.evaluation.protocol import DEFAULT_PROTOCOLS, Protocol
from cbr.evaluation.runner import compare_combinations, evaluate_memory, score_matrices


def choose_strategies(memory, strategies: Sequence[str] | None = None) -> list[str]:
    """``strategies`` (each must be configured), or every strategy of the memory's config."""
    names = list(strategies or memory.strategies)
    for n in names:
        if n not in memory.strategies:
            raise InputError(f"--strategy {n!r} is not in the config; configured: "
                             f"{', '.join(memory.strategies)}")
    return names


def choose_protocols(memory, protocols: Sequence[str] | None = None, *,
                     label_field: str | None = None, same: Sequence[str] = (),
                     differ: Sequence[str] = (), cameras: Sequence[str] | None = None,
                     camera_strength: float = 1.0, camera_seed: int = 2026) -> list[Protocol]:
    """The protocols to evaluate ``memory`` under.

    ``protocols``: built-in names or YAML files (default ``DEFAULT_PROTOCOLS``); or, instead,
    one protocol named ``custom`` built from ``label_field`` (the field that counts as correct,
    default ``label``), ``same`` and ``differ`` (fields a candidate must share / differ on), each
    of which some case must have. ``cameras`` (None: none) sees each protocol's targets through
    another camera, see ``through_cameras``.
    """
    if not memory.cases:
        raise InputError(f"the library {memory.name} is empty: nothing to evaluate")
    if label_field or same or differ:
        if protocols:
            raise InputError("give either --protocol or --label-field/--same/--differ, not both")
        for field in [label_field or "label", *same, *differ]:
            if all(c.attribute(field) is None for c in memory.cases):
                raise InputError(f"no case of {memory.name} has the field {field!r}")
        chosen = [Protocol("custom", label_field=label_field or "label",
                           same=tuple(same), differ=tuple(differ))]
    else:
        chosen = [Protocol.load(p) for p in (protocols or DEFAULT_PROTOCOLS)]
    if cameras is not None:
        chosen = through_cameras(chosen, cameras, camera_strength, camera_seed)
    return chosen


def through_cameras(protocols: Sequence[Protocol], values: Sequence[str], strength: float = 1.0,
                    seed: int = 2026) -> list[Protocol]:
    """Each protocol once per value: ``all`` (the default kinds; no values: ``all``), ``clean``
    (no camera) or kinds joined by '+'; a protocol's own camera keeps its states.

    >>> [p.name for p in through_cameras([Protocol("loo")], ["clean", "defocus", "all"])]
    ['loo', 'loo+camera:defocus', 'loo+camera:all']
    """
    out = []
    for protocol in protocols:
        for v in values or ["all"]:
            if v == "clean":
                out.append(protocol.through(None) if protocol.camera else protocol)
                continue
            kinds = DEFAULT_KINDS if v == "all" else tuple(v.split("+"))
            base = protocol.camera or Camera()
            out.append(protocol.through(Camera(kinds, strength, seed, base.states)))
    return out


def run_suite(memory, protocols: Sequence[Protocol], strategies: Sequence[str], *,
              ensemble: bool = True, compare: Mapping[str, object] | None = None
              ) -> list[ProtocolResult]:
    """Evaluate ``strategies`` (and, with ``ensemble``, the config's combination) of ``memory``
    under ``protocols``: every case encoded, one score matrix per strategy timed for the cost
    table (unless the config runs a pipeline), then each memory of ``compare`` (the same library
    opened with another config) added as a column named by its key."""
    names = list(strategies)
    say = _phases(memory, 3 if not compare else 4)
    say(f"encoding {len(memory.cases)} demonstrations under {len(names)} strategies (cached: "
        "the first run only)")
    memory.encode_all(names)
    timings: dict = {}
    say("comparing every demonstration with every other, per strategy")
    matrices = None if memory.config.pipeline is not None else score_matrices(memory, names, timings)
    say(f"{len(protocols)} protocol(s), the selector trained nested within each")
    results = evaluate_memory(memory, protocols, names, ensemble=ensemble,
                              matrices=matrices, timings=timings)
    if compare:
        say(f"{len(compare)} other config(s) compared")
        compare_combinations(memory, results, compare, names, matrices, timings)
    return results


def _phases(memory, total: int):
    """A function printing "evaluate 2/3: <what>" on stderr (unless the memory is quiet)."""
    step = [0]

    def say(what: str) -> None:
        step[0] += 1
        if memory.show_progress:
            print(f"evaluate {step[0]}/{total}: {what}", file=sys.stderr, flush=True)
    return say
