"""Leave-one-out evaluation under protocols that are data, above the core.

- protocol.py: ``Protocol`` (targets, each target's library, a published result to compare with);
- metrics.py: outcomes and their summaries (top-1 with Wilson interval, top-3, MRR, confusion);
- runner.py: score matrices once per strategy, every protocol a selection of columns;
- tables.py: the paper's Table 1 layout in plain text or Markdown;
- suite.py: an evaluation as ``vcbr evaluate`` runs it (strategies and protocols chosen, the run).

>>> from cbr.evaluation import Protocol, evaluate_memory, format_table   # doctest: +SKIP
>>> print(format_table(evaluate_memory(memory, [Protocol.load("loo")])))  # doctest: +SKIP
"""

from cbr.evaluation.metrics import Outcome, ProtocolResult, StrategyResult, rank_outcome, wilson
from cbr.evaluation.protocol import DEFAULT_PROTOCOLS, Protocol
from cbr.evaluation.runner import ENSEMBLE, ORACLE, evaluate, evaluate_memory, score_matrices
from cbr.evaluation.suite import choose_protocols, choose_strategies, run_suite, through_cameras
from cbr.evaluation.tables import format_table

__all__ = ["DEFAULT_PROTOCOLS", "ENSEMBLE", "ORACLE", "Outcome", "Protocol", "ProtocolResult",
           "StrategyResult", "choose_protocols", "choose_strategies", "evaluate", "evaluate_memory",
           "format_table", "rank_outcome", "run_suite", "score_matrices", "through_cameras", "wilson"]
