"""Pictures of what the framework did, above the core: charts, explanations, report pages.

- plots.py: bar charts and confusion matrices;
- explain.py: one retrieval explained (each strategy's own figures, the scores, the weights);
- report.py: an evaluation's report (accuracy, confusions, galleries of explained failures).
"""
