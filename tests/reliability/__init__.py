"""Reliability tests: faults injected into the world, and runs that survive kills and long soaks."""
