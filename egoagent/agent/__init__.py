"""The egocentric agent: mental state, semantic spatial graph, skills, and Iterative Exploration Replanning."""
