"""Perception: the seam that turns what the simulator shows (frames, or its ground-truth lists) into detections."""
