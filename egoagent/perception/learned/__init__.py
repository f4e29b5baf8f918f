"""Learned perception: a small U-Net that predicts a class map and depth from the RGB frame, trained on frames of
ALFRED's training floor plans, whose outputs go through the same detection code as the ground-truth frames.

``classes`` (the label set), ``data`` (frames for training and benchmarking), ``model`` (the network), ``train``
(the training run), ``weights`` (loading the shipped file), ``floor_plane`` (free floor from the class map and
the floor plane), ``perception`` (the ``learned`` Perception mode).
"""
