"""change-graph: a demonstration as a small graph of *how* its scene changed, compared by graph
matching (docs/change-graph.md).

- ``parse``: the pure image functions: the table and the things on it in each state, the
  demonstrator's body (clutter: it reaches in from the picture's border and is only in S_f),
  and where something left, arrived or changed colour.
- ``graph``: the graph of one change: a node per changed thing, its attributes object-free
  (whole or part, grown or shrunk, revealed or hidden, turned), edges for a thing that moved
  from one node to another; and the exact matching of two such graphs.
- ``strategy``: the Strategy (encode, prepare, similarity, diagnose, explain).
"""

from cbr.strategies.change_graph.strategy import ChangeGraphStrategy

__all__ = ["ChangeGraphStrategy"]
