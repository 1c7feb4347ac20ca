"""Pictures of what the framework did, above the core: charts, explanations, report pages.

- charts.py: accuracy bars, confusion matrices, what decided a retrieval (matplotlib);
- explain.py: one retrieval explained (each strategy's own figures, each strategy's part of the
  overall score, the weights), and galleries of an evaluation's explained failures;
- report.py: an evaluation's report, written whole or not at all;
- templates/: the jinja2 pages (autoescaped);
- _optional.py: the one place that imports the viz extra (matplotlib, jinja2).
"""
