"""The plugin interfaces of the CBR cycle, each a typed Protocol, and what they exchange.

- ``Encoder``: anything whose output is cached by image content (a strategy; the meta-selector's
  signal extractor): ``encode`` a demonstration into a *representation*, a mapping of names to
  numpy arrays stored without pickle, whose ``layout`` the encoder declares.
- ``Strategy``: an encoder that also scores one target representation against many cases
  (``prepare`` builds an index once, ``similarity`` answers per target), explains itself
  (``diagnose``, ``explain``) and says whether scores over parts of a library may be
  concatenated (``decomposable``). Its prepared index is saved beside the cache
  (cbr/segments.py): by the optional hooks ``save_prepared``/``load_prepared``
  (``PersistentPrepared``), or else generically, instantiating only the dataclasses it lists in
  ``prepared_types`` (``TypedPrepared``).
- Optional hooks, each its own runtime-checkable Protocol: ``PersistentPrepared``,
  ``TypedPrepared``, ``VariantIndexed`` (``index_variant``: an index that changes kind with the
  number of cases), ``SegmentPrepared`` (``prepare_like``: cases indexed as a segment beside a
  larger index of another variant, scored consistently with it) and ``MemoryEstimated`` (``memory_estimate``: any plugin whose parameters
  decide its memory use). The core reads them only through ``isinstance`` on these Protocols or
  the helpers ``index_variant``, ``prepared_types`` and ``memory_estimate`` below, which give
  the default when a plugin lacks the hook.
- ``Selector`` (and the ``SelectorFactory`` a config names): per-target strategy weights.
- ``Reuser``: the reuse step, a retrieved case's action model brought into the target's frame.

The core calls the hooks declared here and nothing else; ``StrategyBase`` gives the optional
ones their defaults. ``cbr.testing.check_strategy`` checks a strategy against this contract.
See docs/architecture.md for how a plugin is registered.

>>> layout = {"shift": Field("float64", (1,))}
>>> check_layout({"shift": np.zeros(1)}, layout) is None
True
>>> check_layout({"shift": np.zeros(2)}, layout)
"field 'shift' has shape (2,), the layout says (1,)"
>>> class Plain:                       # no optional hook: the helpers give the defaults
...     pass
>>> index_variant(Plain(), 10), prepared_types(Plain()), memory_estimate(Plain())
('', (), None)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Callable, ClassVar, Mapping, Protocol, Sequence, runtime_checkable

import numpy as np

from cbr.case import Case, Demonstration

Representation = dict[str, np.ndarray]


@dataclass(frozen=True)
class Field:
    """The layout of one representation array: its dtype and shape (``None``: any length)."""

    dtype: str
    shape: tuple[int | None, ...]

    def problem(self, name: str, arr: np.ndarray) -> str | None:
        if arr.dtype != np.dtype(self.dtype):
            return f"field {name!r} has dtype {arr.dtype}, the layout says {self.dtype}"
        if arr.ndim != len(self.shape) or any(w is not None and w != n
                                              for w, n in zip(self.shape, arr.shape)):
            return f"field {name!r} has shape {arr.shape}, the layout says {self.shape}"
        return None


Layout = Mapping[str, Field]


def check_layout(rep: Mapping[str, np.ndarray], layout: Layout) -> str | None:
    """Why ``rep`` does not have ``layout`` (missing, extra or misshapen fields), or None."""
    missing = sorted(set(layout) - set(rep))
    if missing:
        return f"field {missing[0]!r} is missing"
    extra = sorted(set(rep) - set(layout))
    if extra:
        return f"field {extra[0]!r} is not in the layout"
    for name, spec in layout.items():
        problem = spec.problem(name, np.asarray(rep[name]))
        if problem:
            return problem
    return None


@dataclass
class Figure:
    """One explanation figure a strategy draws: a BGR image, its file name and caption, and
    counts of what was drawn (so tests and pages can check a figure without looking at it)."""

    name: str
    image: np.ndarray = field(repr=False)
    caption: str
    counts: dict[str, int] = field(default_factory=dict)


@runtime_checkable
class Encoder(Protocol):
    """Turns a demonstration into a representation that is cached by image content.

    The cache key holds ``name``, ``version`` (bump it when ``encode`` changes) and the
    parameters from ``get_params`` except ``score_params`` (those only change comparisons).
    """

    name: ClassVar[str]
    version: ClassVar[str]
    score_params: ClassVar[tuple[str, ...]]

    def get_params(self) -> dict[str, Any]: ...

    def encode(self, demonstration: Demonstration) -> Representation: ...

    def layout(self) -> Layout: ...


@runtime_checkable
class Strategy(Encoder, Protocol):
    """A retrieval strategy: an encoder whose representations it can also compare.

    ``similarity`` takes the object returned by ``prepare`` (an index over many case
    representations, built once and reused for every target) and returns one finite score per
    case, higher = more similar (``prepare([])`` is an index of no case: zero scores).
    ``decomposable``: the scores against a set of cases equal the concatenated scores against
    its parts, so a memory may index retained cases separately.

    Thread safety. The core calls one strategy instance from several threads at once: a
    server's concurrent reads (cbr/service, under a shared lock) encode different targets,
    ``prepare`` an index of just a shortlist (a staged pipeline, per target) and score against
    the same prepared index; ``CaseMemory`` encodes a target for its strategies side by side on
    threads (``_encode_target``: different strategies, one demonstration, decoded before); and a
    Dask worker with several threads runs ``encode`` for different cases on the one instance its
    process built (cbr/encoding.py). So a strategy must guarantee that ``encode``, ``prepare``,
    ``similarity``, ``diagnose`` and ``explain`` may run concurrently on the same instance, on
    the same or different arguments, on any thread, and each return exactly what it returns
    when called alone on the calling thread (``encode`` bit for bit: what a server encodes on a
    worker thread must equal what ``vcbr encode`` stores). They do not modify the instance (its
    parameters are fixed once built), module-level state, or their arguments (the
    demonstration, representations, a prepared index: saved indexes are memory-mapped and shared
    by every thread), except state a strategy guards with its own lock and that changes no
    result (a cache; a per-process setting such as a BLAS thread limit, which must then hold on
    every thread). The core, for its part, never modifies what a strategy returned
    (representations, prepared indexes), and a server prepares the indexes of retained cases
    under its exclusive lock, while no read runs. ``cbr.testing`` checks ``encode`` on another
    thread and on two at once, ``prepare`` and ``similarity`` on two at once, against serial
    calls, and that no call changes the instance.
    """

    decomposable: bool

    def prepare(self, case_reprs: Sequence[Representation]) -> Any: ...

    def similarity(self, target_repr: Representation, prepared: Any) -> np.ndarray: ...

    def diagnose(self, rep: Representation) -> list[str]: ...

    def explain(self, target_repr: Representation, case_repr: Representation,
                target: Demonstration, case: Case) -> list[Figure]: ...


@runtime_checkable
class PersistentPrepared(Protocol):
    """Optional strategy hooks: the prepared index as named numpy arrays and back (no pickle).

    Without them cbr/segments.py saves the prepared object generically (nested dicts, lists,
    arrays, scalars and the dataclasses in the strategy's ``prepared_types``).
    """

    def save_prepared(self, prepared: Any) -> Mapping[str, np.ndarray]: ...

    def load_prepared(self, arrays: Mapping[str, np.ndarray]) -> Any: ...


@runtime_checkable
class TypedPrepared(Protocol):
    """Optional strategy hook: the dataclasses a prepared index is made of, which loading a saved
    index (cbr/segments.py ``load_tree``) may instantiate; nothing else is built from a file."""

    prepared_types: tuple[type, ...]


@runtime_checkable
class VariantIndexed(Protocol):
    """Optional strategy hook: how ``prepare`` indexes ``n_cases`` cases, when that depends on
    their number (an approximation that starts at some size). Scores of indexes of different
    variants are not comparable: a memory keeps no segments of different variants side by side
    (cbr/segments.py) and recalibrates abstention when its variant changes. Without the hook:
    one variant, ``""``, at every size."""

    def index_variant(self, n_cases: int) -> str: ...


@runtime_checkable
class SegmentPrepared(Protocol):
    """Optional hook of a ``VariantIndexed`` strategy: ``prepare`` over ``case_reprs`` as a
    segment beside ``base`` (a prepared index of the strategy), whose scores are comparable with
    ``base``'s (for a sampled index: the base's feature classes, so each case's score is what it
    would be as a row of ``base``). With it a memory past the size where the variant changes adds
    retained cases as segments instead of preparing everything again (cbr/segments.py)."""

    def prepare_like(self, case_reprs: Sequence[Representation], base: Any) -> Any: ...


@runtime_checkable
class MemoryEstimated(Protocol):
    """Optional hook of any plugin whose parameters decide its memory use: the bytes they need
    at most; ``cbr.registry.build`` refuses a plugin above ``memory_budget()``."""

    def memory_estimate(self) -> int: ...


def index_variant(strategy: Any, n_cases: int) -> str:
    """``strategy.index_variant(n_cases)`` for a ``VariantIndexed`` strategy, else ``""``."""
    return strategy.index_variant(n_cases) if isinstance(strategy, VariantIndexed) else ""


def prepared_types(strategy: Any) -> tuple[type, ...]:
    """The ``TypedPrepared`` types of a strategy's prepared index (none without the hook)."""
    return tuple(strategy.prepared_types) if isinstance(strategy, TypedPrepared) else ()


def memory_estimate(plugin: Any) -> int | None:
    """The bytes a ``MemoryEstimated`` plugin says it needs, or None without the hook."""
    return int(plugin.memory_estimate()) if isinstance(plugin, MemoryEstimated) else None


class StrategyBase:
    """Convenience base for dataclass strategies: parameters are the dataclass fields.

    Defaults for the optional hooks: ``prepare`` keeps the list, ``decomposable`` is true,
    ``index_variant`` is the same at every size (``VariantIndexed``), ``diagnose`` and
    ``explain`` have nothing to say, ``prepared_types`` is empty (``TypedPrepared``: a prepared
    index of plain arrays, lists and dicts is saved as it is). ``layout`` must be written.
    Parameters state their allowed values in field metadata (``cbr.registry.ranged``/``choice``),
    and a plugin whose parameters decide its memory use may add ``memory_estimate() -> bytes``
    (``MemoryEstimated``): ``cbr.registry.build`` checks both.
    """

    name: ClassVar[str] = ""
    version: ClassVar[str] = "1"
    #: parameters that only change how representations are compared, not what ``encode``
    #: produces: changing them keeps the cached representations
    score_params: ClassVar[tuple[str, ...]] = ()
    decomposable: bool = True
    #: the dataclasses a prepared index is made of, which loading a saved index may instantiate
    prepared_types: ClassVar[tuple[type, ...]] = ()

    def get_params(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name)
                for f in dataclasses.fields(self) if f.init}  # type: ignore[arg-type]

    def layout(self) -> Layout:
        raise NotImplementedError(f"{type(self).__name__} must declare its representation layout")

    def prepare(self, case_reprs: Sequence[Representation]) -> Any:
        return list(case_reprs)

    def index_variant(self, n_cases: int) -> str:
        """See ``VariantIndexed``. Default: one variant at every size."""
        return ""

    def diagnose(self, rep: Representation) -> list[str]:
        return []

    def explain(self, target_repr: Representation, case_repr: Representation,
                target: Demonstration, case: Case) -> list[Figure]:
        return []


@runtime_checkable
class SignalSource(Protocol):
    """What a selector may read of a memory for one target, and nothing more: the configured
    strategies and the representation of a demonstration under one of them (``encode``) or
    under any other ``Encoder`` (``cached_encode``: a signal extractor's, cached by image
    content). ``cbr.representations.RepresentationCache`` is one."""

    strategies: Mapping[str, Strategy]

    def encode(self, demonstration: Demonstration, name: str) -> Representation: ...

    def cached_encode(self, encoder: Encoder,
                      demonstrations: Sequence[Demonstration]) -> list[Representation]: ...


class Selector(Protocol):
    """Per-target strategy weights for ``combine.method: selector``.

    ``scores[strategy]`` are every strategy's scores over the candidates whose labels are
    ``candidate_labels``; ``weights`` returns (weights, the signals it read), reading the
    target's image signals through ``source`` only. ``signals`` is what a feedback record keeps
    for training. ``evaluation_weights`` gives the evaluation a ``weights_fn(protocol, target
    index, candidate indices)`` that never sees the target's own outcome (nested, for a learned
    selector); it is handed the evaluated memory (its cases and their labels). A selector built
    from a config may also have ``attach(library_name, case_ids)``, called once when a memory
    starts using it: a selector fitted on another library can then refuse to be trusted there.
    """

    def weights(self, source: SignalSource, target: Demonstration, scores: Mapping[str, np.ndarray],
                candidate_labels: np.ndarray) -> tuple[dict[str, float], dict[str, float]]: ...

    def signals(self, source: SignalSource, target: Demonstration, scores: Mapping[str, np.ndarray],
                candidate_labels: np.ndarray) -> dict[str, float]: ...

    def evaluation_weights(self, memory: Any, matrices: Mapping[str, np.ndarray],
                           names: Sequence[str]) -> Callable[..., dict[str, float] | None]: ...


class SelectorFactory(Protocol):
    """What a config's ``selector.kind`` names (entry-point group ``visual_cbr.selectors``)."""

    def validate(self, spec: Mapping[str, Any], strategies: Sequence[str], source: str) -> None: ...

    def build(self, spec: Mapping[str, Any], strategies: Sequence[str],
              base_dir: str | None) -> Selector: ...


@dataclass
class Reuse:
    """A retrieved action model brought into the target's frame."""

    trajectory: np.ndarray
    transform: np.ndarray      # 2 x 3 transform, case initial image -> target initial image
    inliers: int
    estimated: bool            # False: no transform could be trusted, the identity was used
    reason: str = ""           # why a candidate's transform was not used, when one was not
    case_id: str = ""          # the case whose action model this is


@runtime_checkable
class Reuser(Protocol):
    """The reuse step a config's ``reuse.method`` names (entry-point group ``visual_cbr.reusers``)."""

    def get_params(self) -> dict[str, Any]: ...

    def reuse(self, case: Case, target: Demonstration) -> Reuse: ...
