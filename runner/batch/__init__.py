"""Orchestration: one run as a pure function, many runs in isolated worker processes (local or ray)."""
