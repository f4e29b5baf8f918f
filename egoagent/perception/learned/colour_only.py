"""The colour-only baseline: each pixel's class read from that pixel's RGB alone.

It is what ``make bench-perception`` scores beside the network, to show how much of the network's mean IoU the
world's looks give away. If one pixel's colour names its class, a lookup table does as well as a network; where
classes share materials (a red apple and a red tomato, white mugs, bowls and plates), it cannot.

The classifier quantises RGB to ``BITS`` bits a channel and predicts, for each colour bin, the class most often
under it in the training frames (the same frames as the network's, at its input size). A bin no training pixel
fell in gets the most frequent class overall.
"""

from __future__ import annotations

import numpy as np

from egoagent.perception.learned.classes import NUM_CLASSES

BITS = 5  # 32 levels a channel: 32,768 colour bins


def colour_bins(rgb: np.ndarray) -> np.ndarray:
    """The colour bin of each pixel of an (..., 3) uint8 image."""
    q = (rgb >> (8 - BITS)).astype(np.int32)
    return (q[..., 0] << (2 * BITS)) | (q[..., 1] << BITS) | q[..., 2]


class ColourOnly:
    """Fitted with ``fit`` (frames and their class maps, any number of calls), then ``predict``."""

    def __init__(self) -> None:
        self.counts = np.zeros((1 << (3 * BITS)) * NUM_CLASSES, dtype=np.int64)
        self._table: np.ndarray | None = None

    def fit(self, rgb: np.ndarray, labels: np.ndarray) -> None:
        """Count the classes under each colour bin: ``rgb`` (..., H, W, 3) uint8, ``labels`` (..., H, W)."""
        keys = colour_bins(rgb).astype(np.int64).ravel() * NUM_CLASSES + labels.astype(np.int64).ravel()
        self.counts += np.bincount(keys, minlength=self.counts.size)
        self._table = None

    def table(self) -> np.ndarray:
        """The class each colour bin is read as."""
        if self._table is None:
            m = self.counts.reshape(-1, NUM_CLASSES)
            table = m.argmax(1).astype(np.uint8)
            table[m.sum(1) == 0] = int(m.sum(0).argmax())
            self._table = table
        return self._table

    def predict(self, rgb: np.ndarray) -> np.ndarray:
        """The class map of an (H, W, 3) uint8 frame."""
        return self.table()[colour_bins(rgb)]
