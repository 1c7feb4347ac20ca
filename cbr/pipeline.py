"""Staged retrieval as a graph (MAC/FAC): a cheap strategy shortlists, the others rerank.

A config may declare ``pipeline:``, a list of stages. Each stage is a node of a directed graph
(networkx) whose edges run from the stages it reads (``input``/``inputs``) to it; the source
``library`` stands for every candidate case of a retrieval. Kinds:

- ``shortlist``: ranks its input's candidates by one ``strategy`` and keeps the best ``k``.
- ``rerank``: scores its input's candidates (only those) by each of ``strategies``; ``subset``
  says how (``prepare`` an index of just them, or ``mask`` the whole library's scores).
- ``combine``: fuses the strategy scores its inputs hold (``weighted`` or ``rrf``, as the
  top-level ``combine`` section, cbr/fusion.py); its inputs must hold the same candidates.

The graph must be acyclic, every input must be a stage (or ``library``) and exactly one stage
may be the output (read by no other stage); any other graph is a ``ConfigError`` that names the
stage. Stages run in ``networkx.topological_sort`` order (cbr/staged.py runs them). A case a
shortlist drops ranks below every case it keeps, in the order that shortlist gave it.

Parameters are dataclass fields with their allowed values beside them (``ranged``/``choice``,
cbr/registry.py), checked by ``cbr.registry.build`` and shown in docs/configuration.md.

>>> p = Pipeline.parse([{"name": "mac", "kind": "shortlist", "strategy": "a", "k": 2},
...                     {"name": "fac", "kind": "rerank", "input": "mac", "strategies": ["b"]},
...                     {"name": "out", "kind": "combine", "inputs": ["mac", "fac"]}], ["a", "b"])
>>> p.order, p.output
(['mac', 'fac', 'out'], 'out')
>>> Pipeline.parse([{"name": "x", "kind": "rerank", "input": "y", "strategies": ["a"]}], ["a"])
Traceback (most recent call last):
...
cbr.errors.ConfigError: config: pipeline stage 'x': input 'y' is not a stage; stages: x (or library, every candidate)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, ClassVar, Sequence


from cbr.errors import ConfigError
from cbr.registry import build, choice, ranged

LIBRARY = "library"                      # the source node: every candidate of the retrieval
FUSION_METHODS = ("rrf", "weighted", "single")
NORMALISATIONS = ("rank", "minmax", "zscore")
MAX_STAGES = 64
#: how a stage after a shortlist scores the shortlisted cases: ``prepare`` an index of just those
#: cases per target (cheap for an index that is a concatenation, e.g. of feature descriptors;
#: exact for a decomposable strategy), or ``mask``: score against the whole library's index and
#: keep the shortlist's rows (no comparison saved, no index built: for a strategy whose index is
#: costly to build)
SUBSET_MODES = ("prepare", "mask")


def _said(default: Any, allowed: str) -> Any:
    """A parameter whose allowed values are said in words (the docs' tables show them)."""
    if isinstance(default, (list, dict)):
        return field(default_factory=lambda: type(default)(default), metadata={"allowed": allowed})
    return field(default=default, metadata={"allowed": allowed})


@dataclass(frozen=True)
class ShortlistStage:
    """Keep the ``k`` candidates of ``input`` that ``strategy`` scores highest."""

    kind: ClassVar[str] = "shortlist"
    input: str = _said(LIBRARY, "a stage, or `library`")
    strategy: str = _said("", "a configured strategy (required)")
    k: int = ranged(100, 1, 1_000_000)
    subset: str = choice("prepare", SUBSET_MODES)   # after a shortlist: how its cases are scored

    @property
    def inputs(self) -> tuple[str, ...]:
        return (self.input,)

    @property
    def strategies(self) -> tuple[str, ...]:
        return (self.strategy,)


@dataclass(frozen=True)
class RerankStage:
    """Score the candidates of ``input`` (only those) by each of ``strategies``."""

    kind: ClassVar[str] = "rerank"
    input: str = _said("", "a stage, or `library` (required)")
    strategies: list = _said([], "configured strategies, at least one")
    subset: str = choice("prepare", SUBSET_MODES)   # how the shortlisted cases are scored

    @property
    def inputs(self) -> tuple[str, ...]:
        return (self.input,)


@dataclass(frozen=True)
class CombineStage:
    """Fuse the strategy scores held by ``inputs`` (cbr/fusion.py)."""

    kind: ClassVar[str] = "combine"
    inputs: list = _said([], "stages holding the same candidates (required)")
    method: str = choice("rrf", FUSION_METHODS)
    normalise: str = choice("rank", NORMALISATIONS)
    weights: dict = _said({}, "strategy -> finite number >= 0 (1 when not given)")
    strategy: str = _said("", "for `single`: a strategy the inputs hold (default: the first)")
    rrf_k: float = ranged(10.0, 0.001, 1e6)

    @property
    def strategies(self) -> tuple[str, ...]:
        return ()


KINDS: dict[str, type] = {c.kind: c for c in (ShortlistStage, RerankStage, CombineStage)}
Stage = ShortlistStage | RerankStage | CombineStage


@dataclass(frozen=True)
class Pipeline:
    """Parsed, checked stages: ``stages`` by name (declaration order), ``order`` (topological),
    ``output`` (the one stage no other reads), ``graph`` (networkx.DiGraph, ``library`` included),
    ``held`` (per stage, the strategies whose scores it holds, in config order) and ``scope``
    (per stage, the shortlist whose candidates it holds, or ``library``)."""

    stages: dict[str, Stage]
    order: list[str]
    output: str
    graph: Any = field(repr=False, compare=False)
    held: dict[str, tuple[str, ...]] = field(compare=False)
    scope: dict[str, str] = field(compare=False)

    @property
    def strategies(self) -> list[str]:
        """Every strategy some stage scores by, in execution order."""
        out: list[str] = []
        for name in self.order:
            out += [s for s in self.stages[name].strategies if s not in out]
        return out

    def to_list(self) -> list[dict[str, Any]]:
        """The stages as a config's ``pipeline:`` list (every parameter, defaults included)."""
        out = []
        for name, stage in self.stages.items():
            doc: dict[str, Any] = {"name": name, "kind": stage.kind}
            for f in dataclasses.fields(stage):
                value = getattr(stage, f.name)
                doc[f.name] = list(value) if isinstance(value, (list, tuple)) else \
                    dict(value) if isinstance(value, dict) else value
            out.append(doc)
        return out

    @classmethod
    def parse(cls, doc: Any, strategies: Sequence[str], where: str = "config") -> "Pipeline":
        """Check ``doc`` (a config's ``pipeline:`` list) against the configured ``strategies``."""
        where = f"{where}: pipeline"
        if not isinstance(doc, list) or not doc:
            raise ConfigError(f"{where} must be a list of stages, each a mapping with name and kind")
        if len(doc) > MAX_STAGES:
            raise ConfigError(f"{where} has {len(doc)} stages; {MAX_STAGES} at most")
        stages: dict[str, Stage] = {}
        for i, item in enumerate(doc):
            if not isinstance(item, dict):
                raise ConfigError(f"{where}[{i}] must be a mapping with name and kind")
            name = item.get("name")
            if not isinstance(name, str) or not name:
                raise ConfigError(f"{where}[{i}]: every stage needs a 'name' (a non-empty string)")
            here = f"{where} stage {name!r}"
            if name == LIBRARY:
                raise ConfigError(f"{here}: {LIBRARY!r} is the source of every candidate, not a "
                                  "stage name")
            if name in stages:
                raise ConfigError(f"{here}: two stages have this name")
            kind = item.get("kind")
            if not isinstance(kind, str) or kind not in KINDS:
                raise ConfigError(f"{here}: kind {kind!r} is unknown; valid: {', '.join(KINDS)}")
            params = {k: v for k, v in item.items() if k not in ("name", "kind")}
            stages[name] = build(KINDS[kind], params, here)
        for name, stage in stages.items():
            _check_stage(f"{where} stage {name!r}", stage, stages, strategies)
        import networkx as nx      # here: importing it costs every command 0.2 s

        graph = nx.DiGraph()
        graph.add_node(LIBRARY)
        for name, stage in stages.items():
            graph.add_node(name)
            for source in stage.inputs:
                graph.add_edge(source, name)
        if not nx.is_directed_acyclic_graph(graph):
            cycle = [u for u, _ in nx.find_cycle(graph)]
            raise ConfigError(f"{where} stage {cycle[0]!r}: its inputs form a cycle "
                              f"({' -> '.join(cycle + cycle[:1])}); a stage can only read stages "
                              "that run before it")
        outputs = [n for n in stages if graph.out_degree(n) == 0]
        if len(outputs) != 1:
            raise ConfigError(f"{where}: stages {', '.join(map(repr, outputs))} are all outputs "
                              "(no stage reads them); exactly one stage may be the output")
        order = [n for n in nx.topological_sort(graph) if n != LIBRARY]
        held: dict[str, tuple[str, ...]] = {}
        scope: dict[str, str] = {}
        rank = {s: i for i, s in enumerate(strategies)}
        for name in order:
            stage = stages[name]
            here = f"{where} stage {name!r}"
            inherited = [s for src in stage.inputs for s in held.get(src, ())]
            held[name] = tuple(sorted(set(inherited) | set(stage.strategies), key=rank.__getitem__))
            scopes = {scope.get(src, LIBRARY) for src in stage.inputs}
            if isinstance(stage, ShortlistStage):
                scope[name] = name
                continue
            if len(scopes) > 1:
                raise ConfigError(f"{here}: its inputs hold different candidates (those of "
                                  f"{', '.join(sorted(scopes))}); combine stages that follow the "
                                  "same shortlist")
            scope[name] = scopes.pop()
            if isinstance(stage, CombineStage):
                _check_combine(here, stage, held[name])
        out = stages[outputs[0]]
        if isinstance(out, RerankStage) and len(out.strategies) > 1:
            raise ConfigError(f"{where} stage {outputs[0]!r}: the output reranks by "
                              f"{len(out.strategies)} strategies, which gives no one order; end "
                              "with a combine stage")
        return cls(stages, order, outputs[0], graph, held, scope)


def _check_stage(here: str, stage: Stage, stages: dict[str, Stage], strategies: Sequence[str]) -> None:
    inputs = list(stage.inputs)
    if not inputs or not all(isinstance(s, str) and s for s in inputs):
        raise ConfigError(f"{here}: needs {'input' if stage.kind != 'combine' else 'inputs'} "
                          "(the name of a stage, or library)")
    if len(set(inputs)) != len(inputs):
        raise ConfigError(f"{here}: an input is named twice")
    for source in inputs:
        if source != LIBRARY and source not in stages:
            raise ConfigError(f"{here}: input {source!r} is not a stage; stages: "
                              f"{', '.join(stages)} (or {LIBRARY}, every candidate)")
    if isinstance(stage, CombineStage) and LIBRARY in inputs:
        raise ConfigError(f"{here}: a combine stage reads scores; {LIBRARY} has none")
    if isinstance(stage, RerankStage) and not stage.strategies:
        raise ConfigError(f"{here}: 'strategies' must list at least one strategy")
    if isinstance(stage, ShortlistStage) and not stage.strategy:
        raise ConfigError(f"{here}: 'strategy' must name the strategy that shortlists")
    names = list(stage.strategies)
    for s in names:
        if not isinstance(s, str) or s not in strategies:
            raise ConfigError(f"{here}: strategy {s!r} is not configured; configured: "
                              f"{', '.join(strategies)}")
    if len(set(names)) != len(names):
        raise ConfigError(f"{here}: a strategy is named twice")
    if isinstance(stage, CombineStage) and not isinstance(stage.weights, dict):
        raise ConfigError(f"{here}: weights must map strategy names to numbers")


def _check_combine(here: str, stage: CombineStage, held: tuple[str, ...]) -> None:
    if not held:
        raise ConfigError(f"{here}: its inputs hold no strategy scores")
    for key, w in stage.weights.items():
        if key not in held:
            raise ConfigError(f"{here}: weights: {key!r} is not scored by its inputs; they hold "
                              f"{', '.join(held)}")
        if isinstance(w, bool) or not isinstance(w, (int, float)) or not w >= 0 or w == float("inf"):
            raise ConfigError(f"{here}: weights.{key} must be a finite number >= 0, not {w!r}")
    if stage.method != "single" and len(stage.weights) == len(held) and \
            not any(stage.weights.values()):
        raise ConfigError(f"{here}: weights are all 0: every candidate would tie")
    if stage.method == "single" and stage.strategy and stage.strategy not in held:
        raise ConfigError(f"{here}: strategy {stage.strategy!r} is not scored by its inputs; they "
                          f"hold {', '.join(held)}")
