"""Evaluation: task suites, ALFRED's metrics, batch runs in worker processes, and reports."""
