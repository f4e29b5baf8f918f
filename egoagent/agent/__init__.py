"""The egocentric agent: Iterative Exploration Replanning over any world given as a domain, episodes and traces."""
