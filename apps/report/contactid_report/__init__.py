"""contactid-report: the paper's figures (Figs. 3, 6-11) from the estimator's outputs.

Reads RESULT.json, SEG.csv, the pose inputs, the task network and optionally
the simulator's truth JSON; writes each figure as PNG and SVG with the CSV of
exactly the data it draws beside it, and an index.html that shows them all.
docs/report.md describes every figure.
"""
