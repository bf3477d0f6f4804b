"""Evaluation: trace files, metrics and checks from recorded traces, the run store (runs.csv),
reports with the paper's tables and claims, plots, replays."""
