"""The planning layer: the ALFRED domain, problems written with tarski, and planner dispatch by engine name."""
