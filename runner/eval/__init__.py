"""Evaluation: metrics and checks from recorded traces, the run store (runs.csv), reports, plots, the paper's figures."""
